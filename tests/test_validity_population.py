"""The population of units behind the validity check: the impossible fraction and the exact RMS.

Three MEMS classes (docs/model.md, "Validity"), each at 10 min alignment, 5° tilt bound, worst
heading, the atan2 estimator, requirement 3′ at 1σ (RSS); every value 1σ per axis:

* consumer MEMS (the 100–1000 °/h bias class): gyro bias 360 °/h (0.1 °/s), angle random walk
  0.3 °/√h, accelerometer bias 20 mg;
* 7 °/h MEMS: gyro bias 7 °/h, 0.3 °/√h, 20 mg (the issue's unit: first-order RSS 37.9° at 45°);
* 1 °/h tactical MEMS: gyro bias 1 °/h, 0.15 °/√h, 1 mg.

The references are derived here, apart from gyroreq.model.validity: the Rayleigh tail of a
level unit's isotropic horizontal-rate error, and Monte Carlo populations drawn from the error
model (per-axis bias and T-averaged white noise added to the true outputs of
:func:`gyroreq.model.alignment.true_measurements`), classified by the estimators' geometry
written out below and, for the RMS, differentiated by finite differences of the estimator
itself (not the strict gradients). Each Monte Carlo states its sampling error.
"""

import copy
import json
import math

import numpy as np
import pytest
import yaml
from conftest import ROOT

from gyroreq.analyses.budget import compute_budget
from gyroreq.cli import main
from gyroreq.inputs.spec import load_spec
from gyroreq.model import ModelOptions, OperatingPoint, alignment, strict, validity
from gyroreq.model.operating_point import EARTH_RATE
from gyroreq.report.i18n import Translator
from gyroreq.terms import TERM_IDS

DEG_PER_H = math.radians(1) / 3600
ARW = math.radians(1) / 60          # 1 °/√h in rad/√s
MG = 9.80665e-3
T = 600.0

CLASSES = {
    "consumer": (360.0, 0.3, 20.0),
    "mems7": (7.0, 0.3, 20.0),
    "tactical1": (1.0, 0.15, 1.0),
}
"""(gyro bias °/h, ARW °/√h, accelerometer bias mg), each 1σ per axis."""


def spec_dict(kind: str, latitude: float = 45.0, **alignment_fields: str) -> dict:
    bias, arw, accel = CLASSES[kind]
    return {
        "gyroreq": 1, "name": f"{kind} at {latitude}° N",
        "site": {"latitude": f"{latitude} deg"},
        "alignment": {"time": "10 min", **alignment_fields},
        "requirement": {"azimuth": "3 arcmin"},
        "sensors": {"gyro": {"bias_repeatability": f"{bias} deg/h", "random_walk": f"{arw} deg/sqrt(h)"},
                    "accel": {"bias_repeatability": f"{accel} mg"}},
    }


def population_draws(kind: str, n: int, seed: int, bias: float | None = None,
                     ) -> tuple[np.ndarray, np.ndarray]:
    """(δω̃, δf̃) of n units, (n, 3) each: bias + the T-average of white noise (σ N/√T) per gyro,
    bias per accelerometer, independent normals (``bias`` in °/h overrides the class's)."""
    own, arw, accel = CLASSES[kind]
    bias = own if bias is None else bias
    rng = np.random.default_rng(seed)
    rate_sd = math.hypot(bias * DEG_PER_H, arw * ARW / math.sqrt(T))
    return rng.normal(0.0, rate_sd, (n, 3)), rng.normal(0.0, accel * MG, (n, 3))


def truths(op: OperatingPoint, case) -> tuple[np.ndarray, np.ndarray]:
    return alignment.true_measurements(op.latitude, case.heading, case.pitch, case.roll, op.gravity,
                                       EARTH_RATE)


def level_xy(rate: np.ndarray, force: np.ndarray, op: OperatingPoint, algorithm: str) -> np.ndarray:
    return alignment.level_rate(rate, force, op.gravity, algorithm)[..., :2]


