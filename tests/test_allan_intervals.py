"""The Allan fit's intervals: coverage on an exactly known generator, the estimate inside its
interval, N's model-error allowance, and a K fitted as 0 written as a bound.

Population: :func:`gyroreq.model.noise.power_law_rate`, white (N) + flicker by spectral
synthesis (B) + random-walk rate (K), whose Allan variance is known exactly
(:func:`~gyroreq.model.noise.power_law_avar`; within 1 % of IEEE 952's closed form
N²/τ + (2 ln 2/π)B² + K²τ/3 from the third octave to a quarter of the record,
tests/test_noise_model.py). Configuration A: 2¹⁵ samples at 1 Hz, N = 1, B = 0.376,
K = 0.0191 (SI units of one's choice): the white and flicker asymptotes cross at τ = 16 s,
flicker and random walk at τ = 512 s, the fit runs to τ = 8192 s; the flicker floor is
ρ = (2 ln 2/π)B²τ0/N² = 6.2 % of the white term at τ0, so N's model-error allowance
(ρ) is 7.6 times N's sampling SD (0.82 %, over 60 logs).

Coverage is counted over 60 logs per coefficient (seeds 7000-7059): a 68.3 % interval
covers the truth in a fraction p̂ with binomial SE √(0.683·0.317/60) = 6.0 %; asserted
within 3 SE (18 %) of 68.3 %, for N at least 68.3 % − 3 SE (its allowance widens it on
purpose). Measured (this code; the intervals of the previous χ² method in brackets):
Gaussian N 100 % (41.7 %), B 60.0 % (65.0 %), K 65.0 % (71.7 %); N's bootstrap part alone
covers the N the fit converges to on the exact curve (its "effective" N, +0.6 %) in 70.0 %.
Laplace white noise (kurtosis 6): see :func:`test_interval_coverage_on_a_non_gaussian_population`.
"""

from __future__ import annotations

import importlib.util
import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import ROOT
from test_allan import ARW, DEG_H, RRW, synthetic_rate

from gyroreq.analyses.allan import (
    ONE_SIGMA,
    AllanCurve,
    AllanFit,
    allan_curve,
    analyse_log,
    fit_curve,
    octave_factors,
)
from gyroreq.analyses.budget import compute_budget
from gyroreq.cli import main
from gyroreq.inputs.datasheet import load_datasheet, spec_with_datasheet
from gyroreq.inputs.spec import load_spec
from gyroreq.model import noise

pytestmark = pytest.mark.skipif(importlib.util.find_spec("allantools") is None,
                                reason="allantools is not installed (the 'allan' extra)")

N_A, FS_A = 2 ** 15, 1.0
CONFIG_A = {"white": 1.0, "flicker": 0.376, "random_walk": 0.0191}
NAMES = {"N": "white", "B": "flicker", "K": "random_walk"}
LOGS = 60
SEED = 7000


def binomial_se(logs: int, p: float = ONE_SIGMA) -> float:
    return math.sqrt(p * (1 - p) / logs)


def population(config: dict[str, float], logs: int, seed: int, laplace: bool = False) -> Iterator[AllanFit]:
    """Fits of ``logs`` logs of the exact generator (white noise Laplace-distributed if asked)."""
    for i in range(logs):
        rng = np.random.default_rng(seed + i)
        if laplace:  # Laplace of scale b has variance 2b²: b = (N/√τ0)/√2
            rate = noise.power_law_rate(N_A, FS_A, rng=rng, flicker=config["flicker"],
                                        random_walk=config["random_walk"])
            rate += rng.laplace(size=N_A) * config["white"] * math.sqrt(FS_A / 2)
        else:
            rate = noise.power_law_rate(N_A, FS_A, rng=rng, **config)
        yield fit_curve(allan_curve(rate, FS_A, "rate"))


def effective(config: dict[str, float]) -> dict[str, float]:
    """What the fit converges to on the generator's exact Allan variance (no sampling error)."""
    m = octave_factors(N_A + 1)
    exact = AllanCurve(tau=m / FS_A, adev=np.sqrt(noise.power_law_avar(m, FS_A, N_A, **config)), m=m,
                       n_phase=N_A + 1, rate_hz=FS_A)
    return fit_curve(exact, replicas=0).values()


