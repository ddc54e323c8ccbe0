"""The inverse problem on a spec: balanced tolerances for its requirement, and readiness time.

Use cases over the pure pieces: :mod:`gyroreq.inputs.allocation_spec` (the spec's
``allocation`` section) → sensitivities of every scenario (:mod:`gyroreq.model`) →
:mod:`gyroreq.solve.allocate` (plain arrays) → :class:`InverseResult`, with each tolerance
also expressed in the unit the spec uses for that term. :func:`solve_readiness`
finds the shortest alignment time at which the spec's own sensors meet the
requirement (the paper's readiness time).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from gyroreq.errors import InfeasibleError, InputError
from gyroreq.inputs.allocation_spec import AllocationSpec, Scenario, parse_allocation
from gyroreq.inputs.spec import Requirement, Spec
from gyroreq.inputs.units import in_unit
from gyroreq.model import ModelDomainError, sensitivities
from gyroreq.model.combination import combine_rss, combine_sum, contributions
from gyroreq.numbers import ARCMIN
from gyroreq.solve.allocate import Allocation, AllocationProblem, InfeasibleAllocationError, allocate
from gyroreq.solve.sensitivities import spec_sensitivities
from gyroreq.terms import TERM_BY_ID, TERM_IDS


@dataclass(frozen=True)
class TermTolerance:
    """One term's answer: SI values, and the tolerance in ``unit`` (None when infinite).

    ``ratio`` is tolerance/spec value at the requirement's level (> 1: the spec is
    tighter than needed; None when the spec gives no non-zero value); ``contribution``
    is s_i·x_i at the spec's own operating point (rad); ``single_term_tolerance_si``
    is target/max_k s_ki, the tolerance of a term that alone uses the whole budget.
    """

    id: str
    tolerance_si: float
    tolerance: float | None
    unit: str
    contribution: float
    ratio: float | None
    single_term_tolerance_si: float
    single_term_tolerance: float | None
    binding: str | None
    shadow_price: float


@dataclass(frozen=True)
class InverseResult:
    """The allocation of a spec: per-term tolerances, the raw :class:`Allocation`, remarks."""

    allocation: Allocation
    section: AllocationSpec
    requirement: Requirement
    terms: list[TermTolerance]
    remarks: list[str] = field(default_factory=list)

    @property
    def scenarios(self) -> tuple[Scenario, ...]:
        return self.section.scenarios

    def tolerances_si(self) -> np.ndarray:
        """Tolerances in TERMS order (SI); NaN for a term the allocation does not cover."""
        by_id = {t.id: t.tolerance_si for t in self.terms}
        return np.array([by_id.get(tid, math.nan) for tid in TERM_IDS])


def scenario_sensitivities(spec: Spec, section: AllocationSpec) -> np.ndarray:
    """s_ki (K×n, TERMS order) at every scenario; a model domain error names the scenario's field."""
    rows = [spec_sensitivities(spec)]
    for scn in section.scenarios[1:]:
        try:
            rows.append(sensitivities(scn.op, spec.options))
        except ModelDomainError as err:
            dotted = f"{scn.field}.{err.field}"
            raise InputError(str(err), file=spec.file, field=dotted,
                             line=spec.lines.get(dotted, spec.lines.get(scn.field or ""))) from None
    return np.array(rows)


def build_problem(spec: Spec, section: AllocationSpec, sens: np.ndarray) -> AllocationProblem:
    """The plain-array problem of a spec's requirement and allocation section."""
    req = spec.requirement
    if req is None:
        raise ValueError("a spec without a requirement has no inverse problem")
    free = np.array([tid in section.free for tid in TERM_IDS])
    return AllocationProblem(
        sens, req.azimuth * (1.0 - section.margin), free=free,
        values=[section.held.get(tid, 0.0) for tid in TERM_IDS],
        lower=[section.lower.get(tid, 0.0) for tid in TERM_IDS],
        upper=[section.upper.get(tid, math.inf) for tid in TERM_IDS],
        weights=[section.weights.get(tid, 1.0) for tid in TERM_IDS],
        combine=req.combine, objective=section.objective,  # type: ignore[arg-type]
        names=TERM_IDS, scenario_names=tuple(s.name for s in section.scenarios))


def display_unit(spec: Spec, section: AllocationSpec, term_id: str) -> str:
    """The unit a tolerance is shown in: the spec's sensor unit, else the allocation
    section's, else the term's default."""
    given = spec.sensors.get(term_id)
    if given is not None:
        return given.unit
    return section.units.get(term_id, TERM_BY_ID[term_id].display_unit)


