"""The time-domain simulator with a turntable: multi-position procedures, term by term.

The simulator turns the unit between dwells, discards the samples of each turn, lets the
drifts and bias walks run on through the turns, averages each dwell by its counter
readings, demodulates with the commanded angles and runs the procedure's estimator
(:func:`gyroreq.analyses.simulate.simulate_indexed_runs`). Checked here, for 2 and 4
positions in both configurations (three-axis atan2; one gyro: the half-difference at 0°
and 180°, the indexed estimator at 0, 90, 180, 270°):

* each term alone: the simulated σ (RMS over n runs) against the analytic σ derived here
  from the strict model's per-component coefficients c_k = G·P_k
  (:func:`gyroreq.model.strict.coefficients`, which carry each term's time law over the
  dwells and the demodulation): Var = x²·Σ_k c_k² for independent per-component draws of
  1σ x, an RMS over the four tilt sign cases the runs meet; for the pulse values the exact
  r_pk(1 − r_pk) of each dwell's count (each dwell starts at its own random phase,
  r_pk = frac of the dwell's true count on axis k), derived below from the gradients and
  the demodulation matrices. Tolerance: 4 standard errors of an RMS of n runs, whose
  relative standard error is √((m₄/m₂² − 1)/(4n)) (m₂, m₄ the second and fourth moments
  of the n errors; 1/√(2n) for normal errors: 1.6 % for n = 2000, so a tolerance of
  ≈ 6.3 %). The second-order (linearisation) error at these levels is below 1e-3 relative;
* the analytic side against closed forms of the level case (W = Ω cos φ, T_d the dwell,
  τ the turn): angle random walk N/(W√(T − τ)) (2 positions) and N/(W√(T − 3τ))
  (4 positions), three-axis; N/(W|sin A_y|√(2T_d)) and N/(W√(2T_d)) for one gyro; the
  indexing angle error ε/2 and ε√3/4; a bias change Δ at the turns (every gyro axis):
  ``cumulative`` (a step per turn, kept) Δ/(2W) for 2 and 4 positions, ``independent`` (each
  stop its own offset from the first stop's, the default) Δ/(2W) and Δ√3/(4W)
  (tests/test_positions.py derives both); a ramp (T_d + τ)/(2T)·δω/W; the rate random
  walk K√((2T_d/3 + τ)/4)/W, 2 positions, the walk moving through the turn (frozen during
  it, it would give K√(T_d/6)/W: 13 % less here, twice the tolerance, so the per-term check
  sees it);
* the constant biases cancel: bias-only runs give |ΔA| < 1e-9 rad with one gyro (any
  tilt) and three-axis at zero tilt;
* the two repeatability laws, simulated: a stop's bias is exactly its own offset or the sum
  of the steps so far (a deterministic run), and each law's σ matches its analytic σ for
  0°, 180°, 180°, 0°, where they differ by ≈ 1.58× (nine times the tolerance), and for
  4 positions, where the cumulative law is the larger;
* a run depends only on the seed and its index; ``gyroreq simulate`` of a multi-position
  spec runs and its documents name the procedure.

Fast settings: T = 80 s, τ = 8 s (dwells of 36 s and 14 s, whole samples) at 2 Hz; the
simulator samples its Wiener processes exactly, so only the pulse counts depend on the rate.
"""

import json
import math

import numpy as np
import pytest
from conftest import EVERY_TERM_1SIGMA, rms_relative_error, tilt_cases

from gyroreq.analyses.simulate import (
    DwellSchedule,
    ErrorLevels,
    RunErrors,
    expected_sigmas,
    monte_carlo,
    monte_carlo_terms,
    simulate_runs,
)
from gyroreq.cli import main
from gyroreq.model import ModelOptions, OperatingPoint, alignment, strict
from gyroreq.model.dwells import demodulation
from gyroreq.model.operating_point import EARTH_RATE
from gyroreq.model.procedure import named_procedure
from gyroreq.terms import TERM_IDS

DEG = math.pi / 180
DEG_PER_H = DEG / 3600
ARCSEC = DEG / 3600
LAT = 45 * DEG
T = 80.0
TAU = 8.0
RATE = 2.0
HEADING = 30 * DEG
TILT = 3 * DEG
RUNS = 2000
W = EARTH_RATE * math.cos(LAT)

VALUES = {**EVERY_TERM_1SIGMA, "gyro.bias_repeatability": 1 * DEG_PER_H}  # 1σ, SI
assert set(VALUES) == set(TERM_IDS)
LEVELS = ErrorLevels(np.array([VALUES[t] for t in TERM_IDS]))

