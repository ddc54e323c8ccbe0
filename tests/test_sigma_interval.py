"""The 95 % interval of the simulated σ (RMS about zero) on non-Gaussian errors.

The simulated errors are mixtures (tilt signs drawn per run, uniform bounds, pulse counts),
so the interval must hold without a Gaussian shape (docs/model.md, "Simulation"). Coverage is
a binomial estimate: over R replications the fraction of intervals that hold the true RMS has
a standard error √(0.95·0.05/R) at 95 % (0.69 % for R = 1000, 1.54 % for R = 200); the tests
allow 3 of those, two-sided. The χ² interval of Gaussian errors is computed here, from
scipy, to show that it fails the same test (it covers 82 % on the tilt-sign mixture).

Populations, with their true RMS derived here:

* tilt-sign mixture: x = g·(cos A ± sin A), g ~ N(0, 1), the sign drawn per run (the two
  pitch/roll sign cases of a bias seen through the tilt at heading A = 30°):
  E x² = ((c + s)² + (c − s)²)/2 = 1, kurtosis 3·(1 + sin² 2A) = 5.25;
* sign mixture: x = ±1 + 0.2·g: E x² = 1.04, kurtosis ≈ 1.1 (platykurtic);
* uniform on (−1, 1): E x² = 1/3, kurtosis 1.8.
"""

import math

import numpy as np
import pytest
from scipy.stats import chi2

from gyroreq.analyses import confidence

Z95 = 1.959964
A = math.radians(30)


def tilt_mixture(rng, shape):
    sign = np.where(rng.random(shape) < 0.5, 1.0, -1.0)
    return rng.normal(size=shape) * (math.cos(A) + sign * math.sin(A))


def sign_mixture(rng, shape):
    return np.where(rng.random(shape) < 0.5, 1.0, -1.0) + 0.2 * rng.normal(size=shape)


def uniform(rng, shape):
    return rng.uniform(-1.0, 1.0, shape)


POPULATIONS = {"tilt-sign mixture": (tilt_mixture, 1.0),
               "sign mixture": (sign_mixture, math.sqrt(1.04)),
               "uniform": (uniform, math.sqrt(1 / 3))}


def gaussian_chi2(x):
    """The χ² interval of Gaussian errors (what the simulator reported before)."""
    n, rms = x.size, math.sqrt(np.mean(x**2))
    return rms * math.sqrt(n / chi2.ppf(0.975, n)), rms * math.sqrt(n / chi2.ppf(0.025, n))


def coverage(intervals, truth):
    return float(np.mean([lo <= truth <= hi for lo, hi in intervals]))


@pytest.mark.parametrize("name", POPULATIONS)
def test_sigma_interval_covers_95_percent_on_non_gaussian_populations(name):
    draw, truth = POPULATIONS[name]
    reps, n = 1000, 50
    tolerance = 3 * math.sqrt(0.95 * 0.05 / reps)  # 3 binomial standard errors: 2.1 %
    samples = draw(np.random.default_rng(7), (reps, n))
    covered = coverage([(iv.low, iv.high) for iv in map(confidence.sigma_interval, samples)], truth)
    assert abs(covered - 0.95) <= tolerance, covered
    old = coverage([gaussian_chi2(x) for x in samples], truth)
    assert abs(old - 0.95) > tolerance  # 0.81, 1.00, 1.00: the χ² interval fails this test


def test_sigma_interval_covers_95_percent_on_the_simulator_with_tilt_signs_drawn_per_run():
    """200 seeds × 50 runs of an indexed three-axis spec (2 positions, 5° tilt at heading 30°)
    dominated by the z-gyro bias, which reaches the heading through the tilt (all three gyros
    levelled, vertical_rate: measured): |c| differs by
    the pitch/roll signs drawn per run, the errors' kurtosis is 5.2. The truth is the strict
    model's expected σ (the analytic path, not the simulator); the pooled RMS of the 10 000
    runs agrees with it within its standard error √((k − 1)/(4·10000)) = 1 % (checked at 4)."""
    from gyroreq.analyses.simulate import simulate_spec
    from gyroreq.inputs.spec import load_spec

    spec = load_spec({
        "gyroreq": 1, "name": "indexed three-axis, tilt-sign mixture",
        "site": {"latitude": "45 deg", "gravity": "9.81 m/s^2"},
        "alignment": {"time": "80 s", "max_tilt": "5 deg", "heading": "30 deg",
                      "configuration": "three-axis", "positions": 2, "index_time": "8 s",
                      "vertical_rate": "measured"},
        "requirement": {"azimuth": "3 arcmin"},
        "sensors": {"gyro": {"bias_repeatability": "1 deg/h", "quantization": "1 arcsec"},
                    "accel": {"bias_repeatability": {"value": 1e-4, "unit": "m/s^2",
                                                     "sigma": "bound"}}}})
    seeds, n = 200, 50
    sims = [simulate_spec(spec, n, seed, 2.0, workers=1) for seed in range(seeds)]
    truth = sims[0].expected_total
    errors = np.array([s.errors for s in sims])
    k = confidence.kurtosis_about_zero(errors)
    assert k > 4.5
    pooled = math.sqrt(np.mean(errors**2))
    assert abs(pooled / truth - 1) <= 4 * math.sqrt((k - 1) / (4 * errors.size))
    tolerance = 3 * math.sqrt(0.95 * 0.05 / seeds)  # 4.6 %
    covered = coverage([(s.sigma_interval.low, s.sigma_interval.high) for s in sims], truth)
    assert abs(covered - 0.95) <= tolerance, covered  # measured 0.935
    old = coverage([gaussian_chi2(e) for e in errors], truth)
    assert old < 0.95 - tolerance, old  # measured 0.82


