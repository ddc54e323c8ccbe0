"""Model ``strict``: the exact first-order linearisation of an alignment estimator.

All sensors of a triad err; errors are defined in the instrument frame
(docs/model.md, "Error terms"):

* bias b_k: ω̃_k = ω_k + b_k;
* scale factor s_k: ω̃_k = (1 + s_k) ω_k;
* skew "axis i rotated towards axis j" by α: ω̃_i = ω_i + α ω_j, all six i ≠ j;
* g-dependent bias k_ij: ω̃_i = ω_i + k_ij f_j (gyros only, all nine);

and likewise for the accelerometers with f. Each term's function below returns the
*perturbation* of the mean outputs (δω̃, δf̃) per unit of the error, one row per
per-axis component, at every case. The azimuth error is ΔA = G·δm with the gradients
G of :func:`linearize`, derived by hand from :mod:`gyroreq.model.alignment` for
both estimators (and tested against its central differences). A term's sensitivity
is the worst case over the pitch/roll sign cases (±θ, ±θ) and, when the heading is
"worst", over the heading, of its components combined by the term's nature
(:data:`gyroreq.terms.Term.nature`): Σ|c_k| (``axes: worst``) or √Σc_k²
(``axes: rss``) for systematic errors, √Σc_k² for noise, the ``quantization`` rule
for pulse values. The same perturbations give the exact (non-linearised) errors of
:mod:`gyroreq.model.validity`. Many alignment times, or many latitudes, are evaluated in one
batch with the same figures (:func:`sensitivities_over_time`, :func:`sensitivities_over_latitude`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property, lru_cache

import numpy as np

from gyroreq.model import alignment
from gyroreq.model.dwells import demodulation, single_axis_mode, time_factors, turn_matrix
from gyroreq.model.operating_point import (
    Algorithm,
    ModelOptions,
    OperatingPoint,
    check_single_axis_heading,
    estimator,
    reduced_heading,
)
from gyroreq.model.procedure import ONE_POSITION, Procedure
from gyroreq.terms import TERM_BY_ID, TERM_IDS, function_name

X, Y, Z = 0, 1, 2

ALL_SKEWS = tuple((i, j) for i in (X, Y, Z) for j in (X, Y, Z) if i != j)
"""The six skews i→j of a triad: x→y, x→z, y→x, y→z, z→x, z→y."""
GYRO_SKEWS_THREE_AXIS = ALL_SKEWS
ACCEL_SKEWS_THREE_AXIS = ALL_SKEWS
GYRO_SKEWS_SINGLE_AXIS = ((Y, X), (Y, Z))
"""The one sensing (y) axis rotated towards x or towards z."""
ACCEL_SKEWS_SINGLE_AXIS = ((Y, X), (Y, Z))

HEADING_GRID_STEP = math.radians(1.0)
"""The coarse heading grid of the ``atan2`` worst case (refined around each term's maximum)."""
HEADING_MID_STEP = math.radians(0.1)
"""The first refinement: within ±1 coarse step of each maximum."""
HEADING_REFINE_STEP = math.radians(0.01)
"""The second refinement, within ±1 mid step of each refined maximum: the worst case is then
found to about (step/2)²·|s''|/2 ≈ 1e-8 relative, far inside the 1e-4 asked of it."""


@dataclass(frozen=True)
class Case:
    """One attitude (and, for arcsin-arccos, one azimuth branch) the algorithm may meet."""

    heading: float
    pitch: float
    roll: float
    branch: alignment.Branch | None = None


@dataclass(frozen=True)
class Linearization:
    """ΔA = gyro_gradient·δω̃ + accel_gradient·δf̃, one row per case (arrays of shape (cases, 3)).

    ``rate`` and ``force`` are the true body-frame ω_b and f_b; ``axes`` the
    sensor axes that exist; the skews are the misalignment components modelled.
    """

    gyro_gradient: np.ndarray
    accel_gradient: np.ndarray
    rate: np.ndarray
    force: np.ndarray
    axes: tuple[int, ...]
    gyro_skews: tuple[tuple[int, int], ...]
    accel_skews: tuple[tuple[int, int], ...]
    algorithm: Algorithm = "arcsin-arccos"
    procedure: Procedure = ONE_POSITION
    demodulation: np.ndarray | None = None
    """(P, 3, 3): the case-frame mean outputs are Σ_p D_p·m_p (None: one position, D = 1)."""
    leveling: np.ndarray | None = None
    """(cases, 3, 3): the true L = R_y(θ)R_x(γ) of each case, on a levelled table only: there
    the dwells' truths depend on the case (:meth:`turned`), and so does a triad's gyro
    demodulation."""
    known_vertical: bool = False
    """Whether the estimator takes the vertical rate as known (x and y gyros only)."""
    gyro_dwell_gradients: np.ndarray | None = None
    """(P, cases, 3) on a levelled table: ∂A/∂(dwell p's gyro means), formed directly as
    d_A·R_z(β_p)·L/P (measured) or d_A,xy·R₂(β_p)·N/P (known), so that what the turns cancel
    cancels exactly (not to the rounding of L·Lᵀ)."""
    spatial: dict[str, np.ndarray] = field(default_factory=dict, compare=False, repr=False)
    """Memo of :func:`dwell_coefficients` per term (they do not depend on the time)."""

    def turned(self, p: int) -> np.ndarray | None:
        """(cases, 3, 3) on a levelled table: the turn by β_p about the vertical in body
        axes, Lᵀ·R_z(β_p)·L (a body-frame vector of dwell 0 seen at dwell p: its transpose)."""
        if self.leveling is None:
            return None
        rz = turn_matrix(self.procedure.angles[p])
        return np.swapaxes(self.leveling, -1, -2) @ rz @ self.leveling

    def at_position(self, p: int) -> Linearization:
        """The same cases with the body-frame truths of dwell p: R_z(β_p)ᵀ·(ω_c, f_c) about
        the case axis; on a levelled table (Lᵀ·R_z(β_p)·L)ᵀ·ω_c, and f_c unchanged."""
        beta = self.procedure.angles[p]
        if beta == 0.0:
            return self
        turn = self.turned(p)
        if turn is not None:
            return replace(self, rate=np.einsum("cji,cj->ci", turn, self.rate))
        rz = turn_matrix(beta)
        return replace(self, rate=self.rate @ rz, force=self.force @ rz)

    def gyro_demodulation(self, p: int) -> np.ndarray:
        """D_p of the gyros: (3, 3) shared by every case, or (cases, 3, 3) for a triad on a
        levelled table (Lᵀ·R_z(β_p)·L/P measured; with the vertical rate known the horizontal
        block M·R₂(β_p)·M⁻¹/P, M the x-y block of Lᵀ; docs/model.md, "Multi-position
        alignment"). One gyro has the same least squares on either table."""
        assert self.demodulation is not None
        if self.leveling is None or self.axes == (Y,):
            return self.demodulation[p]
        n = self.procedure.positions
        if not self.known_vertical:
            turn = self.turned(p)
            assert turn is not None
            return turn / n
        m = np.swapaxes(self.leveling, -1, -2)[:, :2, :2]
        out = np.zeros((self.cases, 3, 3))
        out[:, :2, :2] = m @ turn_matrix(self.procedure.angles[p])[:2, :2] @ self._horizontal_inverse
        out[:, 2, 2] = 1.0
        return out / n

    @cached_property
    def _horizontal_inverse(self) -> np.ndarray:
        """N = (M_xy)⁻¹ per case, M = Lᵀ (formed once, not once per dwell and term)."""
        assert self.leveling is not None
        return np.linalg.inv(np.swapaxes(self.leveling, -1, -2)[:, :2, :2])

    def accel_demodulation(self, p: int) -> np.ndarray:
        """D_p of the accelerometers: the case's, or 1/P on a levelled table (every dwell
        reads the same specific force; the estimator averages them)."""
        assert self.demodulation is not None
        if self.leveling is None:
            return self.demodulation[p]
        return np.eye(3) / self.procedure.positions

    def demodulate(self, p: int, body: np.ndarray) -> np.ndarray:
        """Body-frame perturbations of dwell p (..., 6) → their share of the case-frame means."""
        if self.demodulation is None:
            return body
        return np.concatenate([_apply(self.gyro_demodulation(p), body[..., :3]),
                               _apply(self.accel_demodulation(p), body[..., 3:])], -1)

    def dwell_gradient(self, p: int) -> np.ndarray:
        """(cases, 6): the gradient with respect to dwell p's body-frame mean outputs, G·D_p."""
        if self.demodulation is None:
            return self.gradient
        gyro = (_row_times(self.gyro_gradient, self.gyro_demodulation(p))
                if self.gyro_dwell_gradients is None else self.gyro_dwell_gradients[p])
        return np.concatenate([gyro, _row_times(self.accel_gradient, self.accel_demodulation(p))], -1)

    @cached_property
    def gradient(self) -> np.ndarray:
        """(cases, 6): the gyro gradient then the accelerometer gradient (formed once)."""
        return np.concatenate([self.gyro_gradient, self.accel_gradient], axis=-1)

    @property
    def cases(self) -> int:
        return int(self.gyro_gradient.shape[0])


def _apply(d: np.ndarray, v: np.ndarray) -> np.ndarray:
    """D·v per case: ``d`` (3, 3) or (cases, 3, 3), ``v`` (cases, ..., 3)."""
    return v @ d.T if d.ndim == 2 else np.einsum("cij,c...j->c...i", d, v)


def _row_times(g: np.ndarray, d: np.ndarray) -> np.ndarray:
    """g·D per case: ``g`` (cases, 3), ``d`` (3, 3) or (cases, 3, 3)."""
    return g @ d if d.ndim == 2 else np.einsum("ci,cij->cj", g, d)


def cases(op: OperatingPoint, algorithm: Algorithm = "arcsin-arccos",
          headings: Sequence[float] | None = None) -> Iterator[Case]:
    """The attitudes and branches over which the worst case is taken.

    Tilt: pitch, roll ∈ {+θ, −θ}. Heading "worst": for ``arcsin-arccos``,
    A ∈ {±45°, ±135°} with both the arcsin and the arccos branch (three-axis); for
    ``atan2``, the headings of a 1° grid (``headings`` overrides it). A given heading:
    its natural branch (both at exactly ψ' = 45°).
    """
    q = math.pi / 4
    if op.configuration == "single-axis" and op.heading is not None and not indexed_full(op):
        check_single_axis_heading(op.heading)
    if headings is None:
        headings = case_headings(op, algorithm)
    tilt = op.max_tilt
    for heading in headings:
        branches: list[alignment.Branch | None] = [None]
        if op.configuration == "three-axis" and algorithm == "arcsin-arccos":
            psi = reduced_heading(heading, "three-axis")
            if op.heading is None or abs(psi - q) < 1e-9:
                branches = ["asin", "acos"]
            else:
                branches = [_natural_branch(heading)]
        for branch in branches:
            for pitch in (tilt, -tilt):
                for roll in (tilt, -tilt):
                    yield Case(float(heading), pitch, roll, branch)


def case_headings(op: OperatingPoint, algorithm: Algorithm) -> list[float]:
    """The headings of :func:`cases` when none are given: the given heading; at the worst
    heading a 1° grid (:func:`heading_grid`) or A ∈ {±45°, ±135°}."""
    q = math.pi / 4
    if op.heading is not None:
        return [op.heading]
    if heading_grid(op, algorithm):
        return list(np.arange(0.0, 2 * math.pi, HEADING_GRID_STEP))
    return [q, -q, 3 * q, -3 * q]


def indexed_full(op: OperatingPoint) -> bool:
    """One gyro turned to three or more directions: both horizontal components are known."""
    return op.configuration == "single-axis" and single_axis_mode(op.procedure) == "full"


def levelled_one_gyro(op: OperatingPoint) -> bool:
    """One gyro turned on a levelled table (about the local vertical): the estimator is
    :func:`~gyroreq.model.alignment.azimuth_single_axis_levelled`, and what it estimates is
    the sensing axis' azimuth at the first dwell (docs/model.md, "Multi-position alignment")."""
    return op.configuration == "single-axis" and op.table == "levelled" and op.procedure.indexed


def heading_grid(op: OperatingPoint, algorithm: Algorithm) -> bool:
    """Whether the worst heading is found on a heading grid (no closed-form worst heading):
    the ``atan2`` estimator, and one gyro indexed to three or more directions."""
    if op.heading is not None:
        return False
    return (algorithm == "atan2" and op.configuration == "three-axis") or indexed_full(op)


def _natural_branch(heading: float) -> alignment.Branch:
    return "asin" if abs(math.cos(heading)) >= abs(math.sin(heading)) else "acos"


def linearize(op: OperatingPoint, cases: Sequence[Case],
              algorithm: Algorithm = "arcsin-arccos") -> Linearization:
    """Gradients of the estimated azimuth with respect to the mean sensor outputs.

    Vectorised over ``cases``: every array of the result has shape (len(cases), 3).
    With ω_l = R_y(θ̂)R_x(γ̂)ω̃ = (W cos A, −W sin A, −V),

        δω_l = L δω̃ + (∂L/∂θ δθ + ∂L/∂γ δγ) ω_b.

    ``arcsin-arccos`` (three-axis): θ̂ = asin(f_x/g), γ̂ = asin(−f_y/(g cos θ̂)), so
    δθ = δf_x/(g cos θ), δγ = (−δf_y/(g cos θ) + sin γ tan θ δθ)/cos γ, and
    δA = −δω_l,y/(W cos A) (arcsin branch) or −δω_l,x/(W sin A) (arccos branch).

    ``atan2`` (three-axis): θ̂ = atan2(f_x, h), h = √(f_y² + f_z²), γ̂ = atan2(−f_y, −f_z),
    so δθ = (h δf_x − f_x (f_y δf_y + f_z δf_z)/h)/|f|², δγ = (f_z δf_y − f_y δf_z)/h²,
    and A = atan2(−ω_l,y, ω_l,x) gives δA = −(sin A δω_l,x + cos A δω_l,y)/W.

    Single-axis (arcsin-arccos only): cos A_y = (ω_y + V sin e)/(W cos e),
    sin e = −f_y/g, so δA_y = −δω_y/(W cos e sin A_y) − (V/W + cos A_y tan e)·δe/sin A_y
    with δe = −δf_y/(g cos e).
    """
    return _linearize_arrays(op, CaseArrays.of(cases), algorithm)


@dataclass(frozen=True)
class CaseArrays:
    """Cases as arrays (one entry per case, same order): heading, pitch, roll (rad) and
    whether the arcsin-arccos estimator takes the arcsin branch there."""

    heading: np.ndarray
    pitch: np.ndarray
    roll: np.ndarray
    use_asin: np.ndarray

    @classmethod
    def of(cls, cases: Sequence[Case]) -> CaseArrays:
        return cls(np.array([c.heading for c in cases]), np.array([c.pitch for c in cases]),
                   np.array([c.roll for c in cases]),
                   np.array([(c.branch or _natural_branch(c.heading)) == "asin" for c in cases],
                            dtype=bool))

    @classmethod
    def concatenate(cls, parts: Sequence[CaseArrays]) -> CaseArrays:
        if len(parts) == 1:
            return parts[0]
        return cls(*(np.concatenate([getattr(a, name) for a in parts])
                     for name in ("heading", "pitch", "roll", "use_asin")))


def _linearize_arrays(op: OperatingPoint, arrays: CaseArrays, algorithm: Algorithm) -> Linearization:
    """:func:`linearize` on the cases given as arrays."""
    heading, p, r = arrays.heading, arrays.pitch, arrays.roll
    rate, force = alignment.true_measurements(op.latitude, heading, p, r, op.gravity, op.earth_rate)
    lin = _linearize_case_frame(op, heading, p, r, rate, force, arrays.use_asin, algorithm)
    return _with_procedure(lin, op, p, r)


def _with_procedure(lin: Linearization, op: OperatingPoint, pitch: np.ndarray,
                    roll: np.ndarray) -> Linearization:
    """``lin`` with the procedure's demodulation (and, on a levelled table, each case's L)."""
    known = op.vertical_rate_source == "known" and op.configuration == "three-axis"
    if not op.procedure.indexed:
        return replace(lin, known_vertical=known)
    leveling = None
    if op.table == "levelled":
        leveling = alignment.rot_y(pitch) @ alignment.rot_x(roll)
    return replace(lin, procedure=op.procedure, known_vertical=known, leveling=leveling,
                   demodulation=demodulation(op.procedure, op.configuration))


def _linearize_stack(ops: Sequence[OperatingPoint], arrays: Sequence[CaseArrays],
                     algorithm: Algorithm) -> Linearization:
    """One linearisation of the cases ``arrays[j]`` at ``ops[j]`` each, stacked in that order:
    operating points that differ in their latitude and gravity only (the truths and W, V, g
    per case); each case's figures are those of :func:`_linearize_arrays` at its own
    operating point."""
    op = ops[0]
    truths = [alignment.true_measurements(o.latitude, a.heading, a.pitch, a.roll, o.gravity,
                                          o.earth_rate) for o, a in zip(ops, arrays, strict=True)]
    counts = [len(a.heading) for a in arrays]
    per_case = (np.repeat([o.horizontal_earth_rate for o in ops], counts),
                np.repeat([o.vertical_earth_rate for o in ops], counts),
                np.repeat([o.gravity for o in ops], counts))
    stacked = CaseArrays.concatenate(arrays)
    lin = _linearize_case_frame(op, stacked.heading, stacked.pitch, stacked.roll,
                                np.concatenate([t[0] for t in truths]),
                                np.concatenate([t[1] for t in truths]), stacked.use_asin,
                                algorithm, per_case)
    return _with_procedure(lin, op, stacked.pitch, stacked.roll)


def _linearize_case_frame(op: OperatingPoint, heading: np.ndarray, p: np.ndarray, r: np.ndarray,
                          rate: np.ndarray, force: np.ndarray, use_asin: np.ndarray,
                          algorithm: Algorithm,
                          per_case: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
                          ) -> Linearization:
    """The gradients with respect to the case-frame (demodulated) mean outputs; ``per_case``:
    the horizontal and vertical Earth rates W, V and the gravity g of each case (default:
    ``op``'s, at every case)."""
    w_h: float | np.ndarray
    v: float | np.ndarray
    g: float | np.ndarray
    w_h, v, g = ((op.horizontal_earth_rate, op.vertical_earth_rate, op.gravity)
                 if per_case is None else per_case)
    if levelled_one_gyro(op):
        return _linearize_single_axis_levelled(op, heading, p, r, rate, force, w_h, g)
    if indexed_full(op):
        return _linearize_single_axis_indexed(op, rate, force)
    if op.configuration == "single-axis":
        return _linearize_single_axis(heading, p, r, rate, force, w_h, v, g)
    zero = np.zeros_like(p)
    leveling, d_leveling_d_pitch, d_leveling_d_roll = _tilt_matrices(p, r)
    if algorithm == "atan2":
        fx, fy, fz = force[:, X], force[:, Y], force[:, Z]
        h2 = fy**2 + fz**2
        h = np.sqrt(h2)
        f2 = fx**2 + h2
        d_pitch = np.stack([h / f2, -fx * fy / (h * f2), -fx * fz / (h * f2)], -1)
        d_roll = np.stack([zero, fz / h2, -fy / h2], -1)
        d_azimuth = np.stack([-np.sin(heading) / w_h, -np.cos(heading) / w_h, zero], -1)
    else:
        d_pitch = np.stack([1.0 / (g * np.cos(p)), zero, zero], -1)
        d_roll = (np.stack([zero, -1.0 / (g * np.cos(p)), zero], -1)
                  + (np.sin(r) * np.tan(p))[:, None] * d_pitch) / np.cos(r)[:, None]
        with np.errstate(divide="ignore"):
            d_azimuth = np.where(use_asin[:, None],
                                 np.stack([zero, -1.0 / (w_h * np.cos(heading)), zero], -1),
                                 np.stack([-1.0 / (w_h * np.sin(heading)), zero, zero], -1))
    gyro_gradient, tilt_gradients, dwell_gradients = _three_axis_gradients(
        op, d_azimuth, leveling, (d_leveling_d_pitch, d_leveling_d_roll), rate)
    accel_gradient = tilt_gradients[0][:, None] * d_pitch + tilt_gradients[1][:, None] * d_roll
    return Linearization(gyro_gradient, accel_gradient, rate, force, (X, Y, Z),
                         GYRO_SKEWS_THREE_AXIS, ACCEL_SKEWS_THREE_AXIS, algorithm,
                         gyro_dwell_gradients=dwell_gradients)


def _three_axis_gradients(op: OperatingPoint, d_azimuth: np.ndarray, leveling: np.ndarray,
                          d_leveling: tuple[np.ndarray, np.ndarray], rate: np.ndarray,
                          ) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray], np.ndarray | None]:
    """The gyro gradient G^ω (cases, 3) and ∂A/∂θ̂, ∂A/∂γ̂ (cases,) of the three-axis estimator
    in its four forms (docs/model.md, "Multi-position alignment"):

    * measured vertical rate: ω_l = L̂·ω̃, G^ω = d_A·L, ∂A/∂θ̂ = d_A·(∂L/∂θ)·ω_c;
    * known vertical rate: (h_x, h_y) = N·(ω̃_xy + M_xz·V) with M = Lᵀ, N = (M_xy)⁻¹, so
      G^ω = (d_A,xy·N, 0) and ∂A/∂θ̂ = −d_A,xy·N·((∂L/∂θ)ᵀ·ω_l)_xy, ω_l = L·ω_c;
    * on a levelled table each dwell's truth is ω_b,p = Lᵀ·R_z(β_p)ᵀ·ω_l and each dwell is
      levelled with the common L̂ and rotated back by R_z(β_p): the tilt derivatives are the
      mean over the dwells of d_A·R_z(β_p)·(∂L/∂θ)·ω_b,p (measured) or
      −d_A,xy·R₂(β_p)·N·((∂L/∂θ)ᵀ·R_z(β_p)ᵀ·ω_l)_xy (known); the gyro gradient is the first
      dwell's, and each dwell's own, d_A·R_z(β_p)·L/P or d_A,xy·R₂(β_p)·N/P, is the third
      result ((P, cases, 3); None off a levelled table).
    """
    level_rate = np.einsum("cij,cj->ci", leveling, rate)
    levelled = op.table == "levelled" and op.procedure.indexed
    angles = op.procedure.angles if levelled else (0.0,)
    known = op.vertical_rate_source == "known"
    if known:
        n_inv = np.linalg.inv(np.swapaxes(leveling, -1, -2)[:, :2, :2])
        gyro_gradient = np.zeros_like(d_azimuth)
        gyro_gradient[:, :2] = np.einsum("ci,cij->cj", d_azimuth[:, :2], n_inv)
    else:
        gyro_gradient = np.einsum("ci,cij->cj", d_azimuth, leveling)
    tilt = []
    for d_l in d_leveling:
        total = np.zeros(len(rate))
        for beta in angles:
            rz = turn_matrix(beta)
            dwell_level = level_rate @ rz                                   # R_z(β)ᵀ·ω_l
            if known:
                change = np.einsum("cji,cj->ci", d_l, dwell_level)[:, :2]  # ((∂L)ᵀ·ω_l,p)_xy
                turned = d_azimuth[:, :2] @ rz[:2, :2]
                total -= np.einsum("ci,cij,cj->c", turned, n_inv, change)
            else:
                body = np.einsum("cji,cj->ci", leveling, dwell_level)        # Lᵀ·R_z(β)ᵀ·ω_l
                total += np.sum((d_azimuth @ rz) * np.einsum("cij,cj->ci", d_l, body), -1)
        tilt.append(total / len(angles))
    if not levelled:
        return gyro_gradient, (tilt[0], tilt[1]), None
    dwells = []
    for beta in angles:
        rz = turn_matrix(beta)
        if known:
            row = np.zeros_like(d_azimuth)
            row[:, :2] = np.einsum("ci,cij->cj", d_azimuth[:, :2] @ rz[:2, :2], n_inv)
        else:
            row = np.einsum("ci,cij->cj", d_azimuth @ rz, leveling)
        dwells.append(row / len(angles))
    return gyro_gradient, (tilt[0], tilt[1]), np.stack(dwells)


