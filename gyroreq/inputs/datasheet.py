"""Vendor datasheets: YAML → schema validation → conventions → the model's terms in SI.

A datasheet file records what a vendor published, value by value, with its source.
Each term keeps the datasheet's own wording (``as_published``), its statistical level
(``sigma``: 1, 2, 3, ``bound``, or ``max``/``typ``/``unstated``, which mean nothing
statistically until the datasheet's ``sigma_map`` says what they stand for) and,
where a figure is ambiguous, its ``kind`` (:mod:`gyroreq.inputs.conventions`: an Allan
minimum is not the IEEE B coefficient; a one-sided density is not the ARW).

Conversion of one value, in this order: unit → SI (pint, dimension checked) →
× the kind's factor (to the model's term) → from its level to the level asked for
(:func:`gyroreq.inputs.spec.to_level`). Terms a datasheet does not state stay absent; they
are never filled in. Errors are one-line :class:`~gyroreq.errors.InputError`\\ s
naming the file, the line and the field, like a spec's.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

from gyroreq.errors import InputError, show_value
from gyroreq.inputs.conventions import DECLARED_LEVELS, Convention, convention
from gyroreq.inputs.schema import (
    DATASHEET_FORMAT_VERSION,
    DATASHEET_QUANTITY_FIELDS,
    datasheet_schema,
)
from gyroreq.inputs.spec import (
    ErrorContext,
    Sigma,
    convert_quantity,
    refuse_other_document,
    schema_validator,
    to_level,
    validate_structure,
)
from gyroreq.inputs.units import parse_unit
from gyroreq.inputs.yamlio import load_source
from gyroreq.terms import TERM_BY_ID, TERMS

if TYPE_CHECKING:
    from gyroreq.inputs.spec import Spec

Group = Literal["gyro", "accel"]

GROUPS_OF_KIND: dict[str, tuple[Group, ...]] = {
    "imu": ("gyro", "accel"),
    "gyro": ("gyro",),
    "accelerometer": ("accel",),
}
"""Which sensor groups a datasheet of each ``kind`` may state."""

EXAMPLES: dict[str, str] = {
    "gyroreq_datasheet": f"gyroreq_datasheet: {DATASHEET_FORMAT_VERSION}",
    "vendor": "vendor: Analog Devices",
    "model": "model: ADIS16495-1",
    "kind": "kind: imu",
    "technology": "technology: MEMS",
    "grade": "grade: tactical",
    "source": "source: {title: ..., url: ..., revision: ..., date: ...}",
    "sensors": "sensors: {gyro: {in_run_bias: {value: 0.8, unit: deg/h, ...}}}",
}
"""Example values shown in messages about a missing key."""


# --------------------------------------------------------------------------- results

@dataclass(frozen=True)
class Source:
    """Where the values come from: the vendor document, and a secondary page if read there."""

    title: str
    url: str
    revision: str
    date: str
    via_title: str | None = None
    via_url: str | None = None
    via_note: str | None = None


@dataclass(frozen=True)
class FitProvenance:
    """Where a fitted value (``statistic: fitted``) comes from: its interval, τ range, record."""

    interval: tuple[float, float]
    """Low and high of the fitted value, in the value's unit (not SI)."""
    confidence: float
    tau_range_s: tuple[float, float]
    record_s: float
    samples: int | None = None
    log: str | None = None
    method: str | None = None

    def describe(self, unit: str) -> str:
        lo, hi = self.interval
        text = (f"fitted to a measured Allan deviation: {self.confidence:.1%} interval "
                f"{lo:.4g}–{hi:.4g} {unit}, τ {self.tau_range_s[0]:.4g}–{self.tau_range_s[1]:.4g} s, "
                f"record {self.record_s:.4g} s")
        if self.samples is not None:
            text += f" ({self.samples} samples)"
        if self.log is not None:
            text += f", log {self.log}"
        return text


