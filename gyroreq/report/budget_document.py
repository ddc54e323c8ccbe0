"""Result objects → the JSON document (a stable contract; keys defined by the issues).

Angles a person reads are in arcmin (``*_arcmin``) or degrees (``*_deg``); SI
values carry their unit in ``si_unit``; every number is at the statistical level
given in ``statistical_level``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Protocol

from gyroreq import __version__
from gyroreq.number_format import ARCMIN
from gyroreq.report.i18n import Translator
from gyroreq.report.unit_text import display
from gyroreq.terms import TERM_BY_ID

if TYPE_CHECKING:
    from gyroreq.analyses.budget import BudgetResult, TermResult
    from gyroreq.model import ModelOptions, OperatingPoint
    from gyroreq.model.procedure import Procedure


ENGLISH = Translator("en")
"""The documents' remarks are written in English from the sentences of the tables
(:mod:`gyroreq.report.i18n`), which the human-readable reports translate back by key."""


class HasOperatingPoint(Protocol):
    """A result that carries its operating point (BudgetResult, CompareResult, …)."""

    @property
    def op(self) -> OperatingPoint: ...
    @property
    def options(self) -> ModelOptions: ...
    @property
    def gravity_source(self) -> str: ...


def sigma_label(sigma: float | str | None) -> str:
    """'1σ', '3σ', 'bound' … for a statistical level."""
    if sigma is None:
        return "1σ"
    if isinstance(sigma, str):
        return sigma
    return f"{sigma:g}σ"


def operating_point_document(result: HasOperatingPoint) -> dict[str, Any]:
    """The ``operating_point`` object of the JSON contract, from a result that carries
    the operating point, model options and gravity source (formatting only)."""
    op, opt = result.op, result.options
    return {
        "latitude_deg": math.degrees(op.latitude),
        "alignment_time_s": op.alignment_time,
        "max_tilt_deg": math.degrees(op.max_tilt),
        "heading": "worst" if op.heading is None else math.degrees(op.heading),
        "configuration": op.configuration,
        "model": opt.form,
        "algorithm": opt.estimator(op.configuration),
        "methodic_factor": opt.methodic_factor(op),
        "axes": opt.axes,
        "in_run": opt.in_run,
        "in_run_weight": opt.in_run_factor,
        "in_run_weight_override": opt.in_run_weight is not None,
        "repeatability_law": opt.repeatability_law,
        "quantization": opt.quantization,
        "quantization_factor": opt.quantization_factor,
        "gravity_mps2": op.gravity,
        "gravity_source": result.gravity_source,
        "earth_rate_radps": op.earth_rate,
        "procedure": procedure_document(op.procedure, op.alignment_time, op.table,
                                        vertical_rate(op)),
    }


def procedure_document(procedure: Procedure, total_time: float, table: str = "case",
                       vertical: str | None = None) -> dict[str, Any]:
    """``procedure`` {name, positions, angles_deg, turns, index_time_s, dwell_s, table,
    vertical_rate} at total time T (``vertical_rate``: the triad estimator's, None for one gyro)."""
    return {"name": procedure.name, "positions": procedure.positions,
            "angles_deg": [math.degrees(a) % 360.0 for a in procedure.angles],
            "turns": procedure.turns, "index_time_s": procedure.index_time,
            "dwell_s": procedure.dwell(total_time), "table": table, "vertical_rate": vertical}


def vertical_rate(op: OperatingPoint) -> str | None:
    """The triad estimator's vertical rate (``measured`` | ``known``); None for one gyro."""
    return op.vertical_rate_source if op.configuration == "three-axis" else None


HALF_TURN_ARCMIN = 180 * 60
"""No azimuth error beyond 180° is ever printed: such a first-order figure means nothing."""


def azimuth_arcmin(value_rad: float | None) -> float | None:
    """An azimuth error in arcmin for a person to read; None beyond 180° (or when undefined)."""
    if value_rad is None or not math.isfinite(value_rad):
        return None
    arcmin = value_rad / ARCMIN
    return None if abs(arcmin) > HALF_TURN_ARCMIN else arcmin


def validity_document(result: BudgetResult) -> dict[str, Any] | None:
    """``validity`` {status, reason, algorithm, horizontal_earth_rate_deg_h, sum_*_arcmin,
    impossible_fraction, impossible_fraction_limit, total_judged, population, rule}."""
    checked = result.validity
    if checked is None:
        return None
    total = checked.total
    people = checked.population
    return {
        "status": checked.status,
        "reason": result.validity_reason,
        "algorithm": checked.algorithm,
        "horizontal_earth_rate_deg_h": math.degrees(checked.horizontal_rate) * 3600,
        # the worst-sign total: the linear sum shown, and the same scaled by the exact/first-order
        # ratio of all errors applied together at the case where their sum is largest
        "sum_first_order_arcmin": azimuth_arcmin(result.sum),
        "sum_exact_arcmin": None if total.ratio is None else azimuth_arcmin(result.sum * total.ratio),
        "impossible_fraction": people.impossible_fraction,
        "impossible_fraction_error": people.fraction_error,
        "impossible_fraction_limit": checked.impossible_fraction_limit,
        "total_judged": "population_rms" if checked.combine == "rss" else "worst_sign_sum",
        "population": {
            "units": people.units,
            "rms_first_order_arcmin": azimuth_arcmin(people.rms_first_order),
            "rms_exact_arcmin": azimuth_arcmin(people.rms_exact),
            "ratio": people.ratio,
            "ratio_standard_error": people.ratio_standard_error,
        },
        "rule": "exact vs first order within 10 % per term and for the judged total (combine rss: "
                "the population RMS; combine sum: the worst-sign total, within 5°), every term's "
                "horizontal-rate error below the horizontal Earth rate, and at most 1 % of the "
                "units with an undetermined azimuth",
    }


def reading_label(result: BudgetResult) -> str:
    """Which reading the judged figures are: ``sigma``, ``bound`` or ``paper`` (the paper's
    convention: worst tilt sign, Σ|·| or the closed forms, pulse at √2, totals RSS)."""
    if result.options.form == "paper" and result.overrides:
        return "paper"
    return result.statistic


def budget_document(result: BudgetResult) -> dict[str, Any]:
    """The ``gyroreq report`` JSON object for the direct problem."""
    req = result.requirement
    level = sigma_label(req.sigma if req else 1)
    if req is not None and req.confidence is not None:
        level = f"{100 * req.confidence:.4g} % ({req.sigma:.3g}σ)"
    terms = []
    remarks: list[str] = []
    checks = result.validity.terms if result.validity is not None else {}
    impossible = result.impossible
    for t in result.terms:
        check = checks.get(t.id)
        term_impossible = check is not None and check.exact is None
        terms.append({
            "id": t.id,
            "group": t.group,
            "name": t.name,
            "symbol": t.symbol,
            "given": t.given,
            "value": t.value,
            "unit": t.unit,
            "unit_display": display(t.unit),
            "sigma_given": t.sigma_given,
            "value_si": t.value_si,
            "si_unit": TERM_BY_ID[t.id].si_unit,
            "sensitivity_si": t.sensitivity_si,
            "azimuth_error_arcmin": None if impossible or term_impossible
            else azimuth_arcmin(t.azimuth_error),
            # the exact/first-order ratio of the modelled estimator applied to the figure shown
            # (for form: paper the closed form approximates that same linearisation)
            "exact_arcmin": None if check is None or check.ratio is None
            else azimuth_arcmin(t.azimuth_error * check.ratio),
            "first_order_valid": None if check is None else check.agrees,
            "share": None if impossible else t.share,
            "sigma_arcmin": None if impossible or term_impossible else azimuth_arcmin(t.sigma_error),
            "bound_arcmin": None if impossible or term_impossible else azimuth_arcmin(t.bound_error),
            "source": value_source(t, result.file),
        })
        if not t.given:
            remarks.append(ENGLISH("s_not_given", id=t.id))
        elif t.sigma_given is not None and sigma_label(t.sigma_given) != level:
            remarks.append(ENGLISH("s_given_at", id=t.id, level=sigma_label(t.sigma_given),
                                   level2=level))
    requirement = None
    if req is not None:
        requirement = {
            "azimuth_arcmin": req.azimuth / ARCMIN,
            "combine": req.combine,
            "sigma": req.sigma,
            "met": result.met,
            "statistic": req.statistic,
            "confidence": req.confidence,
            "guard_band": req.guard_band,
            "verdict": result.verdict,
            "probability_of_meeting": result.probability_of_meeting,
            "probability_method": None if result.meeting is None else result.meeting.method,
            "decision": None if result.accepted is None else {
                "accept": result.accepted,
                "rule": f"accept when the judged total ≤ (1 − {req.guard_band:g}) × the requirement",
                "threshold_arcmin": (1.0 - req.guard_band) * req.azimuth / ARCMIN},
            "margin_arcmin": None if result.verdict in ("impossible", "not_assessed")
            or azimuth_arcmin(result.total) is None else (req.azimuth - result.total) / ARCMIN,
            "headline": partial_headline(result) if result.partial
            and result.verdict not in ("impossible", "not_assessed") else None,
        }
    return {
        "kind": "report",
        "gyroreq_version": __version__,
        "name": result.name,
        "notes": result.notes,
        "file": result.file,
        "technology": technology_document(result.technology),
        "statistical_level": level,
        "operating_point": operating_point_document(result),
        "terms": terms,
        "statistic": result.statistic,
        "reading": reading_label(result),
        "overrides": list(result.overrides),
        "readings_shown": [r for r in ("sigma", "bound") if r != result.statistic or result.overrides],
        "total": {"rss_arcmin": None if impossible else azimuth_arcmin(result.rss),
                  "sum_arcmin": None if impossible else azimuth_arcmin(result.sum),
                  "sigma_rss_arcmin": None if impossible else azimuth_arcmin(result.sigma_rss),
                  "bound_sum_arcmin": None if impossible else azimuth_arcmin(result.bound_sum)},
        "validity": validity_document(result),
        "requirement": requirement,
        "datasheets": [{"file": d.file, "name": d.name, "groups": list(d.groups),
                        "terms": [t.id for t in result.terms if t.source == d.file],
                        "mark": source_mark(k)} for k, d in enumerate(result.datasheets)],
        "coverage": {"assessed": "partial" if result.partial else "complete",
                     "not_covered": result.not_covered},
        "remarks": remarks,
        "warnings": list(result.warnings),
    }


SOURCE_MARKS = ("†", "‡", "§", "¶")
"""The marks of the tables' values that come from a datasheet, one per datasheet (a report has
at most a gyro and an accelerometer sheet); unmarked values are the spec's."""


def source_mark(k: int) -> str:
    """The mark of the ``k``-th datasheet (0-based) in the tables."""
    return SOURCE_MARKS[k] if k < len(SOURCE_MARKS) else f"[{k + 1}]"


def value_source(term: TermResult, spec_file: str | None) -> dict[str, Any]:
    """Where a term's value comes from: ``{from: spec | datasheet | not_given, file, line}``
    (the spec's file, or the datasheet as named; the value's line in that file)."""
    if not term.given:
        return {"from": "not_given", "file": None, "line": None}
    if term.source is not None:
        return {"from": "datasheet", "file": term.source, "line": term.line}
    return {"from": "spec", "file": spec_file, "line": term.line}


def partial_headline(result: BudgetResult) -> str:
    """The sentence that says a verdict covers fewer terms, and which it leaves out."""
    missing = result.not_covered
    return ENGLISH("s_partial_headline", num=len(missing), num2=len(result.terms),
                   ids=", ".join(missing))


def technology_document(technology: Mapping[str, str] | None) -> dict[str, str | None]:
    """``technology`` {gyro, accel}: the sensors' technology (RLG, FOG, MEMS, …; null where
    the spec or datasheet does not say), for the group labels of the reports."""
    tech = technology or {}
    return {"gyro": tech.get("gyro"), "accel": tech.get("accel")}


def attach_reference(document: dict[str, Any], reference: dict[str, Any] | None) -> None:
    """Add the published values to reproduce: per term ``published`` {text, arcmin,
    upper_bound, tolerance_arcmin, reproduced} (null where none), and top-level
    ``reference`` {source, reproduced, compared}."""
    if reference is None:
        return
    for term in document["terms"]:
        published = reference["terms"].get(term["id"])
        if published is not None and "unit" in published:
            published = {**published, "unit_display": display(published["unit"])}
        term["published"] = published
    document["reference"] = {k: v for k, v in reference.items() if k != "terms"}
