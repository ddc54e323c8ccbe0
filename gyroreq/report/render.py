"""Render a report document with jinja2 templates (Markdown, HTML, LaTeX), as CSV or JSON.

The document is the plain dict of :mod:`gyroreq.report.budget_document` (the JSON
contract). Templates receive:

``doc``
    that document;
``tr(key, **fields)``, ``term_name(id)``
    the wording in the report's language (:mod:`gyroreq.report.i18n`);
``term_groups(terms)``
    the groups of those terms in the registry's order (:func:`term_groups`): a table drawn
    group by group loops over them, never over a list of its own;
``lang``
    ``"en"``, ``"ru"`` or ``"uk"``;
``plots``
    for HTML, a dict of inline SVG strings by the document's kind (``contributions``,
    ``time``, ``latitude`` for a report; ``totals`` for a comparison; ``histogram``,
    ``noise`` for a simulation), else empty;
``standalone``
    for LaTeX, whether to wrap the table in a compilable document;
``scripts``
    for LaTeX, the scripts beyond Latin whose fonts the document needs (:func:`tex_scripts`);
``paper``
    ``"a4"`` or ``"letter"`` (``--paper``; by default A4 for ru/uk, letter for en,
    :func:`paper_size`): the LaTeX page and the HTML print stylesheet's ``@page``;
``figures``
    for LaTeX, the figures written beside the ``.tex`` (a folder or ``.zip`` bundle,
    :mod:`gyroreq.report.bundle`): their paths by name (``contributions`` →
    ``figures/contributions.pdf``), else empty;
``version``
    the gyroreq version;

and the filters ``num`` (significant digits), ``g`` (a value as given), ``numg`` (rounded to
significant digits, then as given), ``pct`` (fraction → percent), each in the report's
language in Markdown and HTML (a decimal comma and grouped thousands in ru/uk,
:func:`gyroreq.number_format.localize`; ``lnum``/``lg``/``lnumg``/``lpct`` are the localised forms
in every format, LaTeX's ``num`` staying locale-neutral), ``unit`` (an ASCII unit as Unicode
text, ``deg/sqrt(h)`` → ``°/√h``; ru ``°/√ч``), ``qty`` (``{{ t.value|g|qty(t.unit) }}``: the
number and its unit joined by a no-break space), ``siunit`` (``deg/h`` →
``\\degree\\per\\hour``) and ``siqty`` (``{{ t.value|siqty(t.unit) }}`` →
``\\SI{0.01}{\\degree\\per\\hour}``) for siunitx (:mod:`gyroreq.report.unit_text`),
``codes`` (a translated sentence's `code` spans as ``<code>`` in HTML), ``link``
(``title|link(url)``: a link in HTML and Markdown only when
the URL is http(s), else the title as text) and ``safe_url`` (the URL if http(s), else
None), and, in LaTeX, ``tex`` (escape; applied to every output automatically) and
``texurl`` (escape a URL and let it break across lines).

A user's own template (``--template``) runs in jinja2's sandbox with limits
(:mod:`gyroreq.report.sandbox`): its time, its output and the strings it builds, its lists and
integers; over one, :class:`gyroreq.report.sandbox.TemplateLimitError`.
"""

from __future__ import annotations

import csv
import io
import json
import re
from collections.abc import Callable, Iterable, Mapping
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any, cast

from gyroreq import __version__
from gyroreq.number_format import THIN_SPACE, format_number, localize
from gyroreq.report.formats import spreadsheet_safe
from gyroreq.report.i18n import LANGUAGES, Translator
from gyroreq.report.sandbox import guarded_finalize, render_limited, sandbox_class
from gyroreq.report.unit_text import NBSP, quantity, siunitx, siunitx_quantity, unit_text
from gyroreq.terms import groups_in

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


def format_given(value: float | None, lang: str = "en") -> str:
    """A value as the user gave it (shortest round-trip form, e.g. 0.01, 1e-05), in
    ``lang``'s convention (:func:`gyroreq.number_format.localize`)."""
    return "—" if value is None else localize(f"{value:g}", lang)


