"""Benchmark: the HTML budget report against the Markdown one (target: at most 1.5× its wall time).

For each spec (default specs/balanced.yaml and specs/cyclone4.yaml), ``--repeat`` processes
(default 5) each of ``gyroreq report SPEC -o X.md`` and ``-o X.html``, interleaved so that
both formats see the same load; wall time per process, start-up and imports included. Prints
both medians and their ratio per spec (the target), and the same for the processes' CPU time
(user + system), which a busy machine disturbs less.

    .venv/bin/python benchmarks/html_report.py [--repeat K] [SPEC ...]

Exits 1 when a ratio exceeds the target. Run it on a quiet machine (``uptime``).
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_RATIO = 1.5
SPECS = ("specs/balanced.yaml", "specs/cyclone4.yaml")


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def timed(spec: str, output: Path) -> tuple[float, float]:
    """Wall and CPU time of one ``gyroreq report`` process (exit 0 or 1: 1 only says "not met")."""
    command = [sys.executable, "-m", "gyroreq", "report", spec, "-o", str(output)]
    cpu = _children_cpu()
    start = time.perf_counter()
    proc = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if proc.returncode not in (0, 1) or not output.exists():
        raise SystemExit(f"{' '.join(command)} failed ({proc.returncode}):\n{proc.stderr}")
    return elapsed, _children_cpu() - cpu


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("specs", nargs="*", default=list(SPECS))
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)

    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        for spec in args.specs:
            md, html = Path(tmp) / "X.md", Path(tmp) / "X.html"
            timed(spec, md)  # warm-up: byte-code and file caches
            pairs = [(timed(spec, md), timed(spec, html)) for _ in range(args.repeat)]
            md_median = statistics.median(m[0] for m, _ in pairs)
            html_median = statistics.median(h[0] for _, h in pairs)
            md_cpu = statistics.median(m[1] for m, _ in pairs)
            html_cpu = statistics.median(h[1] for _, h in pairs)
            ratio = html_median / md_median
            met = ratio <= TARGET_RATIO
            ok &= met
            print(f"{spec}: median of {args.repeat}: md {md_median:.2f} s, html {html_median:.2f} s, "
                  f"ratio {ratio:.2f} (target <= {TARGET_RATIO:g}): {'OK' if met else 'MISSED'}; "
                  f"CPU md {md_cpu:.2f} s, html {html_cpu:.2f} s, ratio {html_cpu / md_cpu:.2f}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
