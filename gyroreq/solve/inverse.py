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
from gyroreq.model import ModelDomainError, sensitivities, sensitivities_over_time
from gyroreq.model.combination import combine_rss, combine_sum, contributions
from gyroreq.number_format import ARCMIN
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
                       scales: Sequence[float] | None = None,
                       sens: np.ndarray | None = None) -> InverseResult:
    """Balanced tolerances for ``spec``'s requirement (docs/model.md, "The inverse problem").

    ``scales`` (one per scenario): scenario k must meet the target divided by scales[k] (a
    latitude-dependent requirement; :mod:`gyroreq.solve.latitude_range`). ``sens``: the
    scenarios' sensitivities (K×n, TERMS order) when the caller has them (default:
    :func:`scenario_sensitivities`).

    Raises :class:`~gyroreq.errors.InfeasibleError` (exit 3) with a one-line message
    naming the terms whose floors and fixed values use up the budget, their shares
    and the smallest feasible target.
    """
    req = spec.requirement
    if req is None:
        raise ValueError("a spec without a requirement has no inverse problem")
    section = section or parse_allocation(spec)
    if sens is None:
        sens = scenario_sensitivities(spec, section)
    elif np.shape(sens) != (len(section.scenarios), len(TERM_IDS)):
        raise ValueError(f"expected sensitivities of shape ({len(section.scenarios)}, "
                         f"{len(TERM_IDS)}), got {np.shape(sens)}")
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


SEARCH_GRID = 17
"""Points of the first batch of the readiness search, log-spaced over the range (a factor of
~15 in T apart over [T_MIN, T_MAX])."""
LEAST_WIDTH = 1e-8
"""Width in log T of the bracket of the least total at which its search stops. Each term
scales as T^p with |p| ≤ 1 (with turns, as a power of the dwell (T − n_t·τ_i)/P: the same
where T ≫ n_t·τ_i), so |d²ΔA/d(log T)²| ≤ 2·ΔA (RSS; ΔA for a sum), and the least found is
within 2·(LEAST_WIDTH)²/2 = 1e-16 of the least (relative): to rounding."""
LEAST_RTOL = 4e-15
"""The least total is taken as found when the evaluations bound it to this fraction of its
square (:func:`_least_known`): a few units of rounding."""
LADDER = 30.0
"""Ratio of the offsets from an interpolated estimate at which a round evaluates the total."""
EVEN_POINTS = 3
"""Evenly spaced points a round adds to each bracket: whatever the estimate, the bracket of
the least shrinks by at least (3 + 1)/2 and that of the crossing by 3 + 1 a round."""
MAX_ROUNDS = 200