@dataclass(frozen=True)
class DatasheetValue:
    """One published term, as published and converted.

    ``value``/``unit``/``as_published``/``sigma``/``kind`` are the datasheet's (``kind``
    resolved to its default where the term has one); ``level`` is the numeric level
    the value is held at (``sigma`` itself, or what ``sigma_map`` maps it to);
    ``value_si`` is the published number in SI and ``term_si = value_si × factor`` the
    model's term at ``level``.
    """

    term_id: str
    value: float
    unit: str
    as_published: str
    sigma: int | str
    level: Sigma
    kind: str | None
    factor: float
    value_si: float
    term_si: float
    assumption: str | None = None
    tau_s: float | None = None
    band_hz: tuple[float, float] | None = None
    line: int | None = None
    statistic: str | None = None
    evidence: str | None = None
    condition: str | None = None
    fit: FitProvenance | None = None

    def at_level(self, sigma: float) -> float:
        """The model's term in SI at statistical level ``sigma`` (1, 2 or 3)."""
        return to_level(self.term_si, self.level, sigma)

    @property
    def convention(self) -> Convention | None:
        return convention(self.term_id, self.kind)

    @property
    def declared_level(self) -> bool:
        """Whether the level came from the datasheet's ``sigma_map`` (max, typ, unstated)."""
        return self.sigma in DECLARED_LEVELS


@dataclass(frozen=True)
class OtherValue:
    """A published parameter that is not one of the 11 terms: recorded, not assessed."""

    name: str
    as_published: str
    value: float | None = None
    unit: str | None = None
    value_si: float | None = None
    si_unit: str | None = None
    note: str | None = None


@dataclass(frozen=True)
class MaskTermRecord:
    """One term of a fitted datasheet's ``mask``: fitted (or its upper limit) against the
    tolerance, in ``unit``; and in SI."""

    term_id: str
    coefficient: str
    tolerance: float
    unit: str
    verdict: str
    tolerance_si: float
    fitted: float | None = None
    upper_limit: float | None = None
    axis: str | None = None


@dataclass(frozen=True)
class MaskRecord:
    """A fitted datasheet's verdict against a spec's Allan-deviation mask
    (``gyroreq allan --mask SPEC``)."""

    spec: str
    verdict: str
    terms: dict[str, MaskTermRecord]
    statement: str | None = None
    spec_name: str | None = None
    basis: str | None = None
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class Datasheet:
    """A validated datasheet. ``values`` holds only the terms it states."""

    file: str | None
    vendor: str
    model: str
    kind: str
    technology: str
    grade: str
    source: Source
    values: dict[str, DatasheetValue]
    accel_technology: str | None = None
    notes: str | None = None
    sigma_map: dict[str, Sigma] = field(default_factory=dict)
    other: list[OtherValue] = field(default_factory=list)
    lines: dict[str, int] = field(default_factory=dict, repr=False)
    warnings: list[str] = field(default_factory=list)
    mask: MaskRecord | None = None

    @property
    def name(self) -> str:
        return f"{self.vendor} {self.model}"

    @property
    def groups(self) -> tuple[Group, ...]:
        """The sensor groups this datasheet covers (``gyro``, ``accel`` or both)."""
        return GROUPS_OF_KIND[self.kind]


# --------------------------------------------------------------------------- loading

def load_datasheet(source: str | os.PathLike[str] | Mapping[str, Any] | Datasheet, *,
                   file: str | None = None) -> Datasheet:
    """Load, validate and convert a datasheet (a YAML path, a parsed mapping, or as is).

    Raises :class:`InputError` (one line: file, line, dotted field, what was expected).
    """
    if isinstance(source, Datasheet):
        return source
    raw, lines, file = load_source(source, file=file, what="datasheet")
    refuse_other_document(raw, file, expected="datasheet")
    ctx = ErrorContext(file, lines, quantity_fields=DATASHEET_QUANTITY_FIELDS,
                       examples=EXAMPLES, version_key="gyroreq_datasheet",
                       version=DATASHEET_FORMAT_VERSION, document="datasheet")
    validate_structure(raw, ctx, schema_validator(datasheet_schema))
    try:
        return _build(raw, ctx)
    except InputError as err:
        raise ctx.locate(err) if err.file is None else err from None


