"""The spec's ``allocation`` section: which terms are free, fixed, weighted, bounded; scenarios.

::

    allocation:
      free: [gyro.*, accel.bias_repeatability]    # default: the 11 and the optional terms given
      fixed: {accel.quantization: 1e-4 m/s}       # or a list of ids: held at the sensors' value
      weights: {gyro.random_walk: 2}              # default 1; larger = looser tolerance
      bounds: {gyro.bias_repeatability: {min: 0.003 deg/h, max: 0.1 deg/h}}
      objective: balanced                         # or reciprocal-cost
      scenarios:                                  # more operating points, same tolerances
        - {site: {latitude: 5 deg}}
        - {site: {latitude: 62 deg}, alignment: {time: 10 min}}

Rules. A term is *free* when ``free`` names it (default: the paper's 11 and every
optional term the spec gives) and ``fixed`` does not; a term that is neither is held at
its ``sensors`` value (zero if not given), as in
the direct budget. Globs (``*``, ``?``, ``[…]``, matched with :mod:`fnmatch`) select
term ids; in ``weights`` and ``bounds`` a glob applies to the free terms it matches,
an exact id wins over a glob, and an exact id that is not free is an error. Values
(``fixed``, ``min``, ``max``) are quantities of the term's dimension, strings or
``{value, unit, sigma}`` mappings, at 1σ unless ``sigma`` says otherwise; like the
sensor values they are converted to the requirement's statistical level. A scenario
overrides keys of ``site`` and ``alignment`` (the rest is inherited from the spec,
including an explicit ``site.gravity``); the spec itself is the first scenario.

Every problem is an :class:`~gyroreq.errors.InputError` naming the file, the line
and the dotted field (``allocation.bounds.gyro.bias_repeatability.min``).
"""

from __future__ import annotations

import copy
import difflib
import fnmatch
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from gyroreq.errors import InputError, show_value
from gyroreq.inputs.spec import Spec, load_spec, to_level
from gyroreq.inputs.units import convert, parse_fraction
from gyroreq.inputs.yamlio import shown_field
from gyroreq.model import OperatingPoint
from gyroreq.terms import TERM_BY_ID, TERM_IDS

SECTION = "allocation"
_GLOB_CHARS = set("*?[")


@dataclass(frozen=True)
class Scenario:
    """One operating point the tolerances must satisfy; ``field`` is its place in the spec."""

    name: str
    op: OperatingPoint
    field: str | None = None


@dataclass(frozen=True)
class AllocationSpec:
    """The parsed ``allocation`` section, all values in SI at the requirement's level.

    ``free`` lists the optimised terms (TERMS order); ``held`` maps every other term
    to the value it is held at and ``held_source`` says where that value came from
    (``"allocation"``: ``fixed`` gave it, ``"sensors"``: the sensor value, ``"not
    given"``: zero); ``weights`` (free terms, default 1), ``lower``/``upper`` (free
    terms that have them); ``units`` the unit the section wrote for a term (for
    display when the sensor has none); ``scenarios`` starts with the spec's own.
    """

    free: tuple[str, ...]
    held: dict[str, float]
    held_source: dict[str, str]
    weights: dict[str, float]
    lower: dict[str, float]
    upper: dict[str, float]
    units: dict[str, str]
    objective: str
    scenarios: tuple[Scenario, ...]
    warnings: list[str] = field(default_factory=list)
    margin: float = 0.0
    """A reserve held back from the requirement: the tolerances meet (1 − margin)·target."""