def coverage(fits: list[AllanFit], name: str, truth: float, sampling: bool = False) -> float:
    hits = 0
    for fit in fits:
        coef = fit.coefficients[name]
        lo, hi = coef.sampling if sampling and coef.sampling else (coef.low, coef.high)
        hits += lo <= truth <= hi
    return hits / len(fits)


def assert_coverage(fits: list[AllanFit], config: dict[str, float]) -> dict[str, float]:
    se = binomial_se(len(fits))
    found = {name: coverage(fits, name, config[key]) for name, key in NAMES.items()}
    assert found["N"] >= ONE_SIGMA - 3 * se, found
    for name in ("B", "K"):
        assert abs(found[name] - ONE_SIGMA) <= 3 * se, found
    return found


@pytest.mark.slow
def test_interval_coverage_on_the_exact_generator():
    """60 Gaussian logs of configuration A (see the module docstring for the numbers)."""
    fits = list(population(CONFIG_A, LOGS, SEED))
    assert_coverage(fits, CONFIG_A)
    # The bootstrap part of N's interval, without the allowance, against the N the fit
    # converges to on the exact curve: the sampling error alone, two-sided.
    eff = effective(CONFIG_A)
    assert abs(coverage(fits, "N", eff["N"], sampling=True) - ONE_SIGMA) <= 3 * binomial_se(LOGS)


@pytest.mark.slow
def test_interval_coverage_on_a_non_gaussian_population():
    """60 logs of configuration A with Laplace-distributed white noise (kurtosis 6).

    The ADEV at short τ then scatters more than for Gaussian noise (the fourth moment
    enters its variance), which the Gaussian bootstrap does not know: N's bootstrap part
    covers less, the allowance makes up for it. Measured (previous χ² method in brackets):
    N 100 % (36.7 %), B 60.0 % (61.7 %), K 78.3 % (73.3 %); N's bootstrap part alone 33.3 %.
    """
    fits = list(population(CONFIG_A, LOGS, SEED, laplace=True))
    assert_coverage(fits, CONFIG_A)


def test_n_interval_carries_the_model_error_allowance():
    """Ten logs of configuration A: N's stated interval covers the generator's N in each.

    The allowance is ρ = (2 ln 2/π)·B̂²·τ_min/N̂² (6.2 % here), computed here from the
    fitted values; N̂ scatters by 0.82 % (SD over 60 logs, including the few where a
    spurious Q takes 2-3 % off N), so a miss would be a 7 SD event. The χ² intervals of
    the previous method (±0.55 %) missed N in 3 of these 10 logs (in 58 % of the 60).
    """
    fits = list(population(CONFIG_A, 10, 100))
    missed = [(f.coefficients["N"].low, f.coefficients["N"].high) for f in fits
              if not f.coefficients["N"].low <= CONFIG_A["white"] <= f.coefficients["N"].high]
    assert not missed, missed
    for fit in fits:
        n, b = fit.coefficients["N"], fit.coefficients["B"]
        rho = 2 * math.log(2) / math.pi * b.value ** 2 * fit.tau_range[0] / n.value ** 2  # IEEE 952
        assert n.allowance == pytest.approx(rho, rel=1e-12)
        assert b.allowance == 0 and fit.coefficients["K"].allowance == 0
        lo, hi = n.sampling
        assert n.low < lo <= n.value <= hi < n.high  # the allowance only widens


