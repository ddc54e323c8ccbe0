"""``gyroreq allan``: a measured Allan deviation in, a datasheet out.

A use case over a sensor log (CSV with or without a header, or ``.npy``; one column per
axis x, y, z, or a single column): the overlapping Allan deviation (ADEV) of each axis at
octave τ (:func:`allantools.oadev`), the equivalent degrees of freedom of every point
(Greenhall's algorithm, :func:`allantools.edf_greenhall`) and its confidence interval
(:func:`allantools.confidence_interval`), then the IEEE Std 952-1997 Annex C noise terms
by a weighted non-negative least-squares fit of the Allan variance::

    σ²(τ) = 3Q²/τ² + N²/τ + (2 ln 2/π)·B² + K²·τ/3

Q quantisation (slope −1 of σ), N angle (velocity) random walk (slope −½), B bias
instability (flat: σ = 0.6643·B), K rate (acceleration) random walk (slope +½).

The fit, step by step (docs of each function below):

* The unknowns are c = (Q², N², B², K²) ≥ 0, linear in σ²: :func:`scipy.optimize.nnls`.
* Weights: 1 / SD of each σ̂², with SD = σ²·√(2/ν) the width of the point's χ² interval
  of ν degrees of freedom. ν needs the noise type at τ (Greenhall's edf depends on it):
  that is the fitted term that dominates σ² there. σ² and ν are evaluated on the fitted
  curve, not on the measured points, and the fit is iterated to a fixed point (weighting
  by the measured points favours the points that happen to scatter low: a Monte Carlo
  gave K² 9 % low). The first pass takes the measured points and the noise type from
  their local slope.
* Q is kept only when it is significant (ĉ_Q > 2 SD); otherwise the fit is repeated
  without it and Q is reported as not detected (with its upper limit).
* The covariance of ĉ is the weighted least-squares sandwich M⁻¹ (Xᵀ R X) M⁻¹ with the
  *correlation* R of the ADEV estimates at different τ. Overlapping estimates one octave
  apart share much of their data: their correlation is 0.5 (white rate noise), 0.7
  (flicker) and 0.9 (random-walk rate). R is the large-sample correlation computed from
  the fitted noise spectrum (:func:`adev_correlation`). The covariance gives the SD of
  each ĉ: Q's significance test, the upper limit of a coefficient fitted as 0
  (√(ĉ + 2 SD)), and the studentization of the bootstrap.
* Intervals: a parametric bootstrap (:func:`bootstrap_replicas`). :data:`BOOTSTRAP_REPLICAS`
  Allan curves are re-simulated from the fitted coefficients (each estimate χ² with
  Greenhall's edf on the fitted curve, the estimates joined by a Gaussian copula with R)
  and refitted; the 68.3 % interval is the bootstrap-t interval on ln ĉ
  (:func:`studentized_interval`): the estimate is always inside it. The χ² interval with
  ν = 2(ĉ/SD)² that it replaces covered K in 82 % of 100 logs where K dominates three
  octaves, and put its lower end above the estimate for a weak coefficient (ν < 0.2).
  Re-simulating the curve instead of the log costs the same for every record length
  (1.3 ms a replica; a replica log of 10⁷ samples takes 7 s); over 100 logs of 2¹⁵
  samples both gave the same coverage within its binomial error (docs/model.md, "Allan fit").
* N's interval also carries a model-error allowance (:func:`n_model_allowance`,
  :data:`N_MODEL_ALLOWANCE`): what the flicker does above the fitted band is not in the
  model but moves N.
* ``overbound``: all coefficients scaled by the smallest common factor ≥ 1 for which the
  fitted curve is at or above the measured ADEV at every fitted τ.

The datasheet written from it (:func:`datasheet_document`) is in this repository's
datasheet format, validated by :func:`gyroreq.inputs.datasheet.load_datasheet`: each value
has ``statistic: fitted`` and a ``fit`` block (68.3 % interval, τ range, record length,
samples, log); a coefficient of N, B, K that every axis fits as 0 is written as its upper
limit with ``statistic: limit`` (a bound to the budgets, not 0); Q enters the pulse-value
term as ``kind: allan_q`` (μ = √12·Q, an assumption stated with it); the method and the
axes are in ``notes``.
"""

from __future__ import annotations

import datetime
import hashlib
import math
import os
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gyroreq import __version__
from gyroreq.errors import GyroreqError, InputError
from gyroreq.inputfiles import record as record_input
from gyroreq.inputs.conventions import ALLAN_FLICKER_FACTOR
from gyroreq.inputs.units import si_factor

if TYPE_CHECKING:
    from types import ModuleType

    from gyroreq.inputs.spec import Spec

EXTRA = "allan"
"""The optional-dependency extra that installs allantools: ``pip install 'gyroreq[allan]'``."""

FLICKER = ALLAN_FLICKER_FACTOR ** 2
"""2 ln 2 / π: the Allan variance of flicker (bias-instability) noise is FLICKER·B²."""

COEFFICIENTS = ("Q", "N", "B", "K")
"""The IEEE Std 952 Annex C terms, in the order of the fit's columns."""

ALPHA = {"Q": 2, "N": 0, "B": -1, "K": -2}
"""Power-law exponent α of the rate PSD (S ∝ f^α) of each term: white phase (angle)
noise, white rate, flicker rate, random-walk rate: Greenhall's edf needs it."""

STOP_RATIO = 4
"""The longest τ is the record / 4 (Stable32's stop ratio for the overlapping ADEV)."""

MIN_FIT_TAUS = 6
"""A 4-coefficient fit needs at least this many octave τ values."""

MIN_SAMPLES = STOP_RATIO * 2 ** (MIN_FIT_TAUS - 1) - 1
"""127: the fewest samples that give MIN_FIT_TAUS octave τ values with τ ≤ record / 4."""

ONE_SIGMA = math.erf(1 / math.sqrt(2))
"""0.6827: the confidence of a 1σ interval."""

Q_SIGNIFICANCE = 2.0
"""Q is reported (and kept in the fit) only when ĉ_Q exceeds this many SDs."""

MAX_ITERATIONS = 60


class MissingExtraError(GyroreqError):
    """An optional dependency is not installed: exit 2, one line naming the extra."""

    exit_code = 2


def require_allantools() -> ModuleType:
    """The allantools module, or a one-line error naming the extra that installs it."""
    try:
        import allantools
    except ImportError:
        raise MissingExtraError(
            f"the allan command needs allantools, which is not installed: "
            f"pip install 'gyroreq[{EXTRA}]' (the '{EXTRA}' extra, allantools>=2019.9)") from None
    return allantools


# --------------------------------------------------------------------------- sensors

@dataclass(frozen=True)
class Quantity:
    """How one fitted coefficient is written: datasheet term (or ``other``), unit, names."""

    coefficient: str
    term: str | None
    """``gyro.random_walk`` etc.; None: recorded under ``other`` (no such term)."""
    name: str
    unit: str
    dimension: str
    kind: str | None = None


@dataclass(frozen=True)
class Sensor:
    """A sensor family: the log's quantities and the datasheet terms of the coefficients."""

    group: str
    datasheet_kind: str
    rate_dimension: str
    increment_dimension: str
    rate_unit: str
    increment_unit: str
    plot_unit: str
    quantities: dict[str, Quantity]

    def unit_dimension(self, kind: str) -> str:
        return self.rate_dimension if kind == "rate" else self.increment_dimension


SENSORS: dict[str, Sensor] = {
    "gyro": Sensor(
        "gyro", "gyro", "[angle] / [time]", "[angle]", "deg/s", "deg", "deg/h", {
            "Q": Quantity("Q", "gyro.quantization", "angle quantisation noise Q", "arcsec",
                          "[angle]", kind="allan_q"),
            "N": Quantity("N", "gyro.random_walk", "angle random walk N", "deg/sqrt(h)",
                          "[angle] / [time] ** 0.5", kind="angle_random_walk"),
            "B": Quantity("B", "gyro.in_run_bias", "bias instability B", "deg/h",
                          "[angle] / [time]", kind="ieee_b"),
            "K": Quantity("K", "gyro.rate_random_walk", "rate random walk K", "deg/h/sqrt(h)",
                          "[angle] / [time] ** 1.5"),
        }),
    "accel": Sensor(
        "accel", "accelerometer", "[length] / [time] ** 2", "[length] / [time]", "m/s^2", "m/s",
        "ug", {
            "Q": Quantity("Q", "accel.quantization", "velocity quantisation noise Q", "m/s",
                          "[length] / [time]", kind="allan_q"),
            "N": Quantity("N", "accel.velocity_random_walk", "velocity random walk N",
                          "m/s/sqrt(h)", "[length] / [time] ** 1.5"),
            "B": Quantity("B", "accel.in_run_bias", "bias instability B", "ug",
                          "[length] / [time] ** 2", kind="ieee_b"),
            "K": Quantity("K", None, "acceleration random walk K", "m/s/h/sqrt(h)",
                          "[length] / [time] ** 2.5"),
        }),
}

GRADE_LIMITS: dict[str, tuple[tuple[str, float], ...]] = {
    "gyro": (("navigation", 0.05), ("tactical", 10.0), ("industrial", 100.0)),
    "accel": (("navigation", 50.0), ("tactical", 1000.0), ("industrial", 10000.0)),
}
"""A rule of thumb for the datasheet's required ``grade`` when none is given: the
fitted B (deg/h, µg) at or below each limit; above the last, ``consumer``."""


def infer_grade(sensor: str, bias_instability: float | None) -> str:
    """The grade the rule of thumb :data:`GRADE_LIMITS` gives for B (in the plot unit)."""
    if bias_instability is None:
        return "industrial"
    for grade, limit in GRADE_LIMITS[sensor]:
        if bias_instability <= limit:
            return grade
    return "consumer"


# --------------------------------------------------------------------------- the log

AXES = ("x", "y", "z")


@dataclass(frozen=True)
class Log:
    """A sensor log as read: ``data`` (samples × columns) in the file's unit, float64."""

    file: str
    data: np.ndarray
    axes: tuple[str, ...]
    """The axis of each column (``("x",)`` for a single column)."""
    names: tuple[str, ...]
    """The header's column names, without their units (or ``column 1`` …)."""
    header: bool
    sha256: str
    first_line: int
    """1-based line of the first sample (CSV), 0 for ``.npy``."""
    units: tuple[str | None, ...] = ()
    """The unit each column's header cell states (``gyro_x [rad/s]``: :func:`header_unit`),
    None where it states none; empty without a header."""

    @property
    def n_samples(self) -> int:
        return int(self.data.shape[0])

    def column(self, axis: str) -> np.ndarray:
        return np.ascontiguousarray(self.data[:, self.axes.index(axis)], dtype=np.float64)

    def field(self, axis: str) -> str:
        """How an error names the column of ``axis``."""
        i = self.axes.index(axis)
        name = self.names[i]
        return f"column {axis}" if name in (axis, f"column {i + 1}") else f"column {axis} ({name!r})"


