"""The inline SVG plot of the ``gyroreq compare`` HTML page (matplotlib, Agg backend).

One figure: each candidate's total ΔA as a horizontal bar on a log scale, ranked as in
the document (best on top), green if it meets the requirement and red if not, against
the requirement line. Each bar is labelled with its total; a partial assessment (terms
not stated by the datasheets) is labelled "≥", its total being a lower bound. With
several scenarios the bar is the binding scenario and each scenario's total is a marker
on it. The plot draws only what the document holds; it computes nothing but layout.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Callable
from typing import Any

from gyroreq.report.plot_text import plain

MET = "#2ca02c"
NOT_MET = "#d62728"
REQUIREMENT = "#222222"
SCENARIO_MARKERS = "o^sDv<>pP*X"


def compare_plots(document: dict[str, Any], tr: Callable[..., str]) -> dict[str, str]:
    """The compare page's plots by key (``totals``); none without candidates."""
    if not document.get("candidates"):
        return {}
    return {"totals": totals_bars(document, tr)}


def _label(candidate: dict[str, Any], width: int = 34) -> str:
    lines = textwrap.wrap(f"{candidate['rank']}. {candidate['name']}", width) or [""]
    return plain("\n".join(lines[:2]) + ("…" if len(lines) > 2 else ""))


def totals_bars(document: dict[str, Any], tr: Callable[..., str]) -> str:
    """Horizontal bars of each candidate's total ΔA (log scale) against the requirement."""
    from gyroreq.number_format import format_number
    from gyroreq.report.plots import STYLE, figure_svg, lang_of, localize_svg, pyplot

    plt = pyplot()
    from matplotlib.patches import Patch
    cands = [c for c in document["candidates"] if c["total_arcmin"] is not None]  # not the impossible
    target = document["requirement"]["azimuth_arcmin"]
    lang = lang_of(tr)
    combine_of = getattr(tr, "combine", None)
    level_of = getattr(tr, "level", None)
    combine = (combine_of(document["requirement"]["combine"]) if callable(combine_of)
               else document["requirement"]["combine"].upper())
    level = (level_of(document["statistical_level"]) if callable(level_of)
             else document["statistical_level"])
    totals = [c["total_arcmin"] for c in cands]
    several = len(document["scenarios"]) > 1
    points = [s["total_arcmin"] for c in cands for s in c["scenarios"]] if several else []
    positive = [v for v in [*totals, *points, target] if v > 0]
    lo, hi = min(positive), max(positive)
    left = 10 ** math.floor(math.log10(lo / 2))
    right = hi * 3  # room for the value labels
    with plt.rc_context({**STYLE, "axes.grid": False, "font.size": 9}):
        fig, ax = plt.subplots(figsize=(8.0, 0.45 * len(cands) + 1.4))
        ys = list(range(len(cands)))
        bars = ax.barh(ys, [max(v, left) - left for v in totals], left=left, height=0.62,
                       color=[MET if c["met"] else NOT_MET for c in cands])
        for bar, c in zip(bars, cands, strict=True):
            prefix = "≥ " if c["missing_terms"] else ""
            ax.annotate(f"{prefix}{format_number(c['total_arcmin'], lang=lang)}′",
                        (bar.get_x() + bar.get_width(), bar.get_y() + bar.get_height() / 2),
                        xytext=(2, 0), textcoords="offset points", va="center", fontsize=8,
                        zorder=5, bbox={"boxstyle": "square,pad=0.1", "facecolor": "white",
                                        "edgecolor": "none", "alpha": 0.85})
        handles = [Patch(color=MET, label=tr("met")), Patch(color=NOT_MET, label=tr("not_met_plain"))]
        if several:
            for k, scn in enumerate(document["scenarios"]):
                marker = SCENARIO_MARKERS[k % len(SCENARIO_MARKERS)]
                xs = [c["scenarios"][k]["total_arcmin"] for c in cands]
                handles.append(ax.scatter(xs, ys, marker=marker, s=20, color="white",
                                          edgecolors="black", linewidths=0.8, zorder=3,
                                          label=plain(tr.scenario(scn["name"])
                                                      if hasattr(tr, "scenario") else scn["name"])))
        line = ax.axvline(target, color=REQUIREMENT, ls="--", lw=1.2, zorder=4,
                          label=tr("plot_requirement", target=format_number(target, lang=lang)))
        handles.insert(0, line)
        ax.set_xscale("log")
        ax.set_xlim(left, right)
        ax.set_yticks(ys, [_label(c) for c in cands], fontsize=8)
        ax.set_ylim(len(cands) - 0.4, -0.6)  # rank 1 on top
        ax.grid(True, axis="x", which="major", alpha=0.3)
        ax.set_axisbelow(True)
        ax.set_xlabel(tr("plot_delta_a", level=f"{level}, {combine}"))
        ax.legend(handles=handles, loc="upper right", fontsize=8, framealpha=0.95)
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)
        return localize_svg(figure_svg(fig), tr)