def format_rounded(value: float | None, digits: int = 6, lang: str = "en") -> str:
    """``value`` rounded to ``digits`` significant digits, then written as given (57, 0.5,
    9.81675): what ``num(6)|float|g`` wrote before numbers were localised."""
    if value is None:
        return "—"
    text = format_number(value, digits)
    try:
        return format_given(float(text), lang)
    except ValueError:
        return text


def format_percent(value: float | None, digits: int = 1, lang: str = "en", space: str = NBSP) -> str:
    """A fraction as a percentage (— where there is none), the sign after a no-break space."""
    return "—" if value is None else f"{localize(f'{100 * value:.{digits}f}', lang)}{space}%"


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


_PDFLATEX_COVERED = (
    "00A0-0125 0128-0137 0139-013E 0141-0148 014A-0165 0168-017E 0192 "
    "01C4-01D4 01E2-01E3 01E6-01EB 01F0 01F4-01F5 0218-021B 0232-0233 "
    "0237 02C6-02C7 02D8-02D9 02DB-02DD 0400-045F 0490-0493 0496-049D "
    "04A0-04A5 04AA-04AB 04AE-04B3 04B6-04BB 04C0-04C2 04D0-04DF "
    "04E2-04E9 04EC-04F5 04F8-04F9 1E02-1E03 1E0D 1E1E-1E21 1E25 "
    "1E30-1E31 1E37 1E43 1E45 1E47 1E5B 1E63 1E6D 1E8E-1E91 1E9E "
    "1EF2-1EF3 2010-2016 2018-201A 201C-201E 2020-2022 2030-2031 "
    "2039-203B 203D 2044 204E 2052 20A1 20A4 20A6 20A9 20AB-20AC 20B1 "
    "2103 2116-2117 211E 2120 2122 2126-2127 212E 2190-2193 2422-2423 "
    "25E6 25EF 266A 27E8-27E9 FB00-FB06"
)
"""The characters beyond ASCII that pdfLaTeX's ``inputenc`` maps for the font encodings the
standalone documents load (T1, TS1, and T2A for Cyrillic: the ``t1enc.dfu``, ``ts1enc.dfu``,
``t2aenc.dfu`` tables of TeX Live), as ranges; :func:`latex_escape` writes any other
character as one of these, a math symbol or ``\\texttt{U+XXXX}``."""


def _ranges(spec: str) -> frozenset[str]:
    out: set[str] = set()
    for item in spec.split():
        first, _, last = item.partition("-")
        out.update(chr(c) for c in range(int(first, 16), int(last or first, 16) + 1))
    return frozenset(out)


_COVERED = _ranges(_PDFLATEX_COVERED)

_LATEX_SPECIALS |= {
    "\u2212": "$-$", "≈": r"$\approx$", "≠": r"$\neq$", "∓": r"$\mp$", "∆": r"$\Delta$",
    "∑": r"$\sum$", "∫": r"$\int$", "∝": r"$\propto$", "∼": r"$\sim$", "≪": r"$\ll$",
    "≫": r"$\gg$", "∈": r"$\in$", "⋅": r"$\cdot$",
    "ς": r"$\varsigma$", "ϑ": r"$\vartheta$", "ϕ": r"$\phi$", "ϖ": r"$\varpi$", "ϱ": r"$\varrho$",
    "ϵ": r"$\epsilon$", "ο": "o",
}

_LATEX_GREEK = {
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lamda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi", "omega",
}
"""Greek letters by their Unicode name (``lamda``), each a math-mode command of LaTeX."""

_LATEX_CAPITAL_GREEK = {"Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi",
                        "Psi", "Omega"}

_GREEK_AS_LATIN = dict(zip("ΑΒΕΖΗΙΚΜΝΟΡΤΧ", "ABEZHIKMNOPTX", strict=True))
"""Capital Greek letters LaTeX has no command for: they look like these Latin ones."""