def read_log(path: str | os.PathLike[str]) -> Log:
    """Read a log: ``.npy`` (shape (n,), (n, 1) or (n, 3)) or text (CSV, ``;``, tab or
    spaces; a header line of names is optional; ``#`` starts a comment).

    Every failure is one :class:`InputError` naming the file (and the line or column):
    unreadable, empty, 2 or more than 3 columns, a cell that is not a number, NaN or
    infinity, fewer than :data:`MIN_SAMPLES` samples.
    """
    name = os.fspath(path)
    p = Path(name)
    if p.is_dir():
        raise InputError("is a directory, expected a log file", file=name, field="LOG")
    if not p.is_file():
        raise InputError("log file not found", file=name, field="LOG")
    try:
        with open(p, "rb") as fh:
            digest = hashlib.file_digest(fh, "sha256").hexdigest()
        record_input(p, "log")
    except OSError as exc:
        raise InputError(f"cannot read the log ({exc.strerror or exc})", file=name,
                         field="LOG") from None
    if p.suffix.lower() == ".npy":
        data, names, header, first = _read_npy(name), None, False, 0
    else:
        data, names, header, first = _read_text(name)
    ncols = data.shape[1]
    if ncols not in (1, 3):
        hint = (" (a transposed array? samples go along the first axis)"
                if ncols > 3 and data.shape[0] in (1, 3) else "")
        raise InputError(f"{ncols} columns; expected 1 (one axis) or 3 (x, y, z){hint}", file=name,
                         field="columns", line=first or None)
    cells = [header_unit(n) for n in names] if names else []
    columns = (tuple(n for n, _ in cells) if names
               else tuple(f"column {i + 1}" for i in range(ncols)))
    axes = _axes_of(columns) if header else AXES[:ncols]
    log = Log(file=name, data=data, axes=axes, names=columns, header=header, sha256=digest,
              first_line=first, units=tuple(u for _, u in cells))
    if log.n_samples < MIN_SAMPLES:
        raise InputError(f"{log.n_samples} samples; the fit needs at least {MIN_SAMPLES} "
                         f"({MIN_FIT_TAUS} octave τ values up to a quarter of the record for "
                         f"{len(COEFFICIENTS)} coefficients)", file=name, field="samples")
    for axis in log.axes:
        _check_finite(log, axis)
    return log


_HEADER_UNIT = re.compile(r"^(?P<name>.*?)\s*\[(?P<unit>[^\[\]]*)\]\s*$")


def header_unit(cell: str) -> tuple[str, str | None]:
    """A header cell split into its name and the unit it states in brackets at its end:
    ``gyro_x [rad/s]`` → ``("gyro_x", "rad/s")``; ``gyro_x`` → ``("gyro_x", None)``."""
    found = _HEADER_UNIT.match(cell)
    if found is None or not found["name"].strip():
        return cell, None
    return found["name"].strip(), found["unit"].strip() or None


def _axes_of(names: Sequence[str]) -> tuple[str, ...]:
    """Columns by name when the header names the axes (``x``, ``gyro_y``, ``Z`` …: the
    last letter, a permutation), else by position."""
    if len(names) == 1:
        return ("x",)
    last = [n.strip().lower()[-1:] for n in names]
    if sorted(last) == list(AXES):
        return tuple(last)
    return AXES[: len(names)]


def _check_finite(log: Log, axis: str) -> None:
    i = log.axes.index(axis)
    col = log.data[:, i]
    bad = ~np.isfinite(col)
    if bad.any():
        k = int(np.argmax(bad))
        what = "NaN (not a number or an empty cell)" if np.isnan(col[k]) else "an infinite value"
        line = log.first_line + _data_line_offset(log, k) if log.first_line else None
        where = "" if line else f" at sample {k} (0-based)"
        raise InputError(f"{what}{where}; expected a finite number in every sample",
                         file=log.file, field=log.field(axis), line=line)


def _data_line_offset(log: Log, k: int) -> int:
    """Lines from the first sample to sample ``k`` (blank and comment lines counted)."""
    if k == 0:
        return 0
    count = -1
    with open(log.file, encoding="utf-8", errors="replace") as fh:
        for number, text in enumerate(fh, start=1):
            if number < log.first_line:
                continue
            stripped = text.split("#", 1)[0].strip()
            if stripped:
                count += 1
                if count == k:
                    return number - log.first_line
    return k


def _read_npy(name: str) -> np.ndarray:
    try:
        arr = np.load(name, mmap_mode="r", allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        raise InputError(f"not a readable .npy array ({' '.join(str(exc).split())})", file=name,
                         field="LOG") from None
    if not isinstance(arr, np.ndarray) or arr.dtype.kind not in "biuf":
        raise InputError(f"expected a real numeric array, got dtype {getattr(arr, 'dtype', '?')}",
                         file=name, field="dtype")
    if arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    if arr.ndim != 2:
        raise InputError(f"array of shape {arr.shape}; expected (samples,) or (samples, 3)",
                         file=name, field="shape")
    return arr


_DELIMITERS = (",", ";", "\t")
_HEADER_CELL = re.compile(r"\S+(?:\s*\[[^\[\]]*\])?")


def _read_text(name: str) -> tuple[np.ndarray, list[str] | None, bool, int]:
    """(data, header names or None, has header, line of the first sample)."""
    import pandas as pd

    try:
        first_lines = _first_lines(name, 2)
    except UnicodeDecodeError as exc:
        raise InputError(f"not a text log (byte {exc.start} is not UTF-8); a binary log "
                         f"must be a .npy array", file=name, field="LOG") from None
    if not first_lines:
        raise InputError("no samples (the log is empty)", file=name, field="samples")
    (line1, text1), *rest = first_lines
    delimiter = next((d for d in _DELIMITERS if d in text1), None)
    cells = _split(text1, delimiter)
    header = not all(_is_number(c) for c in cells)
    if header and delimiter is None:  # a unit in brackets stays with its name: "gyro_x [rad/s]"
        cells = _HEADER_CELL.findall(text1)
    names = [c.strip().strip('"').strip("'") for c in cells] if header else None
    first = rest[0][0] if header and rest else (line1 if not header else 0)
    if header and not rest:
        raise InputError("no samples after the header line", file=name, field="samples",
                         line=line1)
    try:
        frame = pd.read_csv(
            name, sep=delimiter if delimiter else r"\s+", header=None, comment="#",
            skiprows=line1 if header else line1 - 1, dtype=np.float64, engine="c",
            skip_blank_lines=True, na_filter=True, skipinitialspace=True,
            encoding="utf-8-sig")
    except pd.errors.ParserError as exc:
        raise _ragged(name, exc, names, first) from None
    except (ValueError, TypeError):
        raise _not_a_number(name, delimiter, first, names) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start})", file=name, field="LOG") from None
    data = frame.to_numpy(dtype=np.float64, copy=False)
    if names is not None and len(names) != data.shape[1]:
        raise InputError(f"the header names {len(names)} columns but the rows have "
                         f"{data.shape[1]}", file=name, field="columns", line=line1)
    return data, names, header, first


def _first_lines(name: str, count: int) -> list[tuple[int, str]]:
    """The first ``count`` non-blank, non-comment lines with their 1-based numbers."""
    found: list[tuple[int, str]] = []
    with open(name, encoding="utf-8-sig") as fh:
        for number, text in enumerate(fh, start=1):
            stripped = text.split("#", 1)[0].strip()
            if stripped:
                found.append((number, stripped))
                if len(found) == count:
                    break
    return found


def _split(text: str, delimiter: str | None) -> list[str]:
    return text.split(delimiter) if delimiter else text.split()


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return cell.strip() == ""
    return True


def _ragged(name: str, exc: Exception, names: list[str] | None, first: int) -> InputError:
    message = " ".join(str(exc).split())
    found = re.search(r"Expected (\d+) fields in line (\d+), saw (\d+)", message)
    if found:
        expected, line, saw = (int(g) for g in found.groups())
        return InputError(f"{saw} columns where the first row has {expected}", file=name,
                          field="columns", line=line)
    return InputError(f"cannot parse the log ({message})", file=name, field="LOG")


def _not_a_number(name: str, delimiter: str | None, first: int,
                  names: list[str] | None) -> InputError:
    """Find the first cell that is not a number (only on this error path: slow)."""
    with open(name, encoding="utf-8", errors="replace") as fh:
        for number, text in enumerate(fh, start=1):
            if number < first:
                continue
            stripped = text.split("#", 1)[0].strip()
            if not stripped:
                continue
            for i, cell in enumerate(_split(stripped, delimiter)):
                if not _is_number(cell):
                    if names and i < len(names):
                        column = f"column {names[i]!r}"
                    else:
                        column = f"column {AXES[i]}" if i < len(AXES) else f"column {i + 1}"
                    return InputError(f"{cell.strip()[:20]!r} is not a number", file=name,
                                      field=column, line=number)
    return InputError("a cell is not a number", file=name, field="LOG")


# --------------------------------------------------------------------------- ADEV

@dataclass(frozen=True)
class AllanCurve:
    """The overlapping ADEV of one axis at octave τ = m/rate (SI rate units)."""

    tau: np.ndarray
    adev: np.ndarray
    m: np.ndarray
    n_phase: int
    rate_hz: float

    @property
    def tau0(self) -> float:
        return 1.0 / self.rate_hz

    @property
    def record_s(self) -> float:
        return (self.n_phase - 1) / self.rate_hz


def octave_factors(n_phase: int) -> np.ndarray:
    """m = 1, 2, 4, … up to n_phase / :data:`STOP_RATIO`."""
    top = n_phase // STOP_RATIO
    if top < 1:
        return np.array([], dtype=np.int64)
    return 2 ** np.arange(top.bit_length(), dtype=np.int64)