def _build(raw: dict[str, Any], ctx: ErrorContext) -> Datasheet:
    sigma_map: dict[str, Sigma] = {k: _numeric(v) for k, v in raw.get("sigma_map", {}).items()}
    groups = GROUPS_OF_KIND[raw["kind"]]
    sensors = raw["sensors"]
    for group in sensors:
        if group not in groups and sensors[group]:
            raise ctx.error(f"a datasheet of kind '{raw['kind']}' states no {group} terms "
                            f"(kind imu covers both)", f"sensors.{group}")
    values: dict[str, DatasheetValue] = {}
    for term in TERMS:
        group, key = term.id.split(".", 1)
        if key in sensors.get(group, {}):
            values[term.id] = _value(term.id, sensors[group][key], sigma_map, ctx)
    if not values:
        raise ctx.error("states none of the 11 error terms; expected at least one "
                        "(a term the datasheet does not state is left out)", "sensors")
    src = raw["source"]
    via = src.get("via", {})
    source = Source(title=src["title"], url=src["url"], revision=src["revision"],
                    date=src["date"], via_title=via.get("title"), via_url=via.get("url"),
                    via_note=via.get("note"))
    other = [_other(item, f"other[{i}]") for i, item in enumerate(raw.get("other", []))]
    warnings = density_cross_check(values.get("gyro.random_walk"), other, ctx.file)
    mask = _mask(raw["mask"], groups, ctx) if "mask" in raw else None
    return Datasheet(file=ctx.file, vendor=raw["vendor"], model=raw["model"], kind=raw["kind"],
                     technology=raw["technology"], accel_technology=raw.get("accel_technology"),
                     grade=raw["grade"], source=source, values=values, notes=raw.get("notes"),
                     sigma_map=sigma_map, other=other, lines=ctx.lines, warnings=warnings,
                     mask=mask)


def _mask(raw: dict[str, Any], groups: tuple[Group, ...], ctx: ErrorContext) -> MaskRecord:
    """The ``mask`` field, its verdicts checked against its numbers: a term whose fitted value
    is above its tolerance is not met, below it met; one not detected is met only with its
    upper limit at or below the tolerance; the whole is not met when a term is not, met when
    every term is, else not assessed. (Values equal as written may go either way: they were
    compared before rounding.)"""
    terms: dict[str, MaskTermRecord] = {}
    for term_id, item in raw["terms"].items():
        dotted = f"mask.terms.{term_id}"
        term = TERM_BY_ID.get(term_id)
        if term is None or term.id.split(".", 1)[0] not in groups:
            raise ctx.error(f"expected a term id of this datasheet's sensors (e.g. "
                            f"{groups[0]}.random_walk), got {show_value(term_id)}", dotted)
        tolerance = convert_quantity({"value": item["tolerance"], "unit": item["unit"]},
                                     term.dimension, field=f"{dotted}.unit")
        fitted, upper = item.get("fitted"), item.get("upper_limit")
        if (fitted is None) == (upper is None):
            raise ctx.error("expected either 'fitted' or 'upper_limit' (not detected)", dotted)
        value, limit = (fitted if fitted is not None else upper), item["tolerance"]
        allowed = ({"met", "not_met"} if fitted is not None else {"met", "not_assessed"})
        if value > limit:
            allowed -= {"met"}
        elif value < limit:
            allowed -= {"not_met", "not_assessed"}
        if item["verdict"] not in allowed:
            what = "fitted" if fitted is not None else "upper limit"
            raise ctx.error(f"verdict {item['verdict']!r} contradicts its numbers ({what} "
                            f"{value:g} against the tolerance {limit:g} {item['unit']}); "
                            f"expected {' or '.join(sorted(allowed))}", f"{dotted}.verdict")
        terms[term_id] = MaskTermRecord(
            term_id=term_id, coefficient=item["coefficient"], tolerance=float(limit),
            unit=item["unit"], verdict=item["verdict"], tolerance_si=tolerance.value_si,
            fitted=None if fitted is None else float(fitted),
            upper_limit=None if upper is None else float(upper), axis=item.get("axis"))
    verdicts = [t.verdict for t in terms.values()]
    overall = ("not_met" if "not_met" in verdicts else
               "met" if verdicts and all(v == "met" for v in verdicts) else "not_assessed")
    if raw["verdict"] != overall:
        raise ctx.error(f"verdict {raw['verdict']!r} contradicts its terms; expected {overall!r}",
                        "mask.verdict")
    return MaskRecord(spec=raw["spec"], verdict=raw["verdict"], terms=terms,
                      statement=raw.get("statement"), spec_name=raw.get("spec_name"),
                      basis=raw.get("basis"), notes=tuple(raw.get("notes", ())))


def _numeric(level: int | str) -> Sigma:
    return "bound" if level == "bound" else float(level)


STATISTIC_LEVELS: dict[str, Sigma | str] = {
    "1sigma": 1.0,
    "typ": "typ",                   # what the sheet's sigma_map says a typical value is
    "min_max_3sigma": 3.0,          # limits stated as ±3σ
    "limit": "bound",               # '<', '≤': a bound ±a, read as uniform (1σ = a/√3)
    "rms_over_temperature": 1.0,    # an RMS of the variation: its 1σ
    "fitted": 1.0,                  # fitted to a measured Allan deviation
}
"""The statistical level of each way a datasheet states a value (``statistic``)."""