_LATEX_ACCENTS = {
    "\u0300": "`", "\u0301": "'", "\u0302": "^", "\u0303": "~", "\u0304": "=", "\u0306": "u",
    "\u0307": ".", "\u0308": '"', "\u030a": "r", "\u030b": "H", "\u030c": "v", "\u0323": "d",
    "\u0327": "c", "\u0328": "k", "\u0331": "b",
}
"""Combining marks → LaTeX accent commands (for letters with no precomposed character)."""


def _greek(ch: str) -> str | None:
    """A Greek letter in math mode (or its Latin look-alike); None if ``ch`` is not one."""
    import unicodedata

    base = unicodedata.normalize("NFD", ch)[0]  # ά → α: LaTeX's math Greek has no tonos
    if base in _GREEK_AS_LATIN:
        return _GREEK_AS_LATIN[base]
    if base in _LATEX_SPECIALS:
        return _LATEX_SPECIALS[base]
    words = unicodedata.name(base, "").split()
    if words[:1] != ["GREEK"] or len(words) != 4 or words[2] != "LETTER":
        return None
    name = words[3].lower()
    if name not in _LATEX_GREEK:
        return None
    name = "lambda" if name == "lamda" else name
    if words[1] == "CAPITAL":
        name = name.capitalize()
        return f"$\\{name}$" if name in _LATEX_CAPITAL_GREEK else None
    return f"$\\{name}$"


@lru_cache(maxsize=1024)
def _latex_char(ch: str) -> str:
    """One character as pdfLaTeX text: itself, an escape, a math symbol or a code point."""
    import unicodedata

    if ch in _LATEX_SPECIALS:
        return _LATEX_SPECIALS[ch]
    if " " <= ch <= "~" or ch in _COVERED:
        return ch
    category = unicodedata.category(ch)
    if category in ("Cc", "Zl", "Zp", "Zs"):
        return " "  # a line break or tab in a name: a \par in a table cell or heading breaks LaTeX
    if category in ("Cf", "Mn", "Me"):
        return ""  # format characters (bidi marks, zero-width joiners), stray combining marks
    if "\u0370" <= ch <= "\u03ff" or "\u1f00" <= ch <= "\u1fff":
        greek = _greek(ch)
        if greek is not None:
            return greek
    compatible = unicodedata.normalize("NFKC", ch)  # ① → 1, ﬁ, full-width and styled letters
    if compatible != ch and all(c in _COVERED or " " <= c <= "~" for c in compatible):
        return "".join(_latex_char(c) for c in compatible)
    decomposed = unicodedata.normalize("NFD", ch)  # a letter with accents: \'{\v{x}}
    if len(decomposed) > 1 and (" " <= decomposed[0] <= "~" or decomposed[0] in _COVERED) \
            and all(m in _LATEX_ACCENTS for m in decomposed[1:]):
        return _accented(_latex_char(decomposed[0]), decomposed[1:])
    return rf"\texttt{{U+{ord(ch):04X}}}"  # no loaded font has it (CJK, emoji, Hebrew, …)


def _accented(base: str, marks: str) -> str:
    for mark in marks:
        base = f"\\{_LATEX_ACCENTS[mark]}{{{base}}}"
    return base


