"""Time-domain Monte Carlo simulation of the stationary IMU and its alignment.

Per run every error term of :data:`gyroreq.terms.TERMS` that has a level is drawn,
the sensor outputs are simulated sample by sample as quantised angle and velocity
increments at ``rate_hz``, the increments are averaged over the alignment time T
and the package's own alignment algorithm (:mod:`gyroreq.model.alignment`, the
estimator :func:`gyroreq.model.estimator` of the caller's :class:`ModelOptions`:
``atan2`` or ``arcsin-arccos``) computes the azimuth. The azimuth error is the
estimate minus the true heading (three-axis) or the true azimuth of the sensing
axis (single-axis; the case heading for one gyro turned to three or more directions).

Physics, one small function each:

* true body-frame Earth rate and specific force: :func:`true_outputs`;
* the error model in the instrument frame (the one :mod:`gyroreq.model.strict`
  linearises): bias b_k, scale factor s_k (ω̃_k = (1+s_k)ω_k), skew i→j
  (ω̃_i = ω_i + α ω_j, all six of a triad; single-axis y→x and y→z),
  g-dependent gyro bias ω̃_i = ω_i + Σ_j k_ij f_j (f the true specific force),
  in-run bias change d_k by its law (``ramp``: a linear drift 0 → d_k over T;
  ``step``: d_k from turn-on; ``random_walk``: a bias Wiener process of density
  d_k/√T, so its value at T has σ d_k), rate random walk as a bias Wiener process
  of density K from turn-on, angle (velocity) random walk as white rate (force)
  noise of density R (VRW): :func:`mean_output` and :func:`cumulative_output`;
* quantisation of the *cumulative* integral with pulse μ (or q) from a random
  initial phase φ0: N(t) = floor((θ(t) + φ0)/μ): :func:`quantized_increments`;
* averaging over T and the alignment algorithm: :func:`simulate_runs`;
* a multi-position procedure (``op.procedure.indexed``, docs/model.md "Multi-position
  alignment" and :mod:`gyroreq.model.dwells`): one continuous record from turn-on, the unit
  turned about the table's axis between dwells, the samples of each turn discarded, each
  dwell averaged by its own counter readings, the dwells demodulated with the commanded
  angles and the procedure's estimator run: :func:`simulate_indexed_runs`. The drifts and
  bias walks run on through the turns (the walks' state is carried from dwell to dwell,
  :func:`dwell_output`), the turntable's errors (``indexing.angle_error`` per stop,
  ``indexing.repeatability`` per turn and axis, a stop's own offset or a step kept by the
  repeatability law) are drawn per run (:class:`TurnErrors`).
  One position is simulated exactly as before: no extra draw, the same arithmetic.

The Wiener processes are sampled exactly at the sample instants (the pair of a
Wiener increment and its integral over a sample is drawn jointly), so no result
but quantisation depends on the sample rate.

Everything is vectorised over runs and samples (no Python loop over samples); runs
are processed in chunks of bounded memory (:func:`simulate_chunk`, a pure function of its
:class:`ChunkTask`) by an executor (:mod:`gyroreq.analyses.executor`: a thread pool here,
numpy releasing the GIL in its inner loops, or a Dask cluster). Every run has its own
random stream, child i of ``SeedSequence(seed)`` for run i, so a run's result depends only
on the seed and its index: not on the chunk size, the executor, the number of workers or
the number of runs.

Each term alone (``per_term``, :func:`monte_carlo_terms`) costs no second simulation: the
terms are additive before the estimator, so every term's dwell means come from the same
pass as all terms together: its per-run errors from the same draws, its noise from the
noise that pass drew for it (:class:`NoiseRecord`), its samples summed in closed form
(their sum telescopes to θ at the dwell's end: :func:`mean_from_end`), then the estimator
on that term's means alone (:func:`alone_means`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import TYPE_CHECKING, overload

import numpy as np

from gyroreq.analyses import confidence
from gyroreq.analyses.executor import Executor, LocalExecutor, default_workers
from gyroreq.analyses.resources import check_monte_carlo
from gyroreq.model import ModelOptions, OperatingPoint, alignment, estimator, strict
from gyroreq.model.dwells import demodulation
from gyroreq.model.operating_point import (
    IN_RUN_WEIGHTS,
    REPEATABILITY_LAWS,
    Algorithm,
    Configuration,
    InRunLaw,
    ModelDomainError,
    RepeatabilityLaw,
    check_single_axis_heading,
)
from gyroreq.model.procedure import ONE_POSITION, Procedure
from gyroreq.terms import N_TERMS, TERM_BY_ID, TERM_IDS, term_index

if TYPE_CHECKING:
    from gyroreq.analyses.budget import BudgetResult
    from gyroreq.inputs.spec import Spec

X, Y, Z = 0, 1, 2

DEFAULT_RATE_HZ = 100.0
"""Output rate of the simulated IMU when none is given."""

MAX_SAMPLES_PER_RUN = 20_000_000
"""Above this a single run's arrays (≈ 3 × 8 bytes per sample) exceed ~0.5 GB."""

CHUNK_BYTES = 2 * 1024 * 1024
"""Target size of one (runs × samples) float64 work array: a few fit in cache."""

MAX_COMPONENTS = 9
"""Most per-axis components a term has (the nine three-axis g-sensitivities k_ij)."""

IN_RUN_LAWS: tuple[str, ...] = tuple(IN_RUN_WEIGHTS)
"""The in-run bias laws the simulator draws: ``ramp``, ``random_walk``, ``step``."""

Progress = Callable[[int, int], None]
"""progress(done, total): called as chunks of work finish."""


class SimulationInputError(ValueError):
    """The simulator cannot model what it was asked; ``field`` names the option or spec field."""

    def __init__(self, message: str, field: str) -> None:
        super().__init__(message)
        self.field = field


# --------------------------------------------------------------------------- time grid

@dataclass(frozen=True)
class TimeGrid:
    """Sample instants t_n = n/rate_hz, n = 0..samples; ``duration`` = samples/rate_hz.

    The alignment time is rounded to a whole number of samples; the algorithm
    divides by ``duration``, the time actually averaged.
    """

    rate_hz: float
    samples: int

    @classmethod
    def for_duration(cls, duration: float, rate_hz: float) -> TimeGrid:
        """The grid covering ``duration`` seconds at ``rate_hz`` (at least 2 samples)."""
        if not (math.isfinite(rate_hz) and rate_hz > 0):
            raise SimulationInputError(f"expected a positive sample rate, got {rate_hz!r} Hz", "rate")
        samples = round(duration * rate_hz)
        if samples < 2:
            raise SimulationInputError(
                f"{duration:g} s at {rate_hz:g} Hz gives {samples} sample(s); expected at least 2 "
                f"(raise --rate or alignment.time)", "rate")
        if samples > MAX_SAMPLES_PER_RUN:
            raise SimulationInputError(
                f"{duration:g} s at {rate_hz:g} Hz gives {samples} samples per run; the simulator "
                f"handles at most {MAX_SAMPLES_PER_RUN} (lower --rate)", "rate")
        return cls(float(rate_hz), int(samples))

    @property
    def dt(self) -> float:
        return 1.0 / self.rate_hz

    @property
    def duration(self) -> float:
        return self.samples / self.rate_hz

    @property
    def times(self) -> np.ndarray:
        """t_0 … t_N, shape (samples + 1,)."""
        return np.arange(self.samples + 1, dtype=float) / self.rate_hz


# --------------------------------------------------------------------------- error model

def sensor_axes(configuration: Configuration) -> tuple[int, ...]:
    """The sensor axes that exist: x, y, z (3 LG + 3 AC) or only y (1 LG + 1 AC)."""
    return (X, Y, Z) if configuration == "three-axis" else (Y,)


def skews(sensor: str, configuration: Configuration) -> tuple[tuple[int, int], ...]:
    """The misalignment components i→j modelled, as in :mod:`gyroreq.model.strict` (same order)."""
    three = configuration == "three-axis"
    if sensor == "gyro":
        return strict.GYRO_SKEWS_THREE_AXIS if three else strict.GYRO_SKEWS_SINGLE_AXIS
    return strict.ACCEL_SKEWS_THREE_AXIS if three else strict.ACCEL_SKEWS_SINGLE_AXIS


def g_sensitivity_components(configuration: Configuration) -> tuple[tuple[int, int], ...]:
    """The g-sensitivities k_ij modelled, (i, j) for i an existing gyro axis, j in x, y, z.

    The order of :func:`gyroreq.model.strict.gyro_g_sensitivity`'s rows: 9 three-axis, 3 single-axis.
    """
    return tuple((i, j) for i in sensor_axes(configuration) for j in (X, Y, Z))


def is_characteristic(term_id: str) -> bool:
    """True for the terms used as written, not drawn per run: pulse values and noise densities
    (:attr:`gyroreq.terms.Term.characteristic`)."""
    return TERM_BY_ID[term_id].characteristic


@dataclass(frozen=True)
class TriadErrors:
    """The errors of one sensor triad in every run (leading axis: runs; last: x, y, z).

    ``drift`` is the in-run bias change d_k of each axis, evolving by ``drift_law``:
    ``ramp`` (a linear drift from 0 reaching d_k at T: slope d_k/T), ``step``
    (d_k from turn-on) or ``random_walk`` (a bias Wiener process of density d_k/√T
    from turn-on, whose value at T has σ |d_k|). ``skew[:, i, j]`` = α of the skew
    i→j; ``g_sensitivity[:, i, j]`` = k_ij, the bias of axis i per unit of true
    specific force along j (gyros; ``None``: zero). ``phase`` is the initial
    quantiser phase as a fraction of a pulse, in [0, 1); ``pulse`` is μ (rad) or
    q (m/s), 0 for none; ``noise_density`` is the density of the white output
    noise: angle random walk R (rad/√s) or velocity random walk VRW (m/s/√s);
    ``walk_density`` is the rate random walk K (rad/s/√s), a bias Wiener process
    from turn-on; ``readout_sigma`` is a white noise on the read-out cumulative
    output (rad), used only by the noise study.
    """

    bias: np.ndarray
    drift: np.ndarray
    scale: np.ndarray
    skew: np.ndarray
    phase: np.ndarray
    pulse: float = 0.0
    noise_density: float = 0.0
    readout_sigma: float = 0.0
    drift_law: InRunLaw = "ramp"
    walk_density: float = 0.0
    g_sensitivity: np.ndarray | None = None

    @classmethod
    def zeros(cls, runs: int, drift_law: InRunLaw = "ramp") -> TriadErrors:
        z = np.zeros((runs, 3))
        return cls(bias=z, drift=z, scale=z, skew=np.zeros((runs, 3, 3)), phase=z, drift_law=drift_law)

    @property
    def runs(self) -> int:
        return self.bias.shape[0]

    def bias_walk_density(self, duration: float) -> np.ndarray:
        """Density (per run and axis, shape (runs, 3)) of the bias Wiener process.

        The rate random walk K and, under the ``random_walk`` law, the in-run walk
        d_k/√T: independent Wiener processes, so the densities add in quadrature.
        """
        density2 = np.full(self.drift.shape, self.walk_density**2)
        if self.drift_law == "random_walk":
            density2 = density2 + self.drift**2 / duration
        return np.sqrt(density2)


