"""The probability that one unit meets the requirement, from the inputs' declared distributions.

ΔA is a sum of independent per-axis draws: normal for a kσ value, uniform ±a for a bound,
triangular for a pulse count (docs/model.md, "Readings"). Checked here:

* the convolution (:func:`gyroreq.model.total_distribution.probability_within`) against
  closed forms: one uniform P = X/a; two uniforms (a trapezoid, a triangle when equal);
  normal alone erf(X/(σ√2)); a uniform plus a normal by Gauss–Legendre quadrature of
  E_U[Φ((X − U)/σ) − Φ((−X − U)/σ)]; and against a Monte Carlo of many draws (4·10⁶ samples:
  binomial standard error √(p(1 − p)/N) ≤ 2.5·10⁻⁴, tested within 4 of them);
* a bound-dominated spec (level, heading 0, atan2: ΔA = −(b_y + n_y)/W with b_y uniform on
  ±a and n_y the T-average of the angle random walk, normal of σ N/√T) against that closed
  form and against the simulator (20 000 runs, binomial standard error 0.35 %, within 4);
  erf(X/(σ√2)) is 9 points off there;
* the per-draw coefficients behind it: over the time-law factors they combine to the model's
  per-component coefficients, and the total's σ is the σ reading's RSS.
"""

import math

import numpy as np
import pytest

from gyroreq.analyses.budget import compute_budget
from gyroreq.inputs.spec import load_spec
from gyroreq.model import ModelOptions, OperatingPoint, strict
from gyroreq.model.procedure import named_procedure
from gyroreq.model.total_distribution import (
    TotalDistribution,
    input_shape,
    probability_within,
    term_draws,
)
from gyroreq.terms import TERM_BY_ID, TERM_IDS

ARCMIN = math.pi / 10800
DEG_H = math.radians(1) / 3600
EARTH_RATE = 7.2921150e-5
NODES, WEIGHTS = np.polynomial.legendre.leggauss(200)


def normal_cdf(z):
    return 0.5 * np.vectorize(math.erfc)(-np.asarray(z) / math.sqrt(2))


def uniform_and_normal_within(x, a, sigma):
    """P(|U + G| ≤ x), U on ±a, G ~ N(0, σ²): Gauss–Legendre over U (200 nodes)."""
    u = a * NODES
    return float(np.sum(WEIGHTS / 2 * (normal_cdf((x - u) / sigma) - normal_cdf((-x - u) / sigma))))


def two_uniforms_within(x, a, b):
    """P(|U_a + U_b| ≤ x), a ≥ b: the trapezoid, flat 1/(2a) on |s| ≤ a − b."""
    if x <= a - b:
        return x / a
    if x >= a + b:
        return 1.0
    d = a - b
    return d / a + ((a + b) * (x - d) - (x * x - d * d) / 2) / (2 * a * b)


@pytest.mark.parametrize("x", [0.05, 0.3, 0.77, 0.999])
def test_one_uniform_gives_x_over_a(x):
    assert probability_within(x, 0.0, [1.0]) == pytest.approx(x, abs=1e-9)
    assert probability_within(x * 2e-4, 0.0, [2e-4]) == pytest.approx(x, abs=1e-9)  # rad-sized
    assert probability_within(1.2, 0.0, [1.0]) == pytest.approx(1.0, abs=1e-14)


@pytest.mark.parametrize(("a", "b"), [(1.0, 1.0), (1.0, 0.4), (3.0, 0.05)])
@pytest.mark.parametrize("fraction", [0.1, 0.5, 0.9, 1.2])
def test_two_uniforms_give_the_trapezoid(a, b, fraction):
    x = fraction * (a + b) * 0.8
    assert probability_within(x, 0.0, [a, b]) == pytest.approx(two_uniforms_within(x, a, b), abs=3e-7)


@pytest.mark.parametrize("x", [0.1, 1.0, 1.959964, 3.0])
def test_normal_alone_is_erf(x):
    assert probability_within(x, 1.0) == pytest.approx(math.erf(x / math.sqrt(2)), rel=1e-14)
    assert TotalDistribution(1.0).gaussian


@pytest.mark.parametrize(("a", "sigma", "x"), [(1.0, 0.3, 0.8), (1.0, 0.05, 0.5), (1.0, 2.0, 1.0),
                                               (1.0, 0.3, 1.4)])
def test_a_uniform_and_a_normal_against_quadrature(a, sigma, x):
    assert probability_within(x, sigma, [a]) == pytest.approx(uniform_and_normal_within(x, a, sigma),
                                                            abs=2e-6)


