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
:mod:`gyroreq.model.validity`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np

from gyroreq.model import alignment
from gyroreq.model.dwells import demodulation, single_axis_mode, time_factors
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
    spatial: dict[str, np.ndarray] = field(default_factory=dict, compare=False, repr=False)
    """Memo of :func:`dwell_coefficients` per term (they do not depend on the time)."""

    def at_position(self, p: int) -> Linearization:
        """The same cases with the body-frame truths of dwell p: R_z(β_p)ᵀ·(ω_c, f_c)."""
        beta = self.procedure.angles[p]
        if beta == 0.0:
            return self
        rz = alignment.rot_z(beta)
        return replace(self, rate=self.rate @ rz, force=self.force @ rz)

    def demodulate(self, p: int, body: np.ndarray) -> np.ndarray:
        """Body-frame perturbations of dwell p (..., 6) → their share of the case-frame means."""
        if self.demodulation is None:
            return body
        d = self.demodulation[p]
        return np.concatenate([body[..., :3] @ d.T, body[..., 3:] @ d.T], -1)

    def dwell_gradient(self, p: int) -> np.ndarray:
        """(cases, 6): the gradient with respect to dwell p's body-frame mean outputs, G·D_p."""
        if self.demodulation is None:
            return self.gradient
        d = self.demodulation[p]
        return np.concatenate([self.gyro_gradient @ d, self.accel_gradient @ d], axis=-1)

    @property
    def gradient(self) -> np.ndarray:
        """(cases, 6): the gyro gradient then the accelerometer gradient."""
        return np.concatenate([self.gyro_gradient, self.accel_gradient], axis=-1)

    @property
    def cases(self) -> int:
        return int(self.gyro_gradient.shape[0])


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
        if op.heading is not None:
            headings = [op.heading]
        elif heading_grid(op, algorithm):
            headings = list(np.arange(0.0, 2 * math.pi, HEADING_GRID_STEP))
        else:
            headings = [q, -q, 3 * q, -3 * q]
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


def indexed_full(op: OperatingPoint) -> bool:
    """One gyro turned to three or more directions: both horizontal components are known."""
    return op.configuration == "single-axis" and single_axis_mode(op.procedure) == "full"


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
    heading = np.array([c.heading for c in cases])
    p = np.array([c.pitch for c in cases])
    r = np.array([c.roll for c in cases])
    rate, force = alignment.true_measurements(op.latitude, heading, p, r, op.gravity, op.earth_rate)
    lin = _linearize_case_frame(op, heading, p, r, rate, force, cases, algorithm)
    if not op.procedure.indexed:
        return lin
    return replace(lin, procedure=op.procedure,
                   demodulation=demodulation(op.procedure, op.configuration))


def _linearize_case_frame(op: OperatingPoint, heading: np.ndarray, p: np.ndarray, r: np.ndarray,
                          rate: np.ndarray, force: np.ndarray, cases: Sequence[Case],
                          algorithm: Algorithm) -> Linearization:
    """The gradients with respect to the case-frame (demodulated) mean outputs."""
    if indexed_full(op):
        return _linearize_single_axis_indexed(op, rate, force)
    if op.configuration == "single-axis":
        return _linearize_single_axis(op, heading, p, r, rate, force)
    w_h, g = op.horizontal_earth_rate, op.gravity
    zero = np.zeros_like(p)
    leveling = alignment.rot_y(p) @ alignment.rot_x(r)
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
        use_asin = np.array([(c.branch or _natural_branch(c.heading)) == "asin" for c in cases])
        with np.errstate(divide="ignore"):
            d_azimuth = np.where(use_asin[:, None],
                                 np.stack([zero, -1.0 / (w_h * np.cos(heading)), zero], -1),
                                 np.stack([-1.0 / (w_h * np.sin(heading)), zero, zero], -1))
    d_level_d_pitch = np.einsum("cij,cj->ci", _d_rot_y(p) @ alignment.rot_x(r), rate)
    d_level_d_roll = np.einsum("cij,cj->ci", alignment.rot_y(p) @ _d_rot_x(r), rate)
    gyro_gradient = np.einsum("ci,cij->cj", d_azimuth, leveling)
    accel_gradient = (np.sum(d_azimuth * d_level_d_pitch, -1)[:, None] * d_pitch
                      + np.sum(d_azimuth * d_level_d_roll, -1)[:, None] * d_roll)
    return Linearization(gyro_gradient, accel_gradient, rate, force, (X, Y, Z),
                         GYRO_SKEWS_THREE_AXIS, ACCEL_SKEWS_THREE_AXIS, algorithm)