@dataclass(frozen=True)
class TurnErrors:
    """The turntable's errors in every run of a multi-position procedure (leading axis: runs).

    ``angle[:, j]`` is ε_j (rad), the angle error of the stop after turn j + 1: the sensor
    stops at β_p + ε_j instead of the commanded β_p (the first stop, before any turn, has
    none). ``step[:, j, k]`` is Δ_jk (rad/s), the gyro bias change of axis k at turn j + 1:
    under the repeatability law ``independent`` the offset of the stop it begins from the
    first stop's bias, under ``cumulative`` a step kept to the end (:meth:`bias_offset`;
    docs/model.md, "Multi-position alignment"; the terms ``indexing.angle_error`` and
    ``indexing.repeatability``, time laws ``stop`` and ``turn``).
    """

    angle: np.ndarray
    step: np.ndarray

    @classmethod
    def zeros(cls, runs: int, turns: int) -> TurnErrors:
        return cls(np.zeros((runs, turns)), np.zeros((runs, turns, 3)))

    @property
    def turns(self) -> int:
        return int(self.angle.shape[1])

    def stop_angle(self, stop: int) -> np.ndarray | float:
        """ε of stop ``stop`` (0: the start, no error), per run."""
        return 0.0 if stop == 0 else self.angle[:, stop - 1]

    def bias_offset(self, stop: int, law: RepeatabilityLaw) -> np.ndarray:
        """The gyro bias of stop ``stop`` less the first stop's, (runs, 3), under the
        repeatability ``law``: ``independent`` Δ_{stop−1}, the stop's own offset;
        ``cumulative`` Σ_{j < stop} Δ_j, the steps of the turns so far (0 at the first stop)."""
        if law == "independent":
            return self.step[:, stop - 1, :] if stop else np.zeros((self.step.shape[0], 3))
        if law == "cumulative":
            return self.step[:, :stop, :].sum(axis=1)
        raise ValueError(f"unknown repeatability law {law!r}: expected one of "
                         f"{', '.join(REPEATABILITY_LAWS)}")


@dataclass(frozen=True)
class RunErrors:
    """Gyro and accelerometer errors of a batch of runs.

    ``turntable``: the turntable's errors of a multi-position procedure (None: none);
    ``repeatability_law``: how its bias changes act (:meth:`TurnErrors.bias_offset`).
    ``dwell_phase``: (runs, P − 1, 2, 3), the quantiser phases (fractions of a pulse, gyro
    then accelerometer) at the start of dwells 2 … P; None: every dwell starts at the
    triad's ``phase`` (see :func:`simulate_indexed_runs`).
    """

    gyro: TriadErrors
    accel: TriadErrors
    turntable: TurnErrors | None = None
    dwell_phase: np.ndarray | None = None
    repeatability_law: RepeatabilityLaw = "independent"

    @classmethod
    def zeros(cls, runs: int, in_run: InRunLaw = "ramp",
              repeatability_law: RepeatabilityLaw = "independent") -> RunErrors:
        """No error; both triads' in-run bias follows the law ``in_run``, the turntable's
        bias changes the ``repeatability_law``."""
        if in_run not in IN_RUN_LAWS:
            raise SimulationInputError(f"expected an in-run law among {', '.join(IN_RUN_LAWS)}, "
                                       f"got {in_run!r}", "model.in_run")
        if repeatability_law not in REPEATABILITY_LAWS:
            raise SimulationInputError(f"expected a repeatability law among "
                                       f"{', '.join(REPEATABILITY_LAWS)}, got {repeatability_law!r}",
                                       "sensors.indexing.repeatability_law")
        return cls(TriadErrors.zeros(runs, in_run), TriadErrors.zeros(runs, in_run),
                   repeatability_law=repeatability_law)

    @property
    def runs(self) -> int:
        return self.gyro.runs

    def with_phases(self, gyro_phase: np.ndarray, accel_phase: np.ndarray) -> RunErrors:
        """The same errors with the quantisers' initial phases set."""
        return replace(self, gyro=replace(self.gyro, phase=gyro_phase),
                       accel=replace(self.accel, phase=accel_phase))

    def with_term(self, term_id: str, value: np.ndarray | float,
                  configuration: Configuration) -> RunErrors:
        """The same errors with one term set.

        ``value``: per-component values, shape (runs, n_components(term_id)), for the
        per-run terms (bias, in-run bias, scale factor: one per sensor axis;
        misalignment: one per skew of :func:`skews`; g-sensitivity: one per k_ij of
        :func:`g_sensitivity_components`; indexing angle error: one per turn; indexing
        repeatability: one per turn and sensor axis, turn-major); a scalar for the
        characteristics (pulse values and noise densities, :func:`is_characteristic`).
        """
        sensor, kind = term_id.split(".", 1)
        if sensor == "indexing":
            return self._with_turn_term(kind, np.asarray(value, dtype=float), configuration)
        triad: TriadErrors = getattr(self, sensor)
        if kind == "quantization":
            triad = replace(triad, pulse=float(value))
        elif kind in ("random_walk", "velocity_random_walk"):
            triad = replace(triad, noise_density=float(value))
        elif kind == "rate_random_walk":
            triad = replace(triad, walk_density=float(value))
        elif kind in ("misalignment", "g_sensitivity"):
            name = "skew" if kind == "misalignment" else "g_sensitivity"
            pairs = skews(sensor, configuration) if kind == "misalignment" \
                else g_sensitivity_components(configuration)
            current = getattr(triad, name)
            matrix = np.zeros((self.runs, 3, 3)) if current is None else current.copy()
            for c, (i, j) in enumerate(pairs):
                matrix[:, i, j] = np.asarray(value)[:, c]
            triad = replace(triad, skew=matrix) if name == "skew" else \
                replace(triad, g_sensitivity=matrix)
        else:
            name = {"bias_repeatability": "bias", "in_run_bias": "drift", "scale_factor": "scale"}[kind]
            arr = getattr(triad, name).copy()
            arr[:, list(sensor_axes(configuration))] = np.asarray(value)
            triad = replace(triad, **{name: arr})
        return replace(self, gyro=triad) if sensor == "gyro" else replace(self, accel=triad)

    def _with_turn_term(self, kind: str, value: np.ndarray, configuration: Configuration) -> RunErrors:
        axes = list(sensor_axes(configuration))
        turns = value.shape[1] if kind == "angle_error" else value.shape[1] // len(axes)
        table = self.turntable or TurnErrors.zeros(self.runs, turns)
        if table.turns != turns:
            raise ValueError(f"expected values for {table.turns} turn(s), got {turns}")
        if kind == "angle_error":
            table = replace(table, angle=value.copy())
        else:
            step = table.step.copy()
            step[:, :, axes] = value.reshape(self.runs, turns, len(axes))
            table = replace(table, step=step)
        return replace(self, turntable=table)


def n_components(term_id: str, configuration: Configuration,
                 procedure: Procedure = ONE_POSITION) -> int:
    """How many independent per-run values a term has (0: a characteristic, not drawn).

    The turntable's terms have one value per turn of ``procedure`` (angle error: ε per stop
    after a turn) or per turn and gyro axis (repeatability); none without a turn.
    """
    sensor, kind = term_id.split(".", 1)
    if sensor == "indexing":
        per_turn = 1 if kind == "angle_error" else len(sensor_axes(configuration))
        return procedure.turns * per_turn
    if is_characteristic(term_id):
        return 0
    if kind == "misalignment":
        return len(skews(sensor, configuration))
    if kind == "g_sensitivity":
        return len(g_sensitivity_components(configuration))
    return len(sensor_axes(configuration))


# --------------------------------------------------------------------------- physics

