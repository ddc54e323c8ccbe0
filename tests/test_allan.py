"""`gyroreq allan`: Allan-deviation fit of a sensor log → datasheet.

Synthetic logs with known coefficients, generated here:

* N (angle random walk): white rate noise, per-sample SD N/√τ0.
* B (bias instability): flicker rate noise as a sum of first-order Gauss-Markov (AR(1))
  processes with correlation times spaced by √10 from 0.3 s to 10⁷ s, each of variance
  B²·ln(√10)/π and started from its stationary distribution. Their summed spectrum is
  ≈ B²/(2πf) (two-sided) between the extreme correlation times, so the ADEV is ≈ 0.6643·B
  there, with a ripple; it is only approximately flicker.
* K (rate random walk): a cumulated white sequence, per-step SD K·√τ0.
* Q (quantisation, increment logs): white noise of SD Q on the cumulative angle (the
  IEEE Annex C model of quantisation noise, σ = √3·Q/τ).

What the generator "really has": the exact Allan variance of this discrete process is
known in closed form (:func:`theory_avar`: white and random-walk terms exactly, each
AR(1) from its autocovariance). Fitting that exact curve with the same code gives the
generator's *effective* coefficients, the truth the fit of a sample must recover. For the
main log they differ from the nominal values by −0.13 % (N), −0.45 % (B), +0.65 % (K):
asserted below (0.5 %, 2 %, 2 %).

Sampling error (Monte Carlo of 60 logs like the main one, seeds 100-159, this generator and
this fit): the fitted/effective ratio has mean 0.9994, 1.003, 0.981 and SD 0.15 % (N), 1.35 %
(B), 5.7 % (K); the mean half-width of the bootstrap's 68.3 % interval is 0.09 %, 1.15 %,
6.8 % (N's stated interval adds its model-error allowance, 0.69 % here, and is ±0.69 %);
those intervals covered the truth in 57 % (N's bootstrap part; 100 % with the allowance),
60 %, 78 % of the logs and the 99.73 % (3σ-equivalent) intervals in 100 %. (The χ²
intervals the fit gave before: 0.09 %, 1.3 %, 6.0 %, covering 58 %, 65 %, 75 %.) So the
tests ask for the truth inside the 99.73 % interval (a stated multiple of 3σ) and for the
bootstrap's 68.3 % half-width to be within a factor 2 of the Monte Carlo SD (an interval
that is right, not merely wide). Coverage within binomial error: tests/test_allan_intervals.py.
"""

from __future__ import annotations

import html
import importlib.util
import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import ROOT, one_line
from scipy.signal import lfilter

from gyroreq.analyses.allan import (
    MIN_SAMPLES,
    AllanCurve,
    allan_curve,
    allan_mask,
    analyse_log,
    fit_curve,
)
from gyroreq.cli import main
from gyroreq.inputs.datasheet import load_datasheet
from gyroreq.inputs.spec import load_spec
from gyroreq.solve.inverse import compute_allocation

DEG = math.pi / 180
DEG_H = DEG / 3600
ARW = DEG / 60  # 1 deg/sqrt(h) in rad/sqrt(s)
RRW = DEG_H / 60  # 1 deg/h/sqrt(h) in rad/s^1.5
ARCSEC = DEG / 3600

FS = 4.0
N_SAMPLES = 2 ** 20  # 72.8 h at 4 Hz
TRUE = {"N": 0.02 * ARW, "B": 0.3 * DEG_H, "K": 1.0 * RRW}
MC_SD = {"N": 0.0015, "B": 0.0135, "K": 0.057}
"""Relative SD of the fitted value over 60 Monte Carlo logs like the main one."""
NOMINAL_TOLERANCE = {"N": 0.005, "B": 0.02, "K": 0.02}
THREE_SIGMA = 0.9973

HAVE_ALLANTOOLS = importlib.util.find_spec("allantools") is not None


@pytest.fixture(autouse=True)
def _needs_allantools(request: pytest.FixtureRequest) -> None:
    """Every test needs allantools (the optional extra) except the one for its absence."""
    if not HAVE_ALLANTOOLS and "missing_allantools" not in request.node.name:
        pytest.skip("allantools is not installed (the 'allan' extra)")


# --------------------------------------------------------------------------- generator

def flicker_processes(B: float, fs: float, tc_min: float, tc_max: float = 1e7) -> tuple[np.ndarray, float]:
    """Correlation times (√10 apart) and the common variance of the AR(1) sum for B."""
    ratio = math.sqrt(10.0)
    count = math.ceil(math.log(tc_max / tc_min) / math.log(ratio)) + 1
    return tc_min * ratio ** np.arange(count), B ** 2 * math.log(ratio) / math.pi


def synthetic_rate(n: int, fs: float, N: float, B: float, K: float, seed: int,
                   tc_min: float = 0.3) -> np.ndarray:
    """Rate samples (SI) of white (N) + AR(1)-sum flicker (B) + random-walk (K) noise."""
    rng = np.random.default_rng(seed)
    dt = 1.0 / fs
    rate = rng.standard_normal(n) * (N / math.sqrt(dt))
    if B > 0:
        tcs, var = flicker_processes(B, fs, tc_min)
        for tc in tcs:
            phi = math.exp(-dt / tc)
            start = rng.standard_normal() * math.sqrt(var)
            rate += lfilter([math.sqrt(var * (1 - phi ** 2))], [1.0, -phi], rng.standard_normal(n),
                            zi=[phi * start])[0]
    if K > 0:
        rate += np.cumsum(rng.standard_normal(n)) * (K * math.sqrt(dt))
    return rate


def _ar1_sum(m: np.ndarray, phi: float) -> np.ndarray:
    """Σ_{|k|<m} (m − |k|)·φ^|k|, in a form that keeps its precision for φ → 1."""
    a = -math.log(phi)
    one_minus = -math.expm1(-a)
    return m + 2 * phi * (m * one_minus + np.expm1(-m * a)) / one_minus ** 2