def shortest_time(totals: Callable[[np.ndarray], np.ndarray], target: float, lo: float, hi: float,
                  rtol: float = 1e-10) -> tuple[float | None, float, float]:
    """(shortest T in [lo, hi] with total(T) ≤ target, or None; the least total; its T).

    ``totals`` evaluates the total at an array of alignment times, in one batch (e.g.
    :func:`gyroreq.model.sensitivities_over_time`). The total is a combination (RSS or sum)
    of terms that scale as T^p: p = −1 (pulse values), −½ (white noise), 0 (biases, scale
    factors, skews) and +½ (a rate random walk), so it falls and, with a rate random walk,
    rises again: it is unimodal in log T. Every evaluation is kept in a pool sorted by T:
    the least pooled total and its two neighbours bracket the least of the total, and the
    first pooled T that meets the target and the one before it bracket the crossing. Each
    round evaluates, in one batch, points inside both brackets: a ladder at offsets w/30,
    w/900, … (w the bracket's width in log T) on either side of an estimate (the vertex of
    the parabola through the least's three points; the secant of log ΔA against log T
    between the crossing's two), and :data:`EVEN_POINTS` evenly spaced ones. The brackets
    only ever hold what was evaluated, so the answer's precision does not depend on the
    estimates (they make it quick: the ladder point next to the answer is ~w² from it).
    Stops when the least's bracket is :data:`LEAST_WIDTH` wide and the crossing's within
    ``rtol`` (T_hi/T_lo − 1 ≤ rtol; the T returned is the end that meets the target).
    """
    times = np.geomspace(lo, hi, SEARCH_GRID)
    values = _finite_totals(totals, times)
    for _ in range(MAX_ROUNDS):
        k = int(np.argmin(values))  # the first of equal least totals: the shortest T
        a, c = max(k - 1, 0), min(k + 1, len(times) - 1)
        batch = []
        if math.log(times[c] / times[a]) > LEAST_WIDTH and not _least_known(times[a:c + 1],
                                                                            values[a:c + 1]):
            batch.append(_least_points(times[a], times[k], times[c],
                                       values[a], values[k], values[c]))
        if values[k] <= target:
            j = int(np.argmax(values <= target))
            if j > 0 and times[j] / times[j - 1] - 1.0 > rtol:
                batch.append(_crossing_points(times[j - 1], times[j], values[j - 1], values[j],
                                              target, rtol))
        points = _fresh(np.concatenate(batch), times) if batch else np.empty(0)
        if not len(points):
            break
        times = np.concatenate([times, points])
        values = np.concatenate([values, _finite_totals(totals, points)])
        order = np.argsort(times, kind="stable")
        times, values = times[order], values[order]
    k = int(np.argmin(values))
    least, t_least = float(values[k]), float(times[k])
    if least > target:
        return None, least, t_least
    return float(times[int(np.argmax(values <= target))]), least, t_least


SEPARATION = 1e-14
"""Points closer than this in log T to a pooled one or to each other are not evaluated (two
brackets may ask for the same T up to rounding)."""


def _fresh(points: np.ndarray, times: np.ndarray) -> np.ndarray:
    """``points`` (sorted, unique) less those within :data:`SEPARATION` of each other or of
    the pooled ``times`` (sorted)."""
    x = np.log(np.unique(points))
    if not len(x):
        return x
    x = x[np.concatenate([[True], np.diff(x) > SEPARATION])]
    pooled = np.log(times)
    at = np.searchsorted(pooled, x)
    gap = np.minimum(np.abs(x - pooled[np.clip(at - 1, 0, len(pooled) - 1)]),
                     np.abs(x - pooled[np.clip(at, 0, len(pooled) - 1)]))
    return np.exp(x[gap > SEPARATION])


def _least_known(times: np.ndarray, values: np.ndarray) -> bool:
    """Whether three pooled points (the least in the middle) bound the least total to
    :data:`LEAST_RTOL` of its square F = ΔA².

    F is convex in x = log T where each term is a power of T (a sum of e^(2p·x) for an RSS;
    the square of a sum of e^(p·x); with turns, powers of the dwell, where T ≫ n_t·τ_i), so
    on [x_a, x_b] it lies above the line through (x_b, F_b) and (x_c, F_c), and on
    [x_b, x_c] above the line through (x_a, F_a) and (x_b, F_b): the least of F on
    [x_a, x_c] is at least F_b − δ, δ the larger of
    (F_c − F_b)·(x_b − x_a)/(x_c − x_b) and (F_a − F_b)·(x_c − x_b)/(x_b − x_a). This
    ends the search where the total is flat to rounding (the noise terms averaged out and
    no rate random walk), which a width in log T would not. An end of the range (no
    neighbour on one side) is left to the width.
    """
    if len(times) < 3:
        return False
    xa, xb, xc = np.log(times)
    fa, fb, fc = values.astype(float) ** 2
    if not (math.isfinite(fa) and math.isfinite(fc)):
        return False
    delta = max((fc - fb) * (xb - xa) / (xc - xb), (fa - fb) * (xc - xb) / (xb - xa))
    return delta <= LEAST_RTOL * fb


def _finite_totals(totals: Callable[[np.ndarray], np.ndarray], times: np.ndarray) -> np.ndarray:
    """The totals at ``times``, NaN read as +inf (never the least, never meeting a target)."""
    out = np.asarray(totals(times), dtype=float).reshape(len(times))
    return np.where(np.isnan(out), np.inf, out)