def latex_escape(text: object) -> str:
    """``text`` as pdfLaTeX text that compiles whatever it holds.

    LaTeX's special characters are escaped; Greek letters and symbols become math mode;
    line breaks, tabs and other control characters become spaces (a blank line is a
    ``\\par``, which breaks a table cell or a heading); Latin letters with combining
    accents become accent commands (a stress mark on a Cyrillic letter is left out); a
    character that no font of the standalone documents has (CJK, emoji, Hebrew, …) becomes
    its code point, ``\\texttt{U+1F600}``. Latin and Cyrillic letters stay themselves, so
    the PDF's text layer keeps them searchable.
    """
    import unicodedata

    out: list[str] = []
    letter = False  # whether out[-1] is a letter (that a following combining mark accents)
    for ch in unicodedata.normalize("NFC", str(text)):
        if letter and ch in _LATEX_ACCENTS:
            out[-1] = _accented(out[-1], ch)  # q̃ has no precomposed character: \~{q}
            continue
        piece = _latex_char(ch)
        if _is_math(piece) and out and _is_math(out[-1]):
            out[-1] = out[-1][:-1] + piece[1:]  # one math run: $\Gamma\rho$, not $\Gamma$$\rho$
        else:
            out.append(piece)
        # a stress mark on a Cyrillic letter is left out: an accent command there would split
        # the word in the PDF's text layer (Р´езус), and the word would not be found
        letter = piece == ch and ch.isalpha() and not "\u0400" <= ch <= "\u052f"
    return "".join(out)


def _is_math(piece: str) -> bool:
    return len(piece) > 2 and piece[0] == "$" and piece[-1] == "$"


def tex_scripts(document: object) -> frozenset[str]:
    """The scripts of the strings in ``document`` that need a font encoding of their own in
    a standalone LaTeX document: ``{"cyrillic"}`` or none (Latin is always there; Greek is
    typeset in math mode; other scripts are written as code points)."""
    found: set[str] = set()
    stack = [document]
    while stack and not found:
        item = stack.pop()
        if isinstance(item, str):
            if any("\u0400" <= ch <= "\u052f" for ch in item):
                found.add("cyrillic")
        elif isinstance(item, Mapping):
            stack += [*item.keys(), *item.values()]
        elif isinstance(item, list | tuple):
            stack += item
    return frozenset(found)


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


LINK_SCHEMES = ("http", "https")
"""The URL schemes a report writes as a link; any other URL (``javascript:``, ``data:``,
``vbscript:``, ``file:``, a relative or scheme-relative ``//host``) is shown as text only."""

_URL_UNSAFE = {c: f"%{c:02X}" for c in [*range(0x21), 0x22, 0x3C, 0x3E, 0x60, 0x7F]}
"""Characters percent-encoded in a link's URL: controls, space, ``"``, ``<``, ``>``, backtick."""


def safe_url(url: object) -> str | None:
    """``url`` as a link target if it is an absolute http(s) URL, else None.

    The scheme is read as a browser reads it (WHATWG URL): leading and trailing controls
    and spaces are stripped and tabs and line breaks removed anywhere, so that
    ``" JaVa\\tScRiPt:…"`` is recognised for the ``javascript:`` URL it is. The result is
    that cleaned URL with any remaining control character, space, quote, angle bracket or
    backtick percent-encoded (they cannot end an attribute or a Markdown link).
    """
    if not isinstance(url, str):
        return None
    text = url.strip("".join(map(chr, range(0x21)))).replace("\t", "").replace("\n", "")
    text = text.replace("\r", "")
    scheme, colon, _ = text.partition(":")
    if not colon or scheme.lower() not in LINK_SCHEMES:
        return None
    return text.translate(_URL_UNSAFE)


def _link(text: object, url: object, fmt: str) -> Any:
    """``text`` as a link to ``url`` in ``fmt`` (html: ``<a href>``, md: ``[text](url)``), or
    as plain text when :func:`safe_url` refuses the URL (shown as code in Markdown)."""
    from markupsafe import Markup, escape

    href = safe_url(url)
    if fmt == "html":
        if href is None:
            return escape(text)
        return Markup('<a href="{}">{}</a>').format(href, text)
    if fmt == "md":
        label = re.sub(r"([\\\[\]])", r"\\\1", str(text))
        if href is None:
            shown = "".join(c for c in str(url).strip() if c.isprintable()).replace("`", "%60")
            return f"{label} (`{shown}`)"
        return f"[{label}]({href.replace('(', '%28').replace(')', '%29')})"
    return str(text)