def binomial_close(p_code: float, hits: np.ndarray) -> float:
    """The code's fraction within 4 binomial standard errors of the Monte Carlo's (plus 1e-4 for
    the first-order levelling of the analytic fraction, docs/model.md); returns the SE."""
    n = hits.size
    p = float(np.mean(hits))
    se = math.sqrt(max(p * (1 - p), 1.0 / n) / n)
    assert abs(p_code - p) <= 4 * se + 1e-4, (p_code, p, se)
    return se


# ------------------------------------------------------------------ the impossible fraction

@pytest.mark.parametrize("kind", list(CLASSES))
@pytest.mark.parametrize("latitude", [30.0, 45.0, 60.0])
def test_a_level_unit_has_the_rayleigh_tail(kind, latitude):
    """Level (no tilt): the horizontal-rate error is isotropic, (δω_x + V·δθ, δω_y + V·δγ) with
    δθ, δγ the accelerometer biases over g, so P(|δω_h| ≥ W) = exp(−W²/(2σ_h²)),
    σ_h² = b² + N²/T + (V·a/g)² (first order in the tilt errors; the rotation of an isotropic
    gyro error keeps its horizontal variance). The code levels exactly given the accelerometer
    errors (20 mg: shifts integrated with a stated standard error; with 32 times the points it
    is within 10⁻⁶ of the closed form): within 4 of those standard errors and 10⁻⁶ relative."""
    spec = load_spec(spec_dict(kind, latitude, max_tilt="0 deg"))
    op = spec.op
    bias, arw, accel = CLASSES[kind]
    w, v = op.horizontal_earth_rate, op.vertical_earth_rate
    sigma2 = (bias * DEG_PER_H) ** 2 + (arw * ARW) ** 2 / T + (v * accel * MG / op.gravity) ** 2
    expected = math.exp(-w**2 / (2 * sigma2))
    people = compute_budget(spec).validity.population
    assert abs(people.impossible_fraction - expected) <= 4 * people.fraction_error + 1e-6 * expected


@pytest.mark.parametrize("kind", list(CLASSES))
def test_the_fraction_at_45_n_matches_a_monte_carlo_of_the_units(kind):
    """At the spec's own worst case (5° tilt): 200 000 units, each classified by its exact
    levelled horizontal rate, |L(f̃)·ω̃ − L(f)·ω|_h ≥ W. Binomial SE ≤ 0.0011."""
    spec = load_spec(spec_dict(kind))
    result = compute_budget(spec).validity
    case = result.population.fraction_case
    rate, force = truths(spec.op, case)
    dw, df = population_draws(kind, 200_000, seed=11)
    shift = level_xy(rate + dw, force + df, spec.op, "atan2") - level_xy(rate, force, spec.op, "atan2")
    hits = np.hypot(shift[:, 0], shift[:, 1]) >= spec.op.horizontal_earth_rate
    binomial_close(result.impossible_fraction, hits)
    # the figures: a third of the 7 °/h units, nearly every consumer unit, no tactical one
    expected = {"consumer": (0.999, 1.0), "mems7": (0.30, 0.34), "tactical1": (0.0, 1e-9)}[kind]
    assert expected[0] <= result.impossible_fraction <= expected[1]


