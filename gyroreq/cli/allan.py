"""``gyroreq allan LOG --rate HZ``: a measured Allan deviation in, a datasheet out."""

from __future__ import annotations

import argparse
import datetime
import os
import sys
from pathlib import Path

from gyroreq.errors import InputError

DATASHEET_SUFFIXES = (".yaml", ".yml")
HTML_SUFFIXES = (".html", ".htm")
PNG_SUFFIXES = (".png",)


def add_parser(sub: argparse._SubParsersAction) -> None:
    from gyroreq.inputs.schema import GRADES, TECHNOLOGIES

    p = sub.add_parser(
        "allan", help="fit N, B, K (and Q) to a sensor log's Allan deviation; write a datasheet",
        description="Compute the overlapping Allan deviation of a sensor log (CSV with or without "
                    "a header, or .npy; one column per axis x, y, z, or one column; the samples' "
                    "unit from --unit or from the header, e.g. 'gyro_x [rad/s]') at octave tau, "
                    "fit the IEEE Std 952 Annex C terms (quantisation Q, random walk N, bias "
                    "instability B, rate random walk K) by weighted non-negative least squares, "
                    "and write a datasheet YAML (the largest value over the axes), an HTML page "
                    "with the plot and/or a PNG. Needs the 'allan' extra (allantools).")
    p.add_argument("log", metavar="LOG", help="the log: .npy, or text (CSV, ';', tab or spaces)")
    p.add_argument("--rate", type=float, required=True, metavar="HZ", help="sample rate in Hz")
    p.add_argument("--kind", choices=("rate", "increment"), default="rate",
                   help="rate samples (default) or angle (velocity) increments per sample")
    p.add_argument("--axis", choices=("x", "y", "z", "all"), default="all",
                   help="the axis to fit (default all columns)")
    p.add_argument("--sensor", choices=("gyro", "accel"), default="gyro",
                   help="gyro (default) or accel terms in the datasheet")
    p.add_argument("--unit", default=None,
                   help="unit of the samples, e.g. rad/s or deg/s (increments: rad or deg; "
                        "accel: m/s^2 or g, increments m/s): required unless the log's header "
                        "states it in brackets, e.g. 'gyro_x [rad/s]' (then --unit, if given, "
                        "must agree); never assumed")
    p.add_argument("--tau-min", default=None, metavar="Q", help="shortest tau in the fit, e.g. '0.1 s'")
    p.add_argument("--tau-max", default=None, metavar="Q", help="longest tau in the fit, e.g. '2 h'")
    p.add_argument("--overbound", action="store_true",
                   help="scale the fit by the smallest factor >= 1 that puts it at or above the "
                        "measured ADEV at every fitted tau")
    p.add_argument("--mask", metavar="SPEC", default=None,
                   help="judge the fit against SPEC's balanced tolerances at 1σ (the largest "
                        "fitted N, B, K over the axes against each tolerance): one line "
                        "'gyroreq: mask SPEC: met|not met|not assessed — ...' on stderr, the "
                        "verdict in the datasheet's 'mask' field, the mask on the plot; exit 1 "
                        "when not met or not decided")
    p.add_argument("-o", "--output", metavar="FILE", default=None,
                   help="write the datasheet (.yaml) to FILE instead of stdout (atomically, "
                        "with --html and --png all or none; a device or FIFO is written "
                        "into, never replaced)")
    p.add_argument("--html", metavar="FILE", default=None, help="write an HTML page with the plot")
    p.add_argument("--lang", choices=("en", "ru", "uk"), default="en",
                   help="language of the HTML page (default: en; the datasheet and the "
                        "terminal's lines are written in English)")
    p.add_argument("--png", metavar="FILE", default=None, help="write the plot as a PNG")
    from gyroreq.cli.common import add_dpi_argument

    add_dpi_argument(p, "the --png plot")
    p.add_argument("--vendor", default="unspecified", help="the datasheet's vendor")
    p.add_argument("--model", default=None, help="the datasheet's model (default: the log's name)")
    p.add_argument("--technology", choices=TECHNOLOGIES, default="other",
                   help="the sensor technology (default other)")
    p.add_argument("--grade", choices=GRADES, default=None,
                   help="the grade (default: inferred from the fitted B, and said so)")
    p.add_argument("--date", default=None, metavar="YYYY-MM-DD",
                   help="the datasheet's source date (default: today, UTC)")
    p.set_defaults(run=run)