def compute_allocation(spec: Spec, section: AllocationSpec | None = None,
                       method: str = "auto",
                       scales: Sequence[float] | None = None) -> InverseResult:
    """Balanced tolerances for ``spec``'s requirement (docs/model.md, "The inverse problem").

    ``scales`` (one per scenario): scenario k must meet the target divided by scales[k] (a
    latitude-dependent requirement; :mod:`gyroreq.solve.latitude_range`).

    Raises :class:`~gyroreq.errors.InfeasibleError` (exit 3) with a one-line message
    naming the terms whose floors and fixed values use up the budget, their shares
    and the smallest feasible target.
    """
    req = spec.requirement
    if req is None:
        raise ValueError("a spec without a requirement has no inverse problem")
    section = section or parse_allocation(spec)
    sens = scenario_sensitivities(spec, section)
    if scales is not None:  # scenario k's requirement is the base one / scale_k
        sens = sens * np.asarray(scales, dtype=float)[:, None]
    problem = build_problem(spec, section, sens)
    try:
        result = allocate(problem, method=method)  # type: ignore[arg-type]
    except InfeasibleAllocationError as err:
        raise InfeasibleError(infeasible_message(spec, err)) from None
    values = spec.values_si()
    terms = []
    active = set(spec.active_term_ids) | set(section.free)
    for i, tid in enumerate(TERM_IDS):
        if tid not in active:
            continue
        unit = display_unit(spec, section, tid)
        x = float(result.tolerance[i])
        ratio = x / values[i] if values[i] > 0 and math.isfinite(x) else None
        single = float(result.single_term_tolerance[i])
        terms.append(TermTolerance(
            id=tid, tolerance_si=x, tolerance=in_unit(x, tid, unit), unit=unit,
            contribution=float(result.contribution[0, i]), ratio=ratio,
            single_term_tolerance_si=single, single_term_tolerance=in_unit(single, tid, unit),
            binding=result.binding[i], shadow_price=float(result.shadow_price[i])))
    return InverseResult(allocation=result, section=section, requirement=req, terms=terms,
                         remarks=_remarks(section, result, req))


def _remarks(section: AllocationSpec, result: Allocation, req: Requirement) -> list[str]:
    out = list(section.warnings)
    if not result.budget_binds:
        ceilings = [n for n, b in zip(result.names, result.binding, strict=True) if b == "max"]
        total = result.worst_total
        out.append(f"The ceilings of {', '.join(ceilings) or 'the free terms'} bind: with every "
                   f"free term at its ceiling the allocation's total is {total / ARCMIN:.3g}′, "
                   f"so the target {req.azimuth / ARCMIN:.3g}′ is met with a margin of "
                   f"{(req.azimuth - total) / ARCMIN:.3g}′.")
    for tid in TERM_IDS:
        if section.held_source.get(tid) == "not given" and TERM_BY_ID[tid].core:
            out.append(f"{tid} is neither free nor given: it is held at zero in the allocation.")
    out += result.notes
    return out


def infeasible_message(spec: Spec, err: InfeasibleAllocationError) -> str:
    """One line: which terms use the budget, with their shares, and the smallest target."""
    req = spec.requirement
    assert req is not None
    where = spec.file or "<input>"
    level = f"{req.sigma:g}σ"
    head = (f"{where}: infeasible requirement ΔA ≤ {req.azimuth / ARCMIN:.4g}′ "
            f"({req.combine.upper()}, {level})")
    if err.minimum_target is None:
        return f"{head}: {err}"
    used = sum(err.shares.values())
    kinds = {"min": "floor", "fixed": "fixed"}
    listing = ", ".join(f"{tid} ({kinds[err.kinds[tid]]}) {share:.1%}"
                        for tid, share in err.shares.items())
    scenario = f" in scenario '{err.scenario_name}'" if err.scenario_name else ""
    return (f"{head}: floors and fixed values alone use {used:.1%} of the budget{scenario}: "
            f"{listing}; the smallest feasible target is {err.minimum_target / ARCMIN:.4g}′")


# --------------------------------------------------------------------------- readiness

@dataclass(frozen=True)
class Readiness:
    """The shortest alignment time at which the spec's sensors meet the requirement.

    ``alignment_time`` (s) is None when no T does: ``limit`` (rad), the least ΔA of any T
    (the terms that do not average out, and a rate random walk that grows), is then
    above the target. ``curve`` holds
    (T in s, ΔA in rad) around the answer; ``combine`` is the requirement's.
    """

    feasible: bool
    alignment_time: float | None
    limit: float
    target: float
    combine: str
    spec_time: float
    curve: list[tuple[float, float]]
    floor: tuple[tuple[str, float], ...] = ()
    """When no T meets the target: the terms that make the least ΔA, (id, ΔA in rad) at the T
    of the least total, largest first, those that together make 99 % of it (of its square
    for an RSS, of the sum otherwise)."""


