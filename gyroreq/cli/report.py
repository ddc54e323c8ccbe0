"""``gyroreq report SPEC``: the direct budget and the inverse problem as a report."""

from __future__ import annotations

import argparse

from gyroreq.cli.common import (
    add_report_arguments,
    load_spec_and_warn,
    output_format,
    write_report,
)

FORMATS = ("md", "html", "tex", "csv", "json", "reqs", "xlsx", "reqif")
SOLVE_FOR = ("alignment.time", "alignment.positions")
"""Choices of ``--solve-for`` (:data:`gyroreq.analyses.reporting.SOLVE_FOR`; not imported, so --help
stays fast)."""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="error budget and balanced tolerances, Table 1 layout",
                       description="Per-term azimuth error, RSS and sum totals, verdict; with a "
                                   "requirement, the balanced tolerance of every term, its "
                                   "ratio to the spec value and the single-term tolerance. "
                                   "Exit 0 if the requirement is met (or none is given), 1 if "
                                   "not, or if met only on the terms that have a value (met "
                                   "(partial): datasheets and the spec leave some term without "
                                   "one), 3 if the requirement is infeasible.")
    p.add_argument("spec", metavar="SPEC", help="YAML spec file (- for standard input)")
    p.add_argument("--solve-for", choices=SOLVE_FOR, default=None,
                   help="alignment.time: also find the shortest alignment time at which the "
                        "spec's sensors meet the requirement (readiness time); "
                        "alignment.positions: the procedure (1, 2 or 4 positions and the order) "
                        "with the shortest readiness time, turns counted")
    p.add_argument("--sensors", metavar="DATASHEET", default=None,
                   help="take the sensor values from a datasheet (a file or catalogue:NAME; one "
                        "unit's full report against the spec's requirement and operating point): "
                        "each term it states replaces the spec's, the spec's values stay for "
                        "the others, and every row says where its value came from")
    p.add_argument("--gyro", metavar="GYRO.yaml", default=None,
                   help="the same with the gyro terms of this datasheet only (with or without "
                        "--accel; not with --sensors)")
    p.add_argument("--accel", metavar="ACCEL.yaml", default=None,
                   help="the same with the accelerometer terms of this datasheet only")
    add_report_arguments(p, FORMATS, run)


def run(args: argparse.Namespace) -> int:
    from gyroreq.analyses.reporting import build_report, needs_curves

    fmt = output_format(args, FORMATS)
    spec = load_spec_and_warn(args.spec, args.overrides)
    if args.sensors is not None or args.gyro is not None or args.accel is not None:
        from gyroreq.analyses.compare import sensor_candidate
        from gyroreq.inputs.datasheet import spec_with_datasheets

        unit = sensor_candidate(args.sensors, args.gyro, args.accel)
        if unit is not None:
            spec = spec_with_datasheets(spec, gyro=unit.gyro, accel=unit.accel)
    if fmt in ("reqs", "reqif") and spec.requirement is None:
        from gyroreq.errors import InputError

        raise InputError(f"--format {fmt} writes the balanced tolerances as requirements: the spec "
                         "needs a requirement (e.g. requirement: {azimuth: 3 arcmin})",
                         file=spec.file, field="requirement")
    from gyroreq.report.bundle import is_bundle_target

    report = build_report(spec, with_curves=needs_curves(fmt, args.template,
                                                         figures=is_bundle_target(args.output)),
                          solve_for=args.solve_for)
    if report.allocation_failure is not None and fmt in ("reqs", "reqif"):
        from gyroreq.solve.allocate import SolverError

        raise SolverError(f"the allocation failed, so there are no requirements to write "
                          f"({report.allocation_failure}); the other formats write the direct "
                          "budget")
    write_report(report.document, fmt, args)
    if report.allocation_failure is not None:
        from gyroreq.analyses.reporting import ALLOCATION_FAILED

        return ALLOCATION_FAILED
    if report.budget.impossible:
        return 1  # gyrocompassing impossible: a failure whether or not a requirement is given
    # met (partial) is not a pass: the verdict does not cover every term (docs/model.md)
    return 0 if report.budget.passed in (True, None) else 1
