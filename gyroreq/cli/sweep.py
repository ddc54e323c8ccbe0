"""``gyroreq sweep SPEC --over FIELD --from Q --to Q``: the budget over one operating-point field."""

from __future__ import annotations

import argparse

from gyroreq.cli.common import (
    add_report_arguments,
    add_scheduler_arguments,
    load_spec_and_warn,
    output_format,
    write_report,
)

FORMATS = ("md", "html", "csv", "json")


def add_parser(sub: argparse._SubParsersAction) -> None:
    from gyroreq.inputs.schema import SWEEPABLE_FIELDS

    p = sub.add_parser("sweep", help="the error budget over a range of latitude, time, tilt or heading",
                       description="Evaluate the direct budget of SPEC at each value of one "
                                   "operating-point field, with the requirement's verdict per point. "
                                   "Exit 0 when every point meets the requirement, 1 otherwise.")
    p.add_argument("spec", metavar="SPEC", help="YAML spec file (- for standard input)")
    p.add_argument("--over", required=True, choices=tuple(SWEEPABLE_FIELDS),
                   help="the field to vary")
    p.add_argument("--from", dest="start", required=True, metavar="Q",
                   help="first value with its unit, e.g. '0 deg' or '1 min'")
    p.add_argument("--to", dest="stop", required=True, metavar="Q", help="last value with its unit")
    p.add_argument("--steps", type=int, default=17, help="number of points (default 17)")
    p.add_argument("--log", action="store_true", help="log-spaced points (positive range only)")
    add_scheduler_arguments(p, "points")
    add_report_arguments(p, FORMATS, run)


def run(args: argparse.Namespace) -> int:
    from gyroreq.analyses.executor import executor_for
    from gyroreq.analyses.reporting import provenance
    from gyroreq.analyses.sweep import SWEEPABLE, run_sweep
    from gyroreq.inputs.units import to_si
    from gyroreq.report.sweep_document import sweep_document

    fmt = output_format(args, FORMATS)
    spec = load_spec_and_warn(args.spec, args.overrides)
    _, dimension, unit = SWEEPABLE[args.over]
    start, _ = to_si(args.start, dimension, field="--from", example=f"1 {unit}")
    stop, _ = to_si(args.stop, dimension, field="--to", example=f"1 {unit}")
    with executor_for(args.scheduler, args.dask) as executor:  # connects before any work
        sweep = run_sweep(spec, args.over, start, stop, args.steps, args.log, executor=executor)
    document = sweep_document(sweep)
    document["provenance"] = provenance(spec)
    write_report(document, fmt, args)
    verdicts = [p["met"] for p in document["points"]]
    return 0 if all(v in (True, None) for v in verdicts) else 1