def _linearize_single_axis(heading: np.ndarray, pitch: np.ndarray, roll: np.ndarray,
                           rate: np.ndarray, force: np.ndarray, w_h: float | np.ndarray,
                           v: float | np.ndarray, g: float | np.ndarray) -> Linearization:
    sin_e = -force[:, Y] / g
    cos_e = np.sqrt(1.0 - sin_e**2)
    azimuth = alignment.sensing_axis_azimuth(heading, pitch, roll)
    sin_a, cos_a = np.sin(azimuth), np.cos(azimuth)
    if np.any(np.abs(sin_a) < 1e-9):
        check_single_axis_heading(float(heading[np.argmin(np.abs(sin_a))]))
    zero = np.zeros_like(sin_e)
    gyro_gradient = np.stack([zero, -1.0 / (w_h * cos_e * sin_a), zero], -1)
    d_elevation = -1.0 / (g * cos_e)
    accel_gradient = np.stack([zero, -(v / w_h + cos_a * sin_e / cos_e) * d_elevation / sin_a, zero], -1)
    return Linearization(gyro_gradient, accel_gradient, rate, force, (Y,),
                         GYRO_SKEWS_SINGLE_AXIS, ACCEL_SKEWS_SINGLE_AXIS, "arcsin-arccos")


def _linearize_single_axis_levelled(op: OperatingPoint, heading: np.ndarray, pitch: np.ndarray,
                                    roll: np.ndarray, rate: np.ndarray, force: np.ndarray,
                                    w_h: float | np.ndarray,
                                    g: float | np.ndarray) -> Linearization:
    """Gradients of :func:`~gyroreq.model.alignment.azimuth_single_axis_levelled` in the
    demodulated (u_x, u_y) (rows x, y of the gyro gradient) and the mean f_y.

    Opposed directions: cos A_y = u_y/(W cos ê), the single-axis estimator without its
    vertical-rate term, so the gradients of :func:`_linearize_single_axis` with V = 0:
    δA_y = −δu_y/(W cos e sin A_y) − cos A_y tan e·δe/sin A_y, δe = −δf̄_y/(g cos e).
    Three or more directions: A_y = atan2(u_x, u_y) with (u_x, u_y) = W cos e (sin A_y,
    cos A_y), so ∂A_y/∂u_x = cos A_y/(W cos e), ∂A_y/∂u_y = −sin A_y/(W cos e), and the
    accelerometer is not used. A_y and e are those of the first dwell (docs/model.md,
    "Multi-position alignment").
    """
    if not indexed_full(op):
        return _linearize_single_axis(heading, pitch, roll, rate, force, w_h, 0.0, g)
    cos_e = np.sqrt(1.0 - (force[:, Y] / g) ** 2)
    azimuth = alignment.sensing_axis_azimuth(heading, pitch, roll)
    scale = 1.0 / (w_h * cos_e)
    zero = np.zeros_like(cos_e)
    gyro_gradient = np.stack([np.cos(azimuth) * scale, -np.sin(azimuth) * scale, zero], -1)
    return Linearization(gyro_gradient, np.zeros_like(gyro_gradient), rate, force, (Y,),
                         GYRO_SKEWS_SINGLE_AXIS, ACCEL_SKEWS_SINGLE_AXIS, "arcsin-arccos")


