"""ΔA as a function of alignment time and of latitude, for the report's plots.

A use case over the model: at each grid point the sensitivities are re-evaluated
(``op.with_(...)``) and multiplied by the same sensor values; against the alignment time and
the latitude all points in one batch (:func:`gyroreq.model.sensitivities_over_time`,
:func:`gyroreq.model.sensitivities_over_latitude`: the same values). No plotting here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from gyroreq.model import (
    ModelDomainError,
    ModelOptions,
    OperatingPoint,
    sensitivities,
    sensitivities_over_latitude,
    sensitivities_over_time,
)
from gyroreq.model.combination import combine_rss, contributions
from gyroreq.model.procedure import named_procedure
from gyroreq.number_format import ARCMIN
from gyroreq.terms import TERM_IDS

NOISE_TERMS = ("gyro.quantization", "gyro.random_walk", "accel.quantization", "accel.velocity_random_walk")
"""Terms that fall with the averaging time (1/T or 1/√T)."""


@dataclass(frozen=True)
class Curve:
    """ΔA (arcmin) of every term and their RSS over a grid ``x`` (in ``x_unit``)."""

    x: np.ndarray
    x_unit: str
    terms: dict[str, np.ndarray]
    total_rss: np.ndarray

    def to_document(self) -> dict[str, object]:
        return {"x": self.x.tolist(), "x_unit": self.x_unit,
                "terms": {k: v.tolist() for k, v in self.terms.items()},
                "total_rss_arcmin": self.total_rss.tolist()}


class GridPointError(ValueError):
    """The model cannot be evaluated at one grid value (``value``, SI); ``cause`` says why."""

    def __init__(self, value: float, cause: ModelDomainError) -> None:
        super().__init__(str(cause))
        self.value = value
        self.cause = cause


def errors_along(op: OperatingPoint, options: ModelOptions, values_si: np.ndarray, attribute: str,
                 grid_si: np.ndarray) -> np.ndarray:
    """ΔA_i (rad), one row per grid value of the operating-point ``attribute`` (SI), one column per term.

    Raises :class:`GridPointError` naming the first value the model cannot be evaluated at.
    """
    rows = []
    for value in grid_si:
        try:
            rows.append(contributions(sensitivities(op.with_(**{attribute: float(value)}), options),
                                      values_si))
        except ModelDomainError as err:
            raise GridPointError(float(value), err) from None
    return np.array(rows)


BATCHES: dict[str, Callable[[OperatingPoint, ModelOptions, np.ndarray], np.ndarray]] = {
    "alignment_time": sensitivities_over_time, "latitude": sensitivities_over_latitude}
"""The operating-point attributes evaluated in one batch."""


def errors_over(op: OperatingPoint, options: ModelOptions, values_si: np.ndarray, attribute: str,
                grid_si: np.ndarray) -> np.ndarray:
    """:func:`errors_along` an attribute of :data:`BATCHES`, all values in one batch (the same
    values, to ~1e-15).

    Raises :class:`GridPointError` naming the first value when the model cannot be evaluated
    (its domain depends on neither the time nor the latitude, so the first fails if any does).
    """
    grid = np.asarray(grid_si, dtype=float)
    try:
        sens = BATCHES[attribute](op, options, grid)
    except ModelDomainError as err:
        raise GridPointError(float(grid[0]), err) from None
    return contributions(sens, values_si)


def _curve(op: OperatingPoint, options: ModelOptions, values_si: np.ndarray, attribute: str,
           grid_si: np.ndarray, x: np.ndarray, x_unit: str) -> Curve:
    if attribute in BATCHES:
        errors = errors_over(op, options, values_si, attribute, grid_si) / ARCMIN
    else:
        errors = errors_along(op, options, values_si, attribute, grid_si) / ARCMIN
    return Curve(x=x, x_unit=x_unit,
                 terms={tid: errors[:, i] for i, tid in enumerate(TERM_IDS)},
                 total_rss=np.asarray(combine_rss(errors, axis=1)))


def time_curve(op: OperatingPoint, options: ModelOptions, values_si: np.ndarray,
               times_s: np.ndarray | None = None) -> Curve:
    """ΔA against the alignment time T (default: 30 s … 4·T, log-spaced, 60 points)."""
    if times_s is None:
        turning = op.procedure.turns * op.procedure.index_time  # the turns leave no dwell below
        start = max(30.0, 1.05 * turning + 1.0)
        times_s = np.geomspace(start, max(4 * op.alignment_time, 4 * start), 60)
    times = np.asarray(times_s, dtype=float)
    return _curve(op, options, values_si, "alignment_time", times, times, "s")


def latitude_curve(op: OperatingPoint, options: ModelOptions, values_si: np.ndarray,
                   latitudes_deg: np.ndarray | None = None) -> Curve:
    """ΔA against latitude, 0–80° (the paper's scope) in 2° steps by default."""
    if latitudes_deg is None:
        latitudes_deg = np.linspace(0.0, 80.0, 41)
    degrees = np.asarray(latitudes_deg, dtype=float)
    return _curve(op, options, values_si, "latitude", np.radians(degrees), degrees, "deg")


PROCEDURE_CURVES: tuple[str, ...] = ("1", "2", "4")
"""The procedures drawn against dwell time."""


def procedure_curves(op: OperatingPoint, options: ModelOptions, values_si: np.ndarray,
                     dwells_s: np.ndarray | None = None) -> dict[str, object]:
    """Total ΔA (RSS, arcmin) against the dwell time per position, for 1, 2 and 4 positions.

    Each procedure at dwell T_d runs for T = P·T_d + n_t·τ_i (the spec's time per turn);
    default dwells 10 s … 4× the spec's alignment time, log-spaced, 16 points. A procedure the
    spec's configuration cannot use is left out.
    """
    from gyroreq.model.dwells import single_axis_mode

    longest = op.alignment_time
    dwells = np.geomspace(10.0, max(4 * longest, 40.0), 16) if dwells_s is None \
        else np.asarray(dwells_s, dtype=float)
    totals: dict[str, list[float]] = {}
    times: dict[str, list[float]] = {}
    for name in PROCEDURE_CURVES:
        procedure = replace(named_procedure(name), index_time=op.procedure.index_time)
        if op.configuration == "single-axis":
            try:
                single_axis_mode(procedure)
            except ValueError:
                continue
        t = procedure.positions * dwells + procedure.turns * procedure.index_time
        variant = op.with_(procedure=procedure)
        errors = errors_over(variant, options, values_si, "alignment_time", t) / ARCMIN
        totals[name] = np.asarray(combine_rss(errors, axis=1)).tolist()
        times[name] = t.tolist()
    return {"x": dwells.tolist(), "x_unit": "s", "totals_rss_arcmin": totals,
            "alignment_time_s": times}


def curves_document(op: OperatingPoint, options: ModelOptions,
                    values_si: np.ndarray) -> dict[str, object]:
    """The ``curves`` object of the report document: ΔA(T), ΔA(φ) and, for the strict model,
    ΔA against dwell time per procedure."""
    out: dict[str, object] = {"alignment_time": {**time_curve(op, options, values_si).to_document(),
                                                 "noise_terms": list(NOISE_TERMS)},
                              "latitude": latitude_curve(op, options, values_si).to_document()}
    if options.form == "strict" and options.in_run_weight is None:
        out["procedures"] = procedure_curves(op, options, values_si)
    return out
