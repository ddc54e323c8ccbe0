"""``simulate --per-term`` in one pass: each term alone from the pass of all terms.

:func:`gyroreq.analyses.simulate.monte_carlo_terms` evaluates every term alone on the draws
and the noise of the pass of all terms (:class:`~gyroreq.analyses.simulate.NoiseRecord`)
instead of simulating it again. Checked here:

* the runs of all terms are those of the plain :func:`monte_carlo` (same seed: the same
  numbers), whatever the chunking;
* a term without noise (the per-run draws and the pulse counts) gives the numbers of a
  simulation of that term alone at the same seed, to rounding;
* every term alone is distributed as a simulation of that term alone, the old way
  (:func:`monte_carlo` at ``levels.only(term)``, another seed, so independent runs): the
  sample σ of the two agree within 4 standard errors of their difference. The standard
  error of a sample σ of n values is σ·√((κ − 1)/(4n)) (κ = m₄/m₂², the sample kurtosis
  about the mean), the delta method on Var(s²) = (μ₄ − σ⁴)/n; for normal errors (κ = 3)
  it is σ/√(2n) ≈ σ/√(2(n − 1)). The pulse counts are not normal, hence the kurtosis. The
  means agree within 4·√(s₁²/n + s₂²/n). Cases: one position (three-axis, one gyro), the
  in-run random walk beside the rate random walk (two walks on one channel, split by
  :func:`alone_walk`), and a four-position procedure with the turntable's terms;
* the split of two walks on one channel sums back to the walk drawn.

Fast settings: T = 60 s at 10 Hz (four positions: 80 s, τ = 8 s, 2 Hz), n = 2000 runs.
"""

import math

import numpy as np
import pytest
from conftest import EVERY_TERM_1SIGMA

from gyroreq.analyses.simulate import (
    DwellSchedule,
    ErrorLevels,
    NoiseRecord,
    alone_walk,
    expected_sigmas,
    monte_carlo,
    monte_carlo_terms,
    perpendicular_walk,
    run_generators,
)
from gyroreq.model import ModelOptions, OperatingPoint
from gyroreq.model.procedure import named_procedure
from gyroreq.terms import TERM_IDS

DEG = math.pi / 180
DEG_PER_H = DEG / 3600
ARCSEC = DEG / 3600
RUNS = 2000
K_SIGMA = 4.0

VALUES = dict(EVERY_TERM_1SIGMA)  # 1σ of each term, SI
assert set(VALUES) == set(TERM_IDS)
LEVELS = ErrorLevels(np.array([VALUES[t] for t in TERM_IDS]))
NOISE = {"gyro.random_walk", "gyro.rate_random_walk", "accel.velocity_random_walk"}


def operating_point(configuration="three-axis", procedure="1", time=60.0):
    return OperatingPoint(latitude=57 * DEG, alignment_time=time, max_tilt=5 * DEG,
                          heading=30 * DEG, configuration=configuration, gravity=9.81,
                          procedure=named_procedure(procedure, 8.0))


SCENARIOS = {  # name: (operating point, rate, options)
    "three-axis": (operating_point(), 10.0, ModelOptions()),
    "one-gyro": (operating_point("single-axis"), 10.0, ModelOptions()),
    "walks-share-a-channel": (operating_point(), 10.0, ModelOptions(in_run="random_walk")),
    "four-positions": (operating_point(procedure="4", time=80.0), 2.0,
                       ModelOptions(in_run="random_walk")),
}


def active_terms(op):
    one = not op.procedure.indexed
    return [t for t in TERM_IDS if not (one and t.startswith("indexing."))]


def sigma_standard_error(values):
    """Standard error of the sample σ of ``values``: σ·√((κ − 1)/(4n)), κ the sample kurtosis."""
    d = values - values.mean()
    m2, m4 = np.mean(d**2), np.mean(d**4)
    return math.sqrt(m2) * math.sqrt(max(m4 / m2**2 - 1.0, 0.0) / (4 * values.size))


@pytest.fixture(scope="module", params=list(SCENARIOS))
def scenario(request):
    op, rate, options = SCENARIOS[request.param]
    terms = active_terms(op)
    errors, per_term = monte_carlo_terms(op, LEVELS, RUNS, 1, rate, terms, options=options)
    return request.param, op, rate, options, terms, errors, per_term


def test_all_terms_are_the_plain_run(scenario):
    _, op, rate, options, terms, errors, _ = scenario
    np.testing.assert_array_equal(errors, monte_carlo(op, LEVELS, RUNS, 1, rate, options=options))
    head, alone = monte_carlo_terms(op, LEVELS, 37, 1, rate, terms[:3], options=options,
                                    workers=1, chunk_bytes=1)  # one run per chunk
    np.testing.assert_array_equal(head, errors[:37])
    _, again = monte_carlo_terms(op, LEVELS, 37, 1, rate, terms[:3], options=options, workers=3)
    for tid in terms[:3]:
        np.testing.assert_array_equal(alone[tid], again[tid])


