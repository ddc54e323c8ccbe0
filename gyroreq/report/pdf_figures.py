"""The report's figures as vector PDF for the LaTeX bundle (``-o FOLDER/`` or ``-o x.zip``).

The same figures as the HTML report's inline SVG plots (:mod:`gyroreq.report.plots`), from
the same document data, one function per figure, drawn with matplotlib (Agg; imported on
first use, only when a bundle is written). They share that module's colours per term
(:func:`~gyroreq.report.plots.term_color`), its style and matplotlib set-up; the term
labels, axis labels and legends come from the translator, and any text that is not the
program's own goes through :func:`~gyroreq.report.plot_text.plain` (never mathtext).

Fonts are embedded as TrueType (``pdf.fonttype`` 42), never as Type 3 bitmaps-in-disguise,
so the compiled report has only vector, embedded fonts (``pdffonts`` lists no Type 3).
A simulation's figures reuse the axes of :mod:`gyroreq.report.simulation_plots`.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Sequence
from typing import Any

from gyroreq.report.i18n import Translator
from gyroreq.report.plot_text import plain
from gyroreq.report.plots import STYLE, local, pyplot, term_color, term_labels
from gyroreq.report.svg_charts import CYCLE, MARKER_GREY, TARGET_RED

PDF_STYLE = {**STYLE, "pdf.fonttype": 42, "font.family": "DejaVu Sans", "axes.grid": True}
"""The HTML plots' style, fonts embedded as TrueType (42) rather than Type 3."""

WIDTH_IN = 6.4
"""Every figure's width (inches): about the text width of an A4 or letter page."""

BUDGET_FIGURES = ("contributions", "time", "latitude", "procedures", "waterfall", "ratios")
"""The budget report's figures, in the order of the HTML report (and their caption keys
``plot_<name>``)."""

Translate = Callable[..., str]


def labels_for(doc: dict[str, Any], tr: Translator) -> dict[str, str]:
    """Each term's label in the figures, as in the HTML plots (``gyro: run-to-run bias``, in
    the report's language: :func:`gyroreq.report.plots.term_labels`)."""
    english = {t["id"]: f"{t['group']}: {tr.term_name(t['id'])}" for t in doc["terms"]}
    return {tid: plain(label) for tid, label in term_labels(doc, english, tr).items()}


def pdf_bytes(fig: Any) -> bytes:
    """The figure as PDF (no creation date: the same document gives the same bytes); closed."""
    plt = pyplot()
    buf = io.BytesIO()
    try:
        with plt.rc_context(PDF_STYLE):  # pdf.fonttype is read when saving
            fig.savefig(buf, format="pdf", bbox_inches="tight",
                        metadata={"CreationDate": None, "Creator": "gyroreq"})
    finally:
        plt.close(fig)
    return buf.getvalue()


def _bars(rows: Sequence[tuple[str, float, float, str, str]], xlabel: str,
          lines: Sequence[tuple[float, str, str, float, str]], logx: bool = False,
          x_min: float | None = None) -> Any:
    """Horizontal bars (label, start, end, colour, note), the first on top, each note at its
    bar's end; vertical ``lines`` (x, colour, style, width, label) with their legend above."""
    plt = pyplot()
    with plt.rc_context(PDF_STYLE):
        fig, ax = plt.subplots(figsize=(WIDTH_IN, 0.24 * max(len(rows), 3) + 1.3))
        ys = list(range(len(rows)))[::-1]
        if logx:
            ax.set_xscale("log")
        starts = [max(start, x_min) if x_min is not None else start for _, start, _, _, _ in rows]
        ax.barh(ys, [end - start for (_, _, end, _, _), start in zip(rows, starts, strict=True)],
                left=starts, height=0.66, color=[row[3] for row in rows], zorder=2)
        for y, (_, _, end, _, note) in zip(ys, rows, strict=True):
            ax.annotate(note, (end, y), xytext=(3, 0), textcoords="offset points", va="center",
                        fontsize=7, zorder=3)
        for x, color, style, width, label in lines:
            ax.axvline(x, color=color, linestyle=style, linewidth=width, label=label, zorder=4)
        ax.set_yticks(ys, [row[0] for row in rows], fontsize=8)
        ax.set_ylim(-0.7, max(len(rows), 1) - 0.3)
        ax.grid(axis="y", visible=False)
        ax.set_xlabel(xlabel)
        ends = [row[2] for row in rows] + [line[0] for line in lines]
        high = max(ends, default=1.0)
        if logx:
            low = x_min if x_min is not None else min(v for v in ends if v > 0)
            ax.set_xlim(low, high * 4)
        else:
            ax.set_xlim(0.0, (high or 1.0) * 1.18)
        if lines:
            ax.legend(fontsize=7, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncols=len(lines),
                      frameon=False)
    return fig


