"""Synthetic recovery table of the `gyroreq allan` fit: known N, B, K in, fitted values out.

For each synthetic gyro log (rate samples in deg/s, written to a temporary ``.npy`` exactly
as the ``main_log`` fixture of ``tests/test_allan.py`` does) the script fits the Allan
deviation with :func:`gyroreq.analyses.allan.analyse_log` and prints, per coefficient
(N angle random walk, B bias instability, K rate random walk):

* the nominal value given to the generator;
* the generator's *effective* value (the same fit applied to the exact Allan variance of the
  generated process, :func:`test_allan.effective` of :func:`test_allan.theory_avar`): the
  truth the fit of a sample must recover;
* the fitted value, its 68.3 % and 99.73 % χ² intervals (``Coefficient.interval``) and
  whether the effective truth lies inside each.

The logs: the tests' main log (seed 1, ``TRUE`` coefficients, ``FS``, ``N_SAMPLES``), the
same truths with seeds 2 and 3, and one log with other truths (N 0.1 deg/sqrt(h),
B 1 deg/h, K 3 deg/h/sqrt(h), seed 4). The generator and its helpers are imported from
``tests/test_allan.py``; nothing is copied. Values are in display units (N in deg/sqrt(h),
B in deg/h, K in deg/h/sqrt(h)) with 4 significant figures, printed as a Markdown table.
With 2²⁰ samples at 4 Hz per log it runs in about 10 s on 2 cores (needs the ``allan`` extra,
allantools, and pytest, which ``tests/test_allan.py`` imports).

Run: ``python validation/allan_recovery.py`` (from the repository root, with the venv's
python: ``.venv/bin/python validation/allan_recovery.py``).
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gyroreq.analyses.allan import ONE_SIGMA, analyse_log

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import test_allan as gen  # noqa: E402

NAMES = ("N", "B", "K")
DISPLAY = {"N": (gen.ARW, "deg/sqrt(h)"), "B": (gen.DEG_H, "deg/h"), "K": (gen.RRW, "deg/h/sqrt(h)")}
"""Coefficient → (SI value of one display unit, display unit)."""


@dataclass(frozen=True)
class Case:
    """One synthetic log: its label, seed and nominal coefficients (SI)."""

    label: str
    seed: int
    true: dict[str, float]


CASES = (
    Case("main (seed 1)", 1, gen.TRUE),
    Case("seed 2", 2, gen.TRUE),
    Case("seed 3", 3, gen.TRUE),
    Case("seed 4, N 0.1 B 1 K 3", 4, {"N": 0.1 * gen.ARW, "B": 1.0 * gen.DEG_H, "K": 3.0 * gen.RRW}),
)


def fmt(value_si: float, name: str) -> str:
    """A value in the coefficient's display unit, 4 significant figures."""
    return f"{value_si / DISPLAY[name][0]:#.4g}"


def inside(lo: float, value: float, hi: float) -> str:
    return "yes" if lo <= value <= hi else "**no**"


def recovery_rows(case: Case, workdir: Path) -> list[list[str]]:
    """Generate, write and fit one log; one table row per coefficient."""
    rate = gen.synthetic_rate(gen.N_SAMPLES, gen.FS, seed=case.seed, **case.true)
    path = workdir / f"gyro-seed{case.seed}.npy"
    np.save(path, rate / gen.DEG)  # as the main_log fixture: one column of rates in deg/s
    del rate
    fit = analyse_log(path, gen.FS).fits["x"]
    truth = gen.effective(fit.curve, gen.theory_avar(fit.curve.tau, gen.FS, **case.true))
    rows = []
    for name in NAMES:
        coef = fit.coefficients[name]
        label = f"{name} ({DISPLAY[name][1]})"
        effective = truth.get(name)
        if not coef.fitted or effective is None:
            rows.append([case.label, label, fmt(case.true[name], name),
                         "–" if effective is None else fmt(effective, name),
                         "not fitted", "–", "–", "–", "–"])
            continue
        lo1, hi1 = coef.interval(ONE_SIGMA)
        lo3, hi3 = coef.interval(gen.THREE_SIGMA)
        rows.append([case.label, label, fmt(case.true[name], name), fmt(effective, name),
                     fmt(coef.value, name), f"{fmt(lo1, name)}–{fmt(hi1, name)}",
                     inside(lo1, effective, hi1), f"{fmt(lo3, name)}–{fmt(hi3, name)}",
                     inside(lo3, effective, hi3)])
    return rows


def markdown(header: list[str], rows: list[list[str]], right: set[int]) -> str:
    """A Markdown table; the columns in ``right`` are right-aligned."""
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join("---:" if i in right else "---" for i in range(len(header))) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def main() -> int:
    header = ["log", "coefficient", "nominal", "effective truth", "fitted", "68.3 % interval",
              "inside?", "99.73 % interval", "inside?"]
    rows: list[list[str]] = []
    with tempfile.TemporaryDirectory(prefix="allan-recovery-") as tmp:
        for case in CASES:
            rows += recovery_rows(case, Path(tmp))
    print(markdown(header, rows, right={2, 3, 4, 5, 7}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
