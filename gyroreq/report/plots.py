"""Inline SVG plots for the HTML report (matplotlib, Agg backend).

The plots draw what the document holds; they compute nothing but layout.
matplotlib is imported only here, so text reports never pay for it.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from typing import Any

STYLE = {"figure.figsize": (6.4, 3.4), "font.size": 9, "svg.fonttype": "none",
          "axes.grid": True, "grid.alpha": 0.3, "svg.hashsalt": "gyroreq"}

_PALETTE = ("#1f77b4", "#aec7e8", "#ff7f0e", "#ffbb78", "#2ca02c", "#98df8a", "#d62728",
            "#ff9896", "#9467bd", "#c5b0d5", "#8c564b", "#c49c94", "#e377c2", "#f7b6d2",
            "#7f7f7f", "#c7c7c7", "#bcbd22", "#dbdb8d", "#17becf", "#9edae5")


def term_color(term_id: str) -> str:
    """One fixed colour per term id in every plot (the terms table's order on a 20-colour
    palette)."""
    from gyroreq.terms import TERM_IDS

    index = TERM_IDS.index(term_id) if term_id in TERM_IDS else len(TERM_IDS)
    return _PALETTE[index % len(_PALETTE)]


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend (imported here only, on first use)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def figure_svg(fig: Any) -> str:
    """The figure as an inline ``<svg>`` element (closed afterwards)."""
    buf = io.StringIO()
    fig.savefig(buf, format="svg", bbox_inches="tight", metadata={"Date": None})
    pyplot().close(fig)
    text = buf.getvalue()
    return text[text.index("<svg"):]  # drop the XML prolog and DOCTYPE for inline use


def contribution_bars(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str]) -> str:
    """Sorted horizontal bars of ΔA per term, with its share of the variance and the target."""
    plt = pyplot()
    terms = sorted((t for t in doc["terms"] if t["azimuth_error_arcmin"] is not None),
                   key=lambda t: t["azimuth_error_arcmin"])
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 0.28 * len(terms) + 1.0))
        values = [t["azimuth_error_arcmin"] for t in terms]
        colors = [term_color(t["id"]) for t in terms]
        bars = ax.barh([labels[t["id"]] for t in terms], values, color=colors)
        for bar, t in zip(bars, terms, strict=True):
            ax.annotate(f" {100 * t['share']:.1f} %", (bar.get_width(), bar.get_y() + bar.get_height() / 2),
                        va="center", fontsize=7)
        req = doc.get("requirement")
        if req:
            ax.axvline(req["azimuth_arcmin"], color="#d62728", ls="--", lw=1,
                       label=tr("plot_target", target=f"{req['azimuth_arcmin']:g}"))
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=7)  # outside the bars
        ax.set_xlabel(tr("plot_delta_a", level=doc["statistical_level"]))
        ax.set_xlim(0, max([*values, req["azimuth_arcmin"] if req else 0]) * 1.25 or 1)
        return figure_svg(fig)


def _curve_plot(curve: dict[str, Any], labels: dict[str, str], term_ids: list[str], xlabel: str,
                level: str, target: float | None, logx: bool, tr: Callable[..., str],
                at: float | None = None) -> str:
    plt = pyplot()
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        ax.plot(curve["x"], curve["total_rss_arcmin"], color="black", lw=2, label=tr("plot_total"))
        for tid in term_ids:
            values = [v if v > 0 else float("nan") for v in curve["terms"][tid]]  # masked, not clamped
            ax.plot(curve["x"], values, lw=1, label=labels[tid], color=term_color(tid))
        if target is not None:
            ax.axhline(target, color="#d62728", ls="--", lw=1, label=tr("plot_target", target=f"{target:g}"))
        if at is not None:
            ax.axvline(at, color="#7f7f7f", ls=":", lw=1, label=tr("plot_spec_value", value=f"{at:g}"))
        if logx:
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(tr("plot_delta_a", level=level))
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside the data
        return figure_svg(fig)


def time_plot(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str]) -> str:
    """ΔA against alignment time: total and each noise term."""
    curve = doc["curves"]["alignment_time"]
    noise = [tid for tid in curve["noise_terms"]
             if max(curve["terms"][tid]) > 0]
    req = doc.get("requirement")
    return _curve_plot(curve, labels, noise, tr("axis_time"), doc["statistical_level"],
                       req["azimuth_arcmin"] if req else None, logx=True, tr=tr,
                       at=doc["operating_point"]["alignment_time_s"])


def latitude_plot(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str]) -> str:
    """ΔA against latitude 0–80°: total and the three largest terms at the spec's latitude."""
    curve = doc["curves"]["latitude"]
    largest = sorted(doc["terms"], key=lambda t: -t["azimuth_error_arcmin"])[:3]
    req = doc.get("requirement")
    return _curve_plot(curve, labels, [t["id"] for t in largest if t["azimuth_error_arcmin"] > 0],
                       tr("axis_latitude"), doc["statistical_level"],
                       req["azimuth_arcmin"] if req else None, logx=False, tr=tr,
                       at=abs(doc["operating_point"]["latitude_deg"]))


