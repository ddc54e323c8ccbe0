"""The paper's laser-gyro noise study («Погрешности ЛГ – случайные функции времени»), simulated.

Davydov & Dudko record an LG at 200 Hz whose output has a noise of amplitude
δφ ≈ 0.8″ per sample, compute the azimuth over time from it, and try five ways of
processing the output: raw averaging, lowering the read-out rate (200 Hz → 1 Hz),
clipping the tails of the distribution of the readings, a linear least-squares fit
of the readings, and smoothing followed by averaging. They report δA = 3.11′ for
the raw azimuth and 0.73′ after smoothing + averaging, the mean A kept (13.33′ →
13.32′), and a readiness time cut by an order of magnitude.

Here the unit is simulated level (pitch = roll = 0) at the spec's latitude and
heading with the alignment chain of :mod:`gyroreq.analyses.simulate`. Each gyro's output
is its quantised increments (pulse μ of the spec, random initial phase) of

    θ(t) = ω t + ½ (δω/D) t² + R·W(t) + e_n,

with ω the true Earth-rate projection, δω the spec's in-run bias (1σ) reached
linearly at the end of the record of length D (the paper: «в данном случае мы
имеем смещение нуля в запуске»), R·W the angle random walk of the spec (or none)
and e_n white read-out noise on the angle, whose σ is set so that the per-sample
output has the stated amplitude. The *amplitude* of a noisy quantity is read as
3σ, for the input readings and for δA alike. Every method gives a rate estimate
at each whole second t from the data on [0, t]; the alignment algorithm turns it
into A(t). Over ``realisations`` independent records, δA(t) is 3σ of A(t) across
records, the mean A(t) their mean; the readiness time is the first t after which
δA stays at or below the target.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from gyroreq.analyses.simulate import (
    SimulationInputError,
    TimeGrid,
    cumulative_output,
    estimate_azimuth,
    quantized_increments,
    run_generators,
    sensor_axes,
    simulated_heading,
    true_azimuth,
    true_outputs,
)
from gyroreq.model import OperatingPoint, alignment
from gyroreq.number_format import ARCSEC

NOISE_STREAM = 0x6E6F6973
"""Root entropy tag of the noise study's random streams (independent of the Monte Carlo's)."""

PAPER = {"raw_delta_a_arcmin": 3.11, "raw_mean_a_arcmin": 13.33,
         "smoothed_delta_a_arcmin": 0.73, "smoothed_mean_a_arcmin": 13.32,
         "clipped_delta_a_arcmin": 1.2, "clipped_mean_a_arcmin": 16.8,
         "least_squares_delta_a_arcmin": 3.4, "least_squares_mean_a_arcmin": 15.44,
         "readiness_gain": 10.0}
"""The figures the paper prints (Fig. 5, 8, 9, 10 and the conclusions)."""


@dataclass(frozen=True)
class NoiseStudyConfig:
    """The study's settings; the defaults follow the paper where it says anything.

    ``amplitude``: 3σ of the per-sample LG output noise (rad), the paper's 0.8″;
    ``duration``: record length D (the paper's Fig. 2 shows 2000 s);
    ``smoothing_time``: length of the smoothing moving average (not stated in the
    paper; 1 s = M = 200 samples at 200 Hz); ``clip_fraction``: share of the readings
    replaced by the mean (the paper's Fig. 8: 500 of 2000 s × 200 Hz);
    ``target``: the δA readiness threshold (rad).
    """

    rate_hz: float = 200.0
    duration: float = 2000.0
    output_rate_hz: float = 1.0
    amplitude: float = 0.8 * ARCSEC
    smoothing_time: float = 1.0
    clip_fraction: float = 500 / 400_000
    realisations: int = 32
    target: float = 3 * 60 * ARCSEC
    chunk: int = 4

    def record_shape(self) -> tuple[int, int]:
        """(increments per record, A(t) outputs per record) on this study's time grid."""
        samples = TimeGrid.for_duration(self.duration, self.rate_hz).samples
        return samples, samples // max(1, round(self.rate_hz / self.output_rate_hz))

    @property
    def published(self) -> dict[str, float]:
        """The paper's own figures for the study (:data:`PAPER`), shown beside the simulated ones."""
        return dict(PAPER)

    @property
    def smoothing_samples(self) -> int:
        """M, the smoothing length in samples (at least 1)."""
        return max(1, round(self.smoothing_time * self.rate_hz))

    @property
    def clip_count(self) -> int:
        """Readings replaced by the clipping method: ``clip_fraction`` of the record's samples."""
        return round(self.clip_fraction * round(self.duration * self.rate_hz))


@dataclass(frozen=True)
class MethodResult:
    """One processing method: A(t) − A_true of every record, on the output grid (rad)."""

    key: str
    label: str
    errors: np.ndarray  # (realisations, times)

    @cached_property
    def delta(self) -> np.ndarray:
        """δA(t): 3σ across records."""
        return 3.0 * np.std(self.errors, axis=0, ddof=1)

    @cached_property
    def mean(self) -> np.ndarray:
        """Mean A(t) − A_true across records."""
        return np.mean(self.errors, axis=0)

    def readiness(self, times: np.ndarray, target: float) -> float | None:
        """First t after which δA(t) ≤ target for the rest of the record (None: never)."""
        above = np.nonzero(self.delta > target)[0]
        if above.size == 0:
            return float(times[0])
        if above[-1] == times.size - 1:
            return None
        return float(times[above[-1] + 1])


@dataclass(frozen=True)
class Scenario:
    """The five methods on one noise composition."""

    label: str
    random_walk: float  # rad/√s
    readout_sigma: float  # rad
    output_amplitude: float  # measured 3σ of the per-sample output noise, rad
    times: np.ndarray
    methods: list[MethodResult]


# --------------------------------------------------------------------------- the methods

@dataclass(frozen=True)
class _Grid:
    """Sample grid and output instants: ``index[j]`` samples are in [0, t_j]."""

    dt: float
    index: np.ndarray  # (times,) number of samples up to each output time
    per_output: int  # samples per output interval
    smoothing: int
    clip_count: int


class Record:
    """The readings (increments) of a batch of records, rows = records, with running sums.

    ``cum[:, n]`` = C_n = Σ_{k≤n} y_k (C_0 = 0); ``ccum[:, n]`` = Σ_{k=0}^{n} C_k. Each
    is computed once and shared by the methods that need it.
    """

    def __init__(self, inc: np.ndarray) -> None:
        self.inc = inc

    @cached_property
    def cum(self) -> np.ndarray:
        out = np.zeros((self.inc.shape[0], self.inc.shape[1] + 1))
        np.cumsum(self.inc, axis=1, out=out[:, 1:])
        return out

    @cached_property
    def ccum(self) -> np.ndarray:
        return np.cumsum(self.cum, axis=1)


RateEstimator = Callable[[Record, _Grid], np.ndarray]


def raw_average(rec: Record, g: _Grid) -> np.ndarray:
    """Σ increments / t: the plain alignment average over [0, t]."""
    return rec.cum[:, g.index] / (g.index * g.dt)


def decimated_average(rec: Record, g: _Grid) -> np.ndarray:
    """Read the LG counter at the output rate (200 Hz → 1 Hz), then average over [0, t].

    An LG integrates: its 1 Hz reading is the sum of the 200 Hz increments, so the
    average over [0, t] is unchanged (the paper: «не дал практически никаких
    результатов»).
    """
    inc = rec.inc
    blocks = inc[:, : g.index[-1]].reshape(inc.shape[0], -1, g.per_output).sum(axis=2)
    return np.cumsum(blocks, axis=1) / (g.index * g.dt)


def clipped_average(rec: Record, g: _Grid) -> np.ndarray:
    """Trim the tails of the readings' distribution, replacing them by the mean; then average.

    The paper's «обрезка функции распределения»: over the whole record the
    ``clip_count``/2 lowest and ``clip_count``/2 highest readings are replaced by
    the record's mean (equal counts from both tails, so an asymmetric histogram
    does not by itself shift the mean). The running sum changes by the sum of the
    replacements made up to each output time.
    """
    half = g.clip_count // 2
    if half == 0:
        return raw_average(rec, g)
    inc = rec.inc
    mean = inc.mean(axis=1, keepdims=True)
    order = np.argpartition(inc, (half - 1, inc.shape[1] - half), axis=1)
    tails = np.sort(np.concatenate([order[:, :half], order[:, -half:]], axis=1), axis=1)
    change = np.cumsum(mean - np.take_along_axis(inc, tails, axis=1), axis=1)
    correction = np.zeros((inc.shape[0], g.index.size))
    for row in range(inc.shape[0]):
        count = np.searchsorted(tails[row], g.index, side="left")  # replacements among the first m
        correction[row] = np.where(count > 0, change[row, np.maximum(count - 1, 0)], 0.0)
    return (rec.cum[:, g.index] + correction) / (g.index * g.dt)


def least_squares_rate(rec: Record, g: _Grid) -> np.ndarray:
    """Fit the readings on [0, t] by a straight line a + b·n; the rate is its value at t.

    Closed form from running sums: with S₀ = Σ_{n≤m} y_n = C_m and
    S₁ = Σ_{n≤m} n·y_n = m·C_m − Σ_{n<m} C_n, ȳ = S₀/m, x̄ = (m+1)/2,
    b = (S₁ − x̄S₀)/(m(m²−1)/12) and ŷ(m) = ȳ + b(m − x̄).
    """
    m = g.index
    s0 = rec.cum[:, m]
    s1 = m * s0 - rec.ccum[:, m - 1]
    mf = m.astype(float)
    xbar = 0.5 * (mf + 1)
    sxx = np.maximum(mf * (mf**2 - 1) / 12.0, 1.0)
    slope = (s1 - xbar * s0) / sxx
    return (s0 / mf + slope * (mf - xbar)) / g.dt


def smoothed_average(rec: Record, g: _Grid) -> np.ndarray:
    """Smooth the readings by a moving average of M samples, then average over [M, t].

    The smoothed reading is (C_n − C_{n−M})/M, and its average over n = M … m is
    (Σ_{n=M}^{m} C_n − Σ_{n=0}^{m−M} C_n)/(M(m − M + 1)): a trapezoidal weighting of
    the increments. A white read-out noise e of σ_e enters only through the 2M
    samples at the two ends, each with weight 1/M: its rate error falls by √M.
    Before t = M samples the raw average is used.
    """
    M = g.smoothing
    m = np.maximum(g.index, M)
    head = rec.ccum[:, m] - rec.ccum[:, M - 1][:, None]
    tail = rec.ccum[:, m - M]
    rate = (head - tail) / (M * (m - M + 1) * g.dt)
    early = g.index < M
    if np.any(early):
        rate[:, early] = raw_average(rec, g)[:, early]
    return rate


METHODS: tuple[tuple[str, str, RateEstimator], ...] = (
    ("raw", "raw averaging", raw_average),
    ("decimated", "decimation 200 Hz → 1 Hz", decimated_average),
    ("clipped", "clipping the tails", clipped_average),
    ("least_squares", "linear least-squares fit", least_squares_rate),
    ("smoothed", "smoothing + moving average", smoothed_average),
)


# --------------------------------------------------------------------------- the study

def readout_sigma_for(amplitude: float, pulse: float, random_walk: float, rate_hz: float,
                      rate: float, seed: int) -> float:
    """σ_e of the white read-out angle noise that gives the per-sample output ``amplitude`` (3σ).

    Found by bisection on a short simulated record (quantisation of a slowly moving
    angle is not white, so no closed form holds); 0 when the pulse alone already
    gives more.
    """
    grid = TimeGrid.for_duration(20.0, rate_hz)
    gens = run_generators(seed, 0, 32, stream=NOISE_STREAM + 1)
    state = [g.bit_generator.state for g in gens]

    def measured(sigma: float) -> float:
        for g, s in zip(gens, state, strict=True):
            g.bit_generator.state = s
        return _output_amplitude(grid, rate, pulse, random_walk, sigma, gens)

    low, high = 0.0, amplitude
    if measured(low) >= amplitude:
        return 0.0
    for _ in range(30):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if measured(mid) < amplitude else (low, mid)
    return 0.5 * (low + high)


def _output_amplitude(grid: TimeGrid, rate: float, pulse: float, random_walk: float,
                      readout_sigma: float, gens: list[np.random.Generator]) -> float:
    """3σ of the per-sample output around each record's mean, pooled over records.

    The records' initial phases are spread evenly over a pulse: on an axis that
    sees almost no rate the output noise depends on where the angle sits between
    pulse edges.
    """
    runs = len(gens)
    phase = (np.arange(runs) + 0.5) / runs
    cum = cumulative_output(grid, np.full(runs, rate), np.zeros(runs), random_walk,
                            readout_sigma, gens)
    return _amplitude(_mean_square_deviation(quantized_increments(cum, pulse, phase)))


def _mean_square_deviation(inc: np.ndarray) -> np.ndarray:
    """Per record (row): the mean square of the readings around the record's mean."""
    return np.mean((inc - inc.mean(axis=1, keepdims=True)) ** 2, axis=1)


def _amplitude(mean_squares: np.ndarray) -> float:
    """3σ pooled over records of equal length."""
    return 3.0 * float(np.sqrt(np.mean(mean_squares)))


def run_noise_study(op: OperatingPoint, pulse: float, random_walk: float, in_run_bias: float,
                    config: NoiseStudyConfig, seed: int) -> list[Scenario]:
    """The five methods with the spec's random walk (if any) and with read-out noise only.

    ``op.heading`` is used as given (45° if ``None``); the unit is level.
    """
    op = op.with_(heading=simulated_heading(op))
    walks = [random_walk, 0.0] if random_walk > 0 else [0.0]
    return [_scenario(op, pulse, walk, in_run_bias, config, seed) for walk in walks]


def _scenario(op: OperatingPoint, pulse: float, random_walk: float, in_run_bias: float,
              config: NoiseStudyConfig, seed: int) -> Scenario:
    grid = TimeGrid.for_duration(config.duration, config.rate_hz)
    per_output = round(config.rate_hz / config.output_rate_hz)
    if per_output < 1 or abs(per_output * config.output_rate_hz - config.rate_hz) > 1e-9 * config.rate_hz:
        raise SimulationInputError(
            f"the noise study needs a sample rate that is a whole multiple of its "
            f"{config.output_rate_hz:g} Hz output rate, got {config.rate_hz:g} Hz", "rate")
    n_out = grid.samples // per_output
    index = per_output * np.arange(1, n_out + 1)
    times = index * grid.dt
    g = _Grid(grid.dt, index, per_output, config.smoothing_samples, config.clip_count)
    zero = np.zeros(1)
    rate_true, force_true = true_outputs(op, zero, zero)
    axes = sensor_axes(op.configuration)
    minor = axes[int(np.argmin(np.abs(rate_true[0, list(axes)])))]
    readout = readout_sigma_for(config.amplitude, pulse, random_walk, config.rate_hz,
                                float(rate_true[0, minor]), seed)
    rates = {key: np.zeros((config.realisations, n_out, 3)) for key, _, _ in METHODS}
    amplitude = []
    for start in range(0, config.realisations, config.chunk):
        stop = min(start + config.chunk, config.realisations)
        gens = run_generators(seed, start, stop, stream=NOISE_STREAM)
        runs = stop - start
        for axis in axes:
            phase = np.array([gen.random() for gen in gens])
            cum = cumulative_output(grid, np.full(runs, rate_true[0, axis]),
                                    np.full(runs, in_run_bias / grid.duration), random_walk,
                                    readout, gens)
            inc = quantized_increments(cum, pulse, phase)
            if axis == minor:
                amplitude.append(_mean_square_deviation(inc))
            record = Record(inc)
            for key, _, estimator in METHODS:
                rates[key][start:stop, :, axis] = estimator(record, g)
    truth = float(true_azimuth(op, zero, zero)[0])
    methods = []
    for key, label, _ in METHODS:
        estimate = estimate_azimuth(op, rates[key], force_true[0], east_half=truth >= 0)
        methods.append(MethodResult(key, label, alignment.wrap_angle(estimate - truth)))
    label = "with the spec's random walk" if random_walk > 0 else "read-out noise only"
    return Scenario(label, random_walk, readout, _amplitude(np.concatenate(amplitude)),
                    times, methods)
