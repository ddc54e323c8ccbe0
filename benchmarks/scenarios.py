"""Benchmark: allocation over many scenarios (the same tolerances at K operating points).

Run: python benchmarks/scenarios.py [--scenarios 10 100 1000 3000]
Each K runs in its own process (11 terms, sensitivities spread over 1e-6…1 with ±50 % per
scenario) and prints the solve time, the process's peak resident memory (imports included,
≈ 100 MiB) and the number of binding scenarios. Target: 1000 scenarios within 1 GB.
Exits 1 when a run exceeds 1 GiB or its answer breaks a budget.
"""

from __future__ import annotations

import argparse
import subprocess
import sys

CHILD = """
import resource, sys, time
import numpy as np
from gyroreq.solve.allocate import AllocationProblem, allocate
k = int(sys.argv[1])
rng = np.random.default_rng(1)
base = 10.0 ** rng.uniform(-6, 0, size=11)
sens = base * rng.uniform(0.5, 1.5, size=(k, 11))
start = time.perf_counter()
result = allocate(AllocationProblem(sens, 1e-3))
elapsed = time.perf_counter() - start
totals = np.sqrt(np.sum((sens * result.tolerance) ** 2, axis=1))
ok = bool(np.all(totals <= 1e-3 * (1 + 1e-9)))
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(f"{k} {elapsed:.3f} {peak:.0f} {int(result.binding_scenarios.sum())} {ok}")
"""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", type=int, nargs="+", default=[10, 100, 1000])
    args = parser.parse_args()
    failed = False
    print(f"{'scenarios':>9}  {'solve s':>8}  {'peak MiB':>8}  binding  budgets hold")
    for k in args.scenarios:
        out = subprocess.run([sys.executable, "-c", CHILD, str(k)], capture_output=True, text=True,
                             check=True).stdout.split()
        _, elapsed, peak, binding, ok = out
        print(f"{k:>9}  {float(elapsed):>8.3f}  {float(peak):>8.0f}  {binding:>7}  {ok}")
        failed |= float(peak) > 1024 or ok != "True"
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
