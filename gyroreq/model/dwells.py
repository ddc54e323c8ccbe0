"""How errors average over the dwells of a procedure, and how the dwells are demodulated.

How an error varies over the dwells is its *time law* (:data:`gyroreq.terms.Term.time`).
:func:`time_factors` gives, per law, a matrix L (P × r) such that the error's effect on
the dwell means is L·z·x for r independent unit factors z (deterministic laws: r = 1,
z = 1). :func:`demodulation` gives the estimator's linear front end: the case-frame mean
outputs Σ_p D_p·m_p from the dwell means m_p (docs/model.md, "Multi-position alignment").
Pure functions of floats and arrays; no units, no I/O.
"""

from __future__ import annotations

import math

import numpy as np

from gyroreq.model.operating_point import REPEATABILITY_LAWS
from gyroreq.model.procedure import Procedure

TIME_LAWS: tuple[str, ...] = ("constant", "in_run", "pulse", "white", "walk", "stop", "turn")
"""``constant``: the same in every dwell; ``in_run``: the in-run bias change under the
model's ``in_run`` law; ``pulse``: one pulse count per dwell, independent; ``white``: white
noise averaged over each dwell; ``walk``: a random walk from turn-on; ``stop``: one
independent error per stop after a turn; ``turn``: a bias change at every turn, under the
repeatability law (:data:`REPEATABILITY_LAWS`)."""


def random_walk_covariance(intervals: np.ndarray | list[tuple[float, float]]) -> np.ndarray:
    """Cov(mean_p, mean_q) of a unit Wiener process W(t) averaged over each interval.

    E[W(s)W(t)] = min(s, t), so Cov = ∫_{I_p}∫_{I_q} min(s, t) ds dt / (|I_p|·|I_q|). For
    disjoint intervals, the earlier one [a, b] before [c, d]: (a + b)/2 (the earlier
    midpoint); for the same interval [a, a + L]: a + L/3. One interval [0, T]: T/3.
    """
    intervals = np.asarray(intervals, dtype=float)
    start, end = intervals[:, 0], intervals[:, 1]
    mid = (start + end) / 2
    earlier = np.minimum.outer(mid, mid)
    same = start + (end - start) / 3
    cov = earlier.copy()
    np.fill_diagonal(cov, same)
    return cov


def _factor(cov: np.ndarray) -> np.ndarray:
    """L with L·Lᵀ = cov (symmetric square root: exact for semidefinite matrices)."""
    values, vectors = np.linalg.eigh(cov)
    return vectors * np.sqrt(np.clip(values, 0.0, None))


def time_factors(procedure: Procedure, total_time: float, law: str, in_run: str = "ramp",
                 in_run_weight: float | None = None,
                 repeatability: str = "independent") -> np.ndarray:
    """L (P × r): the error's effect on the dwell means per unit of the error.

    ``constant``: ones (a body-frame constant; cancels where the demodulation sums to 0).
    ``in_run`` (δω, the 1σ change over T): ``ramp`` b = δω·t/T, mean over dwell p
    δω·t̄_p/T (t̄_p its midpoint; one dwell: ½); ``random_walk`` b = δω·W(t/T), covariance
    :func:`random_walk_covariance`/T (one dwell: 1/3); ``step``: ones; an explicit
    ``in_run_weight`` w (one position only): w.
    ``pulse``: 1/T_d on the diagonal (each dwell's count wrong by its own pulse).
    ``white`` (density N): 1/√T_d on the diagonal (independent dwell means, var N²/T_d).
    ``walk`` (K): the covariance of K·W(t) from turn-on (one dwell: T/3, so √(T/3)).
    ``stop``: one unit column per stop after the first (a turn's angle error ε_j, 1σ, is
    shared by the dwells at that stop); none without turns.
    ``turn`` (Δ, 1σ), under the ``repeatability`` law (:data:`REPEATABILITY_LAWS`):
    ``independent``: one unit column per stop after the first (the stop's own bias offset
    δ_s, shared by its dwells: the columns of ``stop``); ``cumulative``: one unit column per
    turn, ones from that turn on (a bias step Δ_j at turn j, kept). None without turns.
    """
    n = procedure.positions
    if law == "constant":
        return np.ones((n, 1))
    if law == "in_run":
        if in_run_weight is not None:
            return np.full((n, 1), in_run_weight)
        if in_run == "step":
            return np.ones((n, 1))
        intervals = np.asarray(procedure.intervals(total_time))
        if in_run == "ramp":
            return (intervals.mean(axis=1) / total_time)[:, None]
        return _factor(random_walk_covariance(intervals) / total_time)
    dwell = procedure.dwell(total_time)
    if law == "pulse":
        return np.eye(n) / dwell
    if law == "white":
        return np.eye(n) / math.sqrt(dwell)
    if law == "walk":
        return _factor(random_walk_covariance(procedure.intervals(total_time)))
    stops = np.asarray(procedure.stops())
    later = np.arange(1, stops.max() + 1)[None, :]
    if law == "stop" or (law == "turn" and repeatability == "independent"):
        return (stops[:, None] == later).astype(float)
    if law == "turn" and repeatability == "cumulative":
        return (stops[:, None] >= later).astype(float)
    if law == "turn":
        raise ValueError(f"unknown repeatability law {repeatability!r}: expected one of "
                         f"{', '.join(REPEATABILITY_LAWS)}")
    raise ValueError(f"unknown time law {law!r}")


