"""How well a Monte Carlo knows what it estimates: confidence intervals and verdicts.

Pure functions of arrays of simulated azimuth errors (rad). The simulated errors are
drawn about zero, so σ is estimated as the RMS about zero, σ̂² = m₂ = Σx²/n.

* σ: a bootstrap-t interval over the runs (:func:`sigma_interval`). The errors are not
  Gaussian in general (tilt signs drawn per run, uniform bounds, pulse counts), so the
  χ² interval, exact only for Gaussian errors, covers 82 % instead of 95 % on a
  tilt-sign mixture of kurtosis 5 (docs/model.md, "Simulation"). The delta method gives
  Var(log m₂) ≈ (m₄/m₂² − 1)/n for any distribution; the bootstrap takes the quantiles of
  the log m₂ studentised by that standard error from resamples of the runs instead of
  from a normal, which corrects for the skewness of m₂.
* A quantile q_p of |ΔA|: distribution-free, from order statistics. The number of
  runs below q_p is Binomial(n, p), so ranks l < u with P(l ≤ B < u) ≥ c bound it
  (the interval [|ΔA|_(l), |ΔA|_(u)] of the sorted errors).
* A verdict is ``met`` only when the whole interval is within the requirement,
  ``not_met`` when it is wholly outside, ``undecided`` otherwise.

References: docs/model.md, "Simulation"; for the bootstrap-t, Efron & Tibshirani, *An
Introduction to the Bootstrap* (1993), §12.5; for the order-statistic interval, Hahn &
Meeker, *Statistical Intervals* (1991), §5.2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

Verdict = Literal["met", "not_met", "undecided"]

LEVEL = 0.95
"""The confidence level of every interval reported."""


@dataclass(frozen=True)
class Interval:
    """An estimate and its two-sided confidence interval at :data:`LEVEL`."""

    estimate: float
    low: float
    high: float

    def scaled(self, factor: float) -> Interval:
        return Interval(self.estimate * factor, self.low * factor, self.high * factor)


BOOTSTRAP_RESAMPLES = 2000
"""Resamples of the runs per σ interval: the 2.5 % quantile of t* is then known to about
±0.06 (√(α(1−α)/B) over the density of t* there), 3 % of the half-width."""
BOOTSTRAP_SEED = 20240917
"""The bootstrap's own stream: the same errors always give the same interval."""
MIN_BOOTSTRAP_RUNS = 30
"""Below this many runs the σ interval is never narrower than the χ² one (see
:func:`sigma_interval`)."""
_BLOCK_ELEMENTS = 1 << 21
"""Resampled values held at once (memory ~16 MB a block, whatever the number of runs)."""

SigmaIntervalMethod = Literal["bootstrap_t", "bootstrap_t_or_chi2"]


def sigma_interval_method(runs: int) -> SigmaIntervalMethod:
    """How :func:`sigma_interval` forms the interval of ``runs`` errors (the documents say it):
    ``bootstrap_t``, or below :data:`MIN_BOOTSTRAP_RUNS` ``bootstrap_t_or_chi2`` (the wider)."""
    return "bootstrap_t" if runs >= MIN_BOOTSTRAP_RUNS else "bootstrap_t_or_chi2"


def kurtosis_about_zero(errors: np.ndarray) -> float:
    """m₄/m₂² of ``errors`` about zero (3 for Gaussian, 1.8 uniform, 1 for ±a); nan if all 0."""
    x = np.asarray(errors, dtype=float)
    scale = float(np.max(np.abs(x))) if x.size else 0.0
    if scale == 0:
        return math.nan
    y = (x / scale) ** 2
    return float(np.mean(y**2) / np.mean(y) ** 2)


