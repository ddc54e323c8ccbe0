"""Render a report document with jinja2 templates (Markdown, HTML, LaTeX), as CSV or JSON.

The document is the plain dict of :mod:`gyroreq.report.document` (the JSON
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
:func:`gyroreq.numbers.localize`; ``lnum``/``lg``/``lnumg``/``lpct`` are the localised forms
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

A user's own template (``--template``) runs in jinja2's sandbox with limits: its time
(:data:`TEMPLATE_TIME_LIMIT_S`), its output and the strings it builds
(:data:`TEMPLATE_OUTPUT_LIMIT`), its lists (:data:`TEMPLATE_ITEMS_LIMIT`) and integers
(:data:`TEMPLATE_INT_BITS_LIMIT`); over one, :class:`TemplateLimitError`.
"""

from __future__ import annotations

import csv
import io
import json
import re
import time
from collections.abc import Callable, Iterable, Mapping
from contextvars import ContextVar
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any, cast

from gyroreq import __version__
from gyroreq.numbers import THIN_SPACE, format_number, localize
from gyroreq.report.formats import spreadsheet_safe
from gyroreq.report.i18n import LANGUAGES, Translator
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
    ``lang``'s convention (:func:`gyroreq.numbers.localize`)."""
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

    cls = _sandbox_class() if sandboxed else jinja2.Environment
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
        options["finalize"] = _guarded_finalize(options.get("finalize"), fmt)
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


# --- user templates (--template): the sandbox and its limits ----------------------------

TEMPLATE_TIME_LIMIT_S = 10.0
"""The wall time a user template may take to render."""
TEMPLATE_OUTPUT_LIMIT = 50_000_000
"""The characters a user template may write, and the longest string it may build."""
TEMPLATE_ITEMS_LIMIT = 1_000_000
"""The items of the longest list, tuple, dict or set a user template may build."""
TEMPLATE_INT_BITS_LIMIT = 1 << 16
"""The bits of the largest integer a user template may compute (about 19 700 digits)."""


class TemplateLimitError(Exception):
    """A user template went over a limit of the sandbox: its time, its output, or the size of
    a value it builds. ``lineno`` is the template's line where it is known."""

    def __init__(self, message: str, lineno: int | None = None) -> None:
        super().__init__(message)
        self.lineno = lineno


class _Deadline(BaseException):
    """Raised in the rendering thread when the time is up (a BaseException, so that no
    ``except Exception`` in jinja2 or in a filter can swallow it)."""


@dataclass
class _Budget:
    """One render's deadline and the characters written so far."""

    deadline: float
    written: int = 0


_BUDGET: ContextVar[_Budget | None] = ContextVar("gyroreq_template_budget", default=None)


def _time_message() -> str:
    return f"took over {TEMPLATE_TIME_LIMIT_S:g} s (the time limit of a template)"


def _tick() -> None:
    """The deadline, checked at each call, filter, operator and write of a user template (the
    watchdog of :func:`_with_deadline` also stops a loop that does none of these)."""
    budget = _BUDGET.get()
    if budget is not None and time.monotonic() > budget.deadline:
        raise TemplateLimitError(_time_message())


def _check_length(n: int) -> None:
    if n > TEMPLATE_OUTPUT_LIMIT:
        raise TemplateLimitError(f"a string of over {TEMPLATE_OUTPUT_LIMIT} characters "
                                 "(the limit of a template)")


def _check_items(n: int) -> None:
    if n > TEMPLATE_ITEMS_LIMIT:
        raise TemplateLimitError(f"a sequence of over {TEMPLATE_ITEMS_LIMIT} items "
                                 "(the limit of a template)")


def _check_bits(n: float) -> None:
    if n > TEMPLATE_INT_BITS_LIMIT:
        raise TemplateLimitError(f"a number of over {TEMPLATE_INT_BITS_LIMIT} bits "
                                 "(the limit of a template)")