def allan_curve(samples: np.ndarray, rate_hz: float, kind: str) -> AllanCurve:
    """The overlapping ADEV of ``samples`` (SI: rates, or increments for ``kind="increment"``).

    Rates go to :func:`allantools.oadev` as frequency data (``data_type="freq"``: it
    integrates them); increments are cumulated into the angle (velocity), their mean
    removed first for precision (a linear angle cancels in the ADEV), and passed as phase
    data (``data_type="phase"``). Either way the ADEV is in rate units.
    """
    at = require_allantools()
    samples = np.asarray(samples, dtype=np.float64)
    n_phase = samples.size + 1
    m = octave_factors(n_phase)
    taus = m / rate_hz
    if kind == "rate":
        tau, adev, _, _ = at.oadev(samples, rate=rate_hz, data_type="freq", taus=taus)
    else:
        phase = np.empty(n_phase)
        phase[0] = 0.0
        np.cumsum(samples - samples.mean(), out=phase[1:])
        tau, adev, _, _ = at.oadev(phase, rate=rate_hz, data_type="phase", taus=taus)
        del phase
    tau = np.asarray(tau, dtype=float)
    return AllanCurve(tau=tau, adev=np.asarray(adev, dtype=float),
                      m=np.round(tau * rate_hz).astype(np.int64), n_phase=n_phase,
                      rate_hz=float(rate_hz))


def design_matrix(tau: np.ndarray, names: Sequence[str] = COEFFICIENTS) -> np.ndarray:
    """Columns of σ²(τ) per unit c = (Q², N², B², K²): 3/τ², 1/τ, 2 ln 2/π, τ/3."""
    tau = np.asarray(tau, dtype=float)
    cols = {"Q": 3.0 / tau ** 2, "N": 1.0 / tau, "B": np.full_like(tau, FLICKER), "K": tau / 3.0}
    return np.column_stack([cols[n] for n in names])


def allan_variance(tau: np.ndarray, values: dict[str, float]) -> np.ndarray:
    """σ²(τ) of the coefficients ``values`` ({"N": …, "B": …}, SI; absent terms are 0)."""
    c = np.array([values.get(n, 0.0) ** 2 for n in COEFFICIENTS])
    return design_matrix(tau) @ c


@lru_cache(maxsize=4096)
def edf(alpha: int, m: int, n_phase: int) -> float:
    """Greenhall's equivalent degrees of freedom of an overlapping ADEV point
    (:func:`allantools.edf_greenhall`; its simple formula where Greenhall's has no case).
    Memoised: the fit asks again at every iteration."""
    at = require_allantools()
    try:
        return float(at.edf_greenhall(alpha=int(alpha), d=2, m=int(m), N=int(n_phase),
                                      overlapping=True, modified=False))
    except NotImplementedError:  # white phase noise at the longest τ (r ≤ d)
        from allantools.ci import edf_simple

        return float(edf_simple(int(n_phase), int(m), int(alpha)))


def point_interval(adev: np.ndarray, nu: np.ndarray, ci: float = ONE_SIGMA) -> tuple[np.ndarray, np.ndarray]:
    """The χ² interval of every ADEV point of ν degrees of freedom
    (:func:`allantools.confidence_interval`)."""
    at = require_allantools()
    with np.errstate(divide="ignore", invalid="ignore"):  # ν → 0: an upper end of +inf
        pairs = [at.confidence_interval(float(a), float(v), ci=ci)
                 for a, v in zip(adev, nu, strict=True)]
    lo, hi = np.array(pairs, dtype=float).reshape(-1, 2).T
    return lo, hi


# --------------------------------------------------------------------------- correlation

OSCILLATION_LIMIT = 64.0
"""Above ν·m = 64 cycles the factor sin⁴(πνm) is replaced by its average (below: exact)."""

_JOINT_AVERAGE = {0: 35.0 / 128.0, 1: 7.0 / 64.0}
"""Averages of sin⁴(u)·sin⁴(2^Δ·u): Δ = 0, 1; for Δ ≥ 2 it is (3/8)² = 9/64."""


def adev_correlation(m: np.ndarray, tau0: float, c: dict[str, float],
                     points_per_decade: int = 3000) -> np.ndarray:
    """The correlation of the overlapping Allan-variance estimates at averaging factors ``m``.

    Large-sample result for Gaussian noise: Cov(σ̂²_i, σ̂²_j) ∝ ∫ S_x(ν)² |G_i(ν)|² |G_j(ν)|² dν
    over ν ∈ (0, ½) cycles per sample, with S_x the phase (angle) spectrum of the noise
    model c = {"Q": Q², "N": N², "B": B², "K": K²} (SI) and |G_m|² = 16 sin⁴(πνm) the
    second difference at lag m. Discrete spectra: white phase Q², white rate N²/τ0,
    flicker B²/(2πν), random-walk rate K²τ0/(4 sin²πν); S_x = Q² + τ0²·S_y/(4 sin²πν).
    The integral runs on a log grid; where a factor oscillates faster than
    :data:`OSCILLATION_LIMIT` cycles it is replaced by its average. Checked against
    Monte Carlo (300 records each): one octave apart 0.53 (white), 0.69 (flicker),
    0.89 (random walk).
    """
    m = np.asarray(m, dtype=float)
    k = m.size
    low = 1e-3 / m.max()
    nu = np.logspace(math.log10(low), math.log10(0.5),
                     int(points_per_decade * math.log10(0.5 / low)) + 1)
    s2 = np.sin(np.pi * nu) ** 2
    sy = c.get("N", 0.0) / tau0 + c.get("B", 0.0) / (2 * np.pi * nu) + c.get("K", 0.0) * tau0 / (4 * s2)
    sx = c.get("Q", 0.0) + tau0 ** 2 * sy / (4 * s2)
    weight = (sx / sx[-1]) ** 2
    step = np.diff(nu)
    trapezoid = np.zeros_like(nu)
    trapezoid[:-1] += step / 2
    trapezoid[1:] += step / 2
    weight *= trapezoid
    sin4 = [np.sin(np.pi * nu * mi) ** 4 for mi in m]
    fast = [nu * mi > OSCILLATION_LIMIT for mi in m]
    integral = np.zeros((k, k))
    for i in range(k):
        for j in range(i, k):
            delta = round(math.log2(m[j] / m[i]))
            product = sin4[i] * sin4[j]
            if delta >= 3:
                product = np.where(fast[j], sin4[i] * 0.375, product)
                product = np.where(fast[i], 9.0 / 64.0, product)
            else:
                product = np.where(fast[j], _JOINT_AVERAGE.get(delta, 9.0 / 64.0), product)
            integral[i, j] = integral[j, i] = float(np.sum(weight * product))
    scale = np.sqrt(np.diag(integral))
    return integral / np.outer(scale, scale)


# --------------------------------------------------------------------------- fit

BOOTSTRAP_REPLICAS = 200
"""Replicas of the parametric bootstrap (the 15.9 % and 84.1 % quantiles of 200 replicas
put each end of the 68.3 % interval within about 0.1 of its half-width)."""

BOOTSTRAP_SEED = 952
"""The bootstrap's seed: the same log gives the same intervals."""

N_MODEL_ALLOWANCE = 1.0
"""N's model-error allowance, as a multiple of ρ = (2 ln 2/π)·B²·τ_min/N², the flicker
floor's share of σ² at the shortest fitted τ relative to the white term's. What the flicker
does above the fit's band is not in the model, yet it sets σ² at the first octaves: the fit
of the exact Allan variance of white plus flicker noise with the same N and B, the flicker
made three ways (spectral synthesis up to the Nyquist frequency, and sums of first-order
Gauss-Markov processes from correlation times 0.3 τ0 and 3 τ0), gave N off by +0.09 ρ,
+0.33 ρ and −0.87 ρ for ρ from 0.001 to 0.3 (docs/model.md, "Allan fit")."""


@dataclass(frozen=True)
class Coefficient:
    """One fitted coefficient (SI): value √ĉ, the covariance SD of ĉ, its bootstrap interval."""

    name: str
    value: float
    variance: float
    variance_sd: float
    """SD of ĉ from the fit's covariance: the significance test and the upper limit."""
    edf: float
    """The bootstrap's equivalent degrees of freedom of ĉ, 2·mean(ĉ*)²/var(ĉ*) (inf: exact)."""
    low: float
    high: float
    """The 68.3 % interval (model-error allowance included); for a coefficient that is
    not present (fitted as 0, or Q not significant), ``low`` is 0 and ``high`` the upper
    limit √(ĉ + 2 SD)."""
    fitted: bool = True
    """False: not in the final fit (Q not significant); ``high`` is then an upper limit."""
    scale: float = 1.0
    """The overbound factor applied to value, low and high."""
    allowance: float = 0.0
    """The relative model-error allowance in the interval (N only; 0 for the others)."""
    replicas: int = 0
    """The bootstrap replicas behind the interval (0: none, the coefficient is 0)."""
    sampling: tuple[float, float] | None = None
    """The bootstrap's 68.3 % interval alone (no allowance), unscaled; None without one."""

    @property
    def present(self) -> bool:
        return self.fitted and self.value > 0

    @property
    def significant(self) -> bool:
        """ĉ above :data:`Q_SIGNIFICANCE` SDs (a value below is stated, and flagged)."""
        return self.present and self.variance > Q_SIGNIFICANCE * self.variance_sd

    def interval(self, ci: float = ONE_SIGMA) -> tuple[float, float]:
        """The interval at confidence ``ci`` (0.6827: 1σ; 0.9973: 3σ), scaled.

        At 68.3 % it is the bootstrap's; at another confidence each end's distance from the
        value on a log scale is multiplied by z/1, z = Φ⁻¹((1 + ci)/2): a log-normal
        extrapolation of the 68.3 % ends (200 replicas cannot give a 99.73 % quantile).
        The value always lies inside; a coefficient that is not present gives (0, upper limit).
        """
        return log_scaled_interval(self.value, self.low, self.high, ci)

    def scaled(self, factor: float) -> Coefficient:
        return replace(self, value=self.value * factor, low=self.low * factor,
                       high=self.high * factor, scale=self.scale * factor)


def log_scaled_interval(value: float, low: float, high: float,
                        ci: float = ONE_SIGMA) -> tuple[float, float]:
    """The 68.3 % interval (low, high) of ``value`` carried to confidence ``ci`` on a log scale.

    low_ci = value·(low/value)^z, high_ci = value·(high/value)^z with z = Φ⁻¹((1 + ci)/2);
    low = 0 stays 0. For value ≤ 0 the interval is (0, high): an upper limit.
    """
    from scipy.special import ndtri

    if value <= 0:
        return 0.0, high
    z = float(ndtri(0.5 + ci / 2.0))
    lo = value * (low / value) ** z if low > 0 else 0.0
    hi = value * (high / value) ** z if math.isfinite(high) else math.inf
    return min(lo, value), max(hi, value)