def theory_avar(tau: np.ndarray, fs: float, N: float, B: float, K: float, Q: float = 0.0,
                tc_min: float = 0.3) -> np.ndarray:
    """The exact Allan variance of :func:`synthetic_rate` (plus white angle noise Q).

    White: N²/τ. Random walk of the rate samples: K²(τ/3 + τ0²/(6τ)). An AR(1) of variance
    v: v·(4S(m) − S(2m))/(2m²) with S(m) = Σ_{|k|<m}(m − |k|)φ^|k| (the variance of a
    difference of adjacent m-averages of a stationary sequence). White angle noise: 3Q²/τ².
    """
    dt = 1.0 / fs
    m = np.round(tau * fs)
    avar = N ** 2 / tau + K ** 2 * (tau / 3 + dt ** 2 / (6 * tau)) + 3 * Q ** 2 / tau ** 2
    if B > 0:
        tcs, var = flicker_processes(B, fs, tc_min)
        for tc in tcs:
            phi = math.exp(-dt / tc)
            avar = avar + var * (4 * _ar1_sum(m, phi) - _ar1_sum(2 * m, phi)) / (2 * m ** 2)
    return avar


def effective(curve: AllanCurve, avar: np.ndarray) -> dict[str, float]:
    """The generator's coefficients: the same fit applied to its exact ADEV."""
    exact = AllanCurve(tau=curve.tau, adev=np.sqrt(avar), m=curve.m, n_phase=curve.n_phase,
                       rate_hz=curve.rate_hz)
    fit = fit_curve(exact)
    return {name: c.value for name, c in fit.coefficients.items() if c.fitted}


# --------------------------------------------------------------------------- fixtures

