"""The distribution of the total azimuth error from the inputs' declared distributions.

One unit's error is ΔA = Σ_i Σ_kr c_ikr·x_ikr, the sum over the terms i of their independent
zero-mean draws x_ikr per component k and time-law factor r (docs/model.md, "Readings",
"Probability of meeting"), each distributed as its input declares:

* a value at kσ (``sigma: 1 | 2 | 3``, a datasheet's 1σ, ±3σ limits, fitted values): normal
  of 1σ value/k;
* a bound ±a (``sigma: bound``, a datasheet's ``limit``): uniform on ±a (1σ a/√3);
* a pulse value: the count error of a pulse counter, triangular (1σ μ/√6, "Quantisation"),
  i.e. the sum of two independent uniforms of half its half-width;
* a noise density: the average of white or walking noise over T, normal.

P(|ΔA| ≤ X) is then not erf(X/(σ√2)) unless every draw is normal. It is computed by
numerical convolution (:func:`probability_within`): the normal draws add to one normal of
σ_G = √Σσ², the uniform ones are convolved on a lattice. This module is numbers only; the
per-draw coefficients come from :func:`gyroreq.model.strict.draw_coefficients`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from gyroreq.model import strict
from gyroreq.model.operating_point import ModelOptions, OperatingPoint, estimator
from gyroreq.terms import TERM_BY_ID

Shape = Literal["normal", "uniform", "triangular"]

GRID_CELLS_PER_SIGMA = 1000
"""Lattice cells per total 1σ: the lattice's rounding adds ~(m + 1)/12 cells² of variance
(m uniform draws), a relative 4e-6 for m = 50, far below the 4 digits reported."""

FOLD_CELLS = 2.0
"""A uniform draw narrower than this many cells is added to the normal part (its a²/3)."""


def input_shape(term_id: str, statistic: float | str | None) -> Shape:
    """The declared distribution of one term's draws (module docstring).

    ``statistic`` is the level the value is given at (a number k for kσ, or ``"bound"``).
    """
    term = TERM_BY_ID[term_id]
    if term.characteristic:
        return "triangular" if term.nature == "quantization" else "normal"
    return "uniform" if statistic == "bound" else "normal"


@dataclass(frozen=True)
class TotalDistribution:
    """ΔA as a normal of 1σ ``normal_sigma`` plus independent uniforms on ±``uniform`` (rad)."""

    normal_sigma: float
    uniform: tuple[float, ...] = ()

    @property
    def gaussian(self) -> bool:
        """Whether every draw is normal (then P is erf(X/(σ√2)) exactly)."""
        return not self.uniform

    @property
    def sigma(self) -> float:
        """The total's 1σ: √(σ_G² + Σa²/3)."""
        return math.sqrt(self.normal_sigma**2 + sum(a * a for a in self.uniform) / 3.0)

    def probability_within(self, requirement: float) -> float:
        """P(|ΔA| ≤ requirement): :func:`probability_within`."""
        return probability_within(requirement, self.normal_sigma, self.uniform)


def term_draws(shape: Shape, sigma: float, coefficients: Iterable[float]) -> TotalDistribution:
    """One term's draws: its 1σ azimuth error ``sigma`` (rad) shared over its independent draws
    in proportion to their coefficients c_kr (signs do not matter: the draws are symmetric).

    Normal: one normal of ``sigma``. Uniform: draw j is uniform on ±√3·σ_j with
    σ_j = sigma·|c_j|/‖c‖. Triangular: each draw is two uniforms on ±√6·σ_j/2 (the sum has
    half-width √6·σ_j and variance σ_j²). Coefficients that are all zero (a term the strict
    linearisation does not see while the model's form does) count as one draw.
    """
    if sigma <= 0:
        return TotalDistribution(0.0)
    if shape == "normal":
        return TotalDistribution(sigma)
    c = np.abs(np.asarray(list(coefficients), dtype=float).reshape(-1))
    norm = float(np.sqrt(np.sum(c**2)))
    parts = c / norm * sigma if norm > 0 else np.array([sigma])
    parts = parts[parts > 0]
    if shape == "uniform":
        return TotalDistribution(0.0, tuple(float(p) for p in math.sqrt(3.0) * parts))
    halves = math.sqrt(6.0) / 2 * parts
    return TotalDistribution(0.0, tuple(float(h) for h in np.repeat(halves, 2)))


