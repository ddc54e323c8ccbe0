"""Units as a person reads them: the ASCII unit of a document as Unicode text, and as siunitx.

The documents (JSON, CSV) keep each unit as it was typed or as the program names it, in
plain ASCII (``deg/h``, ``deg/sqrt(h)``, ``m/s^2``, ``ug``): that is their contract. The
human-readable formats show it through this module, one converter for every format:

* :func:`unit_text` (the jinja filter ``unit``) in Markdown and HTML: Unicode symbols
  (``°/h``, ``°/√h``, ``m/s²``, ``µg``, ``″``), the user's structure kept (``deg/h/sqrt(h)`` is
  ``°/h/√h``, not a reordered product); under ``--lang ru``/``uk`` the Russian and Ukrainian
  designations of GOST 8.417 and DSTU (``°/ч``, ``м/с²``, ``мкg``, ``млн⁻¹``; ``°/год`` in
  Ukrainian). :func:`quantity` (the filter ``qty``) joins a number and its unit with a
  no-break space (U+00A0), or with none for ``°``, ``′``, ``″``, so a value never wraps
  from its unit;
* :func:`siunitx` (the filter ``siunit``) in LaTeX: the unit macros of ``siunitx``
  (``\\degree\\per\\hour``); :func:`siunitx_quantity` (the filter ``siqty``) writes
  ``\\SI{0.01}{\\degree\\per\\hour}``.

Why a text converter here and not pint's formatters: the report layer does not import pint
(:mod:`gyroreq.inputs.units` holds the registry), pint's pretty format writes a root as
``h⁰⋅⁵`` and reorders a unit into a product of powers (``deg/h/sqrt(h)`` becomes
``deg/h¹⋅⁵``), and a display form must show the unit the user wrote. The converter parses
the unit with the grammar the loader accepts (``*``, ``/``, ``**`` or ``^``, ``sqrt(x)``,
``rt(x)``, ``√x``, parentheses, a space as a product) and prints each part; a unit it cannot
parse is shown as written.

Roots in siunitx: ``\\tothe{0.5}`` (``\\degree\\per\\hour\\tothe{0.5}``), a power, which keeps
the unit in siunitx's macro mode so that every ``\\sisetup`` option applies (``per-mode=symbol``
writes °/h^0.5, the default ``° h^-0.5``); ``\\sqrt`` is not a unit macro. Units with no
siunitx macro (``g`` as standard gravity, ``ppm``, ``ft``) are written ``\\text{…}``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

NBSP = "\u00a0"
"""Between a number and its unit (no break)."""

ATTACHED = ("°", "′", "″")
"""Units written right after the number, without a space (57°, 15″)."""

# --------------------------------------------------------------------------- the symbols

_ALIASES: dict[str, str] = {
    "deg": "deg", "degree": "deg", "degrees": "deg", "arcdeg": "deg", "arcdegree": "deg",
    "°": "deg", "º": "deg",
    "arcmin": "arcmin", "arcminute": "arcmin", "arc_minute": "arcmin", "′": "arcmin",
    "'": "arcmin",
    "arcsec": "arcsec", "arcsecond": "arcsec", "arc_second": "arcsec", "″": "arcsec",
    '"': "arcsec",
    "h": "h", "hr": "h", "hour": "h", "hours": "h",
    "min": "min", "minute": "min", "minutes": "min",
    "s": "s", "sec": "s", "second": "s", "seconds": "s",
    "d": "d", "day": "d", "days": "d",
    "Hz": "Hz", "hz": "Hz", "hertz": "Hz",
    "rad": "rad", "radian": "rad", "radians": "rad",
    "m": "m", "meter": "m", "metre": "m", "meters": "m", "metres": "m",
    "ft": "ft", "foot": "ft", "feet": "ft",
    "g": "g", "gee": "g", "g0": "g", "g_0": "g", "g_n": "g", "standard_gravity": "g",
    "ppm": "ppm", "ppb": "ppb", "%": "%", "percent": "%", "‰": "‰", "permille": "‰",
    "mil": "mil", "meru": "meru", "rpm": "rpm", "Gal": "Gal", "kn": "kn", "knot": "kn",
    "nmi": "nmi", "gon": "gon", "grad": "gon",
}
"""Spellings the loader accepts → the canonical unit name used below."""

_COMPOUNDS: dict[str, str] = {"dph": "deg/h", "fps": "ft/s", "mG": "mg"}
"""Names that stand for a compound unit (read as that unit)."""

_PREFIXES: dict[str, str] = {"m": "m", "u": "µ", "µ": "µ", "μ": "µ", "n": "n", "k": "k",
                             "micro": "µ", "milli": "m", "c": "c", "M": "M", "G": "G"}
"""SI prefixes that may precede a canonical unit (``mrad``, ``ug``, ``µg``, ``kHz``)."""

_PREFIXABLE = {"rad", "s", "g", "m", "Hz", "deg", "arcsec"}

_SYMBOL: dict[str, dict[str, str]] = {
    "en": {"deg": "°", "arcmin": "′", "arcsec": "″", "h": "h", "min": "min", "s": "s",
           "d": "d", "Hz": "Hz", "rad": "rad", "m": "m", "ft": "ft", "g": "g", "ppm": "ppm",
           "ppb": "ppb", "%": "%", "‰": "‰", "mil": "mil", "meru": "meru", "rpm": "rpm",
           "Gal": "Gal", "kn": "kn", "nmi": "nmi", "gon": "gon"},
    # GOST 8.417-2002: Russian designations (ppm is млн⁻¹, a minute of time мин, a day сут)
    "ru": {"h": "ч", "min": "мин", "s": "с", "d": "сут", "Hz": "Гц", "rad": "рад", "m": "м",
           "ft": "фут", "ppm": "млн⁻¹", "ppb": "млрд⁻¹", "mil": "тыс.", "rpm": "об/мин",
           "Gal": "Гал", "kn": "уз", "nmi": "миля", "gon": "гон", "meru": "meru"},
    # DSTU 3651: Ukrainian designations (an hour is год, a minute хв, a day доба)
    "uk": {"h": "год", "min": "хв", "s": "с", "d": "доба", "Hz": "Гц", "rad": "рад", "m": "м",
           "ft": "фут", "ppm": "млн⁻¹", "ppb": "млрд⁻¹", "mil": "тис.", "rpm": "об/хв",
           "Gal": "Гал", "kn": "вуз", "nmi": "миля", "gon": "гон", "meru": "meru"},
}
"""Canonical unit → its symbol per language (a symbol missing in ru/uk is the English one)."""

_PREFIX_SYMBOL: dict[str, dict[str, str]] = {
    "en": {},
    "ru": {"m": "м", "µ": "мк", "n": "н", "k": "к", "c": "с", "M": "М", "G": "Г"},
    "uk": {"m": "м", "µ": "мк", "n": "н", "k": "к", "c": "с", "M": "М", "G": "Г"},
}

_SIUNITX: dict[str, str] = {
    "deg": r"\degree", "arcmin": r"\arcminute", "arcsec": r"\arcsecond", "h": r"\hour",
    "min": r"\minute", "s": r"\second", "d": r"\day", "Hz": r"\hertz", "rad": r"\radian",
    "m": r"\metre", "%": r"\percent",
}
_SIUNITX_PREFIX = {"m": r"\milli", "µ": r"\micro", "n": r"\nano", "k": r"\kilo", "c": r"\centi",
                   "M": r"\mega", "G": r"\giga"}

_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")

# --------------------------------------------------------------------------- parsing


@dataclass(frozen=True)
class _Unit:
    prefix: str  # "" or a key of _PREFIXES' values ("m", "µ", …)
    name: str  # canonical (a key of _SYMBOL["en"]) or, when unknown, as written
    known: bool


@dataclass(frozen=True)
class _Number:
    text: str


@dataclass(frozen=True)
class _Binary:
    op: str  # "*" or "/"
    left: _Node
    right: _Node


@dataclass(frozen=True)
class _Power:
    base: _Node
    exponent: str  # as written, e.g. "2", "-1", "0.5"


@dataclass(frozen=True)
class _Root:
    inner: _Node


_Node = _Unit | _Number | _Binary | _Power | _Root

_TOKEN = re.compile(r"""
    \s*(?:
      (?P<num>\d+(?:\.\d*)?(?:[eE][-+]?\d+)?|\.\d+)
    | (?P<pow>\*\*|\^)
    | (?P<op>[*/·⋅×])
    | (?P<minus>[-−])
    | (?P<open>\()
    | (?P<close>\))
    | (?P<root>√)
    | (?P<sup>[⁰¹²³⁴⁵⁶⁷⁸⁹⁻]+)
    | (?P<name>[^\W\d]\w*|[°º′″'"%‰])
    )""", re.VERBOSE)

_FROM_SUPERSCRIPT = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")


class _ParseError(ValueError):
    pass


def _tokens(text: str) -> list[tuple[str, str]]:
    out: list[tuple[str, str]] = []
    pos = 0
    text = text.strip()
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None or match.end() == pos:
            raise _ParseError(text)
        kind = match.lastgroup
        assert kind is not None
        out.append((kind, match.group(kind)))
        pos = match.end()
    return out


class _Parser:
    """``expr := term (('*' | '/' | implicit) term)*``; ``term := atom (('**'|'^') exp)?``;
    ``atom := name | number | '(' expr ')' | sqrt '(' expr ')' | '√' atom``."""

    def __init__(self, tokens: list[tuple[str, str]]) -> None:
        self.tokens = tokens
        self.pos = 0

    def peek(self) -> tuple[str, str] | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self) -> tuple[str, str]:
        token = self.peek()
        if token is None:
            raise _ParseError("unexpected end")
        self.pos += 1
        return token

    def parse(self) -> _Node:
        node = self.expr()
        if self.peek() is not None:
            raise _ParseError("trailing input")
        return node

    def expr(self) -> _Node:
        node = self.term()
        while (token := self.peek()) is not None and token[0] != "close":
            if token[0] == "op":
                self.take()
                op = "/" if token[1] == "/" else "*"
            else:
                op = "*"  # a space: a product (pint reads "deg h" as deg·h)
            node = _Binary(op, node, self.term())
        return node

    def term(self) -> _Node:
        node = self.atom()
        token = self.peek()
        if token is not None and token[0] == "pow":
            self.take()
            node = _Power(node, self.exponent())
        elif token is not None and token[0] == "sup":
            self.take()
            node = _Power(node, token[1].translate(_FROM_SUPERSCRIPT))
        return node

    def exponent(self) -> str:
        kind, text = self.take()
        sign = ""
        if kind == "minus":
            sign, (kind, text) = "-", self.take()
        if kind == "num":
            return sign + text
        if kind == "open":
            inner = []
            while (token := self.take())[0] != "close":
                inner.append("-" if token[0] == "minus" else token[1])
            value = "".join(inner).replace(" ", "")
            if value in ("1/2", "0.5"):
                return sign + "0.5"
            if value in ("3/2", "1.5"):
                return sign + "1.5"
            if re.fullmatch(r"-?\d+(?:\.\d+)?", value):
                return sign + value
            raise _ParseError(value)
        raise _ParseError(text)

    def atom(self) -> _Node:
        kind, text = self.take()
        if kind == "num":
            return _Number(text)
        if kind == "open":
            node = self.expr()
            if self.take()[0] != "close":
                raise _ParseError("unbalanced")
            return node
        if kind == "root":
            return _Root(self.atom())
        if kind == "name":
            if text in ("sqrt", "rt", "root") and (nxt := self.peek()) is not None \
                    and nxt[0] == "open":
                self.take()
                inner = self.expr()
                if self.take()[0] != "close":
                    raise _ParseError("unbalanced")
                return _Root(inner)
            return _name(text)
        raise _ParseError(text)


def _name(text: str) -> _Node:
    """One unit name: a known unit, a prefixed one, a compound alias, or unknown."""
    if text in _COMPOUNDS:
        return _parse(_COMPOUNDS[text])
    if text in _ALIASES:
        return _Unit("", _ALIASES[text], True)
    for spelling, prefix in sorted(_PREFIXES.items(), key=lambda p: -len(p[0])):
        rest = text[len(spelling):]
        if text.startswith(spelling) and rest in _ALIASES and _ALIASES[rest] in _PREFIXABLE:
            return _Unit(prefix, _ALIASES[rest], True)
    return _Unit("", text, False)


@lru_cache(maxsize=512)
def _parse(text: str) -> _Node:
    return _Parser(_tokens(text)).parse()


_SPELLINGS = (
    (re.compile(r"(?<![A-Za-z])(?:root|rt)[-_ ]?(?=[A-Za-z(])"), "√"),  # deg/rt-hr, ug/root-Hz
    (re.compile(r"(?<![A-Za-z])micro[-_ ]?g(?![A-Za-z])"), "ug"),       # micro-g
    (re.compile(r"(?<![A-Za-z])milli[-_ ]?g(?![A-Za-z])"), "mg"),       # milli-g
)
"""Datasheet spellings the loader rewrites before pint sees them (:mod:`gyroreq.inputs.units`)."""


def _parse_or_none(text: str) -> _Node | None:
    for pattern, replacement in _SPELLINGS:
        text = pattern.sub(replacement, text)
    try:
        return _parse(text)
    except (_ParseError, RecursionError):
        return None


# --------------------------------------------------------------------------- Unicode


def _is_simple(node: _Node) -> bool:
    return isinstance(node, _Unit | _Number | _Root) or (
        isinstance(node, _Power) and _is_simple(node.base))


def _unicode(node: _Node, lang: str) -> str:
    if isinstance(node, _Unit):
        if not node.known:
            return node.name
        symbols = _SYMBOL.get(lang, _SYMBOL["en"])
        symbol = symbols.get(node.name, _SYMBOL["en"].get(node.name, node.name))
        prefix = _PREFIX_SYMBOL.get(lang, {}).get(node.prefix, node.prefix)
        return prefix + symbol
    if isinstance(node, _Number):
        return node.text
    if isinstance(node, _Root):
        inner = _unicode(node.inner, lang)
        return "√" + (inner if isinstance(node.inner, _Unit | _Number) else f"({inner})")
    if isinstance(node, _Power):
        base = _unicode(node.base, lang)
        if not isinstance(node.base, _Unit | _Number | _Root):
            base = f"({base})"
        exp = node.exponent
        if exp == "0.5":
            return "√" + base
        if exp == "1.5":
            return f"{base}·√{base}"
        if re.fullmatch(r"-?\d+", exp):
            return base + (exp.translate(_SUPERSCRIPT) if exp != "1" else "")
        return f"{base}^{exp}"
    left = _unicode(node.left, lang)
    right = _unicode(node.right, lang)
    if node.op == "*":
        if isinstance(node.left, _Binary) and node.left.op == "/":
            left = f"({left})"  # a/b·c would read as a/(b·c)
        if isinstance(node.right, _Binary):
            right = f"({right})"
        return f"{left}·{right}"
    if isinstance(node.right, _Binary) or (isinstance(node.right, _Power)
                                           and node.right.exponent == "1.5"):
        right = f"({right})"
    return f"{left}/{right}"


def _fallback(text: str) -> str:
    """A unit that does not parse: the common spellings replaced, the rest as written."""
    out = re.sub(r"(?:sqrt|rt)\(([^()]*)\)", r"√\1", text).replace("sqrt(", "√(")
    out = re.sub(r"\*\*0\.5|\^0\.5", "^½", out)
    out = re.sub(r"(?:\*\*|\^)(-?\d+)", lambda m: m.group(1).translate(_SUPERSCRIPT), out)
    out = re.sub(r"(?<![A-Za-z])deg(?![A-Za-z])", "°", out)
    out = re.sub(r"(?<![A-Za-z])arcsec(?![A-Za-z])", "″", out)
    out = re.sub(r"(?<![A-Za-z])arcmin(?![A-Za-z])", "′", out)
    out = re.sub(r"(?<![A-Za-z])ug(?![A-Za-z])", "µg", out)
    return out.replace("*", "·")


@lru_cache(maxsize=2048)
def unit_text(unit: str | None, lang: str = "en") -> str:
    """``unit`` (ASCII, as a document holds it) as Unicode text in ``lang``: ``deg/h`` →
    ``°/h`` (ru ``°/ч``, uk ``°/год``), ``deg/sqrt(h)`` → ``°/√h``, ``m/s^2`` → ``m/s²``,
    ``ug`` → ``µg``, ``arcsec`` → ``″``, ``deg*s/m`` → ``°·s/m``; ``""``/None → ``""``."""
    if not unit:
        return ""
    node = _parse_or_none(unit)
    if node is None:
        return _fallback(unit)
    return _unicode(node, lang)


def display(unit: str | None) -> str | None:
    """The display form a document carries next to a ``unit`` (``unit_display``): the unit as
    English Unicode text, None where there is no unit."""
    return None if unit is None else unit_text(unit)


def quantity(number: str, unit: str | None, lang: str = "en") -> str:
    """``number`` (already formatted) and ``unit`` as one unbreakable piece of text: ``57°``,
    ``0.01 °/h`` (with U+00A0), or the number alone when there is no unit."""
    shown = unit_text(unit, lang)
    if not shown:
        return number
    if shown in ATTACHED:
        return f"{number}{shown}"
    return f"{number}{NBSP}{shown}"


# --------------------------------------------------------------------------- siunitx


def _si_unit(node: _Unit) -> str:
    if not node.known:
        return r"\text{" + _tex_text(node.name) + "}"
    macro = _SIUNITX.get(node.name)
    prefix = _SIUNITX_PREFIX.get(node.prefix, "") if node.prefix else ""
    if macro is None:
        symbol = _SYMBOL["en"].get(node.name, node.name)
        text = r"\text{" + _tex_text(symbol) + "}"
        return (prefix + text) if prefix else text
    return prefix + macro


def _tex_text(text: str) -> str:
    return "".join("\\" + c if c in "%&#_$" else c for c in text).replace("‰", r"\textperthousand{}")


def _factors(node: _Node, exp: float = 1.0,
             per: bool = False) -> list[tuple[_Unit | _Number, float, bool]]:
    """The node as a product of (unit or number, exponent, in the denominator), in the order
    written: ``deg/h/sqrt(h)`` → deg, h per, h^0.5 per."""
    if isinstance(node, _Unit | _Number):
        return [(node, exp, per)]
    if isinstance(node, _Root):
        return _factors(node.inner, exp * 0.5, per)
    if isinstance(node, _Power):
        return _factors(node.base, exp * float(node.exponent), per)
    right_per = per if node.op == "*" else not per
    return _factors(node.left, exp, per) + _factors(node.right, exp, right_per)


def _siunitx(node: _Node) -> str:
    out = []
    for factor, exp, per in _factors(node):
        if exp < 0:
            exp, per = -exp, not per
        if isinstance(factor, _Number):
            if factor.text == "1":
                continue
            symbol = r"\text{" + factor.text + "}"
        else:
            symbol = _si_unit(factor)
        power = {1.0: "", 2.0: r"\squared", 3.0: r"\cubed"}.get(exp)
        if power is None:
            power = r"\tothe{" + (str(int(exp)) if exp == int(exp) else f"{exp:g}") + "}"
        out.append((r"\per" if per else "") + symbol + power)
    return "".join(out)


@lru_cache(maxsize=1024)
def siunitx(unit: str | None) -> str:
    """``unit`` as the unit argument of siunitx's ``\\si``/``\\SI``: ``deg/h`` →
    ``\\degree\\per\\hour``, ``deg/sqrt(h)`` → ``\\degree\\per\\hour\\tothe{0.5}``, ``m/s^2`` →
    ``\\metre\\per\\second\\squared``, ``ug`` → ``\\micro\\text{g}``, ``ppm`` → ``\\text{ppm}``;
    a unit that does not parse → ``\\text{…}`` (its Unicode form, escaped)."""
    if not unit:
        return ""
    node = _parse_or_none(unit)
    if node is None:
        return r"\text{" + _tex_text(unit_text(unit)) + "}"
    return _siunitx(node)


def siunitx_quantity(number: str, unit: str | None) -> str:
    """``\\SI{number}{units}`` (``\\num{number}`` without a unit): siunitx typesets the number
    by its own settings (e.g. ``output-decimal-marker={,}`` for ru/uk)."""
    units = siunitx(unit)
    return rf"\SI{{{number}}}{{{units}}}" if units else rf"\num{{{number}}}"