@pytest.fixture(scope="module")
def main_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The main synthetic log: one column of rates in deg/s, .npy."""
    rate = synthetic_rate(N_SAMPLES, FS, seed=1, **TRUE)
    path = tmp_path_factory.mktemp("allan") / "gyro.npy"
    np.save(path, rate / DEG)
    return path


@pytest.fixture(scope="module")
def main_analysis(main_log: Path):
    if not HAVE_ALLANTOOLS:  # module fixtures come before the autouse skip
        pytest.skip("allantools is not installed (the 'allan' extra)")
    return analyse_log(main_log, FS, unit="deg/s")


@pytest.fixture(scope="module")
def main_truth(main_analysis) -> dict[str, float]:
    curve = main_analysis.fits["x"].curve
    return effective(curve, theory_avar(curve.tau, FS, **TRUE))


@pytest.fixture(scope="module")
def main_cli(main_log: Path) -> dict[str, Path]:
    if not HAVE_ALLANTOOLS:
        pytest.skip("allantools is not installed (the 'allan' extra)")
    out = main_log.parent
    files = {"yaml": out / "gyro.yaml", "html": out / "gyro.html", "png": out / "gyro.png"}
    rc = main(["allan", str(main_log), "--rate", str(FS), "--unit", "deg/s", "-o", str(files["yaml"]),
               "--html", str(files["html"]), "--png", str(files["png"]), "--date", "2024-01-02",
               "--mask", str(ROOT / "specs" / "balanced.yaml")])
    assert rc == 1  # a 0.3 deg/h gyro against navigation-grade tolerances: the mask is not met
    return files


# --------------------------------------------------------------------------- recovery

def test_generator_effective_coefficients_are_the_nominal_ones(main_truth):
    """The AR(1)-sum flicker is only approximately 1/f: the B it really has is within 2 %."""
    for name, tol in NOMINAL_TOLERANCE.items():
        assert main_truth[name] == pytest.approx(TRUE[name], rel=tol), name
    assert "Q" not in main_truth  # no quantisation in a rate log


@pytest.mark.parametrize("name", ["N", "B", "K"])
def test_fit_recovers_the_truth_within_its_interval(main_analysis, main_truth, name):
    coef = main_analysis.fits["x"].coefficients[name]
    lo, hi = coef.interval(THREE_SIGMA)
    assert lo <= main_truth[name] <= hi, (name, lo, main_truth[name], hi)
    lo1, hi1 = coef.sampling  # the bootstrap's interval, before N's model-error allowance
    assert lo1 < coef.value < hi1
    lo, hi = coef.interval()
    assert lo <= lo1 and hi1 <= hi and (coef.allowance > 0) == (name == "N")
    half_width = (hi1 - lo1) / 2 / coef.value
    if name == "N":
        # The bootstrap alone (0.074 % here, 0.09 % on average) is narrower than N's scatter
        # over the Monte Carlo (0.15 %): this generator's flicker, AR(1) from 0.3 s, is not
        # flat at the first octaves. The stated interval, with the allowance, is wider than that.
        stated = (hi - lo) / 2 / coef.value
        assert MC_SD[name] <= stated <= 2 * (coef.allowance + MC_SD[name]), (name, stated)
    else:
        assert 0.5 * MC_SD[name] <= half_width <= 2 * MC_SD[name], (name, half_width)


def test_quantisation_is_not_reported_when_absent(main_analysis):
    fit = main_analysis.fits["x"]
    assert not fit.coefficients["Q"].fitted
    cq, sd = fit.q_test
    assert cq <= 2 * sd


def test_increment_log_recovers_q(tmp_path):
    """An increment log (deg per sample) with white angle noise Q: Q, N and B recovered.

    100 Hz, 2^18 samples; N = 0.1 deg/√h, B = 5 deg/h, Q = 2″. Monte Carlo (40 logs):
    fitted/effective SD 0.16 % (Q), 0.69 % (N), 3.6 % (B); 68.3 % intervals covered the
    truth in 72 %, 68 %, 65 %, the 99.73 % intervals in 100 % (in 97 % for N in an earlier
    run of 40 other logs).
    """
    fs, n = 100.0, 2 ** 18
    true = {"N": 0.1 * ARW, "B": 5 * DEG_H, "K": 0.0}
    q = 2 * ARCSEC
    rate = synthetic_rate(n, fs, seed=7, tc_min=0.03, **true)
    rng = np.random.default_rng(8)
    angle = np.concatenate([[0.0], np.cumsum(rate) / fs]) + rng.standard_normal(n + 1) * q
    path = tmp_path / "increments.csv"
    np.savetxt(path, np.diff(angle) / DEG, fmt="%.12e")
    analysis = analyse_log(path, fs, kind="increment", unit="deg")
    fit = analysis.fits["x"]
    exact = theory_avar(fit.curve.tau, fs, Q=q, tc_min=0.03, **true)
    truth = effective(fit.curve, exact)
    assert truth["Q"] == pytest.approx(q, rel=0.01)
    for name in ("Q", "N", "B"):
        lo, hi = fit.coefficients[name].interval(THREE_SIGMA)
        assert lo <= truth[name] <= hi, (name, lo, truth[name], hi)
    document = yaml.safe_load(_cli_yaml(tmp_path, path, "--rate", "100", "--kind", "increment",
                                       "--unit", "deg"))
    q_entry = document["sensors"]["gyro"]["quantization"]
    assert q_entry["unit"] == "arcsec" and q_entry["value"] == pytest.approx(2.0, rel=0.01)
    assert q_entry["kind"] == "allan_q" and q_entry["statistic"] == "fitted"
    lo, hi = q_entry["fit"]["interval"]
    assert lo <= q_entry["value"] <= hi
    # The pulse value the model uses: a uniform rounding over one pulse μ has variance μ²/12,
    # and IEEE 952's Q² is that variance, so μ = √12·Q.
    sheet = load_datasheet(document, file="increments.yaml")
    pulse = sheet.values["gyro.quantization"]
    assert pulse.term_si == pytest.approx(math.sqrt(12) * q_entry["value"] * DEG / 3600, rel=1e-12)


def test_increments_and_rates_give_the_same_adev():
    rate = synthetic_rate(4096, 10.0, N=0.1 * ARW, B=1 * DEG_H, K=0.0, seed=3)
    a = allan_curve(rate, 10.0, "rate")
    b = allan_curve(rate / 10.0, 10.0, "increment")
    np.testing.assert_allclose(a.adev, b.adev, rtol=1e-9)
    np.testing.assert_array_equal(a.m, 2 ** np.arange(a.m.size))


def test_overbound_dominates_the_measured_adev(main_log):
    analysis = analyse_log(main_log, FS, unit="deg/s", overbound=True)
    fit = analysis.fits["x"]
    tau = fit.curve.tau[fit.used]
    measured = fit.curve.adev[fit.used]
    ratio = fit.model(tau) / measured
    assert fit.overbound >= 1
    assert ratio.min() == pytest.approx(1.0, rel=1e-9) or fit.overbound == 1
    assert np.all(ratio >= 1 - 1e-9)
    plain = analyse_log(main_log, FS, unit="deg/s").fits["x"]
    for name in ("N", "B", "K"):
        assert fit.coefficients[name].value == pytest.approx(
            plain.coefficients[name].value * fit.overbound, rel=1e-12)


# --------------------------------------------------------------------------- datasheet

def test_datasheet_round_trip(main_cli, main_analysis):
    ds = load_datasheet(main_cli["yaml"])
    assert ds.kind == "gyro" and ds.source.date == "2024-01-02"
    assert ds.source.revision.startswith("sha256:")
    fit = main_analysis.fits["x"]
    expect = {"gyro.random_walk": fit.coefficients["N"].value,
              "gyro.in_run_bias": fit.coefficients["B"].value,
              "gyro.rate_random_walk": fit.coefficients["K"].value}
    assert set(ds.values) == set(expect)
    for term, value in expect.items():
        got = ds.values[term]
        assert got.term_si == pytest.approx(value, rel=1e-3), term  # 4 significant figures
        assert got.level == 1.0
        assert "statistic: fitted" in got.assumption and "68.3 % interval" in got.as_published
        assert got.statistic == "fitted"
        # the fit block: the 1σ interval in the value's unit, the τ range and the record
        lo, hi = got.fit.interval
        assert lo < got.value < hi
        assert got.fit.confidence == pytest.approx(math.erf(1 / math.sqrt(2)), abs=1e-4)
        assert got.fit.record_s == pytest.approx(N_SAMPLES / FS, rel=1e-3)
        assert got.fit.tau_range_s[0] >= 1 / FS and got.fit.tau_range_s[1] <= N_SAMPLES / FS / 4
        assert got.fit.samples == N_SAMPLES and got.fit.log == "gyro.npy"
    assert ds.values["gyro.random_walk"].kind == "angle_random_walk"
    assert ds.values["gyro.in_run_bias"].kind == "ieee_b"
    assert ds.values["gyro.in_run_bias"].unit == "deg/h"
    assert ds.values["gyro.rate_random_walk"].unit == "deg/h/sqrt(h)"
    assert "grade: inferred" in ds.notes


def test_html_page_and_png(main_cli):
    page = main_cli["html"].read_text(encoding="utf-8")
    assert page.startswith("<!DOCTYPE html>") and "<svg" in page
    assert "Spec mask" in page and "random walk" in page
    assert main_cli["png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(main_cli["yaml"].parent.glob(".*.tmp"))


def test_mask_includes_the_rate_random_walk_tolerance(tmp_path):
    """A spec that states K gets a mask with the K√(τ/3) asymptote at its tolerance."""
    spec_yaml = yaml.safe_load((ROOT / "specs" / "balanced.yaml").read_text(encoding="utf-8"))
    spec_yaml["sensors"]["gyro"]["rate_random_walk"] = "0.001 deg/h/sqrt(h)"
    path = tmp_path / "with-rrw.yaml"
    path.write_text(yaml.safe_dump(spec_yaml), encoding="utf-8")
    spec = load_spec(path)
    tolerances = {t.id: t.tolerance_si for t in compute_allocation(spec).terms}
    mask = allan_mask(spec)
    level = spec.requirement.sigma
    assert mask.values["K"] == pytest.approx(tolerances["gyro.rate_random_walk"] / level)
    # at long τ only K's asymptote is left: σ(τ)/√(τ/3) → K
    tau = np.array([1e9])
    assert mask.adev(tau)[0] / math.sqrt(tau[0] / 3) == pytest.approx(mask.values["K"], rel=1e-3)
    assert not any("rate_random_walk" in r for r in mask.remarks)


def test_mask_is_the_allocated_tolerances():
    spec = load_spec(ROOT / "specs" / "balanced.yaml")
    mask = allan_mask(spec)
    tolerances = {t.id: t.tolerance_si for t in compute_allocation(spec).terms}
    level = spec.requirement.sigma
    assert mask.values["N"] == pytest.approx(tolerances["gyro.random_walk"] / level)
    assert mask.values["B"] == pytest.approx(tolerances["gyro.in_run_bias"] / level)
    tau = np.array([1.0, 100.0])
    np.testing.assert_allclose(mask.adev(tau) ** 2, mask.values["N"] ** 2 / tau
                               + 2 * math.log(2) / math.pi * mask.values["B"] ** 2
                               + mask.values.get("K", 0.0) ** 2 * tau / 3)


# --------------------------------------------------------------------------- the mask's verdict

BALANCED = ROOT / "specs" / "balanced.yaml"


def balanced_tolerances() -> dict[str, float]:
    """balanced.yaml's 1σ tolerances of N (deg/√h) and B (deg/h), from the allocation."""
    spec = load_spec(BALANCED)
    tol = {t.id: t.tolerance_si / spec.requirement.sigma for t in compute_allocation(spec).terms}
    return {"N": tol["gyro.random_walk"] / ARW, "B": tol["gyro.in_run_bias"] / DEG_H}


