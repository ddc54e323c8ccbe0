"""The time-domain simulator against the analytic model, term by term, for every estimator.

For each of the 14 terms, for both three-axis estimators (atan2, arcsin-arccos) and the
single-axis one, the Monte Carlo 1σ of the azimuth error of that term alone must agree
with the analytic 1σ within 4 standard errors of a sample σ (≈ 1/√(2(N−1)) relative for
N runs). The analytic 1σ is derived here, not taken from the simulator: from the strict
model's raw per-component coefficients c_k = G·P_k (:func:`gyroreq.model.strict.coefficients`)
with independent per-component draws (Var = σ²·Σ c_k², an RMS over the four tilt sign
cases the runs meet) and, for the pulse values, the exact variance r(1−r) of a pulse
count with a random initial phase (r = frac of the true count); for the gyro terms of
known closed form it is checked against that closed form too (atan2: σ_A = δ/W for any
isotropic horizontal rate error δ; arcsin branch: δ/(W cos A)).

The in-run laws are checked at the sensor: the T-average of the in-run bias is w·d
with w = ½ (ramp, exactly), 1/√3 (random walk, within the sampling error) and 1 (step,
exactly), and the random walk's value at T has σ d; rate random walk, angle and
velocity random walk likewise. Fast settings: T = 60 s at 2 Hz (the simulator samples
its Wiener processes exactly and quantises the cumulative output, so nothing but the
count of samples depends on the rate).
"""

import math
from dataclasses import replace

import numpy as np
import pytest
from conftest import EVERY_TERM_1SIGMA

from gyroreq.analyses.simulate import (
    ErrorLevels,
    RunErrors,
    TimeGrid,
    TriadErrors,
    average_output,
    cumulative_output,
    expected_sigmas,
    monte_carlo,
    run_generators,
    simulate_runs,
    true_outputs,
)
from gyroreq.model import ModelOptions, OperatingPoint, strict
from gyroreq.model.operating_point import EARTH_RATE
from gyroreq.terms import N_TERMS, TERM_IDS

DEG = math.pi / 180
DEG_PER_H = DEG / 3600
ARCSEC = DEG / 3600
LAT = 57 * DEG
T = 60.0
RATE = 2.0
HEADING = 30 * DEG  # three-axis: the arcsin branch (|cos A| > |sin A|), 15° from the switch
RUNS = 3000
W = EARTH_RATE * math.cos(LAT)

VALUES = {t: v for t, v in EVERY_TERM_1SIGMA.items()  # 1σ of each term, SI
          if not t.startswith("indexing.")}  # one position: no turn
INDEXING = {t for t in TERM_IDS if t.startswith("indexing.")}  # one position: no turn
assert set(VALUES) == set(TERM_IDS) - INDEXING
LEVELS = ErrorLevels(np.array([VALUES.get(t, 0.0) for t in TERM_IDS]))

CONFIGS = [("three-axis", "atan2"), ("three-axis", "arcsin-arccos"), ("single-axis", "arcsin-arccos")]
LAWS = ("ramp", "random_walk", "step")
W_LAW = {"ramp": 0.5, "random_walk": 1 / math.sqrt(3), "step": 1.0}
ONE_POSITION_TERMS = [t for t in TERM_IDS if t not in INDEXING]
CASES = [(cfg, alg, tid, law) for cfg, alg in CONFIGS for tid in ONE_POSITION_TERMS
         for law in (LAWS if tid.endswith(".in_run_bias") else ("ramp",))]


def operating_point(configuration):
    return OperatingPoint(latitude=LAT, alignment_time=T, max_tilt=5 * DEG, heading=HEADING,
                          configuration=configuration, gravity=9.81)


def sample_sigma_error(n):
    """Relative standard error of a sample σ of n normal values."""
    return 1 / math.sqrt(2 * (n - 1))


def tilt_cases(op, algorithm):
    """The four tilt sign cases the runs meet, on the natural (arcsin) branch for arcsin-arccos."""
    branch = "asin" if op.configuration == "three-axis" and algorithm == "arcsin-arccos" else None
    return [strict.Case(op.heading, p * op.max_tilt, r * op.max_tilt, branch)
            for p in (1, -1) for r in (1, -1)]


def analytic_sigma(op, algorithm, term, law, value):
    """1σ of the azimuth error of ``term`` alone at 1σ ``value``, from the strict coefficients."""
    options = ModelOptions(algorithm=algorithm, in_run=law)
    lin = strict.linearize(op, tilt_cases(op, algorithm), algorithm)
    c = strict.coefficients(lin, op, options, term)  # (cases, components) per unit error
    variance = c**2
    if term.endswith(".quantization"):
        truth = lin.rate if term.startswith("gyro") else lin.force
        r = np.mod(truth[:, list(lin.axes)] * T / value, 1.0)
        variance = variance * r * (1 - r)  # a count of −r or 1−r pulses: variance r(1−r)
    return value * math.sqrt(np.mean(np.sum(variance, axis=1)))


# --------------------------------------------------------------------------- the analytic side