def single_axis_mode(procedure: Procedure) -> str:
    """How one gyro's dwells determine the azimuth.

    ``plain``: one direction (no turn): today's single-axis estimator, the bias stays.
    ``opposed``: two opposite directions (0° and 180°): the half-difference is the rate
    along the first direction, free of the bias; the single-axis estimator on it.
    ``full``: at least three directions that separate the two horizontal components from the
    bias (rank 3 of H_p = [−sin β_p, cos β_p, 1]): both components, the case heading by
    :func:`gyroreq.model.alignment.azimuth_single_axis_indexed`.
    Raises ``ValueError`` for directions that separate neither (e.g. 0° and 90°).
    """
    if not procedure.indexed:
        return "plain"
    h = _design(procedure)
    if np.linalg.matrix_rank(h) == 3:
        return "full"
    if all(abs(math.sin(a)) < 1e-9 for a in procedure.angles):
        return "opposed"
    raise ValueError("with one gyro these angles do not separate the bias from the Earth rate: "
                     "expected opposite directions (0 and 180 deg) or at least three directions "
                     "such as 0, 90, 180, 270 deg")


def _design(procedure: Procedure) -> np.ndarray:
    """H (P × 3): the y reading at angle β is −sin β·u_x + cos β·u_y + b."""
    b = np.asarray(procedure.angles)
    return np.stack([-np.sin(b), np.cos(b), np.ones_like(b)], -1)


def turn_matrix(angle: float) -> np.ndarray:
    """R_z(β) of a commanded turn, with cos β and sin β of a right angle exact (0, ±1).

    Floating point gives sin π ≈ 1.2·10⁻¹⁶: a bias that a turn cancels would otherwise
    leave a residue of that order, which reads as a tiny, uncancelled error.
    """
    c, s = math.cos(angle), math.sin(angle)
    c, s = (0.0 if abs(c) < 1e-15 else c), (0.0 if abs(s) < 1e-15 else s)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def demodulation(procedure: Procedure, configuration: str) -> np.ndarray:
    """D (P × 3 × 3): the case-frame mean of a sensor triple is Σ_p D_p·m_p.

    Three-axis: D_p = R_z(β_p)/P (each dwell's body-frame mean rotated back by its
    commanded angle; a body-frame constant c becomes Σ_p R_z(β_p)c/P, whose horizontal
    part vanishes when Σ_p e^{iβ_p} = 0). Single-axis (the y reading m_p only): ``plain``
    y = mean of m_p; ``opposed`` and ``full``: the least-squares (u_x, u_y) of
    m_p = H_p·(u_x, u_y, b) (for ``opposed`` only u_y and b), in rows x and y.
    """
    n = procedure.positions
    out = np.zeros((n, 3, 3))
    if configuration == "three-axis":
        for p, beta in enumerate(procedure.angles):
            out[p] = turn_matrix(beta) / n
        return out
    mode = single_axis_mode(procedure)
    if mode == "plain":
        out[:, 1, 1] = 1.0 / n
        return out
    h = _design(procedure)
    if mode == "opposed":
        solve = np.linalg.pinv(h[:, 1:])          # (u_y, b)
        out[:, 1, 1] = solve[0]
    else:
        solve = np.linalg.pinv(h)                 # (u_x, u_y, b)
        out[:, 0, 1] = solve[0]
        out[:, 1, 1] = solve[1]
    return out
