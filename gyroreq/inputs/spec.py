"""Load a spec: YAML → schema validation → semantic checks → SI values, once.

Every problem is an :class:`~gyroreq.errors.InputError` whose ``str`` is one line
``FILE:LINE: FIELD: what was expected, got what`` (exit code 2).
The result, :class:`Spec`, holds the operating point and model options the model
needs (plain SI floats), the requirement, the given sensor values converted to the
requirement's statistical level, and the line of every field for later messages.
"""

from __future__ import annotations

import difflib
import math
import os
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from statistics import NormalDist
from typing import TYPE_CHECKING, Any, Literal, cast

import numpy as np

from gyroreq.errors import InputError, join_field, show_value
from gyroreq.inputs.schema import FORMAT_VERSION, QUANTITY_FIELDS, spec_schema
from gyroreq.inputs.units import Converted, convert, describe_dimension, parse_fraction
from gyroreq.inputs.yamlio import load_source, shown_field
from gyroreq.model.dwells import single_axis_mode
from gyroreq.model.earth import NORMAL_GRAVITY_FORMULA, normal_gravity
from gyroreq.model.operating_point import (
    READINGS,
    REPEATABILITY_LAWS,
    SINGLE_AXIS_LIMIT,
    SINGLE_AXIS_WARNING,
    ModelOptions,
    OperatingPoint,
    RepeatabilityLaw,
    Vertical,
    reduced_heading,
)
from gyroreq.model.procedure import NAMED_PROCEDURES, Procedure, named_procedure
from gyroreq.terms import TERMS

if TYPE_CHECKING:
    import jsonschema

Sigma = float | Literal["bound"]

LATITUDE_SCOPE_DEG = 80.0
"""Beyond this |latitude| the paper's analysis is not claimed to hold: a warning."""

GRAVITY_WARN_FRACTION = 0.01
"""A given gravity this far from normal gravity at the latitude earns a warning."""

EXAMPLES: dict[str, str] = {
    "gyroreq": f"gyroreq: {FORMAT_VERSION}",
    "name": "name: My INS alignment",
    "site.latitude": "57 deg",
    "site.gravity": "9.81 m/s^2",
    "alignment.time": "6 min",
    "alignment.max_tilt": "5 deg",
    "alignment.heading": "0 deg",
    "requirement.azimuth": "3 arcmin",
}
"""An example value per field, shown in messages."""

_TYPE_WORDS = {"string": "a string", "number": "a number", "integer": "an integer",
               "object": "a mapping", "array": "a list", "boolean": "true or false"}


# --------------------------------------------------------------------------- results

@dataclass(frozen=True)
class GivenValue:
    """One sensor error as given in the spec.

    ``value``/``unit`` are as written (``unit`` normalised, ``""`` for a bare ratio);
    ``sigma`` is its statistical level (1, 2, 3 or ``"bound"``); ``value_si`` is at
    that level, ``value_si_req`` at the requirement's level (×req_sigma/own_sigma;
    a uniform bound ±a is 1σ = a/√3).
    """

    term_id: str
    value: float
    unit: str
    sigma: Sigma
    value_si: float
    value_si_req: float
    line: int | None = None
    source: str | None = None
    """The datasheet the value comes from, as named (a path or ``catalogue:NAME``; ``line`` is
    then a line of that file); None: the spec itself."""


@dataclass(frozen=True)
class SensorSource:
    """A datasheet whose values replace the spec's, term by term (``report --sensors``,
    ``--gyro``, ``--accel``)."""

    file: str
    """As named: a path or ``catalogue:NAME``."""
    name: str
    """Vendor and model."""
    groups: tuple[str, ...]
    """The sensor groups it supplies (``gyro``, ``accel``)."""


@dataclass(frozen=True)
class Requirement:
    """The azimuth requirement: ``azimuth`` in rad at ``sigma``, totals by ``combine``.

    ``statistic`` names the reading it is judged on: ``sigma`` (each per-axis error an
    independent zero-mean variable at its 1σ: RSS over axes, quantisation at its 1σ,
    totals RSS) or ``bound`` (systematic errors at worst signs, Σ|·| over axes; one pulse;
    noise terms at their RSS over axes as in the σ reading; totals a linear sum).
    ``confidence`` (a two-sided probability, e.g. 0.95) replaces ``sigma`` by the Gaussian
    factor z with P(|ΔA| ≤ z·σ) = confidence. ``guard_band`` (a fraction) turns
    the probability of meeting into an accept/reject rule; ``margin`` is in ``allocation``.
    """

    azimuth: float
    combine: Literal["rss", "sum"] = "rss"
    sigma: float = 1.0
    statistic: Literal["sigma", "bound"] = "sigma"
    confidence: float | None = None
    guard_band: float = 0.0
    sec_latitude: bool = False
    """``azimuth: X * sec(latitude)``: the requirement grows as 1/cos φ (IMO/ISO gyrocompass
    form); ``azimuth`` is then its value at the operating point's latitude."""
    base_azimuth: float | None = None
    """X of the ``sec(latitude)`` form (rad); None for a plain requirement."""

    def at_latitude(self, latitude: float) -> float:
        """The required azimuth (rad) at ``latitude``: X·sec φ, or the plain value."""
        if self.sec_latitude and self.base_azimuth is not None:
            return self.base_azimuth / math.cos(latitude)
        return self.azimuth