def test_many_draws_against_a_monte_carlo():
    """Twelve uniforms of different widths, three of them sub-cell (joined to the normal part),
    and a normal: N = 4·10⁶ samples, binomial SE ≤ 2.5·10⁻⁴, tested within 4 SE."""
    widths = [1.0, 0.8, 0.8, 0.5, 0.3, 0.3, 0.2, 0.1, 0.05, 1e-4, 2e-4, 5e-5]
    sigma, x, n = 0.25, 0.9, 4_000_000
    rng = np.random.default_rng(17)
    total = sigma * rng.normal(size=n)
    for a in widths:
        total += rng.uniform(-a, a, n)
    mc = float(np.mean(np.abs(total) <= x))
    se = math.sqrt(mc * (1 - mc) / n)
    p = probability_within(x, sigma, widths)
    assert abs(p - mc) <= 4 * se, (p, mc, se)
    gaussian = math.erf(x / (math.sqrt(sigma**2 + sum(a * a for a in widths) / 3) * math.sqrt(2)))
    assert abs(gaussian - mc) > 4 * se  # the uniforms show: 0.6656 vs 0.6804


def test_declared_shapes_of_the_inputs():
    assert input_shape("gyro.bias_repeatability", "bound") == "uniform"
    assert input_shape("gyro.bias_repeatability", 3.0) == "normal"
    assert input_shape("indexing.angle_error", "bound") == "uniform"    # drawn per stop
    assert input_shape("gyro.quantization", 1.0) == "triangular"       # a pulse count
    assert input_shape("accel.quantization", "bound") == "triangular"
    assert input_shape("gyro.random_walk", "bound") == "normal"         # averaged noise


def test_term_draws_keep_the_terms_sigma():
    """A bound's draws are uniform on ±√3·σ_j with σ_j ∝ |c_j|; a pulse count's are pairs of
    uniforms on ±(√6/2)·σ_j; either way Σ variances = σ²."""
    c = [0.6, -0.8, 0.0]
    bound = term_draws("uniform", 2.0, c)
    assert bound.uniform == pytest.approx((math.sqrt(3) * 1.2, math.sqrt(3) * 1.6))
    assert bound.sigma == pytest.approx(2.0)
    pulse = term_draws("triangular", 2.0, c)
    assert pulse.uniform == pytest.approx(tuple(math.sqrt(6) / 2 * s for s in (1.2, 1.2, 1.6, 1.6)))
    assert pulse.sigma == pytest.approx(2.0)
    assert term_draws("normal", 2.0, c) == TotalDistribution(2.0)
    assert term_draws("uniform", 2.0, [0.0, 0.0]).uniform == pytest.approx((2 * math.sqrt(3),))


BOUND_SPEC = {
    "gyroreq": 1, "name": "bound-dominated",
    "site": {"latitude": "45 deg", "gravity": "9.81 m/s^2"},
    "alignment": {"time": "5 min", "max_tilt": "0 deg", "heading": "0 deg"},
    "requirement": {"azimuth": "3 arcmin"},
    "sensors": {"gyro": {"bias_repeatability": {"value": 0.02, "unit": "deg/h", "sigma": "bound"},
                         "random_walk": "0.001 deg/sqrt(h)"}}}


def bound_closed_form():
    """P(|ΔA| ≤ 3′) of BOUND_SPEC: ΔA = −(b_y + n_y)/W, b_y on ±a, n_y ~ N(0, (N/√T)²)."""
    w = EARTH_RATE * math.cos(math.radians(45))
    a = 0.02 * DEG_H / w
    sigma = 0.001 * math.radians(1) / 60 / math.sqrt(300.0) / w
    return uniform_and_normal_within(3 * ARCMIN, a, sigma), math.hypot(a / math.sqrt(3), sigma)


def test_a_bound_dominated_spec_against_its_closed_form_and_the_simulator():
    from gyroreq.analyses.simulate import simulate_spec

    spec = load_spec(BOUND_SPEC)
    budget = compute_budget(spec)
    p, sigma = bound_closed_form()
    assert budget.sigma_rss == pytest.approx(sigma, rel=1e-6)
    assert budget.meeting.method == "convolution"
    assert budget.probability_of_meeting == pytest.approx(p, abs=2e-6)   # 0.4640
    gaussian = math.erf(3 * ARCMIN / (sigma * math.sqrt(2)))            # 0.5586: what it said before
    runs = 20_000
    errors = simulate_spec(spec, runs, 1, 1.0).errors
    mc = float(np.mean(np.abs(errors) <= 3 * ARCMIN))                  # 0.467
    se = math.sqrt(mc * (1 - mc) / runs)
    assert abs(budget.probability_of_meeting - mc) <= 4 * se, (budget.probability_of_meeting, mc)
    assert abs(gaussian - mc) > 10 * se