T_MIN = 1e-3
"""Shortest alignment time searched (s)."""
T_MAX = 1e16
"""'Infinite' alignment time (s): the noise terms are then ≈ 1e-7 of their 6-min value."""


def shortest_time(total: Callable[[float], float], target: float, lo: float, hi: float,
                  rtol: float = 1e-10) -> tuple[float | None, float, float]:
    """(shortest T in [lo, hi] with total(T) ≤ target, or None; the least total; its T).

    The total is a combination (RSS or sum) of terms that scale as T^p: p = −1 (pulse
    values), −½ (white noise), 0 (biases, scale factors, skews) and +½ (a rate random
    walk), so it falls and, with a rate random walk, rises again: it is unimodal in
    log T. The minimum is found by golden-section search on log T, the crossing by
    bisection on log T to its left.
    """
    a, b = math.log(lo), math.log(hi)
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = total(math.exp(c)), total(math.exp(d))
    while b - a > 1e-12:
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = total(math.exp(c))
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = total(math.exp(d))
    t_best = math.exp((a + b) / 2)
    candidates = [(total(t), t) for t in (lo, t_best, hi)]
    least, t_best = min(candidates)
    if least > target:
        return None, least, t_best
    low, high = lo, t_best
    if total(low) <= target:
        return low, least, t_best
    while high / low - 1.0 > rtol:
        mid = math.sqrt(low * high)
        low, high = (low, mid) if total(mid) <= target else (mid, high)
    return high, least, t_best


def solve_readiness(spec: Spec, rtol: float = 1e-10) -> Readiness:
    """Shortest T with ΔA(T) ≤ target (:func:`shortest_time`); ``limit`` is the least ΔA of any T.

    T is the total time, the procedure's turns included (the search starts where the turns
    leave a dwell: T > n_t·τ_i).
    """
    req = spec.requirement
    if req is None:
        raise InputError("--solve-for alignment.time needs a requirement", file=spec.file,
                         field="requirement")
    if not spec.sensors:
        raise InputError("--solve-for alignment.time: no sensor values to verify the requirement "
                         "against (expected sensors in the spec)", file=spec.file, field="sensors")
    values = spec.values_si()
    combine = combine_rss if req.combine == "rss" else combine_sum
    spec_sensitivities(spec)  # a domain error names the spec's field

    def total(t: float) -> float:
        return float(combine(contributions(sensitivities(spec.op.with_(alignment_time=t),
                                                         spec.options), values)))

    target = req.azimuth
    base = spec.op.alignment_time
    turning = spec.op.procedure.turns * spec.op.procedure.index_time  # no dwell before it
    t_star, limit, t_least = shortest_time(total, target, turning + T_MIN, T_MAX, rtol)
    floor: tuple[tuple[str, float], ...] = ()
    if t_star is None:
        grid = [base * f for f in (0.25, 1.0, 4.0, 16.0, 64.0)]
        parts = contributions(sensitivities(spec.op.with_(alignment_time=t_least), spec.options),
                              values)
        floor = floor_terms(np.asarray(parts, dtype=float), req.combine)
    else:
        grid = sorted({t_star * f for f in (0.25, 0.5, 1.0, 2.0, 4.0)} | {base})
    curve = [(t, total(t)) for t in grid if t > turning]  # a shorter T leaves no dwell
    return Readiness(t_star is not None, t_star, limit, target, req.combine, base, curve, floor)


FLOOR_SHARE = 0.99
"""The share of the least total (of its square for an RSS) that :func:`floor_terms` names."""


def floor_terms(parts: np.ndarray, combine: str) -> tuple[tuple[str, float], ...]:
    """The terms that make a total, largest first, until they make :data:`FLOOR_SHARE` of it.

    ``parts``: each term's ΔA (rad, TERMS order); ``combine``: ``rss`` (shares of the sum of
    squares) or ``sum``. Terms of zero ΔA are never named.
    """
    weights = parts**2 if combine == "rss" else np.abs(parts)
    whole = float(weights.sum())
    out: list[tuple[str, float]] = []
    taken = 0.0
    for i in np.argsort(-weights, kind="stable"):
        if weights[i] <= 0 or (out and taken >= FLOOR_SHARE * whole):
            break
        out.append((TERM_IDS[int(i)], float(parts[i])))
        taken += float(weights[i])
    return tuple(out)
