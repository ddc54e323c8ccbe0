"""The operating point and model options: plain SI floats, no units, no I/O."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal, get_args

from gyroreq.model.procedure import ONE_POSITION, Procedure

EARTH_RATE = 7.2921150e-5
"""Ω, Earth's sidereal rotation rate in rad/s (WGS-84 / IERS value)."""

Configuration = Literal["three-axis", "single-axis"]
Form = Literal["strict", "paper"]
Axes = Literal["worst", "rss"]
Quantization = Literal["worst", "paper", "sigma"]
Algorithm = Literal["atan2", "arcsin-arccos"]
InRunLaw = Literal["ramp", "random_walk", "step"]
Table = Literal["case", "levelled"]
Vertical = Literal["measured", "known"]
RepeatabilityLaw = Literal["independent", "cumulative"]

@dataclass(frozen=True)
class Reading:
    """How per-axis components and totals combine for one statistic (docs/model.md, "Readings")."""

    axes: Axes
    quantization: Quantization
    combine: Literal["rss", "sum"]


READINGS: dict[str, Reading] = {
    "sigma": Reading(axes="rss", quantization="sigma", combine="rss"),
    "bound": Reading(axes="worst", quantization="worst", combine="sum"),
}
"""``sigma``: each per-axis error an independent zero-mean variable at its 1σ (RSS over
axes, a pulse count at its 1σ μ/√6, totals RSS); ``bound``: worst signs (Σ|·| over axes,
one pulse, totals a linear sum), a bound built from 1σ inputs."""

ALGORITHMS: tuple[str, ...] = ("atan2", "arcsin-arccos")
"""The alignment estimators modelled (docs/model.md, "Estimators")."""

IN_RUN_WEIGHTS: dict[str, float] = {
    "ramp": 0.5,
    "random_walk": 1.0 / math.sqrt(3.0),
    "step": 1.0,
}
"""w of each in-run law: the 1σ of the T-average of an in-run bias change whose 1σ at T is δω.

``ramp``: a linear drift 0 → δω over T, mean δω/2 (the paper's reading);
``random_walk``: a bias random walk b(t) = δω·W(t/T) with W a unit Wiener process,
Var(mean) = δω²·∫₀¹∫₀¹ min(u, v) du dv = δω²/3, so w = 1/√3;
``step``: the bias steps by δω at turn-on and stays (the conservative bound), w = 1.
"""

REPEATABILITY_LAWS: tuple[str, ...] = get_args(RepeatabilityLaw)
"""How the bias changes at the turns (the ``turn`` law; docs/model.md, "Multi-position
alignment"). ``independent``: each stop after a turn has its own offset δ_s from the first
stop's bias, independent, 1σ Δ (b_s = b_0 + δ_s; the offsets do not add up);
``cumulative``: each turn adds a step Δ_j, kept to the end (b_s = b_0 + Σ_{j≤s} Δ_j, a
random walk over the turns). One turn: the same. The default ``independent`` is taken as the
conservative law: it is the larger for 0°, 180°, 180°, 0° (√(5/2) ≈ 1.58×, three-axis level),
though not for every order (√3/2 ≈ 0.87× for 0°, 90°, 180°, 270°)."""

QUANTIZATION_FACTOR: dict[str, float] = {
    "paper": math.sqrt(2.0),
    "worst": 1.0,
    "sigma": 1.0 / math.sqrt(6.0),
}
"""k_q (docs/model.md, "Quantisation"): the rate error of a pulse count over T is k_q·μ/T.

``worst`` = 1: a difference of two roundings is at most one pulse;
``sigma`` = 1/√6: 1σ of the difference of two independent uniform phases, each
of variance 1/12 pulse² (so 2/12 = 1/6); ``paper`` = √2 reproduces Table 1.
"""


@dataclass(frozen=True)
class OperatingPoint:
    """Where and how the alignment runs (all SI: rad, s, m/s²).

    ``heading`` is the body heading A in rad, or ``None`` for the worst heading.
    """

    latitude: float
    alignment_time: float
    max_tilt: float = math.radians(5.0)
    heading: float | None = None
    configuration: Configuration = "three-axis"
    gravity: float = 9.81
    earth_rate: float = EARTH_RATE
    procedure: Procedure = ONE_POSITION
    """The dwells (docs/model.md, "Multi-position alignment"); ``alignment_time`` is the
    total, turns included."""
    table: Table = "case"
    """The turn axis of a multi-position procedure: ``case`` (the case z axis, tilted with
    the unit) or ``levelled`` (the local vertical; the unit stands tilted on a levelled table)."""
    vertical: Vertical | None = None
    """Three-axis: whether the estimator measures the level-frame vertical rate with all three
    gyros (``measured``) or takes it as known, Ω sin φ, and uses the x and y gyros only
    (``known``); None: the default of :attr:`vertical_rate_source`."""

    @property
    def vertical_rate_source(self) -> Vertical:
        """The three-axis estimator's vertical rate: the given ``vertical``, else ``known`` when
        the unit is turned (a turn does not modulate the z gyro's bias, and Ω sin φ is known)
        and ``measured`` in one position (the standard analytic coarse alignment). One gyro
        always takes it as known (docs/model.md, "Multi-position alignment")."""
        if self.configuration == "single-axis":
            return "known"
        if self.vertical is not None:
            return self.vertical
        return "known" if self.procedure.indexed else "measured"

    @property
    def horizontal_earth_rate(self) -> float:
        """W = Ω cos φ (rad/s)."""
        return self.earth_rate * math.cos(self.latitude)

    @property
    def vertical_earth_rate(self) -> float:
        """V = Ω sin φ (rad/s)."""
        return self.earth_rate * math.sin(self.latitude)

    def with_(self, **changes: object) -> OperatingPoint:
        """A copy with some fields changed."""
        return replace(self, **changes)  # type: ignore[arg-type]


