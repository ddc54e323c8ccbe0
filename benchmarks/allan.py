"""Benchmark: `gyroreq allan` on a 10⁷-sample log, end to end (target: under 20 s).

Run: python benchmarks/allan.py [--samples N] [--npy-only]
Writes a synthetic one-axis gyro log (100 Hz, white rate noise + a sum of Gauss-Markov
processes for flicker + a rate random walk; 10⁷ samples = 27.8 h) as .npy and as CSV to a
temporary folder (the CSV takes a while to *write*; that is not timed), then times one
`gyroreq allan LOG --rate 100 --unit deg/s -o ds.yaml --html page.html` process per format (wall time,
start-up and imports included) and reports the process's peak resident memory
(``resource.getrusage``, ``ru_maxrss``). A second process times the phases (read, ADEV,
fit, the page with its SVG plot) of the .npy log.
"""

import argparse
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.signal import lfilter

ROOT = Path(__file__).resolve().parents[1]
RATE = 100.0
TARGET_S = 20.0

CHILD = """
import resource, sys, time
start = time.perf_counter()
from gyroreq.cli import main
rc = main(sys.argv[1:])
wall = time.perf_counter() - start
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB on Linux
print(rc, f"{wall:.3f}", peak)
"""

PHASES = """
import resource, sys, time
from gyroreq.analyses import allan
from gyroreq.report.allan_page import render_allan_page
allan.require_allantools()
t = {}
t0 = time.perf_counter()
log = allan.read_log(sys.argv[1])
t["read"] = time.perf_counter() - t0
t0 = time.perf_counter()
curve = allan.allan_curve(log.column("x") * (3.141592653589793 / 180), 100.0, "rate")
t["adev"] = time.perf_counter() - t0
t0 = time.perf_counter()
fit = allan.fit_curve(curve)
t["fit"] = time.perf_counter() - t0
analysis = allan.AllanAnalysis(log=log, sensor=allan.SENSORS["gyro"], kind="rate", unit="deg/s",
                               rate_hz=100.0, fits={"x": fit}, overbound=False)
t0 = time.perf_counter()
document = allan.datasheet_document(analysis)
allan.datasheet_text(document)
t["datasheet"] = time.perf_counter() - t0
t0 = time.perf_counter()
render_allan_page(allan.page_result(analysis, document))
t["html+svg"] = time.perf_counter() - t0
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(" ".join(f"{k} {v:.2f} s," for k, v in t.items()), f"peak RSS {peak:.0f} MiB;",
      f"{curve.tau.size} octave taus, {fit.iterations} fit iterations")
"""


def synthetic(n: int, seed: int = 0) -> np.ndarray:
    """Rates in deg/s: N = 0.05 deg/√h, B = 0.5 deg/h (AR(1) sum), K = 0.5 deg/h/√h."""
    rng = np.random.default_rng(seed)
    dt = 1.0 / RATE
    deg_h = math.pi / 180 / 3600
    N, B, K = 0.05 * math.pi / 180 / 60, 0.5 * deg_h, 0.5 * deg_h / 60
    rate = rng.standard_normal(n) * (N / math.sqrt(dt))
    var = B ** 2 * math.log(math.sqrt(10)) / math.pi
    for tc in 0.1 * math.sqrt(10) ** np.arange(14):
        phi = math.exp(-dt / tc)
        rate += lfilter([math.sqrt(var * (1 - phi ** 2))], [1.0, -phi], rng.standard_normal(n),
                        zi=[phi * rng.standard_normal() * math.sqrt(var)])[0]
    rate += np.cumsum(rng.standard_normal(n)) * (K * math.sqrt(dt))
    return rate * (180 / math.pi)


def write_csv(path: Path, data: np.ndarray, chunk: int = 1_000_000) -> None:
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("gyro_x\n")
        for i in range(0, data.size, chunk):
            fh.write("\n".join(map(repr, data[i:i + chunk].tolist())))
            fh.write("\n")


def run_cli(log: Path, out: Path) -> tuple[int, float, float]:
    argv = [sys.executable, "-c", CHILD, "allan", str(log), "--rate", str(RATE), "--unit", "deg/s",
            "-o", str(out / f"{log.stem}.yaml"), "--html", str(out / f"{log.stem}.html")]
    start = time.perf_counter()
    proc = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True)
    outer = time.perf_counter() - start
    if proc.returncode != 0:
        sys.exit(f"gyroreq allan failed ({proc.returncode}): {proc.stderr.strip()}")
    rc, _inner, peak = proc.stdout.split()
    return int(rc), outer, int(peak) / 1024


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=10_000_000)
    parser.add_argument("--npy-only", action="store_true", help="skip the (slow to write) CSV")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        data = synthetic(args.samples)
        logs = [folder / "gyro.npy"]
        np.save(logs[0], data)
        if not args.npy_only:
            start = time.perf_counter()
            write_csv(folder / "gyro.csv", data)
            logs.append(folder / "gyro.csv")
            print(f"(wrote the CSV, {logs[1].stat().st_size / 1e6:.0f} MB, in "
                  f"{time.perf_counter() - start:.0f} s; not timed)")
        del data
        hours = args.samples / RATE / 3600
        for log in logs:
            _, wall, peak = run_cli(log, folder)
            verdict = "OK" if wall < TARGET_S else "MISSED"
            print(f"allan {log.suffix[1:]:>3}: {args.samples:.3g} samples ({hours:.1f} h at "
                  f"{RATE:g} Hz), 1 axis: {wall:.1f} s wall (process, imports included), peak RSS "
                  f"{peak:.0f} MiB ({peak * 2**20 / args.samples:.0f} B/sample); target < "
                  f"{TARGET_S:g} s: {verdict}")
        phases = subprocess.run([sys.executable, "-c", PHASES, str(logs[0])], cwd=ROOT,
                                capture_output=True, text=True, check=True)
        print(f"phases (.npy): {phases.stdout.strip()}")


if __name__ == "__main__":
    main()