def studentized_interval(c: float, sd: float, c_star: np.ndarray, sd_star: np.ndarray,
                         ci: float = ONE_SIGMA) -> tuple[float, float]:
    """The bootstrap-t interval of a coefficient θ = √c from replicas (ĉ*, SD*) of its fit.

    On the log of c: t* = (ln ĉ* − ln ĉ)/(SD*/ĉ*) per replica, with the fit's own SD
    formula for each; the interval of c is (ĉ·e^(−t_hi·s), ĉ·e^(−t_lo·s)), s = SD/ĉ, t_lo
    and t_hi the (1 ∓ ci)/2 quantiles of t* (a replica fitted as 0 has t* = −∞). The
    studentization takes care of a spread that grows as the coefficient shrinks (K beside
    B), which a plain ratio pivot does not. The value is always inside: an end beyond it
    is set to it. When at least (1 − ci)/2 of the replicas are 0, zero is within the
    interval: (0, the replicas' (1 + ci)/2 quantile of √ĉ*), the percentile upper end.
    """
    if c <= 0:
        return 0.0, 0.0
    value = math.sqrt(c)
    tail = (1.0 - ci) / 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(c_star > 0, (np.log(c_star) - math.log(c)) * c_star / sd_star, -np.inf)
    t = np.where(np.isnan(t), 0.0, t)  # SD* = 0 and ĉ* = ĉ: no spread
    t_lo, t_hi = (float(q) for q in np.quantile(t, [tail, 1.0 - tail], method="inverted_cdf"))
    if not math.isfinite(t_lo):
        upper = float(np.quantile(np.sqrt(np.clip(c_star, 0.0, None)), 1.0 - tail))
        return 0.0, max(upper, value)
    s = sd / c
    lo = value * math.exp(-0.5 * t_hi * s)
    hi = value * math.exp(-0.5 * t_lo * s)
    return min(lo, value), max(hi, value)


def with_allowance(value: float, low: float, high: float, allowance: float) -> tuple[float, float]:
    """(low, high) widened by a relative model-error ``allowance``, in quadrature on a log scale.

    Each end's log distance a = |ln(end/value)| becomes √(a² + ln²(1 + allowance)); an end
    at 0 stays at 0.
    """
    if allowance <= 0 or value <= 0:
        return low, high
    extra = math.log1p(allowance) ** 2
    lo = value * math.exp(-math.sqrt(math.log(value / low) ** 2 + extra)) if low > 0 else 0.0
    hi = value * math.exp(math.sqrt(math.log(high / value) ** 2 + extra))
    return lo, hi


def n_model_allowance(c: dict[str, float], tau_min: float) -> float:
    """N's relative model-error allowance: :data:`N_MODEL_ALLOWANCE` × ρ, with
    ρ = (2 ln 2/π)·B²·τ_min/N² (c holds the squares; 0 when N or B is 0)."""
    n2, b2 = c.get("N", 0.0), c.get("B", 0.0)
    if n2 <= 0 or b2 <= 0:
        return 0.0
    return N_MODEL_ALLOWANCE * FLICKER * b2 * tau_min / n2


def correlated_chi2(sigma2: np.ndarray, nu: np.ndarray, correlation: np.ndarray, replicas: int,
                    rng: np.random.Generator) -> np.ndarray:
    """Replicas (rows) of Allan-variance estimates at k τ: σ²·χ²_ν/ν marginals, joined by a
    Gaussian copula of correlation ``correlation``.

    z ~ N(0, R) (R's eigenvalues clipped at 0), u = Φ(z), σ̂²_i = σ²_i·F⁻¹_{χ²(ν_i)}(u_i)/ν_i:
    each estimate has the χ² distribution of its equivalent degrees of freedom and the
    pairs the correlation of the estimates (:func:`adev_correlation`).
    """
    from scipy.special import gammaincinv, ndtr

    w, v = np.linalg.eigh(correlation)
    root = v * np.sqrt(np.clip(w, 0.0, None))
    z = rng.standard_normal((replicas, sigma2.size)) @ root.T
    u = np.clip(ndtr(z), 1e-15, 1.0 - 1e-15)
    return sigma2 * (2.0 * gammaincinv(nu / 2.0, u)) / nu  # χ²_ν quantile = 2·P⁻¹(ν/2, u)


