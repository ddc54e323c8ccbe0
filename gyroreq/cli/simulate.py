"""``gyroreq simulate SPEC``: Monte Carlo time-domain simulation beside the analytic budget."""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from gyroreq.cli.common import (
    add_dpi_argument,
    add_report_arguments,
    add_scheduler_arguments,
    check_dpi,
    load_spec_and_warn,
    output_format,
    write_report,
)
from gyroreq.errors import InputError

if TYPE_CHECKING:
    from gyroreq.analyses.noise_study import NoiseStudyConfig
    from gyroreq.inputs.spec import Spec

FORMATS = ("md", "html", "tex", "csv", "json")

PLOT_SUFFIXES = (".png", ".svg", ".pdf")
"""What ``--plot FILE`` can write (by the suffix; none: PNG)."""

PROGRESS_MIN_SECONDS = 1.0
"""The progress bar appears only on a terminal and once a run has lasted this long."""


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate", help="Monte Carlo simulation of the alignment; the paper's LG noise study",
        description="Simulate the stationary IMU sample by sample (errors drawn per run, quantised "
                    "increments, averaging, the alignment algorithm) and compare the azimuth-error "
                    "distribution with the analytic budget. Exit 1 when the simulated error at the "
                    "requirement's level exceeds the requirement.")
    p.add_argument("spec", metavar="SPEC", help="YAML spec file (- for standard input)")
    p.add_argument("--runs", type=int, default=1000, help="number of simulated alignments (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="random seed; the same seed gives the same result")
    p.add_argument("--rate", type=float, default=None, metavar="HZ",
                   help="IMU output rate (default 100 Hz; the noise study uses 200 Hz unless given)")
    p.add_argument("--per-term", action="store_true",
                   help="also simulate each error alone (validation against the analytic model)")
    p.add_argument("--noise-study", action="store_true",
                   help="the paper's LG noise study: five ways of processing a noisy LG output")
    p.add_argument("--noise-records", type=int, default=None, metavar="N",
                   help="independent records in the noise study (default 32)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="threads (default: CPU count, at most 4); with --dask, the local "
                        "cluster's worker processes")
    add_scheduler_arguments(p, "chunks of runs")
    p.add_argument("--plot", metavar="FILE", default=None,
                   help="write the histogram (and the noise study's A(t)) to FILE (.png, .svg, .pdf)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    add_dpi_argument(p, "the --plot PNG")
    add_report_arguments(p, FORMATS, run)


class ProgressBar:
    """A one-line bar on a terminal's stderr, shown once the work has lasted a second."""

    def __init__(self, stream: TextIO, label: str) -> None:
        self.stream = stream
        self.label = label
        self.start = time.perf_counter()
        self.shown = False

    def __call__(self, done: int, total: int) -> None:
        elapsed = time.perf_counter() - self.start
        if elapsed < PROGRESS_MIN_SECONDS and done < total:
            return
        if not self.shown and done >= total:
            return
        self.shown = True
        width = 30
        filled = int(width * done / max(total, 1))
        eta = elapsed * (total - done) / done if done else math.inf
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] "
                          f"{done}/{total} runs, {elapsed:.0f} s, ETA {eta:.0f} s ")
        if done >= total:
            self.stream.write("\n")
        self.stream.flush()


def _check_positive(value: float | int | None, option: str) -> None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise InputError(f"expected a positive number, got {value:g}", field=option)


def _check_plot(path: str | None) -> None:
    from gyroreq.report.output import check_output_path

    if path is None:
        return
    suffix = Path(check_output_path(path, option="--plot")).suffix
    if suffix and suffix.lower() not in PLOT_SUFFIXES:
        raise InputError(f"cannot tell the figure format from the suffix {suffix!r}; expected "
                         f"{', '.join(PLOT_SUFFIXES)}", file=path, field="--plot")


