"""The time-domain simulator against the strict model, and `gyroreq simulate` end to end.

Fast settings: T = 60 s at 10 Hz unless a test needs more. The deterministic
terms are checked one at a time, worst case over every sign combination of their
per-axis components and over the four tilt sign cases, against the strict
sensitivity (axes: worst), for both three-axis estimators (atan2, arcsin-arccos)
and the single-axis one; random walk and quantisation within the sampling error.
Every term against its analytic 1σ, and the in-run laws: tests/test_simulate_estimators.py.
"""

import itertools
import json
import math

import numpy as np
import pytest
from conftest import ARCMIN, ARCSEC, TABLE1_VALUES

from gyroreq.analyses.noise_study import (
    NoiseStudyConfig,
    Record,
    _Grid,
    clipped_average,
    decimated_average,
    least_squares_rate,
    raw_average,
    run_noise_study,
    smoothed_average,
)
from gyroreq.analyses.simulate import (
    ErrorLevels,
    RunErrors,
    TimeGrid,
    case_sensitivities,
    expected_sigmas,
    monte_carlo,
    n_components,
    run_generators,
    simulate_runs,
    simulate_spec,
)
from gyroreq.cli import main
from gyroreq.errors import InputError
from gyroreq.inputs.spec import load_spec
from gyroreq.model import ModelOptions, OperatingPoint, alignment, sensitivities, strict
from gyroreq.terms import TERM_IDS, term_index

LAT = math.radians(57)
RATE = 10.0
DETERMINISTIC = ("gyro.bias_repeatability", "gyro.in_run_bias", "gyro.scale_factor",
                 "gyro.misalignment", "gyro.g_sensitivity", "accel.bias_repeatability",
                 "accel.in_run_bias", "accel.scale_factor", "accel.misalignment")
HEADINGS = {
    # three-axis: arcsin branch (20°, 160°: x axis nearer North–South, either sign), arccos (70°, −110°)
    "three-axis": (20.0, 70.0, 160.0, -110.0),
    # single-axis: east and west half, both sides of the sensing axis' East–West line
    "single-axis": (20.0, -50.0, 160.0),
}
ESTIMATORS = {"three-axis": ("atan2", "arcsin-arccos"), "single-axis": ("arcsin-arccos",)}
CASES = [(cfg, h, alg) for cfg, hs in HEADINGS.items() for h in hs for alg in ESTIMATORS[cfg]]
CONFIG_CASES = [(cfg, h) for cfg, hs in HEADINGS.items() for h in hs]
G_SENSITIVITY = 0.01 * math.pi / 180 / 3600 / 9.81  # 0.01 deg/h per g, rad/s per m/s²
RATE_RANDOM_WALK = 0.1 * math.pi / 180 / 3600 / 60  # 0.1 deg/h/sqrt(h), rad/s^1.5
VELOCITY_RANDOM_WALK = 0.01 / 60  # 0.01 m/s/sqrt(h), m/s^1.5


def all_values(optional=True):
    """Table 1 (the paper's 11 terms) in TERMS order, plus the optional terms."""
    values = np.array([TABLE1_VALUES.get(tid, 0.0) for tid in TERM_IDS])
    if optional:
        values[term_index("gyro.g_sensitivity")] = G_SENSITIVITY
        values[term_index("gyro.rate_random_walk")] = RATE_RANDOM_WALK
        values[term_index("accel.velocity_random_walk")] = VELOCITY_RANDOM_WALK
    return values


VALUES = all_values()


def operating_point(configuration, heading_deg, time=60.0, tilt_deg=5.0):
    return OperatingPoint(latitude=LAT, alignment_time=time, max_tilt=math.radians(tilt_deg),
                          heading=math.radians(heading_deg), configuration=configuration, gravity=9.81)


def tilt_cases(op, repeat=1):
    signs = np.array(list(itertools.product((1.0, -1.0), repeat=2)))
    signs = np.repeat(signs, repeat, axis=0)
    return signs[:, 0] * op.max_tilt, signs[:, 1] * op.max_tilt


# --------------------------------------------------------------------------- deterministic terms