def _check_value(value: Any) -> Any:
    """``value`` (a result the template computed), if it is within the limits."""
    if isinstance(value, str | bytes | bytearray):
        _check_length(len(value))
    elif isinstance(value, list | tuple | dict | set | frozenset):
        _check_items(len(value))
    elif isinstance(value, int):
        _check_bits(value.bit_length())
    return value


def _contents(value: Any) -> Any:
    """What ``str(value)`` writes out of a container, or None if it is not one."""
    if isinstance(value, dict):
        return [*value.keys(), *value.values()]
    if isinstance(value, list | tuple | set | frozenset):
        return value
    try:  # a jinja2 namespace() shows its dict; no __getattr__ of an Undefined is called
        attrs = object.__getattribute__(value, "__dict__").get("_Namespace__attrs")
    except AttributeError:
        return None
    return _contents(attrs) if isinstance(attrs, dict) else None


def _text_weight(value: Any) -> int:
    """About ``len(str(value))``, counted without building the string; the count stops once
    over :data:`TEMPLATE_OUTPUT_LIMIT` (a list holding the same long string a million times
    is small, its text is not)."""
    if isinstance(value, str):
        return len(value)
    total = 0
    path: set[int] = set()

    def weigh(item: Any) -> None:
        nonlocal total
        if isinstance(item, str):
            total += len(item) + 2
        elif isinstance(item, bytes | bytearray):
            total += 4 * len(item) + 3
        elif isinstance(item, int):
            total += item.bit_length() // 3 + 2
        elif isinstance(item, float):
            total += 24
        else:
            contents = _contents(item)
            if contents is None or id(item) in path:
                total += 100 if contents is None else 5
                return
            path.add(id(item))
            total += 2 + 2 * len(contents)
            for part in contents:
                if total > TEMPLATE_OUTPUT_LIMIT:
                    break
                weigh(part)
            path.discard(id(item))

    weigh(value)
    return total


def _arg(args: tuple[Any, ...], kwargs: dict[str, Any], index: int, name: str,
         default: Any = None) -> Any:
    return args[index] if len(args) > index else kwargs.get(name, default)


def _int_arg(args: tuple[Any, ...], kwargs: dict[str, Any], index: int, name: str,
             default: int = 0) -> int:
    value = _arg(args, kwargs, index, name, default)
    return value if isinstance(value, int) else 0


def _materialize(items: Any) -> Any:
    """An iterable as a list of at most :data:`TEMPLATE_ITEMS_LIMIT` items (a sequence as is)."""
    if isinstance(items, list | tuple | str):
        return items
    import itertools

    out = list(itertools.islice(items, TEMPLATE_ITEMS_LIMIT + 1))
    _check_items(len(out))
    return out


def _check_join(separator: Any, items: Any) -> None:
    total = len(separator) * max(len(items) - 1, 0) if isinstance(separator, str) else 0
    for item in items:
        total += _text_weight(item)
        _check_length(total)


def _check_replace(text: Any, old: Any, new: Any, count: Any = None) -> None:
    if not (isinstance(text, str | bytes) and isinstance(old, type(text))
            and isinstance(new, type(text))):
        return
    places = cast(Any, text).count(old) if old else len(text) + 1
    if isinstance(count, int) and count >= 0:
        places = min(places, count)
    _check_length(len(text) + places * max(len(new) - len(old), 0))


def _check_widths(numbers: list[str]) -> None:
    for number in numbers:
        _check_length(int(number) if len(number) < 12 else TEMPLATE_OUTPUT_LIMIT + 1)


def _check_percent(text: str, values: Any) -> None:
    """``text % values`` (printf style): its widths and precisions, and the text it writes."""
    conversions = re.findall(r"%(?:\([^)]*\))?[#0\- +]*(\*|\d*)(?:\.(\*|\d*))?", text)
    _check_widths([n for pair in conversions for n in pair if n.isdigit()])
    parts = (list(values.values()) if isinstance(values, Mapping)
             else list(values) if isinstance(values, tuple) else [values])
    if any("*" in pair for pair in conversions):
        _check_widths([str(v) for v in parts if isinstance(v, int) and v > 0])
    longest = max((_text_weight(v) for v in parts), default=0)
    _check_length(len(text) + len(conversions) * longest)


