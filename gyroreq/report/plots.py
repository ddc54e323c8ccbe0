"""Inline SVG plots for the HTML report.

The plots draw what the document holds; they compute nothing but layout. The six plots of
the budget report are written as plain SVG by the small chart writer below (pure Python,
no import beyond the standard library: an HTML report costs little more than a Markdown
one); :func:`pyplot` and :func:`figure_svg` give matplotlib (Agg) to the other documents'
plots and to the PNG/PDF outputs, imported on first use only, so text reports never pay
for it.
"""

from __future__ import annotations

import io
import re
from collections.abc import Callable
from typing import Any

from gyroreq.number_format import localize
from gyroreq.report.svg_charts import (
    CYCLE,
    DASHED,
    DOTTED,
    MARKER_GREY,
    TARGET_RED,
    Bar,
    Line,
    Series,
    bar_chart,
    curve_chart,
    data_limits,
)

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




_SVG_TEXT = re.compile(r"(<(?:text|tspan)\b[^>]*>)([^<]*)")
_PLAIN_NUMBER = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w.])")


def lang_of(tr: Callable[..., str]) -> str:
    """The language of a translator (English for a bare callable)."""
    lang = getattr(tr, "lang", "en")
    return lang if isinstance(lang, str) else "en"


def local(tr: Callable[..., str], text: str) -> str:
    """A number written in plain notation (``f"{x:g}"``) in the translator's language."""
    return localize(text, lang_of(tr))


def localize_svg(svg: str, tr: Callable[..., str]) -> str:
    """The numbers of an SVG's text (tick labels, bar labels) in the translator's language:
    ``0,5`` and ``70,7 %`` in ru/uk (the plots are drawn with plain numbers)."""
    lang = lang_of(tr)
    if lang == "en":
        return svg

    def texts(match: re.Match[str]) -> str:
        body = _PLAIN_NUMBER.sub(lambda m: localize(m.group(0), lang), match.group(2))
        return match.group(1) + body

    return _SVG_TEXT.sub(texts, svg)


def term_labels(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str]) -> dict[str, str]:
    """The plots' term labels (``gyro: run-to-run bias``) in the translator's language: the
    given ones in English, else the group's word and the term's name from the tables."""
    if lang_of(tr) == "en" or not hasattr(tr, "term_name"):
        return labels
    names = {t["id"]: f"{tr('plot_group_' + t['group'])}: {tr.term_name(t['id'])}"
             for t in doc.get("terms", [])}
    return {**labels, **names}


def _target_line(tr: Callable[..., str], target: float) -> Line:
    return Line(TARGET_RED, 1.0, DASHED, tr("plot_target", target=local(tr, f"{target:g}")))


def contribution_bars(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str]) -> str:
    """Sorted horizontal bars of ΔA per term (largest on top), with its share of the variance
    and the target."""
    terms = sorted((t for t in doc["terms"] if t["azimuth_error_arcmin"] is not None),
                   key=lambda t: t["azimuth_error_arcmin"])[::-1]
    values = [t["azimuth_error_arcmin"] for t in terms]
    req = doc.get("requirement")
    labels = term_labels(doc, labels, tr)
    bars = [Bar(labels[t["id"]], 0.0, t["azimuth_error_arcmin"], term_color(t["id"]),
                f"{100 * t['share']:.1f} %") for t in terms]
    lines = [(_target_line(tr, req["azimuth_arcmin"]), req["azimuth_arcmin"])] if req else []
    high = max([*values, req["azimuth_arcmin"] if req else 0]) * 1.25 or 1
    return localize_svg(bar_chart(bars, tr("plot_delta_a", level=_level(tr, doc["statistical_level"])),
                                  lines, (0.0, high)), tr)


def _level(tr: Callable[..., str], level: str) -> str:
    level_of = getattr(tr, "level", None)
    return level_of(level) if callable(level_of) else level


def _curve_plot(curve: dict[str, Any], labels: dict[str, str], term_ids: list[str], xlabel: str,
                level: str, target: float | None, logx: bool, tr: Callable[..., str],
                at: float | None = None) -> str:
    series = [Series(curve["x"], curve["total_rss_arcmin"], Line("#000000", 2.0, None, tr("plot_total")))]
    series += [Series(curve["x"], curve["terms"][tid], Line(term_color(tid), 1.0, None, labels[tid]))
               for tid in term_ids]
    return localize_svg(curve_chart(
        series, xlabel, tr("plot_delta_a", level=_level(tr, level)), logx,
        _target_line(tr, target) if target is not None else None, target,
        Line(MARKER_GREY, 1.0, DOTTED, tr("plot_spec_value", value=local(tr, f"{at:g}")))
        if at is not None else None, at), tr)