def parse_allocation(spec: Spec) -> AllocationSpec:
    """Parse and validate ``spec.raw['allocation']`` (absent: the spec's active terms free, balanced)."""
    section = spec.raw.get(SECTION) or {}
    where = _Where(spec)
    free_set = set(spec.active_term_ids) if "free" not in section else \
        _select_list(section["free"], f"{SECTION}.free", where) & _selectable(spec, section["free"])
    literal_free = {p for p in section.get("free", []) if isinstance(p, str) and not _is_glob(p)}
    held, held_source, units = _fixed(section.get("fixed"), spec, where, literal_free)
    free = tuple(tid for tid in TERM_IDS if tid in free_set and tid not in held)
    active = set(spec.active_term_ids)
    for tid in TERM_IDS:
        if tid not in free and tid not in held and tid in active:
            given = spec.sensors.get(tid)
            held[tid] = given.value_si_req if given else 0.0
            held_source[tid] = "sensors" if given else "not given"
    weights = {tid: 1.0 for tid in free}
    for tid, weight, dotted in _per_term(section.get("weights"), "weights", free, where):
        if not (isinstance(weight, (int, float)) and not isinstance(weight, bool)
                and math.isfinite(weight) and weight > 0):
            raise where.error(f"expected a finite positive number, got {show_value(weight, 80)}", dotted)
        weights[tid] = float(weight)
    lower, upper = _bounds(section.get("bounds"), free, spec, where, units)
    scenarios = (Scenario("base", spec.op), *_scenarios(section.get("scenarios") or [], spec, where))
    return AllocationSpec(free=free, held=held, held_source=held_source, weights=weights,
                          lower=lower, upper=upper, units=units,
                          objective=section.get("objective", "balanced"),
                          scenarios=scenarios, warnings=where.warnings, margin=_margin(section, where))


def _margin(section: dict[str, Any], where: _Where) -> float:
    if "margin" not in section:
        return 0.0
    try:
        return parse_fraction(section["margin"])
    except ValueError as err:
        raise where.error(str(err), f"{SECTION}.margin") from None


# --------------------------------------------------------------------------- locations

class _Where:
    """The file and lines of the spec, for errors pointing into the allocation section."""

    def __init__(self, spec: Spec) -> None:
        self.file = spec.file
        self.lines = spec.lines
        self.warnings: list[str] = []

    def line(self, dotted: str) -> int | None:
        while dotted:
            if dotted in self.lines:
                return self.lines[dotted]
            cut = max(dotted.rfind("."), dotted.rfind("["))
            dotted = dotted[:cut] if cut > 0 else ""
        return None

    def error(self, message: str, dotted: str) -> InputError:
        return InputError(message, file=self.file, field=shown_field(dotted), line=self.line(dotted))


# --------------------------------------------------------------------------- term ids

def _is_glob(pattern: str) -> bool:
    return bool(_GLOB_CHARS & set(pattern))


def resolve_ids(pattern: str, dotted: str, where: _Where) -> list[str]:
    """The term ids ``pattern`` names (an id or a glob), or an error naming ``dotted``."""
    if not isinstance(pattern, str):
        raise where.error(f"expected a term id such as 'gyro.random_walk', got {show_value(pattern, 80)}",
                          dotted)
    if _is_glob(pattern):
        matched = [tid for tid in TERM_IDS if fnmatch.fnmatchcase(tid, pattern)]
        if not matched:
            raise where.error(f"{show_value(pattern, 80)} matches no term id; ids are group.name, e.g. "
                              f"'gyro.*' or 'accel.bias_repeatability'", dotted)
        return matched
    if pattern not in TERM_BY_ID:
        close = difflib.get_close_matches(pattern, TERM_IDS, n=1, cutoff=0.6)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise where.error(f"unknown term id {show_value(pattern, 80)}{hint}; expected one of: "
                          + ", ".join(TERM_IDS), dotted)
    return [pattern]


def _select_list(items: object, dotted: str, where: _Where) -> set[str]:
    if not isinstance(items, list):
        raise where.error(f"expected a list of term ids or globs, got {show_value(items, 80)}", dotted)
    out: set[str] = set()
    for i, pattern in enumerate(items):
        out.update(resolve_ids(pattern, f"{dotted}[{i}]", where))
    return out


