"""What indexing buys: a spec's readiness time and balanced tolerances under other procedures.

The spec's sensors, requirement and operating point are kept; only the procedure changes
(the turn time ``alignment.index_time`` is the spec's). Used by ``gyroreq report
--solve-for alignment.positions`` and by the report's side-by-side tolerances
(docs/model.md, "Multi-position alignment").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from gyroreq.errors import InfeasibleError, InputError
from gyroreq.inputs.allocation_spec import parse_allocation
from gyroreq.inputs.spec import Spec
from gyroreq.model import sensitivities
from gyroreq.model.dwells import single_axis_mode
from gyroreq.model.procedure import Procedure, named_procedure
from gyroreq.solve.inverse import InverseResult, Readiness, compute_allocation, solve_readiness
from gyroreq.terms import TERM_IDS

SIDE_BY_SIDE: tuple[str, ...] = ("1", "2", "4")
"""The procedures whose balanced tolerances a report shows side by side."""

DESIGN_CANDIDATES: tuple[str, ...] = ("1", "2", "2-symmetric", "4", "4-symmetric")
"""The procedures ``--solve-for alignment.positions`` chooses from."""


@dataclass(frozen=True)
class FloorLift:
    """One change of the spec's procedure or estimator after which its sensors meet the
    requirement: the field, its new value (as ``--set`` takes it) and the readiness then."""

    field: str
    value: str
    readiness: Readiness


@dataclass(frozen=True)
class ProcedureOption:
    """One procedure for the spec: its readiness, its allocation, or why it does not apply."""

    procedure: Procedure
    readiness: Readiness | None = None
    allocation: InverseResult | None = None
    table: str = "case"
    """The spec's turn axis (``alignment.table``)."""
    vertical_rate: str | None = None
    """The triad estimator's vertical rate under this procedure (None: one gyro)."""
    unavailable: str | None = None
    """Why the procedure was not assessed (e.g. the turns take the whole alignment time)."""
    mechanism: str | None = None
    """When no alignment time meets the requirement: what makes the floor (:func:`floor_mechanism`)."""
    lifts: tuple[FloorLift, ...] = ()
    """When no alignment time meets the requirement with the spec's own (turned) procedure: the
    changes of its table or vertical rate that would lift the floor (:func:`floor_lifts`; the
    other procedures are the other rows)."""

    @property
    def readiness_time(self) -> float:
        """The shortest alignment time (s), turns included; inf when none."""
        r = self.readiness
        return r.alignment_time if r is not None and r.alignment_time is not None else math.inf


def spec_with_procedure(spec: Spec, procedure: Procedure) -> Spec:
    """``spec`` with ``procedure`` (the spec's time per turn kept) in its operating point."""
    procedure = replace(procedure, index_time=spec.op.procedure.index_time)
    return replace(spec, op=spec.op.with_(procedure=procedure))


def unavailable_reason(spec: Spec, procedure: Procedure) -> str | None:
    """Why ``procedure`` cannot be applied to ``spec`` (None: it can)."""
    if procedure.indexed and spec.options.form == "paper":
        return "form: paper models one position"
    if procedure.indexed and spec.options.in_run_weight is not None:
        return "model.in_run_weight applies to one position"
    if spec.op.configuration == "single-axis":
        try:
            single_axis_mode(procedure)
        except ValueError as err:
            return str(err)
    if procedure.indexed and procedure.dwell(spec.op.alignment_time) <= 0:
        return "the turns take the whole alignment time"
    return None