def time_plot(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str]) -> str:
    """ΔA against alignment time: total and each noise term."""
    curve = doc["curves"]["alignment_time"]
    noise = [tid for tid in curve["noise_terms"]
             if max(curve["terms"][tid]) > 0]
    req = doc.get("requirement")
    labels = term_labels(doc, labels, tr)
    return _curve_plot(curve, labels, noise, tr("axis_time"), doc["statistical_level"],
                       req["azimuth_arcmin"] if req else None, logx=True, tr=tr,
                       at=doc["operating_point"]["alignment_time_s"])


def latitude_plot(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str]) -> str:
    """ΔA against latitude 0–80°: total and the three largest terms at the spec's latitude."""
    curve = doc["curves"]["latitude"]
    # a term whose own first-order figure means nothing (null) has no place among the largest
    shown = [t for t in doc["terms"] if (t["azimuth_error_arcmin"] or 0) > 0]
    largest = sorted(shown, key=lambda t: -t["azimuth_error_arcmin"])[:3]
    req = doc.get("requirement")
    labels = term_labels(doc, labels, tr)
    return _curve_plot(curve, labels, [t["id"] for t in largest],
                       tr("axis_latitude"), doc["statistical_level"],
                       req["azimuth_arcmin"] if req else None, logx=False, tr=tr,
                       at=abs(doc["operating_point"]["latitude_deg"]))


def procedure_plot(doc: dict[str, Any], tr: Callable[..., str]) -> str:
    """Total ΔA against the dwell time per position, one line per procedure (1, 2, 4 positions)."""
    curve = doc["curves"]["procedures"]
    req = doc.get("requirement")
    series = [Series(curve["x"], totals, Line(CYCLE[k % len(CYCLE)], 1.5, None,
                                              tr("plot_positions", name=name)))
              for k, (name, totals) in enumerate(curve["totals_rss_arcmin"].items())]
    target = req["azimuth_arcmin"] if req else None
    return localize_svg(curve_chart(
        series, tr("axis_dwell"), tr("plot_delta_a", level=_level(tr, doc["statistical_level"])),
        True, _target_line(tr, target) if target is not None else None, target), tr)


def waterfall_plot(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str]) -> str:
    """The RSS built up term by term (largest first, on top) to the total, against the target:
    each bar runs from the RSS of the larger terms to the RSS with this one added."""
    terms = sorted((t for t in doc["terms"] if (t["azimuth_error_arcmin"] or 0) > 0),
                   key=lambda t: -t["azimuth_error_arcmin"])
    req = doc.get("requirement")
    labels = term_labels(doc, labels, tr)
    running = 0.0
    bars = []
    for t in terms:
        after = (running**2 + t["azimuth_error_arcmin"] ** 2) ** 0.5
        bars.append(Bar(labels[t["id"]], running, after, term_color(t["id"]), f"{after:.3g}′"))
        running = after
    lines = [(_target_line(tr, req["azimuth_arcmin"]), req["azimuth_arcmin"])] if req else []
    _, high = data_limits([running, *(at for _, at in lines)], False, zero=True)
    return localize_svg(bar_chart(bars, tr("plot_cumulative_rss",
                                     level=_level(tr, doc["statistical_level"])), lines,
                                  (0.0, high), columns=2), tr)


def ratio_plot(doc: dict[str, Any], labels: dict[str, str], tr: Callable[..., str],
               limit: float = 10.0) -> str:
    """Balanced tolerance / spec value per term on a log axis (largest on top), with 1× and
    ``limit``× lines: right of 1× the spec is tighter than the balance needs, right of
    ``limit``× over-specified."""
    terms = sorted((t for t in doc["terms"] if t.get("ratio")), key=lambda t: t["ratio"])[::-1]
    labels = term_labels(doc, labels, tr)
    lines = [(Line("#000000", 1.0, None, tr("plot_ratio_one")), 1.0),
             (Line(TARGET_RED, 1.0, DASHED, tr("plot_ratio_limit", limit=local(tr, f"{limit:g}"))),
              limit)]
    x_range = data_limits([*(t["ratio"] for t in terms), 1.0, limit], True)
    bars = [Bar(labels[t["id"]], 0.0, t["ratio"], term_color(t["id"]), f"{t['ratio']:.3g}×")
            for t in terms]
    return localize_svg(bar_chart(bars, tr("plot_ratio_axis"), lines, x_range, logx=True,
                                  columns=2), tr)
