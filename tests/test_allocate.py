"""The inverse problem on plain arrays: the exact path, the Clarabel path, and their agreement."""

import math
import subprocess
import sys

import numpy as np
import pytest

from gyroreq.model.combination import combine_rss
from gyroreq.solve.allocate import (
    AllocationProblem,
    InfeasibleAllocationError,
    LinearConstraint,
    allocate,
    allocate_clarabel,
    allocate_exact,
    choose_method,
    exact_tolerances,
    minimum_target,
    solve_separable,
)

N = 11


def random_problem(rng: np.random.Generator, *, combine: str, objective: str = "balanced",
                   scenarios: int = 1) -> AllocationProblem:
    """An ill-scaled instance: s in 1e-8…1e3, floors, ceilings, fixed terms, weights."""
    s = rng.permutation(np.concatenate([[1e-8, 1e3], 10 ** rng.uniform(-8, 3, N - 2)]))
    sens = s * (rng.uniform(0.3, 1.0, (scenarios, N)) if scenarios > 1 else 1.0)
    target = 10 ** rng.uniform(-5, -2)
    typical = 1 / math.sqrt(N) if combine == "rss" else 1 / N  # a balanced share
    free = rng.random(N) > 0.15
    values = np.where(~free, rng.uniform(0, 1.2, N) * typical * target / s, 0.0)
    lower = np.where(rng.random(N) < 0.3, rng.uniform(0, 1.2, N) * typical * target / s, 0.0)
    upper = np.where(rng.random(N) < 0.3, rng.uniform(0.2, 1.3, N) * typical * target / s, np.inf)
    upper = np.maximum(upper, 1.5 * lower)
    weights = np.where(rng.random(N) < 0.5, rng.uniform(0.2, 5, N), 1.0)
    return AllocationProblem(np.squeeze(sens) if scenarios == 1 else sens, target, free=free,
                             values=values, lower=lower, upper=upper, weights=weights,
                             combine=combine, objective=objective)


def feasible_instances(seed: int, count: int, **kwargs):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        problem = random_problem(rng, **kwargs)
        try:
            out.append((problem, allocate_exact(problem)))
        except InfeasibleAllocationError:
            continue
    return out