@pytest.mark.parametrize(("configuration", "heading", "algorithm"), CASES)
@pytest.mark.parametrize("term", DETERMINISTIC)
def test_deterministic_term_worst_case_matches_strict(configuration, heading, algorithm, term):
    op = operating_point(configuration, heading)
    options = ModelOptions(algorithm=algorithm)
    value = VALUES[term_index(term)]
    k = n_components(term, configuration)
    signs = np.array(list(itertools.product((-1.0, 1.0), repeat=k)))
    pitch, roll = tilt_cases(op, repeat=len(signs))
    components = np.tile(signs, (4, 1)) * value  # every sign combination at every tilt case
    errors = RunErrors.zeros(len(pitch)).with_term(term, components, configuration)
    simulated = np.max(np.abs(simulate_runs(op, pitch, roll, errors, RATE, options=options)))
    analytic = sensitivities(op, options)[term_index(term)] * value
    assert simulated == pytest.approx(analytic, rel=0.01)


def test_component_counts():
    """Six skews i→j per triad, nine g-sensitivities k_ij; one gyro: y→x, y→z and k_yx, k_yy, k_yz."""
    three = {tid: n_components(tid, "three-axis") for tid in TERM_IDS}
    one = {tid: n_components(tid, "single-axis") for tid in TERM_IDS}
    assert three["gyro.misalignment"] == three["accel.misalignment"] == 6
    assert one["gyro.misalignment"] == one["accel.misalignment"] == 2
    assert (three["gyro.g_sensitivity"], one["gyro.g_sensitivity"]) == (9, 3)
    assert three["gyro.bias_repeatability"] == 3 and one["accel.scale_factor"] == 1
    for tid in ("gyro.quantization", "gyro.random_walk", "gyro.rate_random_walk",
                "accel.quantization", "accel.velocity_random_walk"):
        assert three[tid] == one[tid] == 0  # characteristics, not drawn per run


def test_each_skew_enters_as_its_definition():
    """Skew i→j: ω̃_i = ω_i + α ω_j; the azimuth change equals a bias α·ω_j on axis i."""
    op = operating_point("three-axis", 30.0)
    pitch, roll = np.array([op.max_tilt]), np.array([-op.max_tilt])
    rate, _ = alignment.true_measurements(LAT, op.heading, pitch, roll, 9.81, op.earth_rate)
    alpha = 1e-4
    for c, (i, j) in enumerate(strict.GYRO_SKEWS_THREE_AXIS):
        skew = np.zeros((1, 6))
        skew[0, c] = alpha
        by_skew = simulate_runs(op, pitch, roll, RunErrors.zeros(1).with_term(
            "gyro.misalignment", skew, "three-axis"), RATE)
        bias = np.zeros((1, 3))
        bias[0, i] = alpha * rate[0, j]
        by_bias = simulate_runs(op, pitch, roll, RunErrors.zeros(1).with_term(
            "gyro.bias_repeatability", bias, "three-axis"), RATE)
        assert by_skew[0] == pytest.approx(by_bias[0], rel=1e-9)


def test_all_branches_are_exercised():
    branches = set()
    for heading in HEADINGS["three-axis"]:
        op = operating_point("three-axis", heading)
        rate, _ = alignment.true_measurements(LAT, op.heading, 0.0, 0.0, 9.81, op.earth_rate)
        branches.add(bool(alignment.natural_branch(rate)))
    assert branches == {True, False}


@pytest.mark.parametrize("law", ["ramp", "step"])
def test_sampling_rate_does_not_change_a_deterministic_result(law):
    op = operating_point("three-axis", 70.0)
    pitch, roll = tilt_cases(op)
    errors = RunErrors.zeros(4, law).with_term("gyro.in_run_bias", np.full((4, 3), 1e-7), "three-axis")
    a, b = (simulate_runs(op, pitch, roll, errors, rate) for rate in (2.0, 50.0))
    np.testing.assert_allclose(a, b, rtol=1e-9)


# --------------------------------------------------------------------------- random terms

@pytest.mark.parametrize(("configuration", "heading", "algorithm"), CASES)
def test_random_walk_sigma_matches_strict(configuration, heading, algorithm):
    op = operating_point(configuration, heading)
    options = ModelOptions(algorithm=algorithm)
    runs = 2000
    density = VALUES[term_index("gyro.random_walk")]
    pitch, roll = np.full(runs, op.max_tilt), np.full(runs, -op.max_tilt)
    errors = RunErrors.zeros(runs).with_term("gyro.random_walk", density, configuration)
    simulated = np.std(simulate_runs(op, pitch, roll, errors, RATE, run_generators(11, 0, runs),
                                     options=options))
    case = strict.Case(op.heading, op.max_tilt, -op.max_tilt)
    analytic = case_sensitivities(op, [case], options)[0, term_index("gyro.random_walk")] * density
    assert simulated == pytest.approx(analytic, rel=3 / math.sqrt(2 * runs))  # 3σ of a σ estimate