def _value(term_id: str, raw: dict[str, Any], sigma_map: dict[str, Sigma],
           ctx: ErrorContext) -> DatasheetValue:
    dotted = f"sensors.{term_id}"
    term = TERM_BY_ID[term_id]
    assumption = raw.get("assumption")
    if isinstance(raw.get("value"), dict):  # per axis: the worst axis, since any may be the one
        axes = raw["value"]
        if not axes:
            raise ctx.error("expected a number or per-axis values such as {x: 0.8, y: 0.9, z: 1.1}, "
                            "got an empty mapping {}", f"{dotted}.value")
        worst = max(axes, key=lambda a: axes[a])
        raw = {**raw, "value": axes[worst]}
        listed = ", ".join(f"{a}: {v:g}" for a, v in axes.items())
        note = f"per-axis values {listed}: the worst ({worst}) is used"
        assumption = f"{assumption} {note}" if assumption else note
    if "statistic" in raw and "sigma" in raw:
        raise ctx.error("give either sigma or statistic, not both", f"{dotted}.statistic")
    converted = convert_quantity(raw, term.dimension, field=f"{dotted}.unit")
    kind = raw.get("kind")
    conv = convention(term_id, kind)
    kind = conv.kind if conv is not None else None
    tau = _extra_time(raw, "tau", conv, dotted, ctx)
    band = _band(raw, kind, dotted, ctx)
    sigma = raw.get("sigma", 1)
    if "statistic" in raw:
        mapped = STATISTIC_LEVELS[raw["statistic"]]
        sigma = mapped if isinstance(mapped, str) else int(mapped)
    if sigma in DECLARED_LEVELS:
        if sigma not in sigma_map:
            raise ctx.error(f"'{sigma}' is not a statistical level: declare what it stands for "
                            f"in this datasheet, e.g. sigma_map: {{{sigma}: 3}} (1, 2, 3 or "
                            f"bound)", f"{dotted}.sigma")
        level = sigma_map[sigma]
    else:
        level = _numeric(sigma)
    factor = conv.factor if conv is not None else 1.0
    return DatasheetValue(
        term_id=term_id, value=converted.value, unit=converted.unit,
        as_published=raw["as_published"], sigma=sigma, level=level, kind=kind, factor=factor,
        value_si=converted.value_si, term_si=converted.value_si * factor,
        assumption=assumption, tau_s=tau, band_hz=band, line=ctx.line(dotted),
        statistic=raw.get("statistic"), evidence=raw.get("evidence"), condition=raw.get("condition"),
        fit=_fit(raw, converted.value, dotted, ctx))


def _fit(raw: dict[str, Any], value: float, dotted: str, ctx: ErrorContext) -> FitProvenance | None:
    """The ``fit`` provenance, which a fitted value must carry and no other value may."""
    fitted = raw.get("statistic") == "fitted"
    if "fit" not in raw:
        if fitted:
            raise ctx.error("a fitted value needs its provenance: fit: {interval: [low, high], "
                            "confidence: 0.683, tau_range: ['0.1 s', '1000 s'], record: '3 h'}",
                            f"{dotted}.fit")
        return None
    if not fitted:
        raise ctx.error("'fit' describes a fitted value: give statistic: fitted with it",
                        f"{dotted}.fit")
    fit = raw["fit"]
    lo, hi = (float(v) for v in fit["interval"])
    if not lo <= value <= hi:
        raise ctx.error(f"expected low <= value <= high, got [{lo:g}, {hi:g}] for the value "
                        f"{value:g}", f"{dotted}.fit.interval")
    taus = tuple(_seconds(t, f"{dotted}.fit.tau_range", ctx) for t in fit["tau_range"])
    if not 0 < taus[0] < taus[1]:
        raise ctx.error("expected 0 < shortest < longest averaging time", f"{dotted}.fit.tau_range")
    record = _seconds(fit["record"], f"{dotted}.fit.record", ctx)
    if record < taus[1]:
        raise ctx.error(f"the record ({record:g} s) is shorter than the longest averaging time "
                        f"({taus[1]:g} s)", f"{dotted}.fit.record")
    return FitProvenance(interval=(lo, hi), confidence=float(fit["confidence"]),
                         tau_range_s=(taus[0], taus[1]), record_s=record,
                         samples=fit.get("samples"), log=fit.get("log"), method=fit.get("method"))