def test_the_seven_deg_h_unit_is_gyrocompassing_impossible(tmp_path, capsys):
    """32 % of its units cannot gyrocompass: the status (was first_order_invalid), no azimuth
    error, exit 1; the JSON carries validity.impossible_fraction; the reason translates."""
    path = tmp_path / "mems7.yaml"
    path.write_text(yaml.safe_dump(spec_dict("mems7")))
    assert main(["report", str(path), "--format", "json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    val = doc["validity"]
    assert val["status"] == "gyrocompassing_impossible"
    assert 0.30 <= val["impossible_fraction"] <= 0.34 and val["impossible_fraction_limit"] == 0.01
    assert doc["requirement"]["verdict"] == "impossible" and set(doc["total"].values()) == {None}
    assert val["reason"].startswith("gyrocompassing impossible for 32.0 % of the units")
    # the exact estimator's RMS over the population against first order, as an independent
    # Monte Carlo of the population measured them: 47.0° against 37.9° (1σ, both to 0.05°);
    # the fixed 2¹⁴ units carry the standard error stated beside the ratio
    people = val["population"]
    assert people["rms_first_order_arcmin"] / 60 == pytest.approx(37.9, abs=0.05)
    assert abs(people["ratio"] - 47.0 / 37.9) <= 4 * people["ratio_standard_error"] + 0.05 / 37.9
    for lang, word in (("ru", "гирокомпасирование невозможно для 32,0 %"),
                       ("uk", "гірокомпасування неможливе для 32,0 %")):
        translated = Translator(lang).reason(val["reason"])
        assert translated.startswith(word) and "units" not in translated
        main(["report", str(path), "--lang", lang])
        assert word in capsys.readouterr().out


def test_the_limit_is_one_percent_of_the_units():
    """A level unit with only a gyro bias: fraction exp(−W²/2σ²) set to 0.9 % and 1.1 %."""
    op = OperatingPoint(latitude=math.radians(45), alignment_time=T, max_tilt=0.0)
    w = op.horizontal_earth_rate
    statuses = {}
    for p in (0.009, 0.011):
        values = np.zeros(len(TERM_IDS))
        values[TERM_IDS.index("gyro.bias_repeatability")] = w / math.sqrt(2 * math.log(1 / p))
        checked = validity.check(op, ModelOptions(axes="rss"), values)
        assert checked.impossible_fraction == pytest.approx(p, rel=1e-6)
        statuses[p] = checked.status
    assert validity.IMPOSSIBLE_FRACTION_LIMIT == 0.01
    assert statuses[0.011] == "gyrocompassing_impossible" and statuses[0.009] != statuses[0.011]


def test_the_arcsin_arccos_estimator_fails_at_its_domain_first():
    """The paper's estimator at ψ′ = 45° on the arcsin branch: undetermined once |δω_h| ≥ W or
    |ω_y,est| > W (its argument beyond ±1), which the 2 °/h unit reaches for ≈ 7 % of the
    units while |δω_h| ≥ W alone would be 10⁻⁴. 200 000 units: binomial SE ≤ 6·10⁻⁴."""
    data = spec_dict("mems7", heading="45 deg")
    data["sensors"]["gyro"]["bias_repeatability"] = "2 deg/h"
    spec = load_spec(data)
    options = ModelOptions(algorithm="arcsin-arccos")
    checked = validity.check(spec.op, options, spec.values_si())
    case = checked.population.fraction_case
    axis = 1 if case.branch == "asin" else 0
    rate, force = truths(spec.op, case)
    dw, df = population_draws("mems7", 200_000, seed=12, bias=2.0)
    est = level_xy(rate + dw, force + df, spec.op, "arcsin-arccos")
    true = level_xy(rate, force, spec.op, "arcsin-arccos")
    w = spec.op.horizontal_earth_rate
    hits = (np.hypot(*(est - true).T) >= w) | (np.abs(est[:, axis]) > w)
    binomial_close(checked.impossible_fraction, hits)
    assert checked.impossible_fraction > 0.05 and np.mean(np.hypot(*(est - true).T) >= w) < 1e-3


def test_one_gyro_is_the_tail_of_an_interval():
    """One gyro at ψ′ = 60° (accelerometer 1 mg): undetermined when its arccos argument
    (ω_y + V sin e)/(W cos e) leaves ±1 or moves by 1 or more. 400 000 units: SE ≤ 1.6·10⁻⁴."""
    data = yaml.safe_load((ROOT / "specs" / "single-axis.yaml").read_text())
    data["alignment"]["heading"] = "60 deg"
    data["sensors"] = {"gyro": {"bias_repeatability": "0.45 deg/h"}, "accel": {"bias_repeatability": "1 mg"}}
    spec = load_spec(data)
    op = spec.op
    checked = compute_budget(spec).validity
    case = checked.population.fraction_case
    rate, force = truths(op, case)
    rng = np.random.default_rng(13)
    n = 400_000
    ry = rate[1] + rng.normal(0.0, 0.45 * DEG_PER_H, n)
    fy = force[1] + rng.normal(0.0, MG, n)

    def argument(r, f):
        sin_e = -f / op.gravity
        return (r + op.vertical_earth_rate * sin_e) / (op.horizontal_earth_rate * np.sqrt(1 - sin_e**2))

    arg, arg0 = argument(ry, fy), argument(rate[1], force[1])
    hits = (np.abs(arg) > 1) | (np.abs(arg - arg0) >= 1)
    binomial_close(checked.impossible_fraction, hits)
    assert 0.005 < checked.impossible_fraction < 0.01  # below the limit: judged on first order


def _monte_carlo_fraction(spread, kinds, w, n, seed):
    rng = np.random.default_rng(seed)
    draws = {"normal": lambda: rng.standard_normal(n), "uniform": lambda: rng.uniform(-1, 1, n),
             "triangular": lambda: rng.uniform(0, 1, n) - rng.uniform(0, 1, n)}
    delta = sum(np.outer(draws[k](), a) for k, a in zip(kinds, spread, strict=True))
    return np.hypot(delta[:, 0], delta[:, 1]) >= w


@pytest.mark.parametrize("kinds, scales", [
    (["uniform", "uniform", "normal", "normal"], [1.2, 1.2, 0.1, 0.1]),      # a bound ±1.2 W per axis
    (["triangular", "uniform", "normal", "normal"], [1.5, 0.6, 0.2, 0.05]),  # a pulse count and a bound
])
def test_bounds_and_pulses_are_drawn_as_uniform_and_triangular(kinds, scales):
    """A level unit at the equator heading North (W = 1, V = 0): the x and y gyros' errors are
    the horizontal-rate error itself. The non-normal components shift the normal core
    (docs/model.md); against 400 000 units (SE ≤ 8·10⁻⁴), within 4 combined SE (the code's
    from its rotated rules); a uniform square of ±1.2 W is unlike the normal of the same
    variance, more than 8 SE off."""
    w = 1.0
    op = OperatingPoint(latitude=0.0, alignment_time=T, earth_rate=w, max_tilt=0.0, heading=0.0)
    rate, force = np.array([w, 0.0, 0.0]), np.array([0.0, 0.0, -op.gravity])
    vectors = np.zeros((4, 6))
    for row, (axis, scale) in enumerate(zip([0, 1, 0, 1], scales, strict=True)):
        vectors[row, axis] = scale
    case = strict.Case(0.0, 0.0, 0.0)
    got, error = validity.impossible_fraction(op, "atan2", case, rate, force, vectors, kinds)
    spread = vectors[:, :2]
    hits = _monte_carlo_fraction(spread, kinds, w, 400_000, seed=14)
    se = math.sqrt(np.mean(hits) * (1 - np.mean(hits)) / hits.size)
    assert abs(got - np.mean(hits)) <= 4 * math.hypot(se, error), (got, error, np.mean(hits), se)
    variance = np.array([validity.VARIANCE[k] for k in kinds])
    matched, _ = validity.impossible_fraction(op, "atan2", case, rate, force,
                                              vectors * np.sqrt(variance)[:, None], ["normal"] * 4)
    if kinds[0] == "uniform":
        assert abs(matched - got) > 8 * math.hypot(se, error)


def test_a_levelling_far_from_linear_is_integrated_exactly():
    """300 mg accelerometer biases (tilt errors of 0.3 rad) with a 3 °/h gyro at 45°: the reading
    given the accelerometers' errors is exact (docs/model.md), and the fraction, with the stated
    error of its integration over them, matches 400 000 units drawn here (SE ≈ 4·10⁻⁴) within
    4 combined SE."""
    data = spec_dict("mems7")
    data["sensors"]["gyro"]["bias_repeatability"] = "3 deg/h"
    data["sensors"]["accel"]["bias_repeatability"] = "300 mg"
    spec = load_spec(data)
    people = compute_budget(spec).validity.population
    rate, force = truths(spec.op, people.fraction_case)
    rng = np.random.default_rng(18)
    n = 400_000
    dw = rng.normal(0.0, math.hypot(3 * DEG_PER_H, 0.3 * ARW / math.sqrt(T)), (n, 3))
    df = rng.normal(0.0, 300 * MG, (n, 3))
    shift = level_xy(rate + dw, force + df, spec.op, "atan2") - level_xy(rate, force, spec.op, "atan2")
    hits = np.hypot(shift[:, 0], shift[:, 1]) >= spec.op.horizontal_earth_rate
    p = float(np.mean(hits))
    se = math.sqrt(p * (1 - p) / n)
    assert 0 < people.fraction_error < 0.01
    assert abs(people.impossible_fraction - p) <= 4 * math.hypot(se, people.fraction_error)


def test_a_bound_given_in_the_spec_is_drawn_uniformly():
    """gyro bias ±12 °/h given as a bound, level at 45° (W = 10.6 °/h): the square of the x and
    y biases reaches beyond the circle W; against 400 000 units (SE ≤ 8·10⁻⁴)."""
    data = spec_dict("tactical1", max_tilt="0 deg")
    data["sensors"] = {"gyro": {"bias_repeatability": {"value": 12, "unit": "deg/h", "sigma": "bound"},
                                "random_walk": "0.1 deg/sqrt(h)"}}
    spec = load_spec(data)
    checked = compute_budget(spec).validity
    rng = np.random.default_rng(15)
    n = 400_000
    noise = 0.1 * ARW / math.sqrt(T)
    xy = rng.uniform(-12 * DEG_PER_H, 12 * DEG_PER_H, (n, 2)) + rng.normal(0.0, noise, (n, 2))
    binomial_close(checked.impossible_fraction, np.hypot(xy[:, 0], xy[:, 1]) >= spec.op.horizontal_earth_rate)


# ------------------------------------------------------------------ judged on the reading

@pytest.mark.parametrize("latitude", [30.0, 45.0, 60.0])
def test_the_tactical_unit_is_valid_on_the_rss_reading(latitude):
    """The 1 °/h unit: the worst-sign sum of its 1σ values exceeds 5° (6.1°, 7.4°, 10.5°), which
    made it first_order_invalid; judged on its RSS reading (the requirement's combine) it is
    valid. Cross-check of the exact/first-order RMS over 100 000 units drawn here: the exact
    atan2 error and the first-order error by a central difference of the estimator along each
    unit's own error, ratio √(Σe²/Σl²) with its delta-method SE (≈ 0.002), within 4 combined SE."""
    spec = load_spec(spec_dict("tactical1", latitude))
    result = compute_budget(spec)
    checked = result.validity
    assert checked.status == "valid", result.validity_reason
    assert checked.combine == "rss"
    worst_sign = validity.check(spec.op, spec.options, spec.values_si(), combine="sum")
    assert worst_sign.status == "first_order_invalid" and worst_sign.total.first_order > math.radians(5)
    people = checked.population
    # the first-order RMS of all terms at one case is the σ reading's RSS (to its worst cases)
    assert people.rms_first_order == pytest.approx(result.sigma_rss, rel=2e-3)
    op, case = spec.op, people.case
    rate, force = truths(op, case)
    dw, df = population_draws("tactical1", 100_000, seed=16)

    def azimuth(r, f):
        return alignment.azimuth_three_axis(r, f, op.gravity, op.horizontal_earth_rate, None, "atan2")

    exact = alignment.wrap_angle(azimuth(rate + dw, force + df) - case.heading)
    h = 1e-4
    linear = (azimuth(rate + h * dw, force + h * df) - azimuth(rate - h * dw, force - h * df)) / (2 * h)
    e2, l2 = exact**2, linear**2
    ratio = math.sqrt(e2.mean() / l2.mean())
    se = 0.5 * ratio * float(np.std(e2 / e2.mean() - l2 / l2.mean())) / math.sqrt(e2.size)
    assert abs(people.ratio - ratio) <= 4 * math.hypot(se, people.ratio_standard_error)
    assert 1.0 < people.ratio < 1.02 and 1.0 < ratio < 1.02  # the 1.004–1.011


@pytest.mark.parametrize("latitude", [30.0, 45.0, 60.0])
def test_a_unit_that_really_fails_stays_invalid(latitude):
    """The 7 °/h unit is judged impossible for its population at every latitude of the range,
    and its own design-point check still says first order does not hold (atan(0.66)/0.66)."""
    checked = compute_budget(load_spec(spec_dict("mems7", latitude))).validity
    assert checked.status in validity.IMPOSSIBLE_STATUSES
    assert checked.impossible_fraction > 0.1


def test_the_population_rms_judges_the_total():
    """One gyro at ψ′ = 45° with a 1 °/h bias: 0.95 % of the units undetermined (below the
    limit), but the population's exact RMS is 12 % above first order (1.123 ± 0.001 with 2¹⁸
    units): first_order_invalid, and the reason says so. Cross-check of the ratio over 200 000
    units drawn here, the exact single-gyro estimator against a central difference of it
    (delta-method SE ≈ 0.003), within 4 combined SE."""
    data = yaml.safe_load((ROOT / "specs" / "single-axis.yaml").read_text())
    data["alignment"]["heading"] = "45 deg"
    data["sensors"] = {"gyro": {"bias_repeatability": "1 deg/h", "random_walk": "0.01 deg/sqrt(h)"}}
    spec = load_spec(data)
    result = compute_budget(spec)
    people = result.validity.population
    assert people.impossible_fraction < validity.IMPOSSIBLE_FRACTION_LIMIT
    assert people.ratio > 1 + validity.RELATIVE_LIMIT
    assert result.validity.status == "first_order_invalid" and not people.agrees
    assert "the population RMS (exact/first order 1.12)" in result.validity_reason
    op, case = spec.op, people.case
    rate, force = truths(op, case)
    rng = np.random.default_rng(17)
    n = 200_000
    dr = rng.normal(0.0, math.hypot(DEG_PER_H, 0.01 * ARW / math.sqrt(op.alignment_time)), n)
    truth = float(alignment.sensing_axis_azimuth(case.heading, case.pitch, case.roll))

    def azimuth(r):
        return alignment.azimuth_single_axis(r, np.full_like(r, force[1]), op.gravity,
                                             op.horizontal_earth_rate, op.vertical_earth_rate,
                                             east_half=truth >= 0)

    exact = alignment.wrap_angle(azimuth(rate[1] + dr) - truth)
    h = 1e-4
    linear = (azimuth(rate[1] + h * dr) - azimuth(rate[1] - h * dr)) / (2 * h)
    e2, l2 = exact**2, linear**2
    ratio = math.sqrt(e2.mean() / l2.mean())
    se = 0.5 * ratio * float(np.std(e2 / e2.mean() - l2 / l2.mean())) / math.sqrt(n)
    assert abs(people.ratio - ratio) <= 4 * math.hypot(se, people.ratio_standard_error)


def test_without_errors_the_population_is_exact():
    op = OperatingPoint(latitude=math.radians(45), alignment_time=T)
    checked = validity.check(op, ModelOptions(), np.zeros(len(TERM_IDS)))
    assert checked.status == "valid" and checked.impossible_fraction == 0.0
    assert checked.population.agrees and checked.population.units == 0


def test_erfc_is_accurate_to_its_stated_bound():
    x = np.linspace(-6.0, 8.0, 2801)
    reference = np.array([math.erfc(v) for v in x])
    assert np.all(np.abs(validity.erfc(x) / reference - 1) <= 1.3e-7)


def test_the_report_sentence_gives_the_population_figures(tmp_path, capsys):
    """A valid RSS budget says so with the population RMS and the fraction, in every language."""
    path = tmp_path / "tactical.yaml"
    path.write_text(yaml.safe_dump(spec_dict("tactical1", 60.0)))
    main(["report", str(path), "--format", "json"])
    val = json.loads(capsys.readouterr().out)["validity"]
    assert val["status"] == "valid" and val["total_judged"] == "population_rms"
    for lang, words in (("en", ("over the population of units, in RMS", "Units whose horizontal-rate")),
                        ("ru", ("по совокупности приборов, по СКО", "Доля приборов")),
                        ("uk", ("за сукупністю приладів, за СКВ", "Частка приладів"))):
        for fmt in ("md", "html"):
            main(["report", str(path), "--lang", lang, "--format", fmt])
            out = capsys.readouterr().out
            assert all(w in out for w in words), (lang, fmt)
    data = copy.deepcopy(spec_dict("tactical1", 60.0))
    data["requirement"]["combine"] = "sum"
    path.write_text(yaml.safe_dump(data))
    main(["report", str(path), "--format", "json"])
    val = json.loads(capsys.readouterr().out)["validity"]
    assert val["status"] == "first_order_invalid" and val["total_judged"] == "worst_sign_sum"