def _check_format(text: str, args: tuple[Any, ...], kwargs: Mapping[str, Any]) -> None:
    """``text.format(*args, **kwargs)``: its widths and precisions, and the text it writes."""
    specs = re.findall(r"\{[^{}]*?:([^{}]*)\}", text)
    _check_widths([n for spec in specs for n in re.findall(r"\d+", spec)])
    parts = [*args, *kwargs.values()]
    if re.search(r"\{[^{}]*:[^{}]*\{", text):  # a width from an argument: {:{}}
        _check_widths([str(v) for v in parts if isinstance(v, int) and v > 0])
    longest = max((_text_weight(v) for v in parts), default=0)
    _check_length(len(text) + text.count("{") * longest)


def _check_binop(operator: str, left: Any, right: Any) -> None:
    """An operator's result stays within the limits (checked before it is computed)."""
    numbers = isinstance(left, int) and isinstance(right, int)
    if operator == "*":
        for seq, times in ((left, right), (right, left)):
            if isinstance(times, int) and isinstance(seq, str | bytes | list | tuple):
                size = len(seq) * max(times, 0)
                _check_length(size) if isinstance(seq, str | bytes) else _check_items(size)
                return
        if numbers:
            _check_bits(abs(left).bit_length() + abs(right).bit_length())
    elif operator == "**" and numbers and right > 0 and abs(left) > 1:
        import math

        _check_bits(math.log2(abs(left)) * right)
    elif operator == "+":
        if isinstance(left, str | bytes) and isinstance(right, str | bytes):
            _check_length(len(left) + len(right))
        elif isinstance(left, list | tuple) and isinstance(right, list | tuple):
            _check_items(len(left) + len(right))
    elif operator == "%" and isinstance(left, str):
        _check_percent(left, right)


