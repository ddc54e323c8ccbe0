"""The inverse problem on plain arrays: tolerances x_i that meet an azimuth target.

Pure numpy (and cvxpy + Clarabel, imported only by the path that needs it): no spec,
no units. Everything is in SI: sensitivities s_ki (rad of azimuth per SI unit of error
i, one row per scenario k), the target T (rad), tolerances x_i, floors l_i, ceilings
u_i. docs/model.md, "The inverse problem".

**The problem.** Free terms F (the others are fixed at given values f_j) ::

    balanced:         maximise   Σ_{i∈F} w_i·log x_i
    reciprocal-cost:  minimise   C = Σ_{i∈F} w_i·T/(s̄_i·x_i)
    subject to        ‖(s_ki·x_i)_i‖_q ≤ T  for every scenario k   (q = 2: RSS, q = 1: sum;
                                                                 fixed terms included)
                      l_i ≤ x_i ≤ u_i,   Σ_i a_ji·x_i ≤ b_j  (optional extra rows).

s̄_i = max_k s_ki. The reciprocal cost c_i = w_i·T/s̄_i makes the cost of a term the
inverse of its share of the budget, so it is free of units; with equal weights both
objectives give the balanced answer (every term the same share).

**Normalised units.** Sensitivities span 1e-8…1e3 rad per SI unit, and Clarabel given
raw SI units returns wrong answers labelled ``optimal`` (docs/model.md, "The inverse problem"). Both paths
therefore work in y_i = s̄_i·x_i/T, the term's share of the target in its worst
scenario, with r_ki = s_ki/s̄_i ∈ [0, 1]. The budget of scenario k reads
h_k(y) = Σ_{i∈F} (r_ki·y_i)^q ≤ c_k = 1 − Σ_{j fixed} (r_kj·y_j)^q. Terms with s̄_i = 0
do not affect the azimuth: their tolerance is their ceiling (∞ without one), and they
are left out of the objective.

**Exact path** (one scenario, no extra rows). The problem is separable; its KKT
conditions give y_i = clip(λ·a_i, l'_i, u'_i) with a_i = w_i^p:

    balanced:        p = 1/q      (RSS: λ·√w_i,  sum: λ·w_i)
    reciprocal-cost: p = 1/(q+1)  (RSS: λ·∛w_i,  sum: λ·√w_i)

and λ the root of g(λ) = Σ clip(λ·a_i, l'_i, u'_i)^q = c, a continuous nondecreasing
piecewise function: bisection over its sorted breakpoints {l'_i/a_i, u'_i/a_i} finds
the piece, on which g(λ) = C₀ + λ^q·A₀ is solved in closed form (:func:`solve_separable`,
vectorised over many instances). If even every ceiling fits (g(∞) ≤ c) the budget
does not bind: y = u', λ = ∞.

**Clarabel path** (everything: several scenarios, extra rows, either objective): a
DPP-compiled cvxpy problem in y, solved by Clarabel; only status ``optimal`` is
accepted (an ``optimal_inaccurate`` answer or a failure is retried once or twice after
an exact rescaling z = y/d that brings every variable near 1). Clarabel's
interior-point answer is accurate to ≈ √tol (measured: ≈ 1e-4 relative at its default
tolerances, 1e-5 at 1e-10, and tighter tolerances end in ``optimal_inaccurate``), so it
is *polished*: on the active set Clarabel identified (a constraint is active when its
dual, as a relative price, exceeds its relative slack), Newton's method solves the KKT
equations to rounding error; a primal-dual active-set step releases constraints whose
price comes out negative and enforces violated ones; the result must pass a KKT check
(feasible, multipliers ≥ 0), otherwise the raw Clarabel answer is kept
(``polished=False``). Budgets and bounds are re-checked in numpy after either path.

**Multipliers and shadow prices.** π_k ≥ 0 is the multiplier of h_k(y) ≤ c_k and η_j ≥ 0
that of row j, for Φ = Σ w_i·log y_i (balanced) or Φ = −C (reciprocal-cost). With
g_i = y_i·φ'(y_i) (1 for balanced, 1/y_i for reciprocal-cost), the constraint use of a
term is U_i = Σ_k q·π_k·(r_ki·y_i)^q + Σ_j η_j·A_ji·y_i. The *shadow price* of a bound
is the gain of the objective per relative relaxation of that bound, ∂Φ/∂log b
(balanced) or −∂log C/∂log b (reciprocal-cost):

    floor (l → l·(1−ε)):          U_i − w_i·g_i
    ceiling (u → u·(1+ε)):        w_i·g_i − U_i
    fixed value (f → f·(1−ε)):    U_j
    budget (T → T·(1+ε), all k):  q·Σ_k π_k

each divided by C for reciprocal-cost; 0 for a bound that is not active. A bound is
*binding* when it is active and its shadow price is positive. In the exact path
π = 1/(q·λ^k), k = q (balanced) or q+1 (reciprocal-cost); for equal weights and no
bounds that makes the budget's shadow price N (balanced): loosening the target by 1 %
loosens each of the N tolerances by 1 %.

**Infeasible** (:class:`InfeasibleAllocationError`, checked in numpy before any solve): the
floors of the free terms and the fixed values alone reach or exceed the target in
some scenario. The error names those terms with their share of the budget
(s_ki·x_i/T)^q and the smallest feasible target max_k ‖(s_ki·x_min,i)‖_q.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from gyroreq.errors import GyroreqError, InfeasibleError
from gyroreq.model.combination import combine_rss, combine_sum

if TYPE_CHECKING:
    import cvxpy as cp

Combine = Literal["rss", "sum"]
Objective = Literal["balanced", "reciprocal-cost"]
Method = Literal["auto", "exact", "clarabel"]
Binding = Literal["min", "max", "fixed"] | None

OBJECTIVES: tuple[str, ...] = ("balanced", "reciprocal-cost")
COMBINES: tuple[str, ...] = ("rss", "sum")

NO_CEILING = 2.0
"""Normalised ceiling given to the compiled problem for a term without one: y ≤ 1 anyway."""

CHECK_RTOL = 1e-6
"""Relative tolerance of the numpy re-check of budgets, bounds and rows."""


def budget_exponent(combine: Combine) -> int:
    """The budget's exponent q: 2 for RSS, 1 for a linear sum."""
    return 2 if combine == "rss" else 1


class InfeasibleAllocationError(InfeasibleError):
    """No tolerances meet the target: floors and fixed values use it up (or rows conflict).

    ``shares`` maps term names to their share (s_ki·x_i/T)^q of the budget of
    ``scenario`` (summing to ≥ 1), ``kinds`` says "min" (a floor) or "fixed" for each,
    ``scenario_name`` names the scenario when there are several, ``minimum_target`` is
    the smallest target (rad) for which the floors and fixed values fit (``None`` when
    extra rows conflict).
    """

    def __init__(self, message: str, *, scenario: int | None = None,
                 scenario_name: str | None = None,
                 shares: dict[str, float] | None = None,
                 kinds: dict[str, str] | None = None,
                 minimum_target: float | None = None) -> None:
        super().__init__(message)
        self.scenario = scenario
        self.scenario_name = scenario_name
        self.shares = shares or {}
        self.kinds = kinds or {}
        self.minimum_target = minimum_target