def chi2_interval(errors: np.ndarray, level: float = LEVEL) -> Interval:
    """σ of zero-mean *Gaussian* errors (the RMS) with its χ² interval (n degrees of freedom).

    n·σ̂²/σ² ~ χ²(n), so [σ̂·√(n/χ²_{(1+c)/2}(n)), σ̂·√(n/χ²_{(1−c)/2}(n))]. Exact for Gaussian
    errors only: it covers 82 % on a tilt-sign mixture of kurtosis 5 and ~100 % on uniform
    errors (docs/model.md, "Simulation"); :func:`sigma_interval` uses it only as a floor.
    """
    from scipy.stats import chi2

    x = np.asarray(errors, dtype=float).reshape(-1)
    n = x.size
    if n == 0:
        return Interval(math.nan, math.nan, math.nan)
    rms = float(np.sqrt(np.mean(x**2)))
    upper_q, lower_q = chi2.ppf((1 + level) / 2, n), chi2.ppf((1 - level) / 2, n)
    return Interval(rms, rms * math.sqrt(n / upper_q), rms * math.sqrt(n / lower_q))


def sigma_interval(errors: np.ndarray, level: float = LEVEL, *,
                   resamples: int = BOOTSTRAP_RESAMPLES, seed: int = BOOTSTRAP_SEED) -> Interval:
    """σ of zero-mean errors (the RMS about zero) with its bootstrap-t interval over the runs.

    Formula: σ̂² = m₂ = Σx²/n, k̂ = m₄/m₂² (moments about zero) and the delta-method
    standard error of log m₂, se = √((k̂ − 1)/n) (Var m₂ = (μ₄ − μ₂²)/n). From B resamples
    of the n runs (with replacement) t* = (log m₂* − log m₂)/se*, se* from the resample's own
    k̂*; with t*_α the α quantile the interval of σ is
    [σ̂·exp(−t*_{(1+c)/2}·se/2), σ̂·exp(−t*_{(1−c)/2}·se/2)].

    Assumptions: the runs are independent draws of one distribution with a finite fourth
    moment; no Gaussian shape. The bootstrap-t's coverage error is O(1/n) for a smooth
    statistic; a heavy tail that the sample has not shown cannot be corrected for. Below
    :data:`MIN_BOOTSTRAP_RUNS` runs the sample kurtosis is too unsure (bounded by n, and a
    small sample rarely shows a tail): the interval is then the wider of this one and the
    Gaussian :func:`chi2_interval`, on both ends. Measured coverage: docs/model.md,
    "Simulation".

    Edge cases: all errors 0 gives [0, 0]; one run, or resamples that show no spread at all
    (n ≤ 3), give an unbounded interval [0, ∞). Deterministic: the resamples come from ``seed``.
    """
    x = np.asarray(errors, dtype=float).reshape(-1)
    n = x.size
    if n == 0:
        return Interval(math.nan, math.nan, math.nan)
    scale = float(np.max(np.abs(x)))
    if scale == 0:
        return Interval(0.0, 0.0, 0.0)
    rms = float(np.sqrt(np.mean(x**2)))
    interval = _bootstrap_interval(x / scale, level, resamples, seed).scaled(scale)
    if sigma_interval_method(n) == "bootstrap_t":
        return interval
    gaussian = chi2_interval(x, level)
    return Interval(rms, min(interval.low, gaussian.low), max(interval.high, gaussian.high))


def _bootstrap_interval(x: np.ndarray, level: float, resamples: int, seed: int) -> Interval:
    """The bootstrap-t interval of the RMS of ``x`` (scaled to |x| ≤ 1: x⁴ cannot underflow)."""
    n = x.size
    sq = x**2
    m2, m4 = float(np.mean(sq)), float(np.mean(sq**2))
    rms = math.sqrt(m2)
    if n == 1:
        return Interval(rms, 0.0, math.inf)
    spread = max(m4 / m2**2 - 1.0, 0.0)        # k̂ − 1
    if spread <= 1e-12:                        # every |x| equal
        return Interval(rms, rms, rms)
    se = math.sqrt(spread / n)
    t = _bootstrap_t(sq, m2, resamples, seed)
    alpha = (1 - level) / 2
    t_low, t_high = np.quantile(t, [alpha, 1 - alpha], method="inverted_cdf")
    return Interval(rms, rms * _exp(-0.5 * float(t_high) * se), rms * _exp(-0.5 * float(t_low) * se))