@dataclass(frozen=True)
class Replicas:
    """A parametric bootstrap of one fit: per replica (rows) and term (columns) ĉ* and SD*."""

    names: tuple[str, ...]
    c: np.ndarray
    sd: np.ndarray

    def column(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        i = self.names.index(name)
        return self.c[:, i], self.sd[:, i]


def bootstrap_replicas(tau: np.ndarray, m: np.ndarray, n_phase: int, names: Sequence[str],
                       c: dict[str, float], correlation: np.ndarray, replicas: int,
                       rng: np.random.Generator) -> Replicas:
    """Refits of ``replicas`` Allan curves re-simulated from the fitted coefficients ``c``.

    Each replica is a set of Allan-variance estimates at the fitted τ (:func:`correlated_chi2`
    with σ² on the fitted curve, ν Greenhall's edf of its dominant term and R the
    estimates' correlation, ``correlation``), fitted by the same weighted NNLS on the same
    terms (the choice of Q is not redone), with the SD of each ĉ* by the fit's own
    sandwich formula (with the same R).
    """
    A = design_matrix(tau, names)
    values = np.array([c[n] for n in names])
    sigma2 = A @ values
    alpha = _dominant_alpha(tau, c)
    nu = np.array([edf(int(a), int(mi), n_phase) for a, mi in zip(alpha, m, strict=True)])
    draws = correlated_chi2(sigma2, nu, correlation, replicas, rng)
    found, sds = [], []
    for y in draws:
        ci, model, alpha_i, _ = _iterate(A, tau, y, m, n_phase, names)
        found.append(ci)
        sds.append(_sds(A, model, alpha_i, m, n_phase, correlation, ci))
    return Replicas(names=tuple(names), c=np.array(found), sd=np.array(sds))


@dataclass(frozen=True)
class AllanFit:
    """The fit of one axis: its curve, the τ used, the coefficients and the diagnostics."""

    axis: str
    curve: AllanCurve
    used: np.ndarray
    """Mask over ``curve.tau`` of the points in the fit."""
    coefficients: dict[str, Coefficient]
    alpha: np.ndarray
    """Noise type (α) of every τ of the curve: the dominant fitted term there."""
    edf: np.ndarray
    """Greenhall's edf of every τ of the curve."""
    low: np.ndarray
    high: np.ndarray
    """1σ χ² interval of the measured ADEV at every τ."""
    correlation: np.ndarray
    iterations: int
    q_test: tuple[float, float]
    """(ĉ_Q, SD) of the full four-term fit: Q is kept when ĉ_Q > 2 SD."""
    overbound: float = 1.0
    overbound_tau: float | None = None
    """The τ where the measured ADEV most exceeds the plain fit (None: it never does)."""
    exceedance: float = 1.0
    """max measured/fitted ADEV over the fitted τ (≤ 1: the plain fit already overbounds)."""

    @property
    def tau_range(self) -> tuple[float, float]:
        t = self.curve.tau[self.used]
        return float(t[0]), float(t[-1])

    @property
    def n_used(self) -> int:
        return int(self.used.sum())

    def values(self) -> dict[str, float]:
        """The coefficients in the final fit (scaled by the overbound factor), SI."""
        return {n: c.value for n, c in self.coefficients.items() if c.fitted}

    def model(self, tau: np.ndarray) -> np.ndarray:
        """The fitted ADEV (with the overbound factor)."""
        return np.sqrt(allan_variance(tau, self.values()))


class FitInputError(ValueError):
    """Too few usable τ for the fit: the caller names the file and the option."""


def fit_curve(curve: AllanCurve, *, axis: str = "x", tau_min: float | None = None,
              tau_max: float | None = None, overbound: bool = False,
              replicas: int = BOOTSTRAP_REPLICAS, seed: int = BOOTSTRAP_SEED) -> AllanFit:
    """Fit Q, N, B, K to ``curve`` (see the module docstring for the method).

    ``replicas`` bootstrap replicas give the intervals (0: none, each interval is the value
    alone); ``seed`` seeds them.
    """
    used = np.ones(curve.tau.size, dtype=bool)
    if tau_min is not None:
        used &= curve.tau >= tau_min * (1 - 1e-9)
    if tau_max is not None:
        used &= curve.tau <= tau_max * (1 + 1e-9)
    if not np.any(curve.adev[used] > 0):
        raise FitInputError("the Allan deviation is 0 at every τ (a constant column): "
                            "nothing to fit")
    used &= curve.adev > 0
    if used.sum() < MIN_FIT_TAUS:
        raise FitInputError(f"{int(used.sum())} octave τ values in the fit range; the fit needs "
                            f"at least {MIN_FIT_TAUS}")
    tau, y, m = curve.tau[used], curve.adev[used] ** 2, curve.m[used]
    full = _weighted_nnls(tau, y, m, curve.n_phase, curve.tau0, COEFFICIENTS)
    cq, sdq = full.c["Q"], full.sd["Q"]
    keep_q = cq > Q_SIGNIFICANCE * sdq and cq > 0
    result = full if keep_q else _weighted_nnls(tau, y, m, curve.n_phase, curve.tau0, ("N", "B", "K"))
    boot = (bootstrap_replicas(tau, m, curve.n_phase, tuple(result.c), result.c,
                               result.correlation, replicas, np.random.default_rng(seed))
            if replicas > 0 else None)
    allowance_n = n_model_allowance(result.c, float(tau[0]))
    coefficients: dict[str, Coefficient] = {}
    for name in COEFFICIENTS:
        if name not in result.c:  # Q not significant: its upper limit ĉ + 2 SD from the four-term fit
            limit = math.sqrt(max(cq, 0.0) + Q_SIGNIFICANCE * sdq)
            coefficients[name] = Coefficient(name, 0.0, max(cq, 0.0), sdq, 0.0, 0.0, limit,
                                             fitted=False)
            continue
        c, sd = result.c[name], result.sd[name]
        value = math.sqrt(c)
        if c <= 0:  # fitted as 0 (the NNLS boundary): the upper limit ĉ + 2 SD
            coefficients[name] = Coefficient(name, 0.0, 0.0, sd, 0.0, 0.0,
                                             math.sqrt(Q_SIGNIFICANCE * sd))
            continue
        allowance = allowance_n if name == "N" else 0.0
        sampling: tuple[float, float] | None = None
        nu = math.inf
        if boot is not None:
            c_star, sd_star = boot.column(name)
            sampling = studentized_interval(c, sd, c_star, sd_star)
            spread = float(c_star.var())
            nu = 2.0 * float(c_star.mean()) ** 2 / spread if spread > 0 else math.inf
        lo, hi = with_allowance(value, *(sampling or (value, value)), allowance)
        coefficients[name] = Coefficient(name, value, c, sd, nu, lo, hi, allowance=allowance,
                                         replicas=replicas if boot is not None else 0,
                                         sampling=sampling)
    alpha = _dominant_alpha(curve.tau, result.c)
    nu_all = np.array([edf(int(a), int(mi), curve.n_phase) for a, mi in zip(alpha, curve.m, strict=True)])
    low, high = point_interval(curve.adev, nu_all)
    fit = AllanFit(axis=axis, curve=curve, used=used, coefficients=coefficients, alpha=alpha,
                   edf=nu_all, low=low, high=high, correlation=result.correlation,
                   iterations=result.iterations, q_test=(cq, sdq))
    ratio = curve.adev[used] / fit.model(tau)
    worst = int(np.argmax(ratio))
    exceed = float(ratio[worst])
    fit = replace(fit, exceedance=exceed, overbound_tau=float(tau[worst]) if exceed > 1 else None)
    if overbound and exceed > 1:
        fit = replace(fit, overbound=exceed,
                      coefficients={n: c.scaled(exceed) for n, c in coefficients.items()})
    return fit


@dataclass(frozen=True)
class _Solution:
    c: dict[str, float]
    sd: dict[str, float]
    correlation: np.ndarray
    iterations: int


_ALPHA_INDEX = np.zeros(5, dtype=np.int64)
_ALPHA_INDEX[[2, 0, -1, -2]] = [0, 1, 2, 3]
"""α (2, 0, −1, −2; negative ones index from the end) → its row in the edf table."""


def _dominant_alpha(tau: np.ndarray, c: dict[str, float]) -> np.ndarray:
    names = [n for n in COEFFICIENTS if c.get(n, 0.0) > 0] or ["N"]
    parts = design_matrix(tau, names) * np.array([c.get(n, 0.0) for n in names])
    return np.array([ALPHA[names[k]] for k in np.argmax(parts, axis=1)])


def _weighted_nnls(tau: np.ndarray, y: np.ndarray, m: np.ndarray, n_phase: int, tau0: float,
                   names: Sequence[str]) -> _Solution:
    """Weighted NNLS of σ̂² on ``names``, iterated to its fixed point; sandwich covariance."""
    A = design_matrix(tau, names)
    c, sigma2, alpha, iterations = _iterate(A, tau, y, m, n_phase, names)
    values = {k: float(v) for k, v in zip(names, c, strict=True)}
    R = adev_correlation(m, tau0, values)
    sd = _sds(A, sigma2, alpha, m, n_phase, R, c)
    return _Solution(c=values, sd={n: float(sd[i]) for i, n in enumerate(names)}, correlation=R,
                     iterations=iterations)


def _sds(A: np.ndarray, sigma2: np.ndarray, alpha: np.ndarray, m: np.ndarray, n_phase: int,
         R: np.ndarray, c: np.ndarray) -> np.ndarray:
    """SD of each ĉ: the sandwich over the active terms (over all for a term fitted as 0)."""
    nu = np.array([edf(int(a), int(mi), n_phase) for a, mi in zip(alpha, m, strict=True)])
    X = A / (sigma2 * np.sqrt(2.0 / nu))[:, None]
    cov = _sandwich(X, R, c > 0)
    full = _sandwich(X, R, np.ones(c.size, dtype=bool)) if np.any(c <= 0) else cov
    return np.sqrt(np.clip(np.where(c > 0, np.diag(cov), np.diag(full)), 0.0, None))


def _iterate(A: np.ndarray, tau: np.ndarray, y: np.ndarray, m: np.ndarray, n_phase: int,
             names: Sequence[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The weighted NNLS fixed point: (ĉ, σ² on the fitted curve, α per τ, iterations)."""
    from scipy.optimize import nnls

    slope = np.gradient(np.log(y), np.log(tau))  # of σ²: -2 (Q), -1 (N), 0 (B), +1 (K)
    alpha = np.select([slope < -1.5, slope < -0.5, slope < 0.5], [2, 0, -1], -2)
    table = {a: np.array([edf(a, int(mi), n_phase) for mi in m]) for a in (2, 0, -1, -2)}
    codes = np.array([ALPHA[n] for n in names])
    sigma2 = y.copy()  # the first pass weighs by the measured points
    c = np.zeros(len(names))
    iterations = 0
    for iterations in range(1, MAX_ITERATIONS + 1):  # noqa: B007 - the count is reported
        nu = np.choose(_ALPHA_INDEX[alpha], [table[a] for a in (2, 0, -1, -2)])
        sd = sigma2 * np.sqrt(2.0 / nu)
        X = A / sd[:, None]
        norm = np.sqrt(np.einsum("ij,ij->j", X, X))
        solution, _ = nnls(X / norm, y / sd, maxiter=50 * len(names))
        c = solution / norm
        parts = A * c
        model = parts.sum(axis=1)
        new_alpha = codes[np.argmax(parts, axis=1)] if np.any(c > 0) else np.zeros_like(alpha)
        converged = (bool(np.all(np.abs(model - sigma2) <= 1e-10 * np.abs(sigma2)))
                     and np.array_equal(new_alpha, alpha))
        sigma2, alpha = np.maximum(model, 1e-300), new_alpha
        if converged:
            break
    return c, sigma2, alpha, iterations


def _sandwich(X: np.ndarray, R: np.ndarray, active: np.ndarray) -> np.ndarray:
    """Cov(ĉ) = M⁻¹ (Xᵀ R X) M⁻¹ over the active columns (M = XᵀX), zero elsewhere."""
    k = X.shape[1]
    cov = np.zeros((k, k))
    if not active.any():
        return cov
    Xa = X[:, active]
    Minv = np.linalg.pinv(Xa.T @ Xa)
    cov[np.ix_(active, active)] = Minv @ (Xa.T @ R @ Xa) @ Minv
    return cov


# --------------------------------------------------------------------------- the use case

@dataclass(frozen=True)
class AllanAnalysis:
    """Every axis of one log, fitted; the values a datasheet states are the worst axis'."""

    log: Log
    sensor: Sensor
    kind: str
    unit: str
    rate_hz: float
    fits: dict[str, AllanFit]
    overbound: bool
    tau_min: float | None = None
    tau_max: float | None = None
    unit_source: str = "--unit"
    """Who states :attr:`unit`: ``"the header"`` or ``"--unit"`` (:func:`log_unit`)."""

    @property
    def record_s(self) -> float:
        return self.log.n_samples / self.rate_hz

    def worst(self, name: str) -> tuple[str, Coefficient] | None:
        """The axis with the largest fitted ``name`` and its coefficient (None: none fitted)."""
        present = [(axis, f.coefficients[name]) for axis, f in self.fits.items()
                   if f.coefficients[name].present]
        return max(present, key=lambda item: item[1].value) if present else None

    def in_unit(self, name: str, value_si: float) -> float:
        q = self.sensor.quantities[name]
        return value_si / si_factor(q.unit, q.dimension)


def analyse_log(path: str | os.PathLike[str], rate_hz: float, *, kind: str = "rate",
                axis: str = "all", sensor: str = "gyro", unit: str | None = None,
                overbound: bool = False, tau_min: float | None = None,
                tau_max: float | None = None,
                progress: Callable[[str], None] | None = None) -> AllanAnalysis:
    """Read ``path``, compute and fit the ADEV of the axes asked for (see the module doc).

    Raises :class:`InputError` (one line naming the file or the option) for bad input.
    """
    require_allantools()
    if not (math.isfinite(rate_hz) and rate_hz > 0):
        raise InputError(f"expected a positive sample rate in Hz, got {rate_hz:g}", field="--rate")
    if kind not in ("rate", "increment"):
        raise InputError(f"expected rate or increment, got {kind!r}", field="--kind")
    if sensor not in SENSORS:
        raise InputError(f"expected gyro or accel, got {sensor!r}", field="--sensor")
    family = SENSORS[sensor]
    if unit is not None:
        unit_factor(unit, family, kind, field="--unit")  # refused before the log is read
    for value, option in ((tau_min, "--tau-min"), (tau_max, "--tau-max")):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise InputError(f"expected a positive time, got {value:g} s", field=option)
    if tau_min is not None and tau_max is not None and tau_max <= tau_min:
        raise InputError("expected --tau-max above --tau-min", field="--tau-max")
    log = read_log(path)
    unit, unit_source = log_unit(log, unit, family, kind)
    factor = unit_factor(unit, family, kind, field="--unit")
    if axis == "all":
        axes = log.axes
    elif axis in log.axes:
        axes = (axis,)
    else:
        raise InputError(f"the log has {len(log.axes)} column (axis x); --axis {axis} needs "
                         f"3 columns (x, y, z)", file=log.file, field="--axis")
    fits: dict[str, AllanFit] = {}
    for name in sorted(axes, key=AXES.index):
        if progress is not None:
            progress(name)
        samples = log.column(name) * factor  # a new array: the log (or its memory map) is kept
        curve = allan_curve(samples, rate_hz, kind)
        del samples
        try:
            fits[name] = fit_curve(curve, axis=name, tau_min=tau_min, tau_max=tau_max,
                                   overbound=overbound)
        except FitInputError as err:
            hint = " (--tau-min, --tau-max)" if tau_min is not None or tau_max is not None else ""
            raise InputError(f"{err}{hint}", file=log.file, field=log.field(name)) from None
    return AllanAnalysis(log=log, sensor=family, kind=kind, unit=unit, rate_hz=float(rate_hz),
                         fits=fits, overbound=overbound, tau_min=tau_min, tau_max=tau_max,
                         unit_source=unit_source)


def unit_factor(unit: str, family: Sensor, kind: str, *, field: str,
                file: str | None = None) -> float:
    """SI per ``unit`` of the samples (a rate, or an increment for ``kind="increment"``);
    a unit of another dimension is an :class:`InputError` naming ``field``."""
    try:
        return si_factor(unit, family.unit_dimension(kind))
    except ValueError as exc:
        example = family.rate_unit if kind == "rate" else family.increment_unit
        raise InputError(f"{' '.join(str(exc).split())}; expected the unit of the "
                         f"{'rate' if kind == 'rate' else 'increment'} samples, e.g. {example}",
                         file=file, field=field) from None


def log_unit(log: Log, unit: str | None, family: Sensor, kind: str) -> tuple[str, str]:
    """The unit of the log's samples and who states it (``"the header"`` or ``"--unit"``).

    The unit is never assumed: a rate in rad/s read as deg/s is 57.3 times too small. It is
    the one every column's header cell states in brackets (``gyro_x [rad/s]``:
    :func:`header_unit`), or ``unit`` (``--unit``); when both are there they must agree.
    Each of these is an :class:`InputError` naming the log: neither is given; some columns
    state a unit and others none; two columns state different ones; ``--unit`` disagrees
    with the header.
    """
    stated = [(i, u) for i, u in enumerate(log.units) if u is not None]
    example = family.rate_unit if kind == "rate" else family.increment_unit
    if not stated:
        if unit is None:
            other = "rad/s" if kind == "rate" else "rad"
            if family.group == "accel":
                other = "g" if kind == "rate" else "ft/s"
            raise InputError(
                f"--unit is required (the log does not state the unit of its samples: give "
                f"e.g. --unit {example} or --unit {other}, or state it in the header, e.g. "
                f"'{'gyro' if family.group == 'gyro' else 'accel'}_x [{example}]')", file=log.file)
        return unit, "--unit"
    first, first_unit = stated[0]
    column = log.field(log.axes[first])
    missing = [i for i in range(len(log.names)) if log.units[i] is None]
    if missing:
        raise InputError(f"states no unit while {column} states {first_unit!r}; expected a unit "
                         f"in every column's header cell (or in none, with --unit)",
                         file=log.file, field=log.field(log.axes[missing[0]]))
    factor = unit_factor(first_unit, family, kind, field=column, file=log.file)
    for i, other_unit in stated[1:]:
        other_factor = unit_factor(other_unit, family, kind, field=log.field(log.axes[i]),
                                   file=log.file)
        if not math.isclose(other_factor, factor, rel_tol=1e-12):
            raise InputError(f"states {other_unit!r} while {column} states {first_unit!r}; "
                             f"expected one unit for every column", file=log.file,
                             field=log.field(log.axes[i]))
    if unit is not None and not math.isclose(unit_factor(unit, family, kind, field="--unit"),
                                             factor, rel_tol=1e-12):
        raise InputError(f"{unit!r} disagrees with the unit the header states ({first_unit!r}, "
                         f"{column}); give --unit {first_unit} or leave it out",
                         file=log.file, field="--unit")
    return first_unit, "the header"


# --------------------------------------------------------------------------- the mask

class Remark(str):
    """A sentence about the mask: its English text (a ``str``, as the datasheet writes it) with
    its message key and fields (:mod:`gyroreq.report.i18n`), so that :func:`mask_notes`
    writes it in any language. A field ``name`` is itself a message key (a coefficient's name)."""

    key: str
    fields: dict[str, str]

    def __new__(cls, key: str, **fields: str) -> Remark:
        from gyroreq.report.i18n import Translator

        self = super().__new__(cls, _remark_text(Translator(), key, fields))
        self.key, self.fields = key, fields
        return self

    def text(self, tr: Any) -> str:
        """The sentence in ``tr``'s language."""
        return _remark_text(tr, self.key, self.fields)


def _remark_text(tr: Any, key: str, fields: dict[str, str]) -> str:
    return tr(key, **{k: tr(v) if k == "name" else v for k, v in fields.items()})


@dataclass(frozen=True)
class AllanMask:
    """The ADEV of a process at a spec's allocated tolerances (1σ, SI): N, B, K."""

    spec_file: str | None
    spec_name: str
    level: float
    """The requirement's level k: tolerances at kσ are divided by k."""
    values: dict[str, float]
    """Coefficient → 1σ tolerance (SI) for the terms the allocation bounds."""
    remarks: list[Remark] = field(default_factory=list)

    def adev(self, tau: np.ndarray) -> np.ndarray:
        return np.sqrt(allan_variance(tau, self.values))


def allan_mask(spec: Spec, sensor: str = "gyro") -> AllanMask:
    """The mask implied by ``spec``'s balanced tolerances (:func:`compute_allocation`).

    N = the random-walk tolerance, B = the in-run-bias tolerance (a datasheet's ``ieee_b``
    is the term itself), K = the rate-random-walk tolerance (gyro only, and only when the
    allocation covers it); each at 1σ (the tolerance at the requirement's level k, / k).
    """
    from gyroreq.solve.inverse import compute_allocation

    if spec.requirement is None:
        raise InputError("the spec states no requirement, so it allocates no tolerances; "
                         "--mask needs a spec with a requirement", file=spec.file,
                         field="requirement")
    allocation = compute_allocation(spec)
    level = float(spec.requirement.sigma)
    family = SENSORS[sensor]
    tolerances = {t.id: t.tolerance_si for t in allocation.terms}
    values: dict[str, float] = {}
    remarks: list[Remark] = []
    for name in ("N", "B", "K"):
        term = family.quantities[name].term
        if term is None:
            remarks.append(Remark("allan_mask_no_term", name=f"allan_name_{family.group}_{name}"))
            continue
        tol = tolerances.get(term)
        if tol is None:
            remarks.append(Remark("allan_mask_not_allocated", term=term))
        elif not math.isfinite(tol):
            remarks.append(Remark("allan_mask_unbounded", term=term))
        else:
            values[name] = tol / level
    return AllanMask(spec_file=spec.file, spec_name=spec.name, level=level, values=values,
                     remarks=remarks)


# --------------------------------------------------------------------------- datasheet

@dataclass(frozen=True)
class DatasheetMeta:
    """What the datasheet states about the device (the log cannot say)."""

    vendor: str = "unspecified"
    model: str | None = None
    technology: str = "other"
    grade: str | None = None
    date: str | None = None


def _g(value: float, digits: int = 4) -> float:
    """``value`` rounded to ``digits`` significant figures (as a float for YAML)."""
    return float(f"{value:.{digits}g}")


def _fmt(value: float, digits: int = 4) -> str:
    return f"{value:.{digits}g}"


def _seconds(value: float) -> str:
    return f"{value:.4g} s"


def _duration(seconds: float) -> str:
    return f"{seconds / 3600:.4g} h" if seconds >= 3600 else f"{seconds:.4g} s"


def _stated_by(analysis: AllanAnalysis) -> str:
    from gyroreq.report.i18n import Translator

    return Translator()("allan_unit_header" if analysis.unit_source == "the header"
                        else "allan_unit_option")


def method_text(analysis: AllanAnalysis) -> str:
    """The fit's method in English (the datasheet's notes; the page writes it in its
    language from the same message, ``allan_method`` of :mod:`gyroreq.report.i18n`)."""
    from gyroreq.report.i18n import Translator

    tr = Translator()
    return tr("allan_method", kind=tr(f"allan_method_kind_{analysis.kind}"),
              replicas=BOOTSTRAP_REPLICAS)


def _provenance(analysis: AllanAnalysis, fit: AllanFit) -> str:
    lo, hi = fit.tau_range
    return (f"tau {_seconds(lo)} to {_seconds(hi)} ({fit.n_used} octave points), record "
            f"{_duration(analysis.record_s)} ({analysis.log.n_samples} samples at "
            f"{analysis.rate_hz:g} Hz)")


def _g_up(value: float, digits: int = 4) -> float:
    """``value`` rounded *up* to ``digits`` significant figures (a limit is never understated)."""
    rounded = _g(value, digits)
    if rounded >= value or value <= 0:
        return rounded
    return _g(rounded + 10.0 ** (math.floor(math.log10(value)) - digits + 1), digits)


def _limit_entry(analysis: AllanAnalysis, name: str) -> dict[str, Any] | None:
    """The datasheet entry of a coefficient every axis fits as 0: its upper limit as a bound.

    The largest upper limit √(ĉ + 2 SD) over the axes (ĉ = 0 at the fit's boundary, SD
    from the fit's covariance), ``statistic: limit``: budgets read it as a uniform bound
    (1σ = limit/√3), not as 0. None when no axis gives a positive, finite limit.
    """
    q = analysis.sensor.quantities[name]
    axis, fit = max(analysis.fits.items(), key=lambda item: item[1].coefficients[name].high)
    coef = fit.coefficients[name]
    if not (coef.high > 0 and math.isfinite(coef.high)):
        return None
    limit = _g_up(analysis.in_unit(name, coef.high))
    several = len(analysis.fits) > 1
    which = f"axis {axis}" + (f", the largest of {', '.join(analysis.fits)}" if several else "")
    derate = f"; overbound: the fit x {fit.overbound:.4g}" if fit.overbound > 1 else ""
    entry: dict[str, Any] = {"value": limit, "unit": q.unit, "statistic": "limit"}
    if q.kind:
        entry["kind"] = q.kind
    entry["as_published"] = (f"{name} < {_fmt(limit)} {q.unit} (not detected: fitted as 0; upper "
                             f"limit sqrt(c + 2 SD) of c = {name}^2), from the Allan deviation of "
                             f"{Path(analysis.log.file).name} ({which})")
    entry["assumption"] = (f"statistic: limit, an upper limit (IEEE 952 Annex C, weighted NNLS: "
                           f"{name} at the boundary c = 0; the limit is c + 2 SD with the SD of c "
                           f"from the fit's covariance); a budget reads it as a bound, uniform "
                           f"within +-limit (1 sigma = limit/sqrt(3)), not as 0; "
                           f"{_provenance(analysis, fit)}{derate}")
    return entry


def datasheet_document(analysis: AllanAnalysis, meta: DatasheetMeta | None = None,
                       judgement: MaskJudgement | None = None) -> dict[str, Any]:
    """The fit as a datasheet mapping (validated by :func:`validate_datasheet`); with
    ``judgement``, its ``mask`` field (:func:`mask_record`)."""
    meta = meta or DatasheetMeta()
    family = analysis.sensor
    log = analysis.log
    values: dict[str, Any] = {}
    other: list[dict[str, Any]] = []
    notes: list[str] = []
    axes = list(analysis.fits)
    several = len(axes) > 1
    for name in ("N", "B", "K", "Q"):
        q = family.quantities[name]
        worst = analysis.worst(name)
        if worst is None:
            limits = ", ".join(f"{a}: < {_fmt(analysis.in_unit(name, f.coefficients[name].high), 3)}"
                               for a, f in analysis.fits.items())
            bound = None if name == "Q" else _limit_entry(analysis, name)
            if bound is None:
                why = "not significant" if name == "Q" else "fitted as 0"
                notes.append(f"{q.name}: not detected ({why}; upper limit (c + 2 SD) {limits} "
                             f"{q.unit}); left out")
            elif q.term is None:
                other.append({"name": q.name, "as_published": bound["as_published"],
                              "value": bound["value"], "unit": q.unit,
                              "note": f"{bound['assumption']}; no such term in the model"})
            else:
                values[q.term.split(".", 1)[1]] = bound
                notes.append(f"{q.name}: not detected (fitted as 0); its upper limit ({limits} "
                             f"{q.unit}) is stated as a bound, statistic: limit")
            continue
        axis, coef = worst
        fit = analysis.fits[axis]
        value = analysis.in_unit(name, coef.value)
        lo, hi = (analysis.in_unit(name, v) for v in (coef.low, coef.high))
        which = f"axis {axis}" + (f", the largest of {', '.join(axes)}" if several else "")
        derate = (f"; overbound: the fit x {fit.overbound:.4g} so that the curve is at or above "
                  f"the measured ADEV at every tau" if fit.overbound > 1 else "")
        published = (f"{name} = {_fmt(value)} {q.unit} (68.3 % interval {_fmt(lo)} to "
                     f"{_fmt(hi)}), fitted to the Allan deviation of {Path(log.file).name} "
                     f"({which})")
        weak = "" if coef.significant else (f"; not significant ({name}^2 below 2 SD of its fit: "
                                             f"the interval is the information)")
        allowance = (f", widened by a model-error allowance of {coef.allowance:.2%} (the flicker "
                     f"floor's share of sigma^2 at the shortest tau relative to the white term's)"
                     if coef.allowance > 0 else "")
        assumption = (f"statistic: fitted (IEEE 952 Annex C, weighted NNLS); 68.3 % interval from a "
                      f"parametric bootstrap ({coef.replicas} Allan curves re-simulated from the fit "
                      f"and refitted, bootstrap-t){allowance}; {_provenance(analysis, fit)}{derate}"
                      f"{weak}")
        entry: dict[str, Any] = {"value": _g(value), "unit": q.unit, "statistic": "fitted"}
        if q.kind:
            entry["kind"] = q.kind
        entry["as_published"] = published
        entry["assumption"] = assumption
        entry["fit"] = {"interval": [_g(min(lo, value)), _g(max(hi, value))],
                        "confidence": _g(ONE_SIGMA),
                        "tau_range": [f"{t:.6g} s" for t in fit.tau_range],
                        "record": f"{analysis.record_s:.6g} s",
                        "samples": log.n_samples, "log": Path(log.file).name,
                        "method": "IEEE Std 952-1997 Annex C, weighted NNLS (gyroreq allan)"}
        if q.term is None:
            other.append({"name": q.name, "as_published": published, "value": _g(value),
                          "unit": q.unit, "note": f"{assumption}; no such term in the model"})
        else:
            values[q.term.split(".", 1)[1]] = entry
    if several:
        for axis, fit in analysis.fits.items():
            for name in ("N", "B", "K", "Q"):
                coef = fit.coefficients[name]
                if not coef.present:
                    continue
                q = family.quantities[name]
                value = analysis.in_unit(name, coef.value)
                lo, hi = (analysis.in_unit(name, v) for v in (coef.low, coef.high))
                other.append({"name": f"{q.name}, axis {axis}",
                              "as_published": f"{name} = {_fmt(value)} {q.unit} (68.3 % interval "
                                              f"{_fmt(lo)} to {_fmt(hi)})",
                              "value": _g(value), "unit": q.unit,
                              "note": f"fitted; {_provenance(analysis, fit)}"})
    if not values:
        raise InputError("the fit found none of N, B, K in any axis: no datasheet term to write",
                         file=log.file, field="fit")
    bias = analysis.worst("B")
    grade = meta.grade
    if grade is None:
        b = analysis.in_unit("B", bias[1].value) if bias else None
        grade = infer_grade(family.group, b)
        limits = ", ".join(f"{g} <= {v:g}" for g, v in GRADE_LIMITS[family.group])
        basis = (f"inferred from the fitted B ({limits} {family.plot_unit}, else consumer)"
                 if bias else "no B was fitted, so 'industrial' by default")
        notes.append(f"grade: {basis}, not stated by a vendor; give --grade to state it")
    exceed = [f"{a}: x {f.exceedance:.3g} at tau {_seconds(f.overbound_tau)}"
              for a, f in analysis.fits.items() if f.overbound_tau is not None]
    if analysis.overbound:
        notes.append("overbound: " + ("; ".join(f"{a}: the fit x {f.overbound:.4g}"
                                              for a, f in analysis.fits.items() if f.overbound > 1)
                                     or "the plain fit is already at or above the measured ADEV "
                                        "at every tau (factor 1)"))
    elif exceed:
        notes.append("the measured ADEV exceeds the fitted curve at some tau (" + "; ".join(exceed)
                     + "); --overbound derates the fit to cover it")
    today = meta.date or datetime.datetime.now(datetime.UTC).date().isoformat()
    header = (f"Measured by gyroreq {__version__} allan from {Path(log.file).name} "
              f"(sha256 {log.sha256[:16]}): {analysis.kind} samples in {analysis.unit} (the unit "
              f"{_stated_by(analysis)}), "
              f"{analysis.rate_hz:g} Hz, {log.n_samples} samples ({_duration(analysis.record_s)}), "
              f"axes {', '.join(axes)}" + (f" (columns {', '.join(log.names)})" if log.header else "")
              + ". " + method_text(analysis))
    document: dict[str, Any] = {
        "gyroreq_datasheet": 1,
        "vendor": meta.vendor,
        "model": meta.model or Path(log.file).stem,
        "kind": family.datasheet_kind,
        "technology": meta.technology,
        "grade": grade,
        "source": {"title": f"Allan-deviation fit of the log {Path(log.file).name} (gyroreq allan)",
                   "url": log.file, "revision": f"sha256:{log.sha256[:16]}", "date": today},
        "notes": " ".join([header, *[n.rstrip(".") + "." for n in notes]]),
        "sensors": {family.group: values},
    }
    if other:
        document["other"] = other
    if judgement is not None:
        document["mask"] = mask_record(judgement, analysis)
    return document


def datasheet_text(document: dict[str, Any], *, file: str | None = None) -> str:
    """The datasheet as YAML, after checking that :func:`load_datasheet` accepts it."""
    import yaml

    text = ("# A datasheet measured from a sensor log by `gyroreq allan` (fitted values, "
            "not a vendor's).\n" + yaml.safe_dump(document, sort_keys=False, allow_unicode=True,
                                                   width=100))
    validate_datasheet(text, file=file)
    return text


def validate_datasheet(text: str, *, file: str | None = None) -> None:
    """Load ``text`` with the repository's datasheet loader (raises on any defect)."""
    import yaml

    from gyroreq.inputs.datasheet import load_datasheet

    load_datasheet(yaml.safe_load(text), file=file or "<allan datasheet>")


# --------------------------------------------------------------------------- plots, page

TERM_STYLE = {"Q": ("#9467bd", "Q: √3·Q/τ"), "N": ("#1f77b4", "N: N/√τ"),
              "B": ("#2ca02c", "B: 0.6643·B"), "K": ("#ff7f0e", "K: K·√(τ/3)")}


def allan_figure(analysis: AllanAnalysis, mask: AllanMask | None = None) -> Any:
    """One log-log panel per axis: measured ADEV with 1σ error bars, the fitted
    asymptotes and total, the overbound total and the spec's mask."""
    from gyroreq.report.plots import STYLE, pyplot

    plt = pyplot()
    unit = analysis.sensor.plot_unit
    scale = 1.0 / si_factor(unit, analysis.sensor.rate_dimension)
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(len(analysis.fits), 1, squeeze=False,
                                 figsize=(6.4, 3.6 * len(analysis.fits)))
        for ax, (axis, fit) in zip(axes[:, 0], analysis.fits.items(), strict=True):
            curve = fit.curve
            tau = curve.tau
            dense = np.logspace(math.log10(tau[0]), math.log10(tau[-1]), 200)
            yerr = np.vstack([curve.adev - fit.low, fit.high - curve.adev]) * scale
            ax.errorbar(tau[fit.used], curve.adev[fit.used] * scale, yerr=yerr[:, fit.used], fmt="o",
                        ms=3, color="black", ecolor="#555555", lw=0.8, capsize=2,
                        label="measured ADEV (1σ)")
            if (~fit.used).any():
                ax.errorbar(tau[~fit.used], curve.adev[~fit.used] * scale,
                            yerr=yerr[:, ~fit.used], fmt="o", ms=3, mfc="white", color="#777777",
                            lw=0.8, capsize=2, label="not fitted")
            plain = {n: c.value / c.scale for n, c in fit.coefficients.items() if c.present}
            for name, value in plain.items():
                color, label = TERM_STYLE[name]
                ax.plot(dense, np.sqrt(allan_variance(dense, {name: value})) * scale, ls="--",
                        lw=1, color=color, label=label)
            ax.plot(dense, np.sqrt(allan_variance(dense, plain)) * scale, color="black", lw=1.6,
                    label="fit")
            if fit.overbound > 1:
                ax.plot(dense, fit.model(dense) * scale, color="#8c564b", lw=1.2, ls=":",
                        label=f"overbound (× {fit.overbound:.3g})")
            if mask is not None and mask.values:
                ax.plot(dense, mask.adev(dense) * scale, color="#d62728", lw=1.4,
                        label="spec mask")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("τ (s)")
            ax.set_ylabel(f"σ(τ) ({unit})")
            ax.set_title(f"axis {axis}", fontsize=9)
            ax.legend(fontsize=7, loc="best")
        fig.tight_layout()
    return fig


def figure_svg(analysis: AllanAnalysis, mask: AllanMask | None = None) -> str:
    from gyroreq.report.plots import figure_svg as svg

    return svg(allan_figure(analysis, mask))


def png_bytes(analysis: AllanAnalysis, mask: AllanMask | None, dpi: float = 130.0) -> bytes:
    """The figure as PNG bytes (the caller writes them: :mod:`gyroreq.report.output`)."""
    import io

    from gyroreq.report.plots import STYLE, pyplot

    plt = pyplot()
    fig = allan_figure(analysis, mask)
    buf = io.BytesIO()
    try:
        with plt.rc_context(STYLE):
            fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    finally:
        plt.close(fig)
    return buf.getvalue()


@dataclass(frozen=True)
class MaskTerm:
    """One coefficient of the mask judged: the largest fitted value over the axes (the one
    the datasheet states) against the spec's 1σ tolerance, SI."""

    name: str
    """N, B or K."""
    term: str
    """The model's term (``gyro.random_walk`` …)."""
    tolerance: float
    fitted: float | None
    """The largest fitted value over the axes; None: not detected in any axis."""
    axis: str | None
    upper: float | None = None
    """Not detected: the largest upper limit (ĉ + 2 SD) over the axes."""

    @property
    def verdict(self) -> str:
        """``met`` (fitted ≤ tolerance, or not detected with its upper limit ≤ tolerance),
        ``not_met`` (fitted > tolerance) or ``not_assessed`` (not detected, and its upper
        limit above the tolerance: the log cannot tell)."""
        if self.fitted is not None:
            return "met" if self.fitted <= self.tolerance else "not_met"
        return "met" if self.upper is not None and self.upper <= self.tolerance else "not_assessed"


@dataclass(frozen=True)
class MaskJudgement:
    """The log against a spec's mask (:func:`judge_mask`)."""

    mask: AllanMask
    terms: tuple[MaskTerm, ...]
    above: tuple[tuple[str, float, float], ...] = ()
    """(axis, τ, measured/mask) where a measured ADEV point is above the mask (the largest
    excess of the axis): shown, not judged."""

    @property
    def verdict(self) -> str:
        """``not_met`` when a term is not met; ``met`` when every term is; else (a term the
        log cannot decide, or a spec that bounds none of N, B, K) ``not_assessed``."""
        verdicts = [t.verdict for t in self.terms]
        if "not_met" in verdicts:
            return "not_met"
        return "met" if verdicts and all(v == "met" for v in verdicts) else "not_assessed"


def judge_mask(analysis: AllanAnalysis, mask: AllanMask) -> MaskJudgement:
    """Judge the fit against ``mask``: each bounded coefficient's largest fitted value over the
    axes (the datasheet's: 1σ, with --overbound the overbounded one) against its 1σ tolerance.

    The measured ADEV points are not judged (each scatters with its own few degrees of
    freedom at long τ); where one lies above the mask it is reported (:attr:`MaskJudgement.above`).
    """
    terms = []
    for name, tolerance in mask.values.items():
        worst = analysis.worst(name)
        q = analysis.sensor.quantities[name]
        if worst is not None:
            axis, coef = worst
            terms.append(MaskTerm(name, str(q.term), tolerance, coef.value, axis))
        else:
            upper = max(f.coefficients[name].high for f in analysis.fits.values())
            terms.append(MaskTerm(name, str(q.term), tolerance, None, None, upper))
    above = []
    if mask.values:
        for axis, fit in analysis.fits.items():
            tau = fit.curve.tau[fit.used]
            ratio = fit.curve.adev[fit.used] / mask.adev(tau)
            k = int(np.argmax(ratio))
            if ratio[k] > 1:
                above.append((axis, float(tau[k]), float(ratio[k])))
    return MaskJudgement(mask=mask, terms=tuple(terms), above=tuple(above))


def _pair(tr: Any, a: float, b: float) -> tuple[str, str]:
    """``a`` and ``b`` with the fewest significant digits (3 to 6) that tell them apart."""
    for digits in range(3, 7):
        x, y = tr.num(a, digits), tr.num(b, digits)
        if x != y:
            break
    return x, y


def mask_statement(judgement: MaskJudgement, analysis: AllanAnalysis, tr: Any = None) -> str:
    """The verdict in one line: ``mask SPEC: not met — B 0.31 °/h > 0.25 °/h (the fitted
    values against the spec's 1σ tolerances)``; when not met, only the terms that are not
    (and those not decided); when met, every term."""
    from gyroreq.report.i18n import Translator

    tr = tr or Translator()
    several = len(analysis.fits) > 1
    verdict = judgement.verdict
    items = []
    for t in judgement.terms:
        if verdict != "met" and t.verdict == "met":
            continue
        unit = tr.unit(analysis.sensor.quantities[t.name].unit)
        name = tr("allan_mask_axis", name=t.name, axis=t.axis) if several and t.axis else t.name
        value = t.fitted if t.fitted is not None else t.upper
        shown, limit = _pair(tr, analysis.in_unit(t.name, value or 0.0),
                             analysis.in_unit(t.name, t.tolerance))
        key = "allan_mask_le" if (value or 0.0) <= t.tolerance else "allan_mask_gt"
        if t.fitted is None:
            key = key.replace("allan_mask_", "allan_mask_undetected_")
        items.append(tr(key, name=name, value=f"{shown} {unit}", tolerance=f"{limit} {unit}"))
    spec = judgement.mask.spec_file or judgement.mask.spec_name
    if not judgement.terms:
        return tr("allan_mask_not_assessed", spec=spec, items=tr("allan_mask_nothing"))
    return tr(f"allan_mask_{verdict}", spec=spec, items=", ".join(items),
              basis=tr("allan_mask_basis"))


def mask_notes(judgement: MaskJudgement, tr: Any = None) -> list[str]:
    """What the verdict does not judge: the measured points above the mask, and the terms
    the spec does not bound (:attr:`AllanMask.remarks`)."""
    from gyroreq.report.i18n import Translator

    tr = tr or Translator()
    out = [tr("allan_mask_above", tau=f"{tr.num(tau, 4)} {tr.unit('s')}", axis=axis,
              ratio=tr.num(ratio, 3))
           for axis, tau, ratio in judgement.above]
    return out + [r.text(tr) for r in judgement.mask.remarks]


def mask_record(judgement: MaskJudgement, analysis: AllanAnalysis) -> dict[str, Any]:
    """The datasheet's ``mask`` field: the spec, the verdict, its sentence and each term
    (fitted or its upper limit, and the tolerance, in the term's datasheet unit)."""
    mask = judgement.mask
    terms: dict[str, Any] = {}
    for t in judgement.terms:
        q = analysis.sensor.quantities[t.name]
        entry: dict[str, Any] = {"coefficient": t.name}
        if t.fitted is not None:
            entry["fitted"] = _g(analysis.in_unit(t.name, t.fitted))
            entry["axis"] = t.axis
        else:
            entry["upper_limit"] = _g(analysis.in_unit(t.name, t.upper or 0.0))
        entry["tolerance"] = _g(analysis.in_unit(t.name, t.tolerance))
        entry["unit"] = q.unit
        entry["verdict"] = t.verdict
        terms[t.term] = entry
    record: dict[str, Any] = {
        "spec": str(mask.spec_file or mask.spec_name), "spec_name": mask.spec_name,
        "verdict": judgement.verdict, "statement": mask_statement(judgement, analysis),
        "basis": ("the largest fitted value over the axes (1σ, as this datasheet states it) "
                  "against the spec's balanced tolerance at 1σ"
                  + (f" (its {mask.level:g}σ tolerance / {mask.level:g})" if mask.level != 1
                     else "")),
        "terms": terms,
    }
    notes = mask_notes(judgement)
    if notes:
        record["notes"] = notes
    return record


def page_result(analysis: AllanAnalysis, document: dict[str, Any],
                judgement: MaskJudgement | None = None, *, lang: str = "en") -> dict[str, Any]:
    """What the HTML page shows, computed once: the log, each axis's coefficients and points in
    their display units, the plot (inline SVG), the mask's verdict (``judgement``, from
    :func:`judge_mask`, as the datasheet has it) and notes in ``lang``
    (:func:`mask_statement`, :func:`mask_notes`) and the datasheet's header. Rendered by
    :func:`gyroreq.report.allan_page.render_allan_page`."""
    from gyroreq.report.i18n import Translator

    log, fam = analysis.log, analysis.sensor
    plot = si_factor(fam.plot_unit, fam.rate_dimension)
    rows: list[dict[str, Any]] = []
    points: list[dict[str, Any]] = []
    for axis, fit in analysis.fits.items():
        for name in COEFFICIENTS:
            coef = fit.coefficients[name]
            row: dict[str, Any] = {"axis": axis, "coefficient": name,
                                   "unit": fam.quantities[name].unit, "present": coef.present,
                                   "tau_range": fit.tau_range, "overbound": fit.overbound}
            if coef.present:
                row |= {"value": analysis.in_unit(name, coef.value),
                        "interval": tuple(analysis.in_unit(name, x) for x in (coef.low, coef.high)),
                        "interval_3sigma": tuple(analysis.in_unit(name, x)
                                                 for x in coef.interval(0.9973)),
                        "significant": coef.significant, "edf": coef.edf}
            else:
                row["limit"] = analysis.in_unit(name, coef.high)
            rows.append(row)
        c = fit.curve
        points += [{"axis": axis, "tau": float(c.tau[i]), "adev": float(c.adev[i] / plot),
                    "low": float(fit.low[i] / plot), "high": float(fit.high[i] / plot),
                    "edf": float(fit.edf[i]), "alpha": int(fit.alpha[i]), "used": bool(fit.used[i])}
                   for i in range(c.tau.size)]
    mask = None if judgement is None else judgement.mask
    mask_part = None
    if judgement is not None and mask is not None:
        tr = Translator(lang)
        mask_part = {"spec_name": mask.spec_name, "spec_file": str(mask.spec_file),
                     "level": mask.level, "verdict": judgement.verdict,
                     "statement": mask_statement(judgement, analysis, tr),
                     "notes": mask_notes(judgement, tr)}
    return {"file": log.file, "name": Path(log.file).name, "sha256": log.sha256[:16],
            "kind": analysis.kind, "unit": analysis.unit, "unit_source": analysis.unit_source,
            "rate_hz": analysis.rate_hz, "samples": log.n_samples, "record_s": analysis.record_s,
            "axes": list(analysis.fits), "sensor": fam.group, "plot_unit": fam.plot_unit,
            "replicas": BOOTSTRAP_REPLICAS, "rows": rows, "points": points, "mask": mask_part,
            "svg": figure_svg(analysis, mask),
            "datasheet": {k: document.get(k) for k in ("vendor", "model", "grade", "notes")}}