def true_outputs(op: OperatingPoint, pitch: np.ndarray,
                 roll: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Error-free ω_b and f_b of every run, shape (runs, 3), via :func:`alignment.true_measurements`.

    Runs share few attitudes (the tilt sign cases), so each distinct one is computed once.
    """
    unique, inverse = _distinct_attitudes(pitch, roll)
    rates, forces = alignment.true_measurements(op.latitude, simulated_heading(op), unique[:, 0],
                                                unique[:, 1], op.gravity, op.earth_rate)
    return rates[inverse], forces[inverse]


def true_sensing_azimuth(op: OperatingPoint, pitch: np.ndarray, roll: np.ndarray) -> np.ndarray:
    """Azimuth of the body y axis (single-axis configuration) of every run."""
    unique, inverse = _distinct_attitudes(pitch, roll)
    return alignment.sensing_axis_azimuth(simulated_heading(op), unique[:, 0], unique[:, 1])[inverse]


def _distinct_attitudes(pitch: np.ndarray, roll: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct (pitch, roll) pairs, shape (k, 2), and each run's index into them."""
    attitudes = np.stack([np.asarray(pitch, float), np.asarray(roll, float)], axis=-1)
    unique, inverse = np.unique(attitudes, axis=0, return_inverse=True)
    return unique, inverse.reshape(-1)


def mean_output(triad: TriadErrors, truth: np.ndarray, axis: int,
                force: np.ndarray | None = None) -> np.ndarray:
    """The constant part of axis ``axis``'s output, shape (runs,).

    (1+s_k)·t_k + Σ_j α_kj·t_j + b_k (t: the true rate or force of the triad), plus
    Σ_j k_kj·f_j for a g-sensitive gyro (``force``: the true specific force), plus
    d_k under the ``step`` in-run law.
    """
    out = ((1.0 + triad.scale[:, axis]) * truth[:, axis]
           + np.einsum("rj,rj->r", triad.skew[:, axis, :], truth) + triad.bias[:, axis])
    if triad.g_sensitivity is not None:
        if force is None:
            raise ValueError("a g-sensitive sensor needs the true specific force")
        out += np.einsum("rj,rj->r", triad.g_sensitivity[:, axis, :], force)
    if triad.drift_law == "step":
        out += triad.drift[:, axis]
    return out


def cumulative_output(grid: TimeGrid, mean: np.ndarray, slope: np.ndarray, noise_density: float,
                      readout_sigma: float, generators: Sequence[np.random.Generator] | None,
                      work: np.ndarray | None = None, *,
                      walk_density: np.ndarray | float = 0.0,
                      walk_end: np.ndarray | None = None,
                      white_end: np.ndarray | None = None,
                      walk_integral_end: np.ndarray | None = None) -> np.ndarray:
    """θ(t_n) = ∫₀ᵗ ω̃ dt + e_n for every run: shape (runs, samples + 1).

    ω̃(t) = mean + slope·t + R·n(t) + Q·B(t), n white (unit density), B a unit
    Wiener process from turn-on, so θ(t) = mean·t + slope·t²/2 + R·W(t) + Q·∫₀ᵗB.
    R = ``noise_density``; Q = ``walk_density`` (a scalar or one per run). W's
    increments over a sample are N(0, R²·dt); the pair (ΔB, ∫ over the sample of
    B − B(t_n)) is drawn jointly (variances dt, dt³/3, covariance dt²/2), so θ is
    exact at the sample instants at any rate. All per run from ``generators``, in
    the order white noise, bias walk, read-out. e_n is white read-out noise of σ
    ``readout_sigma`` (the noise study's LG output noise). ``work``: an optional
    (runs, samples) scratch array. ``walk_end``: an optional (runs,) array that receives
    B(t_N), the unit Wiener process at the end of the grid (left as is without a walk), so
    that a caller can carry the walk on (:func:`dwell_output`). ``white_end`` and
    ``walk_integral_end``: optional (runs,) arrays that receive R·W(t_N), the white noise's part
    of θ(t_N), and ∫₀^{t_N} B, the unit walk's integral (left as is without that noise), so
    that each noise term's own share of the record is known (:class:`NoiseRecord`).
    """
    t = grid.times
    runs = mean.shape[0]
    out = np.multiply.outer(0.5 * slope, t)
    out += mean[:, None]
    out *= t
    walk = np.broadcast_to(np.asarray(walk_density, dtype=float), (runs,))
    has_walk = bool(np.any(walk > 0))
    if noise_density > 0 or readout_sigma > 0 or has_walk:
        if generators is None or len(generators) != runs:
            raise ValueError("noise needs one random generator per run")
        buf = work if work is not None else np.empty((runs, grid.samples))
        if noise_density > 0:
            _fill_normal(buf, generators)
            buf *= noise_density * math.sqrt(grid.dt)
            np.cumsum(buf, axis=1, out=buf)
            out[:, 1:] += buf
            if white_end is not None:
                white_end[:] = buf[:, -1]
        if has_walk:
            integral = _integrated_wiener(grid, generators, buf)
            out[:, 1:] += walk[:, None] * integral
            if walk_end is not None:
                walk_end[:] = buf[:, -1]  # _integrated_wiener leaves B(t_1) … B(t_N) in buf
            if walk_integral_end is not None:
                walk_integral_end[:] = integral[:, -1]
        if readout_sigma > 0:
            for row, gen in zip(out, generators, strict=True):
                row += readout_sigma * gen.standard_normal(grid.samples + 1)
    return out


def _fill_normal(buf: np.ndarray, generators: Sequence[np.random.Generator]) -> None:
    for row, gen in zip(buf, generators, strict=True):
        gen.standard_normal(out=row)


def _integrated_wiener(grid: TimeGrid, generators: Sequence[np.random.Generator],
                       work: np.ndarray) -> np.ndarray:
    """∫₀^{t_n} B(s) ds at t_1 … t_N for a unit Wiener process B per run (B(0) = 0): (runs, samples).

    Over a sample, ΔB = √dt·z₁ and J = ∫(B − B(t_n)) = dt^{3/2}·(z₁/2 + z₂/(2√3)) with
    z₁, z₂ independent unit normals (Var J = dt³/3, Cov(ΔB, J) = dt²/2); then
    I(t_{n+1}) = I(t_n) + B(t_n)·dt + J_n. ``work`` receives z₁ (overwritten).
    """
    dt = grid.dt
    z1 = work
    _fill_normal(z1, generators)
    local = np.empty_like(z1)
    _fill_normal(local, generators)
    local *= dt**1.5 / (2.0 * math.sqrt(3.0))
    local += (0.5 * dt**1.5) * z1
    z1 *= math.sqrt(dt)
    np.cumsum(z1, axis=1, out=z1)           # B(t_1) … B(t_N)
    local[:, 1:] += dt * z1[:, :-1]         # + B(t_n)·dt, B(t_0) = 0
    np.cumsum(local, axis=1, out=local)
    return local


def quantized_increments(cumulative: np.ndarray, pulse: float, phase: np.ndarray,
                         out: np.ndarray | None = None) -> np.ndarray:
    """The sensor's increments per sample: pulse·(N(t_n) − N(t_{n−1})), N = floor(θ/pulse + φ).

    Quantising the cumulative integral (not each increment) is what a pulse
    counter does: the error of a sum of increments is at most one pulse, whatever
    the number of samples. ``phase`` φ ∈ [0, 1) per run is the initial phase in
    pulses (φ0 = φ·pulse). ``pulse`` 0: no quantisation. ``cumulative`` is
    overwritten.
    """
    if pulse > 0:
        cumulative /= pulse
        cumulative += phase[:, None]
        np.floor(cumulative, out=cumulative)
    inc = np.subtract(cumulative[:, 1:], cumulative[:, :-1], out=out)
    if pulse > 0:
        inc *= pulse
    return inc


def average_output(grid: TimeGrid, triad: TriadErrors, truth: np.ndarray, axis: int,
                   generators: Sequence[np.random.Generator] | None,
                   work: np.ndarray | None = None, force: np.ndarray | None = None, *,
                   white_end: np.ndarray | None = None,
                   walk_integral_end: np.ndarray | None = None) -> np.ndarray:
    """Mean rate (or force) of one sensor over T: Σ increments / T, shape (runs,).

    ``force``: the true specific force, needed by a g-sensitive gyro. ``white_end``,
    ``walk_integral_end``: optional outputs, the noise parts of θ(T) (:func:`cumulative_output`).
    """
    slope = triad.drift[:, axis] / grid.duration if triad.drift_law == "ramp" else np.zeros(triad.runs)
    cumulative = cumulative_output(grid, mean_output(triad, truth, axis, force), slope,
                                   triad.noise_density, triad.readout_sigma, generators, work,
                                   walk_density=triad.bias_walk_density(grid.duration)[:, axis],
                                   white_end=white_end, walk_integral_end=walk_integral_end)
    inc = quantized_increments(cumulative, triad.pulse, triad.phase[:, axis], out=work)
    return inc.sum(axis=1) / grid.duration


def estimate_azimuth(op: OperatingPoint, rate: np.ndarray, force: np.ndarray,
                     east_half: np.ndarray | bool = True,
                     algorithm: Algorithm = "arcsin-arccos") -> np.ndarray:
    """The alignment algorithm on mean outputs (shape (..., 3)) for the configuration of ``op``.

    Three-axis: :func:`alignment.azimuth_three_axis` with ``algorithm`` (``atan2``, or
    ``arcsin-arccos`` on its natural branch); single-axis:
    :func:`alignment.azimuth_single_axis` (arcsin-arccos only) on the y gyro and y
    accelerometer, ``east_half`` being the unit's pre-orientation. The default is the
    paper's estimator (the noise study's); :func:`simulate_runs` passes
    :func:`gyroreq.model.estimator` of its options.
    """
    if op.configuration == "three-axis":
        return alignment.azimuth_three_axis(rate, force, op.gravity, op.horizontal_earth_rate,
                                            algorithm=algorithm)
    if algorithm != "arcsin-arccos":
        raise SimulationInputError("one gyro has only the arcsin-arccos estimator, got "
                                   f"{algorithm!r}", "alignment.algorithm")
    return alignment.azimuth_single_axis(rate[..., Y], force[..., Y], op.gravity,
                                         op.horizontal_earth_rate, op.vertical_earth_rate, east_half)


def true_azimuth(op: OperatingPoint, pitch: np.ndarray, roll: np.ndarray) -> np.ndarray:
    """What :func:`estimate_azimuth` estimates: the heading, or the sensing axis' azimuth."""
    if op.configuration == "three-axis":
        return np.full(np.shape(pitch), simulated_heading(op))
    return true_sensing_azimuth(op, pitch, roll)


def azimuth_from_means(op: OperatingPoint, pitch: np.ndarray, roll: np.ndarray, means: np.ndarray,
                       options: ModelOptions) -> np.ndarray:
    """Azimuth error (rad, wrapped) of the estimator on the dwell means, shape (runs, P, 2, 3).

    ``means[:, p, 0]`` the gyros' and ``means[:, p, 1]`` the accelerometers' mean outputs over
    dwell p (one position: P = 1). One position: :func:`estimate_azimuth` against
    :func:`true_azimuth`; a turned triad: the procedure's estimator on the dwells
    (:func:`gyroreq.model.alignment.azimuth_from_dwells`: its table and vertical rate); one
    turned gyro: the dwells demodulated (:func:`demodulate`; on a levelled table the
    accelerometer dwells averaged), :func:`estimate_case_azimuth`;
    both against :func:`true_case_azimuth`. The estimator is :func:`gyroreq.model.estimator`
    of ``options``.
    """
    algorithm = estimator(op, options)
    if op.procedure.indexed and op.configuration == "three-axis":
        estimate = alignment.azimuth_from_dwells(
            means[:, :, 0, :], means[:, :, 1, :], op.procedure.angles, op.gravity,
            op.horizontal_earth_rate, op.vertical_earth_rate, algorithm, op.table,
            op.vertical_rate_source)
        truth_az = true_case_azimuth(op, pitch, roll)
    elif op.procedure.indexed:
        rate = demodulate(op.procedure, op.configuration, means[:, :, 0, :])
        force = (means[:, :, 1, :].mean(axis=1) if op.table == "levelled"  # the same f each dwell
                 else demodulate(op.procedure, op.configuration, means[:, :, 1, :]))
        truth_az = true_case_azimuth(op, pitch, roll)
        estimate = estimate_case_azimuth(op, rate, force, east_half=truth_az >= 0, algorithm=algorithm)
    else:
        truth_az = true_azimuth(op, pitch, roll)
        estimate = estimate_azimuth(op, means[:, 0, 0, :], means[:, 0, 1, :], east_half=truth_az >= 0,
                                    algorithm=algorithm)
    return alignment.wrap_angle(estimate - truth_az)


def simulate_runs(op: OperatingPoint, pitch: np.ndarray, roll: np.ndarray, errors: RunErrors,
                  rate_hz: float, generators: Sequence[np.random.Generator] | None = None,
                  grid: TimeGrid | None = None, options: ModelOptions | None = None, *,
                  record: NoiseRecord | None = None) -> np.ndarray:
    """Azimuth error (rad, wrapped to (−π, π]) of each run: the whole time-domain chain.

    ``op.heading`` must be set (``None`` is taken as 45°); ``pitch``/``roll`` are
    per run (rad); ``generators`` (one per run) supply the noise and are needed
    only when some noise density is non-zero. The estimator is
    :func:`gyroreq.model.estimator` of ``options`` (default :class:`ModelOptions`:
    ``atan2`` three-axis, ``arcsin-arccos`` single-axis). The in-run and repeatability
    laws are the ones carried by ``errors`` (:meth:`RunErrors.zeros`). A multi-position procedure
    (``op.procedure.indexed``) is simulated by :func:`simulate_indexed_runs` on its own
    dwell grid (``grid`` is then not used). ``record`` (:meth:`NoiseRecord.empty`, one
    position), if given, receives the noise every channel drew (for :func:`alone_means`).
    """
    options = ModelOptions() if options is None else options
    if op.procedure.indexed:
        return simulate_indexed_runs(op, pitch, roll, errors, rate_hz, generators, options,
                                     record=record)
    grid = grid or TimeGrid.for_duration(op.alignment_time, rate_hz)
    pitch, roll = np.asarray(pitch, float), np.asarray(roll, float)
    rate_true, force_true = true_outputs(op, pitch, roll)
    runs = errors.runs
    work = np.empty((runs, grid.samples))
    means = np.zeros((runs, 1, 2, 3))
    for s, (triad, truth) in enumerate(((errors.gyro, rate_true), (errors.accel, force_true))):
        if record is not None:
            record.note_densities(s, triad, grid.duration)
        for axis in sensor_axes(op.configuration):
            white, integral = (None, None) if record is None else record.ends(0, s, axis)
            means[:, 0, s, axis] = average_output(grid, triad, truth, axis, generators, work,
                                                  force_true, white_end=white,
                                                  walk_integral_end=integral)
    return azimuth_from_means(op, pitch, roll, means, options)


def simulated_heading(op: OperatingPoint) -> float:
    """The heading simulated: the given one, or A = 45° (ψ' = 45°) for "worst"."""
    return math.pi / 4 if op.heading is None else op.heading


# --------------------------------------------------------------------------- multi-position procedures

@dataclass(frozen=True)
class DwellSchedule:
    """The dwells of a procedure as simulated: every dwell on one sample grid, turns as gaps.

    The dwell T_d = (T − n_t·τ_i)/P (:meth:`Procedure.dwell`) is rounded to whole samples
    (``grid``, T_d' = ``grid.duration``); a turn keeps its time τ_i, so the record simulated
    lasts ``total`` = P·T_d' + n_t·τ_i from turn-on. ``starts``: the start of each dwell
    (:meth:`Procedure.intervals` at ``total``); ``gaps``: the time from the end of dwell p
    to the start of dwell p + 1 (τ_i after a turn, 0 between dwells at the same angle).
    """

    procedure: Procedure
    grid: TimeGrid
    starts: tuple[float, ...]
    gaps: tuple[float, ...]
    total: float

    @classmethod
    def of(cls, procedure: Procedure, total_time: float, rate_hz: float) -> DwellSchedule:
        """The schedule of ``procedure`` over ``total_time`` s (turns included) at ``rate_hz``."""
        dwell = procedure.dwell(total_time)
        if not dwell > 0:
            raise SimulationInputError(
                f"the {procedure.turns} turn(s) of {procedure.index_time:g} s leave no dwell in "
                f"{total_time:g} s", "alignment.index_time")
        grid = TimeGrid.for_duration(dwell, rate_hz)
        total = procedure.positions * grid.duration + procedure.turns * procedure.index_time
        intervals = procedure.intervals(total)
        gaps = tuple(intervals[q + 1][0] - intervals[q][1] for q in range(len(intervals) - 1))
        return cls(procedure, grid, tuple(a for a, _ in intervals), gaps, total)

    @property
    def dwell(self) -> float:
        """T_d' (s), the time each dwell averages."""
        return self.grid.duration

    @property
    def samples(self) -> int:
        """Samples averaged per run and channel, all dwells together."""
        return self.procedure.positions * self.grid.samples


def dwell_truths(rate_case: np.ndarray, force_case: np.ndarray, angle: np.ndarray | float,
                 leveling: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Error-free body-frame ω_b and f_b of a dwell at turntable angle β (per run or one).

    The unit turned by β about the case z axis reads v_b = R_z(β)ᵀ·v_c of the case-frame
    truths v_c (:func:`true_outputs` at the case attitude). On a levelled table (``leveling``:
    each run's L = R_y(θ)R_x(γ), (runs, 3, 3)) the turn is about the local vertical: the unit
    reads ω_b = Lᵀ·R_z(β)ᵀ·L·ω_c, and the same specific force at every dwell. β is the
    commanded angle plus the stop's angle error, applied exactly, not linearised
    (docs/model.md, "Multi-position alignment";
    :meth:`gyroreq.model.strict.Linearization.at_position`).
    """
    runs = rate_case.shape[0]
    rz = alignment.rot_z(np.broadcast_to(np.asarray(angle, dtype=float), (runs,)))
    if leveling is not None:
        level = np.einsum("rij,rj->ri", leveling, rate_case)
        return np.einsum("rji,rj->ri", leveling, np.einsum("rj,rjk->rk", level, rz)), force_case
    return np.einsum("rj,rjk->rk", rate_case, rz), np.einsum("rj,rjk->rk", force_case, rz)


def table_leveling(op: OperatingPoint, pitch: np.ndarray, roll: np.ndarray) -> np.ndarray | None:
    """Each run's L = R_y(θ)R_x(γ) when the unit turns on a levelled table, else None."""
    if op.table != "levelled":
        return None
    return alignment.rot_y(np.asarray(pitch, float)) @ alignment.rot_x(np.asarray(roll, float))


def _dwell_start(triad: TriadErrors, truth: np.ndarray, axis: int, force: np.ndarray | None, total: float,
                 start: float, walk: np.ndarray, extra_bias: np.ndarray | None,
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(slope, walk density, mean output) of one axis at a dwell starting at ``start``: the
    ramp's slope δω/T (zero for the other in-run laws), the bias walk's density, and the
    mean output (truth + errors) + slope·start + density·B(start) (+ ``extra_bias``)."""
    slope = triad.drift[:, axis] / total if triad.drift_law == "ramp" else np.zeros(triad.runs)
    density = triad.bias_walk_density(total)[:, axis]
    mean = mean_output(triad, truth, axis, force) + slope * start + density * walk
    if extra_bias is not None:
        mean = mean + extra_bias
    return slope, density, mean


def dwell_output(grid: TimeGrid, triad: TriadErrors, truth: np.ndarray, axis: int, *, start: float,
                 total: float, walk: np.ndarray, phase: np.ndarray,
                 generators: Sequence[np.random.Generator] | None, work: np.ndarray | None = None,
                 force: np.ndarray | None = None,
                 extra_bias: np.ndarray | None = None,
                 white_end: np.ndarray | None = None,
                 walk_integral_end: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Mean output of one sensor over a dwell [a, a + T_d], and its bias walk at the dwell's end.

    The processes run from turn-on (t = 0) through the dwells and turns. With local time
    s = t − a, the output ω̃ = m + slope·t + R·n(t) + Q·B(t) (:func:`cumulative_output`;
    m from :func:`mean_output` at the dwell's body-frame ``truth`` plus ``extra_bias``,
    slope = d/T under ``ramp`` with T = ``total``, Q = the bias walk density at T) integrates
    over the dwell to

        θ(s) = (m + slope·a + Q·B(a))·s + slope·s²/2 + R·W_a(s) + Q·∫₀ˢ B_a,

    B_a(s) = B(a + s) − B(a) and W_a a Wiener process and white-noise integral restarted at
    a (independent increments), so the dwell is :func:`cumulative_output` with the mean
    m + slope·a + Q·B(a), and B(a + T_d) = B(a) + B_a(T_d). The ramp's dwell mean is thus
    d·t̄/T (t̄ the dwell's mid-time), the white-noise means are independent per dwell and
    the walk is correlated from turn-on: the time laws of :func:`gyroreq.model.dwells.time_factors`.
    The mean is the count difference over the dwell / T_d (counter read at its start and
    end; ``phase`` the counter's phase at the start, in pulses).

    ``walk``: B(a) per run (the unit Wiener process of the bias walk); returns the mean
    (runs,) and B(a + T_d). ``white_end``, ``walk_integral_end``: optional outputs, the noise
    parts of the dwell's θ(T_d) (:func:`cumulative_output`).
    """
    runs = triad.runs
    slope, density, mean = _dwell_start(triad, truth, axis, force, total, start, walk, extra_bias)
    walk_step = np.zeros(runs)
    cumulative = cumulative_output(grid, mean, slope, triad.noise_density, triad.readout_sigma,
                                   generators, work, walk_density=density, walk_end=walk_step,
                                   white_end=white_end, walk_integral_end=walk_integral_end)
    inc = quantized_increments(cumulative, triad.pulse, phase, out=work)
    return inc.sum(axis=1) / grid.duration, walk + walk_step


def demodulate(procedure: Procedure, configuration: Configuration, means: np.ndarray) -> np.ndarray:
    """Case-frame mean outputs Σ_p D_p·m_p from the body-frame dwell means m_p (runs, P, 3).

    D_p from :func:`gyroreq.model.dwells.demodulation` with the *commanded* angles (the
    estimator does not know the stops' angle errors): three-axis R_z(β_p)/P; one gyro the
    least-squares horizontal components (docs/model.md, "Multi-position alignment").
    """
    return np.einsum("pij,rpj->ri", demodulation(procedure, configuration), means)


def estimate_case_azimuth(op: OperatingPoint, rate: np.ndarray, force: np.ndarray,
                          east_half: np.ndarray | bool = True,
                          algorithm: Algorithm = "arcsin-arccos") -> np.ndarray:
    """The procedure's estimator on demodulated case-frame means (shape (..., 3)).

    One gyro turned to three or more directions (:func:`gyroreq.model.strict.indexed_full`):
    :func:`alignment.azimuth_single_axis_indexed` on the case x, y components, the case
    heading; otherwise :func:`estimate_azimuth` (three-axis: ``algorithm``; one gyro at 0°
    and 180°: the single-axis estimator on the bias-free y component). One gyro on a levelled
    table: :func:`alignment.azimuth_single_axis_levelled` (``force``: the mean of the dwells).
    """
    if strict.levelled_one_gyro(op):
        return alignment.azimuth_single_axis_levelled(rate[..., :2], force[..., Y], op.gravity,
                                                      op.horizontal_earth_rate,
                                                      strict.indexed_full(op), east_half)
    if strict.indexed_full(op):
        return alignment.azimuth_single_axis_indexed(rate[..., :2], force[..., :2], op.gravity,
                                                     op.vertical_earth_rate)
    return estimate_azimuth(op, rate, force, east_half, algorithm)


def true_case_azimuth(op: OperatingPoint, pitch: np.ndarray, roll: np.ndarray) -> np.ndarray:
    """What :func:`estimate_case_azimuth` estimates: the case heading (one gyro turned to three
    or more directions about the case axis), or the sensing axis' azimuth at the first dwell."""
    if strict.indexed_full(op) and not strict.levelled_one_gyro(op):
        return np.full(np.shape(pitch), simulated_heading(op))
    return true_azimuth(op, pitch, roll)


def simulate_indexed_runs(op: OperatingPoint, pitch: np.ndarray, roll: np.ndarray,
                          errors: RunErrors, rate_hz: float,
                          generators: Sequence[np.random.Generator] | None = None,
                          options: ModelOptions | None = None,
                          schedule: DwellSchedule | None = None, *,
                          record: NoiseRecord | None = None) -> np.ndarray:
    """Azimuth error (rad, wrapped) of each run of a multi-position procedure ``op.procedure``.

    One continuous record of T = ``op.alignment_time`` from turn-on (:class:`DwellSchedule`):
    at dwell p the unit stands at β_p + ε (ε the stop's angle error, none at the first stop)
    and reads the body-frame truths of :func:`dwell_truths`; the instrument-frame errors
    (bias, scale factor, skews, g-sensitivity, in-run change) act on those truths as in one
    position, plus the stop's gyro bias offset (``indexing.repeatability`` under
    ``errors.repeatability_law``: the stop's own, or the steps of the turns so far). The
    in-run ramp runs over T, the bias walks from turn-on through the turns (over a turn of
    τ_i the unit walk moves by √τ_i·z, z a unit normal per sensor axis), the white noise is
    independent per dwell; the samples of a turn are discarded (:func:`dwell_output`). Each
    dwell's counter starts at its own phase (``errors.dwell_phase``; :func:`monte_carlo` draws
    them independent and uniform: the turn moves every counter by an amount not known to a
    pulse, so the pulse-count errors of the dwells are independent, the time law ``pulse``).
    The dwell means are demodulated with the commanded angles (:func:`demodulate`) and the
    procedure's estimator is run (:func:`estimate_case_azimuth`); the error is against
    :func:`true_case_azimuth`.

    Per run, ``generators`` are drawn in the order: the walks' turn increments
    ((P − 1, 2, 3) normals, only when a walk exists), then dwell by dwell, gyro then
    accelerometer, axis by axis, as :func:`cumulative_output`. ``record``
    (:meth:`NoiseRecord.empty`), if given, receives the noise every channel drew in every
    dwell (for :func:`alone_means`).
    """
    options = ModelOptions() if options is None else options
    procedure = op.procedure
    schedule = schedule or DwellSchedule.of(procedure, op.alignment_time, rate_hz)
    grid = schedule.grid
    pitch, roll = np.asarray(pitch, float), np.asarray(roll, float)
    rate_case, force_case = true_outputs(op, pitch, roll)
    runs = errors.runs
    table = errors.turntable or TurnErrors.zeros(runs, procedure.turns)
    if table.turns != procedure.turns:
        raise ValueError(f"expected turntable errors for {procedure.turns} turn(s), got {table.turns}")
    triads = (errors.gyro, errors.accel)
    walking = any(np.any(t.bias_walk_density(schedule.total) > 0) for t in triads)
    turn_steps = _turn_walk_steps(generators, procedure.positions - 1) if walking else None
    walk = np.zeros((runs, 2, 3))          # B(t) of each sensor axis' unit bias walk
    means = np.zeros((runs, procedure.positions, 2, 3))
    work = np.empty((runs, grid.samples))
    if record is not None:
        for s, triad in enumerate(triads):
            record.note_densities(s, triad, schedule.total)
    leveling = table_leveling(op, pitch, roll)
    for p, stop in enumerate(procedure.stops()):
        rate_b, force_b = dwell_truths(rate_case, force_case,
                                       procedure.angles[p] + table.stop_angle(stop), leveling)
        steps = table.bias_offset(stop, errors.repeatability_law)
        for s, (triad, truth) in enumerate(zip(triads, (rate_b, force_b), strict=True)):
            for axis in sensor_axes(op.configuration):
                phase = (triad.phase[:, axis] if p == 0 or errors.dwell_phase is None
                         else errors.dwell_phase[:, p - 1, s, axis])
                white, integral = (None, None) if record is None else record.ends(p, s, axis)
                if record is not None:
                    record.walk_start[:, p, s, axis] = walk[:, s, axis]
                means[:, p, s, axis], walk[:, s, axis] = dwell_output(
                    grid, triad, truth, axis, start=schedule.starts[p], total=schedule.total,
                    walk=walk[:, s, axis], phase=phase, generators=generators, work=work,
                    force=force_b, extra_bias=steps[:, axis] if s == 0 else None,
                    white_end=white, walk_integral_end=integral)
        if turn_steps is not None and p + 1 < procedure.positions:
            walk += math.sqrt(schedule.gaps[p]) * turn_steps[:, p]
    return azimuth_from_means(op, pitch, roll, means, options)


def _turn_walk_steps(generators: Sequence[np.random.Generator] | None, gaps: int) -> np.ndarray:
    """Unit normals (runs, gaps, 2, 3): each bias walk's increment over each gap, per √s."""
    if generators is None:
        raise ValueError("noise needs one random generator per run")
    return np.array([gen.standard_normal((gaps, 2, 3)) for gen in generators]).reshape(-1, gaps, 2, 3)


# --------------------------------------------------------------------------- each term alone

@dataclass
class NoiseRecord:
    """The noise every channel of a batch drew, dwell by dwell (one position: one dwell).

    Filled by :func:`simulate_runs` and :func:`simulate_indexed_runs`. Arrays (runs, P, 2, 3):
    sensor 0 the gyros, 1 the accelerometers, then axis x, y, z. ``white``: R·W, the white
    noise's part of the dwell's θ(T_d); ``walk_start``: B(a_p), and ``walk_integral``: the
    integral over the dwell of B − B(a_p), for the unit bias walk B of the channel, whose
    density was ``walk_density`` (runs, 2, 3); ``white_density`` (2,): the white noise
    densities R of the gyros and accelerometers (:func:`cumulative_output`, :func:`dwell_output`).
    ``perpendicular``: (start, integral) of a second unit walk independent of B
    (:func:`perpendicular_walk`), needed only when two walks share a channel.
    """

    white: np.ndarray
    walk_integral: np.ndarray
    walk_start: np.ndarray
    white_density: np.ndarray
    walk_density: np.ndarray
    perpendicular: tuple[np.ndarray, np.ndarray] | None = None

    @classmethod
    def empty(cls, runs: int, positions: int = 1) -> NoiseRecord:
        """A record of ``runs`` runs over ``positions`` dwells, no noise yet."""
        shape = (runs, positions, 2, 3)
        return cls(np.zeros(shape), np.zeros(shape), np.zeros(shape), np.zeros(2),
                   np.zeros((runs, 2, 3)))

    def ends(self, p: int, s: int, axis: int) -> tuple[np.ndarray, np.ndarray]:
        """Views that receive channel (s, axis)'s noise over dwell ``p``: R·W and ∫(B − B(a_p))."""
        return self.white[:, p, s, axis], self.walk_integral[:, p, s, axis]

    def note_densities(self, s: int, triad: TriadErrors, total: float) -> None:
        """Keep the densities sensor ``s``'s noise was drawn with (``total``: the record's T)."""
        self.white_density[s] = triad.noise_density
        self.walk_density[:, s, :] = triad.bias_walk_density(total)


def perpendicular_walk(generators: Sequence[np.random.Generator], dwell: float,
                       gaps: Sequence[float] = ()) -> tuple[np.ndarray, np.ndarray]:
    """A unit bias walk B⊥ per run and channel: (B⊥(a_p), ∫ over dwell p of B⊥ − B⊥(a_p)).

    Both of shape (runs, P, 2, 3), P = len(gaps) + 1 dwells of ``dwell`` s, ``gaps[p]`` s
    between dwell p and p + 1. Exact at the dwells' ends, like :func:`_integrated_wiener` over
    one step: per dwell two unit normals z₁, z₂ give ΔB⊥ = √T_d·z₁ and the integral
    T_d^{3/2}·(z₁/2 + z₂/(2√3)); a third z₃ the increment √gap·z₃ over the following gap.
    Per run from its generator: one block of (3, P, 2, 3) normals.
    """
    positions = len(gaps) + 1
    shape = (3, positions, 2, 3)
    z = np.array([gen.standard_normal(shape) for gen in generators]).reshape(-1, *shape)
    integral = dwell**1.5 * (0.5 * z[:, 0] + z[:, 1] / (2.0 * math.sqrt(3.0)))
    gap = np.array([*gaps, 0.0], dtype=float)[None, :, None, None]
    step = math.sqrt(dwell) * z[:, 0] + np.sqrt(gap) * z[:, 2]
    start = np.zeros_like(step)
    start[:, 1:] = np.cumsum(step[:, :-1], axis=1)
    return start, integral


def alone_walk(record: NoiseRecord, p: int, s: int, axis: int, density: np.ndarray,
               sign: float) -> tuple[np.ndarray, np.ndarray]:
    """(B_i(a_p), ∫ over dwell p of B_i − B_i(a_p)) of one walk of density Q_i (``density``) alone.

    The record's unit walk B has density Q = √(Σ Q_i²) of the walks sharing the channel (rate
    random walk K, in-run random walk d/√T; :meth:`TriadErrors.bias_walk_density`). With
    c = Q_i/Q, B_i = c·B + sign·√(1 − c²)·B⊥ (B⊥ the record's perpendicular walk) is a unit
    Wiener process; two walks of opposite ``sign`` are independent and sum back to Q·B. One
    walk (Q_i = Q) is the record's B itself; a channel without the walk (Q_i = 0) gets B, which
    its zero density ignores.
    """
    total = record.walk_density[:, s, axis]
    start, integral = record.walk_start[:, p, s, axis], record.walk_integral[:, p, s, axis]
    if not np.any(density > 0) or np.array_equal(density, total):
        return start, integral
    if record.perpendicular is None:
        raise ValueError("two walks share a channel: the record needs its perpendicular walk")
    c = np.divide(density, total, out=np.zeros_like(density), where=total > 0)
    rest = sign * np.sqrt(np.clip(1.0 - c**2, 0.0, None))
    perp_start, perp_integral = record.perpendicular
    return (c * start + rest * perp_start[:, p, s, axis],
            c * integral + rest * perp_integral[:, p, s, axis])


def mean_from_end(triad: TriadErrors, truth: np.ndarray, axis: int, *, dwell: float, start: float,
                  total: float, phase: np.ndarray, white: np.ndarray, walk_start: np.ndarray,
                  walk_integral: np.ndarray, force: np.ndarray | None = None,
                  extra_bias: np.ndarray | None = None) -> np.ndarray:
    """Mean output of one sensor over a dwell [a, a + T_d] from θ at its end, shape (runs,).

    The increments of a dwell sum to the counter's reading difference N(T_d) − N(0), pulses of
    μ (N = floor(θ/μ + φ), :func:`quantized_increments`), or, without a pulse, to θ(T_d): the
    sum telescopes, so the mean needs only the end value

        θ(T_d) = (m + slope·a + Q·B(a))·T_d + slope·T_d²/2 + R·W(T_d) + Q·∫B_a

    of :func:`dwell_output` (m from :func:`mean_output` at ``truth`` plus ``extra_bias``; slope
    = d/T under ``ramp`` with T = ``total``; Q the bias walk density at T), given the noise
    parts: ``white`` = R·W(T_d), ``walk_start`` = B(a) and ``walk_integral`` = ∫B_a of a unit
    walk. Equals :func:`dwell_output` on the same noise (one position, a = 0, B(0) = 0,
    T = T_d: :func:`average_output`) up to rounding.
    """
    slope, density, mean = _dwell_start(triad, truth, axis, force, total, start, walk_start,
                                        extra_bias)
    theta = (0.5 * slope * dwell + mean) * dwell + white + density * walk_integral
    if triad.pulse > 0:
        counts = np.floor(theta / triad.pulse + phase) - np.floor(phase)
        return counts * triad.pulse / dwell
    return theta / dwell


def alone_means(op: OperatingPoint, pitch: np.ndarray, roll: np.ndarray, alone: RunErrors,
                record: NoiseRecord, rate_hz: float, schedule: DwellSchedule | None = None,
                truths: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """Dwell means (runs, P, 2, 3) of the runs with only the errors ``alone``, on ``record``'s noise.

    ``alone``: one term's errors from the same draws as the pass that filled ``record``
    (:func:`errors_from_draws` at :meth:`ErrorLevels.only`); its noise is the noise that pass
    drew for the term (the white noise scaled by the term's density, 0 or 1; its walk by
    :func:`alone_walk`), so each term costs no samples: :func:`mean_from_end` per channel and
    dwell. The truths are those of :func:`simulate_runs` (one position) or of
    :func:`simulate_indexed_runs` at the term's own stop angles and bias steps; ``truths``:
    their case-frame ω_b, f_b (:func:`true_outputs`) if already known.
    """
    procedure = op.procedure
    if procedure.indexed:
        schedule = schedule or DwellSchedule.of(procedure, op.alignment_time, rate_hz)
        dwell, total, starts = schedule.dwell, schedule.total, schedule.starts
        stops = procedure.stops()
    else:
        dwell = total = TimeGrid.for_duration(op.alignment_time, rate_hz).duration
        starts, stops = (0.0,), [0]
    rate_case, force_case = truths if truths is not None else true_outputs(op, pitch, roll)
    runs = alone.runs
    table = alone.turntable or TurnErrors.zeros(runs, procedure.turns)
    triads = (alone.gyro, alone.accel)
    means = np.zeros((runs, len(starts), 2, 3))
    leveling = table_leveling(op, pitch, roll)
    for p, stop in enumerate(stops):
        steps: np.ndarray | None = None
        rate_b, force_b = rate_case, force_case
        if procedure.indexed:
            rate_b, force_b = dwell_truths(rate_case, force_case,
                                           procedure.angles[p] + table.stop_angle(stop), leveling)
            steps = table.bias_offset(stop, alone.repeatability_law)
        for s, (triad, truth) in enumerate(zip(triads, (rate_b, force_b), strict=True)):
            drawn = float(record.white_density[s])
            if triad.noise_density > 0 and drawn == 0:
                raise ValueError("the record holds no white noise for this term")
            white_scale = triad.noise_density / drawn if drawn > 0 else 0.0
            density = triad.bias_walk_density(total)
            sign = 1.0 if triad.walk_density > 0 else -1.0
            for axis in sensor_axes(op.configuration):
                phase = (triad.phase[:, axis] if p == 0 or alone.dwell_phase is None
                         else alone.dwell_phase[:, p - 1, s, axis])
                walk_start, walk_integral = alone_walk(record, p, s, axis, density[:, axis], sign)
                means[:, p, s, axis] = mean_from_end(
                    triad, truth, axis, dwell=dwell, start=starts[p], total=total, phase=phase,
                    white=white_scale * record.white[:, p, s, axis], walk_start=walk_start,
                    walk_integral=walk_integral, force=force_b,
                    extra_bias=steps[:, axis] if s == 0 and steps is not None else None)
    return means


def walks_share_a_channel(errors: RunErrors) -> bool:
    """Whether a channel has both a rate random walk and an in-run random walk (two terms, one B)."""
    return any(t.walk_density > 0 and t.drift_law == "random_walk" and bool(np.any(t.drift != 0))
               for t in (errors.gyro, errors.accel))


# --------------------------------------------------------------------------- Monte Carlo

@dataclass(frozen=True)
class ErrorLevels:
    """How the errors are drawn, in TERMS order (SI, :data:`~gyroreq.terms.N_TERMS` values).

    For the per-run terms ``scale`` is 1σ of a normal draw, or the half-width of a
    uniform draw where ``uniform`` (a value given as a bound). For the pulse values
    and the noise densities (characteristics, not random per run) it is the value
    itself. Under the ``random_walk`` in-run law the in-run bias is not drawn either:
    its 1σ is the walk's σ at T.
    """

    scale: np.ndarray
    uniform: np.ndarray = field(default_factory=lambda: np.zeros(N_TERMS, dtype=bool))

    def __post_init__(self) -> None:
        if np.shape(self.scale) != (N_TERMS,) or np.shape(self.uniform) != (N_TERMS,):
            raise ValueError(f"expected {N_TERMS} levels in TERMS order, got shapes "
                             f"{np.shape(self.scale)} and {np.shape(self.uniform)}")

    def only(self, term_id: str) -> ErrorLevels:
        """The levels with every term but ``term_id`` set to zero."""
        mask = np.zeros(N_TERMS)
        mask[term_index(term_id)] = 1.0
        return ErrorLevels(self.scale * mask, self.uniform)

    @property
    def one_sigma(self) -> np.ndarray:
        """1σ of each term (a uniform ±a has σ = a/√3)."""
        return np.where(self.uniform, self.scale / math.sqrt(3.0), self.scale)


@dataclass(frozen=True)
class StandardDraws:
    """The random numbers of a batch of runs before scaling.

    ``normal``/``uniform``: (runs, N_TERMS, MAX_COMPONENTS) standard normal and U(−1, 1);
    ``phase``: (runs, 2, 3) quantiser phases of gyros and accelerometers, U(0, 1);
    ``tilt_sign``: (runs, 2) signs of pitch and roll. For a multi-position procedure also
    ``turn_normal``/``turn_uniform``: (runs, 2, 3·n_t) standard normal and U(−1, 1) for the
    turntable's terms (row 0 the angle error per turn, row 1 the repeatability per turn
    and axis), and ``dwell_phase``: (runs, P − 1, 2, 3) the quantiser phases at the start of
    dwells 2 … P, U(0, 1); None without a turn.
    """

    normal: np.ndarray
    uniform: np.ndarray
    phase: np.ndarray
    tilt_sign: np.ndarray
    turn_normal: np.ndarray | None = None
    turn_uniform: np.ndarray | None = None
    dwell_phase: np.ndarray | None = None

    @classmethod
    def draw(cls, generators: Sequence[np.random.Generator],
             procedure: Procedure = ONE_POSITION) -> StandardDraws:
        """Draw each run's numbers from its own generator, always in the same order.

        Per run: the normals, then one block of U(0, 1) for the uniform draws, the
        phases and the tilt signs (two generator calls per run: the per-run cost of
        the Monte Carlo is mostly Python overhead); with turns, then the turntable's
        normals and one block of U(0, 1) for its uniform draws and the dwells' phases
        (nothing more is drawn for one position).
        """
        shape = (N_TERMS, MAX_COMPONENTS)
        n_uniform = N_TERMS * MAX_COMPONENTS
        normal = np.array([gen.standard_normal(shape) for gen in generators]).reshape(-1, *shape)
        unit = np.array([gen.random(n_uniform + 8) for gen in generators]).reshape(-1, n_uniform + 8)
        uniform = (2.0 * unit[:, :n_uniform] - 1.0).reshape(-1, *shape)
        phase = unit[:, n_uniform:n_uniform + 6].reshape(-1, 2, 3)
        sign = np.where(unit[:, n_uniform + 6:] < 0.5, -1.0, 1.0)
        if not procedure.indexed:
            return cls(normal, uniform, phase, sign)
        m, later = 3 * procedure.turns, procedure.positions - 1
        turn_normal = np.array([gen.standard_normal((2, m)) for gen in generators]).reshape(-1, 2, m)
        turn_unit = np.array([gen.random(2 * m + 6 * later) for gen in generators]).reshape(
            -1, 2 * m + 6 * later)
        turn_uniform = (2.0 * turn_unit[:, :2 * m] - 1.0).reshape(-1, 2, m)
        dwell_phase = turn_unit[:, 2 * m:].reshape(-1, later, 2, 3)
        return cls(normal, uniform, phase, sign, turn_normal, turn_uniform, dwell_phase)


def errors_from_draws(draws: StandardDraws, levels: ErrorLevels, configuration: Configuration,
                      in_run: InRunLaw = "ramp", procedure: Procedure = ONE_POSITION,
                      repeatability_law: RepeatabilityLaw = "independent") -> RunErrors:
    """Scale standard draws into per-run sensor errors (terms at zero level stay zero).

    ``in_run``: the law of the in-run bias change. ``ramp``/``step``: d_k drawn per
    run and axis at the term's level; ``random_walk``: d_k = the term's 1σ (the walk
    is the random part, drawn in :func:`cumulative_output`). With turns in ``procedure``
    (``draws`` drawn for it): the turntable's terms per turn (and axis) at their level,
    and the dwells' quantiser phases; without a turn the turntable's terms are not drawn. The
    repeatability draws act under ``repeatability_law`` (:meth:`TurnErrors.bias_offset`).
    """
    runs = draws.normal.shape[0]
    errors = RunErrors.zeros(runs, in_run, repeatability_law).with_phases(draws.phase[:, 0],
                                                                         draws.phase[:, 1])
    if draws.dwell_phase is not None:
        errors = replace(errors, dwell_phase=draws.dwell_phase)
    for i, tid in enumerate(TERM_IDS):
        scale = float(levels.scale[i])
        if scale == 0.0:
            continue
        k = n_components(tid, configuration, procedure)
        if TERM_BY_ID[tid].group == "indexing":
            if k == 0:
                continue  # no turn: nothing to draw
            source = draws.turn_uniform if levels.uniform[i] else draws.turn_normal
            if source is None:
                raise ValueError("the draws hold no turntable values: draw them for the procedure")
            row = 0 if tid == "indexing.angle_error" else 1
            errors = errors.with_term(tid, scale * source[:, row, :k], configuration)
        elif k == 0:
            errors = errors.with_term(tid, scale, configuration)
        elif in_run == "random_walk" and tid.endswith(".in_run_bias"):
            errors = errors.with_term(tid, np.full((runs, k), float(levels.one_sigma[i])),
                                      configuration)
        else:
            source = draws.uniform if levels.uniform[i] else draws.normal
            errors = errors.with_term(tid, scale * source[:, i, :k], configuration)
    return errors


def run_generators(seed: int, start: int, stop: int,
                   stream: int | None = None) -> list[np.random.Generator]:
    """The generators of runs start..stop−1: child i of ``SeedSequence(seed)`` feeds run i.

    ``stream`` selects an independent family (root entropy ``[seed, stream]``), e.g.
    for the noise study. SFC64 is used for speed (≈ 1.7× PCG64 for normals here);
    streams of spawned children are independent. Child i is built directly from its
    spawn key (i,), the same sequence as ``root.spawn(stop)[i]`` without spawning
    the i children before it.
    """
    root = np.random.SeedSequence(seed if stream is None else [seed, stream])
    children = (np.random.SeedSequence(root.entropy, spawn_key=(i,), pool_size=root.pool_size)
                for i in range(start, stop))
    return [np.random.Generator(np.random.SFC64(c)) for c in children]


TERM_STREAM = 0x7465726D
"""Root entropy tag of the per-term pass's own draws (the perpendicular walks): independent of
the runs' streams, so the runs of all terms are the same with or without the terms alone."""


@dataclass(frozen=True)
class ChunkTask:
    """One unit of Monte Carlo work: runs ``start`` … ``stop`` − 1 (picklable, for an executor).

    ``terms``: the terms also simulated alone (:func:`simulate_chunk`).
    """

    op: OperatingPoint
    levels: ErrorLevels
    seed: int
    start: int
    stop: int
    rate_hz: float
    options: ModelOptions
    terms: tuple[str, ...] = ()


@dataclass(frozen=True)
class ChunkTasks(Sequence[ChunkTask]):
    """The chunks of ``runs`` runs, ``per_chunk`` at a time, made when asked for (a sequence:
    a hundred million runs are millions of chunks, never all held at once)."""

    op: OperatingPoint
    levels: ErrorLevels
    seed: int
    runs: int
    per_chunk: int
    rate_hz: float
    options: ModelOptions
    terms: tuple[str, ...] = ()

    def __len__(self) -> int:
        return -(-self.runs // self.per_chunk)

    @overload
    def __getitem__(self, index: int) -> ChunkTask: ...
    @overload
    def __getitem__(self, index: slice) -> list[ChunkTask]: ...

    def __getitem__(self, index: int | slice) -> ChunkTask | list[ChunkTask]:
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        if index < 0:
            index += len(self)
        if not 0 <= index < len(self):
            raise IndexError(index)
        start = index * self.per_chunk
        return ChunkTask(self.op, self.levels, self.seed, start, min(start + self.per_chunk, self.runs),
                         self.rate_hz, self.options, self.terms)


def simulate_chunk(task: ChunkTask) -> np.ndarray:
    """Azimuth errors (rad) of the task's runs: all terms, then each of ``task.terms`` alone.

    Shape (1 + len(terms), stop − start). A pure function of the task: run i's numbers come
    from child i of ``SeedSequence(seed)`` (:func:`run_generators`), whatever the chunk. Each
    term alone shares the pass of all terms: its errors are the same draws at its level only
    (:func:`errors_from_draws`), its noise the noise that pass drew for it (:class:`NoiseRecord`,
    :func:`alone_means`); the terms are additive before the estimator, which is run once per
    term (:func:`azimuth_from_means`). Quantisation alone counts pulses of the error-free θ
    from the run's phase, as a simulation of that term alone does.
    """
    op, options = task.op, task.options
    runs = task.stop - task.start
    gens = run_generators(task.seed, task.start, task.stop)
    draws = StandardDraws.draw(gens, op.procedure)
    errors = errors_from_draws(draws, task.levels, op.configuration, options.in_run, op.procedure,
                               options.repeatability_law)
    pitch, roll = draws.tilt_sign[:, 0] * op.max_tilt, draws.tilt_sign[:, 1] * op.max_tilt
    indexed = op.procedure.indexed
    record = NoiseRecord.empty(runs, op.procedure.positions if indexed else 1) if task.terms else None
    out = np.empty((1 + len(task.terms), runs))
    schedule = DwellSchedule.of(op.procedure, op.alignment_time, task.rate_hz) if indexed else None
    if schedule is not None:
        out[0] = simulate_indexed_runs(op, pitch, roll, errors, task.rate_hz, gens, options,
                                       schedule, record=record)
        dwell, gaps = schedule.dwell, schedule.gaps
    else:
        grid = TimeGrid.for_duration(op.alignment_time, task.rate_hz)
        out[0] = simulate_runs(op, pitch, roll, errors, task.rate_hz, gens, grid, options,
                               record=record)
        dwell, gaps = grid.duration, ()
    if record is None:
        return out
    if walks_share_a_channel(errors):
        extra = run_generators(task.seed, task.start, task.stop, stream=TERM_STREAM)
        record.perpendicular = perpendicular_walk(extra, dwell, gaps)
    truths = true_outputs(op, pitch, roll)
    means = [alone_means(op, pitch, roll, errors_from_draws(draws, task.levels.only(tid),
                                                            op.configuration, options.in_run,
                                                            op.procedure, options.repeatability_law),
                         record, task.rate_hz, schedule, truths)
             for tid in task.terms]
    k = len(task.terms)  # one estimator call for every term: the runs of term j are rows j·runs …
    out[1:] = azimuth_from_means(op, np.tile(pitch, k), np.tile(roll, k), np.concatenate(means),
                                 options).reshape(k, runs)
    return out


def monte_carlo(op: OperatingPoint, levels: ErrorLevels, runs: int, seed: int,
                rate_hz: float = DEFAULT_RATE_HZ, *, workers: int | None = None,
                chunk_bytes: int = CHUNK_BYTES, progress: Progress | None = None,
                options: ModelOptions | None = None, executor: Executor | None = None) -> np.ndarray:
    """Azimuth errors (rad) of ``runs`` simulated alignments with errors drawn at ``levels``.

    Each run: tilt signs ±θ (``op.max_tilt``) for pitch and roll at random, the
    errors drawn, the quantiser phases random, the noise from the run's own
    stream. ``options`` (default :class:`ModelOptions`) give the estimator
    (:func:`gyroreq.model.estimator`), the in-run law (``options.in_run``; an
    explicit ``in_run_weight`` is not a law and is not simulated) and the repeatability
    law (``options.repeatability_law``). A multi-position
    procedure (``op.procedure.indexed``) is simulated by :func:`simulate_indexed_runs`
    with the turntable's errors and each dwell's quantiser phase drawn per run. Runs are
    processed in chunks of about ``chunk_bytes`` per work array (one dwell's samples,
    :func:`simulate_chunk`) by ``executor`` (default: a :class:`LocalExecutor` of ``workers``
    threads, the CPU count, at most 4); the result does not depend on either.
    """
    return _monte_carlo(op, levels, runs, seed, rate_hz, (), workers=workers,
                        chunk_bytes=chunk_bytes, progress=progress,
                        options=options, executor=executor)[0]


def monte_carlo_terms(op: OperatingPoint, levels: ErrorLevels, runs: int, seed: int,
                      rate_hz: float, terms: Sequence[str], *, workers: int | None = None,
                      chunk_bytes: int = CHUNK_BYTES, progress: Progress | None = None,
                      options: ModelOptions | None = None, executor: Executor | None = None,
                      ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """:func:`monte_carlo` of all terms, and the azimuth errors of each of ``terms`` alone.

    One pass: the runs of all terms are those of :func:`monte_carlo` (the same seed gives the
    same numbers), and each term alone is evaluated on that pass's draws and noise
    (:func:`simulate_chunk`), at the cost of an estimator per term instead of a simulation.
    A term alone is distributed as :func:`monte_carlo` at ``levels.only(term)`` (the same
    numbers for a term without noise); its runs are correlated with the runs of all terms.
    """
    out = _monte_carlo(op, levels, runs, seed, rate_hz, tuple(terms), workers=workers,
                       chunk_bytes=chunk_bytes, progress=progress, options=options,
                       executor=executor)
    return out[0], {tid: out[1 + k] for k, tid in enumerate(terms)}


def _monte_carlo(op: OperatingPoint, levels: ErrorLevels, runs: int, seed: int, rate_hz: float,
                 terms: tuple[str, ...], *, workers: int | None, chunk_bytes: int,
                 progress: Progress | None, options: ModelOptions | None,
                 executor: Executor | None) -> np.ndarray:
    """(1 + len(terms), runs) azimuth errors: the chunks of :func:`simulate_chunk`, in run order."""
    options = ModelOptions() if options is None else options
    if runs < 1:
        raise SimulationInputError(f"expected at least 1 run, got {runs}", "runs")
    schedule = (DwellSchedule.of(op.procedure, op.alignment_time, rate_hz)
                if op.procedure.indexed else None)
    grid = schedule.grid if schedule else TimeGrid.for_duration(op.alignment_time, rate_hz)
    per_chunk = max(1, min(runs, chunk_bytes // (8 * (grid.samples + 1))))
    tasks = ChunkTasks(op, levels, seed, runs, per_chunk, float(rate_hz), options, terms)
    executor = executor or LocalExecutor(workers or default_workers())
    results = np.empty((1 + len(terms), runs))
    done = 0
    for task, values in zip(tasks, executor.map(simulate_chunk, tasks), strict=True):
        results[:, task.start:task.stop] = values
        done += task.stop - task.start
        if progress is not None:
            progress(done, runs)
    return results


# --------------------------------------------------------------------------- analytic expectation

def expectation_options(op: OperatingPoint, options: ModelOptions | None = None) -> ModelOptions:
    """The strict options whose sensitivities give the simulated 1σ at ``op``.

    ``axes: rss`` (independent per-component draws add in quadrature),
    ``quantization: sigma``, the estimator the simulator runs
    (:func:`gyroreq.model.estimator` of the caller's options: arcsin-arccos for
    ``form: paper`` or one gyro), the caller's in-run law and that law's own weight w
    (an explicit ``in_run_weight`` is not simulated) and the caller's repeatability law.
    """
    options = ModelOptions() if options is None else options
    return ModelOptions(form="strict", axes="rss", in_run_weight=None, quantization="sigma",
                        algorithm=estimator(op, options), in_run=options.in_run,
                        repeatability_law=options.repeatability_law)


def expected_sigmas(op: OperatingPoint, levels: ErrorLevels, duration: float,
                    fixed_end_phase: bool = False, options: ModelOptions | None = None) -> np.ndarray:
    """1σ of the azimuth error (rad) each term alone should give in :func:`monte_carlo`.

    From the strict model's sensitivities under :func:`expectation_options` for the
    estimator of ``options`` (:func:`gyroreq.model.estimator`; the caller's in-run
    law, weight w = ½, 1/√3 or 1), as an RMS over the attitudes the runs meet
    (:func:`strict.cases` at the simulated heading: the four tilt sign cases, and
    for ``arcsin-arccos`` both branches at ψ' = 45°). Quantisation: with a random
    initial phase only, the pulse-count error of an axis is −r or 1−r pulses,
    r = frac(θ(T)/μ), variance r(1−r); it averages to 1/6 (the strict ``sigma``
    factor 1/√6) when other errors make r random. With ``fixed_end_phase`` (one
    error at a time, no other error) r is known and the exact r(1−r) is used.

    A multi-position procedure (``op.procedure``): ``duration`` is the record's total T
    (:attr:`DwellSchedule.total`); the strict model applies each term's time law over the
    dwells and the demodulation (:func:`gyroreq.model.strict.perturbation`), the turntable's
    terms included (``indexing.angle_error``: ε per stop after a turn, ``stop``;
    ``indexing.repeatability``: a bias change per turn and axis, ``turn`` under the
    repeatability law). Quantisation then
    has one independent count per dwell and axis (each dwell starts at its own phase), with
    r_p = frac(θ_p/μ) of the dwell's own true increment under ``fixed_end_phase``.
    """
    op = op.with_(heading=simulated_heading(op), alignment_time=duration)
    model = expectation_options(op, options)
    algorithm = model.algorithm
    lin = strict.linearize(op, list(strict.cases(op, algorithm)), algorithm)
    sens = strict.case_sensitivities(lin, op, model)  # (cases, N_TERMS)
    if fixed_end_phase:
        for tid in ("gyro.quantization", "accel.quantization"):
            i = term_index(tid)
            if op.procedure.indexed:
                sens[:, i] = _fixed_phase_quantization_dwells(lin, tid, levels.one_sigma[i],
                                                              op.procedure.dwell(duration))
            else:
                sens[:, i] = _fixed_phase_quantization(lin, tid, levels.one_sigma[i], duration)
    return np.sqrt(np.mean((sens * levels.one_sigma) ** 2, axis=0))


def case_sensitivities(op: OperatingPoint, case_list: Sequence[strict.Case],
                       options: ModelOptions) -> np.ndarray:
    """The strict per-term sensitivities at each case, shape (cases, N_TERMS), before the worst case.

    Linearised for the estimator of ``options`` (:func:`gyroreq.model.estimator`).
    """
    algorithm = estimator(op, options)
    return strict.case_sensitivities(strict.linearize(op, list(case_list), algorithm), op, options)


def _fixed_phase_quantization(lin: strict.Linearization, term_id: str, pulse: float,
                              duration: float) -> np.ndarray:
    """√(Σ_k G_k² r_k(1−r_k))/T per unit pulse at each case, r_k = frac(true θ_k(T)/pulse)."""
    if pulse == 0:
        return np.zeros(lin.gyro_gradient.shape[0])
    gyro = term_id.startswith("gyro")
    grad = lin.gyro_gradient if gyro else lin.accel_gradient
    truth = lin.rate if gyro else lin.force
    ax = list(lin.axes)
    r = np.mod(truth[:, ax] * duration / pulse, 1.0)
    return np.sqrt(np.sum(grad[:, ax] ** 2 * r * (1 - r), axis=1)) / duration


def _fixed_phase_quantization_dwells(lin: strict.Linearization, term_id: str, pulse: float,
                                     dwell: float) -> np.ndarray:
    """√(Σ_p Σ_k (G·D_p)_k² r_pk(1−r_pk))/T_d per unit pulse at each case, r_pk = frac(θ_pk/pulse).

    Dwell p's count on axis k is wrong by −r_pk or 1 − r_pk pulses (its own start phase),
    θ_pk = ω_b,k·T_d the true increment at the dwell's body-frame truth R_z(β_p)ᵀ·ω_c; the
    case-frame mean is Σ_p D_p·m_p, so ∂A/∂m_p = G·D_p (docs/model.md, "Quantisation").
    """
    if pulse == 0:
        return np.zeros(lin.gyro_gradient.shape[0])
    if lin.demodulation is None:
        raise ValueError("expected the linearisation of a multi-position procedure")
    gyro = term_id.startswith("gyro")
    ax = list(lin.axes)
    variance = np.zeros(lin.gyro_gradient.shape[0])
    for p in range(lin.procedure.positions):
        at = lin.at_position(p)
        grad = lin.dwell_gradient(p)[:, :3] if gyro else lin.dwell_gradient(p)[:, 3:]
        truth = at.rate if gyro else at.force
        r = np.mod(truth[:, ax] * dwell / pulse, 1.0)
        variance += np.sum(grad[:, ax] ** 2 * r * (1 - r), axis=1)
    return np.sqrt(variance) / dwell


# --------------------------------------------------------------------------- the spec use case

@dataclass(frozen=True)
class Distribution:
    """Summary of simulated azimuth errors (rad)."""

    mean: float
    sigma: float
    rms: float
    max_abs: float

    @classmethod
    def of(cls, values: np.ndarray) -> Distribution:
        v = np.asarray(values, float)
        sigma = float(np.std(v, ddof=1)) if v.size > 1 else 0.0
        return cls(float(np.mean(v)), sigma, float(np.sqrt(np.mean(v**2))), float(np.max(np.abs(v))))


@dataclass(frozen=True)
class SpecSimulation:
    """``gyroreq simulate``: the Monte Carlo of a spec beside its analytic budget."""

    budget: BudgetResult
    op: OperatingPoint           # as simulated: heading resolved
    levels: ErrorLevels
    runs: int
    seed: int
    rate_hz: float
    samples: int                 # per run and channel (all dwells of a procedure)
    duration: float              # s simulated from turn-on (turns included)
    errors: np.ndarray           # (runs,) rad
    expected_sigma: np.ndarray   # (N_TERMS,) rad, all terms drawn together
    term_errors: dict[str, np.ndarray] | None
    term_expected_sigma: np.ndarray | None
    elapsed: float
    remarks: list[str]
    algorithm: Algorithm = "arcsin-arccos"   # the estimator simulated
    in_run: InRunLaw = "ramp"                # the in-run bias law simulated
    dwell: float | None = None               # s averaged per dwell (None: one position)

    @cached_property
    def distribution(self) -> Distribution:
        return Distribution.of(self.errors)

    @cached_property
    def term_rms(self) -> dict[str, float] | None:
        """RMS azimuth error (rad) of each term simulated alone (``per_term``; 0 for a term not drawn)."""
        if self.term_errors is None:
            return None
        return {tid: Distribution.of(v).rms if (v := self.term_errors.get(tid)) is not None else 0.0
                for tid in TERM_IDS}

    @property
    def at_requirement_level(self) -> float | None:
        """The simulated error at the requirement's level: k × RMS (rad); None without a requirement."""
        req = self.budget.requirement
        return None if req is None else req.sigma * self.distribution.rms

    @cached_property
    def sigma_interval(self) -> confidence.Interval:
        """σ (RMS about zero) of the simulated errors with its 95 % bootstrap-t interval (rad)."""
        return confidence.sigma_interval(self.errors)

    @property
    def sigma_interval_method(self) -> confidence.SigmaIntervalMethod:
        """How the σ intervals of these runs are formed (:func:`confidence.sigma_interval_method`)."""
        return confidence.sigma_interval_method(self.runs)

    @property
    def quantile_probability(self) -> float | None:
        """The two-sided probability the requirement states: its confidence, or erf(k/√2) for kσ."""
        req = self.budget.requirement
        if req is None:
            return None
        return req.confidence if req.confidence is not None else math.erf(req.sigma / math.sqrt(2.0))

    @cached_property
    def quantile_interval(self) -> confidence.Interval | None:
        """The requirement's quantile of |ΔA| with its 95 % order-statistic interval (rad)."""
        p = self.quantile_probability
        return None if p is None else confidence.quantile_interval(self.errors, p)

    @property
    def judged_interval(self) -> confidence.Interval | None:
        """What the verdict is judged on: the quantile for a confidence requirement, else k·σ."""
        req = self.budget.requirement
        if req is None:
            return None
        if req.confidence is not None:
            return self.quantile_interval
        return self.sigma_interval.scaled(req.sigma)

    @property
    def verdict(self) -> confidence.Verdict | None:
        """``met`` / ``not_met`` / ``undecided`` by the 95 % interval (None without a requirement)."""
        req, interval = self.budget.requirement, self.judged_interval
        return None if req is None or interval is None else confidence.verdict(interval, req.azimuth)

    @property
    def runs_to_decide(self) -> int | None:
        """About how many runs would decide an ``undecided`` verdict."""
        req, interval = self.budget.requirement, self.judged_interval
        if self.verdict != "undecided" or req is None or interval is None:
            return None
        kurtosis = confidence.kurtosis_about_zero(self.errors)
        return max(confidence.runs_to_decide(interval.estimate, req.azimuth, kurtosis=kurtosis) or 0,
                   self.runs + 1)

    @property
    def requirement_met(self) -> bool | None:
        """True only when the whole 95 % interval is within the requirement (None without one)."""
        v = self.verdict
        return None if v is None else v == "met"

    def term_interval(self, term_id: str) -> confidence.Interval | None:
        """RMS of one term simulated alone with its 95 % bootstrap-t interval (rad)."""
        if self.term_errors is None or (values := self.term_errors.get(term_id)) is None:
            return None
        return confidence.sigma_interval(values)

    @property
    def expected_total(self) -> float:
        """RSS of :attr:`expected_sigma`: the 1σ the simulated σ should approach."""
        return float(np.sqrt(np.sum(self.expected_sigma**2)))


def spec_levels(spec: Spec) -> tuple[ErrorLevels, list[str]]:
    """The draw levels of a spec's errors (TERMS order), and remarks on how they were read.

    A value at kσ is drawn as a normal of σ = value/k; a ``bound`` ±a uniformly.
    The pulse values and the noise densities (random walk, rate random walk,
    velocity random walk) are used as written.
    """
    from gyroreq.inputs.spec import to_level  # the caller has loaded the spec: no extra import cost

    scale = np.zeros(N_TERMS)
    uniform = np.zeros(N_TERMS, dtype=bool)
    remarks = []
    for i, tid in enumerate(TERM_IDS):
        given = spec.sensors.get(tid)
        if given is None:
            continue
        if is_characteristic(tid):
            scale[i] = given.value_si
            if given.sigma != 1:
                remarks.append(f"{tid} is a characteristic, simulated as written "
                               f"({given.value:g} {given.unit}), not as a {given.sigma} value.")
        elif given.sigma == "bound":
            scale[i], uniform[i] = given.value_si, True
        else:
            scale[i] = to_level(given.value_si, given.sigma, 1.0)
    return ErrorLevels(scale, uniform), remarks


def simulate_spec(spec: Spec, runs: int, seed: int, rate_hz: float | None = None, *,
                  per_term: bool = False, workers: int | None = None,
                  progress: Progress | None = None,
                  executor: Executor | None = None) -> SpecSimulation:
    """Simulate ``runs`` alignments of ``spec`` (and, with ``per_term``, each error alone).

    ``per_term`` costs one pass (:func:`monte_carlo_terms`): the runs of all terms are the
    same with or without it. ``executor`` runs the chunks of runs (default: ``workers``
    threads here, :mod:`gyroreq.analyses.executor`); the result does not depend on it.
    Raises :class:`gyroreq.errors.InputError` for what cannot be simulated.
    """
    from gyroreq.analyses.budget import compute_budget
    from gyroreq.errors import InputError

    rate_hz = DEFAULT_RATE_HZ if rate_hz is None else rate_hz
    options = spec.options
    try:
        if isinstance(runs, bool) or int(runs) != runs or runs < 1:
            raise SimulationInputError(f"expected a positive whole number of runs, got {runs!r}", "runs")
        op = spec.op.with_(heading=simulated_heading(spec.op))
        if op.configuration == "single-axis" and not strict.indexed_full(op):
            check_single_axis_heading(op.heading)  # type: ignore[arg-type]
        if op.procedure.indexed:
            schedule = DwellSchedule.of(op.procedure, op.alignment_time, rate_hz)
            samples, duration, dwell = schedule.samples, schedule.total, schedule.dwell
        else:
            grid = TimeGrid.for_duration(op.alignment_time, rate_hz)
            samples, duration, dwell = grid.samples, grid.duration, None
        if executor is None or isinstance(executor, LocalExecutor):  # a cluster has its own memory
            check_monte_carlo(int(runs), samples, 1 + (N_TERMS if per_term else 0),
                              workers or default_workers(), CHUNK_BYTES)
    except SimulationInputError as err:
        field = err.field if "." in err.field else f"--{err.field}"  # a spec field or an option
        raise InputError(str(err), file=spec.file, field=field,
                         line=spec.lines.get(field)) from None
    except ModelDomainError as err:
        raise InputError(str(err), file=spec.file, field=err.field,
                         line=spec.lines.get(err.field)) from None
    budget = compute_budget(spec)
    levels, remarks = spec_levels(spec)
    active = [tid for i, tid in enumerate(TERM_IDS) if levels.scale[i] > 0]
    t0 = time.perf_counter()
    term_errors: dict[str, np.ndarray] | None = None
    term_expected = None
    if per_term:
        errors, term_errors = monte_carlo_terms(op, levels, runs, seed, rate_hz, active,
                                                workers=workers, progress=progress,
                                                options=options, executor=executor)
        term_expected = expected_sigmas(op, levels, duration, fixed_end_phase=True,
                                        options=options)
    else:
        errors = monte_carlo(op, levels, runs, seed, rate_hz, workers=workers, progress=progress,
                             options=options, executor=executor)
    if spec.op.heading is None:
        remarks.append("Heading 'worst' is simulated at A = 45° (ψ' = 45°).")
    if dwell is not None:
        remarks.append(f"The unit is turned between dwells ({op.procedure.describe()}): one record "
                       f"of {duration:g} s from turn-on, {dwell:g} s averaged per dwell, the samples "
                       f"of each turn discarded, the dwells demodulated with the commanded angles.")
    law_weight = IN_RUN_WEIGHTS[options.in_run]
    if options.in_run_weight is not None and abs(options.in_run_weight - law_weight) > 1e-12:
        remarks.append(f"The in-run bias is simulated by its law '{options.in_run}' (w = "
                       f"{law_weight:.4g}), not at the model's in_run_weight {options.in_run_weight:g}.")
    return SpecSimulation(
        budget=budget, op=op, levels=levels, runs=int(runs), seed=int(seed), rate_hz=float(rate_hz),
        samples=samples, duration=duration, errors=errors,
        expected_sigma=expected_sigmas(op, levels, duration, options=options),
        term_errors=term_errors, term_expected_sigma=term_expected,
        elapsed=time.perf_counter() - t0, remarks=remarks, algorithm=estimator(op, options),
        in_run=options.in_run, dwell=dwell)