def test_sigma_interval_half_width_is_the_delta_method_one_for_many_runs():
    """For large n the interval tends to σ̂·(1 ± z·√((k − 1)/(4n))) (k the kurtosis, 5.25
    here): the width runs_to_decide assumes. With n = 20 000 the skewness correction is
    below 1 % of the half-width and the bootstrap's quantiles are known to ~3 %."""
    n = 20_000
    x = tilt_mixture(np.random.default_rng(3), n)
    iv = confidence.sigma_interval(x)
    k = confidence.kurtosis_about_zero(x)
    assert k == pytest.approx(5.25, rel=0.1)
    half = (iv.high - iv.low) / (2 * iv.estimate)
    assert half == pytest.approx(Z95 * math.sqrt((k - 1) / (4 * n)), rel=0.06)
    # 1.46 times as wide as the χ² interval: √((5.25 − 1)/2)
    lo, hi = gaussian_chi2(x)
    assert (iv.high - iv.low) / (hi - lo) == pytest.approx(math.sqrt((k - 1) / 2), rel=0.06)


def test_runs_to_decide_grows_with_the_kurtosis():
    """n ≈ (z·est·√((k − 1)/4)/gap)²: kurtosis 5.25 needs (5.25 − 1)/2 = 2.125 times the runs
    of Gaussian errors."""
    gaussian = confidence.runs_to_decide(1.05, 1.0)
    heavy = confidence.runs_to_decide(1.05, 1.0, kurtosis=5.25)
    assert heavy == math.ceil((Z95 * 1.05 * math.sqrt(4.25 / 4) / 0.05) ** 2)
    assert heavy / gaussian == pytest.approx(2.125, rel=0.01)  # both rounded up to whole runs
    assert confidence.runs_to_decide(1.05, 1.0, kurtosis=math.nan) == gaussian


def test_few_runs_are_never_narrower_than_the_chi_square_interval():
    """Below 30 runs the sample kurtosis is unsure (five runs of similar size look uniform):
    the interval holds the χ² one. Five such errors (from a Gaussian) would otherwise give a
    bootstrap-t interval narrower than χ²."""
    x = np.array([-1.09, -0.57, 1.15, 1.16, 1.23])
    iv = confidence.sigma_interval(x)
    lo, hi = gaussian_chi2(x)
    assert iv.low <= lo * (1 + 1e-12) and iv.high >= hi * (1 - 1e-12)
    assert confidence.sigma_interval_method(29) == "bootstrap_t_or_chi2"
    assert confidence.sigma_interval_method(30) == "bootstrap_t"


def test_sigma_interval_edge_cases_and_determinism():
    assert confidence.sigma_interval(np.zeros(10)) == confidence.Interval(0.0, 0.0, 0.0)
    one = confidence.sigma_interval(np.array([2.0]))
    assert one.estimate == 2.0 and one.low == 0.0 and one.high == math.inf
    three = confidence.sigma_interval(np.array([0.3, -1.0, 2.0]))
    assert three.low == 0.0 and three.high == math.inf  # 11 % of resamples show no spread
    x = tilt_mixture(np.random.default_rng(11), 200)
    assert confidence.sigma_interval(x) == confidence.sigma_interval(x.copy())
    tiny = confidence.sigma_interval(x * 1e-90)  # x⁴ would underflow unscaled
    assert tiny.low / 1e-90 == pytest.approx(confidence.sigma_interval(x).low, rel=1e-12)


def test_the_documents_name_the_interval_method(tmp_path, capsys):
    """JSON ``simulated.sigma_ci95_method``; Markdown and HTML say it in words; an HTML verdict
    that the interval leaves open is 'undecided', not 'not met'."""
    import json

    import yaml

    from gyroreq.cli import main

    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump({
        "gyroreq": 1, "name": "interval method", "site": {"latitude": "45 deg"},
        "alignment": {"time": "1 min", "max_tilt": "0 deg", "heading": "0 deg"},
        "requirement": {"azimuth": "3.3 arcmin"},       # the 1σ is 3.23′: undecided at 40 runs
        "sensors": {"gyro": {"bias_repeatability": "0.01 deg/h"}}}), encoding="utf-8")
    for runs, method in ((40, "bootstrap_t"), (10, "bootstrap_t_or_chi2")):
        common = ["simulate", str(path), "--runs", str(runs), "--rate", "2", "--no-progress"]
        main([*common, "--format", "json"])
        doc = json.loads(capsys.readouterr().out)
        assert doc["simulated"]["sigma_ci95_method"] == method
        assert doc["requirement"]["verdict"] == "undecided"
        for fmt in ("md", "html"):
            out = tmp_path / f"sim.{fmt}"
            main([*common, "-o", str(out)])
            text = out.read_text(encoding="utf-8")
            assert "bootstrap-t intervals over the runs" in text, fmt
            assert ("widened to at least the χ² interval" in text) == (method != "bootstrap_t"), fmt
            assert "undecided" in text, fmt