@dataclass(frozen=True)
class ModelOptions:
    """How the sensitivities are formed (docs/model.md).

    ``algorithm``: the estimator of ``strict`` (``atan2``: levelling from the direction
    of the mean specific force, heading from both horizontal projections;
    ``arcsin-arccos``: the paper's). ``in_run``: the law of the in-run bias change;
    ``in_run_weight`` overrides its weight w. ``repeatability_law``: how the gyro bias
    changes at the turns of a procedure (``indexing.repeatability``; :data:`REPEATABILITY_LAWS`).
    """

    form: Form = "strict"
    axes: Axes = "worst"
    in_run_weight: float | None = None
    quantization: Quantization = "worst"
    algorithm: Algorithm = "atan2"
    in_run: InRunLaw = "ramp"
    repeatability_law: RepeatabilityLaw = "independent"

    @property
    def quantization_factor(self) -> float:
        return QUANTIZATION_FACTOR[self.quantization]

    def estimator(self, configuration: Configuration) -> Algorithm:
        """The estimator these options model in ``configuration`` (see :func:`estimator`)."""
        if self.form == "paper" or configuration == "single-axis":
            return "arcsin-arccos"
        return self.algorithm

    def methodic_factor(self, op: OperatingPoint) -> float:
        """The estimator's methodic factor on a horizontal-rate error at ``op``.

        ``arcsin-arccos``: c = 1/cos ψ' (the paper's eq. (1), up to √2 at ψ' = 45°): only
        the projection nearer East–West is used. ``atan2``: 1 at every heading: both
        projections are used, and a horizontal rate error δ perpendicular to the Earth
        rate turns the heading by δ/W (docs/model.md, "Estimators").
        """
        if self.estimator(op.configuration) == "atan2":
            return 1.0
        return 1.0 / math.cos(effective_heading(op))

    @property
    def in_run_factor(self) -> float:
        """w: the explicit ``in_run_weight`` if given, else the weight of the ``in_run`` law."""
        return IN_RUN_WEIGHTS[self.in_run] if self.in_run_weight is None else self.in_run_weight


def estimator(op: OperatingPoint, options: ModelOptions) -> Algorithm:
    """The estimator the sensitivities describe.

    ``form: paper`` models the paper's arcsin/arccos algorithm, and one gyro has only
    that one; otherwise ``options.algorithm``.
    """
    return options.estimator(op.configuration)


def reduced_heading(heading: float, configuration: Configuration) -> float:
    """ψ', the distance of the heading from the axis the azimuth is computed against.

    Three-axis: distance of A from the nearest multiple of 90° (0 ≤ ψ' ≤ 45°), since
    the algorithm switches between arcsin and arccos. Single-axis: distance of A from
    0° or 180° (0 ≤ ψ' ≤ 90°), there is no switch. Source: docs/model.md, "Operating point".
    """
    period = math.pi / 2 if configuration == "three-axis" else math.pi
    r = math.fmod(abs(heading), period)
    return min(r, period - r)


def effective_heading(op: OperatingPoint) -> float:
    """ψ' at the operating point; ``None`` (worst) means ψ' = 45° in both configurations."""
    if op.heading is None:
        return math.pi / 4
    return reduced_heading(op.heading, op.configuration)


class ModelDomainError(ValueError):
    """The operating point is outside what the algorithm can do; ``field`` names the spec field."""

    def __init__(self, message: str, field: str) -> None:
        super().__init__(message)
        self.field = field


SINGLE_AXIS_LIMIT = math.radians(89.0)
"""The largest single-axis ψ' accepted: within 1° of 90° the first-order model is meaningless."""

SINGLE_AXIS_WARNING = math.radians(70.0)
"""From this ψ' on, a single-axis report warns that the error grows as 1/cos ψ'."""


def check_single_axis_heading(heading: float) -> None:
    """Raise :class:`ModelDomainError` when the single-axis ψ' is within 1° of 90°.

    At 90° the sensing axis points North–South, sin A_y = 0 and the arccos has an
    infinite derivative: the azimuth is unobservable; within 1° the first-order
    error is off by tens of per cent (docs/model.md, "Validity").
    """
    if reduced_heading(heading, "single-axis") > SINGLE_AXIS_LIMIT + 1e-12:
        raise ModelDomainError("the sensing axis is within 1° of North-South: the azimuth is "
                               "unobservable with one gyro there (expected a heading at least 1° "
                               "away from ±90°)", "alignment.heading")
