"""Benchmark of the Monte Carlo simulator.

1000 runs of a 360 s alignment at 100 Hz, six channels (3 LG + 3 AC), every error
the Cyclone-4 spec gives (the paper's 11) drawn per run, with the spec's estimator
and in-run law (``spec.options``); budget 10 s. Prints the wall time, the throughput
(channel-samples per second) and the peak resident set size of the process.

    /work/venv/bin/python benchmarks/simulate.py [--runs N] [--rate HZ] [--workers N]

Exits 1 when the wall time exceeds the budget.
"""

from __future__ import annotations

import argparse
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUDGET_S = 10.0


def peak_rss_mib() -> float:
    """Peak RSS of this process so far (Linux reports ru_maxrss in KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--rate", type=float, default=None, help="default: the simulator's 100 Hz")
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    from gyroreq.analyses.simulate import DEFAULT_RATE_HZ, TimeGrid, monte_carlo, spec_levels
    from gyroreq.inputs.spec import load_spec
    from gyroreq.model import estimator
    from gyroreq.number_format import ARCMIN

    rate = DEFAULT_RATE_HZ if args.rate is None else args.rate

    spec = load_spec(ROOT / "specs" / "cyclone4.yaml")
    levels, _ = spec_levels(spec)
    op = spec.op
    grid = TimeGrid.for_duration(op.alignment_time, rate)
    rss_before = peak_rss_mib()
    start = time.perf_counter()
    errors = monte_carlo(op, levels, args.runs, args.seed, rate, workers=args.workers,
                         options=spec.options)
    elapsed = time.perf_counter() - start
    channel_samples = args.runs * grid.samples * 6
    print(f"runs {args.runs} x {op.alignment_time:g} s x {rate:g} Hz x 6 channels "
          f"= {channel_samples / 1e6:.0f} M channel-samples "
          f"(estimator {estimator(op, spec.options)}, in-run law {spec.options.in_run})")
    print(f"wall time      {elapsed:.2f} s (budget {BUDGET_S:g} s)")
    print(f"throughput     {channel_samples / elapsed / 1e6:.1f} M channel-samples/s, "
          f"{args.runs / elapsed:.0f} runs/s")
    print(f"peak RSS       {peak_rss_mib():.0f} MiB (before the simulation: {rss_before:.0f} MiB)")
    print(f"azimuth error  σ = {errors.std(ddof=1) / ARCMIN:.3f}′")
    ok = elapsed <= BUDGET_S
    print("PASS" if ok else "FAIL: over budget")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
