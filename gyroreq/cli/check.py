"""``gyroreq check SPEC...``: the spec-consistency gate for CI (exit 0 pass, 1 fail, 2 invalid)."""

from __future__ import annotations

import argparse
import glob


def add_parser(sub: argparse._SubParsersAction) -> None:
    from gyroreq.report.check_render import CHECK_FORMATS

    p = sub.add_parser("check", help="check specs for validity, requirement, balance, stale reports",
                       description="Checks: valid, requirement, balance, candidates, report. "
                                   "Exit 0 all pass, 1 a check failed, 2 invalid input.")
    p.add_argument("specs", metavar="SPEC", nargs="+",
                   help="spec files or globs (- reads one spec from standard input)")
    p.add_argument("--report", metavar="FILE", action="append", default=[],
                   help="a stored report that must equal a fresh render (pairs with the SPECs in order)")
    p.add_argument("--format", choices=CHECK_FORMATS, default=None,
                   help="output format (default: from the -o suffix, .txt text, .json json, "
                        ".xml junit; else text)")
    p.add_argument("-o", "--output", metavar="FILE", default=None,
                   help="write to FILE atomically instead of stdout")
    p.add_argument("--junit", metavar="FILE", default=None,
                   help="also write the JUnit XML to FILE (beside --format/-o: CI runs check once)")
    from gyroreq.cli.common import add_reproducible_argument, add_set_argument

    add_reproducible_argument(p)
    add_set_argument(p)
    p.set_defaults(run=run)


def expand(patterns: list[str]) -> list[str]:
    """Spec paths with globs expanded (a pattern that matches nothing is kept, to fail as missing)."""
    out: list[str] = []
    for pattern in patterns:
        matches = sorted(glob.glob(pattern, recursive=True)) if glob.has_magic(pattern) else []
        out += matches or [pattern]
    return out


CHECK_SUFFIXES = {".txt": "text", ".json": "json", ".xml": "junit"}
"""The -o suffixes that name a ``check`` format (``github`` has none: ask for it)."""


def run(args: argparse.Namespace) -> int:
    from gyroreq.analyses.check import check_spec, exit_code
    from gyroreq.cli.common import output_suffix_format
    from gyroreq.errors import InputError
    from gyroreq.report.check_render import CHECK_FORMATS, render_check
    from gyroreq.report.output import emit, write_atomic

    fmt = args.format or output_suffix_format(args.output, CHECK_FORMATS, CHECK_SUFFIXES) or "text"
    specs = expand(args.specs)
    if len(args.report) > len(specs):
        raise InputError(f"{len(args.report)} --report files for {len(specs)} specs", field="--report")
    reports = args.report + [None] * (len(specs) - len(args.report))
    outcomes = [o for spec, report in zip(specs, reports, strict=True)
                for o in check_spec(spec, report_file=report, overrides=args.overrides)]
    code = exit_code(outcomes)
    if args.junit:
        write_atomic(args.junit, render_check(outcomes, "junit", code, reproducible=args.reproducible),
                     option="--junit")
    emit(render_check(outcomes, fmt, code, reproducible=args.reproducible), args.output)
    return code
