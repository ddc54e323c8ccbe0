"""Numbers as people read them (shared by reports and one-line messages).

:func:`format_number` writes a number with significant digits; with ``lang`` ``ru`` or
``uk`` it follows the Russian standard GOST 8.417 and Ukrainian DSTU practice
(:func:`localize`): a decimal comma, a narrow no-break space (U+202F) between the thousands
of a number of five or more integer digits (``12 345,6``; ``1234,5`` stays whole), the
minus sign U+2212, and a power of ten written out (``7,29·10⁻⁵`` for ``7.29e-05``). English
keeps the plain notation (``7.29e-05``). The human-readable reports use it; the CSV and
JSON never do (their numbers are locale-neutral).
"""

from __future__ import annotations

import math
import re

ARCMIN = math.pi / (180 * 60)
"""One arcminute in rad."""

ARCSEC = math.pi / (180 * 3600)
"""One arcsecond in rad."""

THIN_SPACE = "\u202f"
"""The thousands separator of ru/uk (narrow no-break space)."""

MINUS = "\u2212"
"""The minus sign of ru/uk text."""

DECIMAL_COMMA_LANGS = frozenset({"ru", "uk"})
"""Languages written with a decimal comma and grouped thousands."""

_NUMBER = re.compile(r"([-+]?)(\d*)(?:\.(\d*))?(?:[eE]([-+]?)(\d+))?")
_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def localize(text: str, lang: str = "en") -> str:
    """A number written in plain notation (``1234.5``, ``-0.0021``, ``1.2e-05``, as Python's
    ``f`` and ``e`` formats write them) in ``lang``'s convention; anything else (``—``,
    ``inf``, a word) and every English number is returned as it is.

    ru/uk: ``12345.6`` → ``12 345,6`` (U+202F), ``-0.5`` → ``−0,5``, ``1.2e-05`` → ``1,2·10⁻⁵``."""
    if lang not in DECIMAL_COMMA_LANGS:
        return text
    match = _NUMBER.fullmatch(text)
    if match is None or not (match.group(2) or match.group(3)):
        return text
    sign, whole, fraction, exp_sign, exp_digits = match.groups()
    if len(whole) >= 5:
        head = len(whole) % 3 or 3
        whole = whole[:head] + "".join(THIN_SPACE + whole[i:i + 3] for i in range(head, len(whole), 3))
    out = (MINUS if sign == "-" else "") + (whole or "0")
    if fraction:
        out += "," + fraction
    if exp_digits is not None:
        power = int(exp_digits)
        if power:
            exponent = ("-" if exp_sign == "-" else "") + str(power)
            out += "·10" + exponent.translate(_SUPERSCRIPT)
    return out


def format_number(value: float | None, digits: int = 3, lang: str = "en") -> str:
    """A number with ``digits`` significant digits, plain notation when readable, in
    ``lang``'s convention (:func:`localize`)."""
    if value is None:
        return "—"
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if value == 0:
        return "0"
    magnitude = math.floor(math.log10(abs(value)))
    if -4 <= magnitude < 6:
        decimals = max(digits - 1 - magnitude, 0)
        return localize(f"{value:.{decimals}f}", lang)
    return localize(f"{value:.{digits - 1}e}", lang)
