"""The inverse problem's part of the report document (JSON contract).

Each term gains ``tolerance`` (in ``tolerance_unit``, the unit the spec uses for that
term), ``tolerance_unit``, ``tolerance_si``, ``contribution_arcmin`` (s_i·x_i at the
spec's operating point), ``ratio`` (tolerance/spec value at the requirement's level;
> 1: the spec is tighter than needed), ``single_term_tolerance_si`` (target/s_i: the
term alone uses the whole budget; also ``single_term_tolerance`` in
``tolerance_unit``), ``binding`` ("min", "max", "fixed" or null) and ``shadow_price``
(relative gain of the objective per relative relaxation of the active bound, 0 when
none is; see :mod:`gyroreq.solve.allocate`). The top level gains ``allocation`` {``method``,
``status``, ``objective``, ``total_arcmin`` (one entry per scenario, the binding one
marked), ``budget_shadow_price``} and, with ``--solve-for alignment.time``,
``readiness`` {``alignment_time_s``, ``feasible``, …}; for a multi-position spec or with
``--solve-for alignment.positions``, ``procedures`` (:func:`procedures_document`).
Infinite values are null.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from gyroreq.number_format import ARCMIN
from gyroreq.report.budget_document import procedure_document
from gyroreq.report.unit_text import display

if TYPE_CHECKING:
    from gyroreq.solve.inverse import InverseResult, Readiness
    from gyroreq.solve.procedures import FloorLift, ProcedureOption


def _finite(value: float | None, scale: float = 1.0) -> float | None:
    return None if value is None or not math.isfinite(value) else value / scale


def allocation_document(document: dict[str, Any], inverse: InverseResult) -> dict[str, Any]:
    """``document`` (a budget document) with the allocation's keys added (a new dict)."""
    doc = {**document, "terms": [dict(t) for t in document["terms"]]}
    by_id = {t.id: t for t in inverse.terms}
    for row in doc["terms"]:
        t = by_id[row["id"]]
        row.update({
            "tolerance": t.tolerance,
            "tolerance_unit": t.unit,
            "tolerance_unit_display": display(t.unit),
            "tolerance_si": _finite(t.tolerance_si),
            "contribution_arcmin": _finite(t.contribution, ARCMIN),
            "ratio": _finite(t.ratio),
            "single_term_tolerance_si": _finite(t.single_term_tolerance_si),
            "single_term_tolerance": t.single_term_tolerance,
            "binding": t.binding,
            "shadow_price": _finite(t.shadow_price),  # weights near 1e308: beyond floats
        })
    alloc = inverse.allocation
    totals = []
    for k, scn in enumerate(inverse.scenarios):
        totals.append({
            "scenario": scn.name,
            "latitude_deg": math.degrees(scn.op.latitude),
            "alignment_time_s": scn.op.alignment_time,
            "total_arcmin": float(alloc.totals[k]) / ARCMIN,
            "binding": bool(alloc.binding_scenarios[k]),
            "shadow_price": _finite(float(alloc.scenario_shadow_price[k])),
        })
    doc["allocation"] = {
        "method": alloc.method,
        "status": alloc.status,
        "objective": alloc.objective,
        "total_arcmin": totals,
        "budget_shadow_price": _finite(alloc.budget_shadow_price),
        "margin": inverse.section.margin,
        "target_arcmin": alloc.target / ARCMIN,
    }
    doc["remarks"] = [*document.get("remarks", []), *inverse.remarks]
    return doc


def readiness_document(readiness: Readiness, lifts: Sequence[FloorLift] = (),
                       mechanism: str | None = None) -> dict[str, Any]:
    """The ``readiness`` object: the shortest alignment time meeting the requirement; when
    none does, what makes the floor (``floor``: terms and ΔA, ``mechanism``) and the single
    changes that would lift it (``lifts``)."""
    return {
        "alignment_time_s": readiness.alignment_time,
        "feasible": readiness.feasible,
        "limit_arcmin": readiness.limit / ARCMIN,
        "target_arcmin": readiness.target / ARCMIN,
        "combine": readiness.combine,
        "curve": [{"alignment_time_s": t, "total_arcmin": total / ARCMIN}
                  for t, total in readiness.curve],
        "floor": floor_document(readiness),
        "mechanism": mechanism,
        "lifts": lifts_document(lifts),
    }


def lifts_document(lifts: Sequence[FloorLift]) -> list[dict[str, Any]]:
    """[{``field``, ``value``, ``readiness_s``}]: changes that would lift a readiness floor."""
    return [{"field": lift.field, "value": lift.value, "readiness_s": lift.readiness.alignment_time}
            for lift in lifts]


def floor_document(readiness: Readiness | None) -> list[dict[str, Any]]:
    """The terms that make a readiness floor: [{``id``, ``arcmin``}] (empty when feasible)."""
    if readiness is None:
        return []
    return [{"id": tid, "arcmin": value / ARCMIN} for tid, value in readiness.floor]


def procedures_document(options: list[ProcedureOption], total_time: float, spec_name: str,
                        best: ProcedureOption | None = None) -> dict[str, Any]:
    """``procedures``: per procedure its readiness and balanced tolerances (side by side).

    {``spec`` (the spec's procedure name), ``best`` (the shortest readiness, or null),
    ``rows`` [{``procedure``, ``readiness_s``, ``feasible``, ``limit_arcmin``,
    ``unavailable``}], ``tolerances`` [{``id``, ``unit``, ``values`` (one per row, in the
    unit; null: not assessed), ``unbounded`` (one per row: the term cancels)}]}.
    """
    rows = []
    for o in options:
        r = o.readiness
        rows.append({
            "procedure": procedure_document(o.procedure, total_time, o.table, o.vertical_rate),
            "readiness_s": r.alignment_time if r is not None else None,
            "feasible": r.feasible if r is not None else None,
            "limit_arcmin": r.limit / ARCMIN if r is not None else None,
            "floor": floor_document(r),
            "mechanism": o.mechanism,
            "lifts": lifts_document(o.lifts),
            "unavailable": o.unavailable,
        })
    ids: list[str] = []
    units: dict[str, str] = {}
    for o in options:
        for t in (o.allocation.terms if o.allocation is not None else []):
            if t.id not in units:
                ids.append(t.id)
                units[t.id] = t.unit
    tolerances = []
    for tid in ids:
        values, unbounded = [], []
        for o in options:
            by_id = {t.id: t for t in o.allocation.terms} if o.allocation is not None else {}
            term = by_id.get(tid)
            finite = term is not None and math.isfinite(term.tolerance_si)
            values.append(term.tolerance if finite and term is not None else None)
            unbounded.append(term is not None and not finite)
        tolerances.append({"id": tid, "unit": units[tid], "unit_display": display(units[tid]),
                           "values": values, "unbounded": unbounded})
    return {"spec": spec_name, "best": best.procedure.name if best is not None else None,
            "rows": rows, "tolerances": tolerances}