def _selectable(spec: Spec, patterns: object) -> set[str]:
    """The terms ``allocation.free`` may free: the spec's active terms, and optional terms
    it names by exact id (a glob such as ``gyro.*`` frees only the active ones)."""
    named = {p for p in patterns if isinstance(p, str) and not _is_glob(p)} if isinstance(patterns, list) \
        else set()
    return set(spec.active_term_ids) | (named & set(TERM_IDS))


def _per_term(mapping: object, key: str, free: tuple[str, ...], where: _Where,
              ) -> list[tuple[str, Any, str]]:
    """(term, value, dotted field) for a ``{id-or-glob: value}`` mapping over free terms.

    Globs first (in order), exact ids after, so an exact id wins; a glob skips terms
    that are not free, an exact id that is not free is an error.
    """
    if mapping is None:
        return []
    dotted_section = f"{SECTION}.{key}"
    if not isinstance(mapping, Mapping):
        raise where.error(f"expected a mapping of term ids to values, got {show_value(mapping, 80)}",
                          dotted_section)
    globs, exact = [], []
    for pattern, value in mapping.items():
        dotted = f"{dotted_section}.{pattern}"
        ids = resolve_ids(pattern, dotted, where)
        if _is_glob(pattern):
            globs += [(tid, value, dotted) for tid in ids if tid in free]
        else:
            if ids[0] not in free:
                raise where.error(f"{ids[0]} is not free (fixed or not in allocation.free): "
                                  f"its {key} would have no effect", dotted)
            exact.append((ids[0], value, dotted))
    return globs + exact


# --------------------------------------------------------------------------- values

def quantity_si(value: object, term_id: str, dotted: str, req_sigma: float,
                where: _Where) -> tuple[float, str]:
    """A term value (string, number for ratios, or ``{value, unit, sigma}``) in SI at the
    requirement's level, and its unit as written. Errors name ``dotted``."""
    term = TERM_BY_ID[term_id]
    sigma: object = 1
    if isinstance(value, Mapping):
        if "value" not in value:
            raise where.error("expected a mapping with 'value' (and 'unit', 'sigma')", dotted)
        sigma = value.get("sigma", 1)
        number, unit = value["value"], value.get("unit", "")
        value = f"{number!r} {unit}" if unit or term.dimension else number
    if sigma != "bound" and not (isinstance(sigma, (int, float)) and sigma in (1, 2, 3)):
        raise where.error(f"expected sigma 1, 2, 3 or 'bound', got {show_value(sigma, 80)}", dotted)
    try:
        converted = convert(value, term.dimension, field=dotted)
    except InputError as err:
        message = err.message if term_id in dotted else f"for {term_id}: {err.message}"
        raise where.error(message, dotted) from None
    if converted.value < 0:
        raise where.error(f"expected a non-negative value (a tolerance is a magnitude), "
                          f"got {show_value(value, 80)}", dotted)
    return to_level(converted.value_si, sigma, req_sigma), converted.unit


def _fixed(section: object, spec: Spec, where: _Where, literal_free: set[str],
           ) -> tuple[dict[str, float], dict[str, str], dict[str, str]]:
    held: dict[str, float] = {}
    source: dict[str, str] = {}
    units: dict[str, str] = {}
    dotted_section = f"{SECTION}.fixed"
    if section is None:
        return held, source, units
    if isinstance(section, list):
        entries = [(p, None, f"{dotted_section}[{i}]") for i, p in enumerate(section)]
    elif isinstance(section, Mapping):
        entries = [(p, v, f"{dotted_section}.{p}") for p, v in section.items()]
    else:
        raise where.error(f"expected a list of term ids or a mapping of ids to values, got "
                          f"{show_value(section, 80)}", dotted_section)
    for pattern, value, dotted in entries:
        ids = resolve_ids(pattern, dotted, where)
        if not _is_glob(pattern) and pattern in literal_free:
            raise where.error(f"{pattern} is both free (allocation.free) and fixed", dotted)
        for tid in ids:
            if value is None:
                given = spec.sensors.get(tid)
                if given is None:
                    raise where.error(f"{tid} has no value in sensors to be held at; give one "
                                      f"(fixed: {{{tid}: VALUE}})", dotted)
                held[tid], source[tid] = given.value_si_req, "sensors"
            else:
                held[tid], units[tid] = quantity_si(value, tid, dotted, spec.sigma, where)
                source[tid] = "allocation"
    return held, source, units