def test_a_gaussian_spec_keeps_erf():
    raw = {**BOUND_SPEC, "sensors": {"gyro": {"bias_repeatability": "0.01 deg/h",
                                              "random_walk": "0.001 deg/sqrt(h)"}}}
    budget = compute_budget(load_spec(raw))
    assert budget.meeting.method == "gaussian"
    assert budget.probability_of_meeting == pytest.approx(
        math.erf(3 * ARCMIN / (budget.sigma_rss * math.sqrt(2))), rel=1e-14)


def test_the_total_keeps_the_sigma_reading_of_every_term():
    """Heading 30°, tilt 5°, a 4-position procedure and every kind of draw: the distribution's
    σ is the σ reading's RSS (the shares only shape it)."""
    from gyroreq.analyses.budget import reading_options
    from gyroreq.model.total_distribution import total_distribution

    raw = {**BOUND_SPEC,
           "alignment": {"time": "5 min", "max_tilt": "5 deg", "heading": "30 deg", "positions": 4,
                         "index_time": "10 s"},
           "sensors": {"gyro": {"bias_repeatability": {"value": 0.02, "unit": "deg/h", "sigma": "bound"},
                                "quantization": "2 arcsec", "random_walk": "0.001 deg/sqrt(h)"},
                       "accel": {"bias_repeatability": {"value": 1e-3, "unit": "m/s^2", "sigma": "bound"}},
                       "indexing": {"angle_error": {"value": 20, "unit": "arcsec", "sigma": "bound"},
                                    "repeatability": {"value": 0.01, "unit": "deg/h", "sigma": 3}}}}
    spec = load_spec(raw)
    budget = compute_budget(spec)
    sigmas = {t.id: t.sigma_error for t in budget.terms if t.given}
    shapes = {t.id: input_shape(t.id, t.sigma_given) for t in budget.terms if t.given}
    total = total_distribution(spec.op, reading_options(spec.options, "sigma"), sigmas, shapes)
    assert total.sigma == pytest.approx(budget.sigma_rss, rel=1e-12)
    assert len(total.uniform) > 6 and budget.meeting.method == "convolution"


@pytest.mark.parametrize("law", ["independent", "cumulative"])
@pytest.mark.parametrize("positions", ["1", "2", "4"])
def test_draw_coefficients_combine_to_the_component_coefficients(positions, law):
    """√Σ_r c_kr² over the time-law factors (one per dwell, turn or stop) is c_k, the model's
    per-component coefficient (signed when r = 1), for every term and either turn
    repeatability law: the draws carry the variance the σ reading counts (the draws once
    ignored the law: under ``cumulative`` the turn steps' √Σd² was 7060.6 against c = 9027.8)."""
    op = OperatingPoint(latitude=math.radians(50), alignment_time=300.0, max_tilt=math.radians(3),
                        heading=math.radians(30), procedure=named_procedure(positions, 10.0))
    options = ModelOptions(axes="rss", quantization="sigma", repeatability_law=law)
    _, lin = strict.evaluation(op, options)
    for tid in TERM_IDS:
        draws = strict.draw_coefficients(lin, op, options, tid)
        c = strict.coefficients(lin, op, options, tid)
        if draws.shape[-1] == 1:
            np.testing.assert_allclose(draws[..., 0], c, rtol=1e-12, atol=1e-300, err_msg=tid)
        else:
            np.testing.assert_allclose(np.sqrt(np.sum(draws**2, -1)), c, rtol=1e-12, atol=1e-300,
                                       err_msg=f"{tid} ({TERM_BY_ID[tid].time})")


def test_the_report_states_the_method(tmp_path, capsys):
    import json

    import yaml

    from gyroreq.cli import main

    path = tmp_path / "bound.yaml"
    path.write_text(yaml.safe_dump(BOUND_SPEC), encoding="utf-8")
    main(["report", str(path), "--format", "json"])
    req = json.loads(capsys.readouterr().out)["requirement"]
    assert req["probability_method"] == "convolution"
    assert req["probability_of_meeting"] == pytest.approx(bound_closed_form()[0], abs=2e-6)
    out = tmp_path / "r.md"
    main(["report", str(path), "-o", str(out)])
    percent = f"{100 * bound_closed_form()[0]:.2f}"   # the closed form, as the report rounds it
    assert f"{percent} % (the distribution of ΔA convolved from the inputs' declared distributions" \
        in out.read_text(encoding="utf-8")
