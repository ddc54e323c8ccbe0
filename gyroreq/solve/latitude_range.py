"""Requirements over a latitude range, and requirements that scale with sec φ.

``site.latitude: [φ_lo, φ_hi]`` asks for tolerances that hold at every latitude of the
range (and, as always, at every heading); ``requirement.azimuth: 'X * sec(latitude)'``
lets the requirement grow as X/cos φ (the IMO/ISO gyrocompass form). Both become one
convex constraint per latitude of a grid, scenario k meeting T(φ_k):

    ‖(s_i(φ_k)·x_i)_i‖_q ≤ T(φ_k)   ⇔   ‖(s_i(φ_k)·T(φ_b)/T(φ_k)·x_i)_i‖_q ≤ T(φ_b),

solved together (:func:`gyroreq.solve.inverse.compute_allocation` with row scales). The
grid's adequacy is checked: the tolerances are evaluated on a grid ten times finer and,
where some latitude exceeds its requirement by more than 10⁻⁶, it is added and the problem
solved again. The budget is shown at the *binding* latitude: the one with the largest
total/requirement for the spec's sensors, else the allocation's binding one.
(docs/model.md, "The inverse problem".)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from gyroreq.inputs.allocation_spec import Scenario, parse_allocation
from gyroreq.inputs.spec import Spec
from gyroreq.model import sensitivities_over_latitude
from gyroreq.model.combination import combine_rss, combine_sum, contributions
from gyroreq.model.earth import normal_gravity
from gyroreq.solve.inverse import InverseResult, compute_allocation, scenario_sensitivities
from gyroreq.terms import TERM_IDS

GRID_STEP = math.radians(1.0)
"""The allocation's latitude grid."""
CHECK_STEP = math.radians(0.1)
"""The finer grid the tolerances are checked on."""
ADEQUACY = 1e-6
"""A latitude whose total exceeds its requirement by more than this fraction is added."""
MAX_ROUNDS = 8


@dataclass(frozen=True)
class RangeAllocation:
    """The allocation over a latitude range: its result at the binding latitude, and the check."""

    inverse: InverseResult
    spec: Spec
    """The spec at the binding latitude (its requirement there)."""
    latitudes: tuple[float, ...]
    """The grid the constraints were imposed on (rad)."""
    binding_latitude: float
    worst_ratio: float
    """max over the check grid of total/requirement at the tolerances (≤ 1 + 10⁻⁶)."""
    rounds: int


def spec_at(spec: Spec, latitude: float) -> Spec:
    """``spec`` evaluated at one latitude: normal gravity there (unless stated), and the
    requirement's value there."""
    gravity = spec.op.gravity if spec.gravity_given else normal_gravity(latitude)
    req = spec.requirement
    if req is not None:
        req = replace(req, azimuth=req.at_latitude(latitude))
    return replace(spec, op=spec.op.with_(latitude=latitude, gravity=gravity), requirement=req)


def _grid(low: float, high: float, step: float) -> np.ndarray:
    n = max(1, math.ceil((high - low) / step))
    return np.linspace(low, high, n + 1)


def _range(spec: Spec) -> tuple[float, float]:
    if spec.latitude_range is not None:
        return spec.latitude_range
    return spec.op.latitude, spec.op.latitude


def _key(latitude: float) -> float:
    """The latitude a sensitivity is evaluated and memoised at (grids that meet give the same
    latitude up to rounding)."""
    return round(float(latitude), 12)


class _Sensitivities:
    """s_i(φ) of the spec at each latitude asked (at :func:`_key`), each computed once: the
    latitudes asked together not yet known in one batch
    (:func:`gyroreq.model.sensitivities_over_latitude`, each with its own gravity)."""

    def __init__(self, spec: Spec) -> None:
        self.spec = spec
        self.cache: dict[float, np.ndarray] = {}

    def at(self, latitudes: Sequence[float] | np.ndarray) -> np.ndarray:
        """(len(latitudes), terms): the sensitivities at each latitude (rad)."""
        keys = [_key(p) for p in latitudes]
        missing = sorted({k for k in keys if k not in self.cache})
        if missing:
            gravities = [spec_at(self.spec, k).op.gravity for k in missing]
            rows = sensitivities_over_latitude(self.spec.op, self.spec.options, missing, gravities)
            self.cache.update(zip(missing, rows, strict=True))
        return np.array([self.cache[k] for k in keys]).reshape(len(keys), len(TERM_IDS))

    def __call__(self, latitude: float) -> np.ndarray:
        return self.at([latitude])[0]