def _bounds(section: object, free: tuple[str, ...], spec: Spec, where: _Where,
            units: dict[str, str]) -> tuple[dict[str, float], dict[str, float]]:
    lower: dict[str, float] = {}
    upper: dict[str, float] = {}
    for tid, bound, dotted in _per_term(section, "bounds", free, where):
        if not isinstance(bound, Mapping) or not bound or set(bound) - {"min", "max"}:
            raise where.error(f"expected {{min: VALUE, max: VALUE}} (either or both), got "
                              f"{show_value(bound, 80)}", dotted)
        lo = hi = None
        if "min" in bound:
            lo, units[tid] = quantity_si(bound["min"], tid, f"{dotted}.min", spec.sigma, where)
            lower[tid] = lo
        if "max" in bound:
            hi, units[tid] = quantity_si(bound["max"], tid, f"{dotted}.max", spec.sigma, where)
            if hi <= 0:
                raise where.error(f"expected a positive ceiling, got {show_value(bound['max'], 80)}",
                                  f"{dotted}.max")
            upper[tid] = hi
        if lo is not None and hi is not None and lo > hi:
            raise where.error(f"min ({bound['min']}) is above max ({bound['max']})", dotted)
    return lower, upper


# --------------------------------------------------------------------------- scenarios

OVERRIDABLE = ("site", "alignment")
"""The sections a scenario may override (the operating point's keys)."""


def _scenarios(items: object, spec: Spec, where: _Where) -> list[Scenario]:
    if not isinstance(items, list):
        raise where.error(f"expected a list of scenarios, got {show_value(items, 80)}",
                          f"{SECTION}.scenarios")
    out = []
    for k, item in enumerate(items):
        dotted = f"{SECTION}.scenarios[{k}]"
        if not isinstance(item, Mapping) or set(item) - {"name", *OVERRIDABLE}:
            raise where.error("expected a mapping with site and/or alignment (and an optional "
                              "name)", dotted)
        out.append(scenario(spec, item, dotted, where))
    return out


def scenario(spec: Spec, overrides: Mapping[str, Any], dotted: str,
             where: _Where | None = None) -> Scenario:
    """The spec with ``site``/``alignment`` keys replaced by ``overrides``, re-validated.

    A problem in an overridden value is reported at ``dotted`` (e.g.
    ``allocation.scenarios[1].site.latitude``).
    """
    where = where or _Where(spec)
    merged = copy.deepcopy({k: v for k, v in spec.raw.items() if k != SECTION})
    for section in OVERRIDABLE:
        merged[section] = {**merged.get(section, {}), **(overrides.get(section) or {})}
    name = overrides.get("name") or describe_overrides(overrides)
    try:
        loaded = load_spec(merged, file=dotted)
    except InputError as err:
        inner = err.field or ""
        section, _, key = inner.partition(".")
        if section in OVERRIDABLE and key.split(".")[0] in (overrides.get(section) or {}):
            raise where.error(err.message, f"{dotted}.{inner}") from None
        raise where.error(f"in this scenario, {inner or 'the spec'}: {err.message}", dotted) \
            from None
    where.warnings += [f"{name}: {w}" for w in loaded.warnings]
    return Scenario(name=str(name), op=loaded.op, field=dotted)


def describe_overrides(overrides: Mapping[str, Any]) -> str:
    """``"latitude 62 deg, time 10 min"`` for a scenario without a name."""
    parts = []
    for section in OVERRIDABLE:
        for key, value in (overrides.get(section) or {}).items():
            if isinstance(value, Mapping):
                value = f"{value.get('value')} {value.get('unit', '')}".strip()
            parts.append(f"{key} {value}")
    return ", ".join(parts) or "same as the spec"
