"""Figures of ``gyroreq simulate --plot FILE``: drawn from the document, matplotlib imported here only.

* the histogram of the simulated azimuth errors with the analytic 1σ and 3σ marks
  (the spec's model and the strict expectation for the simulated draws);
* with ``--noise-study``, A(t) of one record for the five processing methods,
  with the ±target band, one panel per noise scenario.
"""

from __future__ import annotations

import io
import itertools
from pathlib import Path
from typing import Any

from gyroreq.report.i18n import Translator
from gyroreq.report.output import write_bytes
from gyroreq.report.plot_text import plain
from gyroreq.report.plots import STYLE, figure_svg, localize_svg, pyplot

COLORS = {"raw": "#1f77b4", "decimated": "#aec7e8", "clipped": "#d62728",
          "least_squares": "#ff7f0e", "smoothed": "#2ca02c"}


def histogram_axes(ax: Any, doc: dict[str, Any], tr: Translator | None = None) -> None:
    """Bars of the simulated distribution; dashed: model 1σ/3σ; dotted: expected 1σ/3σ
    (the labels in ``tr``'s language, English by default)."""
    tr = tr or Translator()
    hist = doc["histogram"]
    edges, counts = hist["edges_arcmin"], hist["counts"]
    widths = [b - a for a, b in itertools.pairwise(edges)]
    ax.bar(edges[:-1], counts, width=widths, align="edge", color="#9ecae1", edgecolor="#3182bd",
           linewidth=0.4, label=tr("sim_plot_simulated", runs=doc["runs"]))
    marks = ((doc["analytic"]["rss_arcmin"], "--", "#d62728",
              tr("sim_plot_model_rss", model=tr.name("model_name", doc["analytic"]["model"]))),
             (doc["analytic"]["expected_sigma_arcmin"], ":", "#2ca02c", tr("sim_plot_strict")))
    for sigma, style, color, label in marks:
        if sigma is None:  # the first-order budget breaks down: no analytic mark means anything
            continue
        for k in (1, 3):
            for sign in (-1, 1):
                ax.axvline(sign * k * sigma, linestyle=style, color=color, linewidth=1.0 if k == 1 else 0.7,
                           label=f"{label} ±{k}σ" if sign > 0 else None)
    ax.set_xlabel(tr("sim_plot_error"))
    ax.set_ylabel(tr("sim_plot_runs"))
    ax.legend(fontsize=7)


def noise_axes(ax: Any, scenario: dict[str, Any], target: float,
               tr: Translator | None = None) -> None:
    """A(t) − A_true of the first record for each method, log time axis."""
    tr = tr or Translator()
    series = scenario["series"]
    times = series["times_s"]
    for key, data in series["methods"].items():
        label = next(m["label"] for m in scenario["methods"] if m["key"] == key)
        ax.plot(times, data["a_arcmin"], color=COLORS.get(key), linewidth=0.9,
                label=plain(tr.text(label)), linestyle="--" if key == "decimated" else "-")
    ax.axhspan(-target, target, color="#dddddd", alpha=0.5, label=f"±{tr.given(target)}′")
    ax.set_xscale("log")
    ax.set_ylim(-5 * target, 5 * target)
    ax.set_xlabel(tr("sim_plot_time"))
    ax.set_ylabel(tr("sim_plot_a"))
    ax.set_title(plain(tr.text(scenario["label"])), fontsize=9)
    ax.legend(fontsize=7)


def write_plot(doc: dict[str, Any], path: str | Path, dpi: float | None = None) -> None:
    """Save the figure (format from the suffix: png, svg, pdf; ``dpi`` for PNG), made in
    memory and written by :func:`gyroreq.report.output.write_bytes`."""
    plt = pyplot()
    study = doc.get("noise_study")
    panels = 1 + (len(study["scenarios"]) if study else 0)
    fig, axes = plt.subplots(panels, 1, figsize=(7.0, 3.4 * panels), squeeze=False)
    histogram_axes(axes[0][0], doc)
    axes[0][0].set_title(Translator()("sim_plot_title", name=plain(doc["name"])), fontsize=9)
    if study:
        for ax, scenario in zip(axes[1:, 0], study["scenarios"], strict=True):
            noise_axes(ax, scenario, study["target_arcmin"])
    fig.tight_layout()
    target = Path(path)
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=(target.suffix[1:] or "png"), dpi=dpi or "figure",
                    metadata={"Date": None} if target.suffix == ".svg" else None)
    finally:
        plt.close(fig)
    write_bytes(target, buf.getvalue(), option="--plot")


def inline_svgs(doc: dict[str, Any], tr: Translator | None = None) -> dict[str, str]:
    """The HTML report's inline SVG plots: the histogram and, with a noise study, A(t)."""
    tr = tr or Translator()
    plt = pyplot()
    out = {}
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 3.6))
        histogram_axes(ax, doc, tr)
        out["histogram"] = localize_svg(figure_svg(fig), tr)
        study = doc.get("noise_study")
        if study:
            fig, axes = plt.subplots(len(study["scenarios"]), 1, squeeze=False,
                                     figsize=(7.0, 3.4 * len(study["scenarios"])), layout="constrained")
            for ax, scenario in zip(axes[:, 0], study["scenarios"], strict=True):
                noise_axes(ax, scenario, study["target_arcmin"], tr)
            out["noise"] = localize_svg(figure_svg(fig), tr)
    return out
