"""Multi-position alignment procedures: where the sensor dwells, for how long, and what averages.

A procedure turns the sensor about the case z axis (near the vertical, within the tilt
bound) between dwells at angles β_p (rad, relative to the first dwell, so β_1 = 0), all
dwells of equal length. The total alignment time T includes the turns:

    T = P·T_d + n_t·τ_i,   T_d = (T − n_t·τ_i)/P,

with P dwells, n_t turns (consecutive dwells at different angles) and τ_i the time per
turn (``alignment.index_time``; the samples during a turn are discarded). The estimator
demodulates: it rotates each dwell's mean outputs back to the case frame with the
commanded angle and combines them (docs/model.md, "Multi-position alignment").

How errors average over the dwells, and how the dwells are demodulated, is in
:mod:`gyroreq.model.dwells`. Pure Python (no numpy, so that the CLI's help stays light);
no units, no I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Procedure:
    """The dwell angles (rad, first 0), the time per turn (s) and the name reports use."""

    angles: tuple[float, ...] = (0.0,)
    index_time: float = 0.0
    name: str = "1"

    @property
    def positions(self) -> int:
        """P, the number of dwells."""
        return len(self.angles)

    @property
    def turns(self) -> int:
        """n_t: consecutive dwells at different angles (a repeated angle is no turn)."""
        return sum(1 for a, b in zip(self.angles, self.angles[1:], strict=False)
                   if not _same_angle(a, b))

    @property
    def indexed(self) -> bool:
        """Whether the sensor is turned at all (more than one distinct angle)."""
        return self.turns > 0

    def dwell(self, total_time: float) -> float:
        """T_d = (T − n_t·τ_i)/P."""
        return (total_time - self.turns * self.index_time) / self.positions

    def intervals(self, total_time: float) -> list[tuple[float, float]]:
        """Start and end of each dwell (s), from turn-on (a turn follows a dwell)."""
        d = self.dwell(total_time)
        out = []
        t = 0.0
        for p in range(self.positions):
            if p and not _same_angle(self.angles[p], self.angles[p - 1]):
                t += self.index_time
            out.append((t, t + d))
            t += d
        return out

    def stops(self) -> list[int]:
        """The stop each dwell belongs to (0: the start; a turn begins a new stop)."""
        out = [0]
        for p in range(1, self.positions):
            out.append(out[-1] + (0 if _same_angle(self.angles[p], self.angles[p - 1]) else 1))
        return out

    def describe(self) -> str:
        """E.g. ``2 positions (0°, 180°), 30 s per turn``."""
        if not self.indexed:
            return "1 position"
        angles = ", ".join(f"{math.degrees(a):g}°" for a in self.angles)
        turn = f", {self.index_time:g} s per turn" if self.index_time else ""
        return f"{self.positions} positions ({angles}){turn}"


ONE_POSITION = Procedure()


def _same_angle(a: float, b: float) -> bool:
    return abs(math.remainder(a - b, 2 * math.pi)) < 1e-9


NAMED_PROCEDURES: dict[str, tuple[float, ...]] = {
    "1": (0.0,),
    "2": (0.0, 180.0),
    "4": (0.0, 90.0, 180.0, 270.0),
    "2-symmetric": (0.0, 180.0, 180.0, 0.0),
    "4-symmetric": (0.0, 90.0, 180.0, 270.0, 270.0, 180.0, 90.0, 0.0),
}
"""The named procedures (angles in degrees). The symmetric orders visit each angle at
mean time T/2, so a linear drift is the same at every angle and cancels with the bias."""


def named_procedure(name: str, index_time: float = 0.0) -> Procedure:
    """The procedure called ``name`` (:data:`NAMED_PROCEDURES`); ``KeyError`` if unknown."""
    angles = tuple(math.radians(a) for a in NAMED_PROCEDURES[name])
    return Procedure(angles, index_time, name)