def _check_output(path: str | None, suffixes: tuple[str, ...], option: str,
                  inputs: dict[str, str]) -> None:
    from gyroreq.report.output import check_output_path, is_special

    if path is None or (path == "-" and option == "--output"):
        return
    name = check_output_path(path, option=option)
    suffix = Path(name).suffix.lower()
    named = not is_special(name)  # a device or FIFO is written through whatever its name
    if named and ((suffix and suffix not in suffixes) or (not suffix and option != "--output")):
        raise InputError(f"expected a file name ending in {' or '.join(suffixes)}", file=name,
                         field=option)
    folder = os.path.dirname(name) or "."
    if not os.path.isdir(folder):
        raise InputError(f"cannot write: the folder {folder!r} does not exist", file=name,
                         field=option)
    target = Path(name).resolve()
    for what, other in inputs.items():
        if other and Path(other).resolve() == target:
            raise InputError(f"is also {what}; expected another file", file=name, field=option)


def _check_date(text: str | None) -> str | None:
    if text is None:
        return None
    try:
        return datetime.date.fromisoformat(text).isoformat()
    except ValueError:
        raise InputError(f"expected a date YYYY-MM-DD, got {text!r}", field="--date") from None


def _time(text: str | None, option: str) -> float | None:
    from gyroreq.inputs.units import to_si

    if text is None:
        return None
    seconds, _ = to_si(text, "[time]", field=option, example="1 s")
    if not seconds > 0:
        raise InputError(f"expected a positive time, got {text!r}", field=option)
    return seconds


def run(args: argparse.Namespace) -> int:
    from gyroreq.analyses.allan import (
        DatasheetMeta,
        allan_mask,
        analyse_log,
        datasheet_document,
        datasheet_text,
        judge_mask,
        mask_statement,
        page_result,
        png_bytes,
        require_allantools,
    )
    from gyroreq.cli.common import check_dpi
    from gyroreq.report.output import Output, write_outputs

    check_dpi(args.dpi)
    require_allantools()
    if not (args.rate > 0 and args.rate < float("inf")):
        raise InputError(f"expected a positive sample rate in Hz, got {args.rate:g}", field="--rate")
    inputs = {"the log (LOG)": args.log, "the spec (--mask)": args.mask or ""}
    _check_output(args.output, DATASHEET_SUFFIXES, "--output", inputs)
    _check_output(args.html, HTML_SUFFIXES, "--html", {**inputs, "the datasheet (--output)":
                                                        args.output or ""})
    _check_output(args.png, PNG_SUFFIXES, "--png", {**inputs, "the datasheet (--output)":
                                                     args.output or "", "the page (--html)":
                                                     args.html or ""})
    date = _check_date(args.date)
    tau_min, tau_max = _time(args.tau_min, "--tau-min"), _time(args.tau_max, "--tau-max")
    mask = None
    if args.mask is not None:
        from gyroreq.cli.common import load_spec_and_warn

        mask = allan_mask(load_spec_and_warn(args.mask), args.sensor)
    analysis = analyse_log(args.log, args.rate, kind=args.kind, axis=args.axis,
                           sensor=args.sensor, unit=args.unit, overbound=args.overbound,
                           tau_min=tau_min, tau_max=tau_max)
    meta = DatasheetMeta(vendor=args.vendor, model=args.model, technology=args.technology,
                         grade=args.grade, date=date)
    judgement = judge_mask(analysis, mask) if mask is not None else None
    document = datasheet_document(analysis, meta, judgement)
    stdout = args.output in (None, "-")
    text = datasheet_text(document, file=None if stdout else args.output)
    outputs: list[Output] = []
    if not stdout:
        outputs.append(Output(args.output, text.encode("utf-8"), "--output"))
    if args.html:
        from gyroreq.report.allan_page import render_allan_page

        page = page_result(analysis, document, judgement, lang=args.lang)
        outputs.append(Output(args.html, render_allan_page(page, args.lang).encode("utf-8"),
                              "--html"))
    if args.png:
        outputs.append(Output(args.png, png_bytes(analysis, mask, args.dpi or 130.0), "--png"))
    write_outputs(outputs)  # all or none; devices and FIFOs written through
    if stdout:
        sys.stdout.write(text)
    if judgement is None:
        return 0
    sys.stdout.flush()
    print(f"gyroreq: {mask_statement(judgement, analysis)}", file=sys.stderr)
    return 0 if judgement.verdict == "met" else 1  # not met, or not decided