def rel_diff(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    both_inf = np.isinf(a) & np.isinf(b)
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.where(both_inf, 0.0, np.abs(a - b) / np.maximum(np.abs(b), 1e-300))
    return float(np.max(d, initial=0.0))


# --------------------------------------------------------------------------- agreement

@pytest.mark.parametrize(("seed", "combine", "objective"), [
    (1, "rss", "balanced"), (2, "sum", "balanced"),
    (3, "rss", "reciprocal-cost"), (4, "sum", "reciprocal-cost")])
def test_exact_and_clarabel_agree_on_random_ill_scaled_instances(seed, combine, objective):
    # 4 × 60 = 240 feasible instances in all
    cases = feasible_instances(seed, 60, combine=combine, objective=objective)
    floors = ceilings = fixed = weighted = 0
    worst = worst_price = 0.0
    for problem, exact in cases:
        clarabel = allocate_clarabel(problem)
        assert clarabel.method == "clarabel" and clarabel.status == "optimal"
        assert clarabel.polished
        worst = max(worst, rel_diff(clarabel.tolerance, exact.tolerance))
        scale = np.maximum(np.abs(exact.shadow_price), problem.weights.max() * 1e-6)
        worst_price = max(worst_price, float(np.max(np.abs(clarabel.shadow_price - exact.shadow_price)
                                                    / scale)))
        assert clarabel.budget_shadow_price == pytest.approx(exact.budget_shadow_price, rel=1e-6)
        assert clarabel.binding == exact.binding
        floors += exact.binding.count("min")
        ceilings += exact.binding.count("max")
        fixed += exact.binding.count("fixed")
        weighted += int(np.any(problem.weights[problem.free] != 1))
        s = problem.sensitivities[0]
        assert s.min() == 1e-8 and s.max() == 1e3  # ill-scaled indeed
    assert worst <= 1e-6
    assert worst_price <= 1e-6
    assert floors > 20 and ceilings > 20 and fixed > 20 and weighted > 20


def test_raw_clarabel_is_close_and_polishing_only_refines_it():
    for problem, exact in feasible_instances(7, 20, combine="rss"):
        raw = allocate_clarabel(problem, polish_result=False)
        assert not raw.polished
        assert rel_diff(raw.tolerance, exact.tolerance) < 1e-3
        assert np.max(raw.totals) <= problem.target * (1 + 1e-6)


@pytest.mark.parametrize("combine", ["rss", "sum"])
def test_bounds_within_clarabels_accuracy_of_being_active_are_polished(combine):
    # Clarabel's raw answer (≈ 1e-4 relative) cannot tell whether these bounds bind:
    # the active-set correction of the polish must still find the exact answer.
    share = 1 / math.sqrt(N) if combine == "rss" else 1 / N
    s = np.logspace(-8, 3, N)
    y_upper = np.full(N, np.inf)
    y_lower = np.zeros(N)
    y_upper[0], y_upper[1] = share * (1 + 3e-5), share * (1 - 3e-5)
    y_lower[2], y_lower[3] = share * (1 - 3e-5), share * (1 + 3e-5)
    problem = AllocationProblem(s, 1.0, lower=y_lower / s, upper=y_upper / s, combine=combine)
    exact = allocate_exact(problem)
    assert exact.binding[:4] == (None, "max", None, "min")
    result = allocate_clarabel(problem)
    assert result.polished and result.binding == exact.binding
    assert rel_diff(result.tolerance, exact.tolerance) < 1e-12


def test_vectorised_exact_path_matches_the_single_instance_path():
    rng = np.random.default_rng(3)
    m = 50
    s = 10 ** rng.uniform(-8, 3, (m, N))
    target = 10 ** rng.uniform(-5, -2, m)
    per_unit = target[:, None] / s
    lower = np.where(rng.random((m, N)) < 0.3, rng.uniform(0, 0.2, (m, N)), 0.0) * per_unit
    upper = np.where(rng.random((m, N)) < 0.3, rng.uniform(0.05, 0.4, (m, N)), np.inf) * per_unit
    upper = np.maximum(upper, 1.5 * lower)
    weights = rng.uniform(0.3, 3, (m, N))
    free = rng.random((m, N)) > 0.2
    values = rng.uniform(0, 0.2, (m, N)) * per_unit
    for combine in ("rss", "sum"):
        x = exact_tolerances(s, target, lower=lower, upper=upper, weights=weights, free=free,
                             values=values, combine=combine)
        feasible = 0
        for i in range(m):
            problem = AllocationProblem(s[i], target[i], lower=lower[i], upper=upper[i],
                                        weights=weights[i], free=free[i], values=values[i],
                                        combine=combine)
            try:
                single = allocate_exact(problem)
            except InfeasibleAllocationError:
                assert np.all(np.isnan(x[i]))
                continue
            feasible += 1
            assert rel_diff(x[i], single.tolerance) < 1e-12
        assert feasible > m // 2


def test_solve_separable_marks_infeasible_and_slack_rows():
    a = np.ones((3, 2))
    lower = np.array([[0.8, 0.8], [0.0, 0.0], [0.1, 0.1]])
    upper = np.array([[1.0, 1.0], [0.3, 0.3], [np.inf, np.inf]])
    sol = solve_separable(a, lower, upper, np.ones(3), 2)
    assert list(sol.feasible) == [False, True, True]
    assert np.isinf(sol.lam[1]) and np.allclose(sol.y[1], 0.3) and sol.at_ceiling[1].all()
    assert sol.y[2] == pytest.approx([math.sqrt(0.5)] * 2)


# --------------------------------------------------------------------------- closed forms

@pytest.mark.parametrize("objective", ["balanced", "reciprocal-cost"])
@pytest.mark.parametrize(("combine", "share"), [("rss", 1 / math.sqrt(N)), ("sum", 1 / N)])
def test_equal_weights_no_bounds_give_equal_shares(combine, share, objective):
    s = np.logspace(-8, 3, N)
    target = 3 * math.pi / 180 / 60
    problem = AllocationProblem(s, target, combine=combine, objective=objective)
    for method in ("exact", "clarabel"):
        result = allocate(problem, method=method)
        assert result.tolerance == pytest.approx(share * target / s, rel=1e-9)
        assert result.contribution[0] == pytest.approx(np.full(N, share * target), rel=1e-9)
        assert result.totals[0] == pytest.approx(target, rel=1e-12)
        assert result.binding == (None,) * N
        assert np.all(result.shadow_price == 0)
        # loosening the target by 1 % loosens each of the N tolerances by 1 %
        expected = N if objective == "balanced" else 1.0
        assert result.budget_shadow_price == pytest.approx(expected, rel=1e-7)
        assert result.single_term_tolerance == pytest.approx(target / s)


def test_weights_scale_shares_as_the_kkt_conditions_say():
    s = np.ones(3)
    problem = AllocationProblem(s, 1.0, weights=[1.0, 4.0, 9.0])
    y = allocate_exact(problem).tolerance
    assert y / y[0] == pytest.approx([1, 2, 3])      # λ·√w_i
    y = allocate_exact(AllocationProblem(s, 1.0, weights=[1, 2, 3], combine="sum")).tolerance
    assert y == pytest.approx([1 / 6, 2 / 6, 3 / 6])  # λ·w_i


def test_fixed_terms_use_budget_and_get_its_price():
    s = np.array([2.0, 1.0, 1.0])
    problem = AllocationProblem(s, 1.0, free=[False, True, True], values=[0.3, 0, 0])
    for method in ("exact", "clarabel"):
        result = allocate(problem, method=method)
        assert result.tolerance[0] == 0.3
        assert result.tolerance[1:] == pytest.approx([math.sqrt(0.64 / 2)] * 2)
        assert result.binding == ("fixed", None, None)
        # tightening the fixed term by 1 % frees 2·0.36 % of the variance budget; π = 1/0.64
        assert result.shadow_price[0] == pytest.approx(0.36 * 2 / 0.64 / 1, rel=1e-7)


def objective_of(p: AllocationProblem) -> float:
    """Σ w log x in SI (balanced) or −log C (reciprocal-cost), as the shadow prices are defined."""
    r = allocate_exact(p)
    if p.objective == "balanced":
        return float(np.sum(p.weights[p.free] * np.log(r.tolerance[p.free])))
    return -math.log(r.objective_value)


def test_shadow_prices_match_finite_differences():
    eps = 1e-6
    checked = 0
    for objective in ("balanced", "reciprocal-cost"):
        for problem, base in feasible_instances(5, 15, combine="rss", objective=objective):
            f0 = objective_of(problem)
            for i, kind in enumerate(base.binding):
                if kind is None:
                    continue
                lower, upper, values = (problem.lower.copy(), problem.upper.copy(),
                                        problem.values.copy())
                if kind == "min":
                    lower[i] *= 1 - eps
                elif kind == "max":
                    upper[i] *= 1 + eps
                else:
                    values[i] *= 1 - eps
                moved = AllocationProblem(problem.sensitivities, problem.target, free=problem.free,
                                          values=values, lower=lower, upper=upper,
                                          weights=problem.weights, combine="rss",
                                          objective=objective)
                numeric = (objective_of(moved) - f0) / eps
                assert numeric == pytest.approx(base.shadow_price[i], rel=1e-3, abs=1e-6)
                checked += 1
            looser = AllocationProblem(problem.sensitivities, problem.target * (1 + eps),
                                       free=problem.free, values=problem.values, lower=problem.lower,
                                       upper=problem.upper, weights=problem.weights,
                                       combine="rss", objective=objective)
            if objective == "reciprocal-cost":
                continue  # the costs c_i = w_i·T/s̄_i themselves move with T
            numeric = (objective_of(looser) - f0) / eps
            assert numeric == pytest.approx(base.budget_shadow_price, rel=1e-3, abs=1e-6)
    assert checked > 40


# --------------------------------------------------------------------------- infeasible / slack

def test_floors_exceeding_the_target_are_infeasible_with_shares_and_minimum_target():
    s = np.array([1.0, 1.0, 1.0])
    problem = AllocationProblem(s, 1.0, free=[True, True, False], lower=[0.8, 0.1, 0],
                                values=[0, 0, 0.7], names=("a", "b", "c"))
    with pytest.raises(InfeasibleAllocationError) as info:
        allocate(problem)
    err = info.value
    assert err.exit_code == 3
    assert list(err.shares) == ["a", "c", "b"]
    assert err.shares["a"] == pytest.approx(0.64) and err.shares["c"] == pytest.approx(0.49)
    assert err.kinds == {"a": "min", "c": "fixed", "b": "min"}
    assert err.minimum_target == pytest.approx(math.sqrt(0.64 + 0.49 + 0.01))
    assert err.minimum_target == pytest.approx(minimum_target(problem))
    assert "a (min) 64.0%" in str(err) and "c (fixed) 49.0%" in str(err)
    with pytest.raises(InfeasibleAllocationError):
        allocate_clarabel(problem)


def test_exactly_used_budget_with_an_unfloored_term_is_infeasible():
    problem = AllocationProblem([1.0, 1.0], 1.0, free=[False, True], values=[1.0, 0])
    with pytest.raises(InfeasibleAllocationError, match="any target above"):
        allocate(problem)


def test_infeasible_in_one_scenario_is_named():
    sens = np.array([[1.0, 1.0], [3.0, 1.0]])
    problem = AllocationProblem(sens, 1.0, free=[False, True], values=[0.5, 0],
                                scenario_names=("base", "north"))
    with pytest.raises(InfeasibleAllocationError, match="in north") as info:
        allocate(problem)
    assert info.value.scenario == 1
    assert info.value.minimum_target == pytest.approx(1.5)


def test_conflicting_extra_constraints_are_infeasible():
    rows = (LinearConstraint([1.0, 0.0], -0.1, "negative"),)
    problem = AllocationProblem([1.0, 1.0], 1.0, constraints=rows)
    with pytest.raises(InfeasibleAllocationError):
        allocate(problem)


def test_ceilings_that_make_the_budget_unreachable():
    s = np.array([1.0, 2.0, 3.0])
    problem = AllocationProblem(s, 1.0, upper=[0.1, 0.1, 0.1])
    for method in ("exact", "clarabel"):
        result = allocate(problem, method=method)
        assert result.tolerance == pytest.approx([0.1, 0.1, 0.1], rel=1e-9)
        assert result.binding == ("max", "max", "max")
        assert not result.budget_binds and result.budget_shadow_price == pytest.approx(0, abs=1e-9)
        assert result.totals[0] == pytest.approx(math.sqrt(0.01 + 0.04 + 0.09), rel=1e-9)
        assert result.shadow_price == pytest.approx([1.0, 1.0, 1.0], rel=1e-6)


def test_zero_sensitivity_terms_take_their_ceiling():
    problem = AllocationProblem([1.0, 0.0, 0.0], 1.0, upper=[np.inf, 5.0, np.inf])
    result = allocate(problem)
    assert result.tolerance[0] == pytest.approx(1.0)
    assert result.tolerance[1] == 5.0 and np.isinf(result.tolerance[2])
    assert np.isinf(result.single_term_tolerance[1])


def test_bad_problems_are_value_errors():
    with pytest.raises(ValueError, match="floor above ceiling for b"):
        AllocationProblem([1, 1], 1.0, lower=[0, 2], upper=[1, 1], names=("a", "b"))
    with pytest.raises(ValueError, match="weights"):
        AllocationProblem([1, 1], 1.0, weights=[1, -1])
    with pytest.raises(ValueError, match="target"):
        AllocationProblem([1, 1], 0.0)
    with pytest.raises(ValueError, match="exact path"):
        allocate_exact(AllocationProblem([[1, 1], [2, 1]], 1.0))


# --------------------------------------------------------------------------- scenarios, rows

def test_several_scenarios_are_all_satisfied_and_one_binds():
    rng = np.random.default_rng(21)
    done = 0
    while done < 30:
        combine = ("rss", "sum")[done % 2]
        problem = random_problem(rng, combine=combine, scenarios=3)
        try:
            result = allocate(problem)
        except InfeasibleAllocationError:
            continue
        done += 1
        assert result.method == "clarabel" and result.polished
        assert np.all(result.totals <= problem.target * (1 + 1e-9))
        x = result.tolerance
        for k in range(3):
            direct = problem.sensitivities[k] * np.where(np.isinf(x), 0, x)
            total = np.sqrt(np.sum(direct**2)) if combine == "rss" else np.sum(direct)
            assert total == pytest.approx(result.totals[k], rel=1e-12)
        free = problem.free
        assert np.all(x[free] >= problem.lower[free] * (1 - 1e-12))
        assert np.all(x[free] <= problem.upper[free] * (1 + 1e-12))
        if result.budget_binds:
            assert result.worst_total == pytest.approx(problem.target, rel=1e-9)
        if result.binding_scenarios.sum() == 1:
            # only one budget binds: the answer is that scenario's own exact answer
            k = int(np.argmax(result.binding_scenarios))
            alone = AllocationProblem(problem.sensitivities[k], problem.target, free=free,
                                      values=problem.values, lower=problem.lower,
                                      upper=problem.upper, weights=problem.weights,
                                      combine=combine)
            assert rel_diff(result.tolerance, allocate_exact(alone).tolerance) < 1e-9


def test_two_binding_scenarios_share_the_budget_price():
    # term 0 matters at site A, term 1 at site B: both budgets bind
    sens = np.array([[1.0, 0.2, 1.0], [0.2, 1.0, 1.0]])
    result = allocate(AllocationProblem(sens, 1.0, scenario_names=("A", "B")))
    assert result.binding_scenarios.tolist() == [True, True]
    assert result.totals == pytest.approx([1.0, 1.0], rel=1e-12)
    assert result.tolerance[0] == pytest.approx(result.tolerance[1], rel=1e-12)  # symmetry
    assert result.scenario_shadow_price.sum() == pytest.approx(result.budget_shadow_price)
    assert result.budget_shadow_price == pytest.approx(3.0, rel=1e-9)  # Σ w: every x scales


def test_extra_linear_constraint_closed_form():
    # max log x0 + log x1, x0² + x1² ≤ 1, x0 ≤ x1/2  →  x = (1/√5, 2/√5)
    rows = (LinearConstraint([1.0, -0.5], 0.0, "x0 <= x1/2"),)
    problem = AllocationProblem([1.0, 1.0], 1.0, constraints=rows)
    assert choose_method(problem) == "clarabel"
    result = allocate(problem)
    assert result.tolerance == pytest.approx([1 / math.sqrt(5), 2 / math.sqrt(5)], rel=1e-12)
    assert result.constraint_shadow_price[0] > 0


def test_method_choice():
    assert choose_method(AllocationProblem([1, 2], 1.0)) == "exact"
    assert choose_method(AllocationProblem([1, 2], 1.0, objective="reciprocal-cost")) == "exact"
    assert choose_method(AllocationProblem([[1, 2], [2, 1]], 1.0)) == "clarabel"


def test_exact_path_does_not_import_cvxpy():
    code = ("import sys; from gyroreq.solve.allocate import AllocationProblem, allocate; "
            "allocate(AllocationProblem([1.0, 2.0], 1.0)); print('cvxpy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("objective", ["balanced", "reciprocal-cost"])
@pytest.mark.parametrize("scale", [1e-300, 1e-12, 1e12, 1e299, 1e308])
def test_uniform_weights_of_any_scale_give_the_answer_for_one(objective, scale):
    """Every objective is scale-invariant in its weights: tolerances, totals and the relative
    shadow prices do not depend on a common factor. With no bounds and equal weights, RSS
    tolerances are target/(√N·s_i) (each term target/√N), so the budget is used in full."""
    s = 10 ** np.linspace(-6, 2, N)
    target = 1e-3
    base = allocate(AllocationProblem(s, target, objective=objective))
    scaled = allocate(AllocationProblem(s, target, weights=np.full(N, scale), objective=objective))
    np.testing.assert_allclose(base.tolerance, target / (math.sqrt(N) * s), rtol=1e-6)
    np.testing.assert_allclose(scaled.tolerance, base.tolerance, rtol=1e-6)
    assert float(combine_rss(s * scaled.tolerance)) == pytest.approx(target, rel=1e-6)
    if objective == "reciprocal-cost":  # prices relative to C = Σ w/x: free of the scale
        assert scaled.budget_shadow_price == pytest.approx(base.budget_shadow_price, rel=1e-6)
    elif N * scale < 1e300:  # ∂(Σ w log x)/∂log target = Σ w_i = N·scale at an interior optimum
        assert scaled.budget_shadow_price == pytest.approx(N * scale, rel=1e-6)


# --------------------------------------------------------------------------- many scenarios

@pytest.mark.parametrize("combine", ["rss", "sum"])
@pytest.mark.parametrize("objective", ["balanced", "reciprocal-cost"])
def test_constraint_generation_gives_the_full_problems_answer(monkeypatch, combine, objective):
    """Beyond WORKING_SET scenarios the budgets are generated as they bind; the answer must be
    the one of the problem with every budget given to Clarabel at once (60 scenarios: the
    full formulation still solves)."""
    import gyroreq.solve.allocate as allocate_module

    rng = np.random.default_rng(7)
    problem = random_problem(rng, combine=combine, scenarios=60)
    problem = AllocationProblem(problem.sensitivities, problem.target, free=problem.free,
                                values=problem.values, lower=problem.lower, upper=problem.upper,
                                weights=problem.weights, combine=combine, objective=objective)
    generated = allocate(problem)
    monkeypatch.setattr(allocate_module, "WORKING_SET", 10**6)
    full = allocate(problem)
    assert generated.polished and full.polished
    np.testing.assert_allclose(generated.tolerance, full.tolerance, rtol=1e-8)
    np.testing.assert_array_equal(generated.binding_scenarios, full.binding_scenarios)


def test_a_thousand_scenarios_are_solved_and_verified():
    """1000 scenarios (the model's 11 terms at 1000 random operating points) solve, and every
    budget holds when recomputed here; the binding ones have a positive price."""
    rng = np.random.default_rng(11)
    base = 10.0 ** rng.uniform(-6, 0, size=N)
    sens = base * rng.uniform(0.5, 1.5, size=(1000, N))
    result = allocate(AllocationProblem(sens, 1e-3))
    totals = np.sqrt(np.sum((sens * result.tolerance) ** 2, axis=1))
    assert np.all(totals <= 1e-3 * (1 + 1e-9))
    assert totals.max() == pytest.approx(1e-3, rel=1e-9)
    assert result.polished and result.binding_scenarios.any()
    assert np.all(result.scenario_shadow_price[result.binding_scenarios] > 0)
    assert np.all(result.scenario_shadow_price[~result.binding_scenarios] == 0)