def _white_log(tmp_path: Path, walk_deg_rt_h: float, n: int, name: str) -> Path:
    path = tmp_path / name
    np.save(path, synthetic_rate(n, 10.0, N=walk_deg_rt_h * ARW, B=0.0, K=0.0, seed=5))
    return path


def _mask_run(tmp_path: Path, log: Path, spec: Path, capsys) -> tuple[int, str, dict]:
    out = tmp_path / f"{log.stem}.yaml"
    code = main(["allan", str(log), "--rate", "10", "--unit", "rad/s", "--mask", str(spec),
                 "-o", str(out), "--html", str(tmp_path / f"{log.stem}.html")])
    return code, one_line(capsys), yaml.safe_load(out.read_text(encoding="utf-8"))


NUMBER = r"([0-9.]+(?:e-?\d+)?)"


def test_mask_not_met_is_one_line_exit_1_and_in_the_datasheet(tmp_path, capsys):
    """White rate noise at 3 times balanced.yaml's N tolerance. Sampling error: over 5 seeds of
    such logs N̂/N was 0.976-1.000 (SD of N̂ about 0.2 % at 2^14 samples): 3× is hundreds of SDs
    from the tolerance, so "not met" is no matter of chance. (B is not resolved by a white
    log this short, so the line may name it too: not asserted.)

    Before: --mask only drew the mask; the command exited 0 and printed nothing."""
    tol = balanced_tolerances()
    log = _white_log(tmp_path, 3 * tol["N"], 2 ** 14, "noisy.npy")
    code, line, doc = _mask_run(tmp_path, log, BALANCED, capsys)
    assert code == 1
    assert line.startswith(f"gyroreq: mask {BALANCED}: not met — N ")
    assert line.endswith("(the fitted values against the spec's 1σ tolerances)")
    found = re.search(rf"N {NUMBER} °/√h > {NUMBER} °/√h", line)
    assert found, line
    fitted, limit = float(found[1]), float(found[2])
    assert limit == pytest.approx(tol["N"], rel=5e-3)  # 3 significant digits
    assert fitted == pytest.approx(3 * tol["N"], rel=0.03)
    walk = doc["sensors"]["gyro"]["random_walk"]["value"]
    assert fitted == pytest.approx(walk, rel=5e-3)
    record = doc["mask"]
    assert record["verdict"] == "not_met" and record["spec"] == str(BALANCED)
    assert record["statement"] == line.removeprefix("gyroreq: ")
    term = record["terms"]["gyro.random_walk"]
    assert term == {"coefficient": "N", "fitted": walk, "axis": "x",
                    "tolerance": pytest.approx(tol["N"], rel=1e-3), "unit": "deg/sqrt(h)",
                    "verdict": "not_met"}
    sheet = load_datasheet(tmp_path / "noisy.yaml")  # the loader reads the field back
    assert sheet.mask is not None and sheet.mask.verdict == "not_met"
    loaded = sheet.mask.terms["gyro.random_walk"]
    assert loaded.verdict == "not_met" and loaded.fitted == walk
    assert loaded.tolerance_si == pytest.approx(tol["N"] * ARW, rel=1e-3)
    page = (tmp_path / "noisy.html").read_text(encoding="utf-8")
    assert record["statement"] in html.unescape(page)


def test_mask_met_is_exit_0(tmp_path, capsys):
    """White rate noise at a third of the N tolerance, 2^16 samples. Over 5 seeds N̂/tolerance
    was 0.328-0.333 and B was not detected, its upper limit (ĉ + 2 SD) 0.187-0.189 of the B
    tolerance: both verdicts five times or more inside their thresholds."""
    tol = balanced_tolerances()
    log = _white_log(tmp_path, tol["N"] / 3, 2 ** 16, "quiet.npy")
    code, line, doc = _mask_run(tmp_path, log, BALANCED, capsys)
    assert code == 0
    assert line.startswith(f"gyroreq: mask {BALANCED}: met — N ")
    found = re.search(rf"N {NUMBER} °/√h ≤ {NUMBER} °/√h, B not detected \(upper limit "
                      rf"{NUMBER} °/h ≤ {NUMBER} °/h\)", line)
    assert found, line
    assert float(found[2]) == pytest.approx(tol["N"], rel=5e-3)
    assert float(found[4]) == pytest.approx(tol["B"], rel=5e-3)
    assert float(found[1]) == pytest.approx(tol["N"] / 3, rel=0.03)
    assert doc["mask"]["verdict"] == "met"
    assert doc["mask"]["terms"]["gyro.in_run_bias"]["verdict"] == "met"
    assert "fitted" not in doc["mask"]["terms"]["gyro.in_run_bias"]
    assert load_datasheet(tmp_path / "quiet.yaml").mask.verdict == "met"