@dataclass(frozen=True)
class BudgetInputs:
    """What every term's ΔA depends on: the operating point, the model options, the reading
    and statistical level the requirement judges at, and the given sensor values (term id, SI
    value at its own level, that level). Figures worked out for one set of inputs (a spec's
    published values) hold for another only where they are equal."""

    op: OperatingPoint
    options: ModelOptions
    statistic: str
    sigma: float
    sensors: tuple[tuple[str, float, Sigma], ...]


@dataclass(frozen=True)
class Spec:
    """A validated spec, all in SI. ``sensors`` holds only the terms given."""

    file: str | None
    name: str
    notes: str | None
    op: OperatingPoint
    options: ModelOptions
    requirement: Requirement | None
    sensors: dict[str, GivenValue]
    gravity_source: str
    raw: dict[str, Any] = field(repr=False)
    lines: dict[str, int] = field(repr=False)
    warnings: list[str] = field(default_factory=list)
    overrides: tuple[str, ...] = ()
    """The ``--set FIELD=VALUE`` what-ifs applied to the file (reports say so)."""
    latitude_range: tuple[float, float] | None = None
    """``site.latitude: [low, high]`` (rad): the allocation holds over it; ``op.latitude`` is
    the latitude the budget is shown at (the binding one, :mod:`gyroreq.solve.latitude_range`)."""
    gravity_given: bool = False
    """Whether ``site.gravity`` was stated (else normal gravity at each latitude)."""
    technology: dict[str, str] = field(default_factory=dict)
    """The sensors' technology, ``{gyro: RLG, accel: quartz}`` (either may be absent): the
    reports' group labels follow it."""
    as_written: BudgetInputs | None = field(default=None, repr=False, compare=False)
    """The budget's inputs as the spec's source states them, before ``--set`` what-ifs and
    ``--sensors`` (None where the source alone is not a valid spec, for a spec with ``--set``
    what-ifs and no ``reference`` section, the one reader, or for a Spec built otherwise):
    :meth:`budget_inputs` differs from it where the run changed them."""
    datasheets: tuple[SensorSource, ...] = ()
    """The datasheets merged into ``sensors`` (:func:`gyroreq.inputs.datasheet.spec_with_datasheets`);
    with any, a term no value is given for is not covered by the verdict (docs/model.md, "What a
    verdict covers")."""

    @property
    def sigma(self) -> float:
        """The statistical level the sensor values are held at (the requirement's; 1)."""
        return self.requirement.sigma if self.requirement else 1.0

    def values_si(self) -> np.ndarray:
        """The sensor values in SI at the requirement's level, TERMS order; 0 if absent."""
        return np.array([g.value_si_req if (g := self.sensors.get(t.id)) else 0.0
                         for t in TERMS], dtype=float)

    def given_mask(self) -> np.ndarray:
        """Which terms the spec gives (bool array, TERMS order)."""
        return np.array([t.id in self.sensors for t in TERMS], dtype=bool)

    def budget_inputs(self) -> BudgetInputs:
        """The inputs this spec's budget is computed from (:class:`BudgetInputs`)."""
        req = self.requirement
        return BudgetInputs(op=self.op, options=self.options,
                            statistic=req.statistic if req else "sigma", sigma=self.sigma,
                            sensors=tuple((tid, g.value_si, g.sigma)
                                          for tid, g in sorted(self.sensors.items())))

    @property
    def active_term_ids(self) -> tuple[str, ...]:
        """The terms this spec is about: the paper's 11 and every optional term it gives."""
        return tuple(t.id for t in TERMS if t.core or t.id in self.sensors)



# --------------------------------------------------------------------------- entry point

def load_spec(path_or_mapping: str | os.PathLike[str] | Mapping[str, Any] | Spec, *,
              file: str | None = None, overrides: Sequence[str] = ()) -> Spec:
    """Load, validate and convert a spec.

    ``path_or_mapping`` is a path to a YAML file (``str`` or path-like), an already
    parsed mapping (no line numbers then) or a :class:`Spec` (returned as is).
    ``file`` names the source in messages (default: the path). ``overrides``: ``FIELD=VALUE``
    what-ifs (:mod:`gyroreq.inputs.overrides`), set before validation; an error in an
    overridden field names its ``--set``. Raises :class:`InputError` (one line: file, line,
    dotted field, what was expected).
    """
    if isinstance(path_or_mapping, Spec) and not overrides:
        return path_or_mapping
    if isinstance(path_or_mapping, Spec):  # what-ifs on a spec: as written stays its source's
        return replace(load_spec(path_or_mapping.raw, file=file, overrides=overrides),
                       as_written=path_or_mapping.as_written)
    raw, lines, file = load_source(path_or_mapping, file=file, what="spec")
    refuse_other_document(raw, file, expected="spec")
    return spec_from_source(raw, lines, file, overrides)


