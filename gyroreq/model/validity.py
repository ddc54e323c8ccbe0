"""Where first order stops: the modelled estimator evaluated exactly beside its linearisation.

For each term, at the case (attitude, heading, branch) where its first-order effect
is largest, the error is applied at its stated value with the worst signs (the
component weights of :func:`gyroreq.model.strict.component_weights`, whose
first-order effect is exactly the term's figure), and the noise-free estimator of
:mod:`gyroreq.model.alignment` is evaluated on the perturbed mean outputs. The total is
checked on the reading the requirement combines by: ``rss`` (the σ reading's total, the
population's kσ) by the population of units (:func:`population`: every per-axis component
an independent draw of its declared distribution), ``sum`` by all terms together at the case
where their worst-sign linear sum is largest.

Four outcomes (docs/model.md, "Validity"):

* ``impossible``: a term alone at its stated value (for ``sum`` also the worst-sign total)
  moves the horizontal-rate reading by |δω_h| ≥ W = Ω cos φ (a gyro bias of the order of W,
  for instance). The estimated horizontal rate may then point anywhere.
* ``gyrocompassing_impossible``: more than :data:`IMPOSSIBLE_FRACTION_LIMIT` (1 %) of the
  population of units have a horizontal-rate error that leaves their azimuth undetermined
  (:func:`horizontal_rate_error` ≥ W): no azimuth error figure describes such a population.
* ``first_order_invalid``: the exact and the first-order error differ by more than
  :data:`RELATIVE_LIMIT` (10 %) for a term or for the total (``rss``: population RMS;
  ``sum``: the worst-sign total, which must also stay within :data:`TOTAL_LIMIT`, 5°).
* ``valid`` otherwise.

Pure functions of SI floats and arrays; no units, no I/O.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import lru_cache
from statistics import NormalDist
from typing import Literal

import numpy as np

from gyroreq.model import alignment, strict
from gyroreq.model.dwells import demodulation
from gyroreq.model.operating_point import ModelOptions, OperatingPoint, estimator
from gyroreq.model.total_distribution import erfc
from gyroreq.terms import TERM_BY_ID, TERM_IDS

Status = Literal["valid", "first_order_invalid", "gyrocompassing_impossible", "impossible"]
IMPOSSIBLE_STATUSES: tuple[Status, ...] = ("impossible", "gyrocompassing_impossible")
"""The statuses under which no azimuth error is given and no requirement is met."""
Distribution = Literal["normal", "uniform", "triangular"]
Combine = Literal["rss", "sum"]

RELATIVE_LIMIT = 0.10
"""|exact/first-order − 1| above which first order is declared invalid."""

EXACT_ZERO = 1e-12
"""An exact error (rad) at or below this agrees with a first order that cancels to 0: the
exact estimator adds and subtracts the dwells' outputs, which leaves rounding of ~1e-16·W/W."""

TOTAL_LIMIT = math.radians(5.0)
"""A worst-sign total beyond 5° is outside the small-angle domain whatever its ratio says."""

IMPOSSIBLE_FRACTION_LIMIT = 0.01
"""The fraction of units with an undetermined azimuth above which gyrocompassing is impossible
for the population (status ``gyrocompassing_impossible``)."""

POPULATION_UNITS = 2**14
"""Units drawn for the population RMS of the exact estimator (:func:`population_rms`)."""
POPULATION_SEED = 20_170_101
"""Their fixed seed: the check gives the same figures on every run."""

ANGLE_NODES = 256
"""Nodes of the trapezoidal rule over the polar angle of the impossible fraction."""
SEARCH_NODES = 64
"""The same when only searching the case where the fraction is largest."""
SHIFT_NODES = 128
"""Points of the low-discrepancy rule over the shifts (uniform, triangular and accelerometer
components), per rotation."""
ROTATIONS = 8
"""Random rotations of that rule (Cranley–Patterson, fixed seed :data:`POPULATION_SEED`): the
spread of their estimates gives the integration's standard error."""
CORE_FLOOR = 1e-3
"""A floor on the normal core's standard deviation, × W (keeps a degenerate core invertible;
it moves the fraction by the order of its square, 10⁻⁶)."""
NEGLIGIBLE_SHARE = 1e-4
"""A uniform or triangular component below this share of the reading's variance is taken as
normal of the same variance."""

VARIANCE: dict[Distribution, float] = {"normal": 1.0, "uniform": 1.0 / 3.0, "triangular": 1.0 / 6.0}
"""Variance of each unit variable: N(0, 1); U(−1, 1); the difference of two U(0, 1) (a pulse
count's error, in pulses)."""


@dataclass(frozen=True)
class TermCheck:
    """One term at its stated value: first-order and exact azimuth error (rad).

    ``exact`` is None where the estimator is undefined (``impossible``);
    ``horizontal_rate_error`` is |δω_h| (rad/s) of the perturbation, to compare with W.
    """

    id: str
    first_order: float
    exact: float | None
    horizontal_rate_error: float

    @property
    def agrees(self) -> bool:
        """Exact and first order within :data:`RELATIVE_LIMIT` (both zero also agree)."""
        if self.first_order == 0:
            return self.exact is not None and abs(self.exact) <= EXACT_ZERO
        ratio = self.ratio
        return ratio is not None and abs(ratio - 1.0) <= RELATIVE_LIMIT

    @property
    def ratio(self) -> float | None:
        """exact / first order (None where either is undefined or zero)."""
        if self.exact is None or self.first_order == 0:
            return None
        return self.exact / self.first_order


