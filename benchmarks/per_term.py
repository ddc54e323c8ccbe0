"""Benchmark: ``simulate --per-term`` against a plain run at the same runs and rate.

The Cyclone-4 spec (the paper's 11 terms, 360 s, six channels) through
:func:`gyroreq.analyses.simulate.simulate_spec`, plain and with ``per_term``, timed in turn
``--repeat`` times (median of each); prints both medians and their ratio (target: at most 2).

    .venv/bin/python benchmarks/per_term.py [--runs N] [--rate HZ] [--workers N] [--repeat K]

Exits 1 when the ratio exceeds the target.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_RATIO = 2.0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=200)
    parser.add_argument("--rate", type=float, default=100.0)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--spec", default=str(ROOT / "specs" / "cyclone4.yaml"))
    args = parser.parse_args(argv)

    from gyroreq.analyses.simulate import simulate_spec
    from gyroreq.inputs.spec import load_spec

    spec = load_spec(args.spec)

    def timed(per_term: bool) -> float:
        start = time.perf_counter()
        simulate_spec(spec, args.runs, args.seed, args.rate, per_term=per_term, workers=args.workers)
        return time.perf_counter() - start

    timed(False)  # warm-up: imports, caches
    pairs = [(timed(False), timed(True)) for _ in range(args.repeat)]  # interleaved: same load
    plain = statistics.median(p for p, _ in pairs)
    per_term = statistics.median(t for _, t in pairs)
    ratio = per_term / plain
    terms = sum(1 for _ in spec.sensors)
    print(f"{Path(args.spec).name}: {args.runs} runs x {spec.op.alignment_time:g} s x {args.rate:g} Hz, "
          f"{terms} terms, median of {args.repeat}")
    print(f"plain     {plain:.2f} s")
    print(f"per-term  {per_term:.2f} s")
    ok = ratio <= TARGET_RATIO
    print(f"ratio     {ratio:.2f} (target <= {TARGET_RATIO:g}): {'OK' if ok else 'MISSED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
