"""The JSON Schema (draft 2020-12) of the spec format, generated from :data:`TERMS`.

The schema checks structure (keys, types, enums); units, dimensions and physical
ranges are checked by :mod:`gyroreq.inputs.spec`, which gives the better messages. Every
quantity field is listed in :data:`QUANTITY_FIELDS` with its pint dimension, so the
spec loader and the schema share one definition.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from gyroreq.inputs.conventions import CONVENTIONS, LEVELS, NUMERIC_LEVELS, kind_required
from gyroreq.inputs.units import describe_dimension
from gyroreq.model.operating_point import ALGORITHMS, IN_RUN_WEIGHTS, REPEATABILITY_LAWS
from gyroreq.model.procedure import NAMED_PROCEDURES
from gyroreq.terms import TERMS, Term

FORMAT_VERSION = 1
"""The only spec format version this release reads (the ``gyroreq:`` key)."""

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

FORM_CHOICES = ("strict", "paper")
AXES_CHOICES = ("worst", "rss")
QUANTIZATION_CHOICES = ("worst", "paper", "sigma")
CONFIGURATION_CHOICES = ("three-axis", "single-axis")
TABLE_CHOICES = ("case", "levelled")
VERTICAL_RATE_CHOICES = ("measured", "known")
COMBINE_CHOICES = ("rss", "sum")
VALUE_SIGMA_CHOICES = (1, 2, 3, "bound")
REQUIREMENT_SIGMA_CHOICES = (1, 2, 3)
CHECK_IDS = ("requirement", "balance", "candidates", "report")
"""The checks of ``gyroreq check`` that a spec may switch off (``valid`` cannot be)."""

QUANTITY_FIELDS: dict[str, str] = {
    "site.latitude": "[angle]",
    "site.gravity": "[length] / [time] ** 2",
    "alignment.time": "[time]",
    "alignment.max_tilt": "[angle]",
    "alignment.heading": "[angle]",
    "alignment.index_time": "[time]",
    "requirement.azimuth": "[angle]",
    **{f"sensors.{term.id}": term.dimension for term in TERMS},
}
"""Dotted field path → pint dimensionality string of every quantity in a spec."""

SWEEPABLE_FIELDS: dict[str, tuple[str, str]] = {
    "site.latitude": ("latitude", "deg"),
    "alignment.time": ("alignment_time", "s"),
    "alignment.max_tilt": ("max_tilt", "deg"),
    "alignment.heading": ("heading", "deg"),
}
"""Fields ``gyroreq sweep`` can vary → (OperatingPoint attribute, display unit)."""


def spec_schema() -> dict[str, Any]:
    """The JSON Schema of a gyroreq spec (format version 1), a fresh dict each call."""
    return {
        "$schema": SCHEMA_DIALECT,
        "title": "gyroreq spec",
        "description": ("Requirement-synthesis spec for strapdown INS gyrocompassing: site, "
                        "alignment, model options, the azimuth requirement and the sensors' "
                        "error terms. Quantities are strings with units ('0.01 deg/h') or "
                        "mappings {value, unit, sigma}."),
        "type": "object",
        "properties": {
            "gyroreq": {"description": "spec format version", "type": "integer",
                        "const": FORMAT_VERSION},
            "name": {"type": "string", "minLength": 1},
            "notes": {"type": "string"},
            "site": _site(),
            "alignment": _alignment(),
            "model": _model(),
            "requirement": _requirement(),
            "sensors": _sensors(),
            "candidates": _candidates(),
            "allocation": _allocation(),
            "check": _check(),
            "reference": _reference(),
            "technology": _technology(),
        },
        "required": ["gyroreq", "name", "site", "alignment"],
        "additionalProperties": False,
        "$defs": _defs(),
    }


def _candidates() -> dict[str, Any]:
    path = {"type": "string", "minLength": 1,
            "description": "a datasheet file or glob, relative to this spec's folder"}
    item = {"anyOf": [
        path,
        _object({"name": {"type": "string", "minLength": 1}, "datasheet": path},
                required=["datasheet"]),
        _object({"name": {"type": "string", "minLength": 1}, "gyro": path, "accel": path},
                required=["gyro", "accel"]),
    ], "description": ("a datasheet path or glob, {datasheet: PATH}, or {gyro: PATH, "
                       "accel: PATH} (optionally with a name)")}
    return {"type": "array", "items": item, "minItems": 1,
            "description": "datasheets for `gyroreq compare SPEC`"}


def _technology() -> dict[str, Any]:
    return _object({"gyro": {"enum": list(TECHNOLOGIES)}, "accel": {"enum": list(TECHNOLOGIES)}},
                   description="the sensors' technology (the datasheet's names), e.g. {gyro: RLG}; "
                               "the reports label the sensor groups by it")


def _reference() -> dict[str, Any]:
    printed = {"anyOf": [
        {"$ref": "#/$defs/quantity"},
        _object({"value": {"type": "number"}, "unit": {"type": "string", "minLength": 1},
                 "bound": {"enum": ["upper"]}}, required=["value", "unit", "bound"]),
    ], "description": "a printed ΔA ('4.2 arcmin', judged within its rounding) or an upper bound"}
    return _object({
        "source": {"type": "string", "minLength": 1},
        "azimuth_error": _object({term.id: printed for term in TERMS}),
    }, description="published values the report compares the model with, row by row")


def _check() -> dict[str, Any]:
    reason = {"type": "string", "minLength": 1, "description": "why the check is switched off"}
    report = {"anyOf": [
        {"type": "string", "minLength": 1},
        _object({"path": {"type": "string", "minLength": 1},
                 "lang": {"enum": ["en", "ru", "uk"]}}, required=["path"]),
    ], "description": "a stored report (relative to this spec) that must equal a fresh render"}
    return _object({
        "max_overspec": {"type": "number", "exclusiveMinimum": 1, "default": 10,
                         "description": "largest allowed factor tolerance/value (balance check)"},
        "candidates_must_meet": {"type": "boolean", "default": False},
        "skip": {"type": "object", "propertyNames": {"enum": list(CHECK_IDS)},
                 "additionalProperties": reason,
                 "description": "checks switched off, each with its reason"},
        "report": report,
    }, description="settings of `gyroreq check`")


def _object(properties: dict[str, Any], required: list[str] | None = None,
            description: str | None = None) -> dict[str, Any]:
    schema: dict[str, Any] = {"type": "object", "properties": properties,
                              "additionalProperties": False}
    if required:
        schema["required"] = required
    if description:
        schema["description"] = description
    return schema


def _quantity(field: str, default: str | None = None) -> dict[str, Any]:
    schema: dict[str, Any] = {"$ref": "#/$defs/quantity",
                              "description": describe_dimension(QUANTITY_FIELDS[field])}
    if default is not None:
        schema["default"] = default
    return schema


def _site() -> dict[str, Any]:
    return _object({
        "latitude": {"anyOf": [_quantity("site.latitude"), {
            "type": "array", "minItems": 2, "maxItems": 2, "items": {"$ref": "#/$defs/quantity"},
            "description": "a latitude range [low, high], e.g. ['0 deg', '70 deg']: the "
                           "allocation holds at every latitude of it"}]},
        "gravity": {**_quantity("site.gravity"),
                    "description": ("an acceleration such as '9.81 m/s^2'; default: WGS-84 "
                                    "normal gravity (Somigliana) at the latitude")},
    }, required=["latitude"])


def _alignment() -> dict[str, Any]:
    return _object({
        "time": _quantity("alignment.time"),
        "max_tilt": _quantity("alignment.max_tilt", default="5 deg"),
        "heading": {"anyOf": [{"const": "worst"}, {"$ref": "#/$defs/quantity"}],
                    "description": "an angle such as '0 deg', or 'worst'",
                    "default": "worst"},
        "configuration": {"enum": list(CONFIGURATION_CHOICES), "default": "three-axis"},
        "algorithm": {"enum": list(ALGORITHMS),
                      "description": "the estimator: atan2 (default for three-axis strict) or the "
                                     "paper's arcsin-arccos (single-axis and form: paper)"},
        "positions": {"anyOf": [
            {"type": "integer", "description": "1, 2 (0, 180 deg) or 4 (0, 90, 180, 270 deg)"},
            {"type": "string", "description": "a named procedure: " + ", ".join(NAMED_PROCEDURES)},
            {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/quantity"},
             "description": "the dwell angles in order, e.g. ['0 deg', '180 deg', '180 deg', "
                            "'0 deg'] (also cancels a linear drift)"},
        ], "default": 1, "description": "the multi-position procedure: dwells at angles about "
                                        "the case z axis, total time alignment.time"},
        "index_time": {**_quantity("alignment.index_time", default="0 s"),
                       "description": "time per turn (not averaged), e.g. '10 s'"},
        "index_axis": {"enum": ["z"], "default": "z",
                       "description": "the axis turned about: the case z axis, near the vertical"},
        "table": {"enum": list(TABLE_CHOICES), "default": "case",
                  "description": "what the procedure turns about: case (the case z axis, tilted "
                                 "with the unit) or levelled (the local vertical: a levelled "
                                 "table with the unit standing tilted on it)"},
        "vertical_rate": {"enum": list(VERTICAL_RATE_CHOICES),
                          "description": "three-axis: measured (all three gyros levelled) or known "
                                         "(the vertical Earth rate taken as Omega sin(latitude), "
                                         "the x and y gyros only); default known with more than "
                                         "one position, measured with one; one gyro: known"},
    }, required=["time"])


def _model() -> dict[str, Any]:
    return _object({
        "form": {"enum": list(FORM_CHOICES), "default": "strict"},
        "axes": {"enum": list(AXES_CHOICES), "default": "worst"},
        "in_run_weight": {"type": "number", "minimum": 0, "maximum": 1,
                          "description": "overrides the weight w of the in_run law"},
        "in_run": {"enum": list(IN_RUN_WEIGHTS), "default": "ramp",
                   "description": "law of the in-run bias change: ramp (w = 1/2), random_walk "
                                  "(w = 1/sqrt(3)) or step (w = 1)"},
        "quantization": {"enum": list(QUANTIZATION_CHOICES), "default": "worst"},
    })


def _requirement() -> dict[str, Any]:
    return _object({
        "azimuth": _quantity("requirement.azimuth"),
        "combine": {"enum": list(COMBINE_CHOICES), "default": "rss"},
        "sigma": {"enum": list(REQUIREMENT_SIGMA_CHOICES), "default": 1},
        "statistic": {"enum": ["sigma", "bound"], "default": "sigma",
                      "description": "the reading the requirement is judged on"},
        "confidence": {"type": ["string", "number"],
                       "description": "two-sided confidence of the sigma reading, e.g. '95 %' "
                                      "(instead of sigma)"},
        "guard_band": {"type": ["string", "number"],
                       "description": "fraction of the requirement held back in the accept/reject "
                                      "rule, e.g. '10 %'"},
    }, required=["azimuth"])


ALLOCATION_OBJECTIVES = ("balanced", "reciprocal-cost")


def _allocation() -> dict[str, Any]:
    """The ``allocation`` section: structure only; ids, dimensions and ranges are
    checked by :mod:`gyroreq.inputs.allocation_spec`."""
    ids = {"type": "array", "items": {"type": "string", "minLength": 1},
           "description": "term ids (gyro.random_walk) or globs (gyro.*)"}
    value = {"$ref": "#/$defs/ratio_value",
             "description": "a value of the term's dimension, e.g. '1e-4 m/s' or "
                            "{value: 1e-4, unit: m/s, sigma: 1}"}
    site, alignment = _site(), _alignment()
    site.pop("required", None)
    alignment.pop("required", None)
    return _object({
        "free": {**ids, "description": ("the terms to optimise (default: the paper's 11 and "
                                         "the optional terms the spec gives); ids or globs")},
        "fixed": {"type": ["array", "object"], "items": ids["items"],
                  "additionalProperties": value,
                  "description": "terms held at a value ({id: value}) or, as a list of ids, "
                                 "at the sensors' value; they use budget, they are not "
                                 "optimised"},
        "weights": {"type": "object",
                    "additionalProperties": {"type": "number", "exclusiveMinimum": 0},
                    "description": "per id or glob, default 1; larger = looser tolerance"},
        "bounds": {"type": "object",
                   "additionalProperties": _object({"min": value, "max": value}),
                   "description": "per id or glob: technology floor (min) and ceiling (max)"},
        "margin": {"type": ["string", "number"],
                   "description": "a reserve held back from the requirement, e.g. '10 %'"},
        "objective": {"enum": list(ALLOCATION_OBJECTIVES), "default": "balanced",
                      "description": "balanced: max Σ w_i log x_i; reciprocal-cost: "
                                     "min Σ w_i·T/(s_i·x_i)"},
        "scenarios": {"type": "array", "items": _object({
            "name": {"type": "string", "minLength": 1}, "site": site, "alignment": alignment}),
            "description": "more operating points the same tolerances must satisfy; each "
                           "overrides keys of site and alignment"},
    }, description="the inverse problem: balanced tolerances for the requirement")


def _sensors() -> dict[str, Any]:
    """The error terms by group, and ``indexing.repeatability_law`` beside the term it rules."""
    sensors = _terms_by_group(_term_value, "sensor error terms; a term not given counts as zero")
    sensors["properties"]["indexing"]["properties"]["repeatability_law"] = {
        "enum": list(REPEATABILITY_LAWS), "default": REPEATABILITY_LAWS[0],
        "description": "how the gyro bias changes at the turns (indexing.repeatability Δ): "
                       "independent (each stop after a turn its own offset of 1σ Δ from the "
                       "first stop's bias; the larger for 0, 180, 180, 0 deg) or cumulative (a "
                       "step of 1σ Δ at each turn, kept)"}
    return sensors


def _terms_by_group(value_schema: Callable[[Term], dict[str, Any]], description: str) -> dict[str, Any]:
    """``{gyro: {bias_repeatability: …, …}, accel: {…}}`` with ``value_schema(term)`` per term."""
    groups: dict[str, dict[str, Any]] = {}
    for term in TERMS:
        groups.setdefault(term.group, {})[term.id.split(".", 1)[1]] = value_schema(term)
    return _object({group: _object(props, description=f"{group} error terms")
                    for group, props in groups.items()}, description=description)


def _term_value(term: Term) -> dict[str, Any]:
    ref = "#/$defs/ratio_value" if term.dimension == "" else "#/$defs/sensor_value"
    return {"$ref": ref,
            "description": f"{term.name} {term.symbol}: {describe_dimension(term.dimension)}"}


def _defs() -> dict[str, Any]:
    sigma = {"enum": list(VALUE_SIGMA_CHOICES),
             "description": "statistical level: 1, 2, 3 (sigma) or 'bound' (uniform ±a)",
             "default": 1}
    return {
        "quantity": {"anyOf": [
            {"type": "string", "description": "number and unit, e.g. '6 min'"},
            _object({"value": {"type": "number"}, "unit": {"type": "string"}},
                    required=["value", "unit"]),
        ]},
        "sensor_value": {"anyOf": [
            {"type": "string", "description": "number and unit, e.g. '0.01 deg/h'"},
            _object({"value": {"type": "number"}, "unit": {"type": "string"}, "sigma": sigma},
                    required=["value", "unit"]),
        ]},
        "ratio_value": {"anyOf": [
            {"type": "number", "description": "a raw ratio of magnitude below 0.1, e.g. 1e-5 "
                                              "(write '10 ppm' for ppm)"},
            {"type": "string", "description": "number with an optional unit, e.g. '10 ppm'"},
            _object({"value": {"type": "number"}, "unit": {"type": "string"}, "sigma": sigma},
                    required=["value"]),
        ]},
    }


# --------------------------------------------------------------------------- datasheets

DATASHEET_FORMAT_VERSION = 1
"""The only datasheet format version this release reads (the ``gyroreq_datasheet:`` key)."""

DATASHEET_KINDS = ("imu", "gyro", "accelerometer")
TECHNOLOGIES = ("RLG", "FOG", "MEMS", "HRG", "DTG", "quartz", "other")
GRADES = ("navigation", "tactical", "industrial", "consumer")

DATASHEET_QUANTITY_FIELDS: dict[str, str] = {
    f"sensors.{term.id}": term.dimension for term in TERMS}
"""Dotted field path → pint dimensionality of every term value in a datasheet."""


def datasheet_schema() -> dict[str, Any]:
    """The JSON Schema of a vendor datasheet file (format version 1), a fresh dict each call.

    Conventions (``kind``) and levels (``sigma``) come from :mod:`gyroreq.inputs.conventions`.
    """
    text = {"type": "string", "minLength": 1}
    level = {"enum": list(NUMERIC_LEVELS)}
    return {
        "$schema": SCHEMA_DIALECT,
        "title": "gyroreq datasheet",
        "description": ("A vendor's published inertial-sensor specification, value by value "
                        "as published (as_published), with its source, statistical level "
                        "(sigma) and, where ambiguous, the kind of figure (kind)."),
        "type": "object",
        "properties": {
            "gyroreq_datasheet": {"description": "datasheet format version", "type": "integer",
                                  "const": DATASHEET_FORMAT_VERSION},
            "vendor": text,
            "model": text,
            "kind": {"enum": list(DATASHEET_KINDS)},
            "technology": {"enum": list(TECHNOLOGIES),
                           "description": "gyro technology (imu, gyro) or accelerometer "
                                          "technology (accelerometer)"},
            "accel_technology": {"enum": list(TECHNOLOGIES)},
            "grade": {"enum": list(GRADES)},
            "source": _object({
                "title": text, "url": text, "revision": text, "date": text,
                "via": _object({"title": text, "url": text, "note": {"type": "string"}},
                               required=["title", "url"],
                               description="a secondary page the values were read from, when "
                                           "the vendor document itself was not available"),
            }, required=["title", "url", "revision", "date"]),
            "notes": {"type": "string"},
            "sigma_map": _object({str(k): level for k in LEVELS if k not in NUMERIC_LEVELS},
                                 description="the numeric level each of 'max', 'typ', "
                                             "'unstated' stands for in this datasheet"),
            "sensors": _datasheet_sensors(),
            "other": {"type": "array", "items": _object({
                "name": text, "as_published": text, "value": {"type": "number"},
                "unit": {"type": "string"}, "note": {"type": "string"},
            }, required=["name", "as_published"]),
                "description": "published parameters that are not among the 11 terms "
                               "(recorded, not assessed)"},
            "mask": _datasheet_mask(),
        },
        "required": ["gyroreq_datasheet", "vendor", "model", "kind", "technology", "grade",
                     "source", "sensors"],
        "additionalProperties": False,
    }


MASK_VERDICTS = ("met", "not_met", "not_assessed")
"""The verdicts of a fitted datasheet's ``mask`` (``gyroreq allan --mask SPEC``)."""