def _seconds(text: Any, dotted: str, ctx: ErrorContext) -> float:
    return convert_quantity(text, "[time]", field=dotted, example="100 s").value_si


def _extra_time(raw: dict[str, Any], key: str, conv: Convention | None, dotted: str,
                ctx: ErrorContext) -> float | None:
    needed = conv.kind if conv is not None and key in conv.needs else None
    if key not in raw:
        if needed:
            raise ctx.error(f"kind '{needed}' needs '{key}' (the averaging time, e.g. "
                            f"{key}: 100 s)", dotted)
        return None
    if not needed:
        raise ctx.error(f"'{key}' applies only to kind 'average_std'", f"{dotted}.{key}")
    seconds = convert_quantity(raw[key], "[time]", field=f"{dotted}.{key}", example="100 s")
    if not seconds.value_si > 0:
        raise ctx.error(f"expected a positive time, got {show_value(raw[key], 80)}", f"{dotted}.{key}")
    return seconds.value_si


def _band(raw: dict[str, Any], kind: str | None, dotted: str,
          ctx: ErrorContext) -> tuple[float, float] | None:
    if "band" not in raw:
        return None
    if kind is None or not kind.startswith("density"):
        raise ctx.error("'band' applies only to a noise density (kind density_one_sided or "
                        "density_two_sided)", f"{dotted}.band")
    low, high = (convert_quantity(f, "1 / [time]", field=f"{dotted}.band", example="10 Hz")
                 .value_si for f in raw["band"])
    if not 0 <= low < high:
        raise ctx.error(f"expected a band [low, high] with 0 <= low < high, got "
                        f"{show_value(raw['band'], 80)}",
                        f"{dotted}.band")
    return (low, high)


def _other(item: dict[str, Any], dotted: str) -> OtherValue:
    value, unit = item.get("value"), item.get("unit")
    si = si_unit = None
    if value is not None and unit:
        try:
            base = (float(value) * parse_unit(unit)).to_base_units()
        except ValueError as exc:
            raise InputError(str(exc), field=f"{dotted}.unit") from None
        si, si_unit = float(base.magnitude), f"{base.units:~}"
    return OtherValue(name=item["name"], as_published=item["as_published"], value=value,
                      unit=unit, value_si=si, si_unit=si_unit, note=item.get("note"))


DENSITY_TOLERANCE = 0.10
"""How far an angle random walk and a rate-noise density of the same sheet may disagree."""


def density_cross_check(arw: DatasheetValue | None, other: list[OtherValue],
                        file: str | None) -> list[str]:
    """Warnings where a sheet gives both an ARW and a rate-noise density that differ > 10 %.

    A white rate-noise density of two-sided amplitude D (rad/s/√Hz) is the ARW N = D
    (rad/√s; 1 deg/√h = 60 deg/h/√Hz); a one-sided density is √2·N. Both readings are
    reported, since vendors rarely say which (docs/model.md, "Units").
    """
    if arw is None:
        return []
    out = []
    for item in other:
        if item.value_si is None or item.si_unit not in ("rad / s ** 0.5", "rad/s**0.5"):
            continue
        n = arw.term_si
        ratio = item.value_si / n if n > 0 else float("inf")
        if abs(ratio - 1) > DENSITY_TOLERANCE and abs(ratio / 2**0.5 - 1) > DENSITY_TOLERANCE:
            out.append(f"{file or '<datasheet>'}: other: '{item.name}' ({item.as_published}) is "
                       f"{ratio:.3g}× the angle random walk as a two-sided density and "
                       f"{ratio / 2**0.5:.3g}× as a one-sided one: more than 10 % apart either way")
    return out


def spec_with_datasheet(spec: Spec, sheet: Datasheet) -> Spec:
    """``spec`` with one unit's datasheet merged in (``report --sensors``): the sheet supplies
    every group it covers (:func:`spec_with_datasheets`)."""
    return spec_with_datasheets(spec, gyro=sheet if "gyro" in sheet.groups else None,
                                accel=sheet if "accel" in sheet.groups else None)


