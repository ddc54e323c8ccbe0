"""The direct problem: the azimuth error budget of a spec.

The use case that evaluates a :class:`~gyroreq.inputs.spec.Spec` into a
:class:`BudgetResult`; the arithmetic (ΔA_i = s_i·x_i, RSS and linear sum) is
:mod:`gyroreq.model.combination`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import TYPE_CHECKING, Any, Literal

from gyroreq.model import ModelOptions, OperatingPoint, sensitivities, validity
from gyroreq.model.combination import combine_rss, combine_sum, contributions, variance_shares
from gyroreq.model.operating_point import READINGS
from gyroreq.model.total_distribution import input_shape, total_distribution
from gyroreq.model.validity import IMPOSSIBLE_FRACTION_LIMIT, RELATIVE_LIMIT, TOTAL_LIMIT, Validity
from gyroreq.number_format import format_number
from gyroreq.report.budget_document import ENGLISH
from gyroreq.solve.sensitivities import spec_sensitivities
from gyroreq.terms import TERMS

if TYPE_CHECKING:
    from gyroreq.inputs.spec import Requirement, SensorSource, Spec


@dataclass(frozen=True)
class TermResult:
    """One row of the budget (values in SI at the requirement's statistical level)."""

    id: str
    group: str
    name: str
    symbol: str
    given: bool
    value: float | None
    unit: str | None
    sigma_given: float | str | None
    value_si: float
    sensitivity_si: float
    azimuth_error: float  # rad, the judged reading
    share: float
    sigma_error: float = 0.0  # rad, the sigma reading (RSS over axes, pulse at 1σ)
    bound_error: float = 0.0  # rad, the bound reading (Σ|·| over axes, one pulse)
    source: str | None = None
    """The datasheet the value comes from, as named; None: the spec's (or not given)."""
    line: int | None = None
    """The line of the value in its file (the spec, or ``source``)."""


@dataclass(frozen=True)
class BudgetResult:
    """The direct problem's answer for one spec at its operating point."""

    name: str
    notes: str | None
    file: str | None
    op: OperatingPoint
    options: ModelOptions
    gravity_source: str
    requirement: Requirement | None
    terms: list[TermResult]
    rss: float  # rad
    sum: float  # rad
    warnings: list[str] = field(default_factory=list)
    validity: Validity | None = None
    validity_reason: str | None = None
    sigma_rss: float = 0.0  # rad: RSS of the sigma reading
    bound_sum: float = 0.0  # rad: linear sum of the bound reading
    overrides: tuple[str, ...] = ()
    """Model options that override the judged reading's rules (``model.axes: worst`` …)."""
    technology: dict[str, str] = field(default_factory=dict)
    """The spec's ``technology`` ({gyro, accel}), for the report's group labels."""
    datasheets: tuple[SensorSource, ...] = ()
    """The datasheets merged into the spec's values (``report --sensors``, ``--gyro``,
    ``--accel``)."""

    @property
    def not_covered(self) -> list[str]:
        """The terms the verdict does not cover (docs/model.md, "What a verdict covers"): with
        datasheets, every term of the budget that neither a datasheet nor the spec gives a value
        (counted as zero, it is not assessed); without, none (the spec states the sensors)."""
        if not self.datasheets:
            return []
        return [t.id for t in self.terms if not t.given]

    @property
    def partial(self) -> bool:
        """Whether the verdict covers fewer terms than the budget counts."""
        return bool(self.not_covered)

    @property
    def statistic(self) -> str:
        """The reading the requirement is judged on (``sigma`` without a requirement)."""
        return self.requirement.statistic if self.requirement is not None else "sigma"

    @property
    def assessed(self) -> bool:
        """Whether any sensor value is given (a requirement with none is not assessed)."""
        return any(t.given for t in self.terms)

    @property
    def total(self) -> float:
        """The total the requirement is judged on (RSS unless it says ``sum``)."""
        if self.requirement is not None and self.requirement.combine == "sum":
            return self.sum
        return self.rss

    @property
    def impossible(self) -> bool:
        """Gyrocompassing cannot work with these errors (docs/model.md, "Validity")."""
        return self.validity is not None and self.validity.impossible

    @property
    def met(self) -> bool | None:
        """Whether the requirement is met (``None`` without a requirement; never when impossible)."""
        if self.requirement is None:
            return None
        if self.impossible or not self.assessed:
            return False
        return bool(self.total <= self.requirement.azimuth * (1 + 1e-12))

    @cached_property
    def meeting(self) -> Meeting | None:
        """P(|ΔA| ≤ requirement) for one unit and how it was formed (:func:`probability_of_meeting`).

        The budget's figures are at the requirement's level k, so each term's 1σ is its
        σ-reading figure / k. None without a requirement or an assessment, or when
        gyrocompassing is impossible (docs/model.md, "Readings").
        """
        req = self.requirement
        if req is None or not self.assessed or self.impossible:
            return None
        sigmas = {t.id: t.sigma_error / req.sigma for t in self.terms if t.given}
        levels = {t.id: t.sigma_given for t in self.terms if t.given}
        return probability_of_meeting(self.op, self.options, sigmas, levels, req.azimuth)

    @property
    def probability_of_meeting(self) -> float | None:
        """P(|ΔA| ≤ requirement) for one unit (:attr:`meeting`)."""
        return None if self.meeting is None else self.meeting.probability

    @property
    def accepted(self) -> bool | None:
        """The guard-banded decision: accept when the judged total ≤ (1 − guard band)·requirement."""
        req = self.requirement
        if req is None or not self.assessed or self.impossible:
            return None
        return bool(self.total <= (1.0 - req.guard_band) * req.azimuth * (1 + 1e-12))

    @property
    def verdict(self) -> str | None:
        """``met``, ``not_met``, their ``(partial)`` forms (:attr:`not_covered`), ``impossible``
        or ``not_assessed`` (None without a requirement)."""
        if self.requirement is None:
            return None
        if not self.assessed and not self.impossible:
            return "not_assessed"
        return verdict_word(bool(self.met), impossible=self.impossible, partial=self.partial)

    @property
    def passed(self) -> bool | None:
        """Whether the requirement is met on every term of the budget: not when met on fewer
        (``met (partial)``); None without a requirement. What a gate (the exit code) reads."""
        if self.requirement is None:
            return None
        return bool(self.met) and not self.partial


PARTIAL = " (partial)"
"""What qualifies a verdict over fewer terms than the budget counts."""


def verdict_word(met: bool, *, impossible: bool = False, partial: bool = False) -> str:
    """A verdict in the documents' words: ``impossible``; else ``met`` or ``not_met``, with
    :data:`PARTIAL` when the verdict does not cover every term (docs/model.md, "What a verdict
    covers"). The one wording of ``report`` and ``compare``."""
    if impossible:
        return "impossible"
    return ("met" if met else "not_met") + (PARTIAL if partial else "")


ProbabilityMethod = Literal["gaussian", "convolution"]


@dataclass(frozen=True)
class Meeting:
    """The probability that one unit meets the requirement, and how it was computed."""

    probability: float
    method: ProbabilityMethod
    """``gaussian``: every input normal, erf(X/(σ√2)); ``convolution``: some input uniform or a
    pulse count, the distribution of ΔA convolved numerically."""


def probability_of_meeting(op: OperatingPoint, options: ModelOptions, sigmas: Mapping[str, float],
                           levels: Mapping[str, float | str | None], requirement: float) -> Meeting:
    """P(|ΔA| ≤ requirement) from each term's 1σ azimuth error under the σ reading (rad) and the
    level its value is given at (a number k for kσ, ``"bound"``), for one unit.

    Each term's per-component draws are distributed as declared (normal, uniform for a bound,
    triangular for a pulse count, :func:`gyroreq.model.total_distribution.input_shape`) and
    independent; the total's distribution is their convolution
    (:func:`gyroreq.model.total_distribution.probability_within`). docs/model.md, "Readings".
    """
    shapes = {tid: input_shape(tid, levels.get(tid)) for tid in sigmas}
    total = total_distribution(op, reading_options(options, "sigma"), sigmas, shapes)
    return Meeting(total.probability_within(requirement), "gaussian" if total.gaussian else "convolution")


def compute_budget(spec: Spec) -> BudgetResult:
    """Evaluate the direct problem for ``spec``: per-term ΔA, shares, RSS and sum."""
    sens = spec_sensitivities(spec)
    values = spec.values_si()
    errors = contributions(sens, values)
    sigma_errors = contributions(sensitivities(spec.op, reading_options(spec.options, "sigma")), values)
    bound_errors = contributions(sensitivities(spec.op, reading_options(spec.options, "bound")), values)
    shares = variance_shares(errors)
    rows = []
    active = spec.active_term_ids
    for i, term in enumerate(TERMS):
        if term.id not in active:
            continue
        given = spec.sensors.get(term.id)
        rows.append(TermResult(
            id=term.id, group=term.group, name=term.name, symbol=term.symbol,
            given=given is not None,
            value=None if given is None else given.value,
            unit=None if given is None else given.unit,
            sigma_given=None if given is None else given.sigma,
            value_si=float(values[i]), sensitivity_si=float(sens[i]),
            azimuth_error=float(errors[i]), share=float(shares[i]),
            sigma_error=float(sigma_errors[i]), bound_error=float(bound_errors[i]),
            source=None if given is None else given.source,
            line=None if given is None else given.line))
    checked = validity.check(spec.op, spec.options, values, level=spec.sigma,
                             uniform=[g is not None and g.sigma == "bound"
                                      for g in (spec.sensors.get(t.id) for t in TERMS)],
                             combine=spec.requirement.combine if spec.requirement else "rss")
    return BudgetResult(name=spec.name, notes=spec.notes, file=spec.file, op=spec.op,
                        options=spec.options, gravity_source=spec.gravity_source,
                        requirement=spec.requirement, terms=rows,
                        rss=float(combine_rss(errors)), sum=float(combine_sum(errors)),
                        warnings=list(spec.warnings), validity=checked,
                        sigma_rss=float(combine_rss(sigma_errors)),
                        bound_sum=float(combine_sum(bound_errors)), overrides=overrides(spec),
                        technology=dict(spec.technology), datasheets=spec.datasheets,
                        validity_reason=validity_reason(checked, spec.op,
                                                        {tid: spec.sensors[tid] for tid in spec.sensors}))


def reading_options(options: ModelOptions, statistic: str) -> ModelOptions:
    """The options of one reading (docs/model.md, "Readings"): its axes and quantisation rules."""
    reading = READINGS[statistic]
    return replace(options, axes=reading.axes, quantization=reading.quantization)


def overrides(spec: Spec) -> tuple[str, ...]:
    """``model.axes`` / ``model.quantization`` as given, and the requirement's ``combine``,
    where they differ from the judged reading's rules (a bound's totals are a linear sum: a
    requirement that combines by RSS overrides that, and the report must say so)."""
    reading = READINGS[spec.requirement.statistic if spec.requirement else "sigma"]
    model = spec.raw.get("model", {}) or {}
    out = []
    for key, default in (("axes", reading.axes), ("quantization", reading.quantization)):
        if key in model and model[key] != default:
            out.append(f"model.{key}: {model[key]}")
    if spec.requirement is not None and spec.requirement.combine != reading.combine:
        out.append(f"requirement.combine: {spec.requirement.combine}")
    return tuple(out)


def validity_reason(checked: Validity, op: OperatingPoint, given: Mapping[str, Any]) -> str | None:
    """One sentence on why first order does not hold or gyrocompassing is impossible.

    ``given`` maps term ids to the values as given (``.value``, ``.unit``), for the wording
    "gyro.bias_repeatability 1800 deg/h gives a horizontal-rate error of …".
    """
    w_deg_h = math.degrees(checked.horizontal_rate) * 3600
    where = f"at {format_number(math.degrees(op.latitude))}°"
    if checked.status == "impossible":
        culprits = checked.impossible_terms
        if culprits:
            tid = max(culprits, key=lambda t: checked.terms[t].horizontal_rate_error)
            e = math.degrees(checked.terms[tid].horizontal_rate_error) * 3600
            shown = _as_given(given.get(tid))
            return (f"gyrocompassing impossible: {tid}{shown} gives a horizontal-rate error of "
                    f"{format_number(e)} °/h ≥ horizontal Earth rate {format_number(w_deg_h)} °/h {where}")
        e = math.degrees(checked.total.horizontal_rate_error) * 3600
        return (f"gyrocompassing impossible: the errors together give a horizontal-rate error of "
                f"{format_number(e)} °/h ≥ horizontal Earth rate {format_number(w_deg_h)} °/h {where}")
    if checked.status == "gyrocompassing_impossible":
        return ENGLISH("s_impossible_fraction", num=format_number(100 * checked.impossible_fraction),
                       num2=format_number(w_deg_h), num3=format_number(math.degrees(op.latitude)),
                       num4=format_number(100 * IMPOSSIBLE_FRACTION_LIMIT))
    if checked.status == "first_order_invalid":
        parts = []
        for tid in checked.invalid_terms:
            ratio = checked.terms[tid].ratio
            parts.append(f"{tid} (exact/first order {format_number(ratio)})" if ratio is not None else tid)
        total = checked.total
        people = checked.population
        if checked.combine == "rss":
            if not people.agrees:
                parts.append(ENGLISH("s_first_order_population", num=format_number(people.ratio))
                             if people.ratio is not None else ENGLISH("s_first_order_population_plain"))
        elif total.first_order > TOTAL_LIMIT or (total.exact is not None and abs(total.exact) > TOTAL_LIMIT):
            parts.append(f"the worst-sign total {format_number(math.degrees(total.first_order))}° "
                         "exceeds 5°")
        elif total.ratio is not None and abs(total.ratio - 1) > RELATIVE_LIMIT:
            parts.append(f"the worst-sign total (exact/first order {format_number(total.ratio)})")
        return "first order does not hold: " + "; ".join(parts)
    return None


def _as_given(value: Any) -> str:
    if value is None:
        return ""
    return f" = {format_number(value.value)} {value.unit}"