PROCEDURES = [("three-axis", "2"), ("three-axis", "4"), ("single-axis", "2"), ("single-axis", "4")]
TERMS = [  # (term, in-run law): every term that does not cancel
    ("gyro.random_walk", "ramp"), ("gyro.rate_random_walk", "ramp"), ("gyro.in_run_bias", "ramp"),
    ("gyro.in_run_bias", "random_walk"), ("gyro.scale_factor", "ramp"),
    ("gyro.misalignment", "ramp"), ("gyro.g_sensitivity", "ramp"), ("gyro.quantization", "ramp"),
    ("accel.in_run_bias", "ramp"), ("accel.scale_factor", "ramp"), ("accel.misalignment", "ramp"),
    ("accel.quantization", "ramp"), ("accel.velocity_random_walk", "ramp"),
    ("indexing.angle_error", "ramp"), ("indexing.repeatability", "ramp"),
]
CASES = [(cfg, name, term, law) for cfg, name in PROCEDURES for term, law in TERMS]


def operating_point(configuration, name, tilt=TILT, heading=HEADING, table="case",
                    vertical=None):
    return OperatingPoint(latitude=LAT, alignment_time=T, max_tilt=tilt, heading=heading,
                          configuration=configuration, gravity=9.81,
                          procedure=named_procedure(name, TAU), table=table, vertical=vertical)


def dwell(name):
    proc = named_procedure(name, TAU)
    return (T - proc.turns * TAU) / proc.positions


def analytic_sigma(op, term, law, value, repeatability="independent"):
    """1σ of ΔA of ``term`` alone at 1σ ``value``, from the strict coefficients at the tilt
    cases (``law``: the in-run law; ``repeatability``: the repeatability law)."""
    lin = strict.linearize(op, tilt_cases(op), "atan2")
    if term.endswith(".quantization"):
        return value * math.sqrt(np.mean(_dwell_count_variance(op, lin, term, value)))
    options = ModelOptions(axes="rss", quantization="sigma", in_run=law,
                           repeatability_law=repeatability)
    c = strict.coefficients(lin, op, options, term)  # (cases, components) per unit error
    return value * math.sqrt(np.mean(np.sum(c**2, axis=1)))


def _dwell_count_variance(op, lin, term, pulse):
    """Σ_p Σ_k (G·D_p)_k² r_pk(1 − r_pk)/T_d² per case (unit pulse).

    Dwell p reads R_z(β_p)ᵀ·v_c (v_c the case-frame truth); its count on axis k is wrong by
    −r_pk or 1 − r_pk pulses from a random start phase, r_pk = frac(v_b,k·T_d/μ), variance
    r(1 − r); the case-frame mean is Σ_p D_p·m_p, so the azimuth gradient on m_p is G·D_p.
    """
    gyro = term.startswith("gyro")
    grad = lin.gyro_gradient if gyro else lin.accel_gradient
    truth = lin.rate if gyro else lin.force
    d = demodulation(op.procedure, op.configuration)
    t_d = op.procedure.dwell(op.alignment_time)
    axes = list(lin.axes)
    variance = 0.0
    for p, beta in enumerate(op.procedure.angles):
        body = truth @ alignment.rot_z(beta)           # R_z(β)ᵀ·v as a row vector
        g_p = grad @ d[p]
        r = np.mod(body[:, axes] * t_d / pulse, 1.0)
        variance = variance + np.sum(g_p[:, axes] ** 2 * r * (1 - r), axis=1)
    return variance / t_d**2


# --------------------------------------------------------------------------- the analytic side

@pytest.mark.parametrize(("configuration", "name"), PROCEDURES)
def test_the_dwells_are_whole_samples(configuration, name):
    schedule = DwellSchedule.of(named_procedure(name, TAU), T, RATE)
    assert schedule.total == pytest.approx(T, abs=1e-12)
    assert schedule.dwell == pytest.approx(dwell(name), abs=1e-12)
    assert schedule.gaps == pytest.approx((TAU,) * (len(schedule.starts) - 1))


@pytest.mark.parametrize(("configuration", "name"), PROCEDURES)
def test_expected_sigmas_is_the_strict_model_over_the_dwells(configuration, name):
    """The simulator's own expectation equals the one derived here, every term."""
    op = operating_point(configuration, name)
    for law in ("ramp", "random_walk"):
        got = expected_sigmas(op, LEVELS, T, fixed_end_phase=True, options=ModelOptions(in_run=law))
        want = [analytic_sigma(op, tid, law, VALUES[tid]) for tid in TERM_IDS]
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-18)