@pytest.mark.parametrize(("configuration", "heading"), CONFIG_CASES)
@pytest.mark.parametrize("term", ["gyro.quantization", "accel.quantization"])
def test_quantization_within_sampling_error_and_bound(configuration, heading, term):
    """Random initial phase: the error is −r or 1−r pulses, r = frac(true count); σ = √(r(1−r))."""
    op = operating_point(configuration, heading)
    runs = 3000
    levels = ErrorLevels(VALUES.copy()).only(term)
    errors = monte_carlo(op, levels, runs, seed=3, rate_hz=RATE)
    expected = expected_sigmas(op, levels, 60.0, fixed_end_phase=True)[term_index(term)]
    rms = math.sqrt(np.mean(errors**2))
    assert rms == pytest.approx(expected, rel=4 / math.sqrt(2 * runs))
    pulse = VALUES[term_index(term)]
    worst = sensitivities(op, ModelOptions(quantization="worst"))[term_index(term)] * pulse
    assert np.max(np.abs(errors)) <= worst * 1.01  # a pulse-count difference is at most one pulse


@pytest.mark.parametrize("algorithm", ["atan2", "arcsin-arccos"])
def test_all_terms_together_match_the_strict_expectation(algorithm):
    op = operating_point("three-axis", 30.0)
    options = ModelOptions(algorithm=algorithm)
    runs = 1500
    levels = ErrorLevels(VALUES.copy())
    errors = monte_carlo(op, levels, runs, seed=5, rate_hz=RATE, options=options)
    expected = float(np.sqrt(np.sum(expected_sigmas(op, levels, 60.0, options=options) ** 2)))
    assert abs(np.mean(errors)) < 4 * expected / math.sqrt(runs)
    assert np.std(errors) == pytest.approx(expected, rel=4 / math.sqrt(2 * runs))


# --------------------------------------------------------------------------- methodic factor

def _methodic_factor(heading, algorithm):
    """Worst ΔA·W/δ over horizontal rate errors δ of every direction, level unit."""
    op = operating_point("three-axis", heading, tilt_deg=0.0)
    directions = np.linspace(0, 2 * np.pi, 3600, endpoint=False)
    delta = 1e-4 * op.horizontal_earth_rate
    bias = delta * np.stack([np.cos(directions), np.sin(directions), 0 * directions], axis=1)
    errors = RunErrors.zeros(directions.size).with_term("gyro.bias_repeatability", bias, "three-axis")
    zero = np.zeros(directions.size)
    azimuth = simulate_runs(op, zero, zero, errors, RATE, options=ModelOptions(algorithm=algorithm))
    return np.max(np.abs(azimuth)) * op.horizontal_earth_rate / delta


@pytest.mark.parametrize("psi_deg", [0.0, 15.0, 30.0, 40.0, 44.0])
@pytest.mark.parametrize("branch_offset", [0.0, 90.0])
def test_methodic_factor_of_equation_1(psi_deg, branch_offset):
    """arcsin-arccos: worst horizontal rate error δ of any direction: ΔA·W/δ = 1/cos ψ' (eq. (1))."""
    heading = branch_offset + (psi_deg if branch_offset == 0 else -psi_deg)
    factor = _methodic_factor(heading, "arcsin-arccos")
    assert factor == pytest.approx(1 / math.cos(math.radians(psi_deg)), rel=0.01)


@pytest.mark.parametrize("heading", [0.0, 15.0, 44.0, 45.0, 100.0, -135.0])
def test_atan2_has_no_methodic_factor(heading):
    """atan2 uses both horizontal projections: ΔA = δ_⊥/W, so the worst ΔA·W/δ is 1 at every heading."""
    assert _methodic_factor(heading, "atan2") == pytest.approx(1.0, rel=1e-3)


# --------------------------------------------------------------------------- reproducibility

def test_same_seed_same_result_whatever_the_chunking():
    op = operating_point("three-axis", 30.0)
    levels = ErrorLevels(VALUES.copy())
    a = monte_carlo(op, levels, 40, seed=9, rate_hz=RATE)
    b = monte_carlo(op, levels, 40, seed=9, rate_hz=RATE, workers=1, chunk_bytes=1)
    c = monte_carlo(op, levels, 25, seed=9, rate_hz=RATE, workers=3)
    d = monte_carlo(op, levels, 40, seed=10, rate_hz=RATE)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a[:25], c)  # run i depends only on (seed, i)
    assert not np.allclose(a, d)


