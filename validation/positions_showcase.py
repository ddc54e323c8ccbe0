"""What a turntable buys a tactical FOG: 1, 2 and 4 positions, analytic against simulated.

A 1 °/h-class FOG IMU: gyro run-to-run bias 1 °/h, angle random walk 0.01 °/√h,
accelerometer bias 100 µg (1σ each, nothing else), latitude 45°, alignment time 10 min
(turns included), 10 s per turn, tilt bound 5° and 0.5°, three-axis (atan2) and one gyro
(single-axis), procedures ``1``, ``2`` (0°, 180°) and ``4`` (0°, 90°, 180°, 270°).

For each case: the analytic 1σ ΔA of the strict model for the same draws
(:func:`gyroreq.analyses.simulate.expected_sigmas`: axes rss, the four tilt sign cases at
the simulated heading A = 45°, per-term and RSS), the budget's 1σ at the worst heading
(:func:`gyroreq.model.sensitivities`, axes rss) and the Monte Carlo RMS of ΔA over
``--runs`` runs at ``--rate`` Hz (:func:`gyroreq.analyses.simulate.monte_carlo`) with its
standard error √((m₄/m₂² − 1)/(4n))·RMS (1/√(2n) relative for normal errors).

Run: ``python validation/positions_showcase.py [--runs 400] [--rate 10] [--seed 1]``.
Every number is computed; nothing is stored.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from gyroreq.analyses.simulate import DwellSchedule, ErrorLevels, expected_sigmas, monte_carlo
from gyroreq.model import ModelOptions, OperatingPoint, sensitivities
from gyroreq.model.procedure import named_procedure
from gyroreq.terms import TERM_IDS, term_index

ARCMIN = math.pi / 10800
DEG_H = math.radians(1) / 3600
G0 = 9.80665
VALUES = {
    "gyro.bias_repeatability": 1.0 * DEG_H,
    "gyro.random_walk": 0.01 * math.radians(1) / 60,   # 0.01 °/√h in rad/√s
    "accel.bias_repeatability": 100e-6 * G0,
}
LATITUDE = math.radians(45)
ALIGNMENT_TIME = 600.0
INDEX_TIME = 10.0


def levels() -> ErrorLevels:
    return ErrorLevels(np.array([VALUES.get(t, 0.0) for t in TERM_IDS]))


def operating_point(configuration: str, tilt_deg: float, name: str) -> OperatingPoint:
    return OperatingPoint(latitude=LATITUDE, alignment_time=ALIGNMENT_TIME,
                          max_tilt=math.radians(tilt_deg), heading=None,
                          configuration=configuration,  # type: ignore[arg-type]
                          procedure=named_procedure(name, INDEX_TIME))


def rms_and_error(values: np.ndarray) -> tuple[float, float]:
    """RMS and its standard error √((m₄/m₂² − 1)/(4n))·RMS."""
    m2, m4 = float(np.mean(values**2)), float(np.mean(values**4))
    rms = math.sqrt(m2)
    return rms, rms * math.sqrt(max(m4 / m2**2 - 1.0, 0.0) / (4 * values.size))


def case_row(configuration: str, tilt_deg: float, name: str, runs: int, rate: float,
             seed: int) -> dict[str, float]:
    op = operating_point(configuration, tilt_deg, name)
    lv = levels()
    options = ModelOptions()  # atan2 three-axis; one gyro: arcsin-arccos / the indexed estimator
    duration = (DwellSchedule.of(op.procedure, op.alignment_time, rate).total
                if op.procedure.indexed else op.alignment_time)
    expected = expected_sigmas(op, lv, duration, options=options)
    worst = sensitivities(op, ModelOptions(axes="rss", quantization="sigma")) * lv.one_sigma
    errors = monte_carlo(op, lv, runs, seed, rate, options=options)
    rms, err = rms_and_error(errors)
    row = {"analytic": float(np.sqrt(np.sum(expected**2))),
           "worst_heading": float(np.sqrt(np.sum(worst**2))), "rms": rms, "rms_error": err}
    for tid in VALUES:
        row[tid] = float(expected[term_index(tid)])
    return row


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=400)
    parser.add_argument("--rate", type=float, default=10.0)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    print(f"# {args.runs} runs at {args.rate:g} Hz; ΔA 1σ in arcmin; simulated at A = 45°")
    print(f"{'configuration':12s} {'tilt':>5s} {'pos':>3s} | {'gyro bias':>9s} {'ARW':>7s} "
          f"{'acc bias':>8s} | {'analytic':>8s} {'simulated':>17s} {'sim/an':>6s} | {'worst A':>8s}")
    for configuration in ("three-axis", "single-axis"):
        for tilt in (5.0, 0.5):
            for name in ("1", "2", "4"):
                r = case_row(configuration, tilt, name, args.runs, args.rate, args.seed)
                print(f"{configuration:12s} {tilt:4.1f}° {name:>3s} | "
                      f"{r['gyro.bias_repeatability'] / ARCMIN:9.3f} "
                      f"{r['gyro.random_walk'] / ARCMIN:7.3f} "
                      f"{r['accel.bias_repeatability'] / ARCMIN:8.3f} | "
                      f"{r['analytic'] / ARCMIN:8.3f} "
                      f"{r['rms'] / ARCMIN:9.3f} ± {r['rms_error'] / ARCMIN:5.3f} "
                      f"{r['rms'] / r['analytic']:6.3f} | {r['worst_heading'] / ARCMIN:8.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
