"""The table of the sensor error terms: the paper's 11 primary errors and the optional extras.

Adding an error term means adding one row here and one function in each model
(:mod:`gyroreq.model.strict`, :mod:`gyroreq.model.paper`). Everything else (spec
parsing, schema, reports, allocation, simulation) reads this table. The terms and
their definitions are in ``docs/model.md``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class Term:
    """One primary sensor error.

    ``dimension`` is the pint dimensionality the value must have; ``si_unit`` is
    the unit the model works in; ``display_unit`` is used when a value has no
    unit of its own to be shown in (e.g. a tolerance of a term not given).

    ``nature`` says how a term's per-axis components combine: ``systematic`` (one
    value per run, combined by the model's ``axes`` rule), ``random`` (noise
    averaged over T: independent per axis, always an RSS) or ``quantization``
    (by the model's ``quantization`` rule). ``core`` marks the paper's 11 primary
    errors; the others are optional and appear in a budget or an allocation only
    where a spec or datasheet gives them.

    ``time`` is the term's time law: how it varies over the dwells of a procedure and
    averages over each (:data:`gyroreq.model.procedure.TIME_LAWS`; one dwell of T gives
    the familiar factors 1, w, 1/T, 1/√T, √(T/3)).
    """

    id: str
    group: str  # "gyro" | "accel" | "indexing" (the turntable of a procedure)
    name: str
    symbol: str
    dimension: str
    si_unit: str
    display_unit: str
    nature: str = "systematic"
    core: bool = True
    time: str = "constant"

    @property
    def characteristic(self) -> bool:
        """Used as written, not drawn per run: pulse values and noise densities.

        The turntable's terms are drawn (``indexing.angle_error`` per stop, although its
        nature is ``random``, and ``indexing.repeatability`` per turn and axis).
        """
        return self.group != "indexing" and self.nature in ("quantization", "random")


TERMS: tuple[Term, ...] = (
    Term("gyro.bias_repeatability", "gyro", "run-to-run bias", "Δω",
         "[angle] / [time]", "rad/s", "deg/h"),
    Term("gyro.in_run_bias", "gyro", "in-run bias", "δω",
         "[angle] / [time]", "rad/s", "deg/h", time="in_run"),
    Term("gyro.scale_factor", "gyro", "scale-factor error", "Δμ",
         "", "1", "ppm"),
    Term("gyro.misalignment", "gyro", "axis non-orthogonality", "α",
         "[angle]", "rad", "arcsec"),
    Term("gyro.quantization", "gyro", "pulse value", "μ",
         "[angle]", "rad", "arcsec", nature="quantization", time="pulse"),
    Term("gyro.random_walk", "gyro", "random-walk coefficient", "R",
         "[angle] / [time] ** 0.5", "rad/s**0.5", "deg/h**0.5", nature="random", time="white"),
    Term("gyro.g_sensitivity", "gyro", "g-dependent bias", "k_g",
         "[angle] * [time] / [length]", "rad*s/m", "deg/h/g", core=False),
    Term("gyro.rate_random_walk", "gyro", "rate random walk", "K",
         "[angle] / [time] ** 1.5", "rad/s**1.5", "deg/h/sqrt(h)", nature="random", core=False,
         time="walk"),
    Term("accel.bias_repeatability", "accel", "run-to-run bias", "Δτ",
         "[length] / [time] ** 2", "m/s**2", "m/s^2"),
    Term("accel.in_run_bias", "accel", "in-run bias", "δτ",
         "[length] / [time] ** 2", "m/s**2", "m/s^2", time="in_run"),
    Term("accel.scale_factor", "accel", "scale-factor error", "Δq",
         "", "1", "ppm"),
    Term("accel.misalignment", "accel", "axis non-orthogonality", "α",
         "[angle]", "rad", "arcsec"),
    Term("accel.quantization", "accel", "pulse value", "q",
         "[length] / [time]", "m/s", "m/s", nature="quantization", time="pulse"),
    Term("accel.velocity_random_walk", "accel", "velocity random walk", "VRW",
         "[length] / [time] ** 1.5", "m/s**1.5", "m/s/sqrt(h)", nature="random", core=False,
         time="white"),
    Term("indexing.angle_error", "indexing", "indexing angle error", "ε",
         "[angle]", "rad", "arcsec", nature="random", core=False, time="stop"),
    Term("indexing.repeatability", "indexing", "bias change across a turn", "Δω_t",
         "[angle] / [time]", "rad/s", "deg/h", core=False, time="turn"),
)

TERM_IDS: tuple[str, ...] = tuple(t.id for t in TERMS)
TERM_BY_ID: dict[str, Term] = {t.id: t for t in TERMS}
N_TERMS = len(TERMS)
CORE_TERM_IDS: tuple[str, ...] = tuple(t.id for t in TERMS if t.core)
"""The paper's 11 primary errors, in table order."""
GROUPS: tuple[str, ...] = tuple(dict.fromkeys(t.group for t in TERMS))
"""The term groups in table order (``gyro``, ``accel``, ``indexing``): the headings of every
report's tables, read from :data:`TERMS` and nowhere else."""

GROUP_NOUNS: dict[str, str] = {"gyro": "gyro", "accel": "accelerometer", "indexing": "turntable"}
"""Each group's noun in the English of the exports and remarks ("the turntable's indexing
angle error"); the reports' headings are translated messages (``gyroreq.report.i18n``)."""


def groups_in(groups: Iterable[str]) -> tuple[str, ...]:
    """The distinct ``groups`` in table order (:data:`GROUPS`), any group the table does not
    know after them in the order met: a table drawn group by group shows every one it gets."""
    present = list(dict.fromkeys(groups))
    return (*(g for g in GROUPS if g in present), *(g for g in present if g not in GROUPS))


def term_index(term_id: str) -> int:
    """Position of ``term_id`` in :data:`TERMS` (the table order)."""
    return TERM_IDS.index(term_id)


def function_name(term_id: str) -> str:
    """A term's sensitivity function name in each model: ``gyro.scale_factor`` → ``gyro_scale_factor``."""
    return term_id.replace(".", "_")