def test_an_undetected_term_is_judged_by_its_upper_limit(tmp_path):
    """K is not detected in a white log: met when its upper limit is under the tolerance,
    not assessed (the log cannot tell) when above it."""
    from gyroreq.analyses.allan import AllanMask, judge_mask, mask_statement

    analysis = analyse_log(_white_log(tmp_path, 0.01, 2 ** 12, "w.npy"), 10.0, unit="rad/s")
    k = analysis.fits["x"].coefficients["K"]
    assert not k.present and k.high > 0
    for tolerance, verdict in ((2 * k.high, "met"), (k.high / 2, "not_assessed")):
        judged = judge_mask(analysis, AllanMask("s.yaml", "s", 1.0, {"K": tolerance}))
        assert judged.verdict == verdict and judged.terms[0].upper == k.high
    # a mask with nothing to judge is not a pass either
    nothing = judge_mask(analysis, AllanMask("s.yaml", "s", 1.0, {}))
    assert nothing.verdict == "not_assessed"
    assert mask_statement(nothing, analysis) == ("mask s.yaml: not assessed — the spec allocates "
                                                 "none of N, B, K")


@pytest.mark.parametrize(("edit", "field"), [
    (lambda m: m.update(verdict="met"), "mask.verdict"),
    (lambda m: m["terms"]["gyro.random_walk"].update(verdict="met"),
     "mask.terms.gyro.random_walk.verdict"),
    (lambda m: m["terms"]["gyro.random_walk"].update(tolerance=1.0), "mask.terms.gyro.random_walk.verdict"),
    (lambda m: m["terms"].update({"accel.in_run_bias": m["terms"].pop("gyro.random_walk")}),
     "mask.terms.accel.in_run_bias"),
])
def test_the_loader_refuses_a_mask_verdict_its_numbers_contradict(main_cli, edit, field):
    from gyroreq.errors import InputError

    doc = yaml.safe_load(main_cli["yaml"].read_text(encoding="utf-8"))
    edit(doc["mask"])
    with pytest.raises(InputError) as err:
        load_datasheet(doc, file="edited.yaml")
    assert err.value.field == field, str(err.value)


def _cli_yaml(tmp_path: Path, log: Path, *args: str) -> str:
    out = tmp_path / f"{log.stem}-{len(list(tmp_path.iterdir()))}.yaml"
    assert main(["allan", str(log), *args, "-o", str(out)]) == 0
    return out.read_text(encoding="utf-8")


def test_three_axes_with_a_header_take_the_worst_axis(tmp_path):
    n, fs = 2 ** 13, 10.0
    noise = {"x": 0.1, "y": 0.3, "z": 0.2}  # deg/sqrt(h)
    cols = {a: synthetic_rate(n, fs, N=v * ARW, B=0.0, K=0.0, seed=i) / DEG
            for i, (a, v) in enumerate(noise.items())}
    path = tmp_path / "imu.csv"
    with open(path, "w", encoding="utf-8") as fh:  # columns out of order: read by name
        fh.write("gyro_z [deg/s],gyro_x [deg/s],gyro_y [deg/s]\n")  # the unit from the header
        np.savetxt(fh, np.column_stack([cols["z"], cols["x"], cols["y"]]), delimiter=",", fmt="%.10e")
    doc = yaml.safe_load(_cli_yaml(tmp_path, path, "--rate", "10", "--grade", "industrial"))
    walk = doc["sensors"]["gyro"]["random_walk"]
    assert walk["value"] == pytest.approx(0.3, rel=0.05) and "axis y" in walk["as_published"]
    per_axis = {o["name"]: o["value"] for o in doc["other"] if o["name"].startswith("angle random walk")}
    assert per_axis["angle random walk N, axis x"] == pytest.approx(0.1, rel=0.05)
    assert per_axis["angle random walk N, axis z"] == pytest.approx(0.2, rel=0.05)
    one = yaml.safe_load(_cli_yaml(tmp_path, path, "--rate", "10", "--axis", "z"))
    assert one["sensors"]["gyro"]["random_walk"]["value"] == pytest.approx(0.2, rel=0.05)
    assert load_datasheet(one).grade in ("navigation", "tactical", "industrial", "consumer")


def test_accelerometer_datasheet(tmp_path):
    fs, n = 10.0, 2 ** 15
    vrw, bias = 0.05 / 60, 20e-6 * 9.80665  # 0.05 m/s/sqrt(h) in m/s^1.5; 20 ug
    rate = synthetic_rate(n, fs, N=vrw, B=bias, K=0.0, seed=11, tc_min=0.1)
    path = tmp_path / "accel.npy"
    np.save(path, rate)
    text = _cli_yaml(tmp_path, path, "--rate", "10", "--sensor", "accel", "--unit", "m/s^2")
    ds = load_datasheet(yaml.safe_load(text))
    assert ds.kind == "accelerometer"
    assert ds.values["accel.velocity_random_walk"].term_si == pytest.approx(vrw, rel=0.05)
    assert ds.values["accel.in_run_bias"].kind == "ieee_b"
    assert ds.values["accel.in_run_bias"].unit == "ug"
    assert ds.values["accel.in_run_bias"].term_si == pytest.approx(bias, rel=0.3)


# --------------------------------------------------------------------------- bad input

def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def _rows(n: int, cols: int = 1, seed: int = 0) -> str:
    data = np.random.default_rng(seed).standard_normal((n, cols))
    return "\n".join(",".join(f"{v:.6f}" for v in row) for row in data) + "\n"


DEG_S = ("--unit", "deg/s")


