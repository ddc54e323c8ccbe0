"""``gyroreq schema [KIND]``: print a JSON Schema.

Without KIND (or ``spec``), the schema of spec files; ``datasheet`` (or ``--datasheet``),
that of vendor datasheet files; ``report``, ``compare``, ``simulate``, ``check``, ``sweep``
or ``diff``, that of the command's ``--format json`` output
(:func:`gyroreq.report.output_schemas.output_schema`). ``-o FILE`` writes it to a file.
"""

from __future__ import annotations

import argparse
import json

INPUT_KINDS = ("spec", "datasheet")
"""The input files with a schema."""

OUTPUT_KINDS = ("report", "compare", "simulate", "check", "sweep", "diff")
"""The JSON documents with a schema (:data:`gyroreq.report.output_schemas.OUTPUT_KINDS`; not
imported, so that --help stays fast)."""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "schema", help="print the JSON Schema of spec or datasheet files, or of a command's "
                       "JSON output",
        description="Print a JSON Schema (draft 2020-12): of spec files (the default, or spec), "
                    "of datasheet files (datasheet or --datasheet), or of the --format json "
                    "document of report, compare, simulate, check, sweep or diff.")
    p.add_argument("kind", metavar="KIND", nargs="?", default=None,
                   choices=(*INPUT_KINDS, *OUTPUT_KINDS),
                   help=f"what to print the schema of: {', '.join(INPUT_KINDS)} (input files) "
                        f"or {', '.join(OUTPUT_KINDS)} (that command's --format json output); "
                        "default: spec")
    p.add_argument("--datasheet", action="store_true",
                   help="the schema of vendor datasheet files (specs/datasheets/*.yaml); the same "
                        "as KIND datasheet")
    p.add_argument("-o", "--output", metavar="FILE", default=None,
                   help="write to FILE (.json or no suffix) atomically instead of stdout")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gyroreq.cli.common import output_suffix_format
    from gyroreq.errors import InputError
    from gyroreq.report.output import emit

    kind = args.kind or ("datasheet" if args.datasheet else "spec")
    if args.datasheet and kind != "datasheet":
        raise InputError(f"--datasheet asks for the datasheet schema, KIND for the {kind} "
                         "schema; expected one of them", field="--datasheet")
    output_suffix_format(args.output, ("json",), format_option=False)  # JSON: -o x.md is an error
    if kind in OUTPUT_KINDS:
        from gyroreq.report.output_schemas import output_schema

        schema = output_schema(kind)
    else:
        from gyroreq.inputs.schema import datasheet_schema, spec_schema

        schema = datasheet_schema() if kind == "datasheet" else spec_schema()
    emit(json.dumps(schema, indent=2, ensure_ascii=False) + "\n", args.output)
    return 0
