"""Model ``paper``: the closed forms of Davydov & Dudko (2017) (docs/model.md, "The paper's forms").

ΔA_i = s_i·x_i with x_i in SI and s_i in rad of azimuth per SI unit. Notation:
W = Ω cos φ, t = |tan φ| (the forms bound a magnitude, so the hemisphere does not
matter), ψ' the reduced heading, c = 1/cos ψ' (the paper's eq. (1): its largest
excess √2 − 1 ≈ 41 % is the "methodic error up to 40 %"), θ the tilt bound, T the
averaging time, w the in-run weight, k_q the quantisation factor.
These are the forms that reproduce the paper's Table 1 at φ ≈ 57°, T ≈ 360 s,
θ = 5°, ψ = 0, g = 9.81, w = ½, k_q = √2. They model the paper's arcsin/arccos
estimator with the paper's error set (out-of-plane gyro skews, in-plane
accelerometer skews); the three optional terms follow the same mechanisms.

Reference: Davydov, Dudko (2017), DOI 10.20535/0203-3771342017130250 (docs/model.md).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from gyroreq.model.operating_point import (
    ModelOptions,
    OperatingPoint,
    check_single_axis_heading,
    effective_heading,
)
from gyroreq.terms import TERM_IDS, function_name


@dataclass(frozen=True)
class PaperGeometry:
    """The quantities every closed form uses, computed once per operating point."""

    w_h: float       # W = Ω cos φ
    tan_lat: float   # t = |tan φ|: the vertical rate V leaks with either sign
    psi: float       # ψ'
    c: float         # 1/cos ψ'
    tilt: float      # θ
    gravity: float
    time: float | np.ndarray
    """T (s), or an array of alignment times (:func:`sensitivities_over_time`)."""
    three_axis: bool


def methodic_factor(psi: float) -> float:
    """c = 1/cos ψ', the paper's eq. (1): ΔA ≤ √(Δω_x²+Δω_y²)/(Ω cos φ cos ψ).

    Assumes |ψ'| ≤ π/4 for three-axis (arcsin/arccos switch), so c ≤ √2.
    """
    return 1.0 / math.cos(psi)


def geometry(op: OperatingPoint) -> PaperGeometry:
    """Evaluate W, t, ψ', c at the operating point (heading ``None`` → ψ' = 45°)."""
    if op.configuration == "single-axis" and op.heading is not None:
        check_single_axis_heading(op.heading)
    psi = effective_heading(op)
    return PaperGeometry(op.horizontal_earth_rate, abs(math.tan(op.latitude)), psi,
                         methodic_factor(psi), op.max_tilt, op.gravity, op.alignment_time,
                         op.configuration == "three-axis")


def gyro_bias_repeatability(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = c/W: the bias of the minor-axis gyro read against W (textbook Δω/(Ω cos φ) at ψ=0)."""
    return geo.c / geo.w_h