def _bad_logs(tmp: Path) -> dict[str, tuple[list[str], str, str | None]]:
    """case → (argv after 'allan', file named in the message, field in the message)."""
    ok = _write(tmp / "ok.csv", _rows(500))
    two = _write(tmp / "two.csv", "x,y\n" + _rows(500, 2))
    nan_rows = _rows(500, 3).splitlines()
    nan_rows[4] = "0.1,nan,0.3"
    nan = _write(tmp / "nan.csv", "x,y,z\n" + "\n".join(nan_rows) + "\n")
    text_rows = _rows(500).splitlines()
    text_rows[9] = "abc"
    word = _write(tmp / "word.csv", "\n".join(text_rows) + "\n")
    ragged_rows = _rows(500, 3).splitlines()
    ragged_rows[20] += ",1.0"
    ragged = _write(tmp / "ragged.csv", "\n".join(ragged_rows) + "\n")
    short = _write(tmp / "short.csv", _rows(MIN_SAMPLES - 1))
    const = _write(tmp / "const.csv", "1.0\n" * 500)
    wide = tmp / "wide.npy"
    np.save(wide, np.zeros((3, 1000)))
    empty = _write(tmp / "empty.csv", "")
    folder = tmp / "folder"
    folder.mkdir()
    npy = tmp / "rates.npy"
    np.save(npy, np.random.default_rng(1).standard_normal(500))
    rad = _write(tmp / "rad.csv", "gyro_x [rad/s]\n" + _rows(500))
    mixed = _write(tmp / "mixed.csv", "x [rad/s],y [deg/s],z [rad/s]\n" + _rows(500, 3))
    partly = _write(tmp / "partly.csv", "x [rad/s],y,z [rad/s]\n" + _rows(500, 3))
    length = _write(tmp / "length.csv", "x [m/s]\n" + _rows(500))
    return {
        "no unit": ([str(ok), "--rate", "10"], "ok.csv", "--unit is required ("),
        "npy without a unit": ([str(npy), "--rate", "10"], "rates.npy", "--unit is required ("),
        "--unit against the header": ([str(rad), "--rate", "10", *DEG_S], "rad.csv",
                                      "--unit: 'deg/s' disagrees with the unit the header states"),
        "columns of two units": ([str(mixed), "--rate", "10"], "mixed.csv", "column y"),
        "a column without a unit": ([str(partly), "--rate", "10"], "partly.csv",
                                    "column y: states no unit while column x states 'rad/s'"),
        "header unit of another dimension": ([str(length), "--rate", "10"], "length.csv",
                                             "column x"),
        "missing": ([str(tmp / "nope.csv"), "--rate", "10", *DEG_S], "nope.csv", "LOG"),
        "directory": ([str(folder), "--rate", "10", *DEG_S], "folder", "LOG"),
        "empty": ([str(empty), "--rate", "10", *DEG_S], "empty.csv", "samples"),
        "two columns": ([str(two), "--rate", "10", *DEG_S], "two.csv", "columns"),
        "transposed npy": ([str(wide), "--rate", "10", *DEG_S], "wide.npy", "columns"),
        "rate zero": ([str(ok), "--rate", "0", *DEG_S], None, "--rate"),
        "rate negative": ([str(ok), "--rate", "-5", *DEG_S], None, "--rate"),
        "too few samples": ([str(short), "--rate", "10", *DEG_S], "short.csv", "samples"),
        "nan": ([str(nan), "--rate", "10", *DEG_S], "nan.csv:6", "column y"),  # header + 5th row
        "not a number": ([str(word), "--rate", "10", *DEG_S], "word.csv:10", "column x"),
        "ragged": ([str(ragged), "--rate", "10", *DEG_S], "ragged.csv:21", "columns"),
        "constant": ([str(const), "--rate", "10", *DEG_S], "const.csv", "column x"),
        "axis of a single column": ([str(ok), "--rate", "10", *DEG_S, "--axis", "y"], "ok.csv", "--axis"),
        "unit of another dimension": ([str(ok), "--rate", "10", "--unit", "m/s"], None, "--unit"),
        "fit range too short": ([str(ok), "--rate", "10", *DEG_S, "--tau-min", "1 s", "--tau-max", "4 s"],
                                "ok.csv", "--tau-min"),
        "fit range not a time": ([str(ok), "--rate", "10", *DEG_S, "--tau-min", "1 m"], None, "--tau-min"),
    }


CASES = ["no unit", "npy without a unit", "--unit against the header", "columns of two units",
         "a column without a unit", "header unit of another dimension", "missing", "directory",
         "empty", "two columns", "transposed npy", "rate zero", "rate negative",
         "too few samples", "nan", "not a number", "ragged", "constant",
         "axis of a single column", "unit of another dimension", "fit range too short",
         "fit range not a time"]


@pytest.mark.parametrize("case", CASES)
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, case):
    argv, file, field = _bad_logs(tmp_path)[case]
    out, page = tmp_path / "out.yaml", tmp_path / "out.html"
    assert main(["allan", *argv, "-o", str(out), "--html", str(page)]) == 2
    line = one_line(capsys)
    assert line.startswith("gyroreq: ")
    if file:
        assert file in line, line
    if field:
        assert field in line, line
    assert not out.exists() and not page.exists()
    assert not list(tmp_path.glob(".*.tmp"))


def test_the_unit_is_required_and_named_in_one_line(tmp_path, capsys):
    """Before: without --unit the samples were taken as deg/s; a log in rad/s (ROS, Kalibr)
    gave N, B, K 57.3 times too small, silently."""
    log = _write(tmp_path / "ros.csv", _rows(500))
    assert main(["allan", str(log), "--rate", "10", "-o", str(tmp_path / "out.yaml")]) == 2
    line = one_line(capsys)
    assert line.startswith(f"gyroreq: {log}: --unit is required (") and "rad/s" in line
    assert not (tmp_path / "out.yaml").exists()


