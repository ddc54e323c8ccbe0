"""Simulation results → the ``gyroreq simulate`` document (a stable JSON contract).

Top-level keys of the contract: ``runs``, ``seed``, ``rate_hz``, ``simulated``
{``mean_arcmin``, ``sigma_arcmin``, ``three_sigma_arcmin``, ``max_abs_arcmin``},
``analytic`` {``rss_arcmin``, ``sum_arcmin``} and ``terms`` (one row per term id,
with ``simulated_arcmin`` — null unless the run was ``--per-term`` — and
``analytic_arcmin``). Everything else is context for the templates: among it
``averaging_time_s`` (the record simulated from turn-on, turns included),
``dwell_s`` (the time averaged per dwell of a multi-position procedure; null for one
position) and ``operating_point.procedure`` (the procedure simulated). ``kind`` is
``"simulate"``, so the report layer renders it with ``simulate.{fmt}.j2``; the
histogram, the analytic marks and the noise study's A(t) series are plain lists so
that any format's template can draw them. Nothing here computes physics.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from gyroreq import __version__
from gyroreq.number_format import ARCMIN, ARCSEC
from gyroreq.report.budget_document import operating_point_document, technology_document
from gyroreq.report.unit_text import display
from gyroreq.terms import TERM_BY_ID, term_index

if TYPE_CHECKING:
    from gyroreq.analyses.noise_study import NoiseStudyConfig, Scenario
    from gyroreq.analyses.simulate import SpecSimulation

DEG_PER_H = math.pi / 180 / 3600
DEG_PER_SQRT_H = math.pi / 180 / 60
HISTOGRAM_BINS = 41
SERIES_POINTS = 400


def _arcmin(value: float | None) -> float | None:
    """rad → arcmin; None for none or an unbounded value (e.g. an interval with too few runs)."""
    return None if value is None or not math.isfinite(value) else float(value) / ARCMIN


def simulation_document(sim: SpecSimulation) -> dict[str, Any]:
    """The ``gyroreq simulate`` JSON object (angles in arcmin, 1σ unless a key says 3σ)."""
    dist = sim.distribution
    budget = sim.budget
    level = budget.requirement.sigma if budget.requirement else 1.0
    op_doc = operating_point_document(budget)
    op_doc["simulated_heading_deg"] = math.degrees(sim.op.heading or 0.0)
    term_rms = sim.term_rms
    expected_sigma = sim.term_expected_sigma
    # Where the first-order budget breaks down (docs/model.md, "Validity") its figures mean
    # nothing: null, as the report writes them; the simulation itself still stands.
    meaningless = budget.impossible

    def analytic(value: float) -> float | None:
        return None if meaningless else value / ARCMIN
    terms = []
    for row in budget.terms:
        term = TERM_BY_ID[row.id]
        simulated = None if term_rms is None else term_rms[term.id] / ARCMIN
        expected = None if expected_sigma is None or meaningless \
            else _arcmin(expected_sigma[term_index(term.id)])
        interval = sim.term_interval(term.id)
        sigma_1 = row.sigma_error / level  # the analytic readings at 1σ
        bound_1 = row.bound_error / level
        terms.append({
            "id": term.id,
            "group": term.group,
            "name": term.name,
            "symbol": term.symbol,
            "given": row.given,
            "value": row.value,
            "unit": row.unit,
            "unit_display": display(row.unit),
            "simulated_arcmin": simulated,
            "analytic_arcmin": analytic(row.azimuth_error / level),
            "expected_sigma_arcmin": expected,
            "simulated_ci95_arcmin": _pair(interval, 1.0),
            "analytic_sigma_arcmin": analytic(sigma_1),
            "analytic_bound_arcmin": analytic(bound_1),
            "ratio_to_sigma": None if meaningless else _interval_ratio(interval, sigma_1),
            "ratio_to_bound": None if meaningless else _interval_ratio(interval, bound_1),
        })
    requirement = None
    if (req := budget.requirement) is not None and (at_level := sim.at_requirement_level) is not None:
        judged = sim.judged_interval
        requirement = {"azimuth_arcmin": req.azimuth / ARCMIN, "sigma": req.sigma,
                       "confidence": req.confidence,
                       "judged_on": "quantile" if req.confidence is not None else "k_sigma",
                       "simulated_arcmin": (judged.estimate if judged else at_level) / ARCMIN,
                       "simulated_ci95_arcmin": _pair(judged, 1.0),
                       "verdict": sim.verdict,
                       "runs_to_decide": sim.runs_to_decide,
                       "met": sim.requirement_met,
                       "margin_arcmin": (req.azimuth - at_level) / ARCMIN}
    quantile = sim.quantile_interval
    return {
        "kind": "simulate",
        "gyroreq_version": __version__,
        "name": budget.name,
        "notes": budget.notes,
        "file": budget.file,
        "technology": technology_document(budget.technology),
        "runs": sim.runs,
        "seed": sim.seed,
        "rate_hz": sim.rate_hz,
        "samples_per_run": sim.samples,
        "averaging_time_s": sim.duration,
        "dwell_s": sim.dwell,
        "run": {"elapsed_s": sim.elapsed},
        "statistical_level": "1σ",
        "operating_point": op_doc,
        "simulated": {
            "mean_arcmin": dist.mean / ARCMIN,
            "sigma_arcmin": dist.sigma / ARCMIN,
            "three_sigma_arcmin": 3 * dist.sigma / ARCMIN,
            "max_abs_arcmin": dist.max_abs / ARCMIN,
            "rms_arcmin": dist.rms / ARCMIN,
            "sigma_ci95_arcmin": _pair(sim.sigma_interval, 1.0),
            "sigma_ci95_method": sim.sigma_interval_method,
            "quantile": None if quantile is None else {
                "probability": sim.quantile_probability, "arcmin": quantile.estimate / ARCMIN,
                "ci95_arcmin": _pair(quantile, 1.0)},
            "ratio_to_sigma": None if meaningless
            else _interval_ratio(sim.sigma_interval, budget.sigma_rss / level),
            "ratio_to_bound": None if meaningless
            else _interval_ratio(sim.sigma_interval, budget.bound_sum / level),
        },
        "analytic": {
            "rss_arcmin": analytic(budget.rss / level),
            "sum_arcmin": analytic(budget.sum / level),
            "model": budget.options.form,
            "expected_sigma_arcmin": analytic(sim.expected_total),
            "impossible": meaningless,
        },
        "per_term": sim.term_errors is not None,
        "terms": terms,
        "histogram": histogram(sim.errors),
        "requirement": requirement,
        "remarks": list(sim.remarks),
        "warnings": list(budget.warnings),
        "noise_study": None,
        "plot": None,
    }


def _pair(interval: Any, factor: float) -> list[float | None] | None:
    """[low, high] of an interval in arcmin (None for an unbounded end)."""
    if interval is None:
        return None
    return [_arcmin(interval.low * factor), _arcmin(interval.high * factor)]


def _interval_ratio(interval: Any, analytic: float) -> dict[str, Any] | None:
    """simulated/analytic with the interval carried over (None where the analytic figure is 0;
    an unbounded end of the interval is None)."""
    if interval is None or not analytic > 0:
        return None
    ends = [e / analytic if math.isfinite(e) else None for e in (interval.low, interval.high)]
    return {"value": interval.estimate / analytic, "ci95": ends}


def histogram(errors: np.ndarray, bins: int = HISTOGRAM_BINS) -> dict[str, list[float] | list[int]]:
    """Counts of the simulated azimuth errors in ``bins`` equal bins symmetric about 0 (arcmin)."""
    values = np.asarray(errors) / ARCMIN
    edge = float(np.max(np.abs(values))) if values.size else 1.0
    edge = edge if edge > 0 else 1.0
    counts, edges = np.histogram(values, bins=bins, range=(-edge, edge))
    return {"edges_arcmin": [float(e) for e in edges], "counts": [int(c) for c in counts]}


def noise_study_document(scenarios: list[Scenario], config: NoiseStudyConfig, evaluated_at: float,
                         pulse: float, in_run_bias: float) -> dict[str, Any]:
    """The ``noise_study`` object: per scenario and method δA and mean A at T, readiness."""
    out = []
    index = int(np.searchsorted(scenarios[0].times, evaluated_at - 1e-9))
    index = min(index, scenarios[0].times.size - 1)
    for sc in scenarios:
        methods: list[dict[str, Any]] = []
        for m in sc.methods:
            delta, mean = m.delta, m.mean
            methods.append({
                "key": m.key, "label": m.label,
                "delta_a_arcmin": float(delta[index]) / ARCMIN,
                "mean_a_arcmin": float(mean[index]) / ARCMIN,
                "final_delta_a_arcmin": float(delta[-1]) / ARCMIN,
                "final_mean_a_arcmin": float(mean[-1]) / ARCMIN,
                "readiness_s": m.readiness(sc.times, config.target),
            })
        by_key = {m["key"]: m for m in methods}
        raw, smooth = by_key["raw"], by_key["smoothed"]
        out.append({
            "label": sc.label,
            "random_walk_deg_per_sqrt_h": sc.random_walk / DEG_PER_SQRT_H,
            "readout_sigma_arcsec": sc.readout_sigma / ARCSEC,
            "output_amplitude_arcsec": sc.output_amplitude / ARCSEC,
            "methods": methods,
            "smoothing_gain": _ratio(raw["delta_a_arcmin"], smooth["delta_a_arcmin"]),
            "readiness_gain": _ratio(raw["readiness_s"], smooth["readiness_s"]),
            "series": _series(sc),
        })
    return {
        "rate_hz": config.rate_hz,
        "duration_s": config.duration,
        "output_rate_hz": config.output_rate_hz,
        "amplitude_arcsec": config.amplitude / ARCSEC,
        "smoothing_samples": config.smoothing_samples,
        "smoothing_s": config.smoothing_samples / config.rate_hz,
        "white_readout_gain": math.sqrt(config.smoothing_samples),
        "clip_count": config.clip_count,
        "realisations": config.realisations,
        "target_arcmin": config.target / ARCMIN,
        "evaluated_at_s": float(scenarios[0].times[index]),
        "pulse_arcsec": pulse / ARCSEC,
        "in_run_bias_deg_per_h": in_run_bias / DEG_PER_H,
        "scenarios": out,
        "paper": dict(config.published),
    }


def _ratio(a: float | None, b: float | None) -> float | None:
    if a is None or b is None or b == 0:
        return None
    return float(a) / float(b)


def _series(sc: Scenario, points: int = SERIES_POINTS) -> dict[str, Any]:
    """A(t) of the first record and δA(t) at about ``points`` output times, log-spaced in t."""
    n = sc.times.size
    pick = np.unique(np.round(np.logspace(0, math.log10(n), points)).astype(int)) - 1
    return {
        "times_s": [float(t) for t in sc.times[pick]],
        "methods": {m.key: {"a_arcmin": [float(v) / ARCMIN for v in m.errors[0, pick]],
                            "delta_a_arcmin": [float(v) / ARCMIN for v in m.delta[pick]]}
                    for m in sc.methods},
    }