def _finalize_tex(value: object) -> object:
    from markupsafe import Markup

    if isinstance(value, Markup):
        return value
    return latex_escape(value if value is not None else "")


def _lang(context: Any) -> str:
    """The language of the template rendering ``context`` (its ``lang``; English if none)."""
    lang = context.get("lang") if context is not None else None
    return lang if isinstance(lang, str) and lang in LANGUAGES else "en"


def _tex_number(text: str) -> Any:
    """A localised number as LaTeX (its thousands separator a thin space ``\\,``)."""
    from markupsafe import Markup

    return Markup(r"\,".join(latex_escape(part) for part in text.split(THIN_SPACE)))


def _number_filters(fmt: str) -> dict[str, Callable[..., Any]]:
    """The number and unit filters of ``fmt``, each reading the template's ``lang``.

    Markdown and HTML: ``num``, ``g``, ``numg``, ``pct`` write numbers in the report's
    language (decimal comma and grouped thousands in ru/uk); ``unit`` writes a unit as
    Unicode text (:func:`gyroreq.report.unit_text.unit_text`), ``qty`` a number with its unit
    (``{{ t.value|g|qty(t.unit) }}``: ``0,01 °/ч``, joined by a no-break space). LaTeX:
    ``num``, ``g``, ``numg``, ``pct`` stay locale-neutral (as they were); ``lnum``, ``lg``,
    ``lpct`` are the localised ones (thin space ``\\,``), and ``siunit`` (``deg/h`` →
    ``\\degree\\per\\hour``) and ``siqty`` (``{{ t.value|siqty(t.unit) }}`` →
    ``\\SI{0.01}{\\degree\\per\\hour}``, the number locale-neutral for siunitx to typeset)
    write siunitx. Every filter exists in every format (``l*`` = the localised form)."""
    from functools import partial

    import jinja2
    from markupsafe import Markup

    local = fmt != "tex"

    def wrap(text: str) -> Any:
        return text if fmt != "tex" else _tex_number(text)

    @jinja2.pass_context
    def lnum(context: Any, value: float | None, digits: int = 3) -> Any:
        return wrap(format_number(value, digits, _lang(context)))

    @jinja2.pass_context
    def lg(context: Any, value: float | None) -> Any:
        return wrap(format_given(value, _lang(context)))

    @jinja2.pass_context
    def lnumg(context: Any, value: float | None, digits: int = 6) -> Any:
        return wrap(format_rounded(value, digits, _lang(context)))

    @jinja2.pass_context
    def lpct(context: Any, value: float | None, digits: int = 1) -> Any:
        return wrap(format_percent(value, digits, _lang(context)))

    @jinja2.pass_context
    def unit(context: Any, text: str | None) -> str:
        return unit_text(text, _lang(context))

    @jinja2.pass_context
    def qty(context: Any, number: object, text: str | None) -> str:
        shown = number if isinstance(number, str) else format_given(
            cast(float, number), _lang(context) if local else "en")
        return quantity(shown, text, _lang(context))

    def siunit(text: str | None) -> Any:
        return Markup(siunitx(text)) if fmt == "tex" else siunitx(text)

    def siqty(value: float | None, text: str | None, digits: int | None = None) -> Any:
        if value is None:
            return "—"
        number = format_given(value) if digits is None else format_number(value, digits)
        out = siunitx_quantity(number, text)
        return Markup(out) if fmt == "tex" else out

    filters: dict[str, Callable[..., Any]] = {
        "lnum": lnum, "lg": lg, "lnumg": lnumg, "lpct": lpct, "unit": unit, "qty": qty,
        "siunit": siunit, "siqty": siqty}
    if local:
        filters |= {"num": lnum, "g": lg, "numg": lnumg, "pct": lpct}
    else:
        filters |= {"num": format_number, "g": format_given, "numg": format_rounded,
                    "pct": partial(format_percent, space=" ")}
    return filters


