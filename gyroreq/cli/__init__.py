"""The ``gyroreq`` command line: argument parsing, exit codes, files.

Exit codes: 0 ok, 1 a check failed / requirement not met, 2 invalid input (one line
on stderr naming the file and the field), 3 infeasible requirement, 4 the solver failed on
every retry (``report`` still writes the direct budget and says so), 130 interrupted
(Ctrl-C: one line, no output file written, no temporary file left).

A SPEC argument of ``-`` reads the spec from standard input (``<stdin>`` in messages).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from importlib import import_module
from typing import NoReturn

from gyroreq import __version__
from gyroreq.cli.common import refuse_overwriting_inputs, refuse_reading_stdin_twice
from gyroreq.cli.help_examples import epilog
from gyroreq.errors import GyroreqError
from gyroreq.inputfiles import clear as clear_inputs

COMMANDS = ("report", "check", "compare", "schema", "simulate", "sweep", "example", "interchange",
            "allan", "diff", "completion")
"""Subcommand modules under :mod:`gyroreq.cli`; each has ``add_parser`` and ``run``."""


INTERRUPTED = 130
"""Exit code after Ctrl-C (128 + SIGINT, the shell's convention)."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # usage errors are input errors: exit 2, one line
        self.exit(2, f"{self.prog}: error: {message}\n")


class _Formatter(argparse.HelpFormatter):
    """Wraps descriptions as usual but prints the EXAMPLES epilog line by line, as written."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        if text.startswith("examples:"):
            return text
        return super()._fill_text(text, width, indent)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="gyroreq", description=(
        "Balanced inertial-sensor requirements for strapdown INS gyrocompassing: "
        "direct error budget, inverse problem, datasheet comparison, CI checks."))
    parser.add_argument("--version", action="version", version=f"gyroreq {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        import_module(f"gyroreq.cli.{name}").add_parser(sub)
    for name, command in sub.choices.items():
        command.formatter_class = _Formatter
        command.epilog = epilog(name)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code."""
    clear_inputs()
    try:
        args = build_parser().parse_args(argv)
        refuse_overwriting_inputs(args)
        refuse_reading_stdin_twice(args)
        return int(args.run(args))
    except GyroreqError as err:
        print(f"gyroreq: {err}", file=sys.stderr)
        return err.exit_code
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        print("gyroreq: interrupted", file=sys.stderr)
        return INTERRUPTED
    except MemoryError:
        print("gyroreq: out of memory: reduce the run's size (--runs, --rate, --workers, "
              "scenarios or sweep points) and run again", file=sys.stderr)
        return 2


def entry_point() -> None:
    """Console-script entry: ``sys.exit(main())``; after Ctrl-C the process ends at once
    (``os._exit``: no wait for worker threads still finishing their item; the output and
    temporary files were already removed on the way out of the command)."""
    code = main()
    if code == INTERRUPTED:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)