def _linearize_single_axis(op: OperatingPoint, heading: np.ndarray, pitch: np.ndarray,
                           roll: np.ndarray, rate: np.ndarray, force: np.ndarray) -> Linearization:
    g, w_h, v = op.gravity, op.horizontal_earth_rate, op.vertical_earth_rate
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
    rows = []
    for i in lin.axes:
        for j in (X, Y, Z):
            row = np.zeros((lin.cases, 6))
            row[:, i] = lin.force[:, j]
            rows.append(row)
    return np.stack(rows, axis=1)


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
    δf̃, one component; time law ``stop`` (none without a turn)."""
    out = np.zeros((lin.cases, 1, 6))
    for offset, truth in ((0, lin.rate), (3, lin.force)):
        turned = np.stack([truth[:, Y], -truth[:, X], np.zeros(lin.cases)], -1)
        for k in lin.axes:
            out[:, 0, offset + k] = turned[:, k]
    return out


def indexing_repeatability(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Bias change across a turn Δω_t (rad/s, 1σ per turn and gyro axis): a gyro bias step at
    each turn, kept to the end; time law ``turn``."""
    return _axis_rows(lin, "gyro", _ones(lin))


TermFunction = Callable[[Linearization, OperatingPoint, ModelOptions], np.ndarray]

TERM_FUNCTIONS: dict[str, TermFunction] = {tid: globals()[function_name(tid)] for tid in TERM_IDS}
"""Each term id → the function of this module named after it (see :func:`~gyroreq.terms.function_name`)."""


CANCELLED = 1e-12
"""A demodulated sum below this fraction of the sum of its dwells' magnitudes is a cancellation."""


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
    term = TERM_BY_ID[term_id]
    function = TERM_FUNCTIONS[term_id]
    factors = time_factors(op.procedure, op.alignment_time, term.time, options.in_run,
                           options.in_run_weight)                                   # (P, r)
    total: np.ndarray | None = None
    scale: np.ndarray | None = None
    for p in range(op.procedure.positions):
        body = lin.demodulate(p, function(lin.at_position(p), op, options))          # (c, k, 6)
        share = body[:, :, None, :] * factors[p][None, None, :, None]                 # (c, k, r, 6)
        total = share if total is None else total + share
        scale = np.abs(share) if scale is None else scale + np.abs(share)
    assert total is not None and scale is not None
    if op.procedure.indexed:  # what cancels, cancels exactly (not to 1e-16 of rounding)
        total = np.where(np.abs(total) <= CANCELLED * scale, 0.0, total)
    if total.shape[2] == 1:
        return total[:, :, 0, :]
    c = np.einsum("ckrm,cm->ckr", total, lin.gradient)
    if term.time == "pulse" and _rule(term.nature, options)[0] == "sum":
        z = np.sign(c)
    else:
        norm = np.sqrt(np.sum(c**2, -1, keepdims=True))
        with np.errstate(invalid="ignore", divide="ignore"):
            z = np.where(norm > 0, c / norm, 0.0)
    return np.einsum("ckr,ckrm->ckm", z, total)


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
    out = np.stack([np.einsum("ckm,cm->ck", function(lin.at_position(p), op, options),
                              lin.dwell_gradient(p))
                    for p in range(len(lin.procedure.angles))], axis=-1)
    lin.spatial[term_id] = out
    return out


def coefficients(lin: Linearization, op: OperatingPoint, options: ModelOptions,
                 term_id: str) -> np.ndarray:
    """c_k = G·P_k of one term: (cases, components), rad of azimuth per SI unit.

    c_kr = Σ_p L_pr·(G·D_p)·P_k(p) (:func:`dwell_coefficients` weighted by the time law),
    then combined over the r factors as :func:`perturbation` does (signed for r = 1).
    """
    term = TERM_BY_ID[term_id]
    factors = time_factors(op.procedure, op.alignment_time, term.time, options.in_run,
                           options.in_run_weight)                                   # (P, r)
    spatial = dwell_coefficients(lin, op, options, term_id)                         # (c, k, P)
    c = np.einsum("ckp,pr->ckr", spatial, factors)
    if op.procedure.indexed:  # what cancels, cancels exactly (not to 1e-16 of rounding)
        scale = np.einsum("ckp,pr->ckr", np.abs(spatial), np.abs(factors))
        c = np.where(np.abs(c) <= CANCELLED * scale, 0.0, c)
    if c.shape[2] == 1:
        return c[:, :, 0]
    if term.time == "pulse" and _rule(term.nature, options)[0] == "sum":
        return np.sum(np.abs(c), -1)
    return np.sqrt(np.sum(c**2, -1))