def _check_call(obj: Any, args: tuple[Any, ...], kwargs: dict[str, Any]) -> tuple[Any, ...]:
    """Before ``obj(*args, **kwargs)`` in a template: the calls whose result can be far larger
    than their arguments (``str.center``, ``str.join``, ``str.format``, ``lipsum``, …) stay
    within the limits. Returns the arguments (an iterator to ``join`` made a list)."""
    import jinja2.utils

    name = getattr(obj, "__name__", "")
    owner = getattr(obj, "__self__", None)
    wrapped = getattr(obj, "__wrapped__", None)  # str.format, as the sandbox wraps it
    text = getattr(wrapped, "__self__", None)
    if isinstance(text, str) and name in ("format", "format_map"):
        mapping = args[0] if name == "format_map" and args else kwargs
        _check_format(text, args if name == "format" else (),
                      mapping if isinstance(mapping, Mapping) else {})
    elif isinstance(owner, str | bytes):
        if name in ("center", "ljust", "rjust", "zfill"):
            _check_length(_int_arg(args, kwargs, 0, "width"))
        elif name == "expandtabs":
            _check_length(len(owner) * max(_int_arg(args, kwargs, 0, "tabsize", 8), 1))
        elif name == "replace" and len(args) >= 2:
            _check_replace(owner, args[0], args[1], _arg(args, kwargs, 2, "count"))
        elif name == "join" and args:
            items = _materialize(args[0])
            _check_join(owner, items)
            return (items, *args[1:])
        elif name == "translate" and args and isinstance(args[0], Mapping):
            longest = max((len(v) for v in args[0].values() if isinstance(v, str)), default=1)
            _check_length(len(owner) * max(longest, 1))
        elif name in ("split", "rsplit", "splitlines") and len(owner) > TEMPLATE_ITEMS_LIMIT:
            sep, whole = _arg(args, kwargs, 0, "sep"), cast(Any, owner)
            _check_items(whole.count(sep) + 1 if isinstance(sep, type(owner)) and sep
                         else len(owner) // 2 + 1)
    elif isinstance(owner, list) and name == "extend" and args and hasattr(args[0], "__len__"):
        _check_items(len(owner) + len(args[0]))
    elif obj is jinja2.utils.generate_lorem_ipsum:
        words = _int_arg(args, kwargs, 0, "n", 5) * max(_int_arg(args, kwargs, 3, "max", 100), 20)
        _check_length(12 * words)
    return args


def _filter_check(name: str, args: tuple[Any, ...], kwargs: dict[str, Any]) -> tuple[Any, ...]:
    """Before a filter: the filters whose result can be far larger than their input stay
    within the limits. ``args`` starts with the filtered value; returns them (an iterator
    to ``join`` or ``sum`` made a list)."""
    value: Any = args[0] if args else None
    if name == "center":
        _check_length(_int_arg(args, kwargs, 1, "width", 80))
    elif name == "indent" and isinstance(value, str):
        width = _arg(args, kwargs, 1, "width", 4)
        step = width if isinstance(width, int) else len(str(width))
        _check_length(len(value) + (value.count("\n") + 1) * step)
    elif name == "wordwrap" and isinstance(value, str):
        lines = len(value) // max(_int_arg(args, kwargs, 1, "width", 79), 1) + value.count("\n")
        wrap = _arg(args, kwargs, 3, "wrapstring") or "\n"
        _check_length(len(value) + (lines + 1) * len(str(wrap)))
    elif name == "format" and isinstance(value, str):
        _check_percent(value, kwargs or tuple(args[1:]))
    elif name == "replace" and len(args) >= 3:
        _check_replace(value, args[1], args[2], _arg(args, kwargs, 3, "count"))
    elif name in ("join", "sum") and args:
        items = _materialize(value)
        if name == "join" and _arg(args, kwargs, 2, "attribute") is None:
            _check_join(_arg(args, kwargs, 1, "d", ""), items)
        elif name == "sum":
            start = _arg(args, kwargs, 2, "start", 0)
            _check_items(sum(len(v) for v in [start, *items] if isinstance(v, list | tuple)))
        return (items, *args[1:])
    elif name in ("batch", "slice"):
        _check_items(_int_arg(args, kwargs, 1, "linecount" if name == "batch" else "slices"))
    elif name == "tojson":
        indent = _arg(args, kwargs, 1, "indent")
        step = indent if isinstance(indent, int) else len(str(indent or ""))
        _check_length(_text_weight(value) * (1 + max(step, 0)))
    elif name == "list" and hasattr(value, "__len__"):
        _check_items(len(value))
    elif name == "urlize" and isinstance(value, str):
        extra = sum(len(str(_arg(args, kwargs, i, key) or "")) for i, key in ((3, "target"),
                                                                              (4, "rel")))
        _check_length(3 * len(value) + (len(value) // 4 + 1) * (extra + 40))
    elif name in ("tex", "texurl"):
        _check_length(_text_weight(value) * (16 if name == "tex" else 32))
    return args


_FILTERS_NOT_WRITING = frozenset({
    "abs", "attr", "batch", "count", "d", "default", "dictsort", "filesizeformat", "first",
    "float", "groupby", "int", "items", "last", "length", "list", "map", "max", "min",
    "random", "reject", "rejectattr", "reverse", "round", "select", "selectattr", "slice",
    "sort", "sum", "unique"})
"""Filters that make no text of their arguments: the text those would make is not weighed."""


def _guarded_filter(name: str, func: Callable[..., Any]) -> Callable[..., Any]:
    """``func`` (the filter ``name``) checking the deadline, its arguments (the text it
    would make of them) and its result."""
    from functools import wraps

    passes = getattr(func, "jinja_pass_arg", None) is not None  # context, environment, …
    writes = name not in _FILTERS_NOT_WRITING

    @wraps(func)
    def guarded(*args: Any, **kwargs: Any) -> Any:
        _tick()
        lead, rest = (args[:1], args[1:]) if passes else ((), args)
        rest = _filter_check(name, rest, kwargs)
        for value in (*rest, *kwargs.values()) if writes else ():
            _check_length(_text_weight(value))
        return _check_value(func(*lead, *rest, **kwargs))

    return guarded


_ESCAPE_GROWTH = {"html": 6, "tex": 16, "md": 2}
"""The most an output's escaping can multiply its length by, per format (``&`` → ``&amp;``)."""


def _guarded_finalize(finalize: Callable[[Any], Any] | None, fmt: str) -> Callable[[Any], Any]:
    """The finalize of a user template's outputs: each ``{{ … }}`` value's text, escaped,
    is within :data:`TEMPLATE_OUTPUT_LIMIT` before it is made."""
    growth = _ESCAPE_GROWTH.get(fmt, 1)

    def guarded(value: Any) -> Any:
        _check_length(_text_weight(value) * growth)
        return value if finalize is None else finalize(value)

    return guarded


class _Buffer(list[str]):
    """The text a macro, a ``{% set %}`` block or a ``{% filter %}`` block writes: it may
    hold :data:`TEMPLATE_OUTPUT_LIMIT` characters (the top-level output is counted apart)."""

    def __init__(self) -> None:
        super().__init__()
        self.size = 0

    def _grow(self, size: int) -> None:
        self.size += size
        if self.size > TEMPLATE_OUTPUT_LIMIT:
            raise TemplateLimitError(f"a block or macro writes over {TEMPLATE_OUTPUT_LIMIT} "
                                     "characters (the limit of a template)")

    def append(self, item: str) -> None:
        self._grow(len(item) if isinstance(item, str) else _text_weight(item))
        super().append(item)

    def extend(self, items: Iterable[str]) -> None:
        items = tuple(items)
        self._grow(sum(len(i) if isinstance(i, str) else _text_weight(i) for i in items))
        super().extend(items)


@lru_cache(maxsize=1)
def _sandbox_class() -> Any:
    """jinja2's SandboxedEnvironment with the limits: operators, calls, filters, block and
    macro buffers and ``~`` check the sizes they make (before making them, where they can)."""
    import jinja2.compiler
    import jinja2.sandbox

    class LimitedCodeGenerator(jinja2.compiler.CodeGenerator):
        def buffer(self, frame: Any) -> None:
            frame.buffer = self.temporary_identifier()
            self.writeline(f"{frame.buffer} = environment.limited_buffer()")

        @jinja2.compiler.optimizeconst
        def visit_Concat(self, node: Any, frame: Any) -> None:  # a ~ b: checked, then joined
            if frame.eval_ctx.volatile:
                join = "(markup_join if context.eval_ctx.volatile else str_join)"
            elif frame.eval_ctx.autoescape:
                join = "markup_join"
            else:
                join = "str_join"
            self.write(f"environment.checked_concat({join}, (")
            for arg in node.nodes:
                self.visit(arg, frame)
                self.write(", ")
            self.write("))")

    class LimitedSandbox(jinja2.sandbox.SandboxedEnvironment):
        code_generator_class = LimitedCodeGenerator
        intercepted_binops = frozenset({"*", "**", "+", "%"})

        def call_binop(self, context: Any, operator: str, left: Any, right: Any) -> Any:
            _tick()
            _check_binop(operator, left, right)
            return _check_value(super().call_binop(context, operator, left, right))

        def call(self, context: Any, obj: Any, /, *args: Any, **kwargs: Any) -> Any:
            _tick()
            args = _check_call(obj, args, kwargs)
            result = super().call(context, obj, *args, **kwargs)
            owner = getattr(obj, "__self__", None)
            if isinstance(owner, list | dict | set | bytearray):  # l.append(…), d.update(…)
                _check_value(owner)
            return _check_value(result)

        @staticmethod
        def limited_buffer() -> _Buffer:
            return _Buffer()

        @staticmethod
        def checked_concat(join: Callable[[Any], str], parts: tuple[Any, ...]) -> str:
            _tick()
            total = 0
            for part in parts:
                total += _text_weight(part)
                _check_length(total)
            return join(parts)

        def guard_filters(self) -> None:
            for name, func in list(self.filters.items()):
                self.filters[name] = _guarded_filter(name, func)

    return LimitedSandbox


def _with_deadline(work: Callable[[], str], budget: _Budget) -> str:
    """``work()``, stopped by :class:`_Deadline` raised in this thread when
    :data:`TEMPLATE_TIME_LIMIT_S` is over (a watchdog thread; CPython's
    ``PyThreadState_SetAsyncExc`` interrupts even a loop that calls nothing). The checks of
    the budget's deadline at each operation are then its fallback, a second later: they do
    not race it."""
    import ctypes
    import threading

    api = getattr(ctypes, "pythonapi", None)
    if api is None:  # not CPython: the deadline is checked at each operation only
        return work()
    budget.deadline += 1.0
    thread = threading.get_ident()
    done, lock, fired = threading.Event(), threading.Lock(), []

    def watch() -> None:
        if not done.wait(TEMPLATE_TIME_LIMIT_S):
            with lock:
                if not done.is_set():
                    fired.append(True)
                    api.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread),
                                                  ctypes.py_object(_Deadline))

    threading.Thread(target=watch, name="gyroreq-template-deadline", daemon=True).start()
    try:
        return work()
    finally:
        with lock:
            done.set()
        if fired:  # fired as the work ended: clear it if it is still pending
            api.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread), None)