@dataclass(frozen=True)
class Population:
    """The population of units (docs/model.md, "Validity"): every per-axis component of every
    given term an independent draw of its distribution (a kσ value: normal of σ = value/k; a
    bound ±a: uniform; a pulse value: the count's error, triangular over ±1 pulse).

    ``impossible_fraction``: the share of units whose horizontal-rate error leaves the azimuth
    undetermined (:func:`horizontal_rate_error` ≥ W), at ``fraction_case``, the case where it is largest,
    with ``fraction_error`` the error of its integration over the shifts
    (:func:`impossible_fraction`).
    ``rms_first_order`` (rad): the first-order RMS azimuth error of all terms together at
    ``case``, the case where it is largest (the σ reading's RSS at one case, 1σ);
    ``rms_exact`` (rad) the exact estimator's RMS there, ``ratio`` exact/first order from
    :data:`POPULATION_UNITS` units with its sampling standard error ``ratio_standard_error``
    (:func:`population_rms`).
    """

    impossible_fraction: float
    fraction_case: strict.Case | None
    rms_first_order: float
    rms_exact: float | None
    ratio: float | None
    ratio_standard_error: float
    case: strict.Case | None
    units: int
    fraction_error: float = 0.0

    @property
    def agrees(self) -> bool:
        """Population RMS exact and first order within :data:`RELATIVE_LIMIT` (no terms: agree)."""
        if self.rms_first_order == 0:
            return True
        return self.ratio is not None and abs(self.ratio - 1.0) <= RELATIVE_LIMIT


NO_POPULATION = Population(0.0, None, 0.0, 0.0, None, 0.0, None, 0)
"""The population without any error term: every unit exact."""


@dataclass(frozen=True)
class Validity:
    """The validity of a budget: status, the per-term checks, the worst-sign total and the
    population; ``combine`` says which of the two totals the status was judged on."""

    status: Status
    horizontal_rate: float
    terms: dict[str, TermCheck]
    total: TermCheck
    algorithm: str
    population: Population = NO_POPULATION
    combine: Combine = "sum"

    @property
    def impossible(self) -> bool:
        """Whether gyrocompassing is impossible (at the stated values or for the population)."""
        return self.status in IMPOSSIBLE_STATUSES

    @property
    def impossible_fraction(self) -> float:
        """The share of units whose azimuth is undetermined (:class:`Population`)."""
        return self.population.impossible_fraction

    @property
    def impossible_fraction_limit(self) -> float:
        """:data:`IMPOSSIBLE_FRACTION_LIMIT`, for the documents (which do not import the model)."""
        return IMPOSSIBLE_FRACTION_LIMIT

    @property
    def impossible_terms(self) -> list[str]:
        """Terms whose own horizontal-rate error reaches W."""
        return [t.id for t in self.terms.values() if t.horizontal_rate_error >= self.horizontal_rate]

    @property
    def invalid_terms(self) -> list[str]:
        """Terms whose exact error differs from first order by more than 10 % (or undefined)."""
        return [t.id for t in self.terms.values() if not t.agrees]

    @property
    def total_agrees(self) -> bool:
        """The judged total holds to first order: ``rss`` the population RMS within 10 %;
        ``sum`` the worst-sign total within 10 % and within 5° (first order and exact)."""
        if self.combine == "rss":
            return self.population.agrees
        total = self.total
        return total.agrees and total.first_order <= TOTAL_LIMIT \
            and (total.exact is None or abs(total.exact) <= TOTAL_LIMIT)


def check(op: OperatingPoint, options: ModelOptions, values_si: np.ndarray, *,
          level: float = 1.0, uniform: Sequence[bool] | np.ndarray | None = None,
          combine: Combine = "rss") -> Validity:
    """Evaluate the modelled estimator exactly for each given term, for all together and
    for the population of units.

    ``values_si`` in TERMS order (0 = not given), at statistical level ``level`` (the
    requirement's k: the population's 1σ is value/k); ``uniform`` marks the terms given as a
    bound ±a (a uniform draw; value = a/√3·k, TERMS order); ``combine`` is the requirement's
    (``rss``: the total is judged on the population RMS; ``sum``: on the worst-sign total).
    The estimator is the one the sensitivities describe
    (:func:`~gyroreq.model.operating_point.estimator`): for ``form: paper`` the paper's
    arcsin-arccos, linearised by ``strict`` for the comparison (the paper's closed forms
    approximate that same linearisation).
    """
    algorithm = estimator(op, options)
    lin_options = replace(options, form="strict", algorithm=algorithm)
    case_list, lin = strict.evaluation(op, lin_options)
    values = np.asarray(values_si, dtype=float)
    rate0, force0 = lin.rate, lin.force
    truth = _true_azimuth(op, case_list)
    n_cases = len(case_list)
    dwelled = _dwelled(op)
    if dwelled:   # the exact estimator runs on the dwells: their truths (cases, P, 6)
        positions = range(op.procedure.positions)
        truths = np.stack([np.concatenate([lin.at_position(p).rate, lin.at_position(p).force], -1)
                           for p in positions], axis=1)
        total_shift = np.zeros((n_cases, op.procedure.positions, 6))
    else:
        truths = np.concatenate([rate0, force0], -1)
        total_shift = np.zeros((n_cases, 6))
    total_linear = np.zeros(n_cases)
    checks: dict[str, TermCheck] = {}
    for i, tid in enumerate(TERM_IDS):
        x = float(values[i])
        if x == 0.0:
            continue
        nature = TERM_BY_ID[tid].nature
        if dwelled:   # c from the dwells: what the turns cancel is then exactly 0
            by_dwell = strict.dwell_perturbation(lin, op, lin_options, tid)  # (cases, comps, P, 6)
            shares = np.stack([np.einsum("ckm,cm->ck", by_dwell[:, :, p], lin.dwell_gradient(p))
                               for p in positions], axis=-1)
            c = shares.sum(axis=-1)
            c = np.where(np.abs(c) <= strict.CANCELLED * np.abs(shares).sum(axis=-1), 0.0, c)
            weights = strict.component_weights(c, nature, lin_options)      # (cases, comps)
            shift = x * np.einsum("ck,ckpm->cpm", weights, by_dwell)
        else:
            perturbation = strict.perturbation(lin, op, lin_options, tid)    # (cases, comps, 6)
            c = np.einsum("ckm,cm->ck", perturbation, lin.gradient)
            weights = strict.component_weights(c, nature, lin_options)      # (cases, comps)
            shift = x * np.einsum("ck,ckm->cm", weights, perturbation)       # (cases, 6)
        linear = x * strict.combined(c, nature, lin_options)                 # (cases,)
        total_shift += shift
        total_linear += linear
        k = int(np.argmax(linear))
        checks[tid] = _evaluate(op, algorithm, case_list[k], truths[k], shift[k],
                                float(linear[k]), float(truth[k]), tid)
    k = int(np.argmax(total_linear)) if n_cases else 0
    total = _evaluate(op, algorithm, case_list[k], truths[k], total_shift[k],
                      float(total_linear[k]), float(truth[k]), "total")
    people = population(op, algorithm, lin_options, case_list, lin, values, level=level,
                        uniform=uniform)
    w_h = op.horizontal_earth_rate
    judged = [*checks.values(), total] if combine == "sum" else list(checks.values())
    result = Validity("valid", w_h, checks, total, algorithm, people, combine)
    status: Status
    if any(t.horizontal_rate_error >= w_h for t in judged):
        status = "impossible"
    elif people.impossible_fraction > IMPOSSIBLE_FRACTION_LIMIT:
        status = "gyrocompassing_impossible"
    elif not all(t.agrees for t in checks.values()) or not result.total_agrees:
        status = "first_order_invalid"
    else:
        status = "valid"
    return replace(result, status=status)