def _code_spans(text: object, fmt: str) -> Any:
    """A translated sentence's `code` spans (term ids, spec fields) as ``<code>`` in HTML (the
    rest escaped); as written in the other formats."""
    if fmt != "html":
        return text
    from markupsafe import Markup, escape

    parts = str(text).split("`")
    if len(parts) % 2 == 0:  # an unpaired backtick: no code span
        return escape(text)
    return Markup("").join(escape(p) if i % 2 == 0 else Markup("<code>{}</code>").format(p)
                           for i, p in enumerate(parts))


def _configure(env: Any, fmt: str) -> Any:
    from functools import partial

    env.filters.update(_number_filters(fmt))
    env.filters["codes"] = partial(_code_spans, fmt=fmt)
    env.filters["tex"] = latex_escape
    env.filters["texurl"] = latex_url
    env.filters["safe_url"] = safe_url
    env.filters["link"] = partial(_link, fmt=fmt)
    return env


@lru_cache(maxsize=8)
def _environment(fmt: str, folder: str | None = None, sandboxed: bool = False) -> Any:
    import jinja2

    cls = sandbox_class() if sandboxed else jinja2.Environment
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
    if sandboxed:
        options["finalize"] = guarded_finalize(options.get("finalize"), fmt)
    env = _configure(cls(**options), fmt)
    if sandboxed:
        env.guard_filters()
    return env


def _finalize_md(value: object) -> object:
    """Markdown output: a ``|`` in a value (a name, a vendor) is escaped so that it cannot
    shift a table's cells, and a line break becomes a space so that it cannot end a row."""
    if isinstance(value, str):
        return value.replace("|", "\\|").replace("\r\n", " ").replace("\n", " ").replace("\r", " ")
    return value


PAPER_SIZES = ("a4", "letter")
"""The page sizes of ``--paper``."""


def paper_size(paper: str | None, lang: str) -> str:
    """``paper`` (one of :data:`PAPER_SIZES`), or the default for ``lang``: A4 for ru/uk,
    letter for en."""
    if paper is None:
        return "a4" if lang in ("ru", "uk") else "letter"
    if paper not in PAPER_SIZES:
        raise ValueError(f"unknown paper size {paper!r}; expected one of {', '.join(PAPER_SIZES)}")
    return paper


def _context(document: dict[str, Any], fmt: str, lang: str, standalone: bool,
             paper: str | None = None,
             figures: Mapping[str, str] | None = None) -> dict[str, Any]:
    tr = Translator(lang)
    plots: dict[str, str] = {}
    if fmt == "html":
        plots = html_plots(document, tr)
    scripts = tex_scripts(document) if fmt == "tex" else frozenset()
    return {"doc": document, "tr": tr, "term_name": tr.term_name, "term_groups": term_groups,
            "lang": lang, "plots": plots,
            "standalone": standalone, "scripts": scripts, "version": __version__,
            "paper": paper_size(paper, lang), "figures": dict(figures or {})}


def term_groups(terms: Iterable[Mapping[str, Any]]) -> tuple[str, ...]:
    """The groups of a document's ``terms`` in the registry's order
    (:func:`gyroreq.terms.groups_in`): the tables that list their terms group by group loop
    over these, so that no group a document counts goes without its rows."""
    return groups_in(str(t["group"]) for t in terms)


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
    if validity.get("status") in ("impossible", "gyrocompassing_impossible"):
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
           template: str | Path | None = None, paper: str | None = None,
           figures: Mapping[str, str] | None = None) -> str:
    """Render ``document`` as ``fmt``; ``template`` is a user's own template (sandboxed);
    ``paper`` and ``figures``: the templates' variables of those names."""
    if template is not None:
        path = Path(template)
        env = _environment(fmt, str(path.resolve().parent), sandboxed=True)
        return render_limited(env, path.name,
                               _context(document, fmt, lang, standalone, paper, figures))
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
    return env.get_template(template_name).render(**_context(document, fmt, lang, standalone,
                                                             paper, figures))