def run(args: argparse.Namespace) -> int:
    from gyroreq.analyses.executor import default_workers, executor_for
    from gyroreq.analyses.simulate import simulate_spec
    from gyroreq.report.simulation_document import simulation_document

    fmt = output_format(args, FORMATS)
    for value, option in ((args.runs, "--runs"), (args.rate, "--rate"),
                          (args.noise_records, "--noise-records"), (args.workers, "--workers")):
        _check_positive(value, option)
    if args.noise_records is not None and args.noise_records < 2:
        raise InputError("expected at least 2 records (δA is a spread across records)",
                         field="--noise-records")
    if args.seed < 0:
        raise InputError(f"expected a non-negative integer, got {args.seed}", field="--seed")
    _check_plot(args.plot)
    check_dpi(args.dpi)
    spec = load_spec_and_warn(args.spec, args.overrides)
    if args.noise_study:  # refused before the Monte Carlo, not after it
        _check_noise_study(spec, args)
    show = not args.no_progress and sys.stderr.isatty()
    progress = ProgressBar(sys.stderr, "simulate") if show else None
    with executor_for(args.scheduler, args.dask, args.workers,
                      local_default=default_workers()) as executor:  # connects before any work
        sim = simulate_spec(spec, args.runs, args.seed, args.rate, per_term=args.per_term,
                            workers=args.workers, progress=progress, executor=executor)
    document = simulation_document(sim)
    from gyroreq.analyses.reporting import provenance

    document["provenance"] = provenance(spec)
    if args.noise_study:
        document["noise_study"] = _noise_study(spec, args)
    if args.plot:
        from gyroreq.report.output import output_error
        from gyroreq.report.simulation_plots import write_plot

        document["plot"] = args.plot
        try:
            write_plot(document, args.plot, dpi=args.dpi)
        except OSError as exc:
            raise output_error(args.plot, exc, "--plot") from None
    write_report(document, fmt, args)
    return 1 if sim.requirement_met is False else 0  # not met or undecided


def _noise_config(spec: Spec, args: argparse.Namespace) -> NoiseStudyConfig:
    """The noise study's settings for this spec and these options (one dwell only)."""
    from dataclasses import replace

    from gyroreq.analyses.noise_study import NoiseStudyConfig

    if spec.op.procedure.indexed:
        raise InputError("--noise-study models the gyro read-out of one dwell: expected a "
                         "one-position spec (alignment.positions: 1)", file=args.spec,
                         field="alignment.positions", line=spec.lines.get("alignment.positions"))
    config = NoiseStudyConfig()
    if args.rate is not None:
        config = replace(config, rate_hz=args.rate)
    if args.noise_records is not None:
        config = replace(config, realisations=args.noise_records)
    if spec.requirement is not None:
        config = replace(config, target=spec.requirement.azimuth)
    return config


def _check_noise_study(spec: Spec, args: argparse.Namespace) -> None:
    """A noise study too large for this machine's memory is refused before any work."""
    from gyroreq.analyses.noise_study import METHODS
    from gyroreq.analyses.resources import check_noise_study

    config = _noise_config(spec, args)
    samples, outputs = config.record_shape()
    check_noise_study(config.realisations, outputs, samples, config.chunk, len(METHODS))


def _noise_study(spec: Spec, args: argparse.Namespace) -> dict[str, Any]:
    """Run the noise study at the spec's operating point; its target is the requirement."""
    from gyroreq.analyses.noise_study import run_noise_study
    from gyroreq.analyses.simulate import SimulationInputError, spec_levels
    from gyroreq.report.simulation_document import noise_study_document
    from gyroreq.terms import term_index

    config = _noise_config(spec, args)
    levels, _ = spec_levels(spec)
    pulse = float(levels.scale[term_index("gyro.quantization")])
    walk = float(levels.scale[term_index("gyro.random_walk")])
    drift = float(levels.one_sigma[term_index("gyro.in_run_bias")])
    try:
        scenarios = run_noise_study(spec.op, pulse, walk, drift, config, args.seed)
    except SimulationInputError as err:
        raise InputError(str(err), file=args.spec, field=f"--{err.field}") from None
    return noise_study_document(scenarios, config, spec.op.alignment_time, pulse, drift)
