"""What-if from the command line: ``--set FIELD=VALUE`` applied to a spec before validation.

``FIELD`` is a dotted spec field (``site.latitude``, ``alignment.time``,
``sensors.gyro.bias_repeatability``) or a term id for its sensor value
(``gyro.bias_repeatability`` = ``sensors.gyro.bias_repeatability``). ``VALUE`` is read as a
YAML value with the spec's own reader (so ``'0.005 deg/h'`` is a quantity, ``60`` a number,
``.nan`` is refused), and the overridden spec is validated exactly like the file. A field the
spec format does not have, a path into a list, and a field that only takes a list are input
errors naming the option.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from gyroreq.errors import InputError, show_value
from gyroreq.inputs.schema import spec_schema
from gyroreq.inputs.yamlio import parse_value, shown_field
from gyroreq.terms import TERMS

TERM_GROUPS: frozenset[str] = frozenset(t.group for t in TERMS)
"""A field starting with one of these groups is a term id: the spec's ``sensors`` value."""


@dataclass(frozen=True)
class Override:
    """One ``--set``: the spec field (dotted) and the value to put there."""

    option: str
    path: tuple[str, ...]
    value: object

    @property
    def field(self) -> str:
        return ".".join(self.path)


def parse_override(text: str) -> Override:
    """``FIELD=VALUE`` → :class:`Override` (the field resolved, the value read as YAML)."""
    option = f"--set {shown_field(text)}"
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise InputError(f"expected FIELD=VALUE, e.g. --set site.latitude='60 deg', got {text[:80]!r}",
                         field="--set")
    path = tuple(name.split("."))
    if any(not part for part in path):
        raise InputError(f"expected a dotted field such as alignment.time, got {name[:80]!r}",
                         field=option)
    if path[0] in TERM_GROUPS:
        path = ("sensors", *path)
    return Override(option=option, path=path, value=parse_value(value, option=option))


def apply_overrides(raw: Mapping[str, Any], overrides: Sequence[Override]) -> dict[str, Any]:
    """A deep copy of the parsed spec ``raw`` with every override set (in order)."""
    out = copy.deepcopy(dict(raw))
    schema = spec_schema()
    for o in overrides:
        _check_path(o, schema)
        node: dict[str, Any] = out
        for depth, key in enumerate(o.path[:-1]):
            child = node.get(key)
            if child is None:
                child = node[key] = {}
            if isinstance(child, list):
                raise InputError(f"{'.'.join(o.path[:depth + 1])} is a list: --set changes "
                                 f"single values, not list items", field=o.option)
            if not isinstance(child, dict):
                raise InputError(f"{'.'.join(o.path[:depth + 1])} holds a value, not fields",
                                 field=o.option)
            node = child
        if isinstance(node.get(o.path[-1]), list) and not isinstance(o.value, list):
            raise InputError(f"{o.field} is a list in the spec: --set changes single values",
                             field=o.option)
        node[o.path[-1]] = o.value
    return out


def _check_path(o: Override, schema: dict[str, Any]) -> None:
    """The field exists in the spec format and takes a single value."""
    defs = schema.get("$defs", {})
    node: dict[str, Any] = schema
    for depth, key in enumerate(o.path):
        node = _resolve(node, defs)
        if _only_list(node):
            raise InputError(f"{'.'.join(o.path[:depth])} is a list: --set changes single "
                             f"values", field=o.option)
        child = _property(node, key, defs)
        if child is None:
            known = sorted(_properties(node, defs))
            where = shown_field(".".join(o.path[:depth])) or "the spec"
            hint = f" (expected one of {', '.join(known)})" if known else ""
            raise InputError(f"{where} has no field {show_value(key, 80)}{hint}", field=o.option)
        node = child
    node = _resolve(node, defs)
    if _only_list(node):
        raise InputError(f"{o.field} is a list: --set changes single values", field=o.option)


def _resolve(node: dict[str, Any], defs: dict[str, Any]) -> dict[str, Any]:
    ref = node.get("$ref")
    if isinstance(ref, str) and ref.startswith("#/$defs/"):
        return _resolve(defs[ref.rsplit("/", 1)[1]], defs)
    return node


def _properties(node: dict[str, Any], defs: dict[str, Any]) -> dict[str, Any]:
    props = dict(node.get("properties", {}))
    for variant in node.get("anyOf", []):
        props.update(_resolve(variant, defs).get("properties", {}))
    return props


def _property(node: dict[str, Any], key: str, defs: dict[str, Any]) -> dict[str, Any] | None:
    props = _properties(node, defs)
    if key in props:
        return props[key]
    extra = node.get("additionalProperties")
    return extra if isinstance(extra, dict) else None


def _only_list(node: dict[str, Any]) -> bool:
    variants = node.get("anyOf") or [node]
    return all(v.get("type") == "array" for v in variants)