def refuse_other_document(raw: Mapping[str, Any], file: str | None, *, expected: str) -> None:
    """One line when a datasheet is given where a spec is expected, or the reverse."""
    if expected == "spec" and "gyroreq_datasheet" in raw and "gyroreq" not in raw:
        raise InputError("this is a datasheet (gyroreq_datasheet), not a spec: give it to "
                         "`gyroreq report SPEC --sensors DATASHEET` or `gyroreq compare SPEC DATASHEET`",
                         file=file, line=1)
    if expected == "datasheet" and "gyroreq" in raw and "gyroreq_datasheet" not in raw:
        raise InputError("this is a spec (gyroreq), not a datasheet: give it as SPEC, datasheets "
                         "after it", file=file, line=1)


def spec_from_source(raw: dict[str, Any], lines: dict[str, int], file: str | None,
                     overrides: Sequence[str] = ()) -> Spec:
    """Validate and convert an already parsed spec (``lines``: dotted field → line, for messages).

    ``overrides``: ``FIELD=VALUE`` what-ifs set first; an error in one names its ``--set``.
    """
    if not overrides:
        ctx = ErrorContext(file, lines)
        validate_structure(raw, ctx)
        return _build(raw, ctx)
    from gyroreq.inputs.overrides import apply_overrides, parse_override

    parsed = [parse_override(text) for text in overrides]
    written = raw
    raw = apply_overrides(raw, parsed)
    changed = {o.field: o for o in parsed}
    lines = {k: v for k, v in lines.items()
             if not any(k == f or k.startswith(f + ".") or k.startswith(f + "[") for f in changed)}
    try:
        spec = spec_from_source(raw, lines, file)
    except InputError as err:
        for name, o in changed.items():
            if err.field is not None and (err.field == name or err.field.startswith(name + ".")
                                          or err.field.startswith(name + "[")):
                raise InputError(f"{err.field}: {err.message}" if err.field != name
                                 else err.message, field=o.option) from None
        raise
    as_written = None
    if written.get("reference"):   # its only reader: the comparison with published values
        try:
            as_written = spec_from_source(written, {}, file).as_written
        except InputError:  # the --set made the source a valid spec: no inputs as written
            as_written = None
    return replace(spec, overrides=tuple(overrides), as_written=as_written)


@dataclass
class ErrorContext:
    """Where errors point: the file and the line of every dotted field.

    Also what the messages may say about the document: its quantity fields
    (dotted path → pint dimension), an example value per field, the key holding
    its format version, the version this gyroreq reads and the document's name
    (``spec``, ``datasheet``). The defaults describe a spec; the datasheet loader
    passes its own.
    """

    file: str | None
    lines: dict[str, int]
    warnings: list[str] = field(default_factory=list)
    quantity_fields: Mapping[str, str] = field(default_factory=lambda: QUANTITY_FIELDS)
    examples: Mapping[str, str] = field(default_factory=lambda: EXAMPLES)
    version_key: str = "gyroreq"
    version: int = FORMAT_VERSION
    document: str = "spec"

    def line(self, dotted: str) -> int | None:
        """The line of ``dotted`` or of its nearest ancestor that has one."""
        while True:
            if dotted in self.lines:
                return self.lines[dotted]
            if not dotted:
                return None
            dotted = dotted.rpartition(".")[0]

    def error(self, message: str, dotted: str | None) -> InputError:
        return InputError(message, file=self.file, field=shown_field(dotted) if dotted else None,
                          line=self.line(dotted or ""))

    def locate(self, err: InputError) -> InputError:
        return InputError(err.message, file=self.file,
                          field=shown_field(err.field) if err.field else None,
                          line=self.line(err.field or ""))


# --------------------------------------------------------------------------- schema

@lru_cache(maxsize=4)
def schema_validator(schema: Callable[[], dict[str, Any]]) -> jsonschema.protocols.Validator:
    """The draft 2020-12 validator of the schema ``schema()`` returns, built once per schema."""
    import jsonschema

    return jsonschema.Draft202012Validator(schema())


def _validator() -> jsonschema.protocols.Validator:
    """The validator of :func:`spec_schema` (imports jsonschema on first use)."""
    return schema_validator(spec_schema)