def _s(op, term, law="ramp", repeatability="independent"):
    return analytic_sigma(op, term, law, 1.0, repeatability)


def test_closed_forms_three_axis_level():
    """Level unit, atan2: δA = −(sin A·δω_x + cos A·δω_y)/W on the case-frame mean."""
    two, four = operating_point("three-axis", "2", tilt=0.0), operating_point("three-axis", "4", tilt=0.0)
    t2 = dwell("2")
    assert _s(two, "gyro.random_walk") == pytest.approx(1 / (W * math.sqrt(T - TAU)), rel=1e-9)
    assert _s(four, "gyro.random_walk") == pytest.approx(1 / (W * math.sqrt(T - 3 * TAU)), rel=1e-9)
    assert _s(two, "indexing.angle_error") == pytest.approx(0.5, rel=1e-9)
    assert _s(four, "indexing.angle_error") == pytest.approx(math.sqrt(3) / 4, rel=1e-9)
    # a step Δ at each turn: 2 positions −Δ_h/2; 4 positions Δ₁, Δ₂, Δ₃ weighted 1/16, 2/16, 1/16
    for name, op in (("2", two), ("4", four)):
        assert _s(op, "indexing.repeatability", repeatability="cumulative") == pytest.approx(
            0.5 / W, rel=1e-9), name
    # each stop its own offset: 2 positions the same; 4 positions three stops of 1/16 each
    assert _s(two, "indexing.repeatability") == pytest.approx(0.5 / W, rel=1e-9)
    assert _s(four, "indexing.repeatability") == pytest.approx(math.sqrt(3) / 4 / W, rel=1e-9)
    # ramp δω·t/T: (u₀ − u₁)/2 with u_p the dwell mid-times over T
    assert _s(two, "gyro.in_run_bias") == pytest.approx((t2 + TAU) / (2 * T) / W, rel=1e-9)
    # rate random walk: Var((m₀ − m₁)/2) = (T_d/3 + (T_d + τ + T_d/3) − 2·T_d/2)/4
    assert _s(two, "gyro.rate_random_walk") == pytest.approx(
        math.sqrt((2 * t2 / 3 + TAU) / 4) / W, rel=1e-9)
    # a walk frozen during the turn (Var T_d/6) would be off by more than twice the tolerance
    assert math.sqrt((2 * t2 / 3 + TAU) / (2 * t2 / 3)) > 1 + 8 / math.sqrt(2 * RUNS)


def test_closed_forms_single_axis_level():
    """One gyro, level: 2 positions ΔA_y = −δω_y/(W sin A_y) on the half-difference; 4 positions
    both components, σ_A = N/(W√(2T_d)) at any heading; the angle error ε/2 (2 positions)."""
    two, four = operating_point("single-axis", "2", tilt=0.0), operating_point("single-axis", "4", tilt=0.0)
    sin_ay = abs(math.sin(HEADING + math.pi / 2))
    assert _s(two, "gyro.random_walk") == pytest.approx(
        1 / (W * sin_ay * math.sqrt(2 * dwell("2"))), rel=1e-9)
    assert _s(four, "gyro.random_walk") == pytest.approx(1 / (W * math.sqrt(2 * dwell("4"))), rel=1e-6)
    assert _s(two, "indexing.angle_error") == pytest.approx(0.5, rel=1e-9)


# --------------------------------------------------------------------------- every term against it

@pytest.mark.parametrize(("configuration", "name", "term", "law"), CASES)
def test_each_term_sigma_matches_the_analytic_sigma(configuration, name, term, law):
    op = operating_point(configuration, name)
    options = ModelOptions(in_run=law)
    seed = 2000 + CASES.index((configuration, name, term, law))
    errors = monte_carlo(op, LEVELS.only(term), RUNS, seed=seed, rate_hz=RATE, options=options)
    expected = analytic_sigma(op, term, law, VALUES[term])
    assert expected > 0
    rms = math.sqrt(np.mean(errors**2))
    assert rms / expected == pytest.approx(1.0, abs=4 * rms_relative_error(errors))
    assert abs(np.mean(errors)) < 4 * rms / math.sqrt(RUNS)


# --------------------------------------------------------------------------- what cancels

BIASES = ("gyro.bias_repeatability", "accel.bias_repeatability")


