"""Render a report document with jinja2 templates (Markdown, HTML, LaTeX), as CSV or JSON.

The document is the plain dict of :mod:`gyroreq.report.document` (the JSON
contract). Templates receive:

``doc``
    that document;
``tr(key, **fields)``, ``term_name(id)``
    the wording in the report's language (:mod:`gyroreq.report.i18n`);
``lang``
    ``"en"``, ``"ru"`` or ``"uk"``;
``plots``
    for HTML, a dict of inline SVG strings by the document's kind (``contributions``,
    ``time``, ``latitude`` for a report; ``totals`` for a comparison; ``histogram``,
    ``noise`` for a simulation), else empty;
``standalone``
    for LaTeX, whether to wrap the table in a compilable document;
``version``
    the gyroreq version;

and the filters ``num`` (significant digits), ``g`` (a value as given), ``pct``
(fraction → percent) and, in LaTeX, ``tex`` (escape; applied to every output
automatically) and ``texurl`` (escape a URL and let it break across lines).
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from gyroreq import __version__
from gyroreq.numbers import format_number
from gyroreq.report.formats import spreadsheet_safe
from gyroreq.report.i18n import Translator

FORMATS = ("md", "html", "tex", "csv", "json", "reqs")
TEMPLATE_FILES = {"md": "report.md.j2", "html": "report.html.j2", "tex": "report.tex.j2"}
"""Templates of the budget report; a document of another ``kind`` (``compare``,
``simulate``) uses ``{kind}.{fmt}.j2``."""


def template_dir() -> Path:
    """Where the bundled templates are: inside the installed wheel, else the source tree."""
    packaged = Path(str(resources.files("gyroreq"))) / "templates"
    if packaged.is_dir():
        return packaged
    return Path(__file__).resolve().parents[2] / "templates"


def format_given(value: float | None) -> str:
    """A value as the user gave it (shortest round-trip form, e.g. 0.01, 1e-05)."""
    return "—" if value is None else f"{value:g}"


def format_percent(value: float | None, digits: int = 1) -> str:
    """A fraction as a percentage (— where there is none)."""
    return "—" if value is None else f"{100 * value:.{digits}f} %"


_LATEX_SPECIALS = {
    "\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
    "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
    "<": r"\textless{}", ">": r"\textgreater{}",
    "φ": r"$\varphi$", "√": r"$\sqrt{}$", "′": r"$'$", "″": r"$''$", "°": r"\textdegree{}",
    "²": r"\textsuperscript{2}", "³": r"\textsuperscript{3}", "⁷": r"\textsuperscript{7}",
    "⁰": r"\textsuperscript{0}", "¹": r"\textsuperscript{1}", "⁴": r"\textsuperscript{4}",
    "⁵": r"\textsuperscript{5}", "⁶": r"\textsuperscript{6}", "⁸": r"\textsuperscript{8}",
    "⁹": r"\textsuperscript{9}", "⁻": r"\textsuperscript{-}",
    "±": r"$\pm$", "≤": r"$\le$", "≥": r"$\ge$", "×": r"$\times$", "—": "---", "…": r"\dots{}",
    "∂": r"$\partial$", "·": r"$\cdot$", "∞": r"$\infty$",
}


_LATEX_CAPITAL_GREEK = {"Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi",
                        "Psi", "Omega"}


@lru_cache(maxsize=256)
def _latex_char(ch: str) -> str:
    if ch in _LATEX_SPECIALS:
        return _LATEX_SPECIALS[ch]
    if "\u0391" <= ch <= "\u03c9":  # Greek letters → math mode
        import unicodedata

        *_, case, _, name = unicodedata.name(ch).split(" ")
        name = name.capitalize() if case == "CAPITAL" else name.lower()
        if case == "CAPITAL" and name not in _LATEX_CAPITAL_GREEK:
            return unicodedata.normalize("NFKD", ch)  # Alpha looks like A
        return f"$\\{name}$"
    return ch


def latex_escape(text: object) -> str:
    """Escape LaTeX's special characters (and map Greek letters and symbols to math mode)."""
    return "".join(_latex_char(ch) for ch in str(text))


def latex_url(text: object) -> Any:
    """A URL as escaped LaTeX text that may break after its ``/``, ``.``, ``-``, ``_``, ``=``
    and ``&`` (for ``\\ttfamily`` provenance lines; no ``url`` package needed)."""
    from markupsafe import Markup

    out = []
    for ch in str(text):
        out.append(_latex_char(ch))
        if ch in "/.-_=&?":
            out.append(r"\allowbreak{}")
    return Markup("".join(out))