def validate_structure(raw: dict[str, Any], ctx: ErrorContext,
                       validator: jsonschema.protocols.Validator | None = None) -> None:
    """Check ``raw`` against a JSON Schema; raise the first error (by line) as one line.

    ``validator`` defaults to the spec's (:func:`spec_schema`); an error in the
    format-version key (``ctx.version_key``) is reported before any other.
    """
    try:
        errors = list((validator or _validator()).iter_errors(raw))
    except RecursionError:
        raise ctx.error(f"the {ctx.document} is recursive or nested too deeply", None) from None
    if errors:
        version = [e for e in errors if list(e.absolute_path) == [ctx.version_key]]
        raise _friendly(_first(version or errors, ctx), ctx)


def _first(errors: list[Any], ctx: ErrorContext) -> Any:
    """The error the user should see first: earliest line, then the deepest path."""
    def key(err: Any) -> tuple[int, int]:
        line = ctx.line(_dotted(err.absolute_path))
        return (line if line is not None else 0, -len(err.absolute_path))
    return min(errors, key=key)


def _dotted(path: Any) -> str:
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _friendly(err: Any, ctx: ErrorContext) -> InputError:
    """Turn one jsonschema error into an InputError with a helpful one-line message."""
    dotted = _dotted(err.absolute_path)
    if err.validator == "anyOf":
        specific = [e for e in err.context
                    if not (e.validator in ("type", "const", "enum") and not e.relative_path)]
        if specific:
            return _friendly(_first(specific, ctx), ctx)
        return ctx.error(_expected_quantity(dotted, err.instance, ctx,
                                            err.schema.get("description")), dotted)
    handler = _HANDLERS.get(err.validator)
    if handler is not None:
        return handler(err, dotted, ctx)
    return ctx.error(" ".join(err.message.split()), dotted)


def _unknown_key(err: Any, dotted: str, ctx: ErrorContext) -> InputError:
    allowed = list(err.schema.get("properties", {}))
    extras = [str(k) for k in err.instance if k not in allowed]
    key = min(extras, key=lambda k: ctx.line(join_field(dotted, k)) or 0)
    message = f"unknown key {show_value(key, 80)}{_did_you_mean(key, allowed)}; expected one of: " + \
        ", ".join(allowed)
    return ctx.error(message, join_field(dotted, key))


def _missing_key(err: Any, dotted: str, ctx: ErrorContext) -> InputError:
    missing = [k for k in err.validator_value if k not in err.instance]
    key = missing[0]
    child = join_field(dotted, key)
    example = ctx.examples.get(child)
    hint = ""
    if example:
        hint = f" (e.g. {example})" if ":" in example else f" (e.g. {key}: {example})"
    return InputError(f"missing required key '{key}'{hint}", file=ctx.file, field=child,
                      line=ctx.line(dotted))


def _wrong_type(err: Any, dotted: str, ctx: ErrorContext) -> InputError:
    types = err.validator_value if isinstance(err.validator_value, list) else [err.validator_value]
    words = " or ".join(_TYPE_WORDS.get(str(t), str(t)) for t in types)
    if dotted == ctx.version_key:
        words = f"the format version {ctx.version} (an integer)"
    return ctx.error(f"expected {words}, got {show_value(err.instance)}", dotted)


def _bad_const(err: Any, dotted: str, ctx: ErrorContext) -> InputError:
    if dotted == ctx.version_key:
        return ctx.error(f"unsupported {ctx.document} format version {show_value(err.instance)}; "
                         f"this gyroreq reads version {ctx.version}", dotted)
    return ctx.error(f"expected {err.validator_value!r}, got {show_value(err.instance)}", dotted)


def _bad_enum(err: Any, dotted: str, ctx: ErrorContext) -> InputError:
    choices = [str(c) for c in err.validator_value]
    hint = _did_you_mean(str(err.instance), choices) if isinstance(err.instance, str) else ""
    return ctx.error(f"expected one of {', '.join(choices)}; got {show_value(err.instance)}{hint}",
                     dotted)


def _out_of_range(err: Any, dotted: str, ctx: ErrorContext) -> InputError:
    """``minimum``/``maximum`` and their exclusive forms, in words: "a positive number",
    "a number greater than 1", "a number from 0 to 1"."""
    return ctx.error(f"expected {_range_words(err.schema)}, got {show_value(err.instance)}", dotted)


def _range_words(schema: Mapping[str, Any]) -> str:
    low, high = schema.get("minimum"), schema.get("maximum")
    above, below = schema.get("exclusiveMinimum"), schema.get("exclusiveMaximum")
    if low is not None and high is not None:
        return f"a number from {low:g} to {high:g}"
    if high is None and below is None:
        if above == 0:
            return "a positive number"
        if low == 0:
            return "a non-negative number"
    parts = []
    if above is not None:
        parts.append(f"greater than {above:g}")
    elif low is not None:
        parts.append(f"at least {low:g}")
    if below is not None:
        parts.append(f"less than {below:g}")
    elif high is not None:
        parts.append(f"at most {high:g}")
    return "a number " + " and ".join(parts)