@pytest.mark.parametrize(("configuration", "name", "tilt"), [
    ("single-axis", "2", TILT), ("single-axis", "4", TILT),
    ("three-axis", "2", 0.0), ("three-axis", "4", 0.0),
])
def test_constant_biases_cancel(configuration, name, tilt):
    """Gyro bias 1°/h (≈ 0.1 W), accelerometer bias 1e-3 m/s² and a step in-run bias: one
    position would give ≈ 0.1 rad; the demodulated procedure < 1e-9 rad."""
    op = operating_point(configuration, name, tilt=tilt)
    for term in BIASES:
        errors = monte_carlo(op, LEVELS.only(term), 200, seed=7, rate_hz=RATE)
        assert np.max(np.abs(errors)) < 1e-9, term
    step = monte_carlo(op, LEVELS.only("gyro.in_run_bias"), 50, seed=8, rate_hz=RATE,
                       options=ModelOptions(in_run="step"))
    assert np.max(np.abs(step)) < 1e-9
    one = operating_point(configuration, "1", tilt=tilt)
    assert np.sqrt(np.mean(monte_carlo(one, LEVELS.only(BIASES[0]), 50, seed=7,
                                       rate_hz=RATE) ** 2)) > 1e-2


def test_bias_on_the_turn_axis_does_not_cancel_through_the_tilt():
    """Three-axis, tilted, all three gyros levelled: the z gyro is not modulated; its bias
    leaks as b_z·sin θ."""
    op = operating_point("three-axis", "4", vertical="measured")
    errors = monte_carlo(op, LEVELS.only("gyro.bias_repeatability"), 400, seed=9, rate_hz=RATE)
    expected = analytic_sigma(op, "gyro.bias_repeatability", "ramp", VALUES["gyro.bias_repeatability"])
    assert expected == pytest.approx(VALUES["gyro.bias_repeatability"] * math.sin(TILT) / W, rel=0.05)
    assert math.sqrt(np.mean(errors**2)) / expected == pytest.approx(
        1.0, abs=4 * rms_relative_error(errors))


def test_angle_error_is_applied_exactly_at_each_stop():
    """Three-axis, level, 2 positions: a stop at 180° + ε turns the heading by ε/2 exactly
    to first order (atan2 of the mean of ω_c and R_z(−ε)·ω_c: the half angle)."""
    op = operating_point("three-axis", "2", tilt=0.0)
    eps = np.array([[1e-4], [-3e-4]])
    errors = RunErrors.zeros(2).with_term("indexing.angle_error", eps, "three-axis")
    zero = np.zeros(2)
    got = simulate_runs(op, zero, zero, errors, RATE)
    np.testing.assert_allclose(got, eps[:, 0] / 2, rtol=1e-9)


@pytest.mark.parametrize("law", ["independent", "cumulative"])
def test_the_bias_of_each_stop_follows_the_repeatability_law(law):
    """Three-axis, level, 0°, 180°, 180°, 0° (stops 0, 1, 1, 2) at heading A, draws d₁, d₂
    per gyro axis: the stops' biases are (0, d₁, d₁, d₂) independent, (0, d₁, d₁, d₁ + d₂)
    cumulative. The case-frame mean Σ_p R_z(β_p)·b_p/4 has δω_x = (−2d₁ₓ + d₂ₓ)/4 resp.
    (−d₁ₓ + d₂ₓ)/4 (cos β = 1, −1, −1, 1; sin β = 0), likewise δω_y from the y gyro, and
    δA = −(sin A·δω_x + cos A·δω_y)/W to first order (draws of 1e-10 rad/s: second order
    ~1e-6 relative)."""
    op = operating_point("three-axis", "2-symmetric", tilt=0.0)
    d = np.array([[1e-10, -3e-10, 2e-10, 5e-10, 0.0, 0.0],   # (d₁ₓ, d₁ᵧ, d₁z, d₂ₓ, d₂ᵧ, d₂z)
                  [-4e-10, 1e-10, 0.0, 2e-10, -2e-10, 7e-10]])
    errors = RunErrors.zeros(2, "ramp", law).with_term("indexing.repeatability", d, "three-axis")
    zero = np.zeros(2)
    got = simulate_runs(op, zero, zero, errors, RATE)
    first = -2 if law == "independent" else -1
    wx = (first * d[:, 0] + d[:, 3]) / 4
    wy = (first * d[:, 1] + d[:, 4]) / 4
    np.testing.assert_allclose(got, -(math.sin(HEADING) * wx + math.cos(HEADING) * wy) / W,
                               rtol=1e-5)