def _datasheet_mask() -> dict[str, Any]:
    text = {"type": "string", "minLength": 1}
    number = {"type": "number", "minimum": 0}
    term = _object({
        "coefficient": {"enum": ["N", "B", "K"]},
        "fitted": {**number, "description": "the largest fitted value over the axes (1σ)"},
        "axis": {"enum": ["x", "y", "z"]},
        "upper_limit": {**number, "description": "not detected: its upper limit (c + 2 SD)"},
        "tolerance": {**number, "description": "the spec's balanced tolerance at 1σ"},
        "unit": text,
        "verdict": {"enum": list(MASK_VERDICTS)},
    }, required=["coefficient", "tolerance", "unit", "verdict"])
    return _object({
        "spec": text, "spec_name": text,
        "verdict": {"enum": list(MASK_VERDICTS)},
        "statement": text, "basis": text,
        "terms": {"type": "object", "additionalProperties": term,
                  "description": "by term id (gyro.random_walk, ...)"},
        "notes": {"type": "array", "items": {"type": "string"}},
    }, required=["spec", "verdict", "terms"],
        description="the verdict of a fitted datasheet against a spec's Allan-deviation mask "
                    "(gyroreq allan --mask SPEC): fitted value against tolerance per term")


def _datasheet_sensors() -> dict[str, Any]:
    return _terms_by_group(_datasheet_value,
                           "the terms the datasheet states; a term not stated is absent")


