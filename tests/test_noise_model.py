"""The power-law noise generator (gyroreq/model/noise.py) and its exact Allan variance.

The Allan variances here are computed apart from the package: an overlapping estimator
written out below (second differences of the cumulated rate), and the flicker sum's limit
M → ∞ by numerical quadrature, beside the closed forms of IEEE Std 952 Annex C.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from gyroreq.model import noise

LN2 = math.log(2.0)


def overlapping_avar(rate: np.ndarray, fs: float, m: int) -> float:
    """The overlapping Allan variance at τ = m/fs: mean of (x[i+2m] − 2x[i+m] + x[i])²/(2τ²)."""
    tau0 = 1.0 / fs
    x = np.concatenate([[0.0], np.cumsum(rate)]) * tau0
    d = x[2 * m:] - 2 * x[m:-m] + x[:-2 * m]
    return float(np.mean(d ** 2) / (2 * (m * tau0) ** 2))


def continuum_ratio(m: int) -> float:
    """lim M→∞ of the flicker sum / (2 ln 2/π) at a fixed m: (1/ln 2)∫₀^{π/2} sin⁴(mu)/(m² sin²u)·du/u."""
    value, _ = quad(lambda u: math.sin(m * u) ** 4 / (m * m * math.sin(u) ** 2) / u, 0.0,
                    math.pi / 2, limit=500)
    return value / LN2


def test_flicker_is_the_closed_form_well_inside_its_band():
    """IEEE 952's σ² = (2 ln 2/π)·B² between the band limits; bent at both ends as documented."""
    n = 2 ** 16
    size = noise.synthesis_length(n)
    assert size >= noise.FLICKER_PADDING * n and size % 2 == 0
    m = 2 ** np.arange(0, 15)
    ratio = noise.flicker_avar(m, size) / noise.FLICKER_FACTOR
    assert pytest.approx(2 * LN2 / math.pi, rel=1e-15) == noise.FLICKER_FACTOR
    inside = (m >= 8) & (m <= size // 32)
    np.testing.assert_allclose(ratio[inside], 1.0, atol=0.01)
    # The top of the band: the sum tends to the quadrature of its M → ∞ limit (1.19 at m = 1).
    for k, mi in enumerate(m[:4]):
        assert ratio[k] == pytest.approx(continuum_ratio(int(mi)), rel=2e-3), mi
    # The bottom: nothing below f_l = 1/(M τ0); at τ = M/16 (a quarter of a record M/4)
    # the continuum estimate of the missing part, ∫₀^{π/16} x dx / ln 2 = 2.8 %, bounds the deficit.
    last = ratio[m == size // 16][0]
    assert 1 - (math.pi / 16) ** 2 / 2 / LN2 < last < 1.0


@pytest.mark.parametrize("component", ["white", "flicker", "random_walk", "all"])
def test_generator_has_its_exact_allan_variance(component):
    """Mean overlapping AVAR of 200 logs of 4096 samples vs :func:`power_law_avar`.

    Sampling error: the SE of the mean over 200 logs is the SD across logs / √200; asserted
    within 4 SE at each m (the 6 m together: a false failure has probability < 4·10⁻⁴).
    """
    n, fs, logs = 4096, 10.0, 200
    coefficients = {"white": 0.3, "flicker": 0.2, "random_walk": 0.05}
    if component != "all":
        coefficients = {k: (v if k == component else 0.0) for k, v in coefficients.items()}
    m = np.array([1, 2, 8, 32, 128, 512])
    rng = np.random.default_rng(20240)
    est = np.array([[overlapping_avar(noise.power_law_rate(n, fs, rng=rng, **coefficients), fs, int(mi))
                     for mi in m] for _ in range(logs)])
    exact = noise.power_law_avar(m, fs, n, **coefficients)
    se = est.std(axis=0, ddof=1) / math.sqrt(logs)
    assert np.all(np.abs(est.mean(axis=0) - exact) <= 4 * se), (est.mean(axis=0) / exact, se / exact)


def test_white_and_random_walk_terms_are_the_closed_forms():
    """N²/τ and K²(τ/3 + τ0²/(6τ)): the discrete random walk's sum, exactly."""
    fs, tau0 = 100.0, 0.01
    m = np.array([1.0, 10.0, 1000.0])
    tau = m * tau0
    np.testing.assert_allclose(noise.power_law_avar(m, fs, 10 ** 6, white=2.0), 4.0 / tau, rtol=1e-14)
    rrw = noise.power_law_avar(m, fs, 10 ** 6, random_walk=3.0)
    np.testing.assert_allclose(rrw, 9.0 * (tau / 3 + tau0 ** 2 / (6 * tau)), rtol=1e-14)


def test_flicker_samples_have_the_variance_of_their_spectrum():
    """Var(y) = Σ_{0<k<M/2} q_k = (B²/π)·Σ 1/k: 400 logs, within 4 SE of the mean variance."""
    n, b, logs = 1024, 0.7, 400
    size = noise.synthesis_length(n)
    expected = b ** 2 / math.pi * float(np.sum(1.0 / np.arange(1, size // 2)))
    rng = np.random.default_rng(5)
    var = np.array([np.mean(noise.flicker_rate(n, b, rng) ** 2) for _ in range(logs)])
    assert abs(var.mean() - expected) <= 4 * var.std(ddof=1) / math.sqrt(logs)


def test_generator_is_reproducible_and_band_is_documented():
    a = noise.power_law_rate(500, 4.0, white=1.0, flicker=1.0, random_walk=1.0,
                             rng=np.random.default_rng(3))
    b = noise.power_law_rate(500, 4.0, white=1.0, flicker=1.0, random_walk=1.0,
                             rng=np.random.default_rng(3))
    np.testing.assert_array_equal(a, b)
    low, high = noise.flicker_band(500, 4.0)
    assert high == 2.0 and low == pytest.approx(4.0 / noise.synthesis_length(500))
    assert low <= 4.0 / (noise.FLICKER_PADDING * 500)
