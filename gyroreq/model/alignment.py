"""The noise-free alignment (gyrocompassing) estimators that the models linearise.

Stationary base, NED navigation frame, body x forward, y right, z down,
C_nb = R_z(A)·R_y(pitch)·R_x(roll) (docs/model.md, "Frames"). Both estimators
average gyro rates ω̃ and specific forces f̃ over T, level from the accelerometers and
project the mean rate onto the level frame:

* ``arcsin-arccos`` (the paper's): levelling by asin against the known g, azimuth
  from the horizontal projection nearer East–West against the known horizontal Earth
  rate W = Ω cos φ (:func:`level`, :func:`azimuth_from_level_rate`);
* ``atan2`` (what a static Kalman filter converges to): levelling from the direction
  of the mean specific force, azimuth atan2(−ω_y, ω_x) of both horizontal
  projections, no W needed (:func:`level_from_direction`, :func:`azimuth_atan2`).

Everything here is vectorised over leading axes (last axis = x, y, z) so the
simulator can call it on many runs at once.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

Branch = Literal["asin", "acos"]


def rot_x(angle: float | np.ndarray) -> np.ndarray:
    """R_x(γ): rotation about x by γ (body → rotated frame convention of C_nb)."""
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([one, zero, zero], -1),
                     np.stack([zero, c, -s], -1),
                     np.stack([zero, s, c], -1)], -2)


def rot_y(angle: float | np.ndarray) -> np.ndarray:
    """R_y(θ): rotation about y by θ."""
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([c, zero, s], -1),
                     np.stack([zero, one, zero], -1),
                     np.stack([-s, zero, c], -1)], -2)


def rot_z(angle: float | np.ndarray) -> np.ndarray:
    """R_z(A): rotation about z (down) by A."""
    c, s = np.cos(angle), np.sin(angle)
    one, zero = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([c, -s, zero], -1),
                     np.stack([s, c, zero], -1),
                     np.stack([zero, zero, one], -1)], -2)


def body_to_nav(heading: float | np.ndarray, pitch: float | np.ndarray,
                roll: float | np.ndarray) -> np.ndarray:
    """C_nb = R_z(A) R_y(θ) R_x(γ)."""
    return rot_z(heading) @ rot_y(pitch) @ rot_x(roll)


def true_measurements(latitude: float, heading: float | np.ndarray, pitch: float | np.ndarray,
                      roll: float | np.ndarray, gravity: float,
                      earth_rate: float) -> tuple[np.ndarray, np.ndarray]:
    """Error-free body-frame Earth rate ω_b and specific force f_b (vectorised over attitudes).

    ω_b = C_nbᵀ·(Ω cos φ, 0, −Ω sin φ), f_b = C_nbᵀ·(0, 0, −g) (stationary base,
    NED). Source: standard strapdown kinematics (e.g. Titterton & Weston §10).
    """
    c_bn = np.swapaxes(body_to_nav(heading, pitch, roll), -1, -2)
    omega_n = np.array([earth_rate * np.cos(latitude), 0.0, -earth_rate * np.sin(latitude)])
    f_n = np.array([0.0, 0.0, -gravity])
    return c_bn @ omega_n, c_bn @ f_n


def level(force: np.ndarray, gravity: float) -> tuple[np.ndarray, np.ndarray]:
    """Pitch and roll from the mean specific force: θ = asin(f_x/g), γ = asin(−f_y/(g cos θ)).

    Uses the known g, not |f| (the paper's levelling; docs/model.md, "Estimators").
    """
    f = np.asarray(force, dtype=float)
    pitch = np.arcsin(np.clip(f[..., 0] / gravity, -1.0, 1.0))
    roll = np.arcsin(np.clip(-f[..., 1] / (gravity * np.cos(pitch)), -1.0, 1.0))
    return pitch, roll


def natural_branch(level_rate: np.ndarray) -> np.ndarray:
    """True where the arcsin branch is used: the level x axis is nearer North–South.

    Then the level y projection −W sin A is the small one and arcsin is evaluated at
    |ψ'| ≤ 45°; otherwise arccos of the x projection W cos A is.
    """
    return np.abs(level_rate[..., 0]) >= np.abs(level_rate[..., 1])


def azimuth_from_level_rate(level_rate: np.ndarray, horizontal_rate: float,
                            branch: Branch | None = None) -> np.ndarray:
    """Heading A from the level-frame Earth rate (W cos A, −W sin A, ·).

    arcsin branch: A = asin(−ω_y/W), or π − asin(−ω_y/W) when ω_x < 0;
    arccos branch: A = ±acos(ω_x/W) with the sign of −ω_y. ``branch=None`` picks
    the branch of :func:`natural_branch`; the result is wrapped to (−π, π].
    Source: docs/model.md, "Estimators"; the paper's eq. (1) bounds its methodic error.
    """
    wx, wy = level_rate[..., 0], level_rate[..., 1]
    s = np.clip(-wy / horizontal_rate, -1.0, 1.0)
    c = np.clip(wx / horizontal_rate, -1.0, 1.0)
    a_sin = np.where(wx >= 0, np.arcsin(s), np.pi - np.arcsin(s))
    a_cos = np.where(-wy >= 0, np.arccos(c), -np.arccos(c))
    use_sin = natural_branch(level_rate) if branch is None else np.full(np.shape(wx), branch == "asin")
    return wrap_angle(np.where(use_sin, a_sin, a_cos))


def level_from_direction(force: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pitch and roll from the direction of the mean specific force (|f| not needed).

    θ = atan2(f_x, √(f_y² + f_z²)), γ = atan2(−f_y, −f_z): the attitude whose down
    axis is −f/|f|. A scale error common to the three accelerometers does not tilt it.
    """
    f = np.asarray(force, dtype=float)
    pitch = np.arctan2(f[..., 0], np.hypot(f[..., 1], f[..., 2]))
    roll = np.arctan2(-f[..., 1], -f[..., 2])
    return pitch, roll


def azimuth_atan2(level_rate: np.ndarray) -> np.ndarray:
    """Heading A = atan2(−ω_y, ω_x) of the level-frame Earth rate (W cos A, −W sin A, ·).

    Uses both horizontal projections, so there is no branch and no methodic factor:
    a horizontal rate error δ perpendicular to the Earth-rate direction turns the
    heading by δ/W at every heading (docs/model.md, "Estimators").
    """
    return np.arctan2(-level_rate[..., 1], level_rate[..., 0])


def level_rate(rate: np.ndarray, force: np.ndarray, gravity: float,
               algorithm: str = "arcsin-arccos") -> np.ndarray:
    """The mean rate projected onto the estimated level frame: R_y(θ̂) R_x(γ̂) ω̃.

    θ̂, γ̂ from :func:`level` (``arcsin-arccos``) or :func:`level_from_direction` (``atan2``).
    """
    return np.einsum("...ij,...j->...i", leveling_matrix(force, gravity, algorithm),
                     np.asarray(rate, dtype=float))


def azimuth_three_axis(rate: np.ndarray, force: np.ndarray, gravity: float,
                       horizontal_rate: float, branch: Branch | None = None,
                       algorithm: str = "arcsin-arccos") -> np.ndarray:
    """Body heading from mean triad outputs: level, project, then arcsin/arccos or atan2.

    ω_level = R_y(θ̂) R_x(γ̂) ω̃ (:func:`level_rate`); ``branch`` applies to
    ``arcsin-arccos`` only.
    """
    projected = level_rate(rate, force, gravity, algorithm)
    if algorithm == "atan2":
        return azimuth_atan2(projected)
    return azimuth_from_level_rate(projected, horizontal_rate, branch)


def azimuth_single_axis(rate_y: np.ndarray, force_y: np.ndarray, gravity: float,
                        horizontal_rate: float, vertical_rate: float,
                        east_half: bool | np.ndarray = True) -> np.ndarray:
    """Azimuth of the sensing (body y) axis from one gyro and one accelerometer.

    cos A_y = (ω_y + V sin e)/(W cos e), sin e = −f_y/g (e: depression of the
    axis below the horizon). arccos gives |A_y|; the sign comes from the unit's
    pre-orientation (``east_half``: A_y in [0, π]). Source: docs/model.md and the
    paper's section on the single-gyro variant.
    """
    sin_e = np.clip(-np.asarray(force_y, dtype=float) / gravity, -1.0, 1.0)
    cos_e = np.sqrt(1.0 - sin_e**2)
    numerator = np.asarray(rate_y + vertical_rate * sin_e, dtype=float)
    # An axis read as vertical (cos e = 0) has no azimuth: the quotient is ±∞ (clipped to
    # ±1, as an implementation's clip would), or 0/0, taken as 0 (A = 90°).
    with np.errstate(divide="ignore", invalid="ignore"):
        quotient = np.where(cos_e > 0, numerator / (horizontal_rate * cos_e),
                            np.sign(numerator) * np.inf)
    cos_a = np.clip(np.nan_to_num(quotient, nan=0.0), -1.0, 1.0)
    return np.where(east_half, np.arccos(cos_a), -np.arccos(cos_a))


def leveling_matrix(force: np.ndarray, gravity: float, algorithm: str = "arcsin-arccos") -> np.ndarray:
    """L̂ = R_y(θ̂)R_x(γ̂) from the mean specific force (:func:`level` or :func:`level_from_direction`)."""
    pitch, roll = level_from_direction(force) if algorithm == "atan2" else level(force, gravity)
    return rot_y(pitch) @ rot_x(roll)


def level_rate_known_vertical(rate: np.ndarray, leveling: np.ndarray,
                              vertical_rate: float) -> np.ndarray:
    """The level-frame rate (h_x, h_y, −V) from the x and y gyros and the known vertical rate.

    With M = L̂ᵀ (body = M·level) and the level-frame rate (h_x, h_y, −V):
    ω_x = M₀₀h_x + M₀₁h_y − M₀₂V and ω_y = M₁₀h_x + M₁₁h_y − M₁₂V, a 2 × 2 linear system
    in (h_x, h_y). The z gyro is not used: its errors never reach the heading. Exact for any
    tilt below 90°. ``rate`` (..., ≥ 2) in the body frame; ``leveling`` (..., 3, 3).
    Source: docs/model.md, "Multi-position alignment" (vertical rate known).
    """
    w = np.asarray(rate, dtype=float)
    m = np.swapaxes(np.asarray(leveling, dtype=float), -1, -2)
    b1 = w[..., 0] + m[..., 0, 2] * vertical_rate
    b2 = w[..., 1] + m[..., 1, 2] * vertical_rate
    a11, a12, a21, a22 = m[..., 0, 0], m[..., 0, 1], m[..., 1, 0], m[..., 1, 1]
    det = a11 * a22 - a12 * a21
    hx = (b1 * a22 - a12 * b2) / det
    hy = (a11 * b2 - a21 * b1) / det
    return np.stack([hx, hy, np.full(np.shape(hx), -vertical_rate)], -1)


def dwell_level_rate(rates: np.ndarray, forces: np.ndarray, angles: np.ndarray | tuple[float, ...],
                     gravity: float, vertical_rate: float, algorithm: str = "atan2",
                     table: str = "case", vertical: str = "measured") -> np.ndarray:
    """The demodulated level-frame Earth rate of a triad turned between dwells (..., 3).

    ``rates``, ``forces``: the dwell means (..., P, 3) in the body frame; ``angles``: the
    commanded turntable angles β_p (rad). Levelling by ``algorithm`` (``atan2``: direction of
    f̂; ``arcsin-arccos``: against the known g).

    * ``table: case`` (turns about the case z axis): the means are first rotated back to the
      case frame, ω̂_c = Σ_p R_z(β_p)·m_p/P and likewise f̂_c, then levelled once.
    * ``table: levelled`` (turns about the local vertical, the unit tilted on the table): the
      specific force is the same at every dwell, f̂ = Σ_p f_p/P; each dwell's rate is
      levelled with L̂(f̂) and rotated back about the vertical, ω̂_l = Σ_p R_z(β_p)·ω_l,p/P.

    ``vertical: measured`` levels all three gyros (ω_l = L̂·ω̃); ``known`` solves the
    horizontal components from the x and y gyros with the known vertical rate
    (:func:`level_rate_known_vertical`). Source: docs/model.md, "Multi-position alignment".
    """
    rates = np.asarray(rates, dtype=float)
    forces = np.asarray(forces, dtype=float)
    turns = rot_z(np.asarray(angles, dtype=float))                       # (P, 3, 3)
    turns = np.where(np.abs(turns) < 1e-15, 0.0, turns)  # a right angle's cos and sin exact
    positions = turns.shape[0]

    def leveled(rate: np.ndarray, leveling: np.ndarray) -> np.ndarray:
        if vertical == "known":
            return level_rate_known_vertical(rate, leveling, vertical_rate)
        return np.einsum("...ij,...j->...i", leveling, rate)

    if table == "case":
        rate_c = np.einsum("pij,...pj->...i", turns, rates) / positions
        force_c = np.einsum("pij,...pj->...i", turns, forces) / positions
        return leveled(rate_c, leveling_matrix(force_c, gravity, algorithm))
    leveling = leveling_matrix(forces.mean(axis=-2), gravity, algorithm)
    per_dwell = leveled(rates, leveling[..., None, :, :])                # (..., P, 3)
    return np.einsum("pij,...pj->...i", turns, per_dwell) / positions


def azimuth_from_dwells(rates: np.ndarray, forces: np.ndarray, angles: np.ndarray | tuple[float, ...],
                        gravity: float, horizontal_rate: float, vertical_rate: float,
                        algorithm: str = "atan2", table: str = "case", vertical: str = "measured",
                        branch: Branch | None = None) -> np.ndarray:
    """Case heading of a turned triad from its dwell means (:func:`dwell_level_rate`), then
    :func:`azimuth_atan2` or :func:`azimuth_from_level_rate` (``branch``) as one position."""
    projected = dwell_level_rate(rates, forces, angles, gravity, vertical_rate, algorithm, table,
                                 vertical)
    if algorithm == "atan2":
        return azimuth_atan2(projected)
    return azimuth_from_level_rate(projected, horizontal_rate, branch)


def azimuth_single_axis_indexed(rate_xy: np.ndarray, force_xy: np.ndarray, gravity: float,
                                vertical_rate: float) -> np.ndarray:
    """Case heading from the case-frame horizontal components one indexed gyro gives.

    A gyro turned to three or more directions in the case xy plane yields the case-frame
    ω_x, ω_y (and the accelerometer f_x, f_y) free of their biases
    (:func:`gyroreq.model.procedure.demodulation`). Levelling as the single-axis estimator
    (known g): θ = asin(f_x/g), γ = asin(−f_y/(g cos θ)). With M = (R_y(θ)R_x(γ))ᵀ and the
    level-frame rate (W cos A, −W sin A, −V), ω_x = M₀₀c − M₀₁s − M₀₂V and
    ω_y = M₁₀c − M₁₁s − M₁₂V for (c, s) = W(cos A, sin A): a 2 × 2 linear system, and
    A = atan2(s, c). Exact for any tilt; needs neither ω_z nor W. Source: docs/model.md,
    "Multi-position alignment".
    """
    c, s = indexed_level_rate(rate_xy, force_xy, gravity, vertical_rate)
    return np.arctan2(s, c)


def indexed_level_rate(rate_xy: np.ndarray, force_xy: np.ndarray, gravity: float,
                       vertical_rate: float) -> tuple[np.ndarray, np.ndarray]:
    """(W cos A, W sin A) solved from the case-frame horizontal components (see
    :func:`azimuth_single_axis_indexed`)."""
    level_rate = level_rate_known_vertical(rate_xy, leveling_matrix(force_xy, gravity), vertical_rate)
    return level_rate[..., 0], -level_rate[..., 1]


def azimuth_single_axis_levelled(components: np.ndarray, force_y: np.ndarray, gravity: float,
                                 horizontal_rate: float, full: bool,
                                 east_half: bool | np.ndarray = True) -> np.ndarray:
    """Azimuth A_y of the sensing (body y) axis at the first dwell, one gyro on a levelled table.

    A turn by β about the local vertical keeps the axis' depression e and moves its azimuth
    to A_y + β, so dwell p reads m_p = W cos e cos(A_y + β_p) − V sin e + b, that is
    m_p = a cos β_p − s sin β_p + c with (a, s) = W cos e (cos A_y, sin A_y) and
    c = b − V sin e the same at every dwell; every accelerometer dwell reads −g sin e.
    ``components`` (..., ≥ 2): the least-squares (u_x, u_y) = (s, a) of the readings'
    design [−sin β_p, cos β_p, 1] (:func:`gyroreq.model.dwells.demodulation`, one gyro);
    ``force_y``: the mean of the accelerometer dwells.

    * ``full`` (three or more directions): A_y = atan2(u_x, u_y), needing neither W nor e;
    * opposed (0°, 180°): u_y = (m₀ − m₁)/2 = W cos e cos A_y, free of b and of V sin e;
      cos A_y = u_y/(W cos ê) with sin ê = −f̄_y/g, which is :func:`azimuth_single_axis`
      without its vertical-rate term; the sign from ``east_half`` (A_y in [0, π]).

    Source: docs/model.md, "Multi-position alignment".
    """
    u = np.asarray(components, dtype=float)
    if full:
        return np.arctan2(u[..., 0], u[..., 1])
    return azimuth_single_axis(u[..., 1], force_y, gravity, horizontal_rate, 0.0, east_half)


def sensing_axis_azimuth(heading: float | np.ndarray, pitch: float | np.ndarray,
                         roll: float | np.ndarray) -> np.ndarray:
    """True azimuth of the body y axis' horizontal projection (vectorised)."""
    y_nav = body_to_nav(heading, pitch, roll)[..., :, 1]
    return np.arctan2(y_nav[..., 1], y_nav[..., 0])


def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Wrap to (−π, π]."""
    return np.pi - np.mod(np.pi - np.asarray(angle), 2 * np.pi)
