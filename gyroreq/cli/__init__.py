"""The ``gyroreq`` command line: argument parsing, exit codes, files.

Exit codes: 0 ok, 1 a check failed / requirement not met, 2 invalid input (one line
on stderr naming the file and the field), 3 infeasible requirement.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from importlib import import_module
from typing import NoReturn

from gyroreq import __version__
from gyroreq.cli.common import refuse_overwriting_inputs
from gyroreq.errors import GyroreqError

COMMANDS = ("report", "check", "compare", "schema", "simulate", "sweep", "example", "interchange",
            "allan", "diff")
"""Subcommand modules under :mod:`gyroreq.cli`; each has ``add_parser`` and ``run``."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # usage errors are input errors: exit 2, one line
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="gyroreq", description=(
        "Balanced inertial-sensor requirements for strapdown INS gyrocompassing: "
        "direct error budget, inverse problem, datasheet comparison, CI checks."))
    parser.add_argument("--version", action="version", version=f"gyroreq {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        import_module(f"gyroreq.cli.{name}").add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    args = build_parser().parse_args(argv)
    try:
        refuse_overwriting_inputs(args)
        return int(args.run(args))
    except GyroreqError as err:
        print(f"gyroreq: {err}", file=sys.stderr)
        return err.exit_code
    except BrokenPipeError:
        return 0


def entry_point() -> None:
    """Console-script entry: ``sys.exit(main())``."""
    sys.exit(main())