def ratios(spec: Spec, values_si: np.ndarray, latitudes: np.ndarray,
           sens: _Sensitivities | None = None) -> np.ndarray:
    """total/requirement at each latitude for the values ``values_si`` (TERMS order, SI)."""
    req = spec.requirement
    assert req is not None
    sens = sens or _Sensitivities(spec)
    combine = combine_rss if req.combine == "rss" else combine_sum
    totals = np.asarray(combine(contributions(sens.at(latitudes), values_si), axis=1))
    return totals / np.array([req.at_latitude(float(p)) for p in latitudes])


def _check_grid(low: float, high: float, coarse: np.ndarray, r: np.ndarray) -> np.ndarray:
    """The fine grid (:data:`CHECK_STEP`) within one coarse step of the three largest ratios."""
    tops = np.argsort(r)[-3:]
    pieces = [np.clip(_grid(coarse[k] - GRID_STEP, coarse[k] + GRID_STEP, CHECK_STEP), low, high)
              for k in tops]
    return np.unique(np.concatenate([coarse, *pieces]))


def binding_latitude(spec: Spec, sens: _Sensitivities | None = None) -> float:
    """The latitude of the range with the largest total/requirement for the spec's sensors
    (the end farther from the equator when the spec gives none)."""
    low, high = _range(spec)
    if spec.requirement is None or not spec.sensors or low == high:
        return spec.op.latitude
    sens = sens or _Sensitivities(spec)
    values = spec.values_si()
    coarse = _grid(low, high, GRID_STEP)
    fine = _check_grid(low, high, coarse, ratios(spec, values, coarse, sens))
    return float(fine[int(np.argmax(ratios(spec, values, fine, sens)))])


def _solve(spec: Spec, base: float, latitudes: list[float], sens: _Sensitivities) -> InverseResult:
    """The allocation at ``base`` (the spec's scenarios there) with one more scenario at each
    other latitude of ``latitudes`` (at :func:`_key`, its sensitivities from ``sens``)."""
    at = spec_at(spec, base)
    assert at.requirement is not None and spec.requirement is not None
    section = parse_allocation(at)
    others = [_key(p) for p in latitudes if not math.isclose(p, base, abs_tol=1e-12)]
    extra = [Scenario(f"φ = {math.degrees(p):.4g}°", spec_at(spec, p).op) for p in others]
    target = at.requirement.azimuth
    scales = [1.0] * len(section.scenarios) + [
        target / spec.requirement.at_latitude(s.op.latitude) for s in extra]
    rows = np.concatenate([scenario_sensitivities(at, section), sens.at(others)])
    section = replace(section, scenarios=(*section.scenarios, *extra))
    return compute_allocation(at, section, scales=scales, sens=rows)


def allocate_over_range(spec: Spec) -> RangeAllocation:
    """Balanced tolerances that meet the requirement at every latitude of the range."""
    low, high = _range(spec)
    sens = _Sensitivities(spec)
    coarse = _grid(low, high, GRID_STEP)
    latitudes = [float(p) for p in coarse]
    base = binding_latitude(spec, sens)
    rounds = 0
    while True:
        rounds += 1
        inverse = _solve(spec, base, latitudes, sens)
        x = np.nan_to_num(inverse.tolerances_si(), nan=0.0, posinf=0.0)
        r_coarse = ratios(spec, x, coarse, sens)
        check = _check_grid(low, high, coarse, r_coarse)
        r = ratios(spec, x, check, sens)
        worst = int(np.argmax(r))
        if r[worst] <= 1.0 + ADEQUACY or rounds >= MAX_ROUNDS:
            break
        latitudes.append(float(check[worst]))
    binding = float(check[worst])
    if not spec.sensors and not math.isclose(binding, base, abs_tol=1e-12):
        base = binding  # show the allocation where it binds
        inverse = _solve(spec, base, latitudes, sens)
    return RangeAllocation(inverse=inverse, spec=spec_at(spec, base), latitudes=tuple(latitudes),
                           binding_latitude=binding, worst_ratio=float(r[worst]), rounds=rounds)