def _level(tr: Translate, level: str) -> str:
    """The statistical level (``1σ``) as the HTML plots write it in the report's language."""
    level_of = getattr(tr, "level", None)
    return level_of(level) if callable(level_of) else level


def _target(tr: Translate, target: float) -> tuple[float, str, str, float, str]:
    return (target, TARGET_RED, "--", 1.0, tr("plot_target", target=local(tr, f"{target:g}")))


def contribution_bars(doc: dict[str, Any], labels: dict[str, str], tr: Translate) -> bytes:
    """ΔA per term, largest on top, with its share of the variance, against the target."""
    terms = sorted((t for t in doc["terms"] if t["azimuth_error_arcmin"] is not None),
                   key=lambda t: t["azimuth_error_arcmin"])[::-1]
    req = doc.get("requirement")
    rows = [(labels[t["id"]], 0.0, t["azimuth_error_arcmin"], term_color(t["id"]),
             local(tr, f"{100 * t['share']:.1f} %")) for t in terms]
    lines = [_target(tr, req["azimuth_arcmin"])] if req else []
    return pdf_bytes(_bars(rows, tr("plot_delta_a", level=_level(tr, doc["statistical_level"])), lines))


def waterfall(doc: dict[str, Any], labels: dict[str, str], tr: Translate) -> bytes:
    """The RSS built up term by term (largest first, on top) to the total, against the target."""
    terms = sorted((t for t in doc["terms"] if (t["azimuth_error_arcmin"] or 0) > 0),
                   key=lambda t: -t["azimuth_error_arcmin"])
    req = doc.get("requirement")
    running = 0.0
    rows = []
    for t in terms:
        after = (running**2 + t["azimuth_error_arcmin"] ** 2) ** 0.5
        rows.append((labels[t["id"]], running, after, term_color(t["id"]), local(tr, f"{after:.3g}′")))
        running = after
    lines = [_target(tr, req["azimuth_arcmin"])] if req else []
    xlabel = tr("plot_cumulative_rss", level=_level(tr, doc["statistical_level"]))
    return pdf_bytes(_bars(rows, xlabel, lines))


def ratios(doc: dict[str, Any], labels: dict[str, str], tr: Translate, limit: float = 10.0) -> bytes:
    """Balanced tolerance / spec value per term on a log axis, largest on top, with the 1×
    and ``limit``× lines."""
    terms = sorted((t for t in doc["terms"] if t.get("ratio")), key=lambda t: t["ratio"])[::-1]
    rows = [(labels[t["id"]], 0.0, t["ratio"], term_color(t["id"]), local(tr, f"{t['ratio']:.3g}×"))
            for t in terms]
    lines = [(1.0, "#000000", "-", 1.0, tr("plot_ratio_one")),
             (limit, TARGET_RED, "--", 1.0, tr("plot_ratio_limit", limit=local(tr, f"{limit:g}")))]
    low = min([t["ratio"] for t in terms] + [1.0]) / 3
    return pdf_bytes(_bars(rows, tr("plot_ratio_axis"), lines, logx=True, x_min=low))


def _curves(series: Sequence[tuple[Sequence[float], Sequence[float], str, float, str]],
            xlabel: str, ylabel: str, logx: bool, tr: Translate, target: float | None,
            at: float | None = None) -> bytes:
    """Lines (x, y, colour, width, label) on a log y axis, the target across, the spec's
    value as a dotted vertical line; the legend outside on the right."""
    plt = pyplot()
    with plt.rc_context(PDF_STYLE):
        fig, ax = plt.subplots(figsize=(WIDTH_IN, 3.4))
        for x, y, color, width, label in series:
            ax.plot(x, [v if v > 0 else float("nan") for v in y], color=color, linewidth=width,
                    label=label)
        if target is not None:
            ax.axhline(target, color=TARGET_RED, linestyle="--", linewidth=1.0,
                       label=tr("plot_target", target=local(tr, f"{target:g}")))
        if at is not None:
            ax.axvline(at, color=MARKER_GREY, linestyle=":", linewidth=1.0,
                       label=tr("plot_spec_value", value=local(tr, f"{at:g}")))
        if logx:
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    return pdf_bytes(fig)


def _term_series(curve: dict[str, Any], labels: dict[str, str], term_ids: Sequence[str],
                 tr: Translate) -> list[tuple[Sequence[float], Sequence[float], str, float, str]]:
    series = [(curve["x"], curve["total_rss_arcmin"], "#000000", 2.0, tr("plot_total"))]
    return series + [(curve["x"], curve["terms"][tid], term_color(tid), 1.0, labels[tid])
                     for tid in term_ids]