def test_estimate_lies_inside_its_interval_for_a_weak_coefficient(tmp_path):
    """A K barely above 0 (a 4096 s log whose K² the fit finds at 0.26 of its SD).

    The χ² interval with ν = 2(ĉ/SD)² = 0.14 that the fit used to give put the estimate
    below its own interval (K 1.17e-7 rad/s^1.5, "interval" 1.38e-7 to 0.030): for
    ν < 0.2 the χ² 84 % point is below ν. Every interval now holds its estimate, at 1σ
    and at 3σ, in the fit and in the datasheet.
    """
    rate = synthetic_rate(2 ** 12, 1.0, N=0.1 * ARW, B=1.0 * DEG_H, K=0.05 * RRW, seed=17, tc_min=0.3)
    log = tmp_path / "weak.npy"
    np.save(log, rate / (math.pi / 180))
    fit = analyse_log(log, 1.0, unit="deg/s").fits["x"]
    k = fit.coefficients["K"]
    assert k.present and not k.significant
    for coef in fit.coefficients.values():
        if coef.present:
            assert coef.low <= coef.value <= coef.high < math.inf, coef
            lo3, hi3 = coef.interval(0.9973)
            assert lo3 <= coef.low and coef.high <= hi3 < math.inf
    out = tmp_path / "weak.yaml"
    assert main(["allan", str(log), "--rate", "1", "--unit", "deg/s", "-o", str(out)]) == 0
    entry = yaml.safe_load(out.read_text(encoding="utf-8"))["sensors"]["gyro"]["rate_random_walk"]
    lo, hi = entry["fit"]["interval"]
    assert lo <= entry["value"] <= hi
    published = entry["as_published"].split("interval ", 1)[1].split(")", 1)[0]
    low, high = (float(x) for x in published.split(" to "))
    assert low <= entry["value"] <= high, entry["as_published"]


def test_k_at_the_boundary_is_a_limit_that_budgets_count(tmp_path):
    """A log without rate random walk: the fit puts K at 0, the datasheet states its upper
    limit as a bound, and a budget with that sheet counts K at limit/√3 (1σ), not 0."""
    rate = synthetic_rate(2 ** 12, 10.0, N=0.1 * ARW, B=1.0 * DEG_H, K=0.0, seed=0, tc_min=0.03)
    log = tmp_path / "no-rrw.npy"
    np.save(log, rate / (math.pi / 180))
    analysis = analyse_log(log, 10.0, unit="deg/s")
    k = analysis.fits["x"].coefficients["K"]
    assert k.value == 0 and k.high > 0
    out = tmp_path / "no-rrw.yaml"
    assert main(["allan", str(log), "--rate", "10", "--unit", "deg/s", "-o", str(out),
                 "--date", "2024-01-02"]) == 0
    sheet = load_datasheet(out)
    value = sheet.values["gyro.rate_random_walk"]
    assert value.statistic == "limit" and value.level == "bound" and value.fit is None
    limit_si = k.high  # rad/s^1.5; the sheet rounds it up to 4 significant figures
    assert limit_si <= value.term_si <= limit_si * (1 + 1e-3)
    assert value.unit == "deg/h/sqrt(h)" and "upper limit" in value.as_published
    assert "fitted as 0" in sheet.notes
    spec = load_spec(ROOT / "specs" / "balanced.yaml")
    budget = compute_budget(spec_with_datasheet(spec, sheet))
    row = next(t for t in budget.terms if t.id == "gyro.rate_random_walk")
    level = spec.requirement.sigma
    assert row.given and row.azimuth_error > 0
    assert row.azimuth_error == pytest.approx(abs(row.sensitivity_si) * value.term_si / math.sqrt(3)
                                              * level, rel=1e-9)


def test_bootstrap_is_reproducible_and_costs_replicas(tmp_path: Path):
    """The same curve gives the same intervals (a fixed seed); another seed moves the
    ends by less than their bootstrap noise (200 replicas: ~0.1 of a half-width)."""
    rate = noise.power_law_rate(N_A, FS_A, rng=np.random.default_rng(1), **CONFIG_A)
    curve = allan_curve(rate, FS_A, "rate")
    a, b, c = fit_curve(curve), fit_curve(curve), fit_curve(curve, seed=1)
    for name in ("N", "B", "K"):
        x, y, z = a.coefficients[name], b.coefficients[name], c.coefficients[name]
        assert (x.low, x.high) == (y.low, y.high) and x.replicas == 200
        half = (x.sampling[1] - x.sampling[0]) / 2
        assert abs(z.sampling[0] - x.sampling[0]) < 0.4 * half
        assert abs(z.sampling[1] - x.sampling[1]) < 0.4 * half