def _too_short(err: Any, dotted: str, ctx: ErrorContext) -> InputError:
    return ctx.error("expected a non-empty string", dotted)


_HANDLERS = {
    "additionalProperties": _unknown_key,
    "required": _missing_key,
    "type": _wrong_type,
    "const": _bad_const,
    "enum": _bad_enum,
    "minimum": _out_of_range,
    "maximum": _out_of_range,
    "exclusiveMinimum": _out_of_range,
    "exclusiveMaximum": _out_of_range,
    "minLength": _too_short,
}


def _expected_quantity(dotted: str, instance: object, ctx: ErrorContext,
                       description: str | None = None) -> str:
    dimension = ctx.quantity_fields.get(dotted)
    if dimension is None:
        if description:
            return f"expected {description}, got {show_value(instance)}"
        return f"invalid value {show_value(instance)}"
    what = describe_dimension(dimension, ctx.examples.get(dotted))
    if dotted == "alignment.heading":
        what += " or 'worst'"
    if dimension == "":
        return (f"expected {what} (a number, a string such as '10 ppm', or a mapping "
                f"{{value: ..., unit: ...}}), got {show_value(instance)}")
    if isinstance(instance, (int, float)) and not isinstance(instance, bool):
        return f"expected {what}, got the bare number {instance!r} (a unit is required)"
    return (f"expected {what} (a string with a unit, or a mapping {{value: ..., unit: ...}}), "
            f"got {show_value(instance)}")


