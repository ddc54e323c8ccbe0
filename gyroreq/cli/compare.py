"""``gyroreq compare SPEC [DATASHEET...]``: vendor datasheets against the spec's requirement."""

from __future__ import annotations

import argparse

from gyroreq.cli.common import (
    add_report_arguments,
    add_scheduler_arguments,
    load_spec_and_warn,
    output_format,
    write_report,
)

FORMATS = ("md", "html", "tex", "csv", "json", "xlsx")


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "compare", help="which vendor datasheets meet the spec's requirement",
        description="Evaluate datasheets (paths or globs; or the spec's candidates: list) at the "
                    "spec's operating point and scenarios: per-term error, total, verdict, "
                    "margin, dominant term, readiness time, terms exceeding the balanced "
                    "tolerances, terms not assessed. Ranked by margin. Exit 0 if some "
                    "candidate meets the requirement on every term, 1 if none does (a candidate "
                    "whose datasheets leave terms without a value meets it only in part: met "
                    "(partial)), 2 on invalid input, "
                    "3 if the spec's allocation is infeasible (as gyroreq report).")
    p.add_argument("spec", metavar="SPEC", help="YAML spec file with a requirement (- for standard input)")
    p.add_argument("datasheets", metavar="DATASHEET", nargs="*",
                   help="datasheet files or globs (default: the spec's candidates)")
    p.add_argument("--gyro", action="append", default=[], metavar="GYRO.yaml",
                   help="the gyros of this datasheet ... (repeatable, paired in order with --accel)")
    p.add_argument("--accel", action="append", default=[], metavar="ACCEL.yaml",
                   help="... with the accelerometers of this one")
    p.add_argument("--procedures", metavar="NAMES", default=None,
                   help="assess every candidate under each of these alignment procedures "
                        "(comma-separated: 1, 2, 4, 2-symmetric, 4-symmetric) and rank by its "
                        "best (the spec's time per turn)")
    add_scheduler_arguments(p, "candidates (not with --procedures, which runs here)")
    add_report_arguments(p, FORMATS, run)


def run(args: argparse.Namespace) -> int:
    from gyroreq.analyses.compare import candidates_from_paths, candidates_from_spec, compare
    from gyroreq.analyses.executor import executor_for
    from gyroreq.analyses.reporting import provenance
    from gyroreq.errors import InputError
    from gyroreq.report.compare_document import compare_document

    if len(args.gyro) != len(args.accel):
        raise InputError(f"--gyro and --accel come in pairs: got {len(args.gyro)} --gyro and "
                         f"{len(args.accel)} --accel", field="--gyro")
    fmt = output_format(args, FORMATS)
    spec = load_spec_and_warn(args.spec, args.overrides)
    if args.datasheets or args.gyro:
        candidates = candidates_from_paths(args.datasheets, list(zip(args.gyro, args.accel,
                                                                     strict=True)))
    else:
        candidates = candidates_from_spec(spec)
    if args.procedures is None:
        with executor_for(args.scheduler, args.dask) as executor:  # connects before any work
            result = compare(spec, candidates, executor=executor)
        document = compare_document(result)
        document["provenance"] = provenance(spec)
        write_report(document, fmt, args)
        return 0 if result.any_met else 1
    from gyroreq.analyses.compare_procedures import compare_procedures, parse_procedures
    from gyroreq.report.compare_document import procedure_comparison_document

    names = parse_procedures(args.procedures)
    with executor_for(args.scheduler, args.dask) as executor:  # connects before any work
        comparison = compare_procedures(spec, candidates, names, executor=executor)
    names = [p.name for p in comparison.procedures]
    own = spec.op.procedure.name
    k = names.index(own) if own in names and comparison.results[names.index(own)] else \
        next(i for i, r in enumerate(comparison.results) if r is not None)
    base = comparison.results[k]
    assert base is not None
    document = compare_document(base)
    document["procedures"] = procedure_comparison_document(comparison)
    document["provenance"] = provenance(spec)
    write_report(document, fmt, args)
    return 0 if comparison.any_met else 1