def _finalize_tex(value: object) -> object:
    from markupsafe import Markup

    if isinstance(value, Markup):
        return value
    return latex_escape(value if value is not None else "")


def _configure(env: Any) -> Any:
    env.filters["num"] = format_number
    env.filters["pct"] = format_percent
    env.filters["g"] = format_given
    env.filters["tex"] = latex_escape
    env.filters["texurl"] = latex_url
    return env


@lru_cache(maxsize=8)
def _environment(fmt: str, folder: str | None = None, sandboxed: bool = False) -> Any:
    import jinja2
    import jinja2.sandbox

    cls = jinja2.sandbox.SandboxedEnvironment if sandboxed else jinja2.Environment
    options: dict[str, Any] = {
        "loader": jinja2.FileSystemLoader(folder or str(template_dir())),
        "undefined": jinja2.StrictUndefined,
        "trim_blocks": True,
        "lstrip_blocks": True,
        "keep_trailing_newline": True,
        "autoescape": fmt == "html",
    }
    if fmt == "tex":
        # LaTeX uses {# … } freely: move jinja2 comments out of its way; escape every output.
        options.update(comment_start_string="((#", comment_end_string="#))",
                       finalize=_finalize_tex)
    if fmt == "md":
        options.update(finalize=_finalize_md)
    return _configure(cls(**options))


def _finalize_md(value: object) -> object:
    """Markdown output: a ``|`` in a value (a name, a vendor) is escaped so that it cannot
    shift a table's cells, and a line break becomes a space so that it cannot end a row."""
    if isinstance(value, str):
        return value.replace("|", "\\|").replace("\r\n", " ").replace("\n", " ").replace("\r", " ")
    return value


def _context(document: dict[str, Any], fmt: str, lang: str, standalone: bool) -> dict[str, Any]:
    tr = Translator(lang)
    plots: dict[str, str] = {}
    if fmt == "html":
        plots = html_plots(document, tr)
    return {"doc": document, "tr": tr, "term_name": tr.term_name, "lang": lang, "plots": plots,
            "standalone": standalone, "version": __version__}


PLOT_BUILDERS: dict[str, tuple[str, str]] = {
    "report": ("gyroreq.report.render", "budget_plots"),
    "simulate": ("gyroreq.report.simulation_plots", "inline_svgs"),
    "compare": ("gyroreq.report.compare_plots", "compare_plots"),
    "sweep": ("gyroreq.report.sweep_plots", "sweep_svgs"),
}
"""Document kind → (module, function(document, tr) → {name: SVG}); imported only when drawn."""


def html_plots(document: dict[str, Any], tr: Translator) -> dict[str, str]:
    """Inline SVG plots for the HTML rendering of a document of any kind."""
    from importlib import import_module

    builder = PLOT_BUILDERS.get(document.get("kind", "report"))
    if builder is None:
        return {}
    module, function = builder
    return getattr(import_module(module), function)(document, tr)


def budget_plots(document: dict[str, Any], tr: Translator) -> dict[str, str]:
    """The inline SVG plots of the budget report (those whose data the document holds): the
    contributions, ΔA(T), ΔA(φ) and, for the strict model, ΔA against dwell per procedure."""
    from gyroreq.report import plots

    labels = {t["id"]: f"{t['group']}: {tr.term_name(t['id'])}" for t in document["terms"]}
    validity = document.get("validity") or {}
    if validity.get("status") == "impossible":
        return {}  # no azimuth error means anything: nothing to draw
    out = {"contributions": plots.contribution_bars(document, labels, tr),
           "waterfall": plots.waterfall_plot(document, labels, tr)}
    if any(t.get("ratio") for t in document["terms"]):
        out["ratios"] = plots.ratio_plot(document, labels, tr)
    if "curves" in document:
        out["time"] = plots.time_plot(document, labels, tr)
        out["latitude"] = plots.latitude_plot(document, labels, tr)
        if "procedures" in document["curves"]:
            out["procedures"] = plots.procedure_plot(document, tr)
    return out