def _did_you_mean(word: str, choices: list[str]) -> str:
    close = difflib.get_close_matches(word, choices, n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


# --------------------------------------------------------------------------- semantics

def _build(raw: dict[str, Any], ctx: ErrorContext) -> Spec:
    try:
        latitude_range = _latitude_range(raw["site"], ctx)
        latitude, gravity, gravity_source = _site(raw["site"], ctx, latitude_range)
        op = _operating_point(raw["alignment"], latitude, gravity, ctx)
        requirement = _requirement(raw.get("requirement"), ctx, latitude, latitude_range)
        options = _options(raw.get("model", {}), raw["alignment"], op, ctx,
                           requirement.statistic if requirement else "sigma",
                           _repeatability_law(raw.get("sensors", {})))
        req_sigma = requirement.sigma if requirement else 1.0
        indexing = (raw.get("sensors") or {}).get("indexing") or {}
        if "repeatability_law" in indexing and not op.procedure.indexed:
            ctx.warnings.append(f"{ctx.file or '<input>'}: sensors.indexing.repeatability_law has "
                                "no effect: one position has no turn")
        sensors = _sensors(raw.get("sensors", {}), req_sigma, ctx)
    except InputError as err:
        raise ctx.locate(err) if err.file is None else err from None
    spec = Spec(file=ctx.file, name=raw["name"], notes=raw.get("notes"), op=op,
                options=options, requirement=requirement, sensors=sensors,
                gravity_source=gravity_source, raw=raw, lines=ctx.lines,
                warnings=ctx.warnings, latitude_range=latitude_range,
                gravity_given="gravity" in raw["site"],
                technology=dict(raw.get("technology") or {}))
    return replace(spec, as_written=spec.budget_inputs())


def _quantity(value: object, dotted: str) -> Converted:
    """Convert a string or ``{value, unit[, sigma]}`` mapping at spec field ``dotted`` to SI."""
    return convert_quantity(value, QUANTITY_FIELDS[dotted], field=dotted,
                            example=EXAMPLES.get(dotted))


def convert_quantity(value: object, dimension: str, *, field: str,
                     example: str | None = None) -> Converted:
    """Convert a string (``"0.01 deg/h"``) or a ``{value, unit, ...}`` mapping to SI.

    A mapping's other keys are ignored here. Errors (:class:`InputError`) name ``field``.
    """
    if isinstance(value, Mapping):
        number, unit = value["value"], value.get("unit", "")
        value = f"{number!r} {unit}" if unit or dimension else number
    return convert(value, dimension, field=field, example=example)


def _latitude_range(site: dict[str, Any], ctx: ErrorContext) -> tuple[float, float] | None:
    """``site.latitude: [low, high]`` in rad (None for one latitude); within ±90° exclusive."""
    raw = site["latitude"]
    if not isinstance(raw, list):
        return None
    low, high = (_quantity(v, "site.latitude").value_si for v in raw)
    if not (abs(low) < math.pi / 2 and abs(high) < math.pi / 2):
        raise ctx.error(f"gyrocompassing is impossible at the poles: a latitude range must stay "
                        f"within ±90 deg, got {show_value(raw)}", "site.latitude")
    if not low < high:
        raise ctx.error(f"expected a range [low, high] with low < high, got {show_value(raw)}",
                        "site.latitude")
    far = math.degrees(max((low, high), key=abs))
    ctx.warnings.append(f"{ctx.file or '<input>'}: site.latitude: a range; gyroreq report "
                        f"allocates over it, while compare, check, simulate and sweep evaluate "
                        f"φ = {far:g} deg (the end farther from the equator)")
    return low, high


def _site(site: dict[str, Any], ctx: ErrorContext,
          latitude_range: tuple[float, float] | None = None) -> tuple[float, float, str]:
    if latitude_range is not None:  # the end farther from the equator, until it is resolved
        phi = max(latitude_range, key=abs)
        if "gravity" in site:
            return phi, _positive(_quantity(site["gravity"], "site.gravity"), "site.gravity",
                                  ctx), "given"
        return phi, normal_gravity(phi), NORMAL_GRAVITY_FORMULA
    latitude = _quantity(site["latitude"], "site.latitude")
    phi = latitude.value_si
    if not abs(phi) < math.pi / 2:
        raise ctx.error(f"gyrocompassing is impossible at or beyond the poles: expected "
                        f"|latitude| "
                        f"< 90 deg, got {show_value(site['latitude'])}", "site.latitude")
    if abs(math.degrees(phi)) > LATITUDE_SCOPE_DEG:
        ctx.warnings.append(
            f"{ctx.file or '<input>'}: site.latitude: {math.degrees(phi):.6g} deg is beyond "
            f"±{LATITUDE_SCOPE_DEG:g} deg, outside the scope of the paper's analysis "
            f"(Davydov & Dudko 2017); heading sensitivity grows as 1/cos(latitude)")
    normal = normal_gravity(phi)
    if "gravity" not in site:
        return phi, normal, NORMAL_GRAVITY_FORMULA
    gravity = _positive(_quantity(site["gravity"], "site.gravity"), "site.gravity", ctx)
    if abs(gravity / normal - 1.0) > GRAVITY_WARN_FRACTION:
        ctx.warnings.append(
            f"{ctx.file or '<input>'}: site.gravity: {gravity:.6g} m/s^2 differs from normal "
            f"gravity at the latitude ({normal:.6g} m/s^2) by more than "
            f"{GRAVITY_WARN_FRACTION:.0%}")
    return phi, gravity, "given"


def _operating_point(alignment: dict[str, Any], latitude: float, gravity: float,
                     ctx: ErrorContext) -> OperatingPoint:
    time = _positive(_quantity(alignment["time"], "alignment.time"), "alignment.time", ctx)
    tilt_raw = alignment.get("max_tilt", EXAMPLES["alignment.max_tilt"])
    tilt = _quantity(tilt_raw, "alignment.max_tilt").value_si
    if not 0.0 <= tilt < math.pi / 2:
        raise ctx.error(f"expected a tilt bound from 0 deg to below 90 deg, got "
                        f"{show_value(tilt_raw)}", "alignment.max_tilt")
    heading_raw = alignment.get("heading", "worst")
    heading = None if heading_raw == "worst" else _heading(heading_raw)
    configuration = alignment.get("configuration", "three-axis")
    if configuration == "single-axis" and heading is not None:
        psi = reduced_heading(heading, "single-axis")
        if psi > SINGLE_AXIS_LIMIT + 1e-12:
            raise ctx.error(f"the sensing axis is {math.degrees(psi):.4g}° from East-West, within 1° "
                            "of North-South, where the azimuth is unobservable with one gyro "
                            "(expected a heading at least 1° away from ±90°)", "alignment.heading")
        if psi >= SINGLE_AXIS_WARNING:
            ctx.warnings.append(
                f"{ctx.file or '<input>'}: alignment.heading: the sensing axis is "
                f"{math.degrees(psi):.4g}° from East-West; the single-gyro error grows as 1/sin of "
                "that distance from North-South and first order degrades (see the validity check)")
    procedure = _procedure(alignment, time, configuration, ctx)
    table = alignment.get("table", "case")
    if "table" in alignment and not procedure.indexed:
        ctx.warnings.append(f"{ctx.file or '<input>'}: alignment.table: {table} has no effect: "
                            "one position turns nothing (it says what the turns of "
                            "alignment.positions turn about)")
    return OperatingPoint(latitude=latitude, alignment_time=time, max_tilt=tilt,
                          heading=heading,
                          configuration=alignment.get("configuration", "three-axis"),
                          gravity=gravity, procedure=procedure, table=table,
                          vertical=_vertical_rate(alignment, configuration, ctx))


def _vertical_rate(alignment: dict[str, Any], configuration: str,
                   ctx: ErrorContext) -> Vertical | None:
    """``alignment.vertical_rate`` as given (None: the default of
    :attr:`~gyroreq.model.operating_point.OperatingPoint.vertical_rate_source`); one gyro
    cannot measure the vertical rate."""
    raw = alignment.get("vertical_rate")
    if configuration == "single-axis" and raw == "measured":
        raise ctx.error("one gyro cannot measure the vertical rate: its estimator takes it as "
                        "known (expected vertical_rate: known, or none)", "alignment.vertical_rate")
    return None if raw is None else cast(Vertical, str(raw))


def _procedure(alignment: dict[str, Any], total: float, configuration: str,
               ctx: ErrorContext) -> Procedure:
    """``alignment.positions`` and ``alignment.index_time`` as a :class:`Procedure`."""
    raw = alignment.get("positions", 1)
    index_raw = alignment.get("index_time", "0 s")
    index_time = _quantity(index_raw, "alignment.index_time").value_si
    if index_time < 0:
        raise ctx.error(f"expected a time of 0 s or more per turn, got {show_value(index_raw)}",
                        "alignment.index_time")
    names = ", ".join(NAMED_PROCEDURES)
    if isinstance(raw, (bool, int, float)):
        if raw < 1:
            raise ctx.error(f"expected at least 1 position, got {show_value(raw)}",
                            "alignment.positions")
        raw = str(raw)
    if isinstance(raw, str):
        if raw not in NAMED_PROCEDURES:
            raise ctx.error(f"unknown procedure {show_value(raw)}: expected one of {names}, or "
                            f"a list of angles", "alignment.positions")
        procedure = named_procedure(raw, index_time)
    else:
        angles = [convert_quantity(a, "[angle]", field=f"alignment.positions[{i}]",
                                   example="180 deg").value_si for i, a in enumerate(raw)]
        relative = tuple(math.remainder(a - angles[0], 2 * math.pi) for a in angles)
        if len(angles) > 1 and all(abs(a) < 1e-9 for a in relative):
            raise ctx.error("all angles are equal: that is one position, which turns nothing "
                            "(write positions: 1, or give different angles)", "alignment.positions")
        listed = ", ".join(f"{math.degrees(a) % 360:g}" for a in relative)
        procedure = Procedure(relative, index_time, f"[{listed}] deg")
    if configuration == "single-axis":
        try:
            single_axis_mode(procedure)
        except ValueError as err:
            raise ctx.error(str(err), "alignment.positions") from None
    if procedure.indexed and procedure.dwell(total) <= 0:
        raise ctx.error(f"the {procedure.turns} turn(s) of {show_value(index_raw)} take the whole "
                        f"alignment time or more: expected index_time below "
                        f"{total / procedure.turns:g} s (alignment.time / turns)",
                        "alignment.index_time")
    return procedure


def _heading(raw: object) -> float:
    """The heading in rad; errors also offer the alternative ``worst``."""
    try:
        return _quantity(raw, "alignment.heading").value_si
    except InputError as err:
        example = f"such as '{EXAMPLES['alignment.heading']}'"
        raise InputError(err.message.replace(example, f"{example} or 'worst'", 1),
                         field=err.field) from None


def _options(model: dict[str, Any], alignment: dict[str, Any], op: OperatingPoint,
             ctx: ErrorContext, statistic: str,
             repeatability_law: RepeatabilityLaw) -> ModelOptions:
    """The options of the judged reading: ``model.axes`` and ``model.quantization`` where
    given (overrides), else those of the requirement's statistic (docs/model.md, "Readings");
    ``repeatability_law`` is ``sensors.indexing.repeatability_law`` (schema-checked)."""
    form = model.get("form", "strict")
    fixed_estimator = op.configuration == "single-axis" or form == "paper"
    algorithm = alignment.get("algorithm", "arcsin-arccos" if fixed_estimator else "atan2")
    if algorithm != "arcsin-arccos" and fixed_estimator:
        why = ("one gyro has only the arcsin-arccos estimator" if op.configuration == "single-axis"
               else "form: paper models the paper's arcsin-arccos estimator (use form: strict for atan2)")
        raise ctx.error(f"expected arcsin-arccos, got {show_value(algorithm)}: {why}", "alignment.algorithm")
    weight = model.get("in_run_weight")
    if op.procedure.indexed and form == "paper":
        raise ctx.error("form: paper has the paper's one-position closed forms: expected form: "
                        "strict for a multi-position procedure", "model.form")
    if form == "paper" and op.vertical_rate_source == "known" and op.configuration == "three-axis":
        raise ctx.error("form: paper has the paper's closed forms, which level all three gyros: "
                        "expected vertical_rate: measured (or form: strict)", "alignment.vertical_rate")
    if op.procedure.indexed and weight is not None:
        raise ctx.error("in_run_weight weights one dwell: a multi-position procedure needs the "
                        "in-run law over time (model.in_run: ramp, random_walk or step)",
                        "model.in_run_weight")
    reading = READINGS[statistic]
    return ModelOptions(form=form, axes=model.get("axes", reading.axes),
                        in_run_weight=None if weight is None else float(weight),
                        quantization=model.get("quantization", reading.quantization),
                        algorithm=algorithm, in_run=model.get("in_run", "ramp"),
                        repeatability_law=repeatability_law)


def _repeatability_law(sensors: dict[str, Any]) -> RepeatabilityLaw:
    """``sensors.indexing.repeatability_law`` (its enum checked by the schema); default
    ``independent`` (docs/model.md, "Multi-position alignment")."""
    law: RepeatabilityLaw = (sensors.get("indexing") or {}).get("repeatability_law",
                                                                 REPEATABILITY_LAWS[0])
    return law


SEC_LATITUDE = re.compile(r"^\s*(?P<base>.+?)\s*\*\s*sec\s*\(\s*latitude\s*\)\s*$")
"""``requirement.azimuth: '0.75 deg * sec(latitude)'``: the one documented latitude form."""


def _requirement(section: dict[str, Any] | None, ctx: ErrorContext, latitude: float = 0.0,
                 latitude_range: tuple[float, float] | None = None) -> Requirement | None:
    if section is None:
        return None
    raw = section["azimuth"]
    form = SEC_LATITUDE.match(raw) if isinstance(raw, str) else None
    if isinstance(raw, str) and form is None and re.search(r"\b(sec|cos|latitude)\b", raw):
        raise ctx.error(f"expected a quantity such as '3 arcmin', or the form "
                        f"'0.75 deg * sec(latitude)', got {show_value(raw)}",
                        "requirement.azimuth")
    base = _positive(_quantity(form.group("base") if form else raw, "requirement.azimuth"),
                     "requirement.azimuth", ctx)
    azimuth = base / math.cos(latitude) if form else base
    extreme = max(latitude_range, key=abs) if latitude_range else latitude
    largest = base / math.cos(extreme) if form else base
    if not largest < math.pi:
        raise ctx.error(f"expected an azimuth requirement below 180 deg, got "
                        f"{show_value(raw)}", "requirement.azimuth")
    statistic = section.get("statistic", "sigma")
    sigma = float(section.get("sigma", 1))
    confidence = None
    if "confidence" in section:
        if "sigma" in section:
            raise ctx.error("give either sigma or confidence, not both", "requirement.confidence")
        if statistic != "sigma":
            raise ctx.error("a confidence level applies to the sigma reading (expected statistic: "
                            "sigma)", "requirement.confidence")
        confidence = _fraction(section["confidence"], "requirement.confidence", ctx,
                               open_interval=True)
        sigma = NormalDist().inv_cdf((1.0 + confidence) / 2.0)
    guard = _fraction(section["guard_band"], "requirement.guard_band", ctx) \
        if "guard_band" in section else 0.0
    return Requirement(azimuth=azimuth, combine=section.get("combine", READINGS[statistic].combine),
                       sigma=sigma, statistic=statistic, confidence=confidence, guard_band=guard,
                       sec_latitude=form is not None, base_azimuth=base if form else None)


def _fraction(raw: object, dotted: str, ctx: ErrorContext, open_interval: bool = False) -> float:
    """A percentage ('95 %', '10 %') or a bare fraction (0.95) as a fraction.

    ``open_interval``: in (0, 1) (a confidence level); otherwise in [0, 1) (a margin or
    guard band).
    """
    try:
        return parse_fraction(raw, open_interval=open_interval)
    except ValueError as err:
        raise ctx.error(str(err), dotted) from None


def _sensors(section: dict[str, Any], req_sigma: float, ctx: ErrorContext,
             ) -> dict[str, GivenValue]:
    given: dict[str, GivenValue] = {}
    for term in TERMS:
        group, key = term.id.split(".", 1)
        if key not in section.get(group, {}):
            continue
        raw = section[group][key]
        dotted = f"sensors.{term.id}"
        converted = _quantity(raw, dotted)
        if converted.value < 0:
            raise ctx.error(f"expected a non-negative value (a tolerance is a magnitude), "
                            f"got {show_value(raw)}", dotted)
        sigma: Sigma = raw.get("sigma", 1) if isinstance(raw, Mapping) else 1
        given[term.id] = GivenValue(
            term_id=term.id, value=converted.value, unit=converted.unit,
            sigma=sigma if sigma == "bound" else float(sigma),
            value_si=converted.value_si,
            value_si_req=to_level(converted.value_si, sigma, req_sigma),
            line=ctx.line(dotted))
    return given


def to_level(value: float, sigma: Sigma, target_sigma: float) -> float:
    """Re-express ``value`` given at level ``sigma`` at ``target_sigma``.

    A k-σ value is k·σ, so at level t it is value·t/k; a uniform bound ±a has
    1σ = a/√3 (docs/model.md, "Units"), hence value·t/√3.
    """
    one_sigma = value / math.sqrt(3.0) if sigma == "bound" else value / float(sigma)
    return one_sigma * target_sigma


def _positive(converted: Converted, dotted: str, ctx: ErrorContext) -> float:
    if not converted.value_si > 0:
        shown = f"{converted.value:g} {converted.unit}".strip()
        raise ctx.error(f"expected a positive value, got {shown!r}", dotted)
    return converted.value_si