# --------------------------------------------------------------------------- the noise study

def test_noise_study_methods_closed_forms():
    rng = np.random.default_rng(0)
    inc = np.round(rng.normal(0.1, 1.0, (3, 4000)))
    g = _Grid(0.005, 200 * np.arange(1, 21), 200, 50, 40)
    rec = Record(inc)
    np.testing.assert_allclose(decimated_average(rec, g), raw_average(rec, g), rtol=1e-12)
    # clipping: the running-sum correction equals clipping the readings themselves
    half, out, mean = 20, inc.copy(), inc.mean(axis=1, keepdims=True)
    order = np.argpartition(inc, (half - 1, inc.shape[1] - half), axis=1)
    tails = np.concatenate([order[:, :half], order[:, -half:]], axis=1)
    np.put_along_axis(out, tails, np.broadcast_to(mean, tails.shape), axis=1)
    np.testing.assert_allclose(clipped_average(rec, g), raw_average(Record(out), g), atol=1e-12)
    m = g.index[5]
    slope, intercept = np.polyfit(np.arange(1, m + 1), inc[0, :m], 1)
    assert least_squares_rate(rec, g)[0, 5] == pytest.approx((intercept + slope * m) / g.dt)
    smooth = np.convolve(inc[0], np.ones(50) / 50, "valid")
    assert smoothed_average(rec, g)[0, 5] == pytest.approx(smooth[: m - 50 + 1].mean() / g.dt)


def test_noise_study_smoothing_beats_raw_on_readout_noise():
    op = operating_point("three-axis", 0.0, time=360.0, tilt_deg=0.0)
    config = NoiseStudyConfig(rate_hz=200.0, duration=400.0, realisations=8, chunk=8)
    (scenario,) = run_noise_study(op, 0.5 * ARCSEC, 0.0, 0.0, config, seed=1)
    assert scenario.output_amplitude == pytest.approx(0.8 * ARCSEC, rel=0.1)
    methods = {m.key: m for m in scenario.methods}
    at = 359
    raw, smooth = methods["raw"].delta[at], methods["smoothed"].delta[at]
    assert 3 < raw / smooth < math.sqrt(200) * 1.2
    np.testing.assert_allclose(methods["decimated"].errors, methods["raw"].errors, atol=1e-12)
    ready_raw = methods["raw"].readiness(scenario.times, 3 * ARCMIN)
    ready_smooth = methods["smoothed"].readiness(scenario.times, 3 * ARCMIN)
    assert ready_raw / ready_smooth > 5


# --------------------------------------------------------------------------- CLI

SPEC = """\
gyroreq: 1
name: fast test
site:
  latitude: 57 deg
  gravity: 9.81 m/s^2
alignment:
  time: 60 s
  max_tilt: 5 deg
  heading: {heading}
  configuration: {configuration}
requirement:
  azimuth: 30 arcmin
sensors:
  gyro:
    bias_repeatability: 0.01 deg/h
    in_run_bias: 0.01 deg/h
    random_walk: 0.001 deg/sqrt(h)
    quantization: 0.5 arcsec
  accel:
    bias_repeatability: 1e-3 m/s^2
    quantization: 1e-4 m/s
"""


@pytest.fixture
def spec_file(tmp_path):
    def make(heading="30 deg", configuration="three-axis"):
        path = tmp_path / f"spec_{configuration}.yaml"
        path.write_text(SPEC.format(heading=heading, configuration=configuration))
        return path
    return make