@pytest.mark.parametrize(("term", "factor"), [
    ("gyro.bias_repeatability", 1.0),
    ("gyro.in_run_bias", 0.5),
    ("gyro.random_walk", 1 / math.sqrt(T)),
    ("gyro.rate_random_walk", math.sqrt(T / 3)),
])
@pytest.mark.parametrize("algorithm", ["atan2", "arcsin-arccos"])
def test_gyro_closed_forms(term, factor, algorithm):
    """Isotropic gyro rate errors δ: σ_A = δ/W (atan2), δ/(W cos A) (arcsin branch), any tilt."""
    op = operating_point("three-axis")
    delta = factor * VALUES[term]
    expected = delta / W / (1.0 if algorithm == "atan2" else math.cos(HEADING))
    assert analytic_sigma(op, algorithm, term, "ramp", VALUES[term]) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize(("configuration", "algorithm"), CONFIGS)
@pytest.mark.parametrize("law", LAWS)
def test_expected_sigmas_uses_the_strict_model(configuration, algorithm, law):
    """The simulator's own expectation equals the one derived here, term by term."""
    op = operating_point(configuration)
    options = ModelOptions(algorithm=algorithm, in_run=law)
    got = expected_sigmas(op, LEVELS, T, fixed_end_phase=True, options=options)
    assert got.shape == (N_TERMS,)
    want = [analytic_sigma(op, algorithm, tid, law, VALUES[tid]) if tid in VALUES else 0.0
            for tid in TERM_IDS]
    np.testing.assert_allclose(got, want, rtol=1e-9)


# --------------------------------------------------------------------------- every term, every estimator

@pytest.mark.parametrize(("configuration", "algorithm", "term", "law"), CASES)
def test_each_term_sigma_matches_the_analytic_sigma(configuration, algorithm, term, law):
    op = operating_point(configuration)
    options = ModelOptions(algorithm=algorithm, in_run=law)
    seed = 1000 + CASES.index((configuration, algorithm, term, law))  # independent draws per case
    errors = monte_carlo(op, LEVELS.only(term), RUNS, seed=seed, rate_hz=RATE, options=options)
    expected = analytic_sigma(op, algorithm, term, law, VALUES[term])
    rms = math.sqrt(np.mean(errors**2))
    assert rms / expected == pytest.approx(1.0, abs=4 * sample_sigma_error(RUNS))
    assert abs(np.mean(errors)) < 4 * expected / math.sqrt(RUNS)


def test_the_estimators_differ_where_the_model_says():
    """At A = 30° the arcsin branch carries 1/cos 30° on a gyro bias; atan2 does not."""
    op = operating_point("three-axis")
    level = LEVELS.only("gyro.bias_repeatability")
    runs = 400
    atan2, arcsin = (monte_carlo(op, level, runs, seed=3, rate_hz=RATE,
                                 options=ModelOptions(algorithm=alg)) for alg in ("atan2", "arcsin-arccos"))
    sigma = VALUES["gyro.bias_repeatability"] / W
    tol = 4 * sample_sigma_error(runs)
    assert np.std(atan2) / sigma == pytest.approx(1.0, abs=tol)
    assert np.std(arcsin) / sigma == pytest.approx(1 / math.cos(HEADING), abs=tol * 1.2)


@pytest.mark.parametrize(("configuration", "options", "same_as"), [
    ("three-axis", ModelOptions(form="paper"), "arcsin-arccos"),  # the paper's estimator
    ("single-axis", ModelOptions(algorithm="atan2"), "arcsin-arccos"),  # one gyro has only that one
    ("three-axis", ModelOptions(), "atan2"),  # the strict default
])
def test_the_estimator_simulated_is_the_one_modelled(configuration, options, same_as):
    op = operating_point(configuration)
    reference = ModelOptions(algorithm=same_as)
    a, b = (monte_carlo(op, LEVELS, 40, seed=4, rate_hz=RATE, options=o) for o in (options, reference))
    np.testing.assert_array_equal(a, b)
    np.testing.assert_allclose(expected_sigmas(op, LEVELS, T, options=options),
                               expected_sigmas(op, LEVELS, T, options=reference), rtol=1e-12)


# --------------------------------------------------------------------------- in-run laws at the sensor

def _triad(runs, law, drift):
    return replace(TriadErrors.zeros(runs, law), drift=drift)


@pytest.mark.parametrize(("law", "w"), [("ramp", 0.5), ("step", 1.0)])
def test_ramp_and_step_laws_give_their_weight_exactly(law, w):
    grid = TimeGrid.for_duration(T, RATE)
    runs = 50
    d = np.random.default_rng(1).normal(0.0, 1e-7, (runs, 3))
    truth = np.tile([3e-5, -2e-5, 5e-5], (runs, 1))
    triad = _triad(runs, law, d)
    for axis in range(3):
        mean = average_output(grid, triad, truth, axis, None)
        np.testing.assert_allclose((mean - truth[:, axis]) / d[:, axis], w, rtol=1e-6)


