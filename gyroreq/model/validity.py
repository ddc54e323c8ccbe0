"""Where first order stops: the modelled estimator evaluated exactly beside its linearisation.

For each term, at the case (attitude, heading, branch) where its first-order effect
is largest, the error is applied at its stated value with the worst signs (the
component weights of :func:`gyroreq.model.strict.component_weights`, whose
first-order effect is exactly the term's figure), and the noise-free estimator of
:mod:`gyroreq.model.alignment` is evaluated on the perturbed mean outputs. The same
is done for all terms together at the case where their linear sum is largest.

Three outcomes (docs/model.md, "Validity"):

* ``impossible``: the horizontal-rate error reaches the horizontal Earth rate
  W = Ω cos φ (|δω_h| ≥ W; a gyro bias of the order of W, for instance). The
  estimated horizontal rate may then point anywhere: no azimuth error means anything.
* ``first_order_invalid``: the exact and the first-order error differ by more than
  :data:`RELATIVE_LIMIT` (10 %) for a term or the total, or the total exceeds
  :data:`TOTAL_LIMIT` (5°).
* ``valid`` otherwise.

Pure functions of SI floats and arrays; no units, no I/O.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from gyroreq.model import alignment, strict
from gyroreq.model.dwells import demodulation
from gyroreq.model.operating_point import ModelOptions, OperatingPoint, estimator
from gyroreq.terms import TERM_BY_ID, TERM_IDS

Status = Literal["valid", "first_order_invalid", "impossible"]

RELATIVE_LIMIT = 0.10
"""|exact/first-order − 1| above which first order is declared invalid."""

EXACT_ZERO = 1e-12
"""An exact error (rad) at or below this agrees with a first order that cancels to 0: the
exact estimator adds and subtracts the dwells' outputs, which leaves rounding of ~1e-16·W/W."""

TOTAL_LIMIT = math.radians(5.0)
"""A total beyond 5° is outside the small-angle domain whatever the ratio says."""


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
class Validity:
    """The validity of a budget: status, the per-term checks and the worst-sign total."""

    status: Status
    horizontal_rate: float
    terms: dict[str, TermCheck]
    total: TermCheck
    algorithm: str

    @property
    def impossible_terms(self) -> list[str]:
        """Terms whose own horizontal-rate error reaches W."""
        return [t.id for t in self.terms.values() if t.horizontal_rate_error >= self.horizontal_rate]

    @property
    def invalid_terms(self) -> list[str]:
        """Terms whose exact error differs from first order by more than 10 % (or undefined)."""
        return [t.id for t in self.terms.values() if not t.agrees]


def check(op: OperatingPoint, options: ModelOptions, values_si: np.ndarray) -> Validity:
    """Evaluate the modelled estimator exactly for each given term and for all together.

    ``values_si`` in TERMS order (0 = not given). The estimator is the one the
    sensitivities describe (:func:`~gyroreq.model.operating_point.estimator`): for
    ``form: paper`` the paper's arcsin-arccos, linearised by ``strict`` for the
    comparison (the paper's closed forms approximate that same linearisation).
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
    w_h = op.horizontal_earth_rate
    if any(t.horizontal_rate_error >= w_h for t in [*checks.values(), total]):
        status: Status = "impossible"
    elif not all(t.agrees for t in [*checks.values(), total]) or total.first_order > TOTAL_LIMIT \
            or (total.exact is not None and abs(total.exact) > TOTAL_LIMIT):
        status = "first_order_invalid"
    else:
        status = "valid"
    return Validity(status, w_h, checks, total, algorithm)


def _dwelled(op: OperatingPoint) -> bool:
    """A turned triad, or one gyro on a levelled table: the exact estimator is run on the dwell
    means (:func:`gyroreq.model.alignment.azimuth_from_dwells`, or :func:`_one_gyro_dwells`)."""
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
    error = horizontal_rate_error(op, algorithm, case, rate, force, rate_e, force_e)
    if error >= op.horizontal_earth_rate:
        return TermCheck(term_id, first_order, None, error)
    estimate = _estimate(op, algorithm, case, rate_e, force_e, truth)
    return TermCheck(term_id, first_order, float(alignment.wrap_angle(np.asarray(estimate - truth))), error)


def _evaluate_dwells(op: OperatingPoint, algorithm: str, case: strict.Case, outputs: np.ndarray,
                     shift: np.ndarray, first_order: float, truth: float, term_id: str) -> TermCheck:
    """:func:`_evaluate` of a turned triad: the procedure's estimator on the dwell means."""
    if op.configuration == "single-axis":
        return _one_gyro_dwells(op, outputs, shift, first_order, truth, term_id)

    def level(values: np.ndarray) -> np.ndarray:
        return alignment.dwell_level_rate(values[:, :3], values[:, 3:], op.procedure.angles,
                                          op.gravity, op.vertical_earth_rate, algorithm, op.table,
                                          op.vertical_rate_source)

    true_level, est_level = level(outputs), level(outputs + shift)
    w_h = op.horizontal_earth_rate
    error = float(np.hypot(*(est_level[:2] - true_level[:2])))
    branch = case.branch if algorithm == "arcsin-arccos" else None
    if algorithm == "arcsin-arccos":
        chosen = branch or ("asin" if bool(alignment.natural_branch(est_level)) else "acos")
        if abs(float(-est_level[1] if chosen == "asin" else est_level[0])) > w_h:
            error = math.inf
    if error >= w_h:
        return TermCheck(term_id, first_order, None, error)
    if algorithm == "atan2":
        estimate = alignment.azimuth_atan2(est_level)
    else:
        estimate = alignment.azimuth_from_level_rate(est_level, w_h, branch)
    return TermCheck(term_id, first_order, float(alignment.wrap_angle(np.asarray(estimate - truth))),
                     error)