def assess_procedures(spec: Spec, names: tuple[str, ...] = DESIGN_CANDIDATES, *,
                      readiness: bool = True, allocation: bool = True) -> list[ProcedureOption]:
    """Each named procedure applied to ``spec``: readiness time and/or balanced tolerances."""
    out = []
    section = parse_allocation(spec) if allocation and spec.requirement is not None else None
    for name in names:
        variant = spec_with_procedure(spec, named_procedure(name))
        procedure = variant.op.procedure
        why = unavailable_reason(spec, procedure)
        table = variant.op.table
        vertical = (variant.op.vertical_rate_source if variant.op.configuration == "three-axis"
                    else None)
        if why is not None:
            out.append(ProcedureOption(procedure, unavailable=why, table=table,
                                       vertical_rate=vertical))
            continue
        ready = solve_readiness(variant) if readiness and spec.sensors else None
        mechanism: str | None = None
        lifts: tuple[FloorLift, ...] = ()
        if ready is not None and not ready.feasible:
            mechanism = floor_mechanism(variant, ready)
            if procedure.indexed and procedure.angles == spec.op.procedure.angles:
                lifts = tuple(floor_lifts(variant, procedures=False))
        alloc = None
        if section is not None:
            turned = replace(section, scenarios=tuple(
                replace(s, op=s.op.with_(procedure=procedure)) for s in section.scenarios))
            try:
                alloc = compute_allocation(variant, turned)
            except (InfeasibleError, InputError) as err:
                out.append(ProcedureOption(procedure, ready, unavailable=str(err),
                                           mechanism=mechanism, lifts=lifts, table=table,
                                           vertical_rate=vertical))
                continue
        out.append(ProcedureOption(procedure, ready, alloc, mechanism=mechanism, lifts=lifts,
                                   table=table, vertical_rate=vertical))
    return out


def best_procedure(options: list[ProcedureOption]) -> ProcedureOption | None:
    """The assessed procedure with the shortest readiness time (ties: fewer positions)."""
    ready = [o for o in options if o.unavailable is None and math.isfinite(o.readiness_time)]
    if not ready:
        return None
    return min(ready, key=lambda o: (o.readiness_time, o.procedure.positions))


Z_GYRO_TILT = "z_gyro_tilt"
"""The floor's mechanism when a triad turns about its tilted case axis and levels all three
gyros: the z gyro's bias is not modulated by the turns and reaches the level frame through
the tilt (docs/model.md, "Multi-position alignment")."""


def floor_lifts(spec: Spec, *, procedures: bool = True) -> list[FloorLift]:
    """The single changes that lift a readiness floor, quickest first (docs/model.md,
    "Multi-position alignment"): for a turned triad on the case axis with the vertical rate
    measured, ``alignment.vertical_rate: known`` and ``alignment.table: levelled``; and
    (``procedures``) every other procedure of :data:`DESIGN_CANDIDATES` that applies. Only
    those after which some alignment time meets the requirement are returned."""
    op = spec.op
    variants: list[tuple[str, str, Spec]] = []
    if op.configuration == "three-axis" and op.procedure.indexed:
        if op.vertical_rate_source == "measured":
            variants.append(("alignment.vertical_rate", "known",
                             replace(spec, op=op.with_(vertical="known"))))
        if op.table == "case":
            variants.append(("alignment.table", "levelled",
                             replace(spec, op=op.with_(table="levelled"))))
    for name in DESIGN_CANDIDATES if procedures else ():
        procedure = named_procedure(name)
        if procedure.angles == op.procedure.angles or unavailable_reason(spec, procedure):
            continue
        variants.append(("alignment.positions", name, spec_with_procedure(spec, procedure)))
    lifts = []
    for field_name, value, variant in variants:
        ready = solve_readiness(variant)
        if ready.feasible:
            lifts.append(FloorLift(field_name, value, ready))
    return sorted(lifts, key=lambda lift: lift.readiness.alignment_time or math.inf)


def floor_mechanism(spec: Spec, readiness: Readiness) -> str | None:
    """:data:`Z_GYRO_TILT` when that is what makes the floor: a triad turned about its case
    axis with all three gyros levelled, whose largest floor term is the gyro bias, and that
    term vanishes when the vertical rate is taken as known (the x and y biases cancel in the
    turns, only the z gyro's is left). None otherwise (the floor is then named by its terms)."""
    op = spec.op
    if not (readiness.floor and op.configuration == "three-axis" and op.procedure.indexed
            and op.table == "case" and op.vertical_rate_source == "measured"):
        return None
    top = readiness.floor[0][0]
    if top != "gyro.bias_repeatability":
        return None
    known = sensitivities(op.with_(vertical="known"), spec.options)[TERM_IDS.index(top)]
    measured = sensitivities(op, spec.options)[TERM_IDS.index(top)]
    return Z_GYRO_TILT if known <= 1e-9 * measured else None