def combine(parts: Iterable[TotalDistribution]) -> TotalDistribution:
    """The sum of independent totals."""
    variance = 0.0
    uniform: list[float] = []
    for part in parts:
        variance += part.normal_sigma**2
        uniform.extend(part.uniform)
    return TotalDistribution(math.sqrt(variance), tuple(uniform))


def total_distribution(op: OperatingPoint, options: ModelOptions, sigmas: Mapping[str, float],
                       shapes: Mapping[str, Shape]) -> TotalDistribution:
    """The distribution of ΔA at the σ reading from each term's 1σ and declared shape.

    ``sigmas``: term id → its 1σ azimuth error (rad) under ``options`` (the σ reading's, as
    the budget reports it); ``shapes``: term id → :func:`input_shape`. The share of each draw
    comes from the strict linearisation of the modelled estimator at the case where the term's
    σ-reading figure is largest (the case its sensitivity is taken at, "Combining terms"),
    whatever the model's form; the term's σ is kept as given. The terms are independent and
    each is at its own worst case, as in the RSS.
    """
    lin_options = replace(options, form="strict", algorithm=estimator(op, options))
    parts = []
    for tid, sigma in sigmas.items():
        shape = shapes.get(tid, "normal")
        coefficients: np.ndarray = np.ones(1)
        if shape != "normal" and sigma > 0:
            coefficients = worst_case_draw_coefficients(op, lin_options, tid)
        parts.append(term_draws(shape, sigma, coefficients))
    return combine(parts)


def worst_case_draw_coefficients(op: OperatingPoint, options: ModelOptions, term_id: str) -> np.ndarray:
    """c_kr (flattened) of one term at the case where its combined figure under the (strict)
    ``options`` is largest (:func:`gyroreq.model.strict.draw_coefficients`)."""
    _, lin = strict.evaluation(op, options)
    figure = strict.combined(strict.coefficients(lin, op, options, term_id),
                             TERM_BY_ID[term_id].nature, options)
    worst = int(np.argmax(figure))
    return strict.draw_coefficients(lin, op, options, term_id)[worst].reshape(-1)


def probability_within(requirement: float, normal_sigma: float, uniform: Iterable[float] = ()) -> float:
    """P(|G + Σ_j U_j| ≤ X) for G ~ N(0, σ_G²) and independent U_j uniform on ±a_j.

    Method (numerical convolution): with s the total 1σ, a lattice of step h = s/1000; each
    U_j of half-width a_j ≥ 2h is put on the lattice by its exact mass in each cell
    [(i − ½)h, (i + ½)h] (a narrower one joins G with variance a_j²/3); their convolution V
    is formed in one FFT from the closed-form transforms of the cell masses (full cells h/2a_j,
    the two end cells the remainder: a Dirichlet kernel plus a cosine). Each lattice mass is
    spread over its cell and convolved with G in closed form, so
    P = Σ_i p_i·[E Φ((X − v_i − J)/σ_G) − E Φ((−X − v_i − J)/σ_G)], J ~ U(±h/2), with
    E Φ((c − J)/σ) = (σ/h)·[Ψ((c + h/2)/σ) − Ψ((c − h/2)/σ)], Ψ(u) = u·Φ(u) + φ(u)
    (σ_G = 0: the fraction of the cell within ±X). No uniforms: erf(X/(σ_G√2)).

    Accuracy: the lattice adds (m + 1)·h²/12 of variance (m draws), a relative ~1e-5; a jump
    of the density (one uniform and no normal part) is resolved to one cell. Reference:
    docs/model.md, "Readings" (probability of meeting).
    """
    x = float(requirement)
    widths = [float(a) for a in uniform if a > 0]
    variance = float(normal_sigma) ** 2
    total = math.sqrt(variance + sum(a * a for a in widths) / 3.0)
    if total == 0:
        return 1.0 if x >= 0 else 0.0
    h = total / GRID_CELLS_PER_SIGMA
    wide = [a for a in widths if a >= FOLD_CELLS * h]
    variance += sum(a * a for a in widths if a < FOLD_CELLS * h) / 3.0
    sigma = math.sqrt(variance)
    if not wide:
        return math.erf(x / (sigma * math.sqrt(2.0)))
    masses, positions = _lattice_sum(np.array(wide), h)
    keep = masses > 1e-300
    masses, positions = masses[keep], positions[keep]
    return float(np.clip(np.sum(masses * (_smoothed_cdf(x - positions, sigma, h)
                                          - _smoothed_cdf(-x - positions, sigma, h))), 0.0, 1.0))