INDEXED_STEP = 1e-6
"""Relative step of the central differences of the indexed single-gyro estimator."""


def _linearize_single_axis_indexed(op: OperatingPoint, rate: np.ndarray,
                                   force: np.ndarray) -> Linearization:
    """Gradient of :func:`~gyroreq.model.alignment.azimuth_single_axis_indexed` in ω_x, ω_y,
    f_x, f_y, by central differences (steps 10⁻⁶·W and 10⁻⁶·g: truncation error ~10⁻¹²
    relative, rounding ~10⁻¹⁰)."""
    g, v = op.gravity, op.vertical_earth_rate
    steps = (INDEXED_STEP * op.horizontal_earth_rate, INDEXED_STEP * g)
    gradients = []
    for truth, step, other in ((rate, steps[0], force), (force, steps[1], rate)):
        grad = np.zeros_like(truth)
        for k in (X, Y):
            up, down = truth.copy(), truth.copy()
            up[:, k] += step
            down[:, k] -= step
            args_up = (up, other) if truth is rate else (other, up)
            args_down = (down, other) if truth is rate else (other, down)
            a_up = alignment.azimuth_single_axis_indexed(args_up[0][:, :2], args_up[1][:, :2], g, v)
            a_down = alignment.azimuth_single_axis_indexed(args_down[0][:, :2], args_down[1][:, :2],
                                                           g, v)
            grad[:, k] = alignment.wrap_angle(a_up - a_down) / (2 * step)
        gradients.append(grad)
    return Linearization(gradients[0], gradients[1], rate, force, (Y,),
                         GYRO_SKEWS_SINGLE_AXIS, ACCEL_SKEWS_SINGLE_AXIS, "arcsin-arccos")