class SolverError(GyroreqError):
    """Clarabel did not return status ``optimal`` on any retry, or its answer failed the numpy
    re-check: exit code 4 (a failure of the solver, not of the input or the requirement)."""

    exit_code = 4


# --------------------------------------------------------------------------- problem

@dataclass(frozen=True)
class LinearConstraint:
    """An extra row Σ_i a_i·x_i ≤ b in SI (``coefficients`` a per SI unit of each x_i)."""

    coefficients: ArrayLike
    bound: float
    name: str = ""


@dataclass(frozen=True, init=False, eq=False)
class AllocationProblem:
    """An inverse problem in SI; arrays are in term order, length n.

    ``sensitivities`` is (n,) for one operating point or (K, n) for K scenarios that the
    same tolerances must all satisfy. ``free`` marks the terms to optimise (default: all);
    the others are held at ``values`` (SI). ``lower``/``upper`` are floors and ceilings of
    free terms (default 0 and ∞), ``weights`` w_i > 0 (default 1). ``names`` label terms in
    messages and ``scenario_names`` scenarios.

    The constructor takes anything array-like (or ``None`` for a default) and stores
    the normalised form: every array attribute is a float (or bool) ndarray of length n,
    ``sensitivities`` is K×n and the names are tuples, so the solvers read typed fields.
    """

    sensitivities: np.ndarray
    target: float
    free: np.ndarray
    values: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    weights: np.ndarray
    combine: Combine
    objective: Objective
    constraints: tuple[LinearConstraint, ...]
    names: tuple[str, ...]
    scenario_names: tuple[str, ...]

    def __init__(self, sensitivities: ArrayLike, target: float,
                 free: ArrayLike | None = None, values: ArrayLike | None = None,
                 lower: ArrayLike | None = None, upper: ArrayLike | None = None,
                 weights: ArrayLike | None = None, combine: Combine = "rss",
                 objective: Objective = "balanced",
                 constraints: Sequence[LinearConstraint] = (),
                 names: Sequence[str] | None = None,
                 scenario_names: Sequence[str] | None = None) -> None:
        sens = np.atleast_2d(np.asarray(sensitivities, dtype=float))
        n = sens.shape[1]

        def vector(value: ArrayLike | None, default: float, dtype: Any = float) -> np.ndarray:
            out = np.full(n, default, dtype=dtype) if value is None else \
                np.asarray(value, dtype=dtype).copy()
            if out.shape != (n,):
                raise ValueError(f"expected {n} entries, got shape {out.shape}")
            return out

        put = object.__setattr__
        put(self, "sensitivities", sens)
        put(self, "target", target)
        put(self, "free", vector(free, True, bool))
        put(self, "values", vector(values, 0.0))
        put(self, "lower", vector(lower, 0.0))
        put(self, "upper", vector(upper, math.inf))
        put(self, "weights", vector(weights, 1.0))
        put(self, "combine", combine)
        put(self, "objective", objective)
        put(self, "constraints", tuple(constraints))
        put(self, "names", tuple(names) if names is not None
            else tuple(f"x{i}" for i in range(n)))
        put(self, "scenario_names", tuple(scenario_names) if scenario_names is not None
            else tuple(f"scenario {k}" for k in range(sens.shape[0])))
        self._validate()

    def _validate(self) -> None:
        s = self.sensitivities
        free = self.free
        if not np.all(np.isfinite(s)) or np.any(s < 0):
            raise ValueError("sensitivities must be finite and non-negative")
        if not (math.isfinite(self.target) and self.target > 0):
            raise ValueError(f"the target must be positive and finite, got {self.target!r}")
        if self.combine not in COMBINES:
            raise ValueError(f"combine must be one of {COMBINES}, got {self.combine!r}")
        if self.objective not in OBJECTIVES:
            raise ValueError(f"objective must be one of {OBJECTIVES}, got {self.objective!r}")
        if len(self.names) != self.n or len(self.scenario_names) != s.shape[0]:
            raise ValueError("names/scenario_names do not match the sensitivities' shape")
        values = self.values[~free]
        if not np.all(np.isfinite(values)) or np.any(values < 0):
            raise ValueError("fixed values must be finite and non-negative")
        lo, hi, w = self.lower[free], self.upper[free], self.weights[free]
        if np.any(~np.isfinite(lo)) or np.any(lo < 0) or np.any(np.isnan(hi)) or np.any(hi <= 0):
            raise ValueError("floors must be finite and ≥ 0, ceilings > 0")
        if np.any(lo > hi):
            bad = [self.names[i] for i in np.flatnonzero(free) if self.lower[i] > self.upper[i]]
            raise ValueError(f"floor above ceiling for {', '.join(bad)}")
        if np.any(~np.isfinite(w)) or np.any(w <= 0):
            raise ValueError("weights must be positive and finite")
        for row in self.constraints:
            a = np.asarray(row.coefficients, dtype=float)
            if a.shape != (self.n,) or not np.all(np.isfinite(a)) or not math.isfinite(row.bound):
                raise ValueError(f"constraint {row.name!r}: expected {self.n} finite coefficients")

    @property
    def n(self) -> int:
        """Number of terms."""
        return int(self.sensitivities.shape[1])

    @property
    def n_scenarios(self) -> int:
        """Number of scenarios K (rows of ``sensitivities``)."""
        return int(self.sensitivities.shape[0])

    @property
    def q(self) -> int:
        """The budget's exponent: 2 for RSS, 1 for a linear sum."""
        return budget_exponent(self.combine)


# --------------------------------------------------------------------------- result

@dataclass(frozen=True)
class Allocation:
    """The answer of the inverse problem (SI, term order; K scenarios).

    ``tolerance`` x_i (∞ for a term that affects nothing and has no ceiling);
    ``contribution`` s_ki·x_i (rad, K×n); ``totals`` the combined error of each
    scenario (rad); ``binding_scenarios`` the scenarios whose budget binds;
    ``binding`` per term "min", "max", "fixed" or None; ``shadow_price`` per term and
    ``budget_shadow_price``/``scenario_shadow_price`` as defined in the module
    docstring; ``single_term_tolerance`` T/max_k s_ki (the tolerance of a term that
    alone uses the whole budget); ``objective_value`` Φ = Σ w_i log y_i (balanced) or
    C = Σ w_i/y_i (reciprocal-cost) in normalised units; ``lam`` λ of the exact path
    (∞ when the budget does not bind); ``polished`` whether the Clarabel answer was
    refined by Newton's method on its active set (always True for the exact path).
    """

    tolerance: np.ndarray
    contribution: np.ndarray
    totals: np.ndarray
    target: float
    combine: Combine
    objective: Objective
    binding_scenarios: np.ndarray
    binding: tuple[Binding, ...]
    shadow_price: np.ndarray
    budget_shadow_price: float
    scenario_shadow_price: np.ndarray
    constraint_shadow_price: np.ndarray
    single_term_tolerance: np.ndarray
    objective_value: float
    method: Literal["exact", "clarabel"]
    status: str
    names: tuple[str, ...]
    scenario_names: tuple[str, ...]
    lam: float | None = None
    polished: bool = True
    notes: list[str] = field(default_factory=list)

    @property
    def budget_binds(self) -> bool:
        """Whether some scenario's budget is used up (else only ceilings limit the answer)."""
        return bool(np.any(self.binding_scenarios))

    @property
    def worst_total(self) -> float:
        """The largest scenario total (rad): equals the target when the budget binds."""
        return float(np.max(self.totals))


