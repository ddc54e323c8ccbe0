"""How datasheets state the 11 errors, and how each way converts to the model's term.

Pure data and arithmetic (no I/O, no units library): the datasheet loader and the
JSON Schema both read these tables, so a new convention is one row here.

What the model's terms mean (docs/model.md), and therefore what a datasheet value is
converted *to*:

``*.bias_repeatability``
    the run-to-run (turn-on to turn-on) bias: constant within one alignment, different
    at every turn-on. In-run stability figures ("bias instability") are **not** this
    term; a datasheet that gives only them leaves it unassessed.
``*.in_run_bias``
    δω, the 1σ change of the bias *within* one run; the model weights it by the spec's
    in-run law (``ramp``, the default: a linear drift 0 → δω over T, mean δω/2; a rate
    random walk figure K is its own term, ``gyro.rate_random_walk``). From a datasheet we take
    δω = B, the bias-instability (flicker) coefficient of IEEE Std 952/1293 Annex C.
    Assumption: T lies on the flat floor of the Allan curve, where the bias wanders
    by about B (a flicker process's Allan deviation there is 0.6643·B); a much shorter
    or longer T than the floor's τ makes this optimistic or pessimistic.
``*.quantization``
    μ, q: the weight of one output pulse (docs/model.md, "Quantisation"). An Allan plot's
    quantisation-noise coefficient Q (σ = √3·Q/τ) is not μ: for a pulse counter whose
    rounding error is uniform over one pulse, Q = μ/√12, so μ = √12·Q (kind ``allan_q``).
``gyro.random_walk``
    N, the angle-random-walk coefficient (rad/√s), numerically equal to the
    *two-sided* white rate-noise density in rad/s/√Hz (docs/model.md, "Units").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

ALLAN_FLICKER_FACTOR = math.sqrt(2.0 * math.log(2.0) / math.pi)
"""0.6643: the Allan deviation floor of flicker (bias-instability) noise is 0.6643·B."""

ALLAN_Q_TO_PULSE = math.sqrt(12.0)
"""3.464: a pulse of weight μ rounds uniformly over ±μ/2, variance μ²/12, so Q = μ/√12."""

ONE_SIDED_TO_TWO_SIDED = 1.0 / math.sqrt(2.0)
"""A one-sided amplitude density (spectrum analyser) is √2 × the two-sided one."""


@dataclass(frozen=True)
class Convention:
    """One way a datasheet states a term: its factor to the model's term and what it is."""

    kind: str
    factor: float
    meaning: str
    needs: tuple[str, ...] = ()
    """Extra keys the datasheet value must carry (e.g. ``tau`` for a τ-average σ)."""


_BIAS_REPEATABILITY = (
    Convention("repeatability", 1.0,
               "run-to-run (turn-on to turn-on) bias repeatability: the model's term itself"),
    Convention("unqualified", 1.0,
               "a bias figure the datasheet does not qualify as run-to-run or in-run; "
               "assessed as the run-to-run bias, the term static gyrocompassing is most "
               "sensitive to (stated as an assumption in the comparison)"),
)
_IN_RUN = (
    Convention("allan_minimum", 1.0 / ALLAN_FLICKER_FACTOR,
               "minimum of the Allan deviation curve (most datasheets' 'bias instability'); "
               "B = σ_min / 0.6643 = 1.505 σ_min"),
    Convention("ieee_b", 1.0,
               "the IEEE Std 952 bias-instability coefficient B itself"),
    Convention("average_std", 1.0,
               "standard deviation of τ-second averages over a run (tau required); taken "
               "as the 1σ in-run bias change δω directly", needs=("tau",)),
)
_NOISE = (
    Convention("angle_random_walk", 1.0,
               "angle-random-walk coefficient N (e.g. deg/√h; the Allan deviation's −½ slope "
               "read at τ = 1 in the unit's time): the model's term itself"),
    Convention("density_two_sided", 1.0,
               "two-sided white rate-noise density (e.g. deg/s/√Hz): equal to N"),
    Convention("density_one_sided", ONE_SIDED_TO_TWO_SIDED,
               "one-sided rate-noise density (a spectrum analyser's): × 1/√2 to N"),
)

_QUANTIZATION = (
    Convention("pulse_value", 1.0,
               "the weight of one output pulse (angle or velocity increment): the model's "
               "term itself"),
    Convention("allan_q", ALLAN_Q_TO_PULSE,
               "the Allan quantisation-noise coefficient Q (σ = √3·Q/τ, IEEE Std 952 Annex C) "
               "of a pulse output: μ = √12·Q = 3.464 Q (assumes the noise is the pulse "
               "rounding, uniform over one pulse)"),
)

CONVENTIONS: dict[str, dict[str, Convention]] = {
    "gyro.bias_repeatability": {c.kind: c for c in _BIAS_REPEATABILITY},
    "accel.bias_repeatability": {c.kind: c for c in _BIAS_REPEATABILITY},
    "gyro.in_run_bias": {c.kind: c for c in _IN_RUN},
    "accel.in_run_bias": {c.kind: c for c in _IN_RUN},
    "gyro.random_walk": {c.kind: c for c in _NOISE},
    "gyro.quantization": {c.kind: c for c in _QUANTIZATION},
    "accel.quantization": {c.kind: c for c in _QUANTIZATION},
}
"""Per term id: the datasheet kinds it may be given as. Terms not listed take no kind."""

DEFAULT_KIND: dict[str, str] = {
    "gyro.bias_repeatability": "repeatability",
    "accel.bias_repeatability": "repeatability",
    "gyro.quantization": "pulse_value",
    "accel.quantization": "pulse_value",
}
"""The kind assumed when none is given; terms with a table but no default require one."""

NUMERIC_LEVELS: tuple[int | str, ...] = (1, 2, 3, "bound")
"""Statistical levels gyroreq computes with (k·σ, or a uniform bound ±a = √3·σ)."""

DECLARED_LEVELS: tuple[str, ...] = ("max", "typ", "unstated")
"""Levels a datasheet may state that have no statistical meaning of their own: each
needs a mapping to a numeric level declared in the datasheet (``sigma_map``)."""

LEVELS: tuple[int | str, ...] = NUMERIC_LEVELS + DECLARED_LEVELS


def kind_required(term_id: str) -> bool:
    """Whether a datasheet must say which kind of value it gives for ``term_id``."""
    return term_id in CONVENTIONS and term_id not in DEFAULT_KIND


def convention(term_id: str, kind: str | None) -> Convention | None:
    """The convention of ``kind`` for ``term_id`` (its default when ``kind`` is None).

    ``None`` for a term without kinds. Raises ``KeyError`` for a kind the term lacks.
    """
    table = CONVENTIONS.get(term_id)
    if table is None:
        if kind is not None:
            raise KeyError(kind)
        return None
    return table[kind if kind is not None else DEFAULT_KIND[term_id]]
