"""The HTML page of ``gyroreq allan --html``: the page result of
:func:`gyroreq.analyses.allan.page_result` rendered with ``templates/allan.html.j2`` in the
page's language (:mod:`gyroreq.report.i18n`)."""

from __future__ import annotations

from typing import Any

from gyroreq import __version__
from gyroreq.number_format import localize
from gyroreq.report.i18n import Translator
from gyroreq.report.render import _environment


def _duration(seconds: float) -> tuple[str, str]:
    """A record's length: hours from an hour up, else seconds (4 significant digits)."""
    return (f"{seconds / 3600:.4g}", "h") if seconds >= 3600 else (f"{seconds:.4g}", "s")


def render_allan_page(page: dict[str, Any], lang: str = "en") -> str:
    """``page`` (:func:`gyroreq.analyses.allan.page_result`) as a self-contained HTML page in
    ``lang``: the log, the fitted coefficients, the mask's verdict, the plot and the points.
    Numbers keep the digits the page has always shown (``fmt``: a Python format spec), with
    the language's decimal comma in ru/uk."""
    tr = Translator(lang)

    def fmt(value: float, spec: str) -> str:
        return localize(format(value, spec), lang)

    def duration(seconds: float) -> str:
        number, unit = _duration(seconds)
        return tr.qty(localize(number, lang), unit)

    return _environment("html").get_template("allan.html.j2").render(
        page=page, tr=tr, lang=lang, version=__version__, fmt=fmt, duration=duration)