def csv_rows(document: dict[str, Any]) -> list[dict[str, Any]]:
    """The CSV rows of a document, by its ``kind``: one per candidate for ``compare``, else
    one per term; each row ends with the document's ``provenance`` (tool, spec_sha256,
    reference) when it has one, so a row copied elsewhere still says where it came from."""
    if document.get("kind") == "compare":
        rows = [compare_csv_row(c) for c in document["candidates"]]
    elif document.get("kind") == "sweep":
        rows = [sweep_csv_row(p, document["field"], document["unit"]) for p in document["points"]]
    else:
        rows = flatten_rows(document["terms"])
    prov = document.get("provenance")
    if prov:
        tail = {"tool": prov.get("tool"), "spec_sha256": prov.get("spec_sha256"),
                "reference": prov.get("reference")}
        rows = [{**row, **tail} for row in rows]
    return rows


def flatten_rows(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows with each mapping value spread into dotted columns, one level deep
    (``published: {text, arcmin, …}`` → ``published.text``, ``published.arcmin``, …), so a
    CSV cell never holds a Python dict. A key that is a mapping in any row is a mapping
    column in all: where a row has no value (``None``) its dotted cells stay empty."""
    nested = {k for row in rows for k, v in row.items() if isinstance(v, Mapping)}
    flat: list[dict[str, Any]] = []
    for row in rows:
        out: dict[str, Any] = {}
        for key, value in row.items():
            if isinstance(value, Mapping):
                out |= {f"{key}.{sub}": v for sub, v in value.items()}
            elif key not in nested or value is not None:
                out[key] = value
        flat.append(out)
    return flat


def sweep_csv_row(point: dict[str, Any], field: str, unit: str) -> dict[str, Any]:
    """One sweep point as a flat CSV row: the field's value, totals, verdict, each term's ΔA."""
    row = {f"{field} ({unit})": point["x"], "total_rss_arcmin": point["total_rss_arcmin"],
           "total_sum_arcmin": point["total_sum_arcmin"], "met": point["met"]}
    return row | {f"dA_arcmin.{tid}": v for tid, v in point["terms"].items()}


COMPARE_CSV_COLUMNS = ("rank", "name", "total_rss_arcmin", "met", "margin_arcmin", "dominant_term",
                       "readiness_time_s", "missing_terms", "exceeding", "total_sum_arcmin",
                       "binding_scenario")
"""The candidate columns of the compare CSV (the JSON contract's, lists joined with "; "),
followed by each term's ΔA (``dA_arcmin.<id>``, empty when the datasheets do not state it)."""


def compare_csv_row(candidate: dict[str, Any]) -> dict[str, Any]:
    """One compare candidate as a flat CSV row."""
    row = {k: candidate[k] for k in COMPARE_CSV_COLUMNS}
    row["missing_terms"] = "; ".join(candidate["missing_terms"])
    row["exceeding"] = "; ".join(f"{e['id']}={e['factor']:.4g}" for e in candidate["exceeding"])
    row |= {f"dA_arcmin.{t['id']}": t["azimuth_error_arcmin"] if t["given"] else None
            for t in candidate["terms"]}
    return row


def render_csv(document: dict[str, Any]) -> str:
    """One row per term with the JSON's term columns (SI and display units; a mapping such
    as ``published`` spread into dotted columns, :func:`flatten_rows`); for a
    comparison, one row per candidate (:func:`csv_rows`)."""
    rows = csv_rows(document)
    columns: list[str] = []
    for row in rows:
        columns += [k for k in row if k not in columns]
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: ("" if v is None else spreadsheet_safe(v)) for k, v in row.items()})
    return buf.getvalue()


def render(document: dict[str, Any], fmt: str, *, lang: str = "en", standalone: bool = False,
           template: str | Path | None = None) -> str:
    """Render ``document`` as ``fmt``; ``template`` is a user's own template (sandboxed)."""
    if template is not None:
        path = Path(template)
        env = _environment(fmt, str(path.resolve().parent), sandboxed=True)
        return env.get_template(path.name).render(**_context(document, fmt, lang, standalone))
    if fmt == "json":
        # allow_nan=False: NaN and ∞ are not JSON; a document must say null (and why)
        return json.dumps(document, indent=2, ensure_ascii=False, allow_nan=False) + "\n"
    if fmt == "csv":
        return render_csv(document)
    if fmt == "reqs":
        from gyroreq.report.requirements import render_requirements

        return render_requirements(document)
    template_name = TEMPLATE_FILES[fmt].replace("report", document.get("kind", "report"), 1)
    env = _environment(fmt)
    return env.get_template(template_name).render(**_context(document, fmt, lang, standalone))
