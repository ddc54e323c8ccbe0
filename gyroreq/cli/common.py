"""Arguments and helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gyroreq.errors import InputError, one_line
from gyroreq.inputfiles import record as record_input
from gyroreq.report.formats import SUFFIX_FORMATS

if TYPE_CHECKING:
    from gyroreq.inputs.spec import Spec



def add_output_arguments(parser: argparse.ArgumentParser, formats: tuple[str, ...]) -> None:
    """``--format`` and ``-o/--output``."""
    parser.add_argument("--format", choices=formats, default=None,
                        help="output format (default: from the -o or --template suffix, else md)")
    parser.add_argument("-o", "--output", metavar="FILE", default=None,
                        help="write to FILE atomically instead of stdout")


INPUT_ARGUMENTS = ("spec", "specs", "datasheets", "gyro", "accel", "template", "report", "sensors",
                   "old", "new")
"""Argument names that hold input files, which ``-o`` must never overwrite."""


OUTPUT_ARGUMENTS = ("output", "junit")
"""Argument names that hold output files (``-o``, ``--junit``)."""


def refuse_overwriting_inputs(args: argparse.Namespace) -> None:
    """An output file (``-o``, ``--junit``) naming one of the command's own input files, or two
    outputs naming the same file, is an input error."""
    seen: dict[Path, str] = {}
    for option in OUTPUT_ARGUMENTS:
        output = getattr(args, option, None)
        if output in (None, "", "-"):
            continue
        field = f"--{option}"
        target = Path(output).resolve()
        for name, item in input_files(args):
            if item != "-" and Path(item).resolve() == target:
                raise InputError(f"is also the command's input ({name}); expected another file",
                                 file=output, field=field)
        if target in seen:
            raise InputError(f"is also the {seen[target]} file; expected another file",
                             file=output, field=field)
        seen[target] = field


def input_files(args: argparse.Namespace) -> list[tuple[str, str]]:
    """(argument name, path) of every input file named on the command line."""
    out = []
    for name in INPUT_ARGUMENTS:
        value = getattr(args, name, None)
        out += [(name, item) for item in (value if isinstance(value, list) else [value])
                if isinstance(item, str) and item]
    return out


def refuse_reading_stdin_twice(args: argparse.Namespace) -> None:
    """``-`` (standard input) may stand for one input only: it can be read once."""
    named = [name for name, item in input_files(args) if item == "-"]
    if len(named) > 1:
        raise InputError(f"standard input ('-') given for {len(named)} inputs ({', '.join(named)}); "
                         "expected it for one at most", file="<stdin>")


def add_reproducible_argument(parser: argparse.ArgumentParser) -> None:
    """``--reproducible``: leave out the wall times (the JSON ``run`` object), so that the same
    inputs give byte-identical output."""
    parser.add_argument("--reproducible", action="store_true",
                        help="leave out wall times (the JSON 'run' object, JUnit 'time'): the same "
                             "inputs give byte-identical output")


def add_report_arguments(parser: argparse.ArgumentParser, formats: tuple[str, ...],
                         run: Callable[[argparse.Namespace], int]) -> None:
    """The options of a command that renders through the report layer, and its ``run``."""
    add_output_arguments(parser, formats)
    add_render_arguments(parser)
    add_set_argument(parser)
    add_reproducible_argument(parser)
    parser.set_defaults(run=run)


def add_render_arguments(parser: argparse.ArgumentParser) -> None:
    """``--lang``, ``--paper``, ``--standalone`` and ``--template`` of the report layer."""
    parser.add_argument("--lang", choices=("en", "ru", "uk"), default="en",
                        help="language of headings and term names (default: en)")
    # the choices of gyroreq.report.render.PAPER_SIZES (not imported: --help stays fast)
    parser.add_argument("--paper", choices=("a4", "letter"), default=None,
                        help="page size of the LaTeX document and of the HTML page's print "
                             "stylesheet (default: a4 for --lang ru/uk, letter for en)")
    parser.add_argument("--standalone", action="store_true",
                        help="LaTeX: a complete compilable document instead of a table fragment; "
                             "-o FOLDER/ (or an existing folder) or -o FILE.zip with --format tex "
                             "writes it as report.tex with its figures as PDF (figures/*.pdf)")
    parser.add_argument("--template", metavar="PATH", default=None,
                        help="render with your own jinja2 template (sandboxed; variables: "
                             "doc, tr, term_name, term_groups, lang, paper, plots, figures, "
                             "standalone, "
                             "version)")


DPI_RANGE = (30.0, 1200.0)
"""The resolutions ``--dpi`` accepts (dots per inch)."""


def add_dpi_argument(parser: argparse.ArgumentParser, what: str) -> None:
    """``--dpi N``: the resolution of a PNG the command writes (``what`` names it)."""
    parser.add_argument("--dpi", type=float, default=None, metavar="N",
                        help=f"resolution of {what} in dots per inch "
                             f"({DPI_RANGE[0]:g}-{DPI_RANGE[1]:g}; default: matplotlib's)")


def check_dpi(dpi: float | None) -> None:
    """A ``--dpi`` outside :data:`DPI_RANGE` (or not finite) is an input error."""
    import math

    if dpi is not None and not (math.isfinite(dpi) and DPI_RANGE[0] <= dpi <= DPI_RANGE[1]):
        raise InputError(f"expected {DPI_RANGE[0]:g} to {DPI_RANGE[1]:g} dots per inch, got "
                         f"{dpi:g}", field="--dpi")


def add_scheduler_arguments(parser: argparse.ArgumentParser, work: str) -> None:
    """``--scheduler ADDRESS`` or ``--dask`` (not both): hand the command's ``work`` to Dask.

    Read by :func:`gyroreq.analyses.executor.executor_for` (``args.scheduler``, ``args.dask``);
    the extra ``dask`` is imported only when one of them is given.
    """
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--scheduler", metavar="ADDRESS", default=None,
                       help=f"run the {work} on the Dask cluster whose scheduler is at ADDRESS, "
                            "e.g. tcp://scheduler:8786 (extra: pip install 'gyroreq[dask]'); "
                            "the result equals the local run's")
    group.add_argument("--dask", action="store_true",
                       help=f"run the {work} on a Dask LocalCluster started on this machine")


def add_set_argument(parser: argparse.ArgumentParser) -> None:
    """``--set FIELD=VALUE`` (repeatable): a what-if on the spec, validated like the file."""
    parser.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                        dest="overrides",
                        help="change one spec field before the run, e.g. --set "
                             "gyro.bias_repeatability='0.005 deg/h' --set site.latitude='60 deg' "
                             "(repeatable; a term id means its sensors value)")


def load_spec_and_warn(path: str, overrides: Sequence[str] = ()) -> Spec:
    """Load the spec at ``path`` (with ``--set`` what-ifs); its warnings go to stderr, one line
    each (naming file and field)."""
    from gyroreq.inputs.spec import load_spec

    spec = load_spec(path, overrides=overrides)
    for warning in spec.warnings:
        print(f"gyroreq: warning: {warning}", file=sys.stderr)
    return spec


def _suffix_format(path: str | None, formats: tuple[str, ...]) -> str | None:
    if not path or path == "-":
        return None
    suffixes = Path(path).suffixes
    for suffix in reversed(suffixes):
        fmt = SUFFIX_FORMATS.get(suffix.lower())
        if fmt in formats:
            return fmt
    return None


def output_suffix_format(output: str | None, formats: tuple[str, ...],
                         suffixes: Mapping[str, str] = SUFFIX_FORMATS, *,
                         format_option: bool = True) -> str | None:
    """The format the ``-o`` file's suffix names, or None for stdout (``-``) or no suffix.

    A suffix that names no format, or one this command cannot write, is an input error
    naming ``--output`` and the suffixes it can write (the caller asks only when no
    ``--format`` was given: an explicit format is written under any name; a command
    without ``--format`` passes ``format_option=False``).
    """
    if not output or output == "-":
        return None
    suffix = Path(output).suffix
    if not suffix:
        return None
    fmt = suffixes.get(suffix.lower())
    if fmt in formats:
        return fmt
    known = ", ".join(s for s, f in suffixes.items() if f in formats)
    other = fmt or SUFFIX_FORMATS.get(suffix.lower())
    what = f"this command cannot write {other}" if other else "unknown output format"
    hint = f" (or --format {'|'.join(formats)})" if format_option else ""
    raise InputError(f"{what} (the suffix {suffix!r}); expected one of the suffixes {known}{hint}",
                     file=output, field="--output")


def output_format(args: argparse.Namespace, formats: tuple[str, ...]) -> str:
    """The format asked for, else the one the output file's (or template's) suffix implies, else md.

    Without ``--format``, an ``-o`` suffix that is not one of the command's formats
    (``out.xyz``, ``sweep.tex``) is an input error rather than Markdown under that name.
    """
    if args.format:
        return args.format
    output = getattr(args, "output", None) or ""
    if "tex" in formats and (output.endswith(("/", os.sep)) or output.lower().endswith(".zip")):
        return "tex"  # a folder (named with its '/') or a .zip: LaTeX with its figures
    return (output_suffix_format(getattr(args, "output", None), formats)
            or _suffix_format(getattr(args, "template", None), formats) or "md")


def write_report(document: dict[str, Any], fmt: str, args: argparse.Namespace) -> None:
    """Render ``document`` with the report layer and write it (atomically to -o FILE);
    ``--reproducible`` leaves out its ``run`` object (wall times). LaTeX to a folder or a
    ``.zip`` (:func:`gyroreq.report.bundle.is_bundle_target`) is the standalone document with
    its figures as PDF (:mod:`gyroreq.report.bundle`, :mod:`gyroreq.report.pdf_figures`)."""
    from gyroreq.report.output import emit

    if getattr(args, "reproducible", False):
        document = {key: value for key, value in document.items() if key != "run"}
    template = getattr(args, "template", None)
    if fmt == "xlsx":
        from gyroreq.report.xlsx import write_xlsx

        write_xlsx(document, args.output)
        return
    if fmt == "reqif":
        from gyroreq.report.output import emit
        from gyroreq.report.reqif_export import reqif_text

        emit(reqif_text(document), args.output)
        return
    if template is not None:
        check_template(template)
    lang, paper = getattr(args, "lang", "en"), getattr(args, "paper", None)
    from gyroreq.report.bundle import is_bundle_target

    if fmt == "tex" and is_bundle_target(args.output):
        # a folder or a .zip: the complete document and its figures as PDF files
        from gyroreq.report.bundle import REPORT_TEX, check_bundle_target, figure_path, write_bundle
        from gyroreq.report.pdf_figures import pdf_figures

        check_bundle_target(args.output)
        drawn = pdf_figures(document, lang)
        paths = {name: figure_path(name) for name in drawn}
        text = render_or_fail(document, fmt, lang=lang, standalone=True, template=template,
                              paper=paper, figures=paths)
        write_bundle(args.output, {REPORT_TEX: text.encode("utf-8"),
                                   **{paths[name]: data for name, data in drawn.items()}},
                     reproducible=getattr(args, "reproducible", False))
        return
    text = render_or_fail(document, fmt, lang=lang, standalone=getattr(args, "standalone", False),
                          template=template, paper=paper)
    emit(text, args.output)


def check_template(template: str) -> None:
    """A ``--template`` that is not a readable UTF-8 file is an input error naming it."""
    path = Path(template)
    if path.is_dir():
        raise InputError("is a directory, expected a template file", file=template,
                         field="--template")
    if not path.is_file():
        raise InputError("template file not found", file=template, field="--template")
    try:
        path.read_text(encoding="utf-8")
        record_input(path, "template")
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start})", file=template,
                         field="--template") from None
    except OSError as exc:
        raise InputError(f"cannot read the file ({exc.strerror})", file=template,
                         field="--template") from None


def render_or_fail(document: dict[str, Any], fmt: str, **options: Any) -> str:
    """Render; any error a user template raises is an input error naming the template.

    A user template is the user's code (sandboxed): its syntax errors, undefined names,
    sandbox violations, missing includes and the exceptions its expressions raise
    (``1/0``, ``1 + "a"``) are one line naming the template and its line. So is going over
    a limit of the sandbox (its time, its output, the size of a value it builds: see
    :data:`gyroreq.report.sandbox.TEMPLATE_TIME_LIMIT_S`), the line where known. An exception
    raised outside the template's own frames is not the template's: it propagates.
    """
    import jinja2

    from gyroreq.report.render import render
    from gyroreq.report.sandbox import TemplateLimitError

    template = options.get("template")
    if template is None:
        return render(document, fmt, **options)
    try:
        return render(document, fmt, **options)
    except (jinja2.TemplateError, TemplateLimitError) as err:
        line = getattr(err, "lineno", None) or _template_line(err, template)
        raise InputError(one_line(f"template error: {err}"), file=str(template),
                         line=line) from None
    except Exception as err:
        line = _template_line(err, template)
        if line is None:
            raise
        raise InputError(one_line(f"template error: {type(err).__name__}: {err}"),
                         file=str(template), line=line) from None


def _template_line(err: BaseException, template: str) -> int | None:
    """The line of the user template in ``err``'s traceback (jinja maps frames to it), if any."""
    wanted = str(Path(template).resolve())
    line = None
    tb = err.__traceback__
    while tb is not None:
        filename = tb.tb_frame.f_code.co_filename
        if filename == wanted or filename == str(template):
            line = tb.tb_lineno
        tb = tb.tb_next
    return line
