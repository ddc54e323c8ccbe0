"""The inline SVG plot of ``gyroreq sweep`` in HTML: total and largest terms against the field."""

from __future__ import annotations

from typing import Any

from gyroreq.report.i18n import Translator
from gyroreq.report.plot_text import plain


def sweep_svgs(doc: dict[str, Any], tr: Translator) -> dict[str, str]:
    """{"sweep": SVG} drawn from the document's points (log ΔA; log x when log-spaced)."""
    from gyroreq.report.plots import STYLE, figure_svg, localize_svg, pyplot, term_color

    plt = pyplot()
    xs = [p["x"] for p in doc["points"]]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots()
        combine = doc["requirement"]["combine"] if doc["requirement"] else "rss"
        key = "total_sum_arcmin" if combine == "sum" else "total_rss_arcmin"
        ax.plot(xs, [p[key] for p in doc["points"]], color="black", lw=2,
                label=tr("total_sum") if combine == "sum" else tr("plot_total"))
        for tid in doc["shown_terms"]:  # a zero is masked (a gap), never clamped onto the log axis
            ax.plot(xs, [p["terms"][tid] if p["terms"][tid] > 0 else float("nan")
                         for p in doc["points"]], lw=1, color=term_color(tid),
                    label=f"{tr('plot_group_' + tid.split('.')[0])}: {tr.term_name(tid)}")
        if doc["requirement"]:
            target = doc["requirement"]["azimuth_arcmin"]
            ax.axhline(target, color="#d62728", ls="--", lw=1,
                       label=tr("plot_target", target=tr.given(target)))
            for a, b in zip(doc["points"], doc["points"][1:], strict=False):  # verdict crossings
                if a["met"] is not None and b["met"] is not None and a["met"] != b["met"]:
                    ax.axvline((a["x"] + b["x"]) / 2, color="#7f7f7f", ls=":", lw=1)
        positive = all(x > 0 for x in xs)
        if positive and xs[-1] / xs[0] > 20:
            ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(plain(f"{tr.field(doc['field'])}, {tr.unit(doc['unit'])}"))
        ax.set_ylabel(tr("plot_delta_a", level=tr.level(doc["statistical_level"])))
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # outside the data
        return {"sweep": localize_svg(figure_svg(fig), tr)}
