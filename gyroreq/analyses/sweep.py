"""``gyroreq sweep``: the direct budget over a range of one operating-point field.

A use case over the model (like :mod:`gyroreq.analyses.curves`): at each grid point the
sensitivities are re-evaluated with one field changed and multiplied by the spec's
sensor values; each point gets the verdict of the spec's requirement. Runs of consecutive
points are independent units of work (:func:`sweep_points`), handed to an executor
(:mod:`gyroreq.analyses.executor`: here, or a Dask cluster) with the same result. Over the
alignment time or the latitude a run of up to :data:`BATCH` points is one batched evaluation
(:func:`gyroreq.analyses.curves.errors_over`); over the other fields each point is its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gyroreq.analyses.curves import BATCHES, GridPointError, errors_along, errors_over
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


BATCH = 64
"""Grid points of a batched field (:data:`~gyroreq.analyses.curves.BATCHES`) in one unit of work."""


@dataclass(frozen=True)
class SweepPoints:
    """One unit of a sweep's work: the model at ``op`` with ``attribute`` = each of ``values`` (SI)."""

    op: OperatingPoint
    options: ModelOptions
    values_si: np.ndarray
    attribute: str
    values: tuple[float, ...]


def sweep_points(points: SweepPoints) -> np.ndarray | tuple[float, str]:
    """ΔA_i (rad): one row per grid value, one column per term; or the first value the model
    cannot be evaluated at and why.

    A batched field is evaluated in one batch, the others point by point (the same values,
    to ~1e-15); when a batch fails, its points are taken one by one to find the first that
    does. The reason is returned, not raised, so that the caller reports the first failing
    value in grid order whatever ran the points.
    """
    grid = np.array(points.values, dtype=float)
    try:
        if points.attribute in BATCHES:
            try:
                return errors_over(points.op, points.options, points.values_si, points.attribute,
                                   grid)
            except GridPointError:
                pass  # which point: one by one
        return errors_along(points.op, points.options, points.values_si, points.attribute, grid)
    except GridPointError as err:
        return err.value, str(err.cause)


def run_sweep(spec: Spec, field: str, start_si: float, stop_si: float, steps: int,
              log: bool = False, *, executor: Executor | None = None) -> Sweep:
    """The direct budget of ``spec`` at each value of ``field`` (SI) on the grid.

    ``executor`` evaluates the points (:func:`sweep_point`; default: in order, here).
    """
    from gyroreq.inputs.units import from_si

    attribute, dimension, unit = SWEEPABLE[field]
    values = grid(start_si, stop_si, steps, log)
    for value in values:
        _check_domain(field, float(value), spec.op)
    values_si = spec.values_si()
    size = BATCH if attribute in BATCHES else 1
    work = [SweepPoints(spec.op, spec.options, values_si, attribute,
                        tuple(float(v) for v in values[start:start + size]))
            for start in range(0, len(values), size)]
    rows = []
    for result in (executor or LocalExecutor()).map(sweep_points, work):
        if isinstance(result, tuple):
            shown = from_si(result[0], dimension, unit)
            raise InputError(f"at {shown:g} {unit}: {result[1]}", file=spec.file,
                             field="--from/--to")
        rows.append(result)
    shown_grid = np.array([from_si(float(v), dimension, unit) for v in values])
    return Sweep(spec, field, unit, shown_grid, np.concatenate(rows))


def _check_domain(field: str, value: float, op: OperatingPoint) -> None:
    if field == "site.latitude" and abs(value) >= math.pi / 2:
        raise InputError("|latitude| must stay below 90 deg (gyrocompassing is impossible at a pole)",
                         field="--from/--to")
    if field == "alignment.time" and value <= 0:
        raise InputError("the alignment time must stay positive", field="--from/--to")
    turning = op.procedure.turns * op.procedure.index_time
    if field == "alignment.time" and op.procedure.indexed and value <= turning:
        raise InputError(f"the alignment time must stay above the {op.procedure.turns} turn(s) of "
                         f"{op.procedure.index_time:g} s ({turning:g} s), which leave no dwell "
                         f"before it, got {value:g} s", field="--from/--to")
    if field == "alignment.max_tilt" and not 0 <= value < math.pi / 2:
        raise InputError("the tilt bound must stay from 0 deg up to (not including) 90 deg",
                         field="--from/--to")