def case_sensitivities(lin: Linearization, op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """Every term's sensitivity at every case: (cases, terms), TERMS order."""
    return np.stack([combined(coefficients(lin, op, options, tid), TERM_BY_ID[tid].nature, options)
                     for tid in TERM_IDS], axis=-1)


@lru_cache(maxsize=256)
def evaluation(op: OperatingPoint, options: ModelOptions) -> tuple[tuple[Case, ...], Linearization]:
    """The cases the worst case is taken over, and their linearisation (same row order).

    Memoised on the frozen operating point and options: the sensitivities and the validity
    check (:mod:`gyroreq.model.validity`) share one evaluation. Do not modify the arrays.

    For a heading grid (``atan2``, one gyro indexed to three or more directions) at the
    worst heading: the 1° grid of :func:`cases`, then for each term a 0.1° grid within ±1°
    of its maximum, then a 0.01° grid within ±0.1° of the refined maximum (the union of all,
    so each term's maximum over the union is its maximum over heading to ~1e-8). The
    linearisations do not depend on the alignment time, so they are memoised apart
    (:func:`_linearized`): a readiness search re-uses them.
    """
    algorithm = estimator(op, options)
    timeless = _timeless(op)
    base, lin = _linearized(timeless, algorithm, None)
    if not heading_grid(op, algorithm):
        return base, lin
    first = _maxima(base, case_sensitivities(lin, op, options))
    mid_cases, mid = _refined(timeless, algorithm, first, ())
    second = _maxima(mid_cases, case_sensitivities(mid, op, options))
    return _refined(timeless, algorithm, first, second)


def _maxima(case_list: Sequence[Case], sens: np.ndarray) -> tuple[float, ...]:
    """The heading of each term's maximum: the first case within 1e-9 of it (a
    heading-independent term would otherwise pick its maximum by rounding noise, and the
    refinement would change with T)."""
    headings = np.array([c.heading for c in case_list])
    top = sens >= sens.max(axis=0) * (1.0 - 1e-9)
    return tuple(float(h) for h in np.unique(headings[np.argmax(top, axis=0)]))


def _timeless(op: OperatingPoint) -> OperatingPoint:
    """``op`` with the alignment time removed (the linearisation does not depend on it)."""
    return op.with_(alignment_time=0.0)


@lru_cache(maxsize=256)
def _refined(op: OperatingPoint, algorithm: Algorithm, first: tuple[float, ...],
             second: tuple[float, ...]) -> tuple[tuple[Case, ...], Linearization]:
    """The coarse cases, the 0.1° grids around ``first`` and the 0.01° grids around
    ``second``, one linearisation (memoised, so its :func:`dwell_coefficients` are shared by
    every alignment time)."""
    parts = [_linearized(op, algorithm, None),
             _linearized(op, algorithm, first, HEADING_GRID_STEP, HEADING_MID_STEP)]
    if second:
        parts.append(_linearized(op, algorithm, second, HEADING_MID_STEP, HEADING_REFINE_STEP))
    case_list = tuple(c for part, _ in parts for c in part)
    lin = parts[0][1]
    arrays = [np.concatenate([getattr(p, name) for _, p in parts])
              for name in ("gyro_gradient", "accel_gradient", "rate", "force")]
    return case_list, replace(lin, gyro_gradient=arrays[0], accel_gradient=arrays[1],
                              rate=arrays[2], force=arrays[3], spatial={})


@lru_cache(maxsize=512)
def _linearized(op: OperatingPoint, algorithm: Algorithm, around: tuple[float, ...] | None,
                half_width: float = 0.0, step: float = 0.0,
                ) -> tuple[tuple[Case, ...], Linearization]:
    """The cases of :func:`cases` (``around`` None) or the grids of ``step`` within
    ±``half_width`` of each heading in ``around``, and their linearisation."""
    if around is None:
        case_list = list(cases(op, algorithm))
    else:
        fine = np.concatenate([b + np.arange(-half_width, half_width + 1e-12, step)
                               for b in around])
        case_list = list(cases(op, algorithm, headings=list(fine)))
    return tuple(case_list), linearize(op, case_list, algorithm)


def sensitivities(op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """s_i of the strict model, in the order of :data:`gyroreq.terms.TERMS`: the worst case."""
    _, lin = evaluation(op, options)
    return np.max(case_sensitivities(lin, op, options), axis=0)
