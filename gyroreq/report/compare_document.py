"""Comparison result → the ``gyroreq compare`` JSON document (a stable contract).

Top level: ``kind`` = ``"compare"`` (the report layer renders ``compare.{fmt}.j2``),
the spec's name, operating point, scenarios, requirement and balanced tolerances,
and ``candidates``: ranked by margin, each with ``name``, ``total_rss_arcmin``,
``met``, ``margin_arcmin``, ``dominant_term``, ``readiness_time_s``,
``missing_terms`` (ids not stated by the datasheets, hence not assessed) and
``exceeding`` (``[{id, factor}]``, value/tolerance > 1, worst first), plus the detail
the templates show: sources, per-term values as published and as converted, the
budget the unassessed terms would have to fit into, and remarks on every conversion
and assumption. Nothing here computes physics; it formats what
:mod:`gyroreq.analyses.compare` computed.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from gyroreq import __version__
from gyroreq.inputs.conventions import DEFAULT_KIND
from gyroreq.inputs.units import in_unit
from gyroreq.number_format import ARCMIN, format_number
from gyroreq.report.budget_document import (
    azimuth_arcmin,
    operating_point_document,
    procedure_document,
    sigma_label,
    technology_document,
    vertical_rate,
)
from gyroreq.report.unit_text import display
from gyroreq.terms import GROUP_NOUNS, TERM_BY_ID, TERMS

if TYPE_CHECKING:
    from gyroreq.analyses.compare import CandidateResult, CompareResult, TermAssessment
    from gyroreq.analyses.compare_procedures import ProcedureComparison
    from gyroreq.inputs.datasheet import Datasheet, DatasheetValue

TOLERANCE_UNITS: dict[str, str] = {
    "gyro.random_walk": "deg/sqrt(h)",
    "accel.bias_repeatability": "ug",
    "accel.in_run_bias": "ug",
}
"""Units for tolerances of terms a datasheet does not state (else the term's display unit)."""


def compare_document(result: CompareResult) -> dict[str, Any]:
    """The ``gyroreq compare`` JSON object."""
    spec = result.spec
    req = spec.requirement
    assert req is not None
    level = sigma_label(req.sigma)
    tol = result.tolerances.values_si
    return {
        "kind": "compare",
        "gyroreq_version": __version__,
        "name": spec.name,
        "notes": spec.notes,
        "file": spec.file,
        "technology": technology_document(spec.technology),
        "statistical_level": level,
        "operating_point": operating_point_document(result),
        "scenarios": [_scenario(result, k) for k in range(len(result.scenarios))],
        "requirement": {"azimuth_arcmin": req.azimuth / ARCMIN, "combine": req.combine,
                        "sigma": req.sigma},
        "tolerances": {
            "method": result.tolerances.method,
            "note": result.tolerances.note,
            "terms": [] if tol is None else [
                {"id": t.id, "name": t.name, "symbol": t.symbol,
                 "tolerance_si": _finite(float(tol[i])), "si_unit": t.si_unit,
                 "tolerance": _in(t.id, float(tol[i]), _unit(t.id)), "unit": _unit(t.id),
                 "unit_display": display(_unit(t.id)),
                 "unbounded": math.isinf(float(tol[i]))}
                for i, t in enumerate(TERMS)],
        },
        "summary": {
            "candidates": len(result.candidates),
            "met": sum(c.fully_met for c in result.candidates),
            "met_partial": sum(c.met and not c.fully_met for c in result.candidates),
            "best": result.candidates[0].name if result.candidates else None,
        },
        "candidates": [_candidate(c, rank, result) for rank, c in
                       enumerate(result.candidates, start=1)],
        "warnings": list(spec.warnings),
    }


# --------------------------------------------------------------------------- pieces

def _scenario(result: CompareResult, k: int) -> dict[str, Any]:
    scn = result.scenarios[k]
    op = scn.op
    return {"name": scn.name, "latitude_deg": math.degrees(op.latitude),
            "alignment_time_s": op.alignment_time, "max_tilt_deg": math.degrees(op.max_tilt),
            "heading": "worst" if op.heading is None else math.degrees(op.heading),
            "configuration": op.configuration}


def _candidate(c: CandidateResult, rank: int, result: CompareResult) -> dict[str, Any]:
    sigma = result.spec.sigma
    return {
        "rank": rank,
        "name": c.name,
        "total_rss_arcmin": None if c.impossible else azimuth_arcmin(c.rss[c.binding]),
        "total_sum_arcmin": None if c.impossible else azimuth_arcmin(c.sum[c.binding]),
        "total_arcmin": None if c.impossible else azimuth_arcmin(c.total),
        "met": c.met,
        "verdict": c.verdict,
        "probability_of_meeting": c.probability_of_meeting,
        "probability_method": c.probability_method,
        "unstated_fill_in_arcmin": None if c.fill_in is None else
        {tid: v / ARCMIN for tid, v in c.fill_in.items()},
        "unstated_plausible": c.plausible,
        "headline": f"partial: {len(c.missing_terms)} of {len(c.terms)} terms not stated"
        if c.missing_terms else "complete: every term stated",
        "validity": None if c.validity is None else {
            "status": c.validity.status, "reason": c.validity_reason,
            "impossible_fraction": c.validity.impossible_fraction},
        "margin_arcmin": None if c.impossible or azimuth_arcmin(c.total) is None else c.margin / ARCMIN,
        "dominant_term": c.dominant_term,
        "readiness_time_s": c.readiness_time,
        "readiness_feasible": c.readiness_time is not None,
        "readiness_floor": _floor(c),
        "missing_terms": c.missing_terms,
        "exceeding": [{"id": tid, "factor": factor} for tid, factor in c.exceeding],
        "assessed": "complete" if not c.missing_terms else "partial",
        "binding_scenario": result.scenarios[c.binding].name,
        "scenarios": [{"name": s.name, "total_arcmin": None if c.impossible else azimuth_arcmin(c.totals[k]),
                       "met": c.met_in(k)}
                      for k, s in enumerate(result.scenarios)],
        "budget_left_arcmin": c.budget_left / ARCMIN,
        "sources": _sources(c),
        "technology": _technology(c),
        "terms": [_term(t, c, sigma) for t in c.terms],
        "unassessed": [_unassessed(t, c) for t in c.terms if not t.given],
        "remarks": _remarks(c, sigma),
    }


def _technology(c: CandidateResult) -> dict[str, str | None]:
    """{gyro, accel}: the technology of the candidate's gyros and accelerometers, from its own
    datasheets (null where a sheet does not say or there is none)."""
    from gyroreq.inputs.datasheet import datasheet_technology

    tech: dict[str, str] = {}
    for group in ("gyro", "accel"):
        sheet = c.candidate.sheet_for(group)
        if sheet is not None and group in (found := datasheet_technology(sheet)):
            tech[group] = found[group]
    return technology_document(tech)


def _sources(c: CandidateResult) -> list[dict[str, Any]]:
    """The candidate's datasheets, each with the sensor groups it supplies."""
    out: list[dict[str, Any]] = []
    for group in ("gyro", "accel"):
        sheet = c.candidate.sheet_for(group)
        if sheet is None:
            continue
        if out and out[-1]["file"] == sheet.file and out[-1]["model"] == sheet.model:
            out[-1]["groups"].append(group)
        else:
            out.append({"groups": [group], **_source(sheet)})
    return out


def _source(sheet: Datasheet) -> dict[str, Any]:
    """One datasheet's provenance; ``accel_technology`` only where it differs from
    ``technology`` (else None), so an IMU of one technology reads "MEMS", not "MEMS/MEMS"."""
    src = sheet.source
    accel = sheet.accel_technology if sheet.accel_technology != sheet.technology else None
    return {"vendor": sheet.vendor, "model": sheet.model, "kind": sheet.kind,
            "technology": sheet.technology, "accel_technology": accel,
            "grade": sheet.grade, "file": sheet.file, "title": src.title, "url": src.url,
            "revision": src.revision, "date": src.date, "via_title": src.via_title,
            "via_url": src.via_url, "via_note": src.via_note, "notes": sheet.notes}


def _term(t: TermAssessment, c: CandidateResult, sigma: float) -> dict[str, Any]:
    term = TERM_BY_ID[t.id]
    v = t.source
    unit = v.unit if v is not None else _unit(t.id)
    out: dict[str, Any] = {
        "id": t.id, "group": term.group, "name": term.name, "symbol": term.symbol,
        "given": t.given,
        "as_published": v.as_published if v else None,
        "published_value": v.value if v else None,
        "published_unit": v.unit if v else None,
        "sigma_published": v.sigma if v else None,
        "level": sigma_label(v.level) if v else None,
        "kind": v.kind if v else None,
        "factor": v.factor if v else None,
        "value_si": t.value_si if t.given else None,
        "si_unit": term.si_unit,
        "value": _in(t.id, t.value_si, unit) if t.given else None,
        "unit": unit,
        "unit_display": display(unit),
        "azimuth_error_arcmin": None if c.impossible else azimuth_arcmin(t.azimuth_errors[c.binding]),
        "share": t.share,
        "tolerance": _in(t.id, t.tolerance_si, unit),
        "tolerance_si": _finite(t.tolerance_si),
        "unbounded": t.tolerance_si is not None and math.isinf(t.tolerance_si),
        "ratio": _finite(t.ratio),
        "exceeds": bool(t.ratio is not None and t.ratio > 1),
    }
    return out


def _unassessed(t: TermAssessment, c: CandidateResult) -> dict[str, Any]:
    """What a term the datasheets do not state would have to be."""
    unit = _unit(t.id)
    alone = c.alone_tolerance(t.id)
    out = {"id": t.id, "unit": unit, "unit_display": display(unit),
           "balanced_tolerance": _in(t.id, t.tolerance_si, unit),
           "alone_tolerance": _in(t.id, alone, unit) if c.budget_left > 0 else None,
           "budget_left_arcmin": c.budget_left / ARCMIN}
    return {**out, "remark": _missing_remark(t, c, out)}


def _remarks(c: CandidateResult, sigma: float) -> list[str]:
    """How each value was read and converted, and what could not be assessed."""
    out: list[str] = [w for sheet in (c.candidate.gyro, c.candidate.accel) if sheet is not None
                      for w in sheet.warnings]
    level = sigma_label(sigma)
    declared: dict[tuple[str, str], list[str]] = {}
    for t in c.terms:
        v = t.source
        if v is None:
            continue
        out += _conversion_remarks(v, level, sigma)
        if v.declared_level:
            declared.setdefault((str(v.sigma), sigma_label(v.level)), []).append(v.term_id)
    for (published, read), ids in declared.items():
        out.append(f"{', '.join(ids)}: published as '{published}', read as {read} (the "
                   f"datasheet's sigma_map).")
    for group in ("gyro", "accel"):  # the groups a datasheet supplies
        word = GROUP_NOUNS[group]
        if c.candidate.sheet_for(group) is None:
            out.append(f"No {word} terms: the candidate's datasheet has no {word}s; combine it "
                       f"with another datasheet (--gyro GYRO.yaml --accel ACCEL.yaml).")
    if c.missing_terms:
        left = c.budget_left / ARCMIN
        out.append(f"{len(c.missing_terms)} term(s) not assessed; the verdict holds for the "
                   f"assessed terms only, which leave {format_number(left)}′ of the budget for them "
                   f"together." if left > 0 else
                   f"{len(c.missing_terms)} term(s) not assessed; the assessed terms already "
                   f"use the whole budget.")
    return out


def _conversion_remarks(v: DatasheetValue, level: str, sigma: float) -> list[str]:
    out = []
    conv = v.convention
    if conv is not None and (v.factor != 1.0 or (v.kind != DEFAULT_KIND.get(v.term_id, v.kind)
                                                 and not v.assumption)):
        factor = f" × {v.factor:.4g}" if v.factor != 1.0 else ""
        out.append(f"{v.term_id}: given as {v.kind}{factor} ({conv.meaning}).")
    if sigma_label(v.level) != level:
        # a published 0 converts to 0 whatever the factor (and 0/0 is no factor to print)
        factor = f" (× {v.at_level(sigma) / v.term_si:.4g})" if v.term_si != 0 else ""
        out.append(f"{v.term_id}: converted from {sigma_label(v.level)} to {level}{factor}.")
    if v.band_hz is not None:
        out.append(f"{v.term_id}: a density measured in {v.band_hz[0]:g}–{v.band_hz[1]:g} Hz, "
                   f"taken as white noise; it is not the Allan random-walk coefficient.")
    stated = [f"statistic {v.statistic}" if v.statistic else "",
              f"evidence {v.evidence}" if v.evidence else "",
              f"condition {v.condition}" if v.condition else ""]
    if any(stated):
        out.append(f"{v.term_id}: as stated: {', '.join(x for x in stated if x)}.")
    if v.fit is not None:
        out.append(f"{v.term_id}: {v.fit.describe(v.unit)}.")
    if v.assumption:
        out.append(f"{v.term_id}: assumption: {v.assumption.strip().rstrip('.')}.")
    return out


def _missing_remark(t: TermAssessment, c: CandidateResult, u: dict[str, Any]) -> str:
    unit = u["unit"]
    group = TERM_BY_ID[t.id].group
    if c.candidate.sheet_for(group) is None:
        text = f"{t.id}: no {GROUP_NOUNS.get(group, group)} datasheet."
    else:
        text = f"{t.id} not stated: not assessed."
    if t.id.endswith("bias_repeatability") and \
            c.candidate.value(t.id.replace("bias_repeatability", "in_run_bias")) is not None:
        text += " The in-run bias stability the datasheet gives is not run-to-run repeatability."
    if u["balanced_tolerance"] is not None:
        text += f" Balanced tolerance {format_number(u['balanced_tolerance'])} {unit}"
        if u["alone_tolerance"] is not None:
            text += f"; alone it could take at most {format_number(u['alone_tolerance'])} {unit}"
        text += "."
    return text


def _unit(term_id: str) -> str:
    return TOLERANCE_UNITS.get(term_id, TERM_BY_ID[term_id].display_unit)


def _finite(value: float | None) -> float | None:
    """``value`` when it is a finite number, else None (JSON has no NaN or ∞: an unused term's
    NaN means "not assessed", an ∞ tolerance "cancels", which ``unbounded`` says)."""
    return value if value is not None and math.isfinite(value) else None


def _in(term_id: str, value_si: float | None, unit: str) -> float | None:
    return None if value_si is None or not math.isfinite(value_si) else in_unit(value_si, term_id, unit)


def _floor(c: CandidateResult) -> dict[str, Any] | None:
    """``readiness_floor``: when no alignment time meets the requirement, the least total and
    the terms that make it (:class:`~gyroreq.analyses.compare.Floor`)."""
    if c.readiness_floor is None:
        return None
    return {"limit_arcmin": c.readiness_floor.limit / ARCMIN,
            "floor": [{"id": tid, "arcmin": v / ARCMIN} for tid, v in c.readiness_floor.terms]}


def procedure_comparison_document(comparison: ProcedureComparison) -> dict[str, Any]:
    """The ``procedures`` section of a compare document under ``--procedures``.

    {``names``, ``unavailable`` (per procedure, the reason or null), ``ranking`` [{``name``,
    ``best`` (procedure name), ``rows`` (per procedure {``total_arcmin``, ``margin_arcmin``,
    ``met``, ``readiness_s``} or null)}]}, best candidate first (by its best procedure).
    """
    ranking = []
    for name, best in comparison.ranking:
        rows: list[dict[str, Any] | None] = []
        for k in range(len(comparison.procedures)):
            c = comparison.result_of(name, k)
            rows.append(None if c is None else {
                "total_arcmin": azimuth_arcmin(c.total) if not c.impossible else None,
                "margin_arcmin": c.margin / ARCMIN if not c.impossible else None,
                "met": c.fully_met, "met_partial": c.met and not c.fully_met,
                "readiness_s": c.readiness_time, "readiness_floor": _floor(c)})
        ranking.append({"name": name, "best": comparison.procedures[best].name, "rows": rows})
    return {"names": [p.name for p in comparison.procedures],
            "unavailable": list(comparison.reasons), "ranking": ranking,
            "procedures": [None if r is None else
                           procedure_document(r.op.procedure, r.op.alignment_time, r.op.table,
                                              vertical_rate(r.op))
                           for r in comparison.results]}
