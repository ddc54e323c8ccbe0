"""``gyroreq diff OLD NEW``: what changed between two specs or two stored JSON reports."""

from __future__ import annotations

import argparse

from gyroreq.cli.common import add_output_arguments, output_format, write_report

FORMATS = ("md", "html", "json")


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("diff", help="what changed between two specs or two JSON reports",
                       description="Operating point, per-term value, ΔA and balanced tolerance, "
                                   "totals and verdict of OLD and NEW (spec files, or reports "
                                   "written by gyroreq report --format json). Exit 1 when the "
                                   "verdict got worse (met → not assessed → not met → "
                                   "impossible), 0 otherwise; for pull-request review.")
    p.add_argument("old", metavar="OLD", help="the earlier spec or JSON report")
    p.add_argument("new", metavar="NEW", help="the later spec or JSON report")
    add_output_arguments(p, FORMATS)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gyroreq.analyses.diff import diff_documents, load_side

    fmt = output_format(args, FORMATS)
    document = diff_documents(load_side(args.old), load_side(args.new), old_name=args.old,
                              new_name=args.new)
    write_report(document, fmt, args)
    return 1 if document["verdict"]["worse"] else 0