def _dwelled(op: OperatingPoint) -> bool:
    """A turned triad, or one gyro on a levelled table: the exact estimator is run on the dwell
    means (:func:`dwell_outcomes`)."""
    return op.procedure.indexed and (op.configuration == "three-axis"
                                     or strict.levelled_one_gyro(op))


def _evaluate(op: OperatingPoint, algorithm: str, case: strict.Case, outputs: np.ndarray,
              shift: np.ndarray, first_order: float, truth: float, term_id: str) -> TermCheck:
    """Run the estimator on the true outputs plus ``shift`` (δω̃, δf̃) at one case: (6,), or
    (P, 6) per dwell for a turned triad."""
    if _dwelled(op):
        return _evaluate_dwells(op, algorithm, case, outputs, shift, first_order, truth, term_id)
    rate, force = outputs[:3], outputs[3:]
    rate_e, force_e = rate + shift[:3], force + shift[3:]
    error = float(horizontal_rate_error(op, algorithm, case, rate, force, rate_e, force_e))
    if error >= op.horizontal_earth_rate:
        return TermCheck(term_id, first_order, None, error)
    estimate = float(_estimate(op, algorithm, case, rate_e, force_e, truth))
    return TermCheck(term_id, first_order, float(alignment.wrap_angle(np.asarray(estimate - truth))), error)


def _evaluate_dwells(op: OperatingPoint, algorithm: str, case: strict.Case, outputs: np.ndarray,
                     shift: np.ndarray, first_order: float, truth: float, term_id: str) -> TermCheck:
    """:func:`_evaluate` of a turned unit: the procedure's estimator on the dwell means
    (:func:`dwell_outcomes` of one shift)."""
    error, reading, undetermined = dwell_outcomes(op, algorithm, case, outputs, shift[None], truth)
    if undetermined[0]:
        return TermCheck(term_id, first_order, None, float(reading[0]))
    return TermCheck(term_id, first_order, float(error[0]), float(reading[0]))


