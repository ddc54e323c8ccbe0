"""The JSON Schemas of the documents gyroreq writes with ``--format json`` (the output contract).

:func:`output_schema` gives one draft 2020-12 schema per document ``kind``: ``report``,
``compare``, ``simulate``, ``check``, ``sweep`` and ``diff`` (``gyroreq schema KIND``).
Each schema lists every top-level key of its document (``additionalProperties: false``:
a new key is added here deliberately, or the tests that validate real outputs fail),
says which numbers can be null, and names the unit of every ``*unit`` key. Shared
pieces (operating point, procedure, provenance, term identity, requirement, intervals)
are defined once under ``$defs`` and referenced; a schema carries only the definitions
it uses. ``run`` (wall times) is optional wherever it appears: ``--reproducible`` drops it.

Nothing here reads a result object: the schemas describe what
:mod:`gyroreq.report.budget_document`, :mod:`gyroreq.report.allocation_document`,
:mod:`gyroreq.report.compare_document`, :mod:`gyroreq.report.simulation_document`,
:mod:`gyroreq.report.sweep_document`, :mod:`gyroreq.report.check_render` and
:mod:`gyroreq.analyses.diff` write.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Sequence
from typing import Any

from gyroreq.terms import TERM_IDS, TERMS

Schema = dict[str, Any]

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

OUTPUT_KINDS: tuple[str, ...] = ("report", "compare", "simulate", "check", "sweep", "diff")
"""The ``kind`` of every JSON document gyroreq writes, one schema each."""

CHECK_IDS: tuple[str, ...] = ("valid", "requirement", "balance", "candidates", "report")
"""The ids of ``gyroreq check`` (:data:`gyroreq.analyses.check.CHECK_IDS`; the report layer
does not import use cases, a test keeps the two equal)."""

SWEEP_FIELDS: tuple[str, ...] = ("site.latitude", "alignment.time", "alignment.max_tilt",
                                 "alignment.heading")
"""What ``gyroreq sweep --over`` can vary (:data:`gyroreq.inputs.schema.SWEEPABLE_FIELDS`)."""

DIFF_FIELDS: tuple[str, ...] = ("latitude_deg", "alignment_time_s", "max_tilt_deg", "heading",
                                "configuration", "model", "algorithm", "axes", "in_run",
                                "repeatability_law", "quantization", "gravity_mps2", "procedure")
"""The operating-point fields ``gyroreq diff`` compares
(:data:`gyroreq.analyses.diff.OPERATING_POINT_FIELDS` and ``procedure``)."""

VERDICTS: tuple[str, ...] = ("met", "not_met", "met (partial)", "not_met (partial)", "impossible",
                             "not_assessed")
"""``requirement.verdict`` of a report (:attr:`gyroreq.analyses.budget.BudgetResult.verdict`;
``(partial)``: the verdict does not cover every term, docs/model.md "What a verdict covers")."""

ALLOCATION_TERM_KEYS: tuple[str, ...] = (
    "tolerance", "tolerance_unit", "tolerance_unit_display", "tolerance_si", "contribution_arcmin", "ratio",
    "single_term_tolerance_si", "single_term_tolerance", "binding", "shadow_price")
"""The keys the balanced allocation adds to every report term (with a requirement only)."""

REQUIREMENT_SECTIONS: tuple[str, ...] = ("allocation", "readiness", "latitude_range", "procedures",
                                         "allocation_failure")
"""Report sections that exist only with a requirement."""


# --------------------------------------------------------------------------- building blocks

def _typed(types: str | Sequence[str], description: str | None = None) -> Schema:
    schema: Schema = {"type": types if isinstance(types, str) else list(types)}
    if description:
        schema["description"] = description
    return schema


def _number(description: str | None = None, *, null: bool = False) -> Schema:
    return _typed(["number", "null"] if null else "number", description)


NO_AZIMUTH = "gyrocompassing impossible, undefined, or beyond 180°"
"""Why an azimuth figure is null, unless a key says otherwise (none beyond 180° is printed)."""


def _arcmin(description: str, *, null: bool | str = False) -> Schema:
    """An angle in arcmin; ``null``: it may be null, for the reason given (or :data:`NO_AZIMUTH`)."""
    if null:
        description += f" (arcmin; null: {null if isinstance(null, str) else NO_AZIMUTH})"
    else:
        description += " (arcmin)"
    return _number(description, null=bool(null))


def _integer(description: str | None = None, *, null: bool = False, minimum: int | None = None
             ) -> Schema:
    schema = _typed(["integer", "null"] if null else "integer", description)
    if minimum is not None:
        schema["minimum"] = minimum
    return schema


def _string(description: str | None = None, *, null: bool = False) -> Schema:
    return _typed(["string", "null"] if null else "string", description)


def _unit(what: str, *, null: bool = False) -> Schema:
    return _string(f"a unit string: the unit of {what}", null=null)


def _unit_display(what: str, *, null: bool = False) -> Schema:
    return _string(f"the unit of {what} as a person reads it (Unicode: °/h, °/√h, m/s², µg)",
                   null=null)


def _technology() -> Schema:
    tech = _string("RLG, FOG, MEMS, HRG, DTG, quartz or other (null: not stated)", null=True)
    return _object({"gyro": tech, "accel": tech},
                   description="the sensors' technology, which the group labels follow")


def _boolean(description: str | None = None, *, null: bool = False) -> Schema:
    return _typed(["boolean", "null"] if null else "boolean", description)


def _enum(values: Iterable[Any], description: str | None = None, *, null: bool = False) -> Schema:
    schema: Schema = {"enum": [*values, *([None] if null else [])]}
    if description:
        schema["description"] = description
    return schema


def _const(value: Any, description: str | None = None) -> Schema:
    schema: Schema = {"const": value}
    if description:
        schema["description"] = description
    return schema


def _array(items: Schema, description: str | None = None, **keywords: Any) -> Schema:
    schema: Schema = {"type": "array", "items": items, **keywords}
    if description:
        schema["description"] = description
    return schema


def _strings(description: str | None = None) -> Schema:
    return _array({"type": "string"}, description)


def _ref(name: str, description: str | None = None) -> Schema:
    schema: Schema = {"$ref": f"#/$defs/{name}"}
    if description:
        schema["description"] = description
    return schema


def _or_null(schema: Schema, description: str | None = None) -> Schema:
    """``schema`` or null: a typed schema gains ``null`` among its types (so that a validator
    reports the offending key inside it), any other is one branch of an ``anyOf``."""
    if isinstance(schema.get("type"), str):
        out = {**schema, "type": [schema["type"], "null"]}
    else:
        out = {"anyOf": [schema, {"type": "null"}]}
    if description:
        out["description"] = description
    return out


def _object(properties: dict[str, Schema], *, optional: Iterable[str] = (),
            description: str | None = None, closed: bool = True) -> Schema:
    """An object of ``properties``, all required but ``optional``; no other key if ``closed``.

    An open one (a ``$defs`` base for :func:`_extend`) has no ``type``: the extension gives
    it, so that it may also allow null.
    """
    left_out = set(optional)
    schema: Schema = {"type": "object"} if closed else {}
    schema.update({"properties": properties,
                   "required": [k for k in properties if k not in left_out]})
    if closed:
        schema["additionalProperties"] = False
    if description:
        schema["description"] = description
    return schema


def _extend(base: str, properties: dict[str, Schema] | None = None, *,
            optional: Iterable[str] = (), description: str | None = None) -> Schema:
    """The ``$defs`` object ``base`` with ``properties`` added, and no other key
    (``unevaluatedProperties: false`` sees the keys the referenced definition lists)."""
    schema: Schema = {"type": "object", "$ref": f"#/$defs/{base}"}
    if properties:
        schema.update(_object(properties, optional=optional, closed=False))
    schema["unevaluatedProperties"] = False
    if description:
        schema["description"] = description
    return schema


def _map_of_terms(values: Schema, description: str) -> Schema:
    """An object keyed by term id."""
    return {"type": "object", "propertyNames": _ref("term_id"), "additionalProperties": values,
            "description": description}


# --------------------------------------------------------------------------- $defs

def _definitions() -> dict[str, Schema]:
    """Every shared definition, by name (each schema takes the ones it references)."""
    groups = list(dict.fromkeys(t.group for t in TERMS))
    return {
        "term_id": _enum(TERM_IDS, "an error term's id (gyroreq.terms)"),
        "term_identity": _object({
            "id": _ref("term_id"),
            "group": _enum(groups, "the sensor group"),
            "name": _string("the term's name in English"),
            "symbol": _string("the term's symbol (the paper's notation)"),
        }, closed=False, description="which error term a row is"),
        "heading": {"anyOf": [_const("worst", "the worst heading (the model's maximum)"),
                              _number("a heading in degrees")],
                    "description": "the heading ψ: 'worst' or degrees"},
        "configuration": _enum(["three-axis", "single-axis"], "the sensor configuration"),
        "procedure": _object({
            "name": _string("the procedure's name ('1', '2', '4', '2-symmetric', …)"),
            "positions": _integer("number of positions", minimum=1),
            "angles_deg": _array(_number("a turntable angle in degrees, in [0, 360)")),
            "turns": _integer("number of turns between positions", minimum=0),
            "index_time_s": _number("time per turn (s)"),
            "dwell_s": _number("time averaged per position (s)"),
            "table": _enum(["case", "levelled"], "the turn axis: the case z axis, or the local "
                           "vertical (alignment.table)"),
            "vertical_rate": _enum(["measured", "known", None], "the triad estimator's vertical "
                                   "rate (alignment.vertical_rate); null for one gyro"),
        }, description="the alignment procedure"),
        "floor": _array(_object({"id": _ref("term_id"),
                                 "arcmin": _arcmin("the term's ΔA at the least total")}),
                        "when no alignment time meets the requirement: the terms that make "
                        "99 % of the least total, largest first (empty otherwise)"),
        "floor_mechanism": _enum(["z_gyro_tilt", None], "what makes the floor: z_gyro_tilt, "
                                 "the z gyro's bias through the tilt (a triad turned about its "
                                 "case axis, vertical rate measured); null: its terms"),
        "floor_lifts": _array(_object({
            "field": _string("the spec field to change"),
            "value": _string("its new value (as --set takes it)"),
            "readiness_s": _number("the readiness time after the change (s)"),
        }), "single changes of the table or vertical rate that would lift the floor, quickest "
            "first"),
        "operating_point": _object({
            "latitude_deg": _number("latitude φ (deg)"),
            "alignment_time_s": _number("alignment time T, turns included (s)"),
            "max_tilt_deg": _number("tilt bound θ (deg)"),
            "heading": _ref("heading"),
            "configuration": _ref("configuration"),
            "model": _enum(["strict", "paper"], "model.form"),
            "algorithm": _enum(["atan2", "arcsin-arccos"], "the alignment estimator modelled"),
            "methodic_factor": _number("the methodic-error factor of the estimator"),
            "axes": _enum(["worst", "rss"], "how per-axis components combine (model.axes)"),
            "in_run": _enum(["ramp", "random_walk", "step"], "the in-run bias law (model.in_run)"),
            "in_run_weight": _number("the in-run bias weight applied"),
            "in_run_weight_override": _boolean("whether model.in_run_weight was given"),
            "repeatability_law": _enum(["independent", "cumulative"], "how the gyro bias "
                                       "changes at the turns (sensors.indexing.repeatability_law)"),
            "quantization": _enum(["worst", "paper", "sigma"], "the pulse-value rule "
                                  "(model.quantization)"),
            "quantization_factor": _number("the pulse-value factor applied"),
            "gravity_mps2": _number("gravity g (m/s^2)"),
            "gravity_source": _string("'given', or the normal-gravity formula used"),
            "earth_rate_radps": _number("Earth rate Ω (rad/s)"),
            "procedure": _ref("procedure"),
        }, closed=False, description="where the budget is evaluated, and the model's options"),
        "provenance": _object({
            "tool": _string("'gyroreq VERSION'"),
            "spec_sha256": _string("SHA-256 of the spec file's bytes; null for a spec given as "
                                   "a mapping", null=True),
            "overrides": _strings("the --set FIELD=VALUE what-ifs applied"),
            "reference": _string("the method's reference (citation)"),
        }, description="what produced the document, from which input"),
        "requirement": _object({
            "azimuth_arcmin": _arcmin("the required azimuth error"),
            "sigma": _number("the requirement's statistical level k (kσ)"),
        }, closed=False, description="the spec's azimuth requirement"),
        "combine": _enum(["rss", "sum"], "how the terms' errors combine into the total"),
        "probability_method": _enum(
            ["gaussian", "convolution"],
            "how probability_of_meeting is formed: gaussian (every input normal: erf(X/(σ√2))) or "
            "convolution (some input a uniform bound or a pulse count: the distribution of ΔA "
            "convolved numerically from the declared per-axis distributions; docs/model.md, "
            "Readings)", null=True),
        "interval": _array(_arcmin("an end of the 95 % interval", null="unbounded"), minItems=2,
                           maxItems=2, description="[low, high] of a 95 % confidence interval "
                           "(arcmin; null for an unbounded end)"),
        "ratio": _object({
            "value": _number("simulated / analytic"),
            "ci95": _array(_number(null=True), minItems=2, maxItems=2,
                           description="[low, high] of its 95 % interval (null for an unbounded end)"),
        }, description="a simulated figure over the analytic one, with its interval"),
        "validity_status": _enum(["valid", "first_order_invalid", "gyrocompassing_impossible",
                                  "impossible"],
                                 "whether first order holds (or gyrocompassing is impossible: "
                                 "'impossible' at the stated values, 'gyrocompassing_impossible' "
                                 "for more than 1 % of the units)"),
        "impossible_fraction": {**_number("the fraction of units (0 to 1) whose horizontal-rate "
                                          "error leaves the azimuth undetermined"),
                                "minimum": 0, "maximum": 1},
        "verdict": _enum(VERDICTS, "the requirement's verdict (not_assessed: no sensor values)"),
        "verdict_or_none": _enum(VERDICTS, "the requirement's verdict (null: no requirement)",
                                 null=True),
        "statistical_level": _string("the statistical level every figure is at: '1σ', '3σ', "
                                     "'95 % (1.96σ)', …"),
        "remarks": _strings("sentences on how values were read, converted or assumed"),
        "warnings": _strings("the input's warnings, one sentence each"),
    }


def _header(kind: str) -> dict[str, Schema]:
    """The top-level keys every spec-based document starts with."""
    return {"kind": _const(kind, "the document kind"),
            "gyroreq_version": _string("the gyroreq version that wrote the document"),
            "name": _string("the spec's name"),
            "notes": _string("the spec's notes", null=True),
            "file": _string("the spec file (null for a spec given as a mapping)", null=True),
            "technology": _technology()}


# --------------------------------------------------------------------------- report

def _report_term() -> Schema:
    return _extend("term_identity", {
        "given": _boolean("whether the spec or a datasheet gives a value (a term not given "
                          "counts as zero)"),
        "value": _number("the value as given, in unit (null: not given)", null=True),
        "unit": _unit("value, as the spec writes it (null: not given)", null=True),
        "unit_display": _unit_display("value", null=True),
        "sigma_given": {"anyOf": [_number(), _const("bound"), {"type": "null"}],
                        "description": "the statistical level the value was given at: 1, 2, 3 "
                                       "or 'bound' (null: not given)"},
        "value_si": _number("the value in si_unit at the requirement's level"),
        "si_unit": _unit("value_si, sensitivity_si's denominator and tolerance_si (SI)"),
        "sensitivity_si": _number("ΔA per unit of value_si (rad per si_unit)"),
        "azimuth_error_arcmin": _arcmin("ΔA of the judged reading (deprecated alias)", null=True),
        "exact_arcmin": _arcmin("the exact estimator's error at the figure shown", null=True),
        "first_order_valid": _boolean("exact within 10 % of first order (null: not checked)",
                                      null=True),
        "share": _number("the term's share of the total variance (null: impossible)", null=True),
        "sigma_arcmin": _arcmin("ΔA of the σ reading", null=True),
        "bound_arcmin": _arcmin("ΔA of the bound reading (worst signs)", null=True),
        "source": _object({
            "from": _enum(["spec", "datasheet", "not_given"], "where the value comes from"),
            "file": _string("the spec file, or the datasheet as named (a path or "
                            "catalogue:NAME); null: not given, or a spec given as a mapping",
                            null=True),
            "line": _integer("the value's line in that file (null: unknown)", null=True,
                             minimum=1),
        }, description="where the term's value comes from"),
        "tolerance": _number("the balanced tolerance, in tolerance_unit (null: unbounded)",
                             null=True),
        "tolerance_unit": _unit("tolerance and single_term_tolerance"),
        "tolerance_unit_display": _unit_display("tolerance"),
        "tolerance_si": _number("the balanced tolerance in si_unit (null: unbounded)", null=True),
        "contribution_arcmin": _arcmin("s_i·x_i at the tolerance", null=True),
        "ratio": _number("tolerance / value (> 1: tighter than needed; null: none)", null=True),
        "single_term_tolerance_si": _number("the tolerance if the term alone used the whole "
                                            "budget, in si_unit (null: unbounded)", null=True),
        "single_term_tolerance": _number("the same in tolerance_unit", null=True),
        "binding": _enum(["min", "max", "fixed"], "the allocation bound that binds the term",
                         null=True),
        "shadow_price": _number("gain of the objective per relative relaxation of the binding "
                                "bound (0: none binds; null: beyond the float range, weights "
                                "near 1e308)", null=True),
        "published": _or_null(_object({
            "text": _string("the published value as written"),
            "unit": _unit("the published value"),
            "unit_display": _unit_display("the published value"),
            "arcmin": _arcmin("the published ΔA"),
            "upper_bound": _boolean("a bound ('≤') rather than a value"),
            "tolerance_arcmin": _arcmin("half a unit of the last printed digit (0 for a bound)"),
            "model_in_unit": _number("the model's ΔA in the published unit"),
            "reproduced": _boolean("within the printed rounding (or at most the bound)"),
        }), "the published value to reproduce (null: none for this term)"),
    }, optional=(*ALLOCATION_TERM_KEYS, "published"),
        description="one error term of the budget (and, with a requirement, its balanced "
                    "tolerance)")


def _report_requirement() -> Schema:
    return _extend("requirement", {
        "combine": _ref("combine"),
        "met": _boolean("whether the judged total meets the requirement"),
        "statistic": _enum(["sigma", "bound"], "the reading the requirement is judged on"),
        "confidence": _number("the two-sided confidence replacing sigma (null: none)", null=True),
        "guard_band": _number("the guard band, a fraction of the requirement"),
        "verdict": _ref("verdict"),
        "probability_of_meeting": _number("P(|ΔA| ≤ requirement) for one unit, σ reading, from the "
                                          "inputs' declared distributions (null: not assessed or "
                                          "impossible)", null=True),
        "probability_method": _ref("probability_method"),
        "decision": _or_null(_object({
            "accept": _boolean(),
            "rule": _string("the accept rule in words"),
            "threshold_arcmin": _arcmin("the judged total accepted at most"),
        }), "the guard-banded accept/reject decision (null: not assessed or impossible)"),
        "margin_arcmin": _arcmin("requirement − judged total",
                                 null="impossible, not assessed or beyond 180°"),
        "headline": _string("the sentence naming the terms a partial verdict does not cover "
                            "(null: it covers every term, or the verdict is impossible or not "
                            "assessed)", null=True),
    })


def _report_schema() -> Schema:
    properties: dict[str, Schema] = {
        **_header("report"),
        "statistical_level": _ref("statistical_level"),
        "operating_point": _extend("operating_point"),
        "terms": _array(_report_term(), "one row per active term, in the order of gyroreq.terms"),
        "statistic": _enum(["sigma", "bound"], "the reading judged (sigma without a "
                           "requirement)"),
        "reading": _enum(["sigma", "bound", "paper"], "which reading the judged figures are"),
        "overrides": _strings("model.axes / model.quantization given where they differ from "
                              "the judged reading's rules"),
        "readings_shown": _array(_enum(["sigma", "bound"]), "the readings shown beside the "
                                 "judged one"),
        "total": _object({
            "rss_arcmin": _arcmin("RSS of the judged reading (deprecated alias)", null=True),
            "sum_arcmin": _arcmin("linear sum of the judged reading (deprecated alias)",
                                  null=True),
            "sigma_rss_arcmin": _arcmin("RSS of the σ reading", null=True),
            "bound_sum_arcmin": _arcmin("linear sum of the bound reading", null=True),
        }, description="the totals"),
        "validity": _or_null(_object({
            "status": _ref("validity_status"),
            "reason": _string("why first order does not hold (null: it holds)", null=True),
            "algorithm": _enum(["atan2", "arcsin-arccos"], "the estimator checked"),
            "horizontal_earth_rate_deg_h": _number("Ω cos φ (deg/h)"),
            "sum_first_order_arcmin": _arcmin("the worst-sign total, first order", null=True),
            "sum_exact_arcmin": _arcmin("the worst-sign total, exact estimator", null=True),
            "impossible_fraction": _ref("impossible_fraction"),
            "impossible_fraction_error": _number("the standard error of its integration over the "
                                                 "uniform, triangular and accelerometer components "
                                                 "(0: none, the fraction is a closed-form "
                                                 "quadrature)"),
            "impossible_fraction_limit": _number("the fraction above which the status is "
                                                 "gyrocompassing_impossible"),
            "total_judged": _enum(["population_rms", "worst_sign_sum"],
                                  "which total the status judged: the population RMS of the "
                                  "exact estimator (combine rss) or the worst-sign total "
                                  "(combine sum)"),
            "population": _object({
                "units": _integer("units drawn for the exact RMS (0: no error term)"),
                "rms_first_order_arcmin": _arcmin("first-order RMS of all terms at the case "
                                                  "where it is largest (1σ)", null=True),
                "rms_exact_arcmin": _arcmin("the exact estimator's RMS there (1σ)", null=True),
                "ratio": _number("exact / first-order RMS", null=True),
                "ratio_standard_error": _number("the ratio's sampling standard error"),
            }, description="the population of units"),
            "rule": _string("the validity rule in words"),
        }), "the first-order validity check"),
        "requirement": _or_null(_report_requirement(), "the requirement and its verdict (null: "
                                "the spec states none)"),
        "datasheets": _array(_object({
            "file": _string("the datasheet as named (a path or catalogue:NAME)"),
            "name": _string("its vendor and model"),
            "groups": _array(_enum(["gyro", "accel"]), "the sensor groups it supplies"),
            "terms": _array(_ref("term_id"), "the terms whose value it supplies"),
            "mark": _string("the mark of its values in the tables"),
        }), "the datasheets whose values replace the spec's, term by term (report --sensors, "
            "--gyro, --accel; empty: the spec's values only)"),
        "coverage": _object({
            "assessed": _enum(["complete", "partial"], "partial: the verdict does not cover "
                              "every term of the budget"),
            "not_covered": _array(_ref("term_id"), "with datasheets, the terms neither a "
                                  "datasheet nor the spec gives a value (counted as zero)"),
        }, description="which terms the verdict covers (docs/model.md, \"What a verdict "
                       "covers\")"),
        "remarks": _ref("remarks"),
        "warnings": _ref("warnings"),
        "provenance": _ref("provenance"),
        "allocation": _object({
            "method": _enum(["exact", "clarabel"], "the solver path"),
            "status": _string("the solver's status ('optimal')"),
            "objective": _enum(["balanced", "reciprocal-cost"], "the allocation objective"),
            "total_arcmin": _array(_object({
                "scenario": _string("the scenario's name"),
                "latitude_deg": _number("its latitude (deg)"),
                "alignment_time_s": _number("its alignment time (s)"),
                "total_arcmin": _arcmin("the total at the tolerances"),
                "binding": _boolean("whether this scenario binds"),
                "shadow_price": _number("the scenario's relative shadow price (null: beyond the "
                                        "float range)", null=True),
            }), "one entry per scenario"),
            "budget_shadow_price": _number("gain of the objective per relative relaxation of "
                                           "the target (null: beyond the float range)", null=True),
            "margin": _number("the reserve held back, a fraction of the target"),
            "target_arcmin": _arcmin("the target the tolerances meet"),
        }, description="the balanced allocation (with a requirement)"),
        "reference": _object({
            "source": _string("where the published values come from", null=True),
            "reproduced": _integer("rows the model reproduces", minimum=0),
            "compared": _integer("rows compared", minimum=0),
            "not_compared": _or_null(_strings(), "the spec fields in which this run's inputs "
                                     "differ from those the spec states (--set, --sensors): "
                                     "nothing is compared, no term carries a published value "
                                     "(null: compared)"),
        }, description="the spec's published values (its reference section)"),
        "latitude_range": _object({
            "low_deg": _number("the range's low end (deg)"),
            "high_deg": _number("the range's high end (deg)"),
            "budget_latitude_deg": _number("the latitude the budget is shown at (deg)"),
            "binding_latitude_deg": _number("the latitude where the allocation binds (deg)"),
            "grid_points": _integer("grid latitudes used as constraints", minimum=1),
            "worst_ratio": _number("the worst total / requirement over the range"),
            "rounds": _integer("refinement rounds", minimum=0),
            "requirement_form": _string("the requirement as a formula ('45′ · sec φ')"),
            "remarks": _strings(),
        }, description="an allocation over a latitude range (site.latitude: [low, high]) or a "
                       "sec φ requirement"),
        "readiness": _object({
            "alignment_time_s": _number("the shortest alignment time meeting the requirement "
                                        "(s; null: none does)", null=True),
            "feasible": _boolean("whether some alignment time meets the requirement"),
            "limit_arcmin": _arcmin("the least total of any alignment time"),
            "target_arcmin": _arcmin("the requirement"),
            "combine": _ref("combine"),
            "curve": _array(_object({"alignment_time_s": _number("T (s)"),
                                     "total_arcmin": _arcmin("the total at T")}),
                            "the total around the answer"),
            "floor": _ref("floor"),
            "mechanism": _ref("floor_mechanism"),
            "lifts": _ref("floor_lifts"),
        }, description="--solve-for alignment.time: the readiness time"),
        "allocation_failure": _object({
            "reason": _string("why the solver gave no allocation on any retry"),
            "exit_code": {"const": 4, "description": "the exit code of such a report"},
            "shown": _string("what the report holds instead (the direct budget)"),
        }, description="present when the allocation failed: the report is the direct budget "
                       "and the sections that need an allocation are absent"),
        "procedures": _object({
            "spec": _string("the spec's procedure name"),
            "best": _string("the procedure with the shortest readiness (null: not designed)",
                            null=True),
            "rows": _array(_object({
                "procedure": _ref("procedure"),
                "readiness_s": _number("its readiness time (s; null: none or not assessed)",
                                       null=True),
                "feasible": _boolean("whether it can meet the requirement (null: no sensor "
                                     "values)", null=True),
                "limit_arcmin": _arcmin("its least total", null="no sensor values"),
                "floor": _ref("floor"),
                "mechanism": _ref("floor_mechanism"),
                "lifts": _ref("floor_lifts"),
                "unavailable": _string("why the procedure cannot be used (null: it can)",
                                       null=True),
            })),
            "tolerances": _array(_object({
                "id": _ref("term_id"),
                "unit": _unit("values"),
                "unit_display": _unit_display("values"),
                "values": _array(_number("the balanced tolerance under the row's procedure "
                                         "(null: not assessed or unbounded)", null=True)),
                "unbounded": _array(_boolean("the term cancels under the row's procedure")),
            }), "per term, one value per row"),
        }, description="alignment procedures side by side (a multi-position spec, or --solve-for "
                       "alignment.positions)"),
    }
    optional = ("reference", *REQUIREMENT_SECTIONS)
    no_allocation_keys = {"properties": {k: False for k in ALLOCATION_TERM_KEYS}}
    schema = _object(properties, optional=optional)
    schema["allOf"] = [
        {"if": {"properties": {"requirement": {"type": "object"}}},
         "then": {"oneOf": [
             {"required": ["allocation"],
              "properties": {"allocation_failure": False,
                             "terms": {"items": {"required": list(ALLOCATION_TERM_KEYS)}}}},
             {"required": ["allocation_failure"],
              "properties": {"allocation": False, "procedures": False,
                             "terms": {"items": no_allocation_keys}}}]},
         "else": {"properties": {**{k: False for k in REQUIREMENT_SECTIONS},
                                 "terms": {"items": no_allocation_keys}}}},
        {"if": {"required": ["reference"]},
         "then": {"properties": {"terms": {"items": {"required": ["published"]}}}},
         "else": {"properties": {"terms": {"items": {"properties": {"published": False}}}}}},
    ]
    return _document("report", "gyroreq report --format json",
                     "The direct error budget of a spec (per term ΔA, totals, validity, the "
                     "requirement's verdict) and, with a requirement, the balanced tolerances "
                     "(allocation) and the sections that need one (readiness, latitude_range, "
                     "procedures). Angles in arcmin unless a key says otherwise.", schema)


# --------------------------------------------------------------------------- compare

def _candidate() -> Schema:
    term = _extend("term_identity", {
        "given": _boolean("whether the datasheets state the term"),
        "as_published": _string("the value as the datasheet prints it", null=True),
        "published_value": _number("the published number, in published_unit", null=True),
        "published_unit": _unit("published_value", null=True),
        "sigma_published": {"anyOf": [_number(), _string(), {"type": "null"}],
                            "description": "the statistical level as published: 1, 2, 3, "
                                           "'bound', 'max', 'typ', 'unstated' (null: not stated)"},
        "level": _string("the level it is read at ('1σ', 'bound', …)", null=True),
        "kind": _string("the kind of figure (the datasheet convention)", null=True),
        "factor": _number("the conversion factor of that kind", null=True),
        "value_si": _number("the value in si_unit (null: not stated)", null=True),
        "si_unit": _unit("value_si and tolerance_si (SI)"),
        "value": _number("the value in unit (null: not stated)", null=True),
        "unit": _unit("value and tolerance"),
        "unit_display": _unit_display("value and tolerance"),
        "azimuth_error_arcmin": _arcmin("ΔA at the binding scenario", null=True),
        "share": _number("the term's share of the total variance"),
        "tolerance": _number("the balanced tolerance in unit (null: unbounded)", null=True),
        "tolerance_si": _number("the balanced tolerance in si_unit (null: unbounded)", null=True),
        "unbounded": _boolean("the term cancels: any value meets the requirement"),
        "ratio": _number("value / tolerance (null: not stated, or the tolerance is unbounded)",
                         null=True),
        "exceeds": _boolean("value above the tolerance"),
    })
    source = _object({
        "groups": _array(_enum(["gyro", "accel"]), "the sensor groups this datasheet supplies",
                         minItems=1),
        "vendor": _string(), "model": _string(),
        "kind": _enum(["imu", "gyro", "accelerometer"], "what the datasheet covers"),
        "technology": _string(),
        "accel_technology": _string("the accelerometers' technology where it differs", null=True),
        "grade": _string(),
        "file": _string("the datasheet file (null: a mapping)", null=True),
        "title": _string(), "url": _string(), "revision": _string(), "date": _string(),
        "via_title": _string(null=True), "via_url": _string(null=True),
        "via_note": _string(null=True), "notes": _string(null=True),
    }, description="one datasheet of the candidate, with its provenance")
    return _object({
        "rank": _integer("1: the largest margin", minimum=1),
        "name": _string("the candidate's name"),
        "total_rss_arcmin": _arcmin("RSS total at the binding scenario", null=True),
        "total_sum_arcmin": _arcmin("linear-sum total at the binding scenario", null=True),
        "total_arcmin": _arcmin("the judged total (by the requirement's combine)", null=True),
        "met": _boolean("whether the assessed terms meet the requirement"),
        "verdict": _enum(["met", "not_met", "met (partial)", "not_met (partial)", "impossible"],
                         "the verdict; '(partial)': some terms not stated"),
        "probability_of_meeting": _number("P(|ΔA| ≤ requirement) for one unit, assessed terms, "
                                          "from their declared distributions", null=True),
        "probability_method": _ref("probability_method"),
        "unstated_fill_in_arcmin": _or_null(_map_of_terms(
            _arcmin("ΔA of a typical value"), "per unstated term"),
            "typical values for the unstated terms (null: none)"),
        "unstated_plausible": _boolean("whether the total with the fill-ins still meets the "
                                       "requirement (null: nothing unstated)", null=True),
        "headline": _string("complete, or how many terms are not stated"),
        "validity": _or_null(_object({
            "status": _ref("validity_status"),
            "reason": _string(null=True),
            "impossible_fraction": _ref("impossible_fraction"),
        }), "the first-order validity check"),
        "margin_arcmin": _arcmin("requirement − total", null=True),
        "dominant_term": _or_null(_ref("term_id"), "the largest stated term (null: none)"),
        "readiness_time_s": _number("the shortest alignment time meeting the requirement (s; "
                                    "null: none)", null=True),
        "readiness_feasible": _boolean(),
        "readiness_floor": _or_null(_object({
            "limit_arcmin": _arcmin("the least total of any alignment time"),
            "floor": _ref("floor"),
        }), "null: some alignment time meets the requirement (or the candidate is impossible)"),
        "missing_terms": _array(_ref("term_id"), "terms the datasheets do not state"),
        "exceeding": _array(_object({"id": _ref("term_id"),
                                     "factor": _number("value / tolerance (> 1)")}),
                            "terms above their balanced tolerance, worst first"),
        "assessed": _enum(["complete", "partial"]),
        "binding_scenario": _string("the scenario with the largest total"),
        "scenarios": _array(_object({
            "name": _string(),
            "total_arcmin": _arcmin("the total there", null=True),
            "met": _boolean(),
        })),
        "budget_left_arcmin": _arcmin("what the stated terms leave of the budget"),
        "sources": _array(source),
        "technology": _technology(),
        "terms": _array(term, "one row per active term"),
        "unassessed": _array(_object({
            "id": _ref("term_id"),
            "unit": _unit("the tolerances"),
            "unit_display": _unit_display("the tolerances"),
            "balanced_tolerance": _number("in unit (null: unbounded)", null=True),
            "alone_tolerance": _number("the most it could take alone, in unit (null: no budget "
                                       "left)", null=True),
            "budget_left_arcmin": _arcmin("the budget the stated terms leave"),
            "remark": _string(),
        }), "what the unstated terms would have to be"),
        "remarks": _ref("remarks"),
    }, description="one candidate (a datasheet, or a gyro and an accelerometer datasheet)")


def _compare_schema() -> Schema:
    properties: dict[str, Schema] = {
        **_header("compare"),
        "statistical_level": _ref("statistical_level"),
        "operating_point": _extend("operating_point"),
        "scenarios": _array(_object({
            "name": _string(),
            "latitude_deg": _number("(deg)"),
            "alignment_time_s": _number("(s)"),
            "max_tilt_deg": _number("(deg)"),
            "heading": _ref("heading"),
            "configuration": _ref("configuration"),
        }), "the operating points every candidate is judged at", minItems=1),
        "requirement": _extend("requirement", {"combine": _ref("combine")}),
        "tolerances": _object({
            "method": _string("how the tolerances were found"),
            "note": _string(null=True),
            "terms": _array(_object({
                "id": _ref("term_id"),
                "name": _string(),
                "symbol": _string(),
                "tolerance_si": _number("the balanced tolerance in si_unit (null: the spec does "
                                        "not use the term, or it is unbounded)", null=True),
                "si_unit": _unit("tolerance_si (SI)"),
                "tolerance": _number("the balanced tolerance in unit (null: as tolerance_si)",
                                     null=True),
                "unit": _unit("tolerance"),
                "unit_display": _unit_display("tolerance"),
                "unbounded": _boolean("the term cancels: any value meets the requirement"),
            }), "one row per term of gyroreq.terms"),
        }, description="the spec's balanced tolerances"),
        "summary": _object({
            "candidates": _integer(minimum=0),
            "met": _integer("candidates that meet the requirement on every term", minimum=0),
            "met_partial": _integer("candidates that meet it only on the terms their datasheets "
                                    "state (met (partial))", minimum=0),
            "best": _string("the first-ranked candidate (null: none)", null=True),
        }),
        "candidates": _array(_candidate(), "ranked by margin"),
        "warnings": _ref("warnings"),
        "provenance": _ref("provenance"),
        "procedures": _object({
            "names": _strings("the procedures assessed"),
            "unavailable": _array(_string("why it cannot be used (null: it can)", null=True),
                                  "one per procedure"),
            "ranking": _array(_object({
                "name": _string("the candidate"),
                "best": _string("its best procedure"),
                "rows": _array(_or_null(_object({
                    "total_arcmin": _arcmin("the total", null=True),
                    "margin_arcmin": _arcmin("the margin", null=True),
                    "met": _boolean("met on every term"),
                    "met_partial": _boolean("met only on the terms its datasheets state"),
                    "readiness_s": _number("(s; null: none)", null=True),
                    "readiness_floor": _or_null(_object({
                        "limit_arcmin": _arcmin("the least total of any alignment time"),
                        "floor": _ref("floor"),
                    }), "null: some alignment time meets the requirement"),
                }), "null: the procedure is unavailable"), "one per procedure"),
            }), "best candidate first"),
            "procedures": _array(_or_null(_ref("procedure"), "null: unavailable"),
                                 "one per procedure: its dwells, table and vertical rate"),
        }, description="--procedures: every candidate under each procedure"),
    }
    return _document("compare", "gyroreq compare --format json",
                     "Vendor datasheets judged against the spec's requirement at its operating "
                     "point and scenarios, ranked by margin, each with its per-term assessment.",
                     _object(properties, optional=("procedures",)))


# --------------------------------------------------------------------------- simulate

def _simulate_schema() -> Schema:
    term = _extend("term_identity", {
        "given": _boolean(),
        "value": _number("the value as given, in unit", null=True),
        "unit": _unit("value, as the spec writes it", null=True),
        "unit_display": _unit_display("value", null=True),
        "simulated_arcmin": _arcmin("RMS of the term simulated alone (null: not --per-term)",
                                    null=True),
        "analytic_arcmin": _arcmin("the analytic ΔA at 1σ", null="the budget is impossible"),
        "expected_sigma_arcmin": _arcmin("the σ the term alone should approach",
                                         null="not --per-term"),
        "simulated_ci95_arcmin": _or_null(_ref("interval"), "null: not simulated alone"),
        "analytic_sigma_arcmin": _arcmin("the σ reading at 1σ", null="impossible"),
        "analytic_bound_arcmin": _arcmin("the bound reading at 1σ", null="impossible"),
        "ratio_to_sigma": _or_null(_ref("ratio"), "simulated / σ reading (null: not simulated "
                                   "alone, or the analytic figure is 0)"),
        "ratio_to_bound": _or_null(_ref("ratio"), "simulated / bound reading"),
    })
    properties: dict[str, Schema] = {
        **_header("simulate"),
        "runs": _integer("simulated alignments", minimum=1),
        "seed": _integer("the random seed", minimum=0),
        "rate_hz": _number("IMU output rate (Hz)"),
        "samples_per_run": _integer("samples per run and channel", minimum=1),
        "averaging_time_s": _number("the record simulated from turn-on, turns included (s)"),
        "dwell_s": _number("time averaged per dwell (s; null: one position)", null=True),
        "run": _object({"elapsed_s": _number("wall time of the simulation (s)")},
                       description="wall times; left out with --reproducible"),
        "statistical_level": _const("1σ", "every figure is at 1σ unless a key says 3σ"),
        "operating_point": _extend("operating_point", {
            "simulated_heading_deg": _number("the heading simulated (deg)")}),
        "simulated": _object({
            "mean_arcmin": _arcmin("mean of the simulated errors"),
            "sigma_arcmin": _arcmin("standard deviation"),
            "three_sigma_arcmin": _arcmin("3 × sigma_arcmin"),
            "max_abs_arcmin": _arcmin("largest |error|"),
            "rms_arcmin": _arcmin("RMS about zero"),
            "sigma_ci95_arcmin": _or_null(_ref("interval")),
            "sigma_ci95_method": _enum(
                ["bootstrap_t", "bootstrap_t_or_chi2"],
                "how the 95 % intervals of the RMS (this one and each term's) are formed: a "
                "bootstrap-t over the runs; with fewer than 30 runs also at least as wide as the "
                "Gaussian χ² interval (docs/model.md, Simulation)"),
            "quantile": _or_null(_object({
                "probability": _number("the two-sided probability"),
                "arcmin": _arcmin("the quantile of |ΔA|"),
                "ci95_arcmin": _or_null(_ref("interval")),
            }), "the requirement's quantile of |ΔA| (null: no requirement)"),
            "ratio_to_sigma": _or_null(_ref("ratio")),
            "ratio_to_bound": _or_null(_ref("ratio")),
        }, description="the simulated distribution"),
        "analytic": _object({
            "rss_arcmin": _arcmin("the analytic RSS at 1σ", null="the budget is impossible"),
            "sum_arcmin": _arcmin("the analytic linear sum at 1σ", null="impossible"),
            "model": _enum(["strict", "paper"]),
            "expected_sigma_arcmin": _arcmin("the σ the simulation should approach",
                                            null="impossible"),
            "impossible": _boolean("the first-order budget breaks down here (docs/model.md, "
                                   "'Validity'): no analytic figure means anything"),
        }, description="the analytic budget beside it"),
        "per_term": _boolean("whether each term was also simulated alone (--per-term)"),
        "terms": _array(term, "one row per active term"),
        "histogram": _object({
            "edges_arcmin": _array(_arcmin("a bin edge")),
            "counts": _array(_integer(minimum=0)),
        }, description="counts of the simulated errors in bins symmetric about 0"),
        "requirement": _or_null(_extend("requirement", {
            "confidence": _number("the two-sided confidence (null: kσ)", null=True),
            "judged_on": _enum(["quantile", "k_sigma"]),
            "simulated_arcmin": _arcmin("the simulated error at the requirement's level"),
            "simulated_ci95_arcmin": _or_null(_ref("interval")),
            "verdict": _enum(["met", "not_met", "undecided"], "by the 95 % interval"),
            "runs_to_decide": _integer("about how many runs would decide (null: decided)",
                                       null=True),
            "met": _boolean("true only when the whole interval is within the requirement"),
            "margin_arcmin": _arcmin("requirement − simulated error"),
        }), "the verdict of the simulation (null: no requirement)"),
        "remarks": _ref("remarks"),
        "warnings": _ref("warnings"),
        "noise_study": _or_null(_noise_study(), "--noise-study (null: not run)"),
        "plot": _string("the --plot file (null: none)", null=True),
        "provenance": _ref("provenance"),
    }
    schema = _object(properties, optional=("run",))
    schema["allOf"] = [
        {"if": {"properties": {"per_term": {"const": True}}},
         "then": {"properties": {"terms": {"items": {
             "properties": {"simulated_arcmin": {"type": "number"}}}}}},
         "else": {"properties": {"terms": {"items": {"properties": {
             k: {"type": "null"} for k in ("simulated_arcmin", "simulated_ci95_arcmin",
                                           "ratio_to_sigma", "ratio_to_bound")}}}}}},
        {"if": {"properties": {"requirement": {"type": "null"}}},
         "then": {"properties": {"simulated": {"properties": {"quantile": {"type": "null"}}}}}},
    ]
    return _document("simulate", "gyroreq simulate --format json",
                     "A Monte Carlo time-domain simulation of the alignment beside the analytic "
                     "budget (angles in arcmin at 1σ).", schema)


def _noise_study() -> Schema:
    series = _object({"a_arcmin": _array(_arcmin("A(t) of the first record")),
                      "delta_a_arcmin": _array(_arcmin("δA(t), 3σ across records"))})
    return _object({
        "rate_hz": _number("(Hz)"), "duration_s": _number("(s)"),
        "output_rate_hz": _number("(Hz)"), "amplitude_arcsec": _number("(arcsec)"),
        "smoothing_samples": _integer(minimum=1), "smoothing_s": _number("(s)"),
        "white_readout_gain": _number(), "clip_count": _integer(minimum=0),
        "realisations": _integer(minimum=2), "target_arcmin": _arcmin("the target"),
        "evaluated_at_s": _number("(s)"), "pulse_arcsec": _number("(arcsec)"),
        "in_run_bias_deg_per_h": _number("(deg/h)"),
        "scenarios": _array(_object({
            "label": _string(),
            "random_walk_deg_per_sqrt_h": _number("(deg/sqrt(h))"),
            "readout_sigma_arcsec": _number("(arcsec)"),
            "output_amplitude_arcsec": _number("(arcsec)"),
            "methods": _array(_object({
                "key": _string(), "label": _string(),
                "delta_a_arcmin": _arcmin("δA at evaluated_at_s"),
                "mean_a_arcmin": _arcmin("mean A at evaluated_at_s"),
                "final_delta_a_arcmin": _arcmin("δA at the end"),
                "final_mean_a_arcmin": _arcmin("mean A at the end"),
                "readiness_s": _number("(s; null: never)", null=True),
            })),
            "smoothing_gain": _number(null=True),
            "readiness_gain": _number(null=True),
            "series": _object({"times_s": _array(_number("(s)")),
                               "methods": {"type": "object", "additionalProperties": series}}),
        })),
        "paper": {"type": "object", "additionalProperties": _number(),
                  "description": "the paper's published figures"},
    }, description="the paper's laser-gyro noise study")


# --------------------------------------------------------------------------- sweep, check, diff

def _sweep_schema() -> Schema:
    properties: dict[str, Schema] = {
        **_header("sweep"),
        "statistical_level": _ref("statistical_level"),
        "operating_point": _extend("operating_point"),
        "field": _enum(SWEEP_FIELDS, "the field swept"),
        "unit": _unit("points[].x"),
        "unit_display": _unit_display("points[].x"),
        "requirement": _or_null(_extend("requirement", {"combine": _ref("combine")}),
                                "null: the spec states none"),
        "shown_terms": _array(_ref("term_id"), "terms worth a column (≥ 1 % of the largest "
                              "peak)"),
        "left_out": _array(_object({
            "id": _ref("term_id"),
            "peak_arcmin": _arcmin("its largest ΔA over the sweep"),
            "reason": _enum(["zero", "below_one_percent"]),
        }), "terms without a column, and why"),
        "symbols": _map_of_terms(_string(), "'group symbol' per term id"),
        "points": _array(_object({
            "x": _number("the field's value, in unit"),
            "total_rss_arcmin": _arcmin("RSS total"),
            "total_sum_arcmin": _arcmin("linear-sum total"),
            "met": _boolean("the requirement's verdict (null: no requirement)", null=True),
            "terms": _map_of_terms(_arcmin("ΔA"), "ΔA per term id (every term)"),
        }), "one per grid value", minItems=2),
        "provenance": _ref("provenance"),
    }
    schema = _object(properties)
    schema["allOf"] = [{
        "if": {"properties": {"requirement": {"type": "null"}}},
        "then": {"properties": {"points": {"items": {"properties": {"met": {"type": "null"}}}}}},
        "else": {"properties": {"points": {"items": {"properties": {
            "met": {"type": "boolean"}}}}}},
    }]
    return _document("sweep", "gyroreq sweep --format json",
                     "The direct budget over a range of one operating-point field, with the "
                     "verdict per point.", schema)


def _check_schema() -> Schema:
    finding = _object({
        "file": _string("the file the finding is in"),
        "line": _integer("its line (null: none)", null=True, minimum=1),
        "message": _string(),
        "term": _or_null(_ref("term_id"), "the term concerned (null: none)"),
    })
    check = _object({
        "id": _enum(CHECK_IDS, "the check"),
        "status": _enum(["pass", "fail", "skip", "error"], "error: invalid input"),
        "reason": _string("why it was skipped (null: not skipped)", null=True),
        "findings": _array(finding),
    })
    check["allOf"] = [
        {"if": {"properties": {"status": {"const": "skip"}}},
         "then": {"properties": {"reason": {"type": "string"}}},
         "else": {"properties": {"reason": {"type": "null"}}}},
        {"if": {"properties": {"status": {"enum": ["fail", "error"]}}},
         "then": {"properties": {"findings": {"minItems": 1}}}},
        {"if": {"properties": {"status": {"const": "pass"}}},
         "then": {"properties": {"findings": {"maxItems": 0}}}},
    ]
    properties: dict[str, Schema] = {
        "kind": _const("check", "the document kind"),
        "gyroreq_version": _string("the gyroreq version that wrote the document"),
        "specs": _array(_object({"file": _string("the spec (or datasheet) file"),
                                 "checks": _array(check, minItems=1)}), "one per file checked"),
        "exit_code": _enum([0, 1, 2], "the command's exit code: 0 ok, 1 a check failed, "
                           "2 invalid input"),
        "run": _object({
            "elapsed_s": _number("wall time of all checks (s)"),
            "seconds": _array(_object({"file": _string(), "id": _enum(CHECK_IDS),
                                       "seconds": _number("(s)")}),
                              "per check, in the order of specs"),
        }, description="wall times; left out with --reproducible"),
    }
    return _document("check", "gyroreq check --format json",
                     "The CI gate's findings per file and check.",
                     _object(properties, optional=("run",)))


def _diff_schema() -> Schema:
    scalar = {"type": ["number", "string", "boolean", "null"]}
    both = {f"{key}_{side}": schema for key, schema in (
        ("value", _number("the value as given", null=True)),
        ("unit", _unit("value", null=True)),
        ("azimuth_error_arcmin", _arcmin("ΔA", null="none on that side, or as in the report")),
        ("tolerance", _number("the balanced tolerance, in tolerance_unit", null=True)),
    ) for side in ("old", "new")}
    properties: dict[str, Schema] = {
        "kind": _const("diff", "the document kind"),
        "old": _string("the OLD argument (a spec or JSON report)"),
        "new": _string("the NEW argument"),
        "old_name": _string("OLD's spec name", null=True),
        "new_name": _string("NEW's spec name", null=True),
        "operating_point": _array(_object({
            "field": _enum(DIFF_FIELDS, "the operating-point field that changed"),
            "old": {**scalar, "description": "its value in OLD"},
            "new": {**scalar, "description": "its value in NEW"},
        }), "the operating-point fields that changed"),
        "terms": _array(_object({
            "id": _string("the term's id"),
            **both,
            "tolerance_unit": _unit("tolerance_old and tolerance_new", null=True),
        }), "the terms whose value, unit, ΔA or tolerance changed"),
        "total": _object({f"{k}_{side}": _arcmin(k.replace("_arcmin", " total"),
                                                                     null="as in the report")
                          for k in ("rss_arcmin", "sum_arcmin") for side in ("old", "new")}),
        "verdict": _object({
            "old": _ref("verdict_or_none", "OLD's verdict"),
            "new": _ref("verdict_or_none", "NEW's verdict"),
            "worse": _boolean("the verdict moved down met → not assessed → not met → "
                              "impossible"),
        }),
        "statistical_level": _string("NEW's statistical level", null=True),
    }
    return _document("diff", "gyroreq diff --format json",
                     "What changed between two specs or two JSON reports: operating point, "
                     "terms, totals, verdict.", _object(properties))


# --------------------------------------------------------------------------- assembly

def _document(kind: str, title: str, description: str, body: Schema) -> Schema:
    """``body`` as a complete schema: dialect, id, title, and the ``$defs`` it references."""
    defs = _definitions()
    used = _referenced(body, defs)
    schema: Schema = {"$schema": SCHEMA_DIALECT, "$id": f"urn:gyroreq:output:{kind}",
                      "title": title, "description": description, **body}
    if used:
        schema["$defs"] = {name: defs[name] for name in defs if name in used}
    return schema


def _referenced(schema: Any, defs: dict[str, Schema]) -> set[str]:
    """The ``$defs`` names ``schema`` references, directly or through other definitions."""
    found: set[str] = set()
    stack = [schema]
    while stack:
        node = stack.pop()
        if isinstance(node, dict):
            ref = node.get("$ref")
            if isinstance(ref, str) and ref.startswith("#/$defs/"):
                name = ref.removeprefix("#/$defs/")
                if name not in found:
                    found.add(name)
                    stack.append(defs[name])
            stack.extend(node.values())
        elif isinstance(node, list):
            stack.extend(node)
    return found


_BUILDERS = {"report": _report_schema, "compare": _compare_schema, "simulate": _simulate_schema,
             "check": _check_schema, "sweep": _sweep_schema, "diff": _diff_schema}


def output_schema(kind: str) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of the ``--format json`` document of ``kind``.

    Parameters
    ----------
    kind
        One of :data:`OUTPUT_KINDS`: ``report``, ``compare``, ``simulate``, ``check``,
        ``sweep`` or ``diff``.

    Returns
    -------
    dict
        A fresh schema each call (the caller may change it), with ``$id``
        ``urn:gyroreq:output:KIND``, ``title``, ``description`` and the ``$defs`` it uses.

    Raises
    ------
    ValueError
        For an unknown ``kind``.
    """
    try:
        builder = _BUILDERS[kind]
    except KeyError:
        raise ValueError(f"unknown document kind {kind!r}; expected one of "
                         f"{', '.join(OUTPUT_KINDS)}") from None
    return copy.deepcopy(builder())
