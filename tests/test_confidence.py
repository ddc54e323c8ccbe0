"""Sampling statistics of the Monte Carlo: interval coverage, verdicts, runs to decide.

Coverage is itself a binomial estimate: over R repetitions the fraction of 95 % intervals
that contain the truth has a standard error √(0.95·0.05/R); the tests allow 4 of those.
"""

import json
import math

import numpy as np
import pytest
import yaml

from gyroreq.analyses import confidence
from gyroreq.cli import main

REPS = 400
COVERAGE_TOL = 4 * math.sqrt(0.95 * 0.05 / REPS)  # ≈ 0.044


def test_sigma_interval_covers_the_true_sigma_95_percent_of_the_time():
    rng = np.random.default_rng(1)
    hits = 0
    for _ in range(REPS):
        x = rng.normal(0.0, 2.0, 20)
        iv = confidence.sigma_interval(x)
        hits += iv.low <= 2.0 <= iv.high
    assert abs(hits / REPS - 0.95) <= COVERAGE_TOL


def test_quantile_interval_covers_the_true_quantile_at_least_95_percent_of_the_time():
    """|N(0, 1)| has its 95 % quantile at 1.959964 (the two-sided normal quantile)."""
    rng = np.random.default_rng(2)
    truth = 1.959964
    hits = 0
    for _ in range(REPS):
        iv = confidence.quantile_interval(rng.normal(size=300), 0.95)
        hits += iv.low <= truth <= iv.high
    # order-statistic intervals are conservative (discrete ranks): at least 95 % less the tolerance
    assert hits / REPS >= 0.95 - COVERAGE_TOL


def test_quantile_interval_has_no_upper_end_with_too_few_runs():
    iv = confidence.quantile_interval(np.array([0.1, -0.3, 0.2]), 0.95)
    assert iv.high == math.inf and iv.low >= 0


@pytest.mark.parametrize(("low", "high", "expected"), [
    (0.5, 0.9, "met"), (1.1, 1.5, "not_met"), (0.9, 1.1, "undecided"), (1.0, 1.0, "met")])
def test_verdict_needs_the_whole_interval(low, high, expected):
    assert confidence.verdict(confidence.Interval((low + high) / 2, low, high), 1.0) == expected


def test_runs_to_decide_from_the_chi_square_half_width():
    # half-width ≈ 1.96/√(2n) relative; 5 % above the requirement needs n ≈ (1.96·1.05/(√2·0.05))²
    n = confidence.runs_to_decide(1.05, 1.0)
    assert n == math.ceil((1.959964 * 1.05 / (math.sqrt(2) * 0.05)) ** 2)
    assert confidence.runs_to_decide(1.0, 1.0) is None


# ----------------------------------------------------------------- simulate verdicts

def failing_by(tmp_path, fraction: float):
    """A gyro-bias-only spec whose requirement is its analytic 1σ divided by (1 + fraction)."""
    bias_deg_h = 0.01
    lat = math.radians(45)
    w_deg_h = 7.2921150e-5 * math.cos(lat) * 180 / math.pi * 3600
    # level, heading 0: only the East (y) gyro bias turns the heading, ΔA = b/W (atan2)
    sigma_arcmin = bias_deg_h / w_deg_h * 10800 / math.pi
    spec = {"gyroreq": 1, "name": "fails by 5 %", "site": {"latitude": "45 deg"},
            "alignment": {"time": "1 min", "max_tilt": "0 deg", "heading": "0 deg"},
            "requirement": {"azimuth": f"{sigma_arcmin / (1 + fraction)} arcmin"},
            "sensors": {"gyro": {"bias_repeatability": f"{bias_deg_h} deg/h"}}}
    path = tmp_path / "fails.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


@pytest.mark.parametrize("runs", [1, 3, 5])
def test_few_runs_never_decide_a_spec_that_fails_by_five_percent(tmp_path, capsys, runs):
    path = failing_by(tmp_path, 0.05)
    verdicts = set()
    for seed in range(8):
        code = main(["simulate", str(path), "--runs", str(runs), "--seed", str(seed), "--rate", "2",
                     "--no-progress", "--format", "json"])
        doc = json.loads(capsys.readouterr().out)
        verdicts.add(doc["requirement"]["verdict"])
        assert code == 1  # undecided is not a pass
        if doc["requirement"]["verdict"] == "undecided":
            assert doc["requirement"]["runs_to_decide"] > runs
    assert verdicts == {"undecided"}


def test_many_runs_find_a_spec_that_fails_by_five_percent_not_met(tmp_path, capsys):
    """4000 runs of Gaussian errors: the interval of σ is about ±3.1 % (z/√(2n)), so 5 % above is
    outside it."""
    path = failing_by(tmp_path, 0.05)
    code = main(["simulate", str(path), "--runs", "4000", "--seed", "1", "--rate", "2", "--no-progress",
                 "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 1 and doc["requirement"]["verdict"] == "not_met"
    low, high = doc["simulated"]["sigma_ci95_arcmin"]
    assert low > doc["requirement"]["azimuth_arcmin"]
    assert low <= doc["simulated"]["rms_arcmin"] <= high