def gyro_in_run_bias(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = w·c/W: the T-average of the in-run change is w·δω (w = ½ for a ramp, the paper's)."""
    return options.in_run_factor * geo.c / geo.w_h


def gyro_scale_factor(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = tan ψ' + t·c·k_θ, k_θ = 2 sin θ cos θ (three-axis) or tan θ (single-axis).

    SF times the small true horizontal projection, plus SF times the vertical rate
    leaking through the tilt.
    """
    k_tilt = 2 * math.sin(geo.tilt) * math.cos(geo.tilt) if geo.three_axis else math.tan(geo.tilt)
    return math.tan(geo.psi) + geo.tan_lat * geo.c * k_tilt


def gyro_misalignment(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = t·c: the minor-axis gyro tilted by α out of the level plane reads α·V."""
    return geo.tan_lat * geo.c


def gyro_quantization(geo: PaperGeometry, options: ModelOptions) -> float | np.ndarray:
    """s = k_q·c/(W·T): a pulse value μ gives a mean-rate error k_q·μ/T."""
    return options.quantization_factor * geo.c / (geo.w_h * geo.time)


def gyro_random_walk(geo: PaperGeometry, options: ModelOptions) -> float | np.ndarray:
    """s = c/(W·√T): σ of the T-average of white rate noise of density R is R/√T."""
    return geo.c / (geo.w_h * np.sqrt(geo.time))


def gyro_g_sensitivity(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = c·g·cos θ/W: the minor-axis gyro's bias k·g·cos θ from the vertical force it feels
    (k per m/s² of force), the paper's one-axis reading of the g-dependent bias."""
    return geo.c * geo.gravity * math.cos(geo.tilt) / geo.w_h


def gyro_rate_random_walk(geo: PaperGeometry, options: ModelOptions) -> float | np.ndarray:
    """s = c·√(T/3)/W: a bias random walk K·W(t) averaged over T has σ K·√(T/3)."""
    return geo.c * np.sqrt(geo.time / 3.0) / geo.w_h


def accel_bias_repeatability(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = t·c/(g cos θ): tilt error Δτ/(g cos θ) leaks V (textbook (Δτ/g)·tan φ at ψ=0)."""
    return geo.tan_lat * geo.c / (geo.gravity * math.cos(geo.tilt))


def accel_in_run_bias(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = w·t·c/(g cos θ): as the gyro in-run bias, mean of a linear drift."""
    return options.in_run_factor * accel_bias_repeatability(geo, options)


def accel_scale_factor(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = t·c·tan θ: f_h = g sin θ (1+Δq) gives a tilt error Δq·tan θ."""
    return geo.tan_lat * geo.c * math.tan(geo.tilt)


def accel_misalignment(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = t·c·tan θ: an in-plane skew reads α·g sin θ of the other axis."""
    return geo.tan_lat * geo.c * math.tan(geo.tilt)


def accel_quantization(geo: PaperGeometry, options: ModelOptions) -> float | np.ndarray:
    """s = k_q·t·c/(g·T·cos θ): mean-force error k_q·q/T → tilt error."""
    return (options.quantization_factor * geo.tan_lat * geo.c
            / (geo.gravity * geo.time * math.cos(geo.tilt)))


def accel_velocity_random_walk(geo: PaperGeometry, options: ModelOptions) -> float | np.ndarray:
    """s = t·c/(g cos θ·√T): white force noise averaged over T is a tilt error of σ VRW/(√T·g cos θ)."""
    return geo.tan_lat * geo.c / (geo.gravity * math.cos(geo.tilt) * np.sqrt(geo.time))


def indexing_angle_error(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = 0: the paper's procedure has one position and no turn (``form: paper`` is refused
    for a multi-position procedure)."""
    return 0.0


def indexing_repeatability(geo: PaperGeometry, options: ModelOptions) -> float:
    """s = 0: one position, no turn (as :func:`indexing_angle_error`)."""
    return 0.0


PaperFunction = Callable[[PaperGeometry, ModelOptions], float | np.ndarray]

TERM_FUNCTIONS: dict[str, PaperFunction] = {tid: globals()[function_name(tid)] for tid in TERM_IDS}
"""Each term id → the function of this module named after it (see :func:`~gyroreq.terms.function_name`)."""


def sensitivities(op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """s_i of the paper model in the order of :data:`gyroreq.terms.TERMS`."""
    geo = geometry(op)
    return np.array([TERM_FUNCTIONS[tid](geo, options) for tid in TERM_IDS])


def sensitivities_over_time(op: OperatingPoint, options: ModelOptions,
                            times: np.ndarray) -> np.ndarray:
    """s_i at each alignment time of ``times``: (len(times), terms), TERMS order.

    The closed forms with T an array: row t is :func:`sensitivities` at
    ``op.with_(alignment_time=times[t])``, the same number (the same IEEE operations, element
    by element; a term without T is repeated).
    """
    times = np.asarray(times, dtype=float).reshape(-1)
    geo = replace(geometry(op), time=times)
    columns = [np.broadcast_to(np.asarray(TERM_FUNCTIONS[tid](geo, options), dtype=float),
                               times.shape) for tid in TERM_IDS]
    return np.stack(columns, axis=-1) if columns else np.empty((len(times), 0))