def procedure_plot(doc: dict[str, Any], tr: Callable[..., str]) -> str:
    """Total ΔA against the dwell time per position, one line per procedure (1, 2, 4 positions)."""
    curve = doc["curves"]["procedures"]
    plt = pyplot()
    req = doc.get("requirement")
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        for name, totals in curve["totals_rss_arcmin"].items():
            ax.plot(curve["x"], totals, lw=1.5, label=tr("plot_positions", name=name))
        if req:
            ax.axhline(req["azimuth_arcmin"], color="#d62728", ls="--", lw=1,
                       label=tr("plot_target", target=f"{req['azimuth_arcmin']:g}"))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(tr("axis_dwell"))
        ax.set_ylabel(tr("plot_delta_a", level=doc["statistical_level"]))
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside the data
        return figure_svg(fig)


def waterfall_plot(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str]) -> str:
    """The RSS built up term by term (largest first) to the total, against the target: each
    bar runs from the RSS of the larger terms to the RSS with this one added."""
    plt = pyplot()
    terms = sorted((t for t in doc["terms"] if (t["azimuth_error_arcmin"] or 0) > 0),
                   key=lambda t: -t["azimuth_error_arcmin"])
    req = doc.get("requirement")
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 0.28 * len(terms) + 1.2))
        running = 0.0
        names = []
        for k, t in enumerate(terms):
            after = (running**2 + t["azimuth_error_arcmin"] ** 2) ** 0.5
            ax.barh(k, after - running, left=running, color=term_color(t["id"]))
            ax.annotate(f" {after:.3g}′", (after, k), va="center", fontsize=7)
            names.append(labels[t["id"]])
            running = after
        ax.set_yticks(range(len(terms)), names)
        ax.invert_yaxis()
        if req:
            ax.axvline(req["azimuth_arcmin"], color="#d62728", ls="--", lw=1,
                       label=tr("plot_target", target=f"{req['azimuth_arcmin']:g}"))
        ax.set_xlabel(tr("plot_cumulative_rss", level=doc["statistical_level"]))
        if req:
            ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), fontsize=7, ncol=2)
        return figure_svg(fig)


def ratio_plot(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str],
               limit: float = 10.0) -> str:
    """Balanced tolerance / spec value per term on a log axis, with 1× and ``limit``× lines:
    right of 1× the spec is tighter than the balance needs, right of ``limit``× over-specified."""
    plt = pyplot()
    terms = [t for t in doc["terms"] if t.get("ratio")]
    terms.sort(key=lambda t: t["ratio"])
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 0.28 * len(terms) + 1.2))
        ax.barh([labels[t["id"]] for t in terms], [t["ratio"] for t in terms],
                color=[term_color(t["id"]) for t in terms])
        for k, t in enumerate(terms):
            ax.annotate(f" {t['ratio']:.3g}×", (t["ratio"], k), va="center", fontsize=7)
        ax.set_xscale("log")
        ax.axvline(1.0, color="black", lw=1, label=tr("plot_ratio_one"))
        ax.axvline(limit, color="#d62728", ls="--", lw=1, label=tr("plot_ratio_limit", limit=f"{limit:g}"))
        ax.set_xlabel(tr("plot_ratio_axis"))
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), fontsize=7, ncol=2)
        return figure_svg(fig)