def test_the_unit_is_read_from_the_header(tmp_path):
    """A log in rad/s whose header says so: N is recovered in deg/√h without --unit, and the
    same log with the unit in --unit gives the same datasheet numbers.

    White rate noise only, so the generator's N is exactly its nominal one (the Allan variance
    is N²/τ, :func:`theory_avar`); the truth must lie in the fit's 99.73 % interval (the
    intervals' coverage is the Monte Carlo of the module docstring). Read as deg/s, as the
    command did before, N would be 57.3 times smaller: far outside.
    """
    fs, n, walk = 10.0, 2 ** 15, 0.1 * ARW
    rate = synthetic_rate(n, fs, N=walk, B=0.0, K=0.0, seed=21)
    with_header = tmp_path / "imu.csv"
    with open(with_header, "w", encoding="utf-8") as fh:
        fh.write("# rad/s, from a ROS bag\ngyro_x [rad/s]\n")
        np.savetxt(fh, rate, fmt="%.12e")
    analysis = analyse_log(with_header, fs)
    assert analysis.unit == "rad/s" and analysis.unit_source == "the header"
    lo, hi = analysis.fits["x"].coefficients["N"].interval(THREE_SIGMA)
    assert lo <= walk <= hi, (lo, walk, hi)
    header_doc = yaml.safe_load(_cli_yaml(tmp_path, with_header, "--rate", "10", "--date", "2024-01-02"))
    plain = tmp_path / "plain.csv"
    np.savetxt(plain, rate, fmt="%.12e")
    given_doc = yaml.safe_load(_cli_yaml(tmp_path, plain, "--rate", "10", "--unit", "rad/s",
                                         "--date", "2024-01-02"))
    walk_read = header_doc["sensors"]["gyro"]["random_walk"]["value"]
    assert walk_read == given_doc["sensors"]["gyro"]["random_walk"]["value"]
    assert walk_read == pytest.approx(0.1, rel=0.05)  # deg/√h; inside the 3σ interval above
    assert "in rad/s (the unit stated in the log's header)" in header_doc["notes"]
    assert "in rad/s (the unit given by --unit)" in given_doc["notes"]
    # --unit may repeat the header's unit in another spelling
    same = yaml.safe_load(_cli_yaml(tmp_path, with_header, "--rate", "10", "--unit", "rad / s"))
    walk = given_doc["sensors"]["gyro"]["random_walk"]["value"]
    assert same["sensors"]["gyro"]["random_walk"]["value"] == walk


@pytest.mark.parametrize(("header", "delimiter"), [
    ("gyro_z [rad/s],gyro_x [rad/s],gyro_y [rad/s]", ","),
    ("gyro_z [rad/s]\tgyro_x [rad/s]\tgyro_y [rad/s]", "\t"),
    ("gyro_z [rad/s]  gyro_x [rad/s] gyro_y[rad/s]", " "),  # separated by spaces
])
def test_header_units_stay_with_their_columns(tmp_path, header, delimiter):
    from gyroreq.analyses.allan import read_log

    path = tmp_path / "imu.txt"
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(header + "\n")
        np.savetxt(fh, np.random.default_rng(0).standard_normal((300, 3)), delimiter=delimiter)
    log = read_log(path)
    assert log.names == ("gyro_z", "gyro_x", "gyro_y") and log.axes == ("z", "x", "y")
    assert log.units == ("rad/s",) * 3


def test_missing_allantools_names_the_extra(tmp_path, capsys, monkeypatch):
    log = _write(tmp_path / "ok.csv", _rows(500))
    monkeypatch.setitem(sys.modules, "allantools", None)  # import allantools → ImportError
    out = tmp_path / "out.yaml"
    assert main(["allan", str(log), "--rate", "10", "--unit", "deg/s", "-o", str(out)]) == 2
    line = one_line(capsys)
    assert "allantools" in line and "gyroreq[allan]" in line
    assert not out.exists()


@pytest.mark.parametrize(("option", "name", "expected"), [
    ("-o", "sheet.txt", "--output"), ("--html", "page.md", "--html"), ("--png", "plot.svg", "--png"),
    ("--html", "missing/page.html", "does not exist")])
def test_bad_output_names_fail_before_any_work(tmp_path, capsys, option, name, expected):
    log = _write(tmp_path / "ok.csv", _rows(500))
    keep = tmp_path / "keep.yaml"
    argv = ["allan", str(log), "--rate", "10", "--unit", "deg/s", option, str(tmp_path / name)]
    if option != "-o":
        argv += ["-o", str(keep)]
    assert main(argv) == 2
    line = one_line(capsys)
    assert expected in line and name.split("/")[-1] in line
    assert not keep.exists()


def test_output_onto_the_log_is_refused(tmp_path, capsys):
    log = _write(tmp_path / "ok.yaml", _rows(500))  # a log named .yaml: -o must not replace it
    before = log.read_text()
    assert main(["allan", str(log), "--rate", "10", "--unit", "deg/s", "-o", str(log)]) == 2
    assert "LOG" in one_line(capsys)
    assert log.read_text() == before


def test_compare_prints_the_fit_provenance(main_cli, capsys):
    """The comparison of a fitted sheet says what the numbers are: fitted, with interval and τ."""
    rc = main(["compare", str(ROOT / "specs" / "balanced.yaml"), str(main_cli["yaml"]),
               "--format", "md"])
    page = capsys.readouterr().out
    assert rc in (0, 1)
    ds = load_datasheet(main_cli["yaml"])
    n = ds.values["gyro.random_walk"]
    lo, hi = n.fit.interval
    assert (f"gyro.random_walk: fitted to a measured Allan deviation: 68.3% interval "
            f"{lo:.4g}–{hi:.4g} deg/sqrt(h)") in page
    assert "gyro.random_walk: as stated: statistic fitted." in page


