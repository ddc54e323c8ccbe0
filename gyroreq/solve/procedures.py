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
from gyroreq.model.dwells import single_axis_mode
from gyroreq.model.procedure import Procedure, named_procedure
from gyroreq.solve.inverse import InverseResult, Readiness, compute_allocation, solve_readiness

SIDE_BY_SIDE: tuple[str, ...] = ("1", "2", "4")
"""The procedures whose balanced tolerances a report shows side by side."""

DESIGN_CANDIDATES: tuple[str, ...] = ("1", "2", "2-symmetric", "4", "4-symmetric")
"""The procedures ``--solve-for alignment.positions`` chooses from."""


@dataclass(frozen=True)
class ProcedureOption:
    """One procedure for the spec: its readiness, its allocation, or why it does not apply."""

    procedure: Procedure
    readiness: Readiness | None = None
    allocation: InverseResult | None = None
    unavailable: str | None = None
    """Why the procedure was not assessed (e.g. the turns take the whole alignment time)."""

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
        if why is not None:
            out.append(ProcedureOption(procedure, unavailable=why))
            continue
        ready = solve_readiness(variant) if readiness and spec.sensors else None
        alloc = None
        if section is not None:
            turned = replace(section, scenarios=tuple(
                replace(s, op=s.op.with_(procedure=procedure)) for s in section.scenarios))
            try:
                alloc = compute_allocation(variant, turned)
            except (InfeasibleError, InputError) as err:
                out.append(ProcedureOption(procedure, ready, unavailable=str(err)))
                continue
        out.append(ProcedureOption(procedure, ready, alloc))
    return out


def best_procedure(options: list[ProcedureOption]) -> ProcedureOption | None:
    """The assessed procedure with the shortest readiness time (ties: fewer positions)."""
    ready = [o for o in options if o.unavailable is None and math.isfinite(o.readiness_time)]
    if not ready:
        return None
    return min(ready, key=lambda o: (o.readiness_time, o.procedure.positions))