def test_terms_without_noise_are_the_simulation_of_the_term_alone(scenario):
    _, op, rate, options, terms, _, per_term = scenario
    for tid in terms:
        if tid in NOISE or (tid.endswith(".in_run_bias") and options.in_run == "random_walk"):
            continue  # a noise: other numbers, the same distribution (the next test)
        alone = monte_carlo(op, LEVELS.only(tid), RUNS, 1, rate, options=options)
        scale = max(float(np.std(alone)), 1e-12)
        np.testing.assert_allclose(per_term[tid], alone, rtol=0, atol=1e-8 * scale, err_msg=tid)


def test_each_term_is_distributed_as_the_term_simulated_alone(scenario):
    name, op, rate, options, terms, _, per_term = scenario
    expected = expected_sigmas(op, LEVELS, op.alignment_time if not op.procedure.indexed else
                               DwellSchedule.of(op.procedure, op.alignment_time, rate).total,
                               fixed_end_phase=True, options=options)
    checked = 0
    for tid in terms:
        new = per_term[tid]
        old = monte_carlo(op, LEVELS.only(tid), RUNS, 2, rate, options=options)  # independent runs
        floor = 1e-9 * max(float(np.max(expected)), 1e-30)  # a term that cancels: rounding only
        s_new, s_old = np.std(new, ddof=1), np.std(old, ddof=1)
        if s_new == s_old == 0.0:   # the term cancels in both (a bias the turns remove)
            assert float(np.max(np.abs(new))) == float(np.max(np.abs(old))) == 0.0, tid
            continue
        error = math.hypot(sigma_standard_error(new), sigma_standard_error(old))
        assert abs(s_new - s_old) <= K_SIGMA * error + floor, (
            f"{name} {tid}: σ {s_new:.4g} (one pass) vs {s_old:.4g} (alone), "
            f"{K_SIGMA:g}·se = {K_SIGMA * error:.3g}")
        mean_error = math.sqrt((s_new**2 + s_old**2) / RUNS)
        assert abs(new.mean() - old.mean()) <= K_SIGMA * mean_error + floor, f"{name} {tid}: mean"
        checked += s_old > floor
    assert checked >= 8  # most terms do not cancel


def test_two_walks_on_one_channel_sum_back_to_the_walk_drawn():
    """K·B₁ + D·B₂ = Q·B with Q = √(K² + D²); B₁, B₂ unit walks, uncorrelated."""
    runs, positions = 4000, 3
    rng = np.random.default_rng(0)
    record = NoiseRecord.empty(runs, positions)
    record.walk_start[:] = rng.standard_normal(record.walk_start.shape)
    record.walk_integral[:] = rng.standard_normal(record.walk_integral.shape)
    k, d = 3.0, 4.0
    record.walk_density[:] = 5.0
    record.perpendicular = (rng.standard_normal(record.walk_start.shape),
                            rng.standard_normal(record.walk_start.shape))
    b1 = alone_walk(record, 1, 0, 2, np.full(runs, k), +1.0)
    b2 = alone_walk(record, 1, 0, 2, np.full(runs, d), -1.0)
    for j in range(2):
        whole = (record.walk_start if j == 0 else record.walk_integral)[:, 1, 0, 2]
        np.testing.assert_allclose(k * b1[j] + d * b2[j], 5.0 * whole, rtol=1e-12, atol=1e-12)
        assert abs(np.corrcoef(b1[j], b2[j])[0, 1]) < 4 / math.sqrt(runs)
        assert np.std(b1[j]) == pytest.approx(1.0, rel=4 / math.sqrt(2 * runs))
    one = alone_walk(record, 1, 0, 2, np.full(runs, 5.0), +1.0)  # one walk: the record's own
    np.testing.assert_array_equal(one[0], record.walk_start[:, 1, 0, 2])


def test_perpendicular_walk_is_a_unit_wiener_process_at_the_dwells():
    """B⊥(a_p) has variance a_p (dwells and gaps); the dwell integral T_d³/3, covariance T_d²/2."""
    runs, dwell, gaps = 20000, 10.0, (4.0, 0.0)
    start, integral = perpendicular_walk(run_generators(3, 0, runs), dwell, gaps)
    assert start.shape == integral.shape == (runs, 3, 2, 3)
    tol = 4 * math.sqrt(2 / runs)
    assert np.all(start[:, 0] == 0)
    assert np.var(start[:, 1]) == pytest.approx(dwell + 4.0, rel=tol)
    assert np.var(start[:, 2]) == pytest.approx(2 * dwell + 4.0, rel=tol)
    assert np.var(integral[:, 0]) == pytest.approx(dwell**3 / 3, rel=tol)
    increment = start[:, 2] - start[:, 1]  # over dwell 1 and a gap of 0 s: ΔB of the dwell
    cov = np.mean(increment * integral[:, 1])
    assert cov == pytest.approx(dwell**2 / 2, rel=2 * tol)


def test_the_runs_streams_are_the_spawned_children_by_run_index():
    """Run i's generator is child i of SeedSequence(seed).spawn(n), whatever the chunk."""
    children = np.random.SeedSequence(5).spawn(12)
    for gen, child in zip(run_generators(5, 7, 12), children[7:], strict=True):
        reference = np.random.Generator(np.random.SFC64(child))
        np.testing.assert_array_equal(gen.random(4), reference.random(4))
