"""The ``gyroreq sweep`` document: a :class:`~gyroreq.analyses.sweep.Sweep` formatted, ΔA in arcmin."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from gyroreq import __version__
from gyroreq.number_format import ARCMIN
from gyroreq.report.budget_document import operating_point_document, sigma_label, technology_document
from gyroreq.report.unit_text import display
from gyroreq.terms import TERM_IDS, TERMS

if TYPE_CHECKING:
    from gyroreq.analyses.sweep import Sweep


def sweep_document(sweep: Sweep) -> dict[str, Any]:
    """The ``gyroreq sweep`` JSON object: one point per grid value (the field in ``unit``)."""
    spec = sweep.spec
    req = spec.requirement
    met = sweep.met
    points = [{
        "x": float(x),
        "total_rss_arcmin": float(sweep.total_rss[i] / ARCMIN),
        "total_sum_arcmin": float(sweep.total_sum[i] / ARCMIN),
        "met": None if met is None else bool(met[i]),
        "terms": {tid: float(sweep.errors[i, j] / ARCMIN) for j, tid in enumerate(TERM_IDS)},
    } for i, x in enumerate(sweep.grid)]
    return {
        "kind": "sweep",
        "gyroreq_version": __version__,
        "name": spec.name,
        "notes": spec.notes,
        "file": spec.file,
        "technology": technology_document(spec.technology),
        "statistical_level": sigma_label(req.sigma if req else 1),
        "operating_point": operating_point_document(spec),
        "field": sweep.field,
        "unit": sweep.unit,
        "unit_display": display(sweep.unit),
        "requirement": None if req is None else {"azimuth_arcmin": req.azimuth / ARCMIN,
                                                 "combine": req.combine, "sigma": req.sigma},
        "shown_terms": sweep.shown_terms,
        "left_out": _left_out(sweep),
        "symbols": {t.id: f"{t.group} {t.symbol}" for t in TERMS},
        "points": points,
    }


def _left_out(sweep: Sweep) -> list[dict[str, Any]]:
    """The terms without a column, each with why: zero over the sweep, or under 1 % of the
    largest term's peak (with its own peak, arcmin)."""
    shown = set(sweep.shown_terms)
    peaks = sweep.errors.max(axis=0) / ARCMIN
    return [{"id": tid, "peak_arcmin": float(peaks[j]),
             "reason": "zero" if peaks[j] == 0 else "below_one_percent"}
            for j, tid in enumerate(TERM_IDS) if tid not in shown]