def _one_gyro_dwells(op: OperatingPoint, outputs: np.ndarray, shift: np.ndarray,
                     first_order: float, truth: float, term_id: str) -> TermCheck:
    """:func:`_evaluate` of one gyro on a levelled table: the dwells' y readings demodulated
    (:func:`gyroreq.model.dwells.demodulation`), the accelerometer dwells averaged, and
    :func:`gyroreq.model.alignment.azimuth_single_axis_levelled`. |δω_h|: the change of the
    solved W cos e (sin A_y, cos A_y) (three or more directions), or W × the change of the
    arccos argument u_y/(W cos ê) (opposed; beyond ±1 it reaches W)."""
    full = strict.indexed_full(op)
    d = demodulation(op.procedure, op.configuration)[:, :2, 1]             # (P, 2): u_x, u_y
    w_h = op.horizontal_earth_rate

    def reading(values: np.ndarray) -> tuple[np.ndarray, float, float]:
        """(u_x, u_y), f̄_y and the opposed estimator's arccos argument u_y/(W cos ê)."""
        u, force = values[:, 1] @ d, float(np.mean(values[:, 4]))
        cos_e = math.sqrt(1.0 - min(1.0, (force / op.gravity) ** 2))
        return u, force, (math.inf if cos_e == 0.0 else float(u[1]) / (w_h * cos_e))

    (u0, _, arg0), (u1, f1, arg1) = reading(outputs), reading(outputs + shift)
    error = (float(np.hypot(*(u1 - u0))) if full
             else math.inf if abs(arg1) > 1.0 else w_h * abs(arg1 - arg0))
    if error >= w_h:
        return TermCheck(term_id, first_order, None, error)
    estimate = alignment.azimuth_single_axis_levelled(u1, np.asarray(f1), op.gravity, w_h, full,
                                                      east_half=truth >= 0)
    return TermCheck(term_id, first_order, float(alignment.wrap_angle(np.asarray(estimate - truth))),
                     error)


def horizontal_rate_error(op: OperatingPoint, algorithm: str, case: strict.Case, rate: np.ndarray,
                          force: np.ndarray, rate_e: np.ndarray, force_e: np.ndarray) -> float:
    """|δω_h|: how far the estimator's horizontal Earth-rate reading moves (rad/s).

    Three-axis: the horizontal part of the level-frame rate, estimated minus true; for
    arcsin-arccos an argument of its arcsin or arccos beyond ±W counts as reaching W.
    One gyro indexed to three or more directions: the change of the solved
    (W cos A, W sin A). Single-axis: W × the change of the arccos argument (ω_y + V sin e)/(W cos e); an
    argument beyond ±1 counts as reaching W.
    """
    if strict.indexed_full(op):
        true_cs = alignment.indexed_level_rate(rate[:2], force[:2], op.gravity, op.vertical_earth_rate)
        est_cs = alignment.indexed_level_rate(rate_e[:2], force_e[:2], op.gravity,
                                              op.vertical_earth_rate)
        return float(np.hypot(est_cs[0] - true_cs[0], est_cs[1] - true_cs[1]))
    if op.configuration == "single-axis":
        def argument(r: np.ndarray, f: np.ndarray) -> float:
            sin_e = float(np.clip(-f[1] / op.gravity, -1.0, 1.0))
            cos_e = math.sqrt(1.0 - sin_e**2)
            if cos_e == 0.0:  # the accelerometer reads the axis as vertical: no azimuth at all
                return math.inf
            return (float(r[1]) + op.vertical_earth_rate * sin_e) / (op.horizontal_earth_rate * cos_e)

        arg = argument(rate_e, force_e)
        if abs(arg) > 1.0:
            return math.inf
        return op.horizontal_earth_rate * abs(arg - argument(rate, force))
    true_level = alignment.level_rate(rate, force, op.gravity, algorithm)
    est_level = alignment.level_rate(rate_e, force_e, op.gravity, algorithm)
    if algorithm == "arcsin-arccos":
        # the paper's estimator fails earlier: its arcsin/arccos argument leaves [−1, 1]
        branch = case.branch or ("asin" if bool(alignment.natural_branch(est_level)) else "acos")
        argument = -est_level[1] if branch == "asin" else est_level[0]
        if abs(float(argument)) > op.horizontal_earth_rate:
            return math.inf
    return float(np.hypot(*(est_level[:2] - true_level[:2])))


def _estimate(op: OperatingPoint, algorithm: str, case: strict.Case, rate: np.ndarray,
              force: np.ndarray, truth: float) -> float:
    if strict.indexed_full(op):
        return float(alignment.azimuth_single_axis_indexed(rate[:2], force[:2], op.gravity,
                                                           op.vertical_earth_rate))
    if op.configuration == "single-axis":
        return float(alignment.azimuth_single_axis(rate[1], force[1], op.gravity,
                                                   op.horizontal_earth_rate, op.vertical_earth_rate,
                                                   east_half=truth >= 0))
    branch = case.branch if algorithm == "arcsin-arccos" else None
    return float(alignment.azimuth_three_axis(rate, force, op.gravity, op.horizontal_earth_rate,
                                              branch, algorithm))


def _true_azimuth(op: OperatingPoint, case_list: Sequence[strict.Case]) -> np.ndarray:
    heading = np.array([c.heading for c in case_list])
    if op.configuration == "three-axis" or (strict.indexed_full(op)
                                            and not strict.levelled_one_gyro(op)):
        return heading
    return alignment.sensing_axis_azimuth(heading, np.array([c.pitch for c in case_list]),
                                          np.array([c.roll for c in case_list]))