def test_simulate_json_contract(spec_file, capsys):
    code = main(["simulate", str(spec_file()), "--runs", "200", "--seed", "4", "--rate", "10",
                 "--per-term", "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 0
    assert (doc["runs"], doc["seed"], doc["rate_hz"]) == (200, 4, 10.0)
    assert set(doc["simulated"]) >= {"mean_arcmin", "sigma_arcmin", "three_sigma_arcmin", "max_abs_arcmin"}
    assert set(doc["analytic"]) >= {"rss_arcmin", "sum_arcmin"}
    assert doc["simulated"]["three_sigma_arcmin"] == pytest.approx(3 * doc["simulated"]["sigma_arcmin"])
    # one row per term the spec is about: the paper's 11 (this spec gives no optional term)
    assert [t["id"] for t in doc["terms"]] == list(load_spec(spec_file()).active_term_ids)
    terms = {t["id"]: t for t in doc["terms"]}
    assert all(t["simulated_arcmin"] is not None and t["analytic_arcmin"] is not None
               for t in terms.values())
    assert terms["gyro.scale_factor"]["simulated_arcmin"] == 0.0  # not given
    bias = terms["gyro.bias_repeatability"]
    assert bias["simulated_arcmin"] == pytest.approx(bias["expected_sigma_arcmin"], rel=0.25)
    assert doc["simulated"]["sigma_arcmin"] == pytest.approx(doc["analytic"]["expected_sigma_arcmin"],
                                                             rel=0.25)


def test_simulate_same_seed_same_json(spec_file, capsys):
    outputs = []
    for _ in range(2):
        main(["simulate", str(spec_file()), "--runs", "30", "--seed", "7", "--rate", "10",
              "--format", "json"])
        doc = json.loads(capsys.readouterr().out)
        doc.pop("run")
        outputs.append(doc)
    assert outputs[0] == outputs[1]


def test_simulate_single_axis_markdown_and_terms_null_without_per_term(spec_file, capsys):
    code = main(["simulate", str(spec_file(configuration="single-axis")), "--runs", "20",
                 "--rate", "10"])
    out = capsys.readouterr().out
    assert code == 0
    # no technology stated: "one gyro + one accelerometer", not the paper's laser-gyro "1 LG + 1 AC"
    assert "1 LG + 1 AC" not in out and "| **Simulated** |" in out
    main(["simulate", str(spec_file()), "--runs", "5", "--rate", "10", "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    assert all(t["simulated_arcmin"] is None for t in doc["terms"])


def test_simulate_noise_study_and_plot(spec_file, tmp_path, capsys):
    plot = tmp_path / "sim.png"
    code = main(["simulate", str(spec_file()), "--runs", "20", "--rate", "20", "--noise-study",
                 "--noise-records", "3", "--plot", str(plot), "-o", str(tmp_path / "sim.json")])
    doc = json.loads((tmp_path / "sim.json").read_text())
    assert code == 0 and plot.stat().st_size > 1000
    study = doc["noise_study"]
    keys = [m["key"] for m in study["scenarios"][0]["methods"]]
    assert keys == ["raw", "decimated", "clipped", "least_squares", "smoothed"]
    assert [s["label"] for s in study["scenarios"]] == ["with the spec's random walk", "read-out noise only"]
    for method in study["scenarios"][0]["methods"]:
        assert {"delta_a_arcmin", "mean_a_arcmin", "readiness_s"} <= set(method)


@pytest.mark.parametrize(("args", "field"), [
    (["--runs", "0"], "--runs"),
    (["--runs", "-3"], "--runs"),
    (["--rate", "0"], "--rate"),
    (["--rate", "-10"], "--rate"),
    (["--rate", "nan"], "--rate"),
    (["--rate", "0.01"], "--rate"),  # fewer than 2 samples in 60 s
])
def test_simulate_bad_options_exit_2_with_one_line(spec_file, capsys, args, field):
    code = main(["simulate", str(spec_file()), *args])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and field in err and "Traceback" not in err


def test_simulate_unobservable_single_axis_heading_is_an_input_error(spec_file, capsys):
    path = spec_file(heading="90 deg", configuration="single-axis")
    code = main(["simulate", str(path), "--runs", "5"])
    err = capsys.readouterr().err
    assert code == 2 and "alignment.heading" in err and str(path) in err and err.count("\n") == 1


def test_simulate_spec_api_rejects_bad_runs(spec_file):
    spec = load_spec(spec_file())
    with pytest.raises(InputError, match="runs"):
        simulate_spec(spec, 0, seed=1)
    with pytest.raises(InputError, match="rate"):
        simulate_spec(spec, 10, seed=1, rate_hz=-1.0)


def test_time_grid_rounds_to_whole_samples():
    grid = TimeGrid.for_duration(60.04, 10.0)
    assert grid.samples == 600 and grid.duration == pytest.approx(60.0)


def test_simulate_cyclone4_fails_its_requirement_and_renders_the_noise_study(cyclone4_path, capsys):
    code = main(["simulate", str(cyclone4_path), "--runs", "60", "--rate", "10", "--noise-study",
                 "--noise-records", "2"])
    out = capsys.readouterr().out
    assert code == 1  # σ ≈ 5′ > 3′ at 1σ, as the analytic budget says
    assert "**Verdict: NOT met**" in out
    assert "## LG noise study" in out and "smoothing + moving average" in out
    assert "3.11′ → 0.73′" in out