def _line_in(template: Any, frames: Iterable[Any]) -> int | None:
    """The template's line of the innermost of ``frames`` (code objects' frames) in it."""
    line = None
    for frame in frames:
        if frame.f_code.co_filename == template.filename:
            line = template.get_corresponding_lineno(frame.f_lineno)
    return line


def _render_limited(env: Any, name: str, context: dict[str, Any]) -> str:
    """Render the user template ``name`` within the limits of the sandbox: the output is
    streamed and counted, the time is watched; over a limit, :class:`TemplateLimitError`."""
    budget = _Budget(time.monotonic() + TEMPLATE_TIME_LIMIT_S)
    token = _BUDGET.set(budget)
    running: list[Any] = []  # the template and its output stream, once compiled

    def work() -> str:
        template = env.get_template(name)
        stream = template.generate(**context)
        running[:] = [template, stream]
        out = io.StringIO()  # not a list of chunks: a million one-letter chunks cost 8 MB there
        for chunk in stream:
            if time.monotonic() > budget.deadline:  # the watchdog's fallback (not CPython)
                raise TemplateLimitError(_time_message(),
                                         _line_in(template, _suspended_frames(stream)))
            budget.written += len(chunk)
            if budget.written > TEMPLATE_OUTPUT_LIMIT:
                raise TemplateLimitError(
                    f"its output is over {TEMPLATE_OUTPUT_LIMIT} characters (the limit of a "
                    "template)", _line_in(template, _suspended_frames(stream)))
            out.write(chunk)
        return out.getvalue()

    try:
        return _with_deadline(work, budget)
    except _Deadline as exc:
        line = None
        if running:
            frames = []
            tb = exc.__traceback__
            while tb is not None:
                frames.append(tb.tb_frame)
                tb = tb.tb_next
            # stopped in the template's code, else between two of its writes
            line = _line_in(running[0], frames) or _line_in(running[0],
                                                            _suspended_frames(running[1]))
        raise TemplateLimitError(_time_message(), line) from None
    finally:
        _BUDGET.reset(token)


def _suspended_frames(generator: Any) -> list[Any]:
    """The frames of a suspended generator and those it delegates to (``yield from``)."""
    frames = []
    while generator is not None:
        if getattr(generator, "gi_frame", None) is not None:
            frames.append(generator.gi_frame)
        generator = getattr(generator, "gi_yieldfrom", None)
    return frames


def render(document: dict[str, Any], fmt: str, *, lang: str = "en", standalone: bool = False,
           template: str | Path | None = None, paper: str | None = None,
           figures: Mapping[str, str] | None = None) -> str:
    """Render ``document`` as ``fmt``; ``template`` is a user's own template (sandboxed);
    ``paper`` and ``figures``: the templates' variables of those names."""
    if template is not None:
        path = Path(template)
        env = _environment(fmt, str(path.resolve().parent), sandboxed=True)
        return _render_limited(env, path.name,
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
