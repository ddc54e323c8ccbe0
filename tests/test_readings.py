"""The two readings of a budget, worked out from the atan2 estimator's closed form.

Level at heading A, the level-frame rate is (W cos A, −W sin A, −V) and atan2 gives
δA = −(sin A·δω_x + cos A·δω_y)/W. A bias b on each gyro therefore contributes
c = (−sin A, −cos A, 0)·b/W: the σ reading is their RSS, b/W; the bound their Σ|·|,
(|sin A| + |cos A|)·b/W. A pulse μ is a rate error μ/T per axis: σ reading RSS/√6,
bound Σ|·| (one pulse).
"""

import math

import numpy as np
import pytest

from gyroreq.analyses.budget import compute_budget
from gyroreq.inputs.spec import load_spec

ARCMIN = math.pi / 10800
DEG_H = math.radians(1) / 3600


def spec(statistic: str | None = None, heading: str = "30 deg", **requirement):
    req = {"azimuth": "3 arcmin", **requirement}
    if statistic:
        req["statistic"] = statistic
    return load_spec({
        "gyroreq": 1, "name": "readings", "site": {"latitude": "45 deg", "gravity": "9.8 m/s^2"},
        "alignment": {"time": "10 min", "max_tilt": "0 deg", "heading": heading},
        "requirement": req,
        "sensors": {"gyro": {"bias_repeatability": "0.003 deg/h", "quantization": "2 arcsec"}}})


def closed_forms(heading_deg: float):
    a = math.radians(heading_deg)
    w = 7.2921150e-5 * math.cos(math.radians(45))
    s, c = abs(math.sin(a)), abs(math.cos(a))
    b = 0.003 * DEG_H
    mu_rate = math.radians(2 / 3600) / 600
    return {"bias_sigma": b / w, "bias_bound": (s + c) * b / w,
            "q_sigma": mu_rate / w / math.sqrt(6), "q_bound": (s + c) * mu_rate / w}


@pytest.mark.parametrize("statistic", [None, "sigma", "bound"])
def test_both_readings_per_term_and_in_total(statistic):
    result = compute_budget(spec(statistic))
    f = closed_forms(30.0)
    rows = {t.id: t for t in result.terms}
    bias, q = rows["gyro.bias_repeatability"], rows["gyro.quantization"]
    assert bias.sigma_error == pytest.approx(f["bias_sigma"], rel=1e-9)
    assert bias.bound_error == pytest.approx(f["bias_bound"], rel=1e-9)
    assert q.sigma_error == pytest.approx(f["q_sigma"], rel=1e-9)
    assert q.bound_error == pytest.approx(f["q_bound"], rel=1e-9)
    assert result.sigma_rss == pytest.approx(math.hypot(f["bias_sigma"], f["q_sigma"]), rel=1e-9)
    assert result.bound_sum == pytest.approx(f["bias_bound"] + f["q_bound"], rel=1e-9)
    judged = "bound" if statistic == "bound" else "sigma"
    assert result.statistic == judged
    expected_total = result.bound_sum if judged == "bound" else result.sigma_rss
    assert result.total == pytest.approx(expected_total, rel=1e-9)


def triangles_and_normal_within(x: float, sigma: float, widths: tuple[float, float]) -> float:
    """P(|G + T₁ + T₂| ≤ x), G ~ N(0, σ²), T_k triangular on ±w_k (density (1 − |t|/w)/w): a
    Gauss–Legendre product rule on each triangle's two linear halves (exact to ~1e-12 here)."""
    nodes, weights = np.polynomial.legendre.leggauss(48)

    def rule(w):  # points and weights of the triangular density on [−w, 0] and [0, w]
        t = np.concatenate([(nodes - 1) * w / 2, (nodes + 1) * w / 2])
        return t, np.concatenate([weights, weights]) * w / 2 * (1 - np.abs(t) / w) / w

    (t1, w1), (t2, w2) = rule(widths[0]), rule(widths[1])
    v = t1[:, None] + t2[None, :]
    cdf = np.vectorize(lambda z: 0.5 * math.erfc(-z / math.sqrt(2)))
    inside = cdf((x - v) / sigma) - cdf((-x - v) / sigma)
    return float(np.sum(w1[:, None] * w2[None, :] * inside))