def time_curve(doc: dict[str, Any], labels: dict[str, str], tr: Translate) -> bytes:
    """ΔA against alignment time (log): the total and each noise term."""
    curve = doc["curves"]["alignment_time"]
    noise = [tid for tid in curve["noise_terms"] if max(curve["terms"][tid]) > 0]
    req = doc.get("requirement")
    return _curves(_term_series(curve, labels, noise, tr), tr("axis_time"),
                   tr("plot_delta_a", level=_level(tr, doc["statistical_level"])), True, tr,
                   req["azimuth_arcmin"] if req else None,
                   doc["operating_point"]["alignment_time_s"])


def latitude_curve(doc: dict[str, Any], labels: dict[str, str], tr: Translate) -> bytes:
    """ΔA against latitude: the total and the three largest terms at the spec's latitude."""
    curve = doc["curves"]["latitude"]
    largest = sorted(doc["terms"], key=lambda t: -(t["azimuth_error_arcmin"] or 0))[:3]
    req = doc.get("requirement")
    ids = [t["id"] for t in largest if (t["azimuth_error_arcmin"] or 0) > 0]
    return _curves(_term_series(curve, labels, ids, tr), tr("axis_latitude"),
                   tr("plot_delta_a", level=_level(tr, doc["statistical_level"])), False, tr,
                   req["azimuth_arcmin"] if req else None,
                   abs(doc["operating_point"]["latitude_deg"]))


def procedure_curves(doc: dict[str, Any], tr: Translate) -> bytes:
    """Total ΔA against the dwell time per position, one line per procedure."""
    curve = doc["curves"]["procedures"]
    req = doc.get("requirement")
    series = [(curve["x"], totals, CYCLE[k % len(CYCLE)], 1.5, tr("plot_positions", name=plain(name)))
              for k, (name, totals) in enumerate(curve["totals_rss_arcmin"].items())]
    return _curves(series, tr("axis_dwell"), tr("plot_delta_a", level=_level(tr, doc["statistical_level"])),
                   True, tr, req["azimuth_arcmin"] if req else None)


def budget_figures(doc: dict[str, Any], tr: Translator) -> dict[str, bytes]:
    """The budget report's figures whose data the document holds (as the HTML report's
    :func:`gyroreq.report.render.budget_plots`), by name: PDF bytes."""
    validity = doc.get("validity") or {}
    if validity.get("status") in ("impossible", "gyrocompassing_impossible"):
        return {}  # no azimuth error means anything: nothing to draw
    labels = labels_for(doc, tr)
    out = {"contributions": contribution_bars(doc, labels, tr), "waterfall": waterfall(doc, labels, tr)}
    if any(t.get("ratio") for t in doc["terms"]):
        out["ratios"] = ratios(doc, labels, tr)
    if "curves" in doc:
        out["time"] = time_curve(doc, labels, tr)
        out["latitude"] = latitude_curve(doc, labels, tr)
        if "procedures" in doc["curves"]:
            out["procedures"] = procedure_curves(doc, tr)
    return {name: out[name] for name in BUDGET_FIGURES if name in out}


def histogram(doc: dict[str, Any], tr: Translator) -> bytes:
    """A simulation's distribution of ΔA with the analytic 1σ and 3σ marks."""
    from gyroreq.report.simulation_plots import histogram_axes

    plt = pyplot()
    with plt.rc_context(PDF_STYLE):
        fig, ax = plt.subplots(figsize=(WIDTH_IN, 3.4))
        histogram_axes(ax, doc, tr)
    return pdf_bytes(fig)


def noise_study(doc: dict[str, Any], tr: Translator) -> bytes:
    """A(t) of the noise study's first record per method, one panel per noise scenario."""
    from gyroreq.report.simulation_plots import noise_axes

    study = doc["noise_study"]
    plt = pyplot()
    with plt.rc_context(PDF_STYLE):
        fig, axes = plt.subplots(len(study["scenarios"]), 1, squeeze=False,
                                 figsize=(WIDTH_IN, 3.2 * len(study["scenarios"])),
                                 layout="constrained")
        for ax, scenario in zip(axes[:, 0], study["scenarios"], strict=True):
            noise_axes(ax, scenario, study["target_arcmin"], tr)
    return pdf_bytes(fig)


def simulation_figures(doc: dict[str, Any], tr: Translator) -> dict[str, bytes]:
    """A simulation's figures (the HTML page's): the histogram, and the noise study's A(t),
    labelled in ``tr``'s language."""
    out = {"histogram": histogram(doc, tr)} if doc.get("histogram") else {}
    if doc.get("noise_study"):
        out["noise"] = noise_study(doc, tr)
    return out


def pdf_figures(document: dict[str, Any], lang: str = "en") -> dict[str, bytes]:
    """The figures of ``document`` (by its ``kind``) as PDF bytes by name; none for a kind
    without figures here (a comparison, a sweep)."""
    kind = document.get("kind", "report")
    if kind == "report":
        return budget_figures(document, Translator(lang))
    if kind == "simulate":
        return simulation_figures(document, Translator(lang))
    return {}
