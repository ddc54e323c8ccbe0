"""Published values to reproduce: the spec's ``reference`` section, checked row by row.

::

    reference:
      source: Davydov & Dudko (2017), Table 1, column 3
      azimuth_error:
        gyro.bias_repeatability: 4.2 arcmin          # printed value: judged within its rounding
        accel.misalignment: {value: 1, unit: arcsec, bound: upper}   # printed "≤ 1″"

A printed number is *reproduced* when the model's ΔA lies within half a unit of its
last printed digit (4.2′ → ±0.05′); an upper bound when the model's ΔA does not
exceed it. The report shows the published value beside the model's and says which
rows are reproduced; nothing is adjusted to match.

The published values belong to the inputs the spec states (for Table 1: φ = 57°, T = 6 min,
θ = 5°, ψ = 0, the paper's model, the Cyclone-4 sensors). A run whose operating point, model,
reading or sensor values differ from them (``--set site.latitude='60 deg'``, ``--sensors``)
compares nothing: the report names the fields that differ instead.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, fields
from typing import Any

from gyroreq.errors import InputError
from gyroreq.inputs.overrides import parse_override
from gyroreq.inputs.spec import Spec
from gyroreq.inputs.units import convert, from_si
from gyroreq.terms import TERM_IDS

SECTION = "reference"


@dataclass(frozen=True)
class PublishedValue:
    """A published ΔA (rad): ``tolerance`` is half the last printed digit (0 for a bound)."""

    term_id: str
    text: str
    unit: str
    value: float
    tolerance: float
    upper_bound: bool

    def reproduced_by(self, model_value: float) -> bool:
        """Within the printed rounding, or at most the bound."""
        if self.upper_bound:
            return model_value <= self.value * (1 + 1e-12)
        return abs(model_value - self.value) <= self.tolerance * (1 + 1e-9)


@dataclass(frozen=True)
class Reference:
    source: str | None
    azimuth_error: dict[str, PublishedValue]


def printed_half_unit(number_text: str) -> float:
    """Half a unit of the last printed digit: '4.2' → 0.05, '0.05' → 0.005, '2' → 0.5, '2e-3' → 5e-4."""
    mantissa, _, exponent = number_text.lower().partition("e")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (-decimals + (int(exponent) if exponent else 0))


def parse_reference(spec: Spec) -> Reference | None:
    """The spec's ``reference`` section (schema-validated already), in rad; None if absent."""
    section = spec.raw.get(SECTION)
    if not section:
        return None
    values = {}
    for term_id, raw in (section.get("azimuth_error") or {}).items():
        dotted = f"{SECTION}.azimuth_error.{term_id}"
        values[term_id] = _published(term_id, raw, dotted, spec)
    ordered = {tid: values[tid] for tid in TERM_IDS if tid in values}
    return Reference(source=section.get("source"), azimuth_error=ordered)


def _published(term_id: str, raw: Any, dotted: str, spec: Spec) -> PublishedValue:
    upper = False
    if isinstance(raw, dict):
        upper = raw.get("bound") == "upper"
        text = f"{raw['value']} {raw['unit']}"
    else:
        text = str(raw)
    try:
        converted = convert(text, "[angle]", field=dotted, example="4.2 arcmin")
    except InputError as err:
        raise err.located(file=spec.file, line=spec.lines.get(dotted)) from None
    if converted.value_si < 0 or not math.isfinite(converted.value_si):
        raise InputError("expected a non-negative angle", file=spec.file, field=dotted,
                         line=spec.lines.get(dotted))
    number_text = re.match(r"\s*([-+0-9.eE]+)", text).group(1)  # type: ignore[union-attr]
    scale = converted.value_si / converted.value if converted.value else 0.0
    tolerance = 0.0 if upper else printed_half_unit(number_text) * scale
    return PublishedValue(term_id, text, converted.unit, converted.value_si, tolerance, upper)


SPEC_FIELDS: dict[str, str] = {
    "latitude": "site.latitude", "gravity": "site.gravity", "earth_rate": "site",
    "alignment_time": "alignment.time", "max_tilt": "alignment.max_tilt",
    "heading": "alignment.heading", "configuration": "alignment.configuration",
    "procedure": "alignment.positions", "form": "model.form", "axes": "model.axes",
    "in_run_weight": "model.in_run_weight", "quantization": "model.quantization",
    "algorithm": "alignment.algorithm", "in_run": "model.in_run",
    "statistic": "requirement.statistic", "sigma": "requirement.sigma", "sensors": "sensors",
}
"""The spec field of each input of :class:`~gyroreq.inputs.spec.BudgetInputs` (of its operating
point and model options), as a reader looks for it."""


def changed_inputs(spec: Spec) -> list[str]:
    """The spec fields where the inputs ``spec``'s budget is computed from differ from those its
    source states (:attr:`~gyroreq.inputs.spec.Spec.as_written`); empty when they are the same.

    Without the inputs as written (the ``--set`` what-ifs made the source a valid spec), the
    fields the what-ifs set.
    """
    written = spec.as_written
    if written is None:
        return sorted({parse_override(text).field for text in spec.overrides})
    out: list[str] = []
    for name in _differences(written, spec.budget_inputs()):
        field = SPEC_FIELDS.get(name, name)
        if field not in out:
            out.append(field)
    return out


def _differences(a: Any, b: Any) -> list[str]:
    """The name of every field of dataclasses ``a`` and ``b`` that differs, descending into the
    operating point and the model options."""
    out = []
    for f in fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if x != y:
            out += _differences(x, y) if f.name in ("op", "options") else [f.name]
    return out


def reference_columns(spec: Spec, azimuth_errors: dict[str, float]) -> dict[str, Any] | None:
    """Per-term published value, whether the model reproduces it, and a summary; None if absent.

    ``azimuth_errors`` are the model's ΔA (rad) by term id. Where the budget's inputs differ
    from those the spec states (:func:`changed_inputs`) nothing is compared: no term carries a
    published value, ``compared`` and ``reproduced`` are 0 and ``not_compared`` lists the spec
    fields that differ (null when compared).
    """
    ref = parse_reference(spec)
    if ref is None:
        return None
    changed = changed_inputs(spec)
    if changed:
        return {"source": ref.source, "terms": {}, "reproduced": 0, "compared": 0,
                "not_compared": changed}
    arcmin = math.pi / (180 * 60)
    rows = {}
    for tid, pub in ref.azimuth_error.items():
        model = azimuth_errors[tid]
        rows[tid] = {"text": pub.text, "unit": pub.unit, "arcmin": pub.value / arcmin,
                     "upper_bound": pub.upper_bound, "tolerance_arcmin": pub.tolerance / arcmin,
                     "model_in_unit": from_si(model, "[angle]", pub.unit),
                     "reproduced": pub.reproduced_by(model)}
    return {"source": ref.source, "terms": rows,
            "reproduced": sum(r["reproduced"] for r in rows.values()), "compared": len(rows),
            "not_compared": None}