def test_confidence_scales_the_sigma_reading_by_the_gaussian_quantile():
    """95 % two-sided: z = 1.959964; the values are held at that level, so ΔA = z·σ.

    The probability of meeting keeps the inputs' distributions: the bias normal (1σ b/W over
    the axes), each axis' pulse count triangular on ±μ (1σ μ/√6), so ΔA = G + T_x + T_y with
    T_k on ±|c_k|·μ/(T·W), c = (sin A, cos A); not erf(X/(σ√2)) (0.99516), which would
    take the pulses as normal."""
    one = compute_budget(spec())
    at95 = compute_budget(spec(confidence="95 %", guard_band="10 %"))
    assert at95.requirement.sigma == pytest.approx(1.959964, rel=1e-6)
    assert at95.total == pytest.approx(1.959964 * one.total, rel=1e-6)
    f = closed_forms(30.0)
    a = math.radians(30)
    pulse = f["q_sigma"] * math.sqrt(6)  # μ/(T·W), the one-pulse error of the RSS over the axes
    p = triangles_and_normal_within(3 * ARCMIN, f["bias_sigma"],
                                    (math.sin(a) * pulse, math.cos(a) * pulse))
    assert at95.probability_of_meeting == pytest.approx(p, abs=1e-7)  # the lattice: ~1e-8
    assert one.probability_of_meeting == pytest.approx(p, abs=1e-7)  # the 1σ values are the same
    assert at95.meeting.method == "convolution"
    gaussian = math.erf(3 * ARCMIN / (one.sigma_rss * math.sqrt(2)))
    assert abs(p - gaussian) > 5e-5  # the difference the test resolves (9.6e-5)
    assert at95.accepted == (at95.total <= 0.9 * 3 * ARCMIN)


def test_json_names_the_reading_of_every_number(tmp_path, capsys):
    import json

    import yaml

    from gyroreq.cli import main

    path = tmp_path / "r.yaml"
    path.write_text(yaml.safe_dump(spec().raw))
    main(["report", str(path), "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    assert doc["statistic"] == "sigma" and doc["reading"] == "sigma" and doc["overrides"] == []
    f = closed_forms(30.0)
    bias = next(t for t in doc["terms"] if t["id"] == "gyro.bias_repeatability")
    assert bias["sigma_arcmin"] == pytest.approx(f["bias_sigma"] / ARCMIN, rel=1e-9)
    assert bias["bound_arcmin"] == pytest.approx(f["bias_bound"] / ARCMIN, rel=1e-9)
    assert bias["azimuth_error_arcmin"] == bias["sigma_arcmin"]  # the alias of the judged reading
    assert doc["total"]["rss_arcmin"] == doc["total"]["sigma_rss_arcmin"]
    assert doc["total"]["bound_sum_arcmin"] == pytest.approx(
        (f["bias_bound"] + f["q_bound"]) / ARCMIN, rel=1e-9)


@pytest.mark.parametrize("sigma", [1, 3])
def test_noise_enters_the_bound_as_its_rss(sigma):
    """An angle random walk N is a rate error N/√T per gyro, independent per axis: its
    components c = (−sin A, −cos A, 0)·N/(√T·W) combine by RSS in both readings, N/(√T·W) at
    A = 30° (not the Σ|·| (|sin A| + |cos A|)·N/(√T·W) = 1.366× that of a systematic term),
    at the requirement's level k: k·N/(√T·W). The bias beside it takes the worst signs."""
    raw = spec("bound", sigma=sigma).raw
    raw["sensors"]["gyro"]["random_walk"] = "0.002 deg/sqrt(h)"
    rows = {t.id: t for t in compute_budget(load_spec(raw)).terms}
    w = 7.2921150e-5 * math.cos(math.radians(45))
    n = 0.002 * math.radians(1) / 60                      # rad/√s
    rss = sigma * n / (math.sqrt(600) * w)
    arw, bias = rows["gyro.random_walk"], rows["gyro.bias_repeatability"]
    assert arw.bound_error == pytest.approx(rss, rel=1e-9)
    assert arw.sigma_error == pytest.approx(rss, rel=1e-9)
    assert bias.bound_error == pytest.approx(sigma * closed_forms(30.0)["bias_bound"], rel=1e-9)
