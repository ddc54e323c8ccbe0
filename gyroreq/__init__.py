"""gyroreq: balanced inertial-sensor requirements for strapdown INS gyrocompassing.

Public API (:mod:`gyroreq.api`): :func:`load_spec`, :func:`budget` (a DataFrame), and one
function per command returning a labelled result with a DataFrame: :func:`allocate`,
:func:`compare`, :func:`sweep`, :func:`simulate`, :func:`diff`, :func:`load_datasheet`.
The full report of a spec is :func:`gyroreq.api.report` (``gyroreq.report`` is the
rendering package).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

CITATION = ("Davydov O., Dudko O. (2017), DOI 10.20535/0203-3771342017130250; "
            "gyroreq docs/model.md")
"""The method's reference, carried by every output (provenance)."""

if TYPE_CHECKING:
    import pandas as pd

    from gyroreq.inputs.spec import Spec

__all__ = ["__version__", "allocate", "budget", "compare", "diff", "load_datasheet", "load_spec",
           "simulate", "sweep"]

_API = ("allocate", "compare", "diff", "load_datasheet", "simulate", "sweep")


def __getattr__(name: str) -> Any:
    """The command functions of :mod:`gyroreq.api`, imported on first use (keeps the CLI light)."""
    if name in _API:
        from gyroreq import api

        return getattr(api, name)
    raise AttributeError(f"module 'gyroreq' has no attribute {name!r}")


def load_spec(path_or_mapping: Any) -> Spec:
    """Load and validate a spec from a YAML file path or an already-parsed mapping."""
    from gyroreq.inputs.spec import load_spec as _load

    return _load(path_or_mapping)


def budget(spec: Any) -> pd.DataFrame:
    """Per-term azimuth-error budget of a spec (or a path/mapping) as a DataFrame."""
    from gyroreq.api import budget as _budget

    return _budget(spec)