def test_the_allan_examples_run(tmp_path, monkeypatch, capsys):
    """Every line of ``gyroreq allan --help``'s examples, on logs made here under the names the
    lines use (rates in deg/s; a CSV whose header states rad/s; increments in rad)."""
    import shlex
    import shutil

    from gyroreq.cli.help_examples import EXAMPLES

    rng = np.random.default_rng(3)
    np.savetxt(tmp_path / "gyro.csv", rng.normal(0, 1e-3, 4096))
    with open(tmp_path / "imu.csv", "w", encoding="utf-8") as fh:
        fh.write("gyro_x [rad/s],gyro_y [rad/s],gyro_z [rad/s]\n")
        np.savetxt(fh, rng.normal(0, 1e-4, (4096, 3)), delimiter=",")
    np.save(tmp_path / "gyro.npy", rng.normal(0, 1e-7, 4096))
    (tmp_path / "specs").mkdir()
    shutil.copy(BALANCED, tmp_path / "specs" / "balanced.yaml")
    monkeypatch.chdir(tmp_path)
    for line, _ in EXAMPLES["allan"]:
        argv = shlex.split(line)[1:]
        code = main(argv)
        err = capsys.readouterr().err
        if "--mask" in argv:
            assert code in (0, 1) and err.startswith("gyroreq: mask specs/balanced.yaml: "), err
        else:
            assert code == 0, err
        if "-o" in argv:
            assert load_datasheet(tmp_path / argv[argv.index("-o") + 1]).kind == "gyro"


# --------------------------------------------------------------------------- the page's languages

def _page_numbers(page: str) -> list[float]:
    """Every number a reader sees on the page (the SVG, the log's checksum and the prose of the
    method and the datasheet's notes left out), in either convention:
    ``0,227`` and ``2,79·10⁴`` (ru/uk) read as ``0.227`` and ``2.79e+04``."""
    page = re.sub(r'<p class="small">.*?</p>', " ", page, flags=re.S)  # method, notes: prose
    page = re.sub(r"\b(?:sha256|SHA-256) [0-9a-f]+", " ", page)
    text = html.unescape(re.sub(r"<[^>]+>", " ", re.sub(r"<(svg|style)\b.*?</\1>", " ", page,
                                                          flags=re.S)))
    supers = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")
    text = re.sub(r"·10([⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+)", lambda m: "e" + m.group(1).translate(supers), text)
    text = text.replace("\u202f", "").replace("−", "-")
    text = re.sub(r"(\d),(\d)", r"\1.\2", text)
    return [float(n) for n in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text)]


@pytest.fixture(scope="module")
def page_log(tmp_path_factory) -> Path:
    """A fixed log: white rate noise (per-sample SD 0.01 deg/s) plus a random walk, seed 7."""
    rng = np.random.default_rng(7)
    n = 2**14
    rate = rng.normal(0, 0.01, n) + np.cumsum(rng.normal(0, 1e-5, n))
    path = tmp_path_factory.mktemp("page") / "fixed.csv"
    np.savetxt(path, rate[:, None], header="gyro_x [deg/s]", comments="")
    return path


@pytest.fixture(scope="module")
def pages(page_log) -> dict[str, str]:
    if not HAVE_ALLANTOOLS:
        pytest.skip("allantools is not installed (the 'allan' extra)")
    out = {}
    for lang in ("en", "ru", "uk"):
        page = page_log.parent / f"page-{lang}.html"
        rc = main(["allan", str(page_log), "--rate", "10", "--vendor", "Zzz", "--model", "Zzz",
                   "-o", str(page_log.parent / f"sheet-{lang}.yaml"), "--html", str(page),
                   "--date", "2024-01-02", "--lang", lang, "--mask", str(BALANCED)])
        assert rc == 1  # a 0.6 deg/sqrt(h) gyro against navigation-grade tolerances
        out[lang] = page.read_text(encoding="utf-8")
    return out


@pytest.mark.parametrize("lang", ["ru", "uk"])
def test_page_in_ru_uk_has_no_english(pages, page_log, lang):
    """The page's wording (templates/allan.html.j2, gyroreq/report/i18n.py) is all in the
    page's language: nothing is left in English but the data (the log's and the spec's names,
    the vendor and model given) and what tests/test_locale.py allows everywhere."""
    from test_locale import english_words, visible_text

    page = pages[lang]
    assert f'<html lang="{lang}">' in page
    text = visible_text(page.replace(str(page_log), " ").replace(page_log.name, " ")
                        .replace("Zzz", " "), "html")
    assert english_words(text) == []


@pytest.mark.parametrize("lang", ["ru", "uk"])
def test_page_in_ru_uk_has_the_english_page_numbers(pages, lang):
    """Translating the page changes its wording, not one number (their order included)."""
    assert _page_numbers(pages[lang]) == _page_numbers(pages["en"])


def test_page_numbers_are_the_fit_s(pages, page_log):
    """The coefficients' cells: each fitted value and its 68.3 % interval in the datasheet's
    unit, 4 significant digits, as the fit computed them (a fit of the same log here)."""
    analysis = analyse_log(page_log, 10.0)
    fit = analysis.fits["x"]
    row = re.compile(r"<tr><td>x</td><td>([^<]*)</td><td>[^<]*</td>(.*?)</tr>", re.S)
    cells = {name: body for name, body in row.findall(pages["en"])}
    shown = 0
    for name, coef in fit.coefficients.items():
        q = analysis.sensor.quantities[name]
        body = cells[q.name]
        if coef.present:
            value, low, high = (analysis.in_unit(name, v) for v in (coef.value, coef.low, coef.high))
            assert f"<td>{value:.4g}" in body and f"<td>{low:.4g} – {high:.4g}</td>" in body
            shown += 1
        else:
            assert f"&lt; {analysis.in_unit(name, coef.high):.3g}" in body
    assert shown >= 2  # N and K at least: the test reads real cells


def test_coefficient_names_are_one_fact():
    """The page's English names of the coefficients are the datasheet's (``Quantity.name``)."""
    from gyroreq.analyses.allan import SENSORS
    from gyroreq.report.i18n import Translator

    tr = Translator()
    for group, family in SENSORS.items():
        for name, q in family.quantities.items():
            assert tr(f"allan_name_{group}_{name}") == q.name