def _ladder(low: float, high: float, estimate: float, finest: float) -> np.ndarray:
    """Points of ]low, high[ (log T): ``estimate`` ± w/:data:`LADDER`, w/LADDER², … down to ``finest``
    (w = high − low), the estimate itself and :data:`EVEN_POINTS` evenly spaced ones."""
    width = high - low
    steps = []
    step = width / LADDER
    while step >= finest:
        steps.append(step)
        step /= LADDER
    offsets = np.array(steps)
    x = np.concatenate([[estimate], estimate - offsets, estimate + offsets,
                        low + width * np.arange(1, EVEN_POINTS + 1) / (EVEN_POINTS + 1)])
    return x[(x > low) & (x < high)]


def _least_points(ta: float, tb: float, tc: float, fa: float, fb: float, fc: float) -> np.ndarray:
    """The next times (s) inside the least's bracket [ta, tc] (tb the least pooled, fb ≤ fa, fc)."""
    xa, xb, xc = math.log(ta), math.log(tb), math.log(tc)
    estimate = xb
    if xa < xb < xc and math.isfinite(fa) and math.isfinite(fc):
        num = (xb - xa) ** 2 * (fb - fc) - (xb - xc) ** 2 * (fb - fa)
        den = (xb - xa) * (fb - fc) - (xb - xc) * (fb - fa)
        if den != 0.0:
            estimate = min(max(xb - 0.5 * num / den, xa), xc)
    return np.exp(_ladder(xa, xc, estimate, LEAST_WIDTH / 4))


def _crossing_points(ta: float, tb: float, fa: float, fb: float, target: float,
                     rtol: float) -> np.ndarray:
    """The next times (s) inside the crossing's bracket ]ta, tb] (fa > target ≥ fb)."""
    xa, xb = math.log(ta), math.log(tb)
    estimate = 0.5 * (xa + xb)
    if fb > 0.0 and math.isfinite(fa) and target > 0.0:
        ga, gb = math.log(fa / target), math.log(fb / target)
        if ga > gb:
            estimate = xa + (xb - xa) * ga / (ga - gb)
    return np.exp(_ladder(xa, xb, estimate, rtol / 4))


def solve_readiness(spec: Spec, rtol: float = 1e-10) -> Readiness:
    """Shortest T with ΔA(T) ≤ target (:func:`shortest_time`); ``limit`` is the least ΔA of any T.

    T is the total time, the procedure's turns included (the search starts where the turns
    leave a dwell: T > n_t·τ_i). Every evaluation is a batch of times
    (:func:`gyroreq.model.sensitivities_over_time`).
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

    def errors(times: Sequence[float] | np.ndarray) -> np.ndarray:
        """ΔA_i (rad) at each T: (len(times), terms)."""
        return contributions(sensitivities_over_time(spec.op, spec.options, times), values)

    def totals(times: np.ndarray) -> np.ndarray:
        return np.asarray(combine(errors(times), axis=1))

    target = req.azimuth
    base = spec.op.alignment_time
    turning = spec.op.procedure.turns * spec.op.procedure.index_time  # no dwell before it
    t_star, limit, t_least = shortest_time(totals, target, turning + T_MIN, T_MAX, rtol)
    floor: tuple[tuple[str, float], ...] = ()
    if t_star is None:
        grid = [base * f for f in (0.25, 1.0, 4.0, 16.0, 64.0)]
    else:
        grid = sorted({t_star * f for f in (0.25, 0.5, 1.0, 2.0, 4.0)} | {base})
    grid = [t for t in grid if t > turning]  # a shorter T leaves no dwell
    parts = errors([t_least, *grid])  # the floor's T and the curve: one batch
    if t_star is None:
        floor = floor_terms(np.asarray(parts[0], dtype=float), req.combine)
    curve_totals = np.asarray(combine(parts[1:], axis=1))
    curve = [(t, float(total)) for t, total in zip(grid, curve_totals, strict=True)]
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