def dwell_outcomes(op: OperatingPoint, algorithm: str, case: strict.Case, outputs: np.ndarray,
                   shifts: np.ndarray, truth: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The procedure's exact estimator on the dwell means ``outputs`` (P, 6) plus each of
    ``shifts`` (N, P, 6): (azimuth error (N,) rad, wrapped, |δω_h| (N,), undetermined (N,)).

    A triad: :func:`gyroreq.model.alignment.dwell_level_rate` (its table and vertical rate),
    |δω_h| the change of its horizontal part, and for arcsin-arccos an argument beyond ±W
    (the case's branch, else each unit's natural one) counts as reaching W. One gyro on a
    levelled table: the dwells' y readings demodulated (:func:`gyroreq.model.dwells.demodulation`),
    the accelerometer dwells averaged, :func:`gyroreq.model.alignment.azimuth_single_axis_levelled`;
    |δω_h| the change of the solved W cos e (sin A_y, cos A_y) (three or more directions), or
    W × the change of the arccos argument u_y/(W cos ê) (opposed; beyond ±1 it reaches W).
    Undetermined: |δω_h| ≥ W. docs/model.md, "Validity".
    """
    values = outputs[None] + shifts
    w_h = op.horizontal_earth_rate
    branch = case.branch if algorithm == "arcsin-arccos" else None
    if op.configuration == "single-axis":
        full = strict.indexed_full(op)
        d = demodulation(op.procedure, op.configuration)[:, :2, 1]         # (P, 2): u_x, u_y

        def arccos_argument(u: np.ndarray, force: np.ndarray) -> np.ndarray:
            cos_e = np.sqrt(1.0 - np.minimum(1.0, (force / op.gravity) ** 2))
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(cos_e > 0, u[..., 1] / (w_h * cos_e), np.inf)

        u0, u = outputs[:, 1] @ d, values[..., 1] @ d
        force0, force = np.mean(outputs[:, 4]), np.mean(values[..., 4], axis=-1)
        arg0, arg = arccos_argument(u0, force0), arccos_argument(u, force)
        reading = (np.hypot(*(u - u0).T) if full
                   else np.where(np.abs(arg) > 1.0, np.inf, w_h * np.abs(arg - arg0)))
        estimate = alignment.azimuth_single_axis_levelled(u, force, op.gravity, w_h, full,
                                                          east_half=truth >= 0)
    else:
        def level(v: np.ndarray) -> np.ndarray:
            return alignment.dwell_level_rate(v[..., :3], v[..., 3:], op.procedure.angles,
                                              op.gravity, op.vertical_earth_rate, algorithm,
                                              op.table, op.vertical_rate_source)

        true_level, est_level = level(outputs), level(values)
        reading = np.hypot(*(est_level[:, :2] - true_level[:2]).T)
        if algorithm == "atan2":
            estimate = alignment.azimuth_atan2(est_level)
        else:
            on_sin = (alignment.natural_branch(est_level) if branch is None
                      else np.full(len(values), branch == "asin"))
            argument = np.where(on_sin, -est_level[:, 1], est_level[:, 0])
            reading = np.where(np.abs(argument) > w_h, np.inf, reading)
            estimate = alignment.azimuth_from_level_rate(est_level, w_h, branch)
    error = alignment.wrap_angle(np.asarray(estimate) - truth)
    return error, reading, reading >= w_h


def horizontal_rate_error(op: OperatingPoint, algorithm: str, case: strict.Case, rate: np.ndarray,
                          force: np.ndarray, rate_e: np.ndarray, force_e: np.ndarray) -> np.ndarray:
    """|δω_h|: how far the estimator's horizontal Earth-rate reading moves (rad/s); ∞ where the
    estimate is undefined. Vectorised over leading axes of ``rate_e``, ``force_e``.

    The reading is :func:`horizontal_reading`; |δω_h| its change, true to estimated. The
    arcsin-arccos argument beyond ±1 (three-axis: the arcsin or arccos of the case's branch;
    one gyro: the arccos argument (ω_y + V sin e)/(W cos e)) counts as reaching W.
    """
    true = horizontal_reading(op, algorithm, rate, force)
    est = horizontal_reading(op, algorithm, rate_e, force_e)
    delta = est - true
    with np.errstate(invalid="ignore"):
        size = np.sqrt(np.sum(delta**2, -1))
    size = np.where(np.isfinite(size), size, math.inf)
    w_h = op.horizontal_earth_rate
    axis = _domain_axis(op, algorithm, case, true)
    if axis is not None:
        size = np.where(np.abs(est[..., axis]) > w_h, math.inf, size)
    return size


def horizontal_reading(op: OperatingPoint, algorithm: str, rate: np.ndarray,
                       force: np.ndarray) -> np.ndarray:
    """The estimator's reading of the horizontal Earth rate (rad/s, vectorised; last axis d).

    Three-axis: the level-frame (ω_x, ω_y) of :func:`~gyroreq.model.alignment.level_rate`
    (d = 2). One gyro turned to three or more directions: the solved (W cos A, W sin A)
    (d = 2). One gyro: W × the arccos argument (ω_y + V sin e)/(W cos e), sin e = −f_y/g
    (d = 1; ±∞ for an axis read as vertical).
    """
    rate = np.asarray(rate, dtype=float)
    force = np.asarray(force, dtype=float)
    if strict.indexed_full(op):
        return np.stack(alignment.indexed_level_rate(rate[..., :2], force[..., :2], op.gravity,
                                                     op.vertical_earth_rate), -1)
    if op.configuration == "single-axis":
        sin_e = np.clip(-force[..., 1] / op.gravity, -1.0, 1.0)
        cos_e = np.sqrt(1.0 - sin_e**2)
        numerator = rate[..., 1] + op.vertical_earth_rate * sin_e
        with np.errstate(divide="ignore", invalid="ignore"):
            arg = np.where(cos_e > 0, numerator / (op.horizontal_earth_rate * cos_e), math.inf)
        return (op.horizontal_earth_rate * arg)[..., None]
    return alignment.level_rate(rate, force, op.gravity, algorithm)[..., :2]


def _domain_axis(op: OperatingPoint, algorithm: str, case: strict.Case | None,
                 true_reading: np.ndarray) -> int | None:
    """The component of the reading whose magnitude beyond W leaves the estimator's domain:
    one gyro its only one; arcsin-arccos the arcsin's −ω_y or the arccos's ω_x (the case's
    branch, else the natural one); None for atan2."""
    if strict.indexed_full(op):
        return None
    if op.configuration == "single-axis":
        return 0
    if algorithm != "arcsin-arccos":
        return None
    branch = case.branch if case is not None else None
    if branch is None:
        branch = "asin" if bool(np.all(alignment.natural_branch(true_reading))) else "acos"
    return 1 if branch == "asin" else 0


def _estimate(op: OperatingPoint, algorithm: str, case: strict.Case, rate: np.ndarray,
              force: np.ndarray, truth: float) -> np.ndarray:
    """The estimator at ``case`` on mean outputs (vectorised over leading axes)."""
    if strict.indexed_full(op):
        return alignment.azimuth_single_axis_indexed(rate[..., :2], force[..., :2], op.gravity,
                                                     op.vertical_earth_rate)
    if op.configuration == "single-axis":
        return alignment.azimuth_single_axis(rate[..., 1], force[..., 1], op.gravity,
                                             op.horizontal_earth_rate, op.vertical_earth_rate,
                                             east_half=truth >= 0)
    branch = case.branch if algorithm == "arcsin-arccos" else None
    return alignment.azimuth_three_axis(rate, force, op.gravity, op.horizontal_earth_rate,
                                        branch, algorithm)


def _true_azimuth(op: OperatingPoint, case_list: Sequence[strict.Case]) -> np.ndarray:
    heading = np.array([c.heading for c in case_list])
    if op.configuration == "three-axis" or (strict.indexed_full(op)
                                            and not strict.levelled_one_gyro(op)):
        return heading
    return alignment.sensing_axis_azimuth(heading, np.array([c.pitch for c in case_list]),
                                          np.array([c.roll for c in case_list]))


# --- the population of units ----------------------------------------------------------

def population(op: OperatingPoint, algorithm: str, options: ModelOptions,
               case_list: Sequence[strict.Case], lin: strict.Linearization, values: np.ndarray, *,
               level: float = 1.0, uniform: Sequence[bool] | np.ndarray | None = None) -> Population:
    """The population of units at the cases of ``lin``: its impossible fraction and its RMS.

    Each per-axis component (and each independent time factor of a multi-position procedure,
    :func:`~gyroreq.model.strict.perturbation_factors`) of every given term is an independent
    unit variable u of :func:`distributions` times its perturbation of the mean outputs.
    The impossible fraction (:func:`impossible_fraction`) is taken at the case where it is
    largest, searched with the horizontal-rate error linearised and every component normal of
    its variance (:func:`_fraction`); the RMS is the exact estimator on
    :data:`POPULATION_UNITS` units (:func:`population_rms`). docs/model.md, "Validity".
    """
    if _dwelled(op):
        return _dwelled_population(op, algorithm, options, case_list, lin, values, level=level,
                                   uniform=uniform)
    vectors, kinds = components(op, options, lin, values, level=level, uniform=uniform)
    if vectors.shape[1] == 0 or not case_list:
        return NO_POPULATION
    variance = np.array([VARIANCE[k] for k in kinds])
    reading0 = horizontal_reading(op, algorithm, lin.rate, lin.force)                 # (c, d)
    spread = np.einsum("cdm,cnm->cnd", reading_jacobian(op, algorithm, lin.rate, lin.force),
                       vectors)                                                         # (c, n, d)
    axes = [_domain_axis(op, algorithm, case, reading0[i]) for i, case in enumerate(case_list)]
    covariance = np.einsum("cnd,n,cne->cde", spread, variance, spread)
    matched = _fraction(op.horizontal_earth_rate, covariance, None, reading0, axes, SEARCH_NODES)
    k = int(np.argmax(matched))
    fraction, fraction_error = impossible_fraction(op, algorithm, case_list[k], lin.rate[k],
                                                   lin.force[k], vectors[k], kinds)
    first = np.einsum("cnm,cm->cn", vectors, lin.gradient)
    j = int(np.argmax(np.einsum("cn,n->c", first**2, variance)))
    truth = float(_true_azimuth(op, [case_list[j]])[0])
    rms, ratio, error = population_rms(op, algorithm, case_list[j], lin.rate[j], lin.force[j],
                                       vectors[j], kinds, lin.gradient[j], truth)
    return Population(fraction, case_list[k], rms, None if ratio is None else ratio * rms, ratio,
                      error, case_list[j], POPULATION_UNITS, fraction_error)


def _dwelled_population(op: OperatingPoint, algorithm: str, options: ModelOptions,
                        case_list: Sequence[strict.Case], lin: strict.Linearization,
                        values: np.ndarray, *, level: float = 1.0,
                        uniform: Sequence[bool] | np.ndarray | None = None) -> Population:
    """:func:`population` of a turned unit whose estimator runs on the dwells: each unit
    variable's change of every dwell's mean outputs (:func:`dwell_components`), and at the case
    where the first-order variance is largest :data:`POPULATION_UNITS` units drawn and run
    through the exact estimator (:func:`dwell_outcomes`). The impossible fraction is the share
    of those units whose azimuth is undetermined (a Monte Carlo: binomial standard error
    √(f(1 − f)/N), or 1/N where none is), the RMS as :func:`population_rms`."""
    vectors, kinds = dwell_components(op, options, lin, values, level=level, uniform=uniform)
    if vectors.shape[1] == 0 or not case_list:
        return NO_POPULATION
    variance = np.array([VARIANCE[k] for k in kinds])
    shares = np.stack([np.einsum("cnm,cm->cn", vectors[:, :, p], lin.dwell_gradient(p))
                       for p in range(vectors.shape[2])], axis=-1)                 # (c, n, P)
    first = shares.sum(axis=-1)
    first = np.where(np.abs(first) <= strict.CANCELLED * np.abs(shares).sum(axis=-1), 0.0, first)
    j = int(np.argmax(np.einsum("cn,n->c", first**2, variance)))
    rms = float(np.sqrt(np.sum(variance * first[j] ** 2)))
    rng = np.random.default_rng(POPULATION_SEED)
    draws = np.stack([_draw(rng, k, POPULATION_UNITS) for k in kinds], -1)      # (N, n)
    outputs = np.stack([np.concatenate([lin.at_position(p).rate[j], lin.at_position(p).force[j]])
                        for p in range(vectors.shape[2])])                       # (P, 6)
    truth = float(_true_azimuth(op, [case_list[j]])[0])
    error, _, undetermined = dwell_outcomes(op, algorithm, case_list[j], outputs,
                                            np.einsum("Nn,npm->Npm", draws, vectors[j]), truth)
    fraction = float(np.mean(undetermined))
    fraction_error = math.sqrt(max(fraction * (1.0 - fraction), 1.0 / POPULATION_UNITS)
                               / POPULATION_UNITS)
    if rms == 0.0:
        return Population(fraction, case_list[j], 0.0, None, None, 0.0, case_list[j],
                          POPULATION_UNITS, fraction_error)
    ratio, ratio_error = _rms_ratio(error**2, (draws @ first[j]) ** 2, rms)
    return Population(fraction, case_list[j], rms, None if ratio is None else ratio * rms, ratio,
                      ratio_error, case_list[j], POPULATION_UNITS, fraction_error)


def dwell_components(op: OperatingPoint, options: ModelOptions, lin: strict.Linearization,
                     values: np.ndarray, *, level: float = 1.0,
                     uniform: Sequence[bool] | np.ndarray | None = None,
                     ) -> tuple[np.ndarray, list[Distribution]]:
    """:func:`components` per dwell: (cases, n, P, 6), each unit variable's change of every
    dwell's mean outputs (:func:`~gyroreq.model.strict.dwell_perturbation_factors`)."""
    blocks: list[np.ndarray] = []
    kinds: list[Distribution] = []
    for i, scale, kind in distributions(values, level, uniform):
        factors = strict.dwell_perturbation_factors(lin, op, options, TERM_IDS[i])  # (c, k, P, r, 6)
        cases, comps, dwells, r, _ = factors.shape
        block = scale * np.moveaxis(factors, 3, 2).reshape(cases, comps * r, dwells, 6)
        keep = np.any(block != 0.0, axis=(0, 2, 3))
        blocks.append(block[:, keep])
        kinds.extend([kind] * int(keep.sum()))
    if not blocks:
        return np.zeros((lin.cases, 0, lin.procedure.positions, 6)), []
    return np.concatenate(blocks, axis=1), kinds


def distributions(values: np.ndarray, level: float, uniform: Sequence[bool] | np.ndarray | None,
                  ) -> list[tuple[int, float, Distribution]]:
    """(TERMS index, scale, distribution) of each given term's unit variable.

    A value at the requirement's level k is 1σ = value/k: normal of that σ; a bound ±a (given
    as a/√3·k): uniform, scale a; a pulse value μ (held ×k like the others): the count's error,
    the difference of two uniform phases, triangular over ±μ (its SD μ/√6 is the σ reading's
    k_q, docs/model.md "Quantisation").
    """
    marks = np.zeros(len(TERM_IDS), dtype=bool) if uniform is None else np.asarray(uniform, dtype=bool)
    out: list[tuple[int, float, Distribution]] = []
    for i, tid in enumerate(TERM_IDS):
        x = float(values[i])
        if x == 0.0:
            continue
        one = x / level
        if TERM_BY_ID[tid].nature == "quantization":
            out.append((i, one, "triangular"))
        elif marks[i]:
            out.append((i, math.sqrt(3.0) * one, "uniform"))
        else:
            out.append((i, one, "normal"))
    return out


def components(op: OperatingPoint, options: ModelOptions, lin: strict.Linearization,
               values: np.ndarray, *, level: float = 1.0,
               uniform: Sequence[bool] | np.ndarray | None = None,
               ) -> tuple[np.ndarray, list[Distribution]]:
    """The population's unit variables: their changes of the mean outputs at every case,
    (cases, n, 6), each times its scale (:func:`distributions`), and their distributions.
    Components that change nothing at any case (a cancelled one) are left out."""
    blocks: list[np.ndarray] = []
    kinds: list[Distribution] = []
    for i, scale, kind in distributions(values, level, uniform):
        factors = strict.perturbation_factors(lin, op, options, TERM_IDS[i])        # (c, k, r, 6)
        block = scale * factors.reshape(factors.shape[0], -1, 6)
        keep = np.any(block != 0.0, axis=(0, 2))
        blocks.append(block[:, keep])
        kinds.extend([kind] * int(keep.sum()))
    if not blocks:
        return np.zeros((lin.cases, 0, 6)), []
    return np.concatenate(blocks, axis=1), kinds


def reading_jacobian(op: OperatingPoint, algorithm: str, rate: np.ndarray,
                     force: np.ndarray) -> np.ndarray:
    """∂(horizontal reading)/∂(ω̃, f̃) at the true outputs: (cases, d, 6) by central differences
    (exact for the rates, in which the reading is linear; O(h²) ≈ 10⁻⁸ for the forces)."""
    steps = np.array([op.horizontal_earth_rate] * 3 + [1e-4 * op.gravity] * 3)
    columns = []
    for m in range(6):
        bump = np.zeros(6)
        bump[m] = steps[m]
        up = horizontal_reading(op, algorithm, rate + bump[:3], force + bump[3:])
        down = horizontal_reading(op, algorithm, rate - bump[:3], force - bump[3:])
        columns.append((up - down) / (2.0 * steps[m]))
    return np.stack(columns, -1)


def impossible_fraction(op: OperatingPoint, algorithm: str, case: strict.Case, rate: np.ndarray,
                        force: np.ndarray, vectors: np.ndarray,
                        kinds: Sequence[Distribution]) -> tuple[float, float]:
    """P(azimuth undetermined) over the population at one case (``vectors`` (n, 6): each unit
    variable's change of the mean outputs ω̃, f̃; ``rate``, ``force`` the true ones).

    The reading (:func:`horizontal_reading`) is linear in ω̃ for a given f̃, e = A(f̃)·ω̃ + c(f̃).
    The normal components that change only rates make a normal core of covariance C_ω; every
    other component (the accelerometers', which move the levelling, and the uniform and
    triangular ones, each above :data:`NEGLIGIBLE_SHARE` of the reading's variance) is a
    shift, over :data:`SHIFT_NODES` points of a low-discrepancy sequence through its inverse
    distribution function. Given a shift, e is normal, of mean e(ω₀ + δω_s, f₀ + δf_s) and
    covariance A(f̃_s)·C_ω·A(f̃_s)ᵀ, both exact; the probability of the undetermined set is a
    closed form on each ray from the mean in its whitened coordinates (:func:`_fraction`),
    integrated over the polar angle by the trapezoidal rule (:data:`ANGLE_NODES`); one gyro
    (d = 1) is the normal tail of an interval. Components below the share join a normal of
    their linearised variance. Returns (fraction, its integration error): the standard error
    of the mean of the :data:`ROTATIONS` randomly rotated rules (0 without shifts; the
    quadrature over the angle is exact to ~10⁻⁴ relative). docs/model.md, "Validity".
    """
    w_h = op.horizontal_earth_rate
    rate = np.asarray(rate, dtype=float)
    force = np.asarray(force, dtype=float)
    reading0 = horizontal_reading(op, algorithm, rate, force)                         # (d,)
    axis = _domain_axis(op, algorithm, case, reading0)
    spread = vectors @ reading_jacobian(op, algorithm, rate[None], force[None])[0].T   # (n, d)
    variance = np.array([VARIANCE[k] for k in kinds])
    weight = variance * np.sum(spread**2, -1)
    total = float(weight.sum())
    if total == 0.0:
        return 0.0, 0.0
    core = np.all(vectors[:, 3:] == 0.0, axis=1) & np.array([k == "normal" for k in kinds])
    shifted = ~core & (weight > NEGLIGIBLE_SHARE * total)
    folded = ~core & ~shifted
    rate_cov = np.einsum("nm,n,nk->mk", vectors[core, :3], variance[core], vectors[core, :3])
    extra = np.einsum("nd,n,ne->de", spread[folded], variance[folded], spread[folded])
    if not shifted.any():
        gain = _rate_gain(op, algorithm, force[None])[0]                                   # (d, 3)
        covariance = gain @ rate_cov @ gain.T + extra
        return float(_fraction(w_h, covariance[None], None, reading0[None], [axis],
                               ANGLE_NODES)[0]), 0.0
    chosen = [k for k, s in zip(kinds, shifted, strict=True) if s]
    units = _unit_points(tuple(chosen))                                            # (R·S, m)
    delta = units @ vectors[shifted]                                                       # (s, 6)
    rate_s, force_s = rate + delta[:, :3], force + delta[:, 3:]
    gain = _rate_gain(op, algorithm, force_s)                                              # (s, d, 3)
    with np.errstate(invalid="ignore"):
        means = horizontal_reading(op, algorithm, rate_s, force_s) - reading0
        covariance = gain @ rate_cov @ np.swapaxes(gain, -1, -2) + extra
    finite = np.all(np.isfinite(means), -1) & np.all(np.isfinite(covariance), (-2, -1))
    out = np.ones(len(means))  # an axis read as vertical: no azimuth at all
    if finite.any():
        rows = np.repeat(reading0[None], int(finite.sum()), 0)
        out[finite] = _fraction(w_h, covariance[finite], means[finite], rows,
                                [axis] * int(finite.sum()), ANGLE_NODES)
    estimates = out.reshape(ROTATIONS, -1).mean(axis=1)
    return float(np.mean(estimates)), float(np.std(estimates, ddof=1)) / math.sqrt(ROTATIONS)


def _rate_gain(op: OperatingPoint, algorithm: str, force: np.ndarray) -> np.ndarray:
    """A(f̃) of e = A(f̃)·ω̃ + c(f̃): (..., d, 3), exact (the reading is linear in the rates)."""
    zero = np.zeros((*force.shape[:-1], 3))
    offset = horizontal_reading(op, algorithm, zero, force)
    with np.errstate(invalid="ignore"):  # an axis read as vertical: ∞ − ∞, left out by the caller
        return np.stack([horizontal_reading(op, algorithm, zero + np.eye(3)[j], force) - offset
                         for j in range(3)], -1)


@lru_cache(maxsize=64)
def _unit_points(kinds: tuple[Distribution, ...]) -> np.ndarray:
    """:data:`ROTATIONS` × :data:`SHIFT_NODES` points of the unit variables ``kinds``, rotation
    by rotation: the R_d sequence, rotated by a uniform vector mod 1, through their inverse
    distribution functions (normal: :meth:`statistics.NormalDist.inv_cdf`)."""
    base = _low_discrepancy(SHIFT_NODES, len(kinds))
    turns = np.random.default_rng(POPULATION_SEED).uniform(0.0, 1.0, (ROTATIONS, 1, len(kinds)))
    points = np.mod(base[None] + turns, 1.0).reshape(-1, len(kinds))
    points = np.clip(points, 1e-12, 1.0 - 1e-12)  # a normal's quantile is finite
    return np.stack([_inverse(kind, points[:, j]) for j, kind in enumerate(kinds)], -1)


def _fraction(w_h: float, covariance: np.ndarray, means: np.ndarray | None, reading0: np.ndarray,
              axes: Sequence[int | None], nodes: int) -> np.ndarray:
    """P(undetermined) of δ ~ N(μ, C) per row r: (r,).

    The determined set D is the disc |δ| < W, cut by the strip |e₀ + δ|_axis ≤ W where the
    estimator has a domain: convex. Two dimensions: in polar coordinates about μ of the
    whitened δ (C = L·Lᵀ, δ = μ + ρ·L·v, v = (cos φ, sin φ)) each ray meets D in one segment
    [ρ_in, ρ_out] (:func:`_segment`), so P(D) = (1/2π)∮ (e^{−ρ_in²/2} − e^{−ρ_out²/2}) dφ and
    P(undetermined) = (1/2π)∮ (1 − e^{−ρ_in²/2} + e^{−ρ_out²/2}) dφ, a bounded integrand
    (μ = 0: e^{−ρ_out²/2}, the Rayleigh tail for the disc), by the trapezoidal rule over
    ``nodes`` angles. One dimension: Q((μ − lo)/σ) + Q((hi − μ)/σ) for the interval (lo, hi)
    of δ that keeps the reading determined. A core below :data:`CORE_FLOOR`·W in SD is
    floored there.
    """
    rows = covariance.shape[0]
    mu = np.zeros((rows, covariance.shape[-1])) if means is None else means
    if covariance.shape[-1] == 1:
        sd = np.sqrt(np.maximum(covariance[:, 0, 0], (CORE_FLOOR * w_h) ** 2))
        e0 = reading0[:, 0]
        axis = np.array([a is not None for a in axes])
        low = np.where(axis, np.maximum(-w_h, -w_h - e0), -w_h)
        high = np.where(axis, np.minimum(w_h, w_h - e0), w_h)
        return _upper_tail((mu[:, 0] - low) / sd) + _upper_tail((high - mu[:, 0]) / sd)
    lam, vec = np.linalg.eigh(covariance)
    lam = np.maximum(lam, (CORE_FLOOR * w_h) ** 2)
    root = vec * np.sqrt(lam)[..., None, :]                                    # C = L·Lᵀ
    phi = 2.0 * math.pi * np.arange(nodes) / nodes
    v = np.stack([np.cos(phi), np.sin(phi)], -1)                                # (n, 2)
    directions = np.matmul(v[None], np.swapaxes(root, -1, -2))                  # (r, n, 2): L·v
    enter, leave = _segment(w_h, mu, reading0, axes, directions)
    outside = np.where(enter < leave, -np.expm1(-0.5 * enter**2) + np.exp(-0.5 * leave**2), 1.0)
    return np.mean(outside, axis=1)


def _segment(w_h: float, mu: np.ndarray, reading0: np.ndarray, axes: Sequence[int | None],
             directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """[ρ_in, ρ_out] of the rays μ + ρ·d (ρ ≥ 0; ``directions`` d (r, n, 2), ``mu`` (r, 2))
    within the determined set: the disc |δ| < W (a quadratic in ρ), cut by the strip
    −W ≤ e₀ + δ ≤ W of component ``axes[r]`` (linear). ρ_in ≥ ρ_out: the ray misses it."""
    m = mu[:, None, :]
    a = np.sum(directions**2, -1)
    b = np.sum(m * directions, -1)
    c = np.sum(m**2, -1) - w_h**2
    disc = b**2 - a * c
    root = np.sqrt(np.maximum(disc, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        enter = np.where(disc > 0, (-b - root) / a, math.inf)
        leave = np.where(disc > 0, (-b + root) / a, -math.inf)
    axis = np.array([-1 if x is None else x for x in axes])
    if np.any(axis >= 0):
        pick = np.maximum(axis, 0)
        dc = np.take_along_axis(directions, pick[:, None, None], axis=2)[..., 0]        # (r, n)
        start = (np.take_along_axis(reading0, pick[:, None], axis=1)
                 + np.take_along_axis(mu, pick[:, None], axis=1))                       # (r, 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            low, high = (-w_h - start) / dc, (w_h - start) / dc
        inside = np.abs(start) <= w_h              # a ray along the strip stays in or out of it
        first = np.where(dc != 0, np.minimum(low, high), np.where(inside, -math.inf, math.inf))
        last = np.where(dc != 0, np.maximum(low, high), np.where(inside, math.inf, -math.inf))
        strip = axis[:, None] >= 0
        enter = np.where(strip, np.maximum(enter, first), enter)
        leave = np.where(strip, np.minimum(leave, last), leave)
    return np.maximum(enter, 0.0), leave


def population_rms(op: OperatingPoint, algorithm: str, case: strict.Case, rate: np.ndarray,
                   force: np.ndarray, vectors: np.ndarray, kinds: Sequence[Distribution],
                   gradient: np.ndarray, truth: float) -> tuple[float, float | None, float]:
    """(first-order RMS, exact/first-order RMS ratio, its standard error) at one case (rad).

    First order: σ_l = √Σ_j Var(u_j)·(G·v_j)², exact. Exact: :data:`POPULATION_UNITS` units
    drawn with :data:`POPULATION_SEED` (``vectors`` (n, 6) their changes of the mean outputs),
    the estimator's error e wrapped to (−π, π] (units with an undetermined azimuth included,
    with the angle the estimator returns). The mean square of e is estimated with the
    first-order errors l of the same units as control variate,
    ē² = mean(e²) − β·(mean(l²) − σ_l²), β = cov(e², l²)/var(l²), whose standard error is
    SD(e² − β·l²)/√N; the ratio √ē²/σ_l carries half its relative error. Where first order
    holds e ≈ l and the error is tiny; for a population with many undetermined azimuths β
    falls towards 0 and ē² is the plain mean.
    """
    variance = np.array([VARIANCE[k] for k in kinds])
    linear = vectors @ gradient
    rms = float(np.sqrt(np.sum(variance * linear**2)))
    if rms == 0.0:
        return 0.0, None, 0.0
    rng = np.random.default_rng(POPULATION_SEED)
    draws = np.stack([_draw(rng, k, POPULATION_UNITS) for k in kinds], -1)      # (N, n)
    delta = draws @ vectors                                                      # (N, 6)
    estimate = _estimate(op, algorithm, case, rate + delta[:, :3], force + delta[:, 3:], truth)
    e2 = alignment.wrap_angle(np.asarray(estimate) - truth) ** 2
    ratio, error = _rms_ratio(e2, (delta @ gradient) ** 2, rms)
    return rms, ratio, error


def _rms_ratio(e2: np.ndarray, l2: np.ndarray, rms: float) -> tuple[float | None, float]:
    """(exact/first-order RMS ratio, its standard error) from the units' squared exact errors
    ``e2`` and squared first-order errors ``l2`` (control variate, of known mean rms²; see
    :func:`population_rms`)."""
    spread = float(np.var(l2))
    beta = float(np.mean((e2 - e2.mean()) * (l2 - l2.mean()))) / spread if spread > 0 else 0.0
    mean_square = float(np.mean(e2)) - beta * (float(np.mean(l2)) - rms**2)
    if mean_square <= 0.0:
        return None, 0.0
    error = float(np.std(e2 - beta * l2)) / math.sqrt(len(e2))
    ratio = math.sqrt(mean_square) / rms
    return ratio, 0.5 * ratio * error / mean_square


def _draw(rng: np.random.Generator, kind: Distribution, n: int) -> np.ndarray:
    if kind == "normal":
        return rng.standard_normal(n)
    if kind == "uniform":
        return rng.uniform(-1.0, 1.0, n)
    return rng.uniform(0.0, 1.0, n) - rng.uniform(0.0, 1.0, n)


def _inverse(kind: Distribution, t: np.ndarray) -> np.ndarray:
    """The unit variable of ``kind`` at probabilities ``t`` ∈ (0, 1)."""
    if kind == "uniform":
        return 2.0 * t - 1.0
    if kind == "triangular":
        return np.where(t < 0.5, np.sqrt(2.0 * t) - 1.0, 1.0 - np.sqrt(2.0 * (1.0 - t)))
    quantile = NormalDist().inv_cdf
    return np.array([quantile(float(x)) for x in t])


def _low_discrepancy(n: int, dims: int) -> np.ndarray:
    """n points of the R_d sequence in [0, 1)^dims: frac(½ + i·α), α_j = g^−j, g the root of
    x^(d+1) = x + 1 (Roberts' generalised golden ratio), i = 1..n."""
    g = 2.0
    for _ in range(64):
        g = (1.0 + g) ** (1.0 / (dims + 1))
    alpha = g ** -np.arange(1, dims + 1)
    return np.mod(0.5 + np.arange(1, n + 1)[:, None] * alpha[None, :], 1.0)


def _upper_tail(x: np.ndarray) -> np.ndarray:
    """Q(x) = P(Z > x) = ½·erfc(x/√2) for a standard normal Z, vectorised
    (:func:`gyroreq.model.total_distribution.erfc`)."""
    return 0.5 * erfc(np.asarray(x, dtype=float) / math.sqrt(2.0))
