"""``gyroreq sweep``: the direct budget over a range of one operating-point field.

A use case over the model (like :mod:`gyroreq.analyses.curves`): at each grid point the
sensitivities are re-evaluated with one field changed and multiplied by the spec's
sensor values; each point gets the verdict of the spec's requirement. The points are
independent units of work (:func:`sweep_point`), handed to an executor
(:mod:`gyroreq.analyses.executor`: here, or a Dask cluster) with the same result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gyroreq.analyses.curves import GridPointError, errors_along
from gyroreq.analyses.executor import Executor, LocalExecutor
from gyroreq.errors import InputError
from gyroreq.inputs.schema import QUANTITY_FIELDS, SWEEPABLE_FIELDS
from gyroreq.inputs.spec import Spec
from gyroreq.model import ModelOptions, OperatingPoint
from gyroreq.model.combination import combine_rss, combine_sum
from gyroreq.terms import TERM_IDS

SWEEPABLE: dict[str, tuple[str, str, str]] = {
    field: (attribute, QUANTITY_FIELDS[field], unit) for field, (attribute, unit) in SWEEPABLE_FIELDS.items()
}
"""Spec field → (OperatingPoint attribute, dimension, display unit)."""


MAX_STEPS = 10_000
"""A sweep is a table people read: more points than this is a mistake, not a study."""


@dataclass(frozen=True)
class Sweep:
    """ΔA (rad) per grid point (rows) and term (columns), the grid in ``unit``."""

    spec: Spec
    field: str
    unit: str
    grid: np.ndarray
    errors: np.ndarray

    @property
    def total_rss(self) -> np.ndarray:
        return np.asarray(combine_rss(self.errors, axis=1))

    @property
    def total_sum(self) -> np.ndarray:
        return np.asarray(combine_sum(self.errors, axis=1))

    @property
    def met(self) -> np.ndarray | None:
        """The requirement's verdict at each point (None without a requirement)."""
        req = self.spec.requirement
        if req is None:
            return None
        totals = self.total_sum if req.combine == "sum" else self.total_rss
        return totals <= req.azimuth * (1 + 1e-12)

    @property
    def shown_terms(self) -> list[str]:
        """The terms worth a column: at least 1 % of the largest term's peak."""
        peak = self.errors.max(axis=0)
        if not peak.max():
            return []
        return [tid for j, tid in enumerate(TERM_IDS) if peak[j] >= 0.01 * peak.max()]


def grid(start: float, stop: float, steps: int, log: bool) -> np.ndarray:
    """``steps`` points from ``start`` to ``stop``, evenly or log-spaced (both ends included)."""
    if not 2 <= steps <= MAX_STEPS:
        raise InputError(f"expected from 2 to {MAX_STEPS} steps, got {steps}", field="--steps")
    if log:
        if start <= 0 or stop <= 0:
            raise InputError("a log-spaced sweep needs positive --from and --to", field="--log")
        return np.geomspace(start, stop, steps)
    return np.linspace(start, stop, steps)


@dataclass(frozen=True)
class SweepPoint:
    """One unit of a sweep's work: the model at ``op`` with ``attribute`` = ``value`` (SI)."""

    op: OperatingPoint
    options: ModelOptions
    values_si: np.ndarray
    attribute: str
    value: float


def sweep_point(point: SweepPoint) -> np.ndarray | str:
    """ΔA_i (rad) of every term at one grid value, or why the model cannot be evaluated there.

    The reason is returned, not raised, so that the caller reports the first failing value in
    grid order whatever ran the points.
    """
    try:
        return errors_along(point.op, point.options, point.values_si, point.attribute,
                            np.array([point.value]))[0]
    except GridPointError as err:
        return str(err.cause)


def run_sweep(spec: Spec, field: str, start_si: float, stop_si: float, steps: int,
              log: bool = False, *, executor: Executor | None = None) -> Sweep:
    """The direct budget of ``spec`` at each value of ``field`` (SI) on the grid.

    ``executor`` evaluates the points (:func:`sweep_point`; default: in order, here).
    """
    from gyroreq.inputs.units import from_si

    attribute, dimension, unit = SWEEPABLE[field]
    values = grid(start_si, stop_si, steps, log)
    for value in values:
        _check_domain(field, float(value))
    values_si = spec.values_si()
    points = [SweepPoint(spec.op, spec.options, values_si, attribute, float(v)) for v in values]
    rows = []
    for point, row in zip(points, (executor or LocalExecutor()).map(sweep_point, points), strict=True):
        if isinstance(row, str):
            shown = from_si(point.value, dimension, unit)
            raise InputError(f"at {shown:g} {unit}: {row}", file=spec.file, field="--from/--to")
        rows.append(row)
    shown_grid = np.array([from_si(float(v), dimension, unit) for v in values])
    return Sweep(spec, field, unit, shown_grid, np.array(rows))


def _check_domain(field: str, value: float) -> None:
    if field == "site.latitude" and abs(value) >= math.pi / 2:
        raise InputError("|latitude| must stay below 90 deg (gyrocompassing is impossible at a pole)",
                         field="--from/--to")
    if field == "alignment.time" and value <= 0:
        raise InputError("the alignment time must stay positive", field="--from/--to")
    if field == "alignment.max_tilt" and not 0 <= value < math.pi / 2:
        raise InputError("the tilt bound must stay from 0 deg up to (not including) 90 deg",
                         field="--from/--to")
