"""Power-law rate noise with a known Allan variance: white, flicker and random-walk rate.

A sensor's rate output as the sum of three independent Gaussian processes, the IEEE Std
952-1997 Annex C terms N (white rate: angle random walk), B (flicker rate: bias
instability) and K (random-walk rate), sampled at ``rate_hz`` (τ0 = 1/rate_hz):

* white: independent samples of SD N/√τ0;
* flicker by spectral synthesis: a stationary process on a circle of M samples
  (M ≥ :data:`FLICKER_PADDING` × n; the first n are returned) whose spectrum is
  S(f) = B²/(2π f) at every Fourier frequency f_k = k/(M τ0), 0 < k < M/2, and zero at
  f = 0 and at the Nyquist frequency: independent Gaussian Fourier coefficients of
  variance q_k = 2 S(f_k)/(M τ0) = B²/(π k) each (the white noise of the same convention
  has S = N²);
* random-walk rate: the cumulative sum of independent steps of SD K·√τ0.

The overlapping Allan variance of the sum has the expectation (:func:`power_law_avar`,
exact for these discrete processes, at τ = m τ0)::

    σ²(τ) = N²/τ + Σ_k q_k · 2 sin⁴(π k m/M) / (m² sin²(π k/M)) + K² (τ/3 + τ0²/(6τ))

Well inside the band f_l = 1/(M τ0) ≪ 1/τ ≪ f_h = 1/(2 τ0) the flicker sum is the
closed form (2 ln 2/π)·B² of IEEE Std 952 (σ = 0.6643·B: ∫₀^∞ sin⁴x/x³ dx = ln 2). The
band limits bend it at both ends. At the top, the discrete spectrum up to the Nyquist
frequency gives more than the closed form: 1.19 × at m = 1, 1.09 × at m = 2, 1.03 × at
m = 4, within 1 % from m = 8 (the limit M → ∞ of the sum, (1/ln 2)∫₀^{π/2} sin⁴(m u)/
(m² sin² u)·du/u at m = 1 … 4). At the bottom, no power below f_l: within 1 % up to
m = M/32 and 0.995 × at m = M/16, the longest τ (a quarter of the record) when M = 4 n.
docs/model.md, "Allan fit".
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

FLICKER_FACTOR = 2.0 * math.log(2.0) / math.pi
"""2 ln 2/π: the Allan variance of flicker rate noise of coefficient B is FLICKER_FACTOR·B²."""

FLICKER_PADDING = 4
"""The flicker circle is at least this many times the record (its lowest frequency a
quarter of the record's): the closed form then holds to 0.5 % at a quarter of the record."""


def synthesis_length(n: int, padding: int = FLICKER_PADDING) -> int:
    """M: the even FFT-friendly length (≥ padding·n) of the circle the flicker is drawn on."""
    from scipy.fft import next_fast_len

    size = int(next_fast_len(max(2, padding * int(n)), real=True))
    while size % 2:
        size = int(next_fast_len(size + 1, real=True))
    return size


def flicker_band(n: int, rate_hz: float, padding: int = FLICKER_PADDING) -> tuple[float, float]:
    """(f_l, f_h) in Hz: the lowest and highest frequency of the synthesised flicker."""
    size = synthesis_length(n, padding)
    return rate_hz / size, rate_hz / 2.0


def power_law_rate(n: int, rate_hz: float, *, white: float = 0.0, flicker: float = 0.0,
                   random_walk: float = 0.0, rng: np.random.Generator,
                   padding: int = FLICKER_PADDING) -> np.ndarray:
    """n rate samples of white (N = ``white``), flicker (B) and random-walk (K) rate noise.

    Parameters
    ----------
    n, rate_hz
        Samples and sample rate (Hz).
    white, flicker, random_walk
        N (rate/√Hz, e.g. rad/√s), B (rate) and K (rate·√Hz), in consistent SI units;
        the samples are rates in the same unit as B.
    rng
        The random generator (the draw order: white, flicker, random walk).
    padding
        The flicker circle length M ≥ padding·n (see the module docstring).

    Returns
    -------
    numpy.ndarray
        Float64 rates, shape (n,). Assumptions: Gaussian, stationary except the random
        walk (which starts at 0); docs/model.md, "Allan fit".
    """
    tau0 = 1.0 / rate_hz
    rate = np.zeros(n)
    if white > 0:
        rate += rng.standard_normal(n) * (white / math.sqrt(tau0))
    if flicker > 0:
        rate += flicker_rate(n, flicker, rng, padding)
    if random_walk > 0:
        rate += np.cumsum(rng.standard_normal(n)) * (random_walk * math.sqrt(tau0))
    return rate


def flicker_rate(n: int, flicker: float, rng: np.random.Generator,
                 padding: int = FLICKER_PADDING) -> np.ndarray:
    """n samples of flicker rate noise of coefficient B = ``flicker`` (spectral synthesis).

    Fourier coefficient k (0 < k < M/2) of variance q_k = B²/(π k) on each of its cosine and
    sine, none at k = 0 and k = M/2: y_j = Σ_k √q_k (a_k cos 2πjk/M + b_k sin 2πjk/M).
    The spectrum does not depend on the sample rate: B²/(2π f) at f_k = k/(M τ0).
    """
    size = synthesis_length(n, padding)
    half = size // 2
    k = np.arange(1, half)
    amplitude = (size / 2.0) * flicker / np.sqrt(math.pi * k)
    spectrum = np.zeros(half + 1, dtype=np.complex128)
    spectrum[1:half] = amplitude * (rng.standard_normal(half - 1) - 1j * rng.standard_normal(half - 1))
    return np.fft.irfft(spectrum, size)[:n]


def flicker_avar(m: Sequence[int] | np.ndarray, size: int, chunk: int = 1 << 20) -> np.ndarray:
    """The exact Allan variance of :func:`flicker_rate` per unit B², at averaging factors m.

    Σ_{0<k<M/2} (1/(π k)) · 2 sin⁴(π k m/M) / (m² sin²(π k/M)) for a circle of M = ``size``.
    """
    m = np.asarray(m, dtype=np.float64)
    out = np.zeros(m.size)
    for start in range(1, size // 2, chunk):
        k = np.arange(start, min(start + chunk, size // 2), dtype=np.float64)
        x = np.pi * k / size
        base = 2.0 / (np.pi * k * np.sin(x) ** 2)
        for i, mi in enumerate(m):
            out[i] += float(np.sum(base * np.sin(x * mi) ** 4)) / mi ** 2
    return out


def power_law_avar(m: Sequence[int] | np.ndarray, rate_hz: float, n: int, *, white: float = 0.0,
                   flicker: float = 0.0, random_walk: float = 0.0,
                   padding: int = FLICKER_PADDING) -> np.ndarray:
    """The expected overlapping Allan variance of :func:`power_law_rate` at τ = m τ0.

    White N²/τ and random walk K²(τ/3 + τ0²/(6τ)) (the discrete sum of a cumulated white
    sequence, exactly); flicker B²·:func:`flicker_avar`. See the module docstring for the
    band limits within which the flicker term is (2 ln 2/π)·B².
    """
    m = np.asarray(m, dtype=np.float64)
    tau0 = 1.0 / rate_hz
    tau = m * tau0
    avar = white ** 2 / tau + random_walk ** 2 * (tau / 3.0 + tau0 ** 2 / (6.0 * tau))
    if flicker > 0:
        avar = avar + flicker ** 2 * flicker_avar(m, synthesis_length(n, padding))
    return avar
