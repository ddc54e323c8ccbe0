"""Benchmark: the batched evaluations of the model against the point-by-point ones.

Each case runs batched and point by point in turn, ``--repeat`` times (median of each), every
run cold (the model's memos cleared first):

* ``readiness``: :func:`gyroreq.solve.inverse.solve_readiness` against the search it replaced,
  golden-section on log T for the least and bisection for the crossing, one alignment time at
  a time (:func:`pointwise_readiness`), on specs/north-finder.yaml made a three-axis north
  finder (two positions, a heading grid) with the vertical rate measured (no T meets the
  requirement) and known, and on the single-gyro north finder itself;
* ``report``: ``gyroreq report specs/north-finder.yaml`` with the triad and the vertical rate
  measured (several readiness searches: the procedures and what lifts the floor), against the
  same report with :func:`pointwise_readiness`;
* ``range``: :func:`gyroreq.solve.latitude_range.allocate_over_range` over 40–60° (the
  Cyclone-4 sensors, 0.75° · sec φ, worst heading), against the same with each latitude
  evaluated alone;
* ``sweep``: :func:`gyroreq.analyses.sweep.run_sweep` of the three-axis north finder over
  ``alignment.time`` (10–300 min) and ``site.latitude`` (0–80°), ``--steps`` points, against
  one point at a time.

Prints the medians, their ratio (point by point / batched) and the largest relative difference
of the answers: readiness time, least total, the range's tolerances and the sweep's ΔA.

    .venv/bin/python benchmarks/readiness.py [--repeat 3] [--steps 65] [--only readiness range]

Exits 1 when an answer differs by more than its tolerance (readiness time 1e-9, least total
1e-12, tolerances 1e-9, sweep values 1e-12) or a batched run is the slower.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import statistics
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
TRIAD = ("alignment.configuration=three-axis",)
TOLERANCE = {"time": 1e-9, "least": 1e-12, "tolerances": 1e-9, "sweep": 1e-12}


# --------------------------------------------------------------------------- references

def pointwise_shortest_time(total: Callable[[float], float], target: float, lo: float, hi: float,
                            rtol: float = 1e-10) -> tuple[float | None, float, float]:
    """The readiness search before the batches: (shortest T with total(T) ≤ target, or None;
    the least total; its T), golden-section search on log T for the least (to 1e-12 in log T),
    then bisection on log T to its left for the crossing, one T at a time."""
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
    least, t_best = min((total(t), t) for t in (lo, t_best, hi))
    if least > target:
        return None, least, t_best
    low, high = lo, t_best
    if total(low) <= target:
        return low, least, t_best
    while high / low - 1.0 > rtol:
        mid = math.sqrt(low * high)
        low, high = (low, mid) if total(mid) <= target else (mid, high)
    return high, least, t_best


def pointwise_readiness(spec: Any, rtol: float = 1e-10) -> Any:
    """:func:`gyroreq.solve.inverse.solve_readiness` with :func:`pointwise_shortest_time` and
    one model evaluation per alignment time (its curve and floor likewise)."""
    from gyroreq.model import sensitivities
    from gyroreq.model.combination import combine_rss, combine_sum, contributions
    from gyroreq.solve.inverse import T_MAX, T_MIN, Readiness, floor_terms

    req = spec.requirement
    values = spec.values_si()
    combine = combine_rss if req.combine == "rss" else combine_sum

    def errors(t: float) -> np.ndarray:
        return contributions(sensitivities(spec.op.with_(alignment_time=t), spec.options), values)

    def total(t: float) -> float:
        return float(combine(errors(t)))

    base = spec.op.alignment_time
    turning = spec.op.procedure.turns * spec.op.procedure.index_time
    t_star, limit, t_least = pointwise_shortest_time(total, req.azimuth, turning + T_MIN, T_MAX,
                                                     rtol)
    floor: tuple[tuple[str, float], ...] = ()
    if t_star is None:
        grid = [base * f for f in (0.25, 1.0, 4.0, 16.0, 64.0)]
        floor = floor_terms(np.asarray(errors(t_least), dtype=float), req.combine)
    else:
        grid = sorted({t_star * f for f in (0.25, 0.5, 1.0, 2.0, 4.0)} | {base})
    curve = [(t, total(t)) for t in grid if t > turning]
    return Readiness(t_star is not None, t_star, limit, req.azimuth, req.combine, base, curve,
                     floor)


def pointwise_over_latitude(op: Any, options: Any, latitudes: Any,
                            gravities: Any = None) -> np.ndarray:
    """:func:`gyroreq.model.sensitivities_over_latitude`, one latitude at a time."""
    from gyroreq.model import sensitivities

    gs = [op.gravity] * len(latitudes) if gravities is None else gravities
    return np.array([sensitivities(op.with_(latitude=float(p), gravity=float(g)), options)
                     for p, g in zip(latitudes, gs, strict=True)])


@contextlib.contextmanager
def patched(*changes: tuple[Any, str, Any]) -> Iterator[None]:
    """Set ``module.name = value`` for each change, restored on leaving."""
    saved = [(module, name, getattr(module, name)) for module, name, _ in changes]
    try:
        for module, name, value in changes:
            setattr(module, name, value)
        yield
    finally:
        for module, name, value in saved:
            setattr(module, name, value)


def clear_memos() -> None:
    """Forget every memoised model evaluation and linearisation (a cold run)."""
    import gyroreq.model as model
    import gyroreq.model.strict as strict

    for module in (model, strict):
        for value in list(vars(module).values()):
            if hasattr(value, "cache_clear"):
                value.cache_clear()


# --------------------------------------------------------------------------- cases

def rel(a: float | None, b: float | None) -> float:
    if a is None or b is None:
        return 0.0 if a is b else math.inf
    return abs(a - b) / abs(b) if b else abs(a)


def max_rel(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    same = (a == b) | (np.isnan(a) & np.isnan(b))
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.where(same, 0.0, np.abs(a - b) / np.abs(b))
    return float(np.max(d, initial=0.0))


def readiness_case(overrides: tuple[str, ...]) -> Callable[[bool], Any]:
    from gyroreq.inputs.spec import load_spec
    from gyroreq.solve.inverse import solve_readiness

    spec = load_spec(ROOT / "specs" / "north-finder.yaml", overrides=list(overrides))
    return lambda batched: (solve_readiness if batched else pointwise_readiness)(spec)


def compare_readiness(batched: Any, pointwise: Any) -> dict[str, float]:
    return {"time": rel(batched.alignment_time, pointwise.alignment_time),
            "least": rel(batched.limit, pointwise.limit)}


def report_case(tmp: Path) -> Callable[[bool], Any]:
    import gyroreq.solve.inverse as inverse
    import gyroreq.solve.procedures as procedures
    from gyroreq.cli import main

    args = ["report", str(ROOT / "specs" / "north-finder.yaml"), "--set", TRIAD[0],
            "--set", "alignment.vertical_rate=measured", "-o", str(tmp / "report.json")]

    def run(batched: bool) -> Any:
        if batched:
            main(args)
        else:
            with patched((inverse, "solve_readiness", pointwise_readiness),
                         (procedures, "solve_readiness", pointwise_readiness)):
                main(args)
        return yaml.safe_load((tmp / "report.json").read_text(encoding="utf-8"))
    return run


def compare_report(batched: Any, pointwise: Any) -> dict[str, float]:
    """The readiness times (with what lifts a floor) and the least totals of the report's
    procedures."""
    times: list[float] = []
    least: list[float] = []
    rows = zip(batched["procedures"]["rows"], pointwise["procedures"]["rows"], strict=True)
    for a, b in rows:
        times.append(rel(a["readiness_s"], b["readiness_s"]))
        least.append(rel(a["limit_arcmin"], b["limit_arcmin"]))
        times += [rel(x["readiness_s"], y["readiness_s"])
                  for x, y in zip(a["lifts"], b["lifts"], strict=True)]
    return {"time": max(times, default=0.0), "least": max(least, default=0.0)}


def range_case(tmp: Path) -> Callable[[bool], Any]:
    import gyroreq.solve.latitude_range as latitude_range
    from gyroreq.inputs.spec import load_spec

    cyclone = yaml.safe_load((ROOT / "specs" / "cyclone4.yaml").read_text(encoding="utf-8"))
    data = {"gyroreq": 1, "name": "Cyclone-4 sensors over 40-60 deg",
            "site": {"latitude": ["40 deg", "60 deg"]},
            "alignment": {"time": "6 min", "max_tilt": "5 deg", "heading": "worst"},
            "requirement": {"azimuth": "0.75 deg * sec(latitude)"}, "sensors": cyclone["sensors"]}
    path = tmp / "range.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    spec = load_spec(path)

    def run(batched: bool) -> Any:
        if batched:
            return latitude_range.allocate_over_range(spec)
        with patched((latitude_range, "sensitivities_over_latitude", pointwise_over_latitude)):
            return latitude_range.allocate_over_range(spec)
    return run


def compare_range(batched: Any, pointwise: Any) -> dict[str, float]:
    return {"tolerances": max_rel(batched.inverse.tolerances_si(),
                                  pointwise.inverse.tolerances_si())}


def sweep_case(field: str, start: float, stop: float, steps: int) -> Callable[[bool], Any]:
    import gyroreq.analyses.sweep as sweep
    from gyroreq.inputs.spec import load_spec

    spec = load_spec(ROOT / "specs" / "north-finder.yaml", overrides=list(TRIAD))

    def run(batched: bool) -> Any:
        if batched:
            return sweep.run_sweep(spec, field, start, stop, steps)
        with patched((sweep, "BATCHES", {})):  # every point its own unit of work
            return sweep.run_sweep(spec, field, start, stop, steps)
    return run


def compare_sweep(batched: Any, pointwise: Any) -> dict[str, float]:
    return {"sweep": max_rel(batched.errors, pointwise.errors)}


def timed(run: Callable[[bool], Any], batched: bool) -> tuple[float, Any]:
    clear_memos()
    start = time.perf_counter()
    out = run(batched)
    return time.perf_counter() - start, out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--steps", type=int, default=65, help="points of each sweep")
    parser.add_argument("--only", nargs="+", choices=("readiness", "report", "range", "sweep"),
                        default=("readiness", "report", "range", "sweep"))
    args = parser.parse_args(argv)

    import gyroreq.cli  # noqa: F401  (imports outside the timings)

    tmp = Path(tempfile.mkdtemp(prefix="gyroreq-bench-"))
    cases: list[tuple[str, str, Callable[[bool], Any], Callable[[Any, Any], dict[str, float]]]] = []
    if "readiness" in args.only:
        for label, overrides in (
                ("triad, 2 positions, vertical rate measured (no T)",
                 (*TRIAD, "alignment.vertical_rate=measured")),
                ("triad, 2 positions, vertical rate known", (*TRIAD, "alignment.vertical_rate=known")),
                ("one gyro, 2 positions", ())):
            cases.append(("readiness", label, readiness_case(overrides), compare_readiness))
    if "report" in args.only:
        cases.append(("report", "north finder triad, vertical rate measured", report_case(tmp),
                      compare_report))
    if "range" in args.only:
        cases.append(("range", "Cyclone-4 over 40-60 deg, worst heading", range_case(tmp),
                      compare_range))
    if "sweep" in args.only:
        cases.append(("sweep", f"triad over alignment.time, {args.steps} points",
                      sweep_case("alignment.time", 600.0, 18000.0, args.steps), compare_sweep))
        cases.append(("sweep", f"triad over site.latitude, {args.steps} points",
                      sweep_case("site.latitude", 0.0, math.radians(80.0), args.steps),
                      compare_sweep))

    failed = False
    print(f"median of {args.repeat} cold runs each; ratio = point by point / batched")
    print(f"{'use':<10} {'case':<52} {'point s':>8} {'batch s':>8} {'ratio':>6}  largest differences")
    for kind, label, run, compare in cases:
        run(True)  # warm-up: imports, the spec
        pairs = [(timed(run, False), timed(run, True)) for _ in range(args.repeat)]
        point = statistics.median(p[0] for p, _ in pairs)
        batch = statistics.median(b[0] for _, b in pairs)
        diffs = compare(pairs[-1][1][1], pairs[-1][0][1])
        bad = [k for k, v in diffs.items() if not v <= TOLERANCE[k]]
        failed |= bool(bad) or batch > point
        shown = ", ".join(f"{k} {v:.1e}" for k, v in diffs.items())
        print(f"{kind:<10} {label:<52} {point:>8.3f} {batch:>8.3f} {point / batch:>6.1f}  {shown}"
              + (f"  BEYOND TOLERANCE: {', '.join(bad)}" if bad else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