# --------------------------------------------------------------------------- exact path

@dataclass(frozen=True)
class SeparableSolution:
    """y = clip(λ·a, lower, upper) for m instances (rows); λ = ∞ where the budget is slack."""

    y: np.ndarray
    lam: np.ndarray
    at_floor: np.ndarray
    at_ceiling: np.ndarray
    feasible: np.ndarray


def solve_separable(direction: ArrayLike, lower: ArrayLike, upper: ArrayLike,
                    capacity: ArrayLike, q: int) -> SeparableSolution:
    """Solve Σ_i clip(λ·a_i, l_i, u_i)^q = c for λ, vectorised over rows (instances).

    ``direction`` a (m×n, ≥ 0; a row entry 0 with l = u = 0 pads an absent term),
    ``lower``/``upper`` (m×n, normalised, u may be ∞), ``capacity`` c (m,), q ∈ {1, 2}.
    g(λ) is continuous and nondecreasing with breakpoints l_i/a_i and u_i/a_i; a binary
    search over the sorted breakpoints finds the piece [b_j, b_{j+1}] with
    g(b_j) ≤ c < g(b_{j+1}), on which g(λ) = C₀ + λ^q·A₀ (C₀: terms clipped, A₀ = Σ a_i^q
    of the others), so λ = ((c − C₀)/A₀)^{1/q} exactly. Rows with g(0) = Σ l_i^q > c are
    infeasible (``feasible`` False, y = NaN); rows with g(∞) = Σ u_i^q ≤ c have λ = ∞, y = u.
    """
    a = np.atleast_2d(np.asarray(direction, dtype=float))
    lo = np.broadcast_to(np.asarray(lower, dtype=float), a.shape)
    hi = np.broadcast_to(np.asarray(upper, dtype=float), a.shape)
    cap = np.broadcast_to(np.asarray(capacity, dtype=float), a.shape[:1])
    m, n = a.shape
    rows = np.arange(m)
    with np.errstate(divide="ignore", invalid="ignore"):
        b_lo = np.where(a > 0, lo / a, 0.0)
        b_hi = np.where(a > 0, hi / a, 0.0)
    breaks = np.sort(np.concatenate([b_lo, b_hi], axis=1), axis=1)

    def answer(lam: np.ndarray) -> np.ndarray:
        lam = lam[:, None]
        with np.errstate(invalid="ignore"):
            return np.where(np.isinf(lam), hi, np.minimum(np.maximum(lam * a, lo), hi))

    def usage(lam: np.ndarray) -> np.ndarray:
        return np.sum(answer(lam)**q, axis=1)

    feasible = np.sum(lo**q, axis=1) <= cap
    slack = usage(np.full(m, math.inf)) <= cap
    # invariant: usage(breaks[lo_i]) ≤ cap < usage(breaks[hi_i]) (hi_i = 2n: +∞)
    lo_i = np.zeros(m, dtype=int)
    hi_i = np.full(m, 2 * n)
    while np.any(hi_i - lo_i > 1):
        mid = (lo_i + hi_i) // 2
        ok = usage(breaks[rows, np.minimum(mid, 2 * n - 1)]) <= cap
        active = hi_i - lo_i > 1
        lo_i = np.where(active & ok, mid, lo_i)
        hi_i = np.where(active & ~ok, mid, hi_i)
    left = breaks[rows, lo_i]
    right = np.where(hi_i < 2 * n, breaks[rows, np.minimum(hi_i, 2 * n - 1)], math.inf)
    probe = np.where(np.isfinite(right), 0.5 * (left + right), 2.0 * left + 1.0)[:, None]
    with np.errstate(invalid="ignore"):
        below = probe * a <= lo
        above = ~below & (probe * a >= hi)
    inside = ~below & ~above
    clipped = np.sum(np.where(below, lo**q, 0.0) + np.where(above, hi**q, 0.0), axis=1)
    weight = np.sum(np.where(inside, a**q, 0.0), axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = np.where(weight > 0, np.maximum(cap - clipped, 0.0) / weight, 0.0) ** (1.0 / q)
    lam = np.where(weight > 0, lam, left)
    lam = np.where(slack, math.inf, lam)
    lam = np.where(feasible, lam, math.nan)
    y = answer(lam)
    with np.errstate(invalid="ignore"):
        at_floor = lam[:, None] * a < lo
        at_ceiling = (lam[:, None] * a > hi) & np.isfinite(hi)
    y = np.where(feasible[:, None], y, math.nan)
    return SeparableSolution(y=y, lam=lam, at_floor=at_floor & (a > 0),
                             at_ceiling=at_ceiling & (a > 0), feasible=feasible)


def exponents(combine: Combine, objective: Objective) -> tuple[int, float, int]:
    """(q, p, k): budget exponent q, direction a_i = w_i^p, and π = 1/(q·λ^k).

    Stationarity w_i·φ'(y_i) = π·q·y_i^(q−1) with φ = log (balanced) or −1/y
    (reciprocal-cost) gives y_i^(q) = w_i/(π q) resp. y_i^(q+1) = w_i/(π q).
    """
    q = budget_exponent(combine)
    if objective == "balanced":
        return q, 1.0 / q, q
    return q, 1.0 / (q + 1), q + 1


def exact_tolerances(sensitivities: ArrayLike, target: ArrayLike, *, lower: ArrayLike = 0.0,
                     upper: ArrayLike = math.inf, weights: ArrayLike = 1.0,
                     free: ArrayLike | None = None, values: ArrayLike = 0.0,
                     combine: Combine = "rss", objective: Objective = "balanced") -> np.ndarray:
    """Tolerances x (m×n, SI) of m independent one-scenario problems: the vectorised fast path.

    ``sensitivities`` (m×n, > 0) and ``target`` (m,); floors, ceilings, weights, the
    ``free`` mask (default: all free) and the ``values`` of the terms that are not free
    broadcast to m×n. Held terms use Σ_j (s_j·v_j/T)^q of each budget; the free ones get
    y = clip(λ·w^p, s·l/T, s·u/T) by :func:`solve_separable`, x = y·T/s. Held terms
    return their value; infeasible rows are NaN.
    """
    s = np.atleast_2d(np.asarray(sensitivities, dtype=float))
    t = np.asarray(target, dtype=float).reshape(-1, 1)
    scale = s / t
    q, p, _ = exponents(combine, objective)
    is_free = np.ones(s.shape, dtype=bool) if free is None else np.broadcast_to(free, s.shape)
    held = np.broadcast_to(np.asarray(values, dtype=float), s.shape)
    capacity = 1.0 - np.sum(np.where(is_free, 0.0, scale * held) ** q, axis=1)
    direction = np.where(is_free, np.broadcast_to(np.asarray(weights, dtype=float), s.shape) ** p,
                         0.0)
    sol = solve_separable(direction, np.where(is_free, scale * lower, 0.0),
                          np.where(is_free, scale * upper, 0.0), capacity, q)
    x = np.where(is_free, sol.y / scale, held)
    return np.where(sol.feasible[:, None], x, math.nan)


def allocate_exact(problem: AllocationProblem) -> Allocation:
    """The exact separable solution (one scenario, no extra rows): see the module docstring."""
    if problem.n_scenarios != 1 or problem.constraints:
        raise ValueError("the exact path solves one scenario without extra constraints; "
                         "use method='clarabel'")
    norm = _Normalised.of(problem)
    check_feasible(problem, norm)
    if norm.idx.size == 0:
        return _nothing_free(problem, norm, "exact")
    q, p, k = exponents(problem.combine, problem.objective)
    sol = solve_separable((norm.w**p)[None], norm.lo[None], norm.hi[None], norm.capacity[:1], q)
    lam = float(sol.lam[0])
    pi = np.array([0.0 if math.isinf(lam) else 1.0 / (q * lam**k)])
    return _assemble(problem, norm, sol.y[0], pi, np.zeros(0), sol.at_floor[0], sol.at_ceiling[0],
                     method="exact", status="optimal", lam=lam, polished=True)


# --------------------------------------------------------------------------- normalisation

@dataclass(frozen=True)
class _Normalised:
    """The problem in y = s̄·x/T over the free terms that matter (index ``idx``)."""

    idx: np.ndarray          # free terms with s̄ > 0
    scale: np.ndarray        # s̄_i/T for all n terms (y = scale·x)
    r: np.ndarray            # K × len(idx): s_ki/s̄_i
    lo: np.ndarray
    hi: np.ndarray           # ∞ = no ceiling
    w: np.ndarray
    fixed_y: np.ndarray      # K × n: r_kj·y_j of the fixed terms (0 elsewhere)
    capacity: np.ndarray     # K: c_k = 1 − Σ_j (r_kj·y_j)^q
    a: np.ndarray            # rows × len(idx), each row scaled to max |a| = 1
    b: np.ndarray
    row_scale: np.ndarray    # the scaling of each row (∂Φ/∂b_SI = η/row_scale)
    row_fixed: np.ndarray    # rows × n: the row's normalised use by each fixed term
    ignored: np.ndarray      # free terms with s̄ = 0
    weight_scale: float = 1.0  # max w of the free terms: ``w`` is divided by it

    @staticmethod
    def of(problem: AllocationProblem) -> _Normalised:
        s = problem.sensitivities
        s_bar = s.max(axis=0)
        scale = s_bar / problem.target
        free = problem.free
        idx = np.flatnonzero(free & (s_bar > 0))
        ignored = np.flatnonzero(free & (s_bar == 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            r_all = np.where(s_bar > 0, s / s_bar, 0.0)
        fixed = ~free
        fixed_y = np.where(fixed, r_all * scale * problem.values, 0.0)
        capacity = 1.0 - np.sum(fixed_y**problem.q, axis=1)
        rows_a, rows_b, scales, rows_fixed = [], [], [], []
        held = np.where(fixed, problem.values, 0.0)
        held[ignored] = problem.upper[ignored]
        for row in problem.constraints:
            coef = np.asarray(row.coefficients, dtype=float)
            if np.any(np.isinf(held) & (coef != 0)):
                raise ValueError(f"constraint {row.name!r} involves a term that does not affect "
                                 "the azimuth and has no ceiling")
            use = np.where(coef != 0, coef * np.where(np.isinf(held), 0.0, held), 0.0)
            a_free = coef[idx] / scale[idx]
            rho = float(np.max(np.abs(a_free))) if a_free.size else 0.0
            rhs = row.bound - float(np.sum(use))
            if rho == 0.0:
                if rhs < -CHECK_RTOL * max(abs(row.bound), 1e-300):
                    raise InfeasibleAllocationError(f"constraint {row.name!r} is violated by the fixed "
                                               "values alone")
                continue
            rows_a.append(a_free / rho)
            rows_b.append(rhs / rho)
            scales.append(rho)
            rows_fixed.append(use / rho)
        m = len(rows_a)
        # Every objective is scale-invariant in its weights (the argmax of Σ w·log y and the
        # argmin of Σ w/y do not change when all w are multiplied by c), so the solver sees
        # weights of at most 1: 1e-300 and 1e308 give the answer for 1.
        weight_scale = float(problem.weights[idx].max()) if idx.size else 1.0
        return _Normalised(
            idx=idx, scale=scale, r=r_all[:, idx], lo=scale[idx] * problem.lower[idx],
            hi=scale[idx] * problem.upper[idx], w=problem.weights[idx] / weight_scale, fixed_y=fixed_y,
            capacity=capacity,
            a=np.array(rows_a).reshape(m, idx.size), b=np.array(rows_b),
            row_scale=np.array(scales), row_fixed=np.array(rows_fixed).reshape(m, problem.n),
            ignored=ignored, weight_scale=weight_scale)


def minimum_usage(problem: AllocationProblem) -> tuple[np.ndarray, np.ndarray]:
    """Per scenario and term, (s_ki·x_min,i/T)^q: the budget share at the floors / fixed values.

    Returns ``(shares K×n, totals K)``; a free term's x_min is its floor, a fixed term's
    its value.
    """
    x_min = np.where(problem.free, problem.lower, problem.values)
    shares = (problem.sensitivities * x_min / problem.target) ** problem.q
    return shares, shares.sum(axis=1)


def minimum_target(problem: AllocationProblem) -> float:
    """The smallest target the floors and fixed values fit: max_k ‖(s_ki·x_min,i)‖_q (rad)."""
    _, totals = minimum_usage(problem)
    return float(problem.target * np.max(totals) ** (1.0 / problem.q))


def check_feasible(problem: AllocationProblem, norm: _Normalised) -> None:
    """Raise :class:`InfeasibleAllocationError` when the floors and fixed values use up the budget.

    Infeasible means: in some scenario Σ_i (s_ki·x_min,i/T)^q > 1, or = 1 while a free term
    that matters has no floor (its tolerance would have to be 0).
    """
    shares, totals = minimum_usage(problem)
    unfloored = bool(np.any(norm.lo == 0))
    over = totals > 1.0 + 1e-12 if not unfloored else totals >= 1.0 - 1e-12
    if not np.any(over):
        return
    k = int(np.argmax(totals))
    order = [i for i in np.argsort(-shares[k]) if shares[k, i] > 0]
    named = {problem.names[i]: float(shares[k, i]) for i in order}
    kinds = {problem.names[i]: ("min" if problem.free[i] else "fixed") for i in order}
    t_min = minimum_target(problem)
    where = f" in {problem.scenario_names[k]}" if problem.n_scenarios > 1 else ""
    listing = ", ".join(f"{name} ({kinds[name]}) {share:.1%}" for name, share in named.items())
    raise InfeasibleAllocationError(
        f"floors and fixed values alone use {totals[k]:.1%} of the budget{where}: {listing}; "
        f"the smallest feasible target is {t_min:.6g} rad"
        + (" (any target above it: some free terms have no floor)" if unfloored else ""),
        scenario=k, scenario_name=problem.scenario_names[k] if problem.n_scenarios > 1 else None,
        shares=named, kinds=kinds, minimum_target=t_min)


# --------------------------------------------------------------------------- assembly

def _objective_terms(objective: Objective, w: np.ndarray, y: np.ndarray) -> tuple[float, np.ndarray]:
    """(Φ or C, w_i·g_i): the objective value and each term's own elasticity w_i·y_i·φ'(y_i)."""
    if objective == "balanced":
        return float(np.sum(w * np.log(y))), w.copy()
    return float(np.sum(w / y)), w / y


def _constraint_use(norm: _Normalised, q: int, y: np.ndarray, pi: np.ndarray,
                    eta: np.ndarray) -> np.ndarray:
    """U_i = Σ_k q·π_k·(r_ki·y_i)^q + Σ_j η_j·A_ji·y_i for the free terms that matter."""
    use = q * (pi @ (norm.r * y) ** q)
    if eta.size:
        use = use + (eta @ norm.a) * y
    return use


def _assemble(problem: AllocationProblem, norm: _Normalised, y: np.ndarray, pi: np.ndarray,
              eta: np.ndarray, at_floor: np.ndarray, at_ceiling: np.ndarray, *,
              method: Literal["exact", "clarabel"], status: str, lam: float | None = None,
              polished: bool = True, notes: Sequence[str] = ()) -> Allocation:
    """Tolerances, totals, binding flags and shadow prices from a normalised solution."""
    q, n = problem.q, problem.n
    verify(norm, q, y)
    x = np.where(problem.free, math.nan, problem.values)
    x[norm.idx] = y / norm.scale[norm.idx]
    x[norm.ignored] = problem.upper[norm.ignored]
    value, own = _objective_terms(problem.objective, norm.w, y)
    # Prices of Σ w·log x scale with the weights (undo the normalisation); those of the
    # reciprocal cost are relative to C = Σ w/x, which the normalisation leaves unchanged.
    # With no free term that matters, C = 0 and every price is 0 (divide by 1, not by C).
    divisor = (value if value > 0 else 1.0) if problem.objective == "reciprocal-cost" \
        else 1.0 / norm.weight_scale
    use = _constraint_use(norm, q, y, pi, eta)
    prices = np.zeros(n)
    binding: list[Binding] = [None] * n
    floor_price = np.where(at_floor, use - own, 0.0) / divisor
    ceiling_price = np.where(at_ceiling, own - use, 0.0) / divisor
    for j, i in enumerate(norm.idx):
        if at_floor[j] and floor_price[j] > 1e-12 * own[j] / divisor:
            prices[i], binding[i] = floor_price[j], "min"
        elif at_ceiling[j] and ceiling_price[j] > 1e-12 * own[j] / divisor:
            prices[i], binding[i] = ceiling_price[j], "max"
    fixed = np.flatnonzero(~problem.free)
    fixed_use = q * (pi @ norm.fixed_y[:, fixed] ** q)
    if eta.size:
        fixed_use = fixed_use + eta @ norm.row_fixed[:, fixed]
    prices[fixed] = fixed_use / divisor
    for i in fixed:
        binding[i] = "fixed"
    with np.errstate(invalid="ignore"):
        contribution = np.where(problem.sensitivities > 0, problem.sensitivities * x, 0.0)
    totals = np.asarray((combine_rss if q == 2 else combine_sum)(contribution, axis=1))
    binding_scenarios = (pi > 0) & (totals >= problem.target * (1 - CHECK_RTOL))
    s_bar = problem.sensitivities.max(axis=0)
    with np.errstate(divide="ignore"):
        single = np.where(s_bar > 0, problem.target / s_bar, math.inf)
    with np.errstate(over="ignore"):  # weights near 1e308: a price beyond the float range is inf
        return Allocation(
            tolerance=x, contribution=contribution, totals=totals, target=problem.target,
            combine=problem.combine, objective=problem.objective,
            binding_scenarios=binding_scenarios, binding=tuple(binding), shadow_price=prices,
            budget_shadow_price=float(q * pi.sum() / divisor),
            scenario_shadow_price=q * pi / divisor,
            constraint_shadow_price=eta / norm.row_scale / divisor if eta.size else np.zeros(0),
            single_term_tolerance=single, objective_value=value * norm.weight_scale, method=method,
            status=status,
            names=problem.names, scenario_names=problem.scenario_names, lam=lam, polished=polished,
            notes=list(notes))


def _nothing_free(problem: AllocationProblem, norm: _Normalised,
                  method: Literal["exact", "clarabel"]) -> Allocation:
    """The answer when no free term affects the azimuth: nothing to optimise."""
    empty = np.zeros(0)
    return _assemble(problem, norm, empty, np.zeros(problem.n_scenarios), np.zeros(norm.b.size),
                     empty.astype(bool), empty.astype(bool), method=method, status="optimal")


def verify(norm: _Normalised, q: int, y: np.ndarray, rtol: float = CHECK_RTOL) -> None:
    """Re-check in numpy that y meets every budget, bound and row (relative ``rtol``).

    Raises :class:`SolverError` naming what is violated.
    """
    problems = []
    if not np.all(np.isfinite(y)) or np.any(y <= 0):
        problems.append("non-positive or non-finite tolerances")
    else:
        used = np.sum((norm.r * y) ** q, axis=1)
        over = used > norm.capacity + rtol
        if np.any(over):
            problems.append(f"budget exceeded by {float(np.max(used - norm.capacity)):.3g}")
        if np.any(y < norm.lo * (1 - rtol)) or np.any(y > norm.hi * (1 + rtol)):
            problems.append("a floor or ceiling is violated")
        if norm.b.size and np.any(norm.a @ y > norm.b + rtol * (1 + np.abs(norm.a) @ y)):
            problems.append("an extra constraint is violated")
    if problems:
        raise SolverError("the allocation failed its numpy re-check: " + "; ".join(problems))


# --------------------------------------------------------------------------- Clarabel path

@dataclass
class _Compiled:
    """A DPP-compiled cvxpy problem for one shape; solve by setting parameter values."""

    problem: cp.Problem
    y: cp.Variable
    w: cp.Parameter
    lo: cp.Parameter
    hi: cp.Parameter
    r: cp.Parameter
    cap: cp.Parameter
    a: cp.Parameter | None
    b: cp.Parameter | None
    budgets: list[cp.Constraint]
    floors: cp.Constraint
    ceilings: cp.Constraint
    rows: cp.Constraint | None


@lru_cache(maxsize=64)
def compiled_problem(n: int, scenarios: int, rows: int, combine: Combine,
                     objective: Objective) -> _Compiled:
    """The parametrised (DPP) problem in y for n free terms, K scenarios and m extra rows.

    Budgets are ‖r_k∘y‖_2 ≤ cap_k (RSS, cap_k = √c_k) or r_k·y ≤ cap_k (sum, cap_k = c_k);
    bounds lo ≤ y ≤ hi (hi = :data:`NO_CEILING` for a term without a ceiling); rows a·y ≤ b.
    Cached per shape, so re-solves skip cvxpy's canonicalisation.
    """
    import cvxpy as cp

    y = cp.Variable(n, name="y")
    w = cp.Parameter(n, nonneg=True, name="w")
    lo = cp.Parameter(n, nonneg=True, name="lo")
    hi = cp.Parameter(n, nonneg=True, name="hi")
    r = cp.Parameter((scenarios, n), nonneg=True, name="r")
    cap = cp.Parameter(scenarios, nonneg=True, name="cap")
    if combine == "rss":
        budgets = [cp.norm(cp.multiply(r[k], y), 2) <= cap[k] for k in range(scenarios)]
    else:
        budgets = [r[k] @ y <= cap[k] for k in range(scenarios)]
    floors, ceilings = y >= lo, y <= hi
    constraints: list[cp.Constraint] = [*budgets, floors, ceilings]
    a = b = row_con = None
    if rows:
        a = cp.Parameter((rows, n), name="a")
        b = cp.Parameter(rows, name="b")
        row_con = a @ y <= b
        constraints.append(row_con)
    goal = cp.Maximize(w @ cp.log(y)) if objective == "balanced" else cp.Minimize(w @ cp.inv_pos(y))
    problem = cp.Problem(goal, constraints)
    return _Compiled(problem, y, w, lo, hi, r, cap, a, b, budgets, floors, ceilings, row_con)


@dataclass(frozen=True)
class RawSolution:
    """Clarabel's answer in normalised units: y, π (for h_k ≤ c_k), η, and the bound duals."""

    y: np.ndarray
    pi: np.ndarray
    eta: np.ndarray
    floor_dual: np.ndarray
    ceiling_dual: np.ndarray


def equal_share(norm: _Normalised, q: int) -> np.ndarray:
    """y_i = (min_k c_k / n)^(1/q) for every free term: the same share of the tightest budget
    (a starting point and a scale for Clarabel, before bounds)."""
    n = norm.w.size
    return np.full(n, (max(float(np.min(norm.capacity)), 1e-300) / n) ** (1.0 / q))


WORKING_SET = 24
"""The most scenario budgets Clarabel sees at once; more are generated as they bind."""


def solve_clarabel_raw(norm: _Normalised, combine: Combine, objective: Objective,
                       start: np.ndarray | None = None, **settings: Any) -> RawSolution:
    """Clarabel's answer for any number of scenarios K, by constraint generation beyond
    :data:`WORKING_SET`.

    With K ≤ :data:`WORKING_SET` this is :func:`solve_all_scenarios`. Otherwise Clarabel
    solves the problem over a working set of scenarios (first: those whose budget the equal
    share y = (min c/n)^{1/q} uses most); the budgets of all K are checked in numpy, the
    most violated (up to half the working set) are added and the problem solved again, until
    none is violated (to 1e-9). The feasible set of each subproblem contains the full one, so
    its optimum, once feasible for all K, is the full problem's optimum; π is 0 for the
    scenarios never added (their budgets do not bind). Memory and time grow with the
    working set, not with K (1000 scenarios: benchmarks/allocate.py).
    """
    k_all = norm.r.shape[0]
    if k_all <= WORKING_SET:
        return solve_all_scenarios(norm, combine, objective, start, **settings)
    q = budget_exponent(combine)
    guess = np.clip(equal_share(norm, q), norm.lo, np.minimum(norm.hi, NO_CEILING)) \
        if start is None else start

    def usage(y: np.ndarray) -> np.ndarray:
        return np.sum((norm.r * y) ** q, axis=1) / np.maximum(norm.capacity, 1e-300)

    working = np.zeros(k_all, dtype=bool)
    working[np.argsort(-usage(guess))[:WORKING_SET // 2]] = True
    for _ in range(2 * k_all):
        rows = np.flatnonzero(working)
        sub = replace(norm, r=norm.r[rows], fixed_y=norm.fixed_y[rows], capacity=norm.capacity[rows])
        raw = solve_all_scenarios(sub, combine, objective, start, **settings)
        used = usage(raw.y)
        violated = np.flatnonzero(~working & (used > 1.0 + 1e-9))
        if violated.size == 0:
            pi = np.zeros(k_all)
            pi[rows] = raw.pi
            return replace(raw, pi=pi)
        working[violated[np.argsort(-used[violated])][:WORKING_SET // 2]] = True
    raise SolverError("constraint generation over the scenarios did not converge")


def solve_all_scenarios(norm: _Normalised, combine: Combine, objective: Objective,
                        start: np.ndarray | None = None, **settings: Any) -> RawSolution:
    """Solve the normalised problem with Clarabel (DPP re-solve of :func:`compiled_problem`).

    Accepts only status ``optimal``. When Clarabel stops at ``optimal_inaccurate`` or
    fails (seen when floors leave the other terms a sliver of the budget, so y spans
    decades), the problem is solved again in z = y/d, an exact change of variables that
    makes every z ≈ 1: d = that inaccurate answer when there is one, else an equal share
    of the budget clipped to the bounds. If no attempt is ``optimal``:
    :class:`SolverError`, or :class:`InfeasibleAllocationError` when Clarabel says so.
    The norm-form dual δ_k becomes π_k = δ_k/(2·√c_k) (RSS). ``start``: a previous answer
    to scale by from the first attempt (a re-solve near it).
    """
    import cvxpy as cp

    n = norm.w.size
    central = np.clip(equal_share(norm, budget_exponent(combine)), np.maximum(norm.lo, 1e-300),
                      np.minimum(norm.hi, NO_CEILING))
    scale, tried_central, status = np.ones(n), False, ""
    if start is not None:
        scale = np.clip(start, np.maximum(norm.lo, 1e-300), np.minimum(norm.hi, NO_CEILING))
    for _ in range(3):
        raw, status = _solve_scaled(norm, combine, objective, scale, settings)
        if status == cp.OPTIMAL and raw is not None:
            return raw
        if status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
            raise InfeasibleAllocationError("the bounds, budgets and extra constraints cannot "
                                            "all hold")
        if raw is not None and status == cp.OPTIMAL_INACCURATE:
            scale = np.clip(raw.y, np.maximum(norm.lo, 1e-300), np.minimum(norm.hi, NO_CEILING))
        elif not tried_central:
            scale, tried_central = central, True
        else:
            break
    raise SolverError(f"Clarabel returned status {status!r} (only 'optimal' is accepted)")


def _solve_scaled(norm: _Normalised, combine: Combine, objective: Objective, d: np.ndarray,
                  settings: dict[str, Any]) -> tuple[RawSolution | None, str]:
    """One Clarabel solve in z = y/d: the answer mapped back to y (None if there is none)
    and cvxpy's status (``solver_error`` when Clarabel failed)."""
    import warnings

    import cvxpy as cp

    c = compiled_problem(norm.w.size, norm.r.shape[0], norm.b.size, combine, objective)
    c.w.value = norm.w if objective == "balanced" else norm.w / d
    c.lo.value = norm.lo / d
    c.hi.value = np.minimum(norm.hi, NO_CEILING) / d
    c.r.value = norm.r * d
    cap = np.maximum(norm.capacity, 0.0)
    c.cap.value = np.sqrt(cap) if combine == "rss" else cap
    if c.a is not None and c.b is not None:
        c.a.value = norm.a * d
        c.b.value = norm.b
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # cvxpy's "may be inaccurate"
            c.problem.solve(solver=cp.CLARABEL, **settings)
    except cp.error.SolverError:
        return None, "solver_error"
    status = str(c.problem.status)
    if c.y.value is None:
        return None, status
    delta = np.array([float(con.dual_value) for con in c.budgets])
    pi = delta / (2.0 * np.sqrt(np.maximum(cap, 1e-300))) if combine == "rss" else delta
    eta = np.asarray(c.rows.dual_value, dtype=float).reshape(-1) if c.rows is not None else np.zeros(0)

    def dual(con: cp.Constraint) -> np.ndarray:
        return np.maximum(np.asarray(con.dual_value, dtype=float).reshape(-1), 0.0) / d

    raw = RawSolution(y=np.asarray(c.y.value, dtype=float) * d, pi=np.maximum(pi, 0.0),
                      eta=np.maximum(eta, 0.0), floor_dual=dual(c.floors),
                      ceiling_dual=dual(c.ceilings))
    return raw, status


@dataclass
class _ActiveSet:
    """Which bounds, budgets and rows are taken as equalities."""

    at_floor: np.ndarray
    at_ceiling: np.ndarray
    budgets: np.ndarray
    rows: np.ndarray


def _active_sets(norm: _Normalised, q: int, objective: Objective, raw: RawSolution,
                 ) -> _ActiveSet:
    """The bounds, budgets and rows active at Clarabel's answer.

    An interior-point answer keeps slack·dual ≈ μ for every constraint, so a constraint
    is taken as active when its dual, as a relative shadow price, exceeds its relative
    slack (the Tapia indicator): floor ν·l/(w·g) > (y − l)/l, ceiling ν·u/(w·g) > (u − y)/u,
    budget q·π_k·c_k/Σ w·g > 1 − h_k/c_k, row η_j·|A_j|·y/Σ w·g > (b_j − A_j·y)/(|A_j|·y).
    """
    y = raw.y
    _, own = _objective_terms(objective, norm.w, y)
    total = float(np.sum(own))
    with np.errstate(divide="ignore", invalid="ignore"):
        floor_ind = raw.floor_dual * norm.lo / own
        ceil_ind = raw.ceiling_dual * norm.hi / own
        at_floor = (norm.lo > 0) & (floor_ind > (y - norm.lo) / norm.lo)
        at_ceiling = ~at_floor & np.isfinite(norm.hi) & (ceil_ind > (norm.hi - y) / norm.hi)
        used = np.sum((norm.r * y) ** q, axis=1)
        budgets = q * raw.pi * norm.capacity / total > 1.0 - used / norm.capacity
        if norm.b.size:
            size = np.abs(norm.a) @ y
            rows = raw.eta * size / total > (norm.b - norm.a @ y) / size
        else:
            rows = np.zeros(0, dtype=bool)
    return _ActiveSet(at_floor, at_ceiling, budgets, rows)


POLISH_ROUNDS = 10
"""Active-set corrections tried by :func:`polish` after Clarabel's first guess."""


def polish(norm: _Normalised, combine: Combine, objective: Objective, raw: RawSolution,
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """Refine Clarabel's answer to rounding error: Newton on the KKT equations of its
    active set, corrected by a primal-dual active-set method.

    Start from the constraints Clarabel's answer is active on (:func:`_active_sets`).
    :func:`_newton` solves the equations of that set; then a bound, budget or row whose
    price came out negative is released, and one the answer violates is enforced, and
    the equations are solved again (at most :data:`POLISH_ROUNDS` times: Clarabel's
    guess is wrong only for constraints within ≈ 1e-4 of being active). Returns
    (y, π, η, at_floor, at_ceiling) once the point passes the KKT check (feasible;
    π, η and bound prices ≥ 0), else None.
    """
    q = budget_exponent(combine)
    active = _active_sets(norm, q, objective, raw)
    y, pi, eta = raw.y.copy(), raw.pi.copy(), raw.eta.copy()
    for _ in range(POLISH_ROUNDS + 1):
        solved = _newton(norm, q, objective, y, pi, eta, active)
        if solved is None:
            return None
        y, pi, eta = solved
        if _kkt_ok(norm, q, objective, y, pi, eta, active.at_floor, active.at_ceiling):
            return y, np.maximum(pi, 0.0), np.maximum(eta, 0.0), active.at_floor, active.at_ceiling
        if not _correct(norm, q, objective, y, pi, eta, active):
            return None
    return None


def _correct(norm: _Normalised, q: int, objective: Objective, y: np.ndarray, pi: np.ndarray,
             eta: np.ndarray, active: _ActiveSet) -> bool:
    """Release constraints with negative prices, enforce violated ones; False if none."""
    _, own = _objective_terms(objective, norm.w, y)
    use = _constraint_use(norm, q, y, pi, eta)
    tol = 1e-12 * float(np.max(own))
    release_floor = active.at_floor & (use - own < -tol)
    release_ceiling = active.at_ceiling & (own - use < -tol)
    free = ~active.at_floor & ~active.at_ceiling
    below = free & (y < norm.lo)
    above = free & (y > norm.hi)
    used = np.sum((norm.r * y) ** q, axis=1)
    release_budget = active.budgets & (pi < -tol)
    enforce_budget = ~active.budgets & (used > norm.capacity)
    release_row = active.rows & (eta < -tol)
    enforce_row = ~active.rows & (norm.a @ y > norm.b) if norm.b.size else active.rows
    changes = [release_floor, release_ceiling, below, above, release_budget, enforce_budget,
               release_row, enforce_row]
    if not any(np.any(c) for c in changes):
        return False
    active.at_floor = (active.at_floor & ~release_floor) | below
    active.at_ceiling = (active.at_ceiling & ~release_ceiling) | above
    active.budgets = (active.budgets & ~release_budget) | enforce_budget
    active.rows = (active.rows & ~release_row) | enforce_row
    return True


def _newton(norm: _Normalised, q: int, objective: Objective, y0: np.ndarray, pi0: np.ndarray,
            eta0: np.ndarray, active: _ActiveSet,
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Solve the KKT equations of ``active`` by Newton's method from (y0, π0, η0).

    Unknowns: y_i of the terms not at a bound, π_k of the active budgets, η_j of the
    active rows. Equations: w_i·φ'(y_i) − Σ_k π_k·q·r_ki^q·y_i^(q−1) − Σ_j η_j·A_ji = 0,
    h_k(y) = c_k, A_j·y = b_j. None when the system is singular or over-determined.
    """
    at_floor, at_ceiling = active.at_floor, active.at_ceiling
    y = np.where(at_floor, norm.lo, np.where(at_ceiling, norm.hi, y0)).astype(float)
    inner = np.flatnonzero(~at_floor & ~at_ceiling)
    y[inner] = np.maximum(y[inner], 1e-300)
    kb, jb = np.flatnonzero(active.budgets), np.flatnonzero(active.rows)
    ni, nk, nj = inner.size, kb.size, jb.size
    if nk + nj > ni:
        return None
    pi = np.where(active.budgets, pi0, 0.0)
    eta = np.where(active.rows, eta0, 0.0) if eta0.size else eta0.copy()
    w = norm.w[inner]
    r_q = norm.r[np.ix_(kb, inner)] ** q
    a_rows = norm.a[np.ix_(jb, inner)]
    for _ in range(50):
        yi = y[inner]
        d1 = w / yi if objective == "balanced" else w / yi**2
        d2 = -w / yi**2 if objective == "balanced" else -2 * w / yi**3
        grad_h = q * r_q * yi ** (q - 1)                         # nk × ni
        stat = d1 - pi[kb] @ grad_h - (eta[jb] @ a_rows if nj else 0.0)
        res_h = np.sum((norm.r[kb] * y) ** q, axis=1) - norm.capacity[kb]
        res_a = norm.a[jb] @ y - norm.b[jb] if nj else np.zeros(0)
        hess = d2 - (q * (q - 1) * (pi[kb] @ (r_q * yi ** (q - 2))) if q > 1 else 0.0)
        jac = np.zeros((ni + nk + nj, ni + nk + nj))
        jac[:ni, :ni] = np.diag(hess)
        jac[:ni, ni:ni + nk] = -grad_h.T
        jac[:ni, ni + nk:] = -a_rows.T
        jac[ni:ni + nk, :ni] = grad_h
        jac[ni + nk:, :ni] = a_rows
        residual = np.concatenate([stat, res_h, res_a])
        try:
            step = np.linalg.solve(jac, -residual)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(step)):
            return None
        dy = step[:ni]
        t = 1.0
        while np.any(yi + t * dy <= 0) and t > 1e-6:
            t *= 0.5
        y[inner] = yi + t * dy
        pi[kb] += t * step[ni:ni + nk]
        if nj:
            eta[jb] += t * step[ni + nk:]
        if np.max(np.abs(t * dy) / y[inner], initial=0.0) < 1e-15 and t == 1.0:
            break
    return y, pi, eta


def _kkt_ok(norm: _Normalised, q: int, objective: Objective, y: np.ndarray, pi: np.ndarray,
            eta: np.ndarray, at_floor: np.ndarray, at_ceiling: np.ndarray,
            tol: float = 1e-9) -> bool:
    """Feasible within ``tol`` and every multiplier ≥ −tol (relative to the objective scale)."""
    try:
        verify(norm, q, y, rtol=tol)
    except SolverError:
        return False
    _, own = _objective_terms(objective, norm.w, y)
    use = _constraint_use(norm, q, y, pi, eta)
    scale = float(np.max(own))
    inner = ~at_floor & ~at_ceiling
    return bool(np.all(pi >= -tol * scale) and np.all(eta >= -tol * scale)
                and np.all(np.where(at_floor, use - own, 0.0) >= -tol * scale)
                and np.all(np.where(at_ceiling, own - use, 0.0) >= -tol * scale)
                and np.all(np.abs(np.where(inner, own - use, 0.0)) <= 1e-7 * scale))


def allocate_clarabel(problem: AllocationProblem, *, polish_result: bool = True,
                      **settings: Any) -> Allocation:
    """The cvxpy + Clarabel path (any number of scenarios, extra rows, either objective).

    Checks feasibility in numpy first; solves the normalised DPP problem
    (:func:`compiled_problem`); accepts only status ``optimal``; polishes on the active
    set (:func:`polish`, unless ``polish_result`` is False); re-checks in numpy.
    ``settings`` go to Clarabel.
    """
    norm = _Normalised.of(problem)
    check_feasible(problem, norm)
    notes: list[str] = []
    if norm.idx.size == 0:
        return _nothing_free(problem, norm, "clarabel")
    raw = solve_clarabel_raw(norm, problem.combine, problem.objective, **settings)
    refined = polish(norm, problem.combine, problem.objective, raw) if polish_result else None
    if refined is None and polish_result:  # once more in z = y/y_raw, where every z ≈ 1
        raw = solve_clarabel_raw(norm, problem.combine, problem.objective, start=raw.y, **settings)
        refined = polish(norm, problem.combine, problem.objective, raw)
    if refined is not None:
        y, pi, eta, at_floor, at_ceiling = refined
    else:
        y, pi, eta = raw.y, raw.pi, raw.eta
        if polish_result:
            y = use_the_budget(norm, problem.q, y)
            notes.append("the Clarabel answer could not be polished (degenerate active set): "
                         "its free tolerances were scaled up together until a budget binds; "
                         "they may differ from the optimum by about 1e-3 relative")
        guess = _active_sets(norm, problem.q, problem.objective, replace(raw, y=y))
        at_floor, at_ceiling = guess.at_floor, guess.at_ceiling
    return _assemble(problem, norm, y, pi, eta, at_floor, at_ceiling, method="clarabel",
                     status="optimal", polished=refined is not None, notes=notes)


def use_the_budget(norm: _Normalised, q: int, y: np.ndarray) -> np.ndarray:
    """y with its free shares below their ceilings scaled by one common factor t ≥ 1 until
    the first budget (or a ceiling) binds: both objectives improve with every y_i, so a
    feasible answer that leaves budget unused is improved without leaving the feasible set.

    t is the largest factor with h_k(y(t)) ≤ c_k for every k, y_i(t) = min(t·y_i, u'_i),
    found by bisection on [1, max u'/y] (60 halvings: to rounding). Rows are not
    considered: with extra rows the answer is returned as it is.
    """
    if norm.a.size:
        return y
    hi = np.minimum(norm.hi, NO_CEILING)

    def fits(t: float) -> bool:
        z = np.minimum(t * y, hi)
        return bool(np.all(np.sum((norm.r * z) ** q, axis=1) <= norm.capacity * (1 + 1e-12)))

    low, high = 1.0, float(np.max(hi / np.maximum(y, 1e-300)))
    if not fits(low) or high <= low:
        return y
    for _ in range(60):
        mid = math.sqrt(low * high) if high / low > 4 else 0.5 * (low + high)
        low, high = (mid, high) if fits(mid) else (low, mid)
    return np.minimum(low * y, hi)


def choose_method(problem: AllocationProblem) -> Literal["exact", "clarabel"]:
    """``exact`` for one scenario and no extra rows (either objective: the KKT conditions are
    separable for both); else ``clarabel``. Where both apply the exact answer is the one to
    give: Clarabel's is accurate to ≈ 1e-4 when its active set cannot be polished."""
    simple = problem.n_scenarios == 1 and not problem.constraints
    return "exact" if simple else "clarabel"


def allocate(problem: AllocationProblem, method: Method = "auto") -> Allocation:
    """Solve the inverse problem by ``method`` (``auto``: :func:`choose_method`)."""
    chosen = choose_method(problem) if method == "auto" else method
    if chosen == "exact":
        return allocate_exact(problem)
    if chosen == "clarabel":
        return allocate_clarabel(problem)
    raise ValueError(f"unknown method {method!r}")
