"""``gyroreq import kalibr IMU_YAML`` and ``gyroreq export kalibr|matlab SPEC``: interchange.

* ``import kalibr IMU_YAML [-o DATASHEET.yaml] [--name NAME]``: a Kalibr ``imu.yaml`` as a
  gyroreq datasheet (:mod:`gyroreq.inputs.kalibr`), checked by loading it back.
* ``export kalibr|matlab SPEC [--tolerances] [--rate HZ] [-o FILE]``: the spec's sensor
  values, or with ``--tolerances`` its balanced tolerances, as a Kalibr ``imu.yaml`` or a
  MATLAB ``imuSensor`` snippet (:mod:`gyroreq.report.matlab`), at 1σ.

:func:`add_parser` adds two top-level commands, ``import`` and ``export``, each taking the
format as its first argument. Input errors are one line naming the file and the field
(exit 2); files are written atomically.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING

from gyroreq.errors import InputError

if TYPE_CHECKING:
    from gyroreq.inputs.spec import Spec

IMPORT_FORMATS = ("kalibr",)
EXPORT_FORMATS = ("kalibr", "matlab")
GRADES = ("navigation", "tactical", "industrial", "consumer")
TECHNOLOGIES = ("RLG", "FOG", "MEMS", "HRG", "DTG", "quartz", "other")


def add_parser(sub: argparse._SubParsersAction) -> None:
    """Add the commands ``import`` and ``export`` to ``sub``."""
    imp = sub.add_parser(
        "import", help="a Kalibr imu.yaml as a gyroreq datasheet",
        description="Convert IMU_YAML, a Kalibr IMU configuration (continuous-time noise "
                    "densities), into a gyroreq datasheet: gyroscope_noise_density → "
                    "gyro.random_walk, accelerometer_noise_density → accel.velocity_random_walk, "
                    "gyroscope_random_walk → gyro.rate_random_walk; the accelerometer random "
                    "walk, rate and topic are recorded under 'other'.")
    imp.add_argument("format", metavar="FORMAT", choices=IMPORT_FORMATS,
                     help="the input's format: kalibr")
    imp.add_argument("source", metavar="IMU_YAML", help="the Kalibr imu.yaml")
    imp.add_argument("-o", "--output", metavar="DATASHEET.yaml", default=None,
                     help="write the datasheet to this file atomically (default: stdout)")
    imp.add_argument("--name", default=None,
                     help="the datasheet's model name (default: the file's name without suffix)")
    imp.add_argument("--vendor", default="Kalibr",
                     help="the vendor (default 'Kalibr': a Kalibr file names none)")
    imp.add_argument("--grade", choices=GRADES, default="industrial",
                     help="the grade (default industrial: a Kalibr file states none)")
    imp.add_argument("--technology", choices=TECHNOLOGIES, default="other",
                     help="the gyro technology (default other: a Kalibr file states none)")
    imp.set_defaults(run=run_import)

    exp = sub.add_parser(
        "export", help="a spec's values or balanced tolerances as Kalibr imu.yaml or MATLAB",
        description="Write SPEC's sensor values (or, with --tolerances, its balanced "
                    "tolerances) at 1 sigma as a Kalibr imu.yaml (needs --rate and "
                    "--accel-random-walk, and the spec's gyro.random_walk, "
                    "gyro.rate_random_walk and accel.velocity_random_walk) or as a MATLAB "
                    "snippet of gyroparams/accelparams objects for imuSensor.")
    exp.add_argument("format", metavar="FORMAT", choices=EXPORT_FORMATS,
                     help="kalibr (imu.yaml) or matlab (imuSensor snippet)")
    exp.add_argument("spec", metavar="SPEC", help="YAML spec file (- for standard input)")
    exp.add_argument("--tolerances", action="store_true",
                     help="export the balanced tolerances instead of the spec's sensor values")
    exp.add_argument("--rate", metavar="HZ", default=None,
                     help="the IMU's sample rate, e.g. 200 or '200 Hz' (Kalibr's update_rate; "
                          "MATLAB's SampleRate and Resolution)")
    exp.add_argument("--rostopic", default=None, help="kalibr: the ROS topic (default /imu0)")
    exp.add_argument("--accel-random-walk", metavar="Q", default=None,
                     help="kalibr: accelerometer_random_walk, which has no gyroreq term, "
                          "e.g. '4.33e-4 m/s^3/sqrt(Hz)'")
    exp.add_argument("--noise-type", choices=("single-sided", "double-sided"), default=None,
                     help="matlab: the NoiseType the densities are written for (default "
                          "single-sided, which takes them as they are)")
    exp.add_argument("-o", "--output", metavar="FILE", default=None,
                     help="write to FILE atomically (default: stdout)")
    exp.set_defaults(run=run_export)


# --------------------------------------------------------------------------- import

def run_import(args: argparse.Namespace) -> int:
    from gyroreq import __version__
    from gyroreq.inputs.datasheet import load_datasheet
    from gyroreq.inputs.kalibr import datasheet_mapping, datasheet_yaml, read_kalibr
    from gyroreq.report.output import emit

    _refuse_overwriting(args.output, args.source, "IMU_YAML")
    for flag, text in (("--name", args.name), ("--vendor", args.vendor)):
        if text is not None and not text.strip():
            raise InputError("expected a non-empty name", field=flag)
    imu = read_kalibr(args.source)
    mapping = datasheet_mapping(imu, model=args.name, vendor=args.vendor, grade=args.grade,
                                technology=args.technology)
    load_datasheet(mapping, file=args.output or "<stdout>")  # what is written loads back
    header = [f"{mapping['vendor']} {mapping['model']}: imported from the Kalibr IMU "
              f"configuration {args.source}",
              f"by gyroreq {__version__} (gyroreq import kalibr). Kalibr's densities are "
              "continuous-time (two-sided), 1 sigma.", ""]
    emit(datasheet_yaml(mapping, header=header), args.output)
    return 0


def _refuse_overwriting(output: str | None, source: str, name: str) -> None:
    if output in (None, "", "-"):
        return
    if Path(output).resolve() == Path(source).resolve():
        raise InputError(f"is also the command's input ({name}); expected another file",
                         file=output, field="--output")


# --------------------------------------------------------------------------- export

def run_export(args: argparse.Namespace) -> int:
    from gyroreq.cli.common import load_spec_and_warn
    from gyroreq.report.output import emit

    _check_options(args)
    spec = load_spec_and_warn(args.spec)
    rate = _rate(args.rate)
    values, what = _values(spec, args.tolerances)
    header = _header(spec, args, what)
    if args.format == "kalibr":
        from gyroreq.inputs.kalibr import DEFAULT_ROSTOPIC, kalibr_from_terms, kalibr_yaml

        imu = kalibr_from_terms(values, update_rate=rate,
                                accelerometer_random_walk=_accel_random_walk(args.accel_random_walk),
                                rostopic=args.rostopic or DEFAULT_ROSTOPIC, file=spec.file,
                                what=what)
        text = kalibr_yaml(imu, header=header)
    else:
        from gyroreq.report.matlab import matlab_snippet

        text = matlab_snippet(values, sample_rate=rate, noise_type=args.noise_type or "single-sided",
                              header=header, what=what, alignment_time=spec.op.alignment_time)
    emit(text, args.output)
    return 0


def _check_options(args: argparse.Namespace) -> None:
    """Options of the other format are input errors rather than silently ignored."""
    only = {"kalibr": (("rostopic", "--rostopic"), ("accel_random_walk", "--accel-random-walk")),
            "matlab": (("noise_type", "--noise-type"),)}
    for fmt, options in only.items():
        if fmt == args.format:
            continue
        for dest, flag in options:
            if getattr(args, dest) is not None:
                raise InputError(f"applies only to 'export {fmt}', not to 'export {args.format}'",
                                 field=flag)


def _values(spec: Spec, tolerances: bool) -> tuple[dict[str, float], str]:
    """term id → 1σ SI value (the spec's sensors, or its balanced tolerances), and their name."""
    from gyroreq.inputs.spec import to_level
    from gyroreq.terms import TERM_IDS

    if not tolerances:
        return {tid: to_level(g.value_si, g.sigma, 1.0) for tid, g in spec.sensors.items()}, "value"
    if spec.requirement is None:
        raise InputError("--tolerances needs the spec's requirement (e.g. requirement: "
                         "{azimuth: 3 arcmin})", file=spec.file, field="requirement")
    from gyroreq.solve.inverse import compute_allocation

    result = compute_allocation(spec)
    tol = result.tolerances_si() / spec.sigma  # at the requirement's level → 1σ
    return {tid: float(x) for tid, x in zip(TERM_IDS, tol, strict=True)}, "balanced tolerance"


def _header(spec: Spec, args: argparse.Namespace, what: str) -> list[str]:
    from gyroreq import __version__
    from gyroreq.number_format import ARCMIN

    scaled = " (each value's own level divided out)" if not args.tolerances else ""
    lines = [f"{spec.name}: {'balanced tolerances' if args.tolerances else 'sensor values'} "
             f"of {args.spec}, at 1 sigma{scaled}",
             f"exported by gyroreq {__version__} (gyroreq export {args.format}"
             f"{' --tolerances' if args.tolerances else ''})"]
    req = spec.requirement
    if args.tolerances and req is not None:
        scaled = f"; {what}s divided by {req.sigma:g} to 1 sigma" if req.sigma != 1 else ""
        lines.append(f"requirement: azimuth error <= {req.azimuth / ARCMIN:.4g} arcmin "
                     f"({req.combine.upper()}, {req.sigma:g} sigma){scaled}")
    if args.format == "kalibr":
        lines.append("continuous-time densities (Kalibr wiki, IMU Noise Model): the two-sided "
                     "density = the ARW / VRW")
    return [*lines, ""]


def _rate(text: str | None) -> float | None:
    """``--rate``: Hz as a bare number (200) or a frequency with its unit ('200 Hz')."""
    if text is None:
        return None
    from gyroreq.inputs.units import convert

    try:
        rate = float(text)
    except ValueError:
        rate = convert(text, "1 / [time]", field="--rate", example="200 Hz").value_si
    if not (math.isfinite(rate) and rate > 0):
        raise InputError(f"expected a positive sample rate such as 200 or '200 Hz', got {text!r}",
                         field="--rate")
    return rate


def _accel_random_walk(text: str | None) -> float | None:
    if text is None:
        return None
    from gyroreq.inputs.kalibr import KEY_BY_NAME
    from gyroreq.inputs.units import convert

    key = KEY_BY_NAME["accelerometer_random_walk"]
    try:
        value = float(text)  # a bare number: Kalibr's own unit
    except ValueError:
        value = convert(text, key.dimension, field="--accel-random-walk",
                        example=f"4.33e-4 {key.unit}").value_si
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"expected a positive value such as '4.33e-4 {key.unit}', got {text!r}",
                         field="--accel-random-walk")
    return value