def _exp(value: float) -> float:
    """exp that gives 0 and ∞ for ∓∞ and for what would overflow."""
    return math.inf if value > 700 else math.exp(value)


def _bootstrap_t(sq: np.ndarray, m2: float, resamples: int, seed: int) -> np.ndarray:
    """t* = (log m₂* − log m₂)/se* of ``resamples`` resamples of the squared errors ``sq``.

    A resample without spread (se* = 0) has t* = ±∞ by the sign of log m₂* − log m₂.
    """
    n = sq.size
    rng = np.random.default_rng(seed)
    block = max(1, _BLOCK_ELEMENTS // n)
    out = np.empty(resamples)
    for start in range(0, resamples, block):
        rows = min(block, resamples - start)
        draw = sq[rng.integers(0, n, size=(rows, n))]
        b2 = draw.mean(axis=1)
        b4 = np.mean(draw**2, axis=1)
        spread = np.maximum(b4 / b2**2 - 1.0, 0.0)
        diff = np.log(b2) - math.log(m2)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = diff / np.sqrt(spread / n)
        out[start:start + rows] = np.where(spread > 1e-12, t, np.where(diff > 0, np.inf, -np.inf))
    return out


def quantile_interval(errors: np.ndarray, probability: float, level: float = LEVEL) -> Interval:
    """The ``probability`` quantile of |ΔA| and its distribution-free order-statistic interval.

    ``high`` is +inf when there are too few runs for an upper bound at ``level``.
    """
    from scipy.stats import binom

    a = np.sort(np.abs(np.asarray(errors, dtype=float)))
    n = a.size
    if n == 0:
        return Interval(math.nan, math.nan, math.nan)
    estimate = float(np.quantile(a, probability))
    alpha = (1 - level) / 2
    lo_rank = int(binom.ppf(alpha, n, probability))           # P(B < lo_rank) ≤ α
    hi_rank = int(binom.ppf(1 - alpha, n, probability)) + 1   # P(B ≥ hi_rank) ≤ α
    low = float(a[lo_rank - 1]) if lo_rank >= 1 else 0.0
    high = float(a[hi_rank - 1]) if hi_rank <= n else math.inf
    return Interval(estimate, low, high)


def verdict(interval: Interval, requirement: float) -> Verdict:
    """``met`` if the whole interval is within ``requirement``, ``not_met`` if wholly above."""
    if interval.high <= requirement:
        return "met"
    if interval.low > requirement:
        return "not_met"
    return "undecided"


def runs_to_decide(estimate: float, requirement: float, level: float = LEVEL,
                   kurtosis: float = 3.0) -> int | None:
    """About how many runs make the σ interval exclude the requirement (None if it is on it).

    The interval's relative half-width is ≈ z·√((k − 1)/(4n)) (the delta method for the RMS,
    k = m₄/m₂² of the errors, 3 for Gaussian ones: z/√(2n)), z the two-sided normal quantile;
    it excludes the requirement once that is below |requirement − estimate|/estimate, i.e.
    n ≈ (z·estimate·√((k − 1)/4)/|requirement − estimate|)². A ``kurtosis`` that is not a
    number (no spread measured) is taken as Gaussian.
    """
    from statistics import NormalDist

    gap = abs(requirement - estimate)
    if gap == 0 or not math.isfinite(estimate):
        return None
    k = kurtosis if math.isfinite(kurtosis) and kurtosis > 1 else 3.0
    z = NormalDist().inv_cdf((1 + level) / 2)
    return math.ceil((z * estimate * math.sqrt((k - 1) / 4) / gap) ** 2)