def spec_with_datasheets(spec: Spec, *, gyro: Datasheet | None = None,
                         accel: Datasheet | None = None, name: str | None = None) -> Spec:
    """``spec`` with the gyro terms of ``gyro`` and the accelerometer terms of ``accel`` in place
    of its own, term by term (``report --sensors``, ``--gyro``, ``--accel``).

    A term a sheet states replaces the spec's value (or fills in one the spec leaves out); a
    term it does not state keeps the spec's value. Each published term enters at the sheet's
    statistical level (its ``sigma``, ``statistic`` or what ``sigma_map`` maps it to) after its
    convention's factor, converted to the requirement's level like any spec value, and records
    the sheet it came from (:attr:`~gyroreq.inputs.spec.GivenValue.source`). A term neither
    gives stays absent: with datasheets, it is not covered by the verdict (docs/model.md, "What
    a verdict covers"). ``name`` names the unit (default: the sheet's vendor and model).
    """
    from dataclasses import replace

    from gyroreq.inputs.spec import GivenValue, SensorSource

    by_group: dict[str, Datasheet] = {g: s for g, s in (("gyro", gyro), ("accel", accel))
                                      if s is not None}
    if not by_group:
        return spec
    level = spec.sigma
    sensors = dict(spec.sensors)
    supplied: dict[str, list[str]] = {}
    for term in TERMS:
        sheet = by_group.get(term.group)
        v = None if sheet is None else sheet.values.get(term.id)
        if sheet is None or v is None:
            continue
        sensors[term.id] = GivenValue(term_id=term.id, value=v.value, unit=v.unit, sigma=v.level,
                                      value_si=v.term_si, value_si_req=v.at_level(level),
                                      line=v.line, source=sheet.file or sheet.name)
        supplied.setdefault(term.group, []).append(term.id)
    groups_of: dict[str, list[str]] = {}  # by file: an IMU supplying both groups is one source
    for group, sheet in by_group.items():
        groups_of.setdefault(sheet.file or sheet.name, []).append(group)
    sheets = list({(s.file or s.name): s for s in by_group.values()}.values())
    sources = tuple(SensorSource(file=s.file or s.name, name=s.name,
                                 groups=tuple(groups_of[s.file or s.name])) for s in sheets)
    unit = name or " + ".join(s.name for s in sheets)
    notes = _sheet_notes(by_group) if len(sheets) > 1 else (
        f"Sensor values from the datasheet {sheets[0].file or sheets[0].name}"
        f"{' (' + sheets[0].source.title + ')' if getattr(sheets[0].source, 'title', None) else ''}.")
    return replace(spec, sensors=sensors, name=f"{unit} against {spec.name}", notes=notes,
                   technology=_merged_technology(spec, by_group, supplied),
                   datasheets=spec.datasheets + sources)


def _sheet_notes(by_group: Mapping[str, Datasheet]) -> str:
    """The notes of a report whose gyros and accelerometers come from two datasheets."""
    gyro, accel = by_group["gyro"], by_group["accel"]
    return (f"Gyro values from the datasheet {gyro.file or gyro.name} "
            f"({getattr(gyro.source, 'title', None) or gyro.name}); accelerometer values from the "
            f"datasheet {accel.file or accel.name} "
            f"({getattr(accel.source, 'title', None) or accel.name}).")


def _merged_technology(spec: Spec, by_group: Mapping[str, Datasheet],
                       supplied: Mapping[str, list[str]]) -> dict[str, str]:
    """Per group, the technology its values come from: the sheet's where the sheet supplies
    every given value of the group, the spec's where it supplies none, and where both do only
    a technology the two state alike (a label must not claim one for the other's values)."""
    out: dict[str, str] = {}
    for group in ("gyro", "accel"):
        sheet = by_group.get(group)
        own = spec.technology.get(group)
        theirs = None if sheet is None else datasheet_technology(sheet).get(group)
        from_sheet = set(supplied.get(group, ()))
        from_spec = {tid for tid in spec.sensors
                     if tid.split(".", 1)[0] == group and tid not in from_sheet}
        tech = theirs if from_sheet and not from_spec else own if not from_sheet else \
            (own if own == theirs else None)
        if tech:
            out[group] = tech
    return out


def datasheet_technology(sheet: Datasheet) -> dict[str, str]:
    """``{gyro, accel}``: the technology of a datasheet's gyros and accelerometers (each only
    where the sheet covers that group and says it)."""
    out: dict[str, str] = {}
    if "gyro" in sheet.groups:
        out["gyro"] = sheet.technology
    accel = sheet.technology if sheet.kind == "accelerometer" else sheet.accel_technology
    if "accel" in sheet.groups and accel:
        out["accel"] = accel
    return out