DATASHEET_STATISTICS = ("1sigma", "typ", "min_max_3sigma", "limit", "rms_over_temperature", "fitted")
"""How a datasheet states a value (``statistic``): see :data:`gyroreq.inputs.datasheet.STATISTIC_LEVELS`."""

EVIDENCE = ("production-tested", "characterisation", "by design")


def _datasheet_value(term: Term) -> dict[str, Any]:
    properties: dict[str, Any] = {
        "value": {"anyOf": [{"type": "number", "minimum": 0},
                            _object({axis: {"type": "number", "minimum": 0} for axis in "xyz"})],
                  "description": "the number, or per axis {x: …, y: …, z: …} (the worst is used)"},
        "statistic": {"enum": list(DATASHEET_STATISTICS),
                      "description": "1sigma; typ (needs sigma_map: {typ: …}); min_max_3sigma "
                                     "(limits stated as ±3σ); limit ('<', '≤': a bound ±a, "
                                     "1σ = a/√3); rms_over_temperature (an RMS: 1σ); fitted (from "
                                     "a measured Allan deviation: 1σ)"},
        "evidence": {"enum": list(EVIDENCE)},
        "condition": {"type": "string", "description": "e.g. '25 °C' or 'full temperature range'"},
        "fit": _object({
            "interval": {"type": "array", "items": {"type": "number", "minimum": 0},
                         "minItems": 2, "maxItems": 2,
                         "description": "[low, high] of the fitted value, in the value's unit"},
            "confidence": {"type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 1,
                           "description": "the interval's two-sided probability, e.g. 0.683"},
            "tau_range": {"type": "array", "items": {"type": "string"}, "minItems": 2,
                          "maxItems": 2, "description": "fitted averaging times, e.g. "
                                                        "['0.01 s', '2000 s']"},
            "record": {"type": "string", "description": "record length, e.g. '2.8 h'"},
            "samples": {"type": "integer", "minimum": 1},
            "log": {"type": "string", "minLength": 1, "description": "the log fitted"},
            "method": {"type": "string"},
        }, required=["interval", "confidence", "tau_range", "record"],
            description="provenance of a value fitted to a measured Allan deviation "
                        "(statistic: fitted; required there)"),
        "unit": {"type": "string", "minLength": 1},
        "sigma": {"enum": list(LEVELS), "default": 1,
                  "description": "1, 2, 3 (sigma), 'bound' (uniform ±a), or 'max', 'typ', "
                                 "'unstated' (these need sigma_map)"},
        "as_published": {"type": "string", "minLength": 1,
                         "description": "the datasheet's own wording and number"},
        "assumption": {"type": "string"},
    }
    required = ["value", "unit", "as_published"]
    kinds = CONVENTIONS.get(term.id)
    if kinds:
        properties["kind"] = {"enum": list(kinds)}
        if kind_required(term.id):
            required.append("kind")
        if any("tau" in c.needs for c in kinds.values()):
            properties["tau"] = {"type": "string", "description": "averaging time, e.g. '100 s'"}
        if term.id == "gyro.random_walk":
            properties["band"] = {"type": "array", "items": {"type": "string"},
                                  "minItems": 2, "maxItems": 2,
                                  "description": "band of a measured density, e.g. "
                                                 "['10 Hz', '40 Hz']"}
    return _object(properties, required=required,
                   description=f"{term.name} {term.symbol}: {describe_dimension(term.dimension)}")