def _lattice_sum(widths: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Masses and positions (rad) of Σ_j U_j on the lattice i·h (each U_j by its cell masses:
    h/2a in the cells |i| ≤ M wholly inside ±a, the rest e in each end cell ±(M + 1))."""
    full = np.floor(widths / h - 0.5).astype(int)   # M
    reach = int(np.sum(full + 1))                   # the sum lies within |i| ≤ reach
    n = 1 << (2 * reach).bit_length()               # ≥ 2·reach + 1: no wrap-around
    omega = 2 * np.pi * np.arange(n // 2 + 1) / n
    transform = np.ones_like(omega)
    half = np.sin(omega / 2)
    kinds, counts = np.unique(np.stack([widths, full.astype(float)], 1), axis=0, return_counts=True)
    for (a, m), count in zip(kinds, counts, strict=True):    # equal draws (a triangle's two) once
        e = (a - (m + 0.5) * h) / (2 * a)
        with np.errstate(invalid="ignore", divide="ignore"):
            dirichlet = np.where(half == 0, 2 * m + 1, np.sin((m + 0.5) * omega) / half)
        transform *= (h / (2 * a) * dirichlet + 2 * e * np.cos((m + 1) * omega)) ** count
    masses = np.clip(np.fft.irfft(transform, n), 0.0, None)
    masses /= masses.sum()
    index = np.arange(n)
    positions = np.where(index < n // 2, index, index - n) * h
    return masses, positions


def _smoothed_cdf(c: np.ndarray, sigma: float, h: float) -> np.ndarray:
    """E Φ((c − J)/σ) for J uniform on ±h/2 (σ = 0: P(J ≤ c))."""
    if sigma == 0:
        return np.clip(c / h + 0.5, 0.0, 1.0)
    out = (c > 0).astype(float)
    near = np.abs(c) < h / 2 + 12 * sigma              # beyond, Φ is 0 or 1 to 2e-33
    cn = c[near]
    out[near] = sigma / h * (_psi((cn + h / 2) / sigma) - _psi((cn - h / 2) / sigma))
    return out


_ERFC = np.frompyfunc(math.erfc, 1, 1)


def erfc(x: np.ndarray) -> np.ndarray:
    """The complementary error function elementwise (``math.erfc``; numpy has none)."""
    return np.asarray(_ERFC(np.asarray(x, dtype=float)), dtype=float)


def _psi(u: np.ndarray) -> np.ndarray:
    """Ψ(u) = u·Φ(u) + φ(u), the antiderivative of the normal CDF (Ψ(u) → 0 as u → −∞)."""
    u = np.asarray(u, dtype=float)
    cdf = 0.5 * erfc(-u / math.sqrt(2.0))
    return u * cdf + np.exp(-0.5 * u * u) / math.sqrt(2 * math.pi)
