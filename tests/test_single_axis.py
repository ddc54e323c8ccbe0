"""The paper's single-gyro variant: one LG + one AC give an azimuth error close to three LGs."""

import copy
import math

import numpy as np
import pytest
import yaml
from conftest import ROOT

import gyroreq
from gyroreq.analyses.budget import compute_budget
from gyroreq.model import alignment as alg
from gyroreq.number_format import ARCMIN
from gyroreq.terms import TERM_IDS

SPEC = ROOT / "specs" / "single-axis.yaml"
X, Y, Z = 0, 1, 2


def finite_difference_rss(spec):
    """The budget's RSS (rad) rebuilt without :mod:`gyroreq.model.strict`.

    Central differences of the package's alignment algorithm give ∂A/∂ω̃ and ∂A/∂f̃ at
    each tilt sign case of the spec's (given) heading; each term's coefficient follows
    docs/model.md (bias G_k, in-run ½G_k, scale factor G_k·t_k, skew i→j G_i·t_j for all
    six skews (three-axis) or y→x, y→z (one gyro), summed in magnitude over the axes;
    quantisation Σ|G|/T (the default ``worst`` rule), random walk RSS(G)/√T); the worst
    case over the tilt cases times the value, then the RSS over the terms. The three-axis
    case is the spec's estimator (arcsin-arccos here, set by the test).
    """
    op = spec.op
    single = op.configuration == "single-axis"
    axes = [Y] if single else [X, Y, Z]
    six = [(i, j) for i in (X, Y, Z) for j in (X, Y, Z) if i != j]
    skews = {"gyro": [(Y, X), (Y, Z)] if single else six,
             "accel": [(Y, X), (Y, Z)] if single else six}
    time = op.alignment_time
    worst = dict.fromkeys(TERM_IDS, 0.0)

    def combine(c):  # the spec's axes rule: Σ|c| (worst) or RSS
        return float(np.sum(np.abs(c)) if spec.options.axes == "worst" else np.sqrt(np.sum(c**2)))
    for pitch in (op.max_tilt, -op.max_tilt):
        for roll in (op.max_tilt, -op.max_tilt):
            rate, force = alg.true_measurements(op.latitude, op.heading, pitch, roll, op.gravity,
                                                op.earth_rate)
            truth_az = (alg.sensing_axis_azimuth(op.heading, pitch, roll) if single else op.heading)

            def azimuth(r, f, truth_az=truth_az):
                if single:
                    return float(alg.azimuth_single_axis(r[Y], f[Y], op.gravity, op.horizontal_earth_rate,
                                                         op.vertical_earth_rate, truth_az >= 0))
                return float(alg.azimuth_three_axis(r, f, op.gravity, op.horizontal_earth_rate,
                                                    algorithm=spec.options.algorithm))

            truths = {"gyro": rate, "accel": force}
            steps = {"gyro": 1e-6 * op.horizontal_earth_rate, "accel": 1e-6 * op.gravity}
            for sensor, truth in truths.items():
                h = steps[sensor]
                grad = np.zeros(3)
                for k in range(3):
                    e = h * np.eye(3)[k]
                    plus = (rate + e, force) if sensor == "gyro" else (rate, force + e)
                    minus = (rate - e, force) if sensor == "gyro" else (rate, force - e)
                    grad[k] = (azimuth(*plus) - azimuth(*minus)) / (2 * h)
                g = grad[axes]
                coefficient = {
                    "bias_repeatability": combine(g),
                    "in_run_bias": 0.5 * combine(g),
                    "scale_factor": combine(g * truth[axes]),
                    "misalignment": combine(np.array([grad[i] * truth[j] for i, j in skews[sensor]])),
                    "quantization": (math.sqrt(np.sum(g**2)) / (math.sqrt(6) * time)
                                     if spec.options.quantization == "sigma" else np.sum(np.abs(g)) / time),
                    "random_walk": math.sqrt(np.sum(g**2)) / math.sqrt(time),
                }
                for kind, c in coefficient.items():
                    tid = f"{sensor}.{kind}"
                    if tid in worst:
                        worst[tid] = max(worst[tid], c)
    values = dict(zip(TERM_IDS, spec.values_si(), strict=True))
    return math.sqrt(sum((worst[tid] * values[tid]) ** 2 for tid in TERM_IDS))


def test_single_axis_is_close_to_three_axis():
    single = gyroreq.load_spec(SPEC)
    raw = copy.deepcopy(single.raw)
    raw["alignment"]["configuration"] = "three-axis"
    raw["alignment"]["algorithm"] = "arcsin-arccos"  # the single gyro's estimator, on three
    three = gyroreq.load_spec(raw)
    s, t = compute_budget(single), compute_budget(three)
    # one gyro: only its own bias enters; three gyros: the y and z biases both leak (cos θ + sin θ)
    assert s.rss / ARCMIN == pytest.approx(finite_difference_rss(single) / ARCMIN, abs=0.01)
    assert t.rss / ARCMIN == pytest.approx(finite_difference_rss(three) / ARCMIN, abs=0.01)
    # σ reading: the y and z gyro biases of three gyros add as √(cos²θ + sin²θ) = 1, as one gyro
    assert 0.95 < s.rss / t.rss < 1.05


def test_single_axis_spec_checks_clean(capsys):
    from gyroreq.cli import main

    assert main(["check", str(SPEC)]) == 0


def test_single_axis_simulation_agrees_with_the_strict_expectation(capsys):
    import json

    from gyroreq.cli import main

    main(["simulate", str(SPEC), "--runs", "400", "--seed", "3", "--no-progress", "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    sigma, expected = doc["simulated"]["sigma_arcmin"], doc["analytic"]["expected_sigma_arcmin"]
    assert sigma == pytest.approx(expected, rel=0.1)  # 400 runs: σ known to ≈ 3.5 %
    assert yaml.safe_load(SPEC.read_text())["alignment"]["configuration"] == "single-axis"