def _tilt_matrices(pitch: np.ndarray, roll: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """L = R_y(θ)R_x(γ), (∂R_y/∂θ)R_x and R_y(∂R_x/∂γ) at each case (c, 3, 3), each formed
    once per distinct (θ, γ): the cases share a few tilts."""
    pitches, pitch_index = np.unique(pitch, return_inverse=True)
    rolls, roll_index = np.unique(roll, return_inverse=True)
    if len(pitches) * len(rolls) < len(pitch):
        inverse = pitch_index.reshape(-1) * len(rolls) + roll_index.reshape(-1)
        pitch, roll = np.repeat(pitches, len(rolls)), np.tile(rolls, len(pitches))
    else:
        inverse = np.arange(len(pitch))
    rx, ry = alignment.rot_x(roll), alignment.rot_y(pitch)
    return (ry @ rx)[inverse], (_d_rot_y(pitch) @ rx)[inverse], (ry @ _d_rot_x(roll))[inverse]


def _d_rot_x(angle: np.ndarray) -> np.ndarray:
    """dR_x/dγ, vectorised."""
    c, s = np.cos(angle), np.sin(angle)
    z = np.zeros_like(c)
    return np.stack([np.stack([z, z, z], -1), np.stack([z, -s, -c], -1), np.stack([z, c, -s], -1)], -2)


def _d_rot_y(angle: np.ndarray) -> np.ndarray:
    """dR_y/dθ, vectorised."""
    c, s = np.cos(angle), np.sin(angle)
    z = np.zeros_like(c)
    return np.stack([np.stack([-s, z, c], -1), np.stack([z, z, z], -1), np.stack([-c, z, -s], -1)], -2)


# --- combining a term's components --------------------------------------------------

def _rss(c: np.ndarray) -> np.ndarray:
    return np.sqrt(np.sum(np.asarray(c) ** 2, -1))


def component_weights(coefficients: np.ndarray, nature: str, options: ModelOptions) -> np.ndarray:
    """Per component, the multiple of the error that realises the term's combined figure.

    With w_k from here, Σ_k w_k·c_k equals the term's combination of its c_k
    (:func:`combined`): w = sign(c) for a Σ|c| rule, w = f·c/‖c‖ for an RSS rule
    scaled by f (1, √2 for ``quantization: paper``, 1/√6 for ``sigma``). So the
    perturbation Σ_k w_k·x·P_k has exactly the first-order effect reported, and its
    exact effect can be set beside it (:mod:`gyroreq.model.validity`).
    """
    c = np.asarray(coefficients, dtype=float)
    rule, factor = _rule(nature, options)
    if rule == "sum":
        return np.sign(c)
    norm = _rss(c)[..., None]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(norm > 0, factor * c / norm, 0.0)


def combined(coefficients: np.ndarray, nature: str, options: ModelOptions) -> np.ndarray:
    """A term's sensitivity at each case from its per-component coefficients c_k (last axis)."""
    rule, factor = _rule(nature, options)
    c = np.asarray(coefficients, dtype=float)
    return np.sum(np.abs(c), -1) if rule == "sum" else factor * _rss(c)


def _rule(nature: str, options: ModelOptions) -> tuple[str, float]:
    """("sum" | "rss", factor) for a term's nature under ``options``."""
    if nature == "random":
        return "rss", 1.0
    if nature == "quantization":
        if options.quantization == "worst":
            return "sum", 1.0
        return "rss", options.quantization_factor
    return ("sum", 1.0) if options.axes == "worst" else ("rss", 1.0)


# --- per-term perturbations: (cases, components, 6) per unit of the error ----------

def _axis_rows(lin: Linearization, sensor: str, values: np.ndarray) -> np.ndarray:
    """Rows e_k·values[:, k] on each existing axis k of ``sensor`` (gyro: δω̃, accel: δf̃)."""
    out = np.zeros((lin.cases, len(lin.axes), 6))
    offset = 0 if sensor == "gyro" else 3
    for row, k in enumerate(lin.axes):
        out[:, row, offset + k] = values[:, k]
    return out


def _ones(lin: Linearization, scale: float = 1.0) -> np.ndarray:
    return np.full((lin.cases, 3), scale)


def _skew_rows(lin: Linearization, sensor: str) -> np.ndarray:
    """Rows e_i·t_j for each skew i→j of ``sensor`` (t: the true rate or force)."""
    skews = lin.gyro_skews if sensor == "gyro" else lin.accel_skews
    truth = lin.rate if sensor == "gyro" else lin.force
    offset = 0 if sensor == "gyro" else 3
    out = np.zeros((lin.cases, len(skews), 6))
    for row, (i, j) in enumerate(skews):
        out[:, row, offset + i] = truth[:, j]
    return out


def gyro_bias_repeatability(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Run-to-run gyro bias: δω̃_k = b_k on each axis."""
    return _axis_rows(lin, "gyro", _ones(lin))


def gyro_in_run_bias(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """In-run gyro bias change δω_k on each axis; time law ``in_run`` (one dwell of T: its
    T-average w·δω_k, w of the model's ``in_run`` law: ½, 1/√3, 1)."""
    return _axis_rows(lin, "gyro", _ones(lin))


def gyro_scale_factor(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Gyro scale factor: δω̃_k = s_k·ω_b,k (SF times the true projection of Earth rate)."""
    return _axis_rows(lin, "gyro", lin.rate)


def gyro_misalignment(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Gyro skews i→j, all six (in-plane ones turn the heading 1:1): δω̃_i = α·ω_b,j."""
    return _skew_rows(lin, "gyro")


def gyro_quantization(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Pulse value μ: one pulse per axis; time law ``pulse`` (over a dwell T_d a rate error μ/T_d)."""
    return _axis_rows(lin, "gyro", _ones(lin))


def gyro_random_walk(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Angle random walk R (rad/√s) per axis; time law ``white`` (the T_d-average of white rate
    noise has σ R/√T_d)."""
    return _axis_rows(lin, "gyro", _ones(lin))


def gyro_g_sensitivity(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """g-dependent bias k_ij (rad/s per m/s²): δω̃_i = k_ij·f_b,j, all nine (i, j), each at the value."""
    out = np.zeros((lin.cases, 3 * len(lin.axes), 6))
    for n, (i, j) in enumerate((i, j) for i in lin.axes for j in (X, Y, Z)):
        out[:, n, i] = lin.force[:, j]
    return out


def gyro_rate_random_walk(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Rate random walk K (rad/s^1.5) per axis: a bias b(t) = K·W(t) from turn-on; time law
    ``walk`` (one dwell of T: σ K·√(T/3))."""
    return _axis_rows(lin, "gyro", _ones(lin))


def accel_bias_repeatability(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Run-to-run accelerometer bias: δf̃_k = b_k (a tilt error that leaks the vertical Earth rate)."""
    return _axis_rows(lin, "accel", _ones(lin))


def accel_in_run_bias(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """In-run accelerometer bias change δτ_k; time law ``in_run`` (one dwell: w·δτ_k)."""
    return _axis_rows(lin, "accel", _ones(lin))


def accel_scale_factor(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Accelerometer scale factor: δf̃_k = s_k·f_b,k (f_h = g sin θ on a tilted axis)."""
    return _axis_rows(lin, "accel", lin.force)


def accel_misalignment(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Accelerometer skews i→j, all six (out-of-plane ones read α·g): δf̃_i = α·f_b,j."""
    return _skew_rows(lin, "accel")


def accel_quantization(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Pulse value q (m/s) per axis; time law ``pulse`` (a mean-force error q/T_d per dwell)."""
    return _axis_rows(lin, "accel", _ones(lin))


def accel_velocity_random_walk(lin: Linearization, op: OperatingPoint,
                               options: ModelOptions) -> np.ndarray:
    """Velocity random walk (m/s^1.5) per axis; time law ``white`` (σ VRW/√T_d per dwell)."""
    return _axis_rows(lin, "accel", _ones(lin))


def indexing_angle_error(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Indexing angle error ε (rad, 1σ per stop): the sensor stops at β + ε, so it reads
    R_z(−ε)·(ω_b, f_b) ≈ (ω_b, f_b) − ε·ẑ×(ω_b, f_b): δω̃ = (ω_b,y, −ω_b,x, 0) and likewise
    δf̃, one component; time law ``stop`` (none without a turn). On a levelled table the
    turn axis is the local vertical, in body axes u = Lᵀ·ẑ: δω̃ = −ε·u×ω_b, and δf̃ = 0
    (f_b = −g·u is along it; docs/model.md, "Multi-position alignment")."""
    out = np.zeros((lin.cases, 1, 6))
    axis = (np.broadcast_to([0.0, 0.0, 1.0], (lin.cases, 3)) if lin.leveling is None
            else lin.leveling[:, 2, :])
    pairs = ((0, lin.rate), (3, lin.force)) if lin.leveling is None else ((0, lin.rate),)
    for offset, truth in pairs:
        turned = -np.cross(axis, truth)
        for k in lin.axes:
            out[:, 0, offset + k] = turned[:, k]
    return out


def indexing_repeatability(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Bias change across a turn Δω_t (rad/s, 1σ per turn and gyro axis): a gyro bias change
    at each turn, one component per axis; time law ``turn`` under ``options.repeatability_law``
    (``independent``: each stop's own offset from the first stop's bias; ``cumulative``: a
    step at each turn, kept to the end)."""
    return _axis_rows(lin, "gyro", _ones(lin))


TermFunction = Callable[[Linearization, OperatingPoint, ModelOptions], np.ndarray]

TERM_FUNCTIONS: dict[str, TermFunction] = {tid: globals()[function_name(tid)] for tid in TERM_IDS}
"""Each term id → the function of this module named after it (see :func:`~gyroreq.terms.function_name`)."""


CANCELLED = 1e-12
"""A demodulated sum below this fraction of the sum of its dwells' magnitudes is a cancellation."""


def perturbation_factors(lin: Linearization, op: OperatingPoint, options: ModelOptions,
                         term_id: str) -> np.ndarray:
    """P_kr of one term: (cases, components, r, 6), P_kr = Σ_p L_pr·D_p·P_k(p) per unit.

    Each of the r columns of the time law L is an independent unit variable (one factor for
    one position); :func:`perturbation` combines them into the realising change of each
    component, the population of :mod:`gyroreq.model.validity` draws them one by one.
    """
    return _factors(lin, op, options, term_id)[0]


def perturbation(lin: Linearization, op: OperatingPoint, options: ModelOptions,
                 term_id: str) -> np.ndarray:
    """P_k of one term: (cases, components, 6), the case-frame mean outputs' change per unit.

    The term's function gives the body-frame change at each dwell p (its truths
    R_z(β_p)ᵀ·(ω_c, f_c)); the demodulation D_p carries it to the case frame and the term's
    time law L (P × r, :func:`~gyroreq.model.procedure.time_factors`) weights the dwells:
    P_kr = Σ_p L_pr·D_p·P_k(p). With r > 1 independent factors, the component's realising
    change is Σ_r z_r·P_kr with z_r = c_kr/‖c_k‖ (so G·P_k = ‖c_k‖, the RSS over the factors)
    or, for pulse counts under a worst-sign rule, z_r = sign c_kr (Σ_r |c_kr|). One
    position: P_k = L·P_k(1), the familiar factors.
    """
    return _realised(lin, op, options, term_id)[0]


def dwell_perturbation_factors(lin: Linearization, op: OperatingPoint, options: ModelOptions,
                               term_id: str) -> np.ndarray:
    """:func:`perturbation_factors` per dwell: (cases, components, P, r, 6), L_pr·P_k(p), the
    body-frame change of dwell p's mean outputs per unit of factor r (the population of
    :mod:`gyroreq.model.validity` draws the factors one by one for a turned unit)."""
    return _factors(lin, op, options, term_id)[1]


def dwell_perturbation(lin: Linearization, op: OperatingPoint, options: ModelOptions,
                       term_id: str) -> np.ndarray:
    """The body-frame change of each dwell's mean outputs that realises :func:`perturbation`:
    (cases, components, P, 6), Σ_r z_r·L_pr·P_k(p) with the same z_r; demodulated and summed
    over the dwells it is :func:`perturbation` (before exact cancellations are rounded to 0).
    The validity check runs the exact estimator on the dwells with it."""
    return _realised(lin, op, options, term_id)[1]


def _factors(lin: Linearization, op: OperatingPoint, options: ModelOptions,
             term_id: str) -> tuple[np.ndarray, np.ndarray]:
    """(P_kr (cases, components, r, 6), each dwell's L_pr·P_k(p) (cases, components, P, r, 6))
    of one term; in P_kr what the turns cancel is exactly 0 (not 1e-16 of rounding)."""
    term = TERM_BY_ID[term_id]
    function = TERM_FUNCTIONS[term_id]
    factors = term_time_factors(op, options, term.time)                               # (P, r)
    total: np.ndarray | None = None
    scale: np.ndarray | None = None
    dwells = []
    for p in range(op.procedure.positions):
        raw = function(lin.at_position(p), op, options)                              # (c, k, 6)
        dwells.append(raw[:, :, None, :] * factors[p][None, None, :, None])           # (c, k, r, 6)
        share = lin.demodulate(p, raw)[:, :, None, :] * factors[p][None, None, :, None]
        total = share if total is None else total + share
        scale = np.abs(share) if scale is None else scale + np.abs(share)
    assert total is not None and scale is not None
    if op.procedure.indexed:
        total = np.where(np.abs(total) <= CANCELLED * scale, 0.0, total)
    return total, np.stack(dwells, axis=2)


def _realised(lin: Linearization, op: OperatingPoint, options: ModelOptions,
              term_id: str) -> tuple[np.ndarray, np.ndarray]:
    """(:func:`perturbation`, :func:`dwell_perturbation`) of one term."""
    term = TERM_BY_ID[term_id]
    total, by_dwell = _factors(lin, op, options, term_id)
    if total.shape[2] == 1:
        return total[:, :, 0, :], by_dwell[:, :, :, 0, :]
    c = np.einsum("ckrm,cm->ckr", total, lin.gradient)
    if term.time == "pulse" and _rule(term.nature, options)[0] == "sum":
        z = np.sign(c)
    else:
        norm = np.sqrt(np.sum(c**2, -1, keepdims=True))
        with np.errstate(invalid="ignore", divide="ignore"):
            z = np.where(norm > 0, c / norm, 0.0)
    return np.einsum("ckr,ckrm->ckm", z, total), np.einsum("ckr,ckprm->ckpm", z, by_dwell)


def dwell_coefficients(lin: Linearization, op: OperatingPoint, options: ModelOptions,
                       term_id: str) -> np.ndarray:
    """(cases, components, P): (G·D_p)·P_k(p), each dwell's share per unit before time weights.

    The term functions are spatial (their time behaviour is the time law), so this does not
    depend on the alignment time: it is memoised on ``lin`` and a readiness search over T
    only re-weights it.
    """
    cached = lin.spatial.get(term_id)
    if cached is not None:
        return cached
    function = TERM_FUNCTIONS[term_id]
    dwells = [np.einsum("ckm,cm->ck", function(lin.at_position(p), op, options),
                        lin.dwell_gradient(p))
              for p in range(len(lin.procedure.angles))]
    out = dwells[0][..., None] if len(dwells) == 1 else np.stack(dwells, axis=-1)
    lin.spatial[term_id] = out
    return out


def coefficients(lin: Linearization, op: OperatingPoint, options: ModelOptions,
                 term_id: str) -> np.ndarray:
    """c_k = G·P_k of one term: (cases, components), rad of azimuth per SI unit.

    c_kr = Σ_p L_pr·(G·D_p)·P_k(p) (:func:`dwell_coefficients` weighted by the time law),
    then combined over the r factors as :func:`perturbation` does (signed for r = 1).
    """
    term = TERM_BY_ID[term_id]
    factors = term_time_factors(op, options, term.time)                               # (P, r)
    return _weighted(dwell_coefficients(lin, op, options, term_id), factors[None],
                     op.procedure.indexed, term_id, options)[0]


def draw_coefficients(lin: Linearization, op: OperatingPoint, options: ModelOptions,
                      term_id: str) -> np.ndarray:
    """c_kr of one term: (cases, components, r), rad of azimuth per SI unit of each
    independent draw, before :func:`coefficients` combines the r factors.

    c_kr = Σ_p L_pr·(G·D_p)·P_k(p): component k and factor r of the time law (one turn's
    bias step, one stop's angle error, one dwell's pulse count, …; r = 1 for a constant
    error at one position). With x_kr the independent zero-mean draws of 1σ x, the term's
    azimuth error is Σ_kr c_kr·x_kr (docs/model.md, "Readings": the distribution of the total).
    """
    term = TERM_BY_ID[term_id]
    factors = term_time_factors(op, options, term.time)                               # (P, r)
    return _factor_coefficients(dwell_coefficients(lin, op, options, term_id), factors[None],
                                op.procedure.indexed)[0]


def term_time_factors(op: OperatingPoint, options: ModelOptions, law: str) -> np.ndarray:
    """L (P × r) of time law ``law`` at ``op`` under ``options`` (its in-run law and weight and
    its turn repeatability law): :func:`~gyroreq.model.dwells.time_factors`, the one call every
    path of this module makes."""
    return time_factors(op.procedure, op.alignment_time, law, options.in_run,
                        options.in_run_weight, options.repeatability_law)


def time_factors_over_time(procedure: Procedure, times: np.ndarray, law: str,
                           options: ModelOptions) -> np.ndarray:
    """(T, P, r): the time law's L (:func:`~gyroreq.model.dwells.time_factors`) at each total
    alignment time of ``times`` (docs/model.md, "Multi-position alignment", time laws).

    A law that does not depend on T (``constant``, ``stop``, ``turn``, the in-run ``step``
    law or an explicit ``in_run_weight``) is formed once and repeated.
    """
    def at(t: float) -> np.ndarray:
        return time_factors(procedure, t, law, options.in_run, options.in_run_weight,
                            options.repeatability_law)

    timeless = law in ("constant", "stop", "turn") or (
        law == "in_run" and (options.in_run_weight is not None or options.in_run == "step"))
    if timeless or len(times) == 0:
        one = at(float(times[0]) if len(times) else 1.0)
        return np.broadcast_to(one, (len(times), *one.shape))
    return np.stack([at(float(t)) for t in times])


def _weighted(spatial: np.ndarray, factors: np.ndarray, indexed: bool, term_id: str,
              options: ModelOptions) -> np.ndarray:
    """c_k at each alignment time: (T, cases, components) from the dwell coefficients
    (cases, components, P) and the time law's factors (T, P, r) of a procedure (``indexed``:
    with turns).

    c_kr(T) = Σ_p L_pr(T)·(G·D_p)·P_k(p); a sum below :data:`CANCELLED` of the sum of its
    dwells' magnitudes is an exact cancellation; the r independent factors combine as
    √Σ_r c_kr² (Σ_r |c_kr| for pulse counts under a worst-sign rule). Assumes the dwell
    coefficients do not depend on T (docs/model.md, "Multi-position alignment").

    One dwell and one factor: a product. Several dwells: at one time an einsum, at many one
    matrix product per time (the same sums, added in another order: equal to ~1e-15).
    """
    c = _factor_coefficients(spatial, factors, indexed)
    if c.shape[-1] == 1:
        return c[..., 0]
    term = TERM_BY_ID[term_id]
    if term.time == "pulse" and _rule(term.nature, options)[0] == "sum":
        return np.sum(np.abs(c), -1)
    return np.sqrt(np.sum(c**2, -1))


def _factor_coefficients(spatial: np.ndarray, factors: np.ndarray, indexed: bool) -> np.ndarray:
    """c_kr(T) = Σ_p L_pr(T)·(G·D_p)·P_k(p): (T, cases, components, r), an exact cancellation
    (below :data:`CANCELLED` of the sum of the dwells' magnitudes) set to 0 (``indexed``)."""
    if factors.shape[1:] == (1, 1) and spatial.shape[-1] == 1:
        c = (spatial[None, :, :, 0] * factors[:, 0, 0][:, None, None])[..., None]
    else:
        c = _dwell_sum(spatial, factors)
    if indexed:  # what cancels, cancels exactly (not to 1e-16 of rounding)
        scale = _dwell_sum(np.abs(spatial), np.abs(factors))
        c = np.where(np.abs(c) <= CANCELLED * scale, 0.0, c)
    return c


def _dwell_sum(spatial: np.ndarray, factors: np.ndarray) -> np.ndarray:
    """Σ_p spatial_ckp·factors_tpr: (T, cases, components, r)."""
    if factors.shape[0] == 1:
        return np.einsum("ckp,pr->ckr", spatial, factors[0])[None]
    n_cases, n_components, n_dwells = spatial.shape
    flat = np.matmul(spatial.reshape(1, n_cases * n_components, n_dwells), factors)
    return flat.reshape(len(factors), n_cases, n_components, factors.shape[-1])


def case_sensitivities(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Every term's sensitivity at every case: (cases, terms), TERMS order."""
    return case_sensitivities_over_time(lin, op, options, np.array([op.alignment_time]))[0]


def case_sensitivities_over_time(lin: Linearization, op: OperatingPoint, options: ModelOptions,
                                 times: np.ndarray) -> np.ndarray:
    """Every term's sensitivity at every case and alignment time: (T, cases, terms).

    :func:`case_sensitivities` at ``op.with_(alignment_time=t)`` for each t of ``times``: the
    linearisation and the dwell coefficients do not depend on T, only the time laws' factors
    do (:func:`time_factors_over_time`), so each term is one product over all T.
    """
    return np.moveaxis(_part_sensitivities(_spatial_of(lin, op, options), op, options,
                                           np.asarray(times, dtype=float).reshape(-1), {}), 1, 2)


SpatialOf = Callable[[str], np.ndarray]
"""A term id → its :func:`dwell_coefficients` (cases, components, P) on some cases."""


def _spatial_of(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> SpatialOf:
    return lambda term_id: dwell_coefficients(lin, op, options, term_id)


def _part_sensitivities(spatial_of: SpatialOf, op: OperatingPoint, options: ModelOptions,
                        times: np.ndarray, factors: dict[str, np.ndarray]) -> np.ndarray:
    """(T, terms, cases): :func:`case_sensitivities_over_time` on the cases whose dwell
    coefficients ``spatial_of`` gives, with the cases last (the worst case reduces over them);
    ``factors`` memoises the time laws' factors for these times.

    A term whose factors are the same at every T (``constant``, ``stop``, ``turn``, the ramp
    at one position) is evaluated once; one whose factors are positive multiples of the first
    time's, L(T) = α(T)·L(T₀) (the ``pulse`` law's 1/T_d, the ``white`` law's 1/√T_d, the
    ``walk`` law's √(T/3) at one position), is evaluated at T₀ and scaled, s(T) = α(T)·s(T₀):
    every step from L to s (the sums over dwells, the cancellation test, the combinations over
    factors and components) is positively homogeneous, so this holds exactly, and in floating
    point to rounding (~1e-16). Other laws (the walk over several dwells, the ramp with turns)
    are weighted at every T.
    """
    columns = []
    indexed = op.procedure.indexed
    for tid in TERM_IDS:
        term = TERM_BY_ID[tid]
        if term.time not in factors:
            factors[term.time] = time_factors_over_time(op.procedure, times, term.time, options)
        law = factors[term.time]
        alpha = _proportion(law)
        c = _weighted(spatial_of(tid), law if alpha is None else law[:1], indexed, tid, options)
        column = combined(c, term.nature, options)                                  # (T, c)
        if alpha is not None and len(law) > 1:
            column = (np.broadcast_to(column, (len(law), column.shape[1])) if alpha is _SAME
                      else alpha[:, None] * column)
        columns.append(column)
    return np.stack(columns, axis=1)


_SAME = np.ones(0)
"""The proportion of factors that are the same at every time."""


def _proportion(law: np.ndarray) -> np.ndarray | None:
    """α (T,) with law[t] = α_t·law[0] and α > 0 (:data:`_SAME` when all are equal), or None."""
    if len(law) == 1 or law.strides[0] == 0 or bool(np.all(law == law[:1])):
        return _SAME
    first = law[0]
    if first.size == 0:
        return _SAME
    k = int(np.argmax(np.abs(first)))
    if first.flat[k] == 0:
        return None
    alpha = law.reshape(len(law), -1)[:, k] / first.flat[k]
    if np.all(alpha > 0) and np.allclose(law, alpha[:, None, None] * first, rtol=1e-13, atol=0.0):
        return alpha
    return None


@dataclass(frozen=True)
class CaseBlock:
    """The cases of :func:`cases` at ``headings`` (None: its own) as arrays; the
    :class:`Case` objects are made only when asked for (the worst-case search reads the
    arrays, the validity check a few cases)."""

    op: OperatingPoint
    algorithm: Algorithm
    headings: tuple[float, ...] | None
    arrays: CaseArrays

    @cached_property
    def cases(self) -> tuple[Case, ...]:
        return tuple(cases(self.op, self.algorithm,
                           None if self.headings is None else list(self.headings)))


@dataclass(frozen=True)
class Part:
    """One block of cases of the worst-case search (the coarse grid, or a refinement), its
    linearisation and its headings."""

    blocks: tuple[CaseBlock, ...]
    lin: Linearization
    headings: np.ndarray

    @property
    def cases(self) -> tuple[Case, ...]:
        return tuple(c for block in self.blocks for c in block.cases)


TIME_BLOCK = 64
"""Alignment times evaluated together by :func:`sensitivities_over_time` (bounds the memory of
the (T, cases, components, factors) arrays)."""


def sensitivities(op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """s_i of the strict model, in the order of :data:`gyroreq.terms.TERMS`: the worst case."""
    return _worst_at(op, options)[0][0].copy()


@lru_cache(maxsize=256)
def _worst_at(op: OperatingPoint, options: ModelOptions) -> tuple[np.ndarray, list[Refinement]]:
    """:func:`_worst_over_time` at the operating point's own alignment time, memoised: the
    sensitivities and :func:`evaluation` (the validity check) share one worst-case search."""
    return _worst_over_time(op, options, np.array([op.alignment_time]))


def sensitivities_over_time(op: OperatingPoint, options: ModelOptions,
                            times: Sequence[float] | np.ndarray) -> np.ndarray:
    """s_i at each total alignment time T of ``times``: (len(times), terms), TERMS order.

    Row t equals :func:`sensitivities` at ``op.with_(alignment_time=times[t])`` (to ~1e-15;
    one time: the same number). The linearisation and :func:`dwell_coefficients` do not
    depend on T, only the time laws' factors do (docs/model.md, "Multi-position alignment"):
    the cases are linearised once and each term is weighted for a block of times at once
    (:func:`_part_sensitivities`). A heading grid is refined as :func:`evaluation` does for
    one T, once per group of times whose maxima fall on the same headings. Assumes every T
    leaves a dwell (T > n_t·τ_i).
    """
    times = np.asarray(times, dtype=float).reshape(-1)
    out = np.empty((len(times), len(TERM_IDS)))
    for start in range(0, len(times), TIME_BLOCK):
        block = times[start:start + TIME_BLOCK]
        out[start:start + len(block)] = _worst_over_time(op, options, block)[0]
    return out


Refinement = tuple[tuple[float, ...], tuple[float, ...]]
"""The headings of the terms' maxima on the coarse grid and on the first refinement."""


def _worst_over_time(op: OperatingPoint, options: ModelOptions,
                     times: np.ndarray) -> tuple[np.ndarray, list[Refinement]]:
    """The worst case over the cases at each alignment time: (T, terms), and per time the
    headings the grid was refined around (empty without a heading grid).

    Each block of cases (the coarse grid, each refinement) is evaluated on its own; a term's
    maximum over their union is the largest of their maxima (the rows are independent). When
    every term's time factors are positive multiples of the first time's (one position: all
    laws), s(T) = α(T)·s(T₀) at every case (:func:`_part_sensitivities`), so the worst case
    is the first time's, scaled, and its maxima are on the same headings.
    """
    factors = {law: time_factors_over_time(op.procedure, times, law, options)
               for law in {TERM_BY_ID[tid].time for tid in TERM_IDS}}
    if len(times) > 1:
        proportions = [_proportion(factors[TERM_BY_ID[tid].time]) for tid in TERM_IDS]
        if all(a is not None for a in proportions):  # every term scales: one time is enough
            worst, refinement = _worst_over_time(op, options, times[:1])
            scale = np.stack([np.ones(len(times)) if a is None or a is _SAME else a
                              for a in proportions], axis=-1)
            return worst * scale, refinement * len(times)
    algorithm = estimator(op, options)
    timeless = _timeless(op)
    base = _linearized(timeless, algorithm, None)
    s_base = _part_sensitivities(_spatial_of(base.lin, op, options), op, options, times,
                                 factors)                                          # (T, terms, c)
    if not heading_grid(op, algorithm):
        return s_base.max(axis=2), [((), ())] * len(times)
    out = np.empty((len(times), len(TERM_IDS)))
    keys: list[Refinement] = [((), ())] * len(times)
    for first, rows in _groups(_maxima([base.headings], [s_base])):
        some = _subset(factors, rows, len(times))
        mid = _linearized(timeless, algorithm, first, HEADING_GRID_STEP, HEADING_MID_STEP)
        s_coarse = s_base if len(rows) == len(times) else s_base[rows]
        s_mid = _part_sensitivities(_spatial_of(mid.lin, op, options), op, options, times[rows],
                                    some)
        for second, sub in _groups(_maxima([base.headings, mid.headings], [s_coarse, s_mid])):
            best = np.maximum(s_coarse[sub].max(axis=2), s_mid[sub].max(axis=2))
            if second:
                fine = _linearized(timeless, algorithm, second, HEADING_MID_STEP,
                                   HEADING_REFINE_STEP)
                s_fine = _part_sensitivities(_spatial_of(fine.lin, op, options), op, options,
                                             times[rows[sub]],
                                             _subset(some, sub, len(rows)))
                best = np.maximum(best, s_fine.max(axis=2))
            out[rows[sub]] = best
            for t in rows[sub]:
                keys[t] = (first, second)
    return out, keys


def sensitivities_over_latitude(op: OperatingPoint, options: ModelOptions,
                                latitudes: Sequence[float] | np.ndarray,
                                gravities: Sequence[float] | np.ndarray | None = None,
                                ) -> np.ndarray:
    """s_i at each latitude φ (rad) of ``latitudes``: (len(latitudes), terms), TERMS order.

    Row j equals :func:`sensitivities` at ``op.with_(latitude=latitudes[j])`` to ~1e-15, or
    with ``gravities`` (m/s², one per latitude) at ``op.with_(latitude=latitudes[j],
    gravity=gravities[j])``. The coarse heading grid (every latitude's same cases) is
    linearised three times (:func:`latitude_basis`), and once more at twice the gravity when
    it varies (:func:`gravity_degrees`); the refinements around each latitude's maxima are
    linearised for all latitudes at once (:func:`_linearize_stack`), as :func:`evaluation`
    refines for one latitude. One gyro indexed to three or more directions on the case table
    (a linearisation by central differences of a nonlinear estimator, not exactly of that form)
    and fewer than four latitudes are evaluated one by one (on a levelled table its estimator
    has closed-form gradients, :func:`_linearize_single_axis_levelled`, and the basis applies).
    """
    lats = np.asarray(latitudes, dtype=float).reshape(-1)
    gs = (np.full(len(lats), op.gravity) if gravities is None
          else np.asarray(gravities, dtype=float).reshape(-1))
    if len(gs) != len(lats):
        raise ValueError(f"expected one gravity per latitude, got {len(gs)} for {len(lats)}")
    ops = [op.with_(latitude=float(phi), gravity=float(g)) for phi, g in zip(lats, gs, strict=True)]
    if (indexed_full(op) and not levelled_one_gyro(op)) or len(ops) < 4:
        return _one_by_one(ops, options)
    algorithm = estimator(op, options)
    degrees = gravity_degrees(op, options, algorithm) if np.any(gs != op.gravity) else {}
    if degrees is None:
        return _one_by_one(ops, options)
    times = np.array([op.alignment_time])
    basis = latitude_basis(op, options, algorithm)
    factors: dict[str, np.ndarray] = {}
    coarse = [_part_sensitivities(_spatial_at(basis, o, degrees, op.gravity), o, options, times,
                                  factors)[0] for o in ops]                        # (terms, c)
    if not heading_grid(op, algorithm):
        return np.array([s.max(axis=1) for s in coarse])
    headings = _linearized(_timeless(op), algorithm, None).headings
    firsts = [_maxima([headings], [s[None]])[0] for s in coarse]
    mids = _stacked_refinements(ops, options, algorithm, firsts, HEADING_GRID_STEP,
                                HEADING_MID_STEP)
    seconds = [_maxima([headings, h], [s[None], m[None]])[0]
               for s, (h, m) in zip(coarse, mids, strict=True)]
    fines = _stacked_refinements(ops, options, algorithm, seconds, HEADING_MID_STEP,
                                 HEADING_REFINE_STEP)
    return np.array([np.maximum(np.maximum(s.max(axis=1), m.max(axis=1)), f.max(axis=1))
                     for s, (_, m), (_, f) in zip(coarse, mids, fines, strict=True)])


def _one_by_one(ops: Sequence[OperatingPoint], options: ModelOptions) -> np.ndarray:
    """:func:`sensitivities` at each operating point: (len(ops), terms)."""
    return np.array([sensitivities(o, options) for o in ops]).reshape(len(ops), len(TERM_IDS))


def gravity_degrees(op: OperatingPoint, options: ModelOptions,
                    algorithm: Algorithm) -> dict[str, int] | None:
    """Per term the degree d ∈ {−1, 0, 1} with :func:`dwell_coefficients` ∝ g^d on the cases of
    :func:`cases`, or None when some term's are not of that form (to 1e-12 of the largest).

    The gyro gradient does not depend on g and the accelerometer gradient is ∝ 1/g (the
    levelling gradients: 1/(g cos θ) for arcsin-arccos, f/|f|² for atan2, 1/(g cos e) for one
    gyro); the specific force is ∝ g, the rate is not; a perturbation row is a constant, a
    rate or a force, the same kind for every row of a term ("Error terms"), so a term's
    coefficients scale as g⁰ (rates, or forces through the accelerometer gradient), g¹ (the
    g-dependent gyro bias) or g⁻¹ (constant accelerometer rows). Read from the coefficients at
    φ = 45° with the operating point's g and with 2·g.
    """
    timeless = _timeless(op).with_(latitude=math.pi / 4)
    ops = (timeless, timeless.with_(gravity=2.0 * op.gravity))
    lins = [_linearized(o, algorithm, None).lin for o in ops]
    out = {}
    for tid in TERM_IDS:
        one, two = (dwell_coefficients(lin, o, options, tid) for lin, o in zip(lins, ops, strict=True))
        tolerance = 1e-12 * float(np.abs(one).max(initial=0.0))
        degree = next((d for d in (0, -1, 1)
                       if np.all(np.abs(two - 2.0**d * one) <= tolerance)), None)
        if degree is None:
            return None
        out[tid] = degree
    return out


def latitude_basis(op: OperatingPoint, options: ModelOptions,
                   algorithm: Algorithm) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(A, B, C) per term with :func:`dwell_coefficients` = A/W + B + C·V/W on the cases of
    :func:`cases` at every latitude (W = Ω cos φ, V = Ω sin φ).

    The gradients are G^ω = ĝ/W and G^f = a + (V/W)·b, the rate ω_b = W·u + V·v and the
    specific force does not depend on φ (docs/model.md, "Linearisation": d_A ∝ 1/W, the
    levelling gradients ∇θ, ∇γ depend on f only); a perturbation is a constant, a truth, or
    a truth turned (ω̃ rows take ω_b, f_b or 1, f̃ rows f_b or 1; "Error terms"), so each
    coefficient is of that form. A, B, C from the coefficients at (φ, Ω) = (0, Ω), (0, 2Ω)
    and (45°, Ω). Assumes a linearisation in closed form (not one gyro indexed to three or
    more directions on the case axis, :func:`indexed_full`).
    """
    timeless = _timeless(op)
    ops = (timeless.with_(latitude=0.0), timeless.with_(latitude=0.0, earth_rate=2 * op.earth_rate),
           timeless.with_(latitude=math.pi / 4))
    lins = [_linearized(o, algorithm, None).lin for o in ops]
    (w1, w2, w3), v3 = [o.horizontal_earth_rate for o in ops], ops[2].vertical_earth_rate
    out = {}
    for tid in TERM_IDS:
        s1, s2, s3 = (dwell_coefficients(lin, o, options, tid) for lin, o in zip(lins, ops, strict=True))
        a = (s1 - s2) / (1.0 / w1 - 1.0 / w2)
        b = s1 - a / w1
        out[tid] = (a, b, (s3 - a / w3 - b) / (v3 / w3))
    return out


def _spatial_at(basis: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]],
                op: OperatingPoint, degrees: dict[str, int] | None = None,
                gravity: float | None = None) -> SpatialOf:
    """The dwell coefficients A/W + B + C·V/W at ``op``'s latitude (:func:`latitude_basis`),
    times (g/``gravity``)^d at ``op``'s g with the term's ``degrees`` (:func:`gravity_degrees`;
    none: the basis's gravity)."""
    w, v = op.horizontal_earth_rate, op.vertical_earth_rate

    def spatial(term_id: str) -> np.ndarray:
        a, b, c = basis[term_id]
        out = a / w + b + c * (v / w)
        degree = (degrees or {}).get(term_id, 0)
        if degree and gravity is not None and op.gravity != gravity:
            out = out * (op.gravity / gravity) ** degree
        return out

    return spatial


def _stacked_refinements(ops: Sequence[OperatingPoint], options: ModelOptions, algorithm: Algorithm,
                         arounds: Sequence[tuple[float, ...]], half_width: float, step: float,
                         ) -> list[tuple[np.ndarray, np.ndarray]]:
    """For each operating point (differing in latitude only), the headings and the
    sensitivities (terms, cases) of the grid of ``step`` within ±``half_width`` of each
    heading of its ``arounds`` (:func:`_linearized`): linearised and evaluated together
    (the cases are independent, and the term functions do not read the latitude)."""
    key = _caseless(ops[0])
    assert all(arounds), "every term has a maximum"
    arrays = [CaseArrays.concatenate(
        [_case_block(key, algorithm, tuple(float(h) for h in b + np.arange(
            -half_width, half_width + 1e-12, step))).arrays for b in around])
        for around in arounds]
    timeless = [_timeless(o) for o in ops]
    lin = _linearize_stack(timeless, arrays, algorithm)
    times = np.array([ops[0].alignment_time])
    sens = _part_sensitivities(_spatial_of(lin, timeless[0], options), ops[0], options, times,
                               {})[0]
    bounds = np.cumsum([0, *(len(a.heading) for a in arrays)])
    return [(a.heading, sens[:, lo:hi])
            for a, lo, hi in zip(arrays, bounds[:-1], bounds[1:], strict=True)]


def _subset(factors: dict[str, np.ndarray], rows: np.ndarray, n: int) -> dict[str, np.ndarray]:
    """The memoised time factors at the times ``rows`` of the ``n`` they were formed for."""
    if len(rows) == n:
        return factors
    return {law: f[rows] for law, f in factors.items()}


def _groups(keys: list[tuple[float, ...]]) -> list[tuple[tuple[float, ...], np.ndarray]]:
    """Each distinct key (in order of first appearance) and the indices where it occurs."""
    where: dict[tuple[float, ...], list[int]] = {}
    for i, key in enumerate(keys):
        where.setdefault(key, []).append(i)
    return [(key, np.array(rows)) for key, rows in where.items()]


@lru_cache(maxsize=256)
def evaluation(op: OperatingPoint, options: ModelOptions) -> tuple[tuple[Case, ...], Linearization]:
    """The cases the worst case is taken over, and their linearisation (same row order).

    Memoised on the frozen operating point and options: the validity check
    (:mod:`gyroreq.model.validity`) reads it. Do not modify the arrays.

    For a heading grid (``atan2``, one gyro indexed to three or more directions) at the
    worst heading: the 1° grid of :func:`cases`, then for each term a 0.1° grid within ±1°
    of its maximum, then a 0.01° grid within ±0.1° of the refined maximum (the union of all,
    so each term's maximum over the union is its maximum over heading to ~1e-8). The
    linearisations do not depend on the alignment time, so they are memoised apart
    (:func:`_linearized`): a readiness search re-uses them.
    """
    algorithm = estimator(op, options)
    timeless = _timeless(op)
    if not heading_grid(op, algorithm):
        base = _linearized(timeless, algorithm, None)
        return base.cases, base.lin
    first, second = _worst_at(op, options)[1][0]
    return _refined(timeless, algorithm, first, second)


def _maxima(headings: Sequence[np.ndarray], sens: Sequence[np.ndarray]) -> list[tuple[float, ...]]:
    """Per alignment time, the headings of the terms' maxima over the blocks of cases
    ``sens`` ((T, terms, cases) each, their cases at ``headings``, in order): for each term
    the first case within 1e-9 of its maximum over all blocks (a heading-independent term
    would otherwise pick its maximum by rounding noise, and the refinement would change with
    T)."""
    peak = sens[0].max(axis=2)
    for block in sens[1:]:
        peak = np.maximum(peak, block.max(axis=2))
    threshold = (peak * (1.0 - 1e-9))[..., None]
    chosen = np.full(peak.shape, headings[0][0])      # none within: the first case (argmax)
    found = np.zeros(peak.shape, dtype=bool)
    for at, block in zip(headings, sens, strict=True):
        top = block >= threshold
        hit = top.any(axis=2) & ~found
        chosen[hit] = at[np.argmax(top, axis=2)[hit]]
        found |= hit
    return [tuple(float(h) for h in np.unique(row)) for row in chosen]


def _timeless(op: OperatingPoint) -> OperatingPoint:
    """``op`` with the alignment time removed (the linearisation does not depend on it)."""
    return op.with_(alignment_time=0.0)


@lru_cache(maxsize=256)
def _refined(op: OperatingPoint, algorithm: Algorithm, first: tuple[float, ...],
             second: tuple[float, ...]) -> tuple[tuple[Case, ...], Linearization]:
    """The coarse cases, the 0.1° grids around ``first`` and the 0.01° grids around
    ``second``, one linearisation (memoised)."""
    parts = [_linearized(op, algorithm, None),
             _linearized(op, algorithm, first, HEADING_GRID_STEP, HEADING_MID_STEP)]
    if second:
        parts.append(_linearized(op, algorithm, second, HEADING_MID_STEP, HEADING_REFINE_STEP))
    case_list = tuple(c for part in parts for c in part.cases)
    lin = parts[0].lin
    arrays = [np.concatenate([getattr(part.lin, name) for part in parts])
              for name in ("gyro_gradient", "accel_gradient", "rate", "force")]
    leveling = gradients = None
    if lin.leveling is not None:
        leveling = np.concatenate([part.lin.leveling for part in parts])
    if lin.gyro_dwell_gradients is not None:
        gradients = np.concatenate([part.lin.gyro_dwell_gradients for part in parts], axis=1)
    return case_list, replace(lin, gyro_gradient=arrays[0], accel_gradient=arrays[1],
                              rate=arrays[2], force=arrays[3], leveling=leveling,
                              gyro_dwell_gradients=gradients, spatial={})


@lru_cache(maxsize=512)
def _linearized(op: OperatingPoint, algorithm: Algorithm, around: tuple[float, ...] | None,
                half_width: float = 0.0, step: float = 0.0) -> Part:
    """The cases of :func:`cases` (``around`` None) or the grids of ``step`` within
    ±``half_width`` of each heading in ``around``, and their linearisation (memoised, so
    that its :func:`dwell_coefficients` are shared by every alignment time)."""
    key = _caseless(op)
    blocks: tuple[CaseBlock, ...]
    if around is None:
        blocks = (_case_block(key, algorithm, None),)
    else:
        blocks = tuple(_case_block(key, algorithm,
                                   tuple(float(h) for h in b + np.arange(-half_width,
                                                                         half_width + 1e-12, step)))
                       for b in around)
    arrays = CaseArrays.concatenate([block.arrays for block in blocks])
    return Part(blocks, _linearize_arrays(op, arrays, algorithm), arrays.heading)


def _caseless(op: OperatingPoint) -> OperatingPoint:
    """``op`` without what the cases do not depend on (the latitude and the alignment time)."""
    return op.with_(latitude=0.0, alignment_time=0.0)


@lru_cache(maxsize=2048)
def _case_block(op: OperatingPoint, algorithm: Algorithm,
                headings: tuple[float, ...] | None) -> CaseBlock:
    """The cases of :func:`cases` at ``headings`` (None: its own) as arrays, memoised on
    ``op`` without latitude and time (:func:`_caseless`), so every latitude shares them.

    Where every heading has the same tilt and branch cases (all but the three-axis
    arcsin-arccos estimator, whose branches depend on the heading), the arrays are those
    cases tiled over the headings; otherwise they are read from the cases.
    """
    if op.configuration == "three-axis" and algorithm == "arcsin-arccos":
        block = CaseBlock(op, algorithm, headings, CaseArrays.of([]))
        return replace(block, arrays=CaseArrays.of(block.cases))
    pattern = list(cases(op, algorithm, headings=[0.0]))     # also checks the heading's domain
    at = np.array(case_headings(op, algorithm) if headings is None else headings, dtype=float)
    n = len(pattern)
    arrays = CaseArrays(np.repeat(at, n), np.tile(np.array([c.pitch for c in pattern]), len(at)),
                        np.tile(np.array([c.roll for c in pattern]), len(at)),
                        np.repeat(np.array([_natural_branch(float(h)) == "asin" for h in at],
                                           dtype=bool), n))
    return CaseBlock(op, algorithm, headings, arrays)