@pytest.mark.parametrize("rate_hz", [0.05, RATE])
def test_random_walk_law_gives_one_over_root_three(rate_hz):
    """Bias walk with σ d at T: its T-average has σ d/√3, at any rate (3 samples or 120)."""
    grid = TimeGrid.for_duration(T, rate_hz)
    runs, sigma = 8000, 1e-7
    gens = run_generators(21, 0, runs)
    truth = np.zeros((runs, 3))
    triad = _triad(runs, "random_walk", np.full((runs, 3), sigma))
    averages = np.concatenate([average_output(grid, triad, truth, axis, gens) for axis in range(3)])
    w = math.sqrt(np.mean(averages**2)) / sigma
    assert w == pytest.approx(1 / math.sqrt(3), abs=4 * sample_sigma_error(averages.size) / math.sqrt(3))
    assert abs(w - 0.5) > 0.05 and abs(w - 1.0) > 0.3  # told apart from the other two laws


@pytest.mark.parametrize("law", LAWS)
def test_in_run_weight_comes_out_of_the_azimuth(law):
    """Through the whole chain (atan2, gyro in-run alone): σ_A·W/σ_d = w of the law."""
    op = operating_point("three-axis")
    runs = 2000
    errors = monte_carlo(op, LEVELS.only("gyro.in_run_bias"), runs, seed=8, rate_hz=RATE,
                         options=ModelOptions(algorithm="atan2", in_run=law))
    w = math.sqrt(np.mean(errors**2)) * W / VALUES["gyro.in_run_bias"]
    assert w == pytest.approx(W_LAW[law], rel=4 * sample_sigma_error(runs))


def test_bias_walks_reach_their_sigma_at_T():
    """The in-run random walk has σ d at T, the rate random walk σ K√T: read off the last sample."""
    grid = TimeGrid.for_duration(T, 5.0)
    runs, d, k = 6000, 1e-7, 2e-9
    gens = run_generators(5, 0, runs)
    density = np.sqrt(d**2 / T + k**2) * np.ones(runs)
    cum = cumulative_output(grid, np.zeros(runs), np.zeros(runs), 0.0, 0.0, gens, walk_density=density)
    last = (cum[:, -1] - cum[:, -2]) / grid.dt  # ≈ b(T), off by O(dt/T) in variance
    expected = math.sqrt(d**2 + k**2 * T)
    assert np.std(last) / expected == pytest.approx(1.0, abs=4 * sample_sigma_error(runs))
    mean = cum[:, -1] / T
    assert np.std(mean) / (expected / math.sqrt(3)) == pytest.approx(1.0, abs=4 * sample_sigma_error(runs))


@pytest.mark.parametrize(("term", "sensor", "sigma_of_mean"), [
    ("gyro.random_walk", "gyro", lambda v: v / math.sqrt(T)),
    ("gyro.rate_random_walk", "gyro", lambda v: v * math.sqrt(T / 3)),
    ("accel.velocity_random_walk", "accel", lambda v: v / math.sqrt(T)),
])
def test_noise_densities_average_as_defined(term, sensor, sigma_of_mean):
    """ARW, VRW: white noise of the density, σ/√T over T; RRW: a bias Wiener process, K√(T/3)."""
    op = operating_point("three-axis")
    grid = TimeGrid.for_duration(T, RATE)
    runs = 4000
    zero = np.zeros(runs)
    rate, force = true_outputs(op, zero, zero)
    errors = RunErrors.zeros(runs).with_term(term, VALUES[term], "three-axis")
    gens = run_generators(2, 0, runs)
    triad, truth = (errors.gyro, rate) if sensor == "gyro" else (errors.accel, force)
    err = np.concatenate([average_output(grid, triad, truth, a, gens) - truth[:, a] for a in range(3)])
    assert np.std(err) / sigma_of_mean(VALUES[term]) == pytest.approx(
        1.0, abs=4 * sample_sigma_error(err.size))


@pytest.mark.parametrize("configuration", ["three-axis", "single-axis"])
def test_g_sensitivity_acts_on_the_true_specific_force(configuration):
    """k_ij: ω̃_i = ω_i + k_ij f_j; the same azimuth as a bias k_ij·f_j on axis i."""
    op = operating_point(configuration)
    pitch, roll = np.array([op.max_tilt]), np.array([-op.max_tilt])
    _, force = true_outputs(op, pitch, roll)
    components = [(i, j) for i in ((0, 1, 2) if configuration == "three-axis" else (1,)) for j in (0, 1, 2)]
    k = 1e-8
    for c, (i, j) in enumerate(components):
        value = np.zeros((1, len(components)))
        value[0, c] = k
        by_k = simulate_runs(op, pitch, roll, RunErrors.zeros(1).with_term(
            "gyro.g_sensitivity", value, configuration), RATE)
        bias = np.zeros((1, 3))
        bias[0, i] = k * force[0, j]
        axes = [0, 1, 2] if configuration == "three-axis" else [1]
        by_bias = simulate_runs(op, pitch, roll, RunErrors.zeros(1).with_term(
            "gyro.bias_repeatability", bias[:, axes], configuration), RATE)
        assert by_k[0] == pytest.approx(by_bias[0], rel=1e-9, abs=1e-15)
