"""The ``report`` use case: a spec → the report document (direct budget and allocation).

Shared by ``gyroreq report`` and ``gyroreq check --report`` so that a stored report
can be compared with a fresh one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from gyroreq.analyses.budget import BudgetResult, compute_budget
from gyroreq.inputs.spec import Spec

if TYPE_CHECKING:
    from gyroreq.solve.inverse import InverseResult, Readiness
    from gyroreq.solve.latitude_range import RangeAllocation

SOLVE_FOR = ("alignment.time", "alignment.positions")
"""What ``--solve-for`` can solve for: the readiness time, and the procedure with the
shortest readiness time."""

ALLOCATION_FAILED = 4
"""Exit code of a report whose allocation failed on every solver retry (the direct budget is
still written)."""


@dataclass(frozen=True)
class Report:
    """What ``gyroreq report`` renders, and the verdict its exit code reflects."""

    document: dict[str, Any]
    budget: BudgetResult
    inverse: InverseResult | None = None
    readiness: Readiness | None = None
    allocation_failure: str | None = None
    """Why the solver gave no allocation (every retry failed): the report is the direct
    budget alone, and the CLI exits :data:`ALLOCATION_FAILED`."""

    @property
    def met(self) -> bool | None:
        return self.budget.met


def build_report(spec: Spec, *, with_curves: bool = False, with_allocation: bool = True,
                 solve_for: str | None = None) -> Report:
    """The report document of ``spec``.

    ``with_curves`` adds ΔA(T) and ΔA(φ) for plots; with a requirement (and
    ``with_allocation``) the balanced tolerances are added (an infeasible requirement
    raises :class:`~gyroreq.errors.InfeasibleError`); ``solve_for="alignment.time"`` adds
    the readiness time. When the solver fails on every retry
    (:class:`~gyroreq.solve.allocate.SolverError`) the report keeps the direct budget, its
    ``allocation_failure`` says why and the sections that need an allocation are left out.
    """
    from gyroreq.report.budget_document import budget_document
    from gyroreq.solve.allocate import SolverError

    ranged = None
    failure: str | None = None
    if spec.latitude_range is not None or (spec.requirement is not None
                                           and spec.requirement.sec_latitude):
        from gyroreq.solve.latitude_range import (
            allocate_over_range,
            binding_latitude,
            spec_at,
        )

        ranged_failure: SolverError | None = None
        if with_allocation and spec.requirement is not None:
            try:
                ranged = allocate_over_range(spec)
            except SolverError as err:
                ranged_failure = err
        if ranged is not None:
            spec = ranged.spec
        else:
            spec = spec_at(spec, binding_latitude(spec))
            failure = None if ranged_failure is None else str(ranged_failure)
    result = compute_budget(spec)
    document = budget_document(result)
    document["provenance"] = provenance(spec)
    inverse = readiness = None
    if with_allocation and spec.requirement is not None and failure is None:
        from gyroreq.report.allocation_document import allocation_document
        from gyroreq.solve.inverse import compute_allocation

        try:
            inverse = ranged.inverse if ranged is not None else compute_allocation(spec)
            document = allocation_document(document, inverse)
        except SolverError as err:
            failure = str(err)
    if ranged is not None:
        document["latitude_range"] = _latitude_range_document(spec, ranged)
        document["remarks"] = [*document.get("remarks", []),
                               *document["latitude_range"]["remarks"]]
    if solve_for is not None:
        from gyroreq.report.allocation_document import readiness_document
        from gyroreq.solve.inverse import solve_readiness
        from gyroreq.solve.procedures import floor_lifts, floor_mechanism

        if solve_for not in SOLVE_FOR:
            raise ValueError(f"cannot solve for {solve_for!r}; expected one of {SOLVE_FOR}")
        if solve_for == "alignment.time":
            readiness = solve_readiness(spec)
            lifts = [] if readiness.feasible else floor_lifts(spec)
            document["readiness"] = readiness_document(readiness, lifts,
                                                       floor_mechanism(spec, readiness))
    if failure is None and (solve_for == "alignment.positions"
                            or (spec.op.procedure.indexed and spec.requirement)):
        try:
            document["procedures"] = _procedures(spec, design=solve_for == "alignment.positions")
        except SolverError as err:
            failure = str(err)
    if failure is not None:
        document["allocation_failure"] = {
            "reason": failure, "exit_code": ALLOCATION_FAILED,
            "shown": "the direct budget only: the balanced tolerances, and what depends on "
                     "them, could not be computed"}
    from gyroreq.analyses.reference import reference_columns
    from gyroreq.report.budget_document import attach_reference

    attach_reference(document, reference_columns(spec, {t.id: t.azimuth_error for t in result.terms}))
    if with_curves:
        from gyroreq.analyses.curves import curves_document

        document["curves"] = curves_document(spec.op, spec.options, spec.values_si())
    return Report(document=document, budget=result, inverse=inverse, readiness=readiness,
                  allocation_failure=failure)


def _latitude_range_document(spec: Spec, ranged: RangeAllocation) -> dict[str, Any]:
    """``latitude_range`` {low_deg, high_deg, budget_latitude_deg, binding_latitude_deg,
    grid_points, worst_ratio, requirement_form, remarks}."""
    import math

    from gyroreq.number_format import ARCMIN

    req = spec.requirement
    assert req is not None
    low, high = spec.latitude_range or (spec.op.latitude, spec.op.latitude)
    form = (f"{req.base_azimuth / ARCMIN:.4g}′ · sec φ" if req.sec_latitude
            and req.base_azimuth is not None else f"{req.azimuth / ARCMIN:.4g}′")
    shown = math.degrees(spec.op.latitude)
    binding = math.degrees(ranged.binding_latitude)
    remarks = [
        f"Requirement {form} over latitudes {math.degrees(low):g}° to {math.degrees(high):g}°: "
        f"the tolerances hold at every latitude of the range ({len(ranged.latitudes)} grid "
        f"latitudes as constraints, checked on a 0.1° grid around the largest: worst "
        f"total/requirement {ranged.worst_ratio:.7f}); the allocation binds at φ = {binding:.4g}°.",
        f"The budget is shown at φ = {shown:.4g}°, where the spec's sensors come closest to the "
        f"requirement (requirement there {req.azimuth / ARCMIN:.4g}′)." if spec.sensors else
        f"The budget is shown at the binding latitude φ = {shown:.4g}° (requirement there "
        f"{req.azimuth / ARCMIN:.4g}′).",
    ]
    return {"low_deg": math.degrees(low), "high_deg": math.degrees(high),
            "budget_latitude_deg": shown, "binding_latitude_deg": binding,
            "grid_points": len(ranged.latitudes), "worst_ratio": ranged.worst_ratio,
            "rounds": ranged.rounds, "requirement_form": form, "remarks": remarks}


def provenance(spec: Spec) -> dict[str, Any]:
    """``provenance`` {tool, spec_sha256 (of the spec file's bytes; null for a mapping),
    overrides (the --set what-ifs applied), reference}."""
    from gyroreq import CITATION, __version__
    from gyroreq.inputs.yamlio import source_digest

    return {"tool": f"gyroreq {__version__}", "spec_sha256": source_digest(spec.file),
            "overrides": list(spec.overrides), "reference": CITATION}


def _procedures(spec: Spec, *, design: bool) -> dict[str, Any]:
    """The ``procedures`` section: the readiness (``design``: of every candidate, and the
    best) and balanced tolerances of other procedures for the same spec."""
    from gyroreq.errors import InputError
    from gyroreq.report.allocation_document import procedures_document
    from gyroreq.solve.procedures import (
        DESIGN_CANDIDATES,
        SIDE_BY_SIDE,
        assess_procedures,
        best_procedure,
    )

    if design and (spec.requirement is None or not spec.sensors):
        raise InputError("--solve-for alignment.positions needs a requirement and sensor values "
                         "(the procedure with the shortest readiness time for them)",
                         file=spec.file, field="requirement" if spec.requirement is None
                         else "sensors")
    names = DESIGN_CANDIDATES if design else SIDE_BY_SIDE
    options = assess_procedures(spec, names, readiness=bool(spec.sensors),
                                allocation=spec.requirement is not None)
    best = best_procedure(options) if design else None
    return procedures_document(options, spec.op.alignment_time, spec.op.procedure.name, best)


def needs_curves(fmt: str, template: object = None, *, figures: bool = False) -> bool:
    """Plots (HTML, a LaTeX bundle with its ``figures``, or a user's template that may draw
    them) need the curves."""
    return fmt == "html" or template is not None or (figures and fmt == "tex")