LAW_CASES = [(cfg, name, law) for cfg, name in
             [("three-axis", "2-symmetric"), ("single-axis", "2-symmetric"), ("three-axis", "4")]
             for law in ("independent", "cumulative")]


@pytest.mark.parametrize(("configuration", "name", "law"), LAW_CASES)
def test_each_repeatability_law_sigma_matches_the_analytic_sigma(configuration, name, law):
    """Simulated σ of ``indexing.repeatability`` alone against the analytic σ of the same law
    (tilted 3°, heading 30°), within 4 standard errors of the RMS of 2000 runs (the module's
    tolerance, ≈ 6.3 % for normal errors). The laws' analytic σ differ by far more than that
    (√(5/2) ≈ 1.58 level for 0°, 180°, 180°, 0°; ≈ 0.87 for 4 positions), so a simulator
    applying one law for the other fails. Each term alone (the per-term pass) is the same
    runs."""
    op = operating_point(configuration, name)
    term = "indexing.repeatability"
    options = ModelOptions(repeatability_law=law)
    seed = 4000 + LAW_CASES.index((configuration, name, law))
    errors, alone = monte_carlo_terms(op, LEVELS.only(term), RUNS, seed, RATE, [term],
                                      options=options)
    expected = analytic_sigma(op, term, "ramp", VALUES[term], law)
    other = analytic_sigma(op, term, "ramp", VALUES[term],
                           "cumulative" if law == "independent" else "independent")
    tolerance = 4 * rms_relative_error(errors)
    assert abs(expected / other - 1) > 2 * tolerance
    rms = math.sqrt(np.mean(errors**2))
    assert rms / expected == pytest.approx(1.0, abs=tolerance)
    assert abs(np.mean(errors)) < 4 * rms / math.sqrt(RUNS)
    np.testing.assert_allclose(alone[term], errors, rtol=0, atol=1e-9 * rms)


# --------------------------------------------------------------------------- reproducibility, spec

def test_same_seed_same_result_whatever_the_chunking():
    op = operating_point("single-axis", "4")
    a = monte_carlo(op, LEVELS.only("gyro.rate_random_walk"), 30, seed=3, rate_hz=RATE)
    b = monte_carlo(op, LEVELS.only("gyro.rate_random_walk"), 30, seed=3, rate_hz=RATE, workers=1,
                    chunk_bytes=1)
    c = monte_carlo(op, LEVELS.only("gyro.rate_random_walk"), 12, seed=3, rate_hz=RATE, workers=3)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a[:12], c)


SPEC = """\
gyroreq: 1
name: indexed
site: {latitude: 45 deg, gravity: 9.81 m/s^2}
alignment: {time: 80 s, max_tilt: 3 deg, heading: 30 deg, configuration: CONFIG, positions: 4,
            index_time: 8 s}
requirement: {azimuth: 30 arcmin}
sensors:
  gyro: {bias_repeatability: 1 deg/h, random_walk: 0.001 deg/sqrt(h)}
  accel: {bias_repeatability: 1e-3 m/s^2}
  indexing: {angle_error: 20 arcsec, repeatability: 0.01 deg/h}
"""


@pytest.mark.parametrize("configuration", ["three-axis", "single-axis"])
def test_simulate_a_multi_position_spec(tmp_path, capsys, configuration):
    path = tmp_path / "spec.yaml"
    path.write_text(SPEC.replace("CONFIG", configuration), encoding="utf-8")
    main(["simulate", str(path), "--runs", "40", "--rate", "2", "--per-term", "--format", "json",
          "--no-progress"])
    doc = json.loads(capsys.readouterr().out)
    assert doc["operating_point"]["procedure"]["positions"] == 4
    assert doc["dwell_s"] == pytest.approx(dwell("4")) and doc["averaging_time_s"] == pytest.approx(T)
    assert doc["samples_per_run"] == 4 * round(dwell("4") * 2)
    terms = {t["id"]: t for t in doc["terms"]}
    assert terms["indexing.angle_error"]["simulated_arcmin"] > 0
    if configuration == "single-axis":
        assert terms["gyro.bias_repeatability"]["simulated_arcmin"] < 1e-6
    for fmt in ("md", "html", "tex"):
        out = tmp_path / f"sim.{fmt}"
        main(["simulate", str(path), "--runs", "10", "--rate", "2", "--no-progress", "-o", str(out)])
        text = out.read_text(encoding="utf-8")
        assert "Procedure" in text and "4 positions" in text, fmt
