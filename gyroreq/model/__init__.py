"""Sensitivity models: operating point → s_i (rad of azimuth per SI unit of error i).

Pure functions on plain floats and numpy arrays: no I/O, no units, no spec files.
"""

from __future__ import annotations

from functools import lru_cache
from typing import TYPE_CHECKING

from gyroreq.model.operating_point import (
    ModelDomainError,
    ModelOptions,
    OperatingPoint,
    estimator,
)

if TYPE_CHECKING:
    from collections.abc import Sequence

    import numpy as np

__all__ = ["ModelDomainError", "ModelOptions", "OperatingPoint", "estimator", "sensitivities",
           "sensitivities_over_latitude", "sensitivities_over_time"]


def sensitivities(op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    """The sensitivities s_i of ``options.form`` (``strict`` or ``paper``) at ``op``, TERMS order.

    Memoised on the (frozen, hashable) operating point and options; a fresh copy is
    returned each time.
    """
    return _sensitivities(op, options).copy()


def sensitivities_over_time(op: OperatingPoint, options: ModelOptions,
                            times: Sequence[float] | np.ndarray) -> np.ndarray:
    """The sensitivities at each total alignment time of ``times``: (len(times), terms).

    Row t equals :func:`sensitivities` at ``op.with_(alignment_time=times[t])``. ``strict``
    evaluates all times in one batch (the linearisation does not depend on T, only the time
    laws do: :func:`gyroreq.model.strict.sensitivities_over_time`, to ~1e-15); ``paper``
    evaluates its closed forms on the array of times (the same numbers:
    :func:`gyroreq.model.paper.sensitivities_over_time`).
    """
    if options.form == "paper":
        import numpy as np

        from gyroreq.model import paper

        return paper.sensitivities_over_time(op, options, np.asarray(times, dtype=float))
    from gyroreq.model import strict

    return strict.sensitivities_over_time(op, options, times)


def sensitivities_over_latitude(op: OperatingPoint, options: ModelOptions,
                                latitudes: Sequence[float] | np.ndarray,
                                gravities: Sequence[float] | np.ndarray | None = None,
                                ) -> np.ndarray:
    """The sensitivities at each latitude (rad) of ``latitudes``: (len(latitudes), terms).

    Row j equals :func:`sensitivities` at ``op.with_(latitude=latitudes[j])``, or with
    ``gravities`` (m/s², one per latitude) at ``op.with_(latitude=latitudes[j],
    gravity=gravities[j])`` (``strict``: to ~1e-15, all latitudes together,
    :func:`gyroreq.model.strict.sensitivities_over_latitude`; ``paper``: one by one).
    """
    if options.form == "paper":
        import numpy as np

        lats = np.asarray(latitudes, dtype=float).reshape(-1)
        gs = np.full(len(lats), op.gravity) if gravities is None else np.asarray(gravities, float)
        if gs.shape != lats.shape:
            raise ValueError(f"expected one gravity per latitude, got {gs.size} for {lats.size}")
        from gyroreq.terms import TERM_IDS

        rows = [sensitivities(op.with_(latitude=float(phi), gravity=float(g)), options)
                for phi, g in zip(lats, gs, strict=True)]
        return np.array(rows).reshape(len(rows), len(TERM_IDS))
    from gyroreq.model import strict

    return strict.sensitivities_over_latitude(op, options, latitudes, gravities)


@lru_cache(maxsize=4096)
def _sensitivities(op: OperatingPoint, options: ModelOptions) -> np.ndarray:
    if options.form == "paper":
        from gyroreq.model import paper

        return paper.sensitivities(op, options)
    from gyroreq.model import strict

    return strict.sensitivities(op, options)
