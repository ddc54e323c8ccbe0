"""Quantities with units: parsing, dimension checks and conversion to SI.

The registry is built from gyroreq's own definitions file (``units.txt``, package
data), not pint's default one, because there angle is dimensionless and ``g`` is a
gram (docs/model.md, "Units"). Here angle is a base dimension (``radian = [angle]``), ``g`` is
standard gravity and the SI units of the model are the base units: rad, m, s.

Accepted spellings besides pint's own: ``sqrt(X)``, ``√X`` and ``rt(X)`` (for
``(X)**0.5``), ``^`` (for ``**``), ``°``, ``′`` and ``″`` (deg, arcmin, arcsec).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

from gyroreq.errors import InputError, show_value
from gyroreq.terms import TERM_BY_ID

if TYPE_CHECKING:
    import pint

DEFINITIONS_FILE = Path(__file__).with_name("units.txt")
"""The registry's definitions (shipped as package data)."""

DIMENSION_HINTS: dict[str, tuple[str, str]] = {
    "": ("dimensionless ratio", "ppm"),
    "[angle]": ("angle", "arcsec"),
    "[angle] / [time]": ("angular rate", "deg/h"),
    "[angle] / [time] ** 0.5": ("angle random walk", "deg/sqrt(h)"),
    "[angle] / [time] ** 1.5": ("rate random walk", "deg/h/sqrt(h)"),
    "[length] / [time] ** 2": ("acceleration", "m/s^2"),
    "[angle] * [time] / [length]": ("g-dependent bias", "deg/h/g"),
    "[length] / [time]": ("velocity", "m/s"),
    "[length] / [time] ** 1.5": ("velocity random walk", "m/s/sqrt(h)"),
    "[length] / [time] ** 2.5": ("accelerometer random walk", "m/s^3/sqrt(Hz)"),
    "[length]": ("length", "m"),
    "[time]": ("time", "s"),
    "1 / [time]": ("frequency", "Hz"),
}
"""Per dimension (pint dimensionality string): a human word and an example unit."""

_NUMBER_RE = re.compile(
    r"""^\s*(?P<num>[-+]?(?:(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?
                       |nan|inf(?:inity)?))(?P<rest>.*)$""",
    re.IGNORECASE | re.VERBOSE | re.DOTALL,
)
_SYMBOLS = {"°": " deg ", "′": " arcmin ", "″": " arcsec ", "'": " arcmin ", '"': " arcsec "}
_DATASHEET_SPELLINGS = (
    (re.compile(r"(?<![A-Za-z])(?:root|rt)[-_ ]?(?=[A-Za-z(])"), "√"),  # deg/rt-hr, deg/rthr, ug/root-Hz
    (re.compile(r"(?<![A-Za-z])micro[-_ ]?g(?![A-Za-z])"), "ug"),       # micro-g
    (re.compile(r"(?<![A-Za-z])milli[-_ ]?g(?![A-Za-z])"), "mg"),       # milli-g
    (re.compile(r"(?<![A-Za-z])mG(?![A-Za-z])"), "mg"),                  # mG: milli-g in IMU datasheets
)
"""Spellings of IMU datasheets rewritten before pint sees them (docs/model.md, "Units")."""

CROSS_AXIS_UNITS = {"%", "percent", "ppm", "ppb", "permille", "‰"}
"""Ratio units a misalignment may be given in: a cross-axis sensitivity, 1 % → 0.01 rad."""
_SQRT_RE = re.compile(r"(?:sqrt|rt)\s*\(")
_ROOT_SIGN_RE = re.compile(r"√\s*([^\W\d]\w*)")


SI_RANGE = (1e-30, 1e30)
"""The magnitudes (in SI units) a non-zero value may have: far beyond any sensor, site or
alignment, yet small enough that the model's products, squares and reciprocals stay
finite (1e300 deg/h would overflow the RSS to inf; 1e-300 m/s^2 of gravity, 1/g)."""


BARE_RATIO_LIMIT = 0.1
"""A bare number for a ratio (no unit) must be below this in magnitude: the paper writes
ratios as 10^-5, and ``scale_factor: 10`` (meant as ppm) would otherwise silently be 1000 %."""


@dataclass(frozen=True)
class Converted:
    """A parsed quantity: the number and unit as written, and the value in SI."""

    value: float
    unit: str
    value_si: float


# --------------------------------------------------------------------------- registry

@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The shared unit registry, built once on first use (≈ 30 ms; pint import ≈ 0.3 s)."""
    import pint

    return pint.UnitRegistry(
        str(DEFINITIONS_FILE),
        preprocessors=[_preprocess],
        autoconvert_offset_to_baseunit=False,
        on_redefinition="raise",
        cache_folder=None,
    )


def _preprocess(text: str) -> str:
    """Rewrite the spellings pint's parser lacks (sqrt, √, rt-, ^, °, ′, ″, micro-g, mG) into
    pint syntax."""
    for pattern, replacement in _DATASHEET_SPELLINGS:
        text = pattern.sub(replacement, text)
    for symbol, name in _SYMBOLS.items():
        text = text.replace(symbol, name)
    text = _ROOT_SIGN_RE.sub(r"((\1)**0.5)", text)  # parenthesised: √h^2 is h, not h**(0.5**2)
    text = text.replace("√(", "sqrt(")
    text = _expand_sqrt(text)
    return text.replace("^", "**").strip()


def _expand_sqrt(text: str) -> str:
    """Replace every ``sqrt(X)`` (and ``rt(X)``) by ``((X)**0.5)``, with nested parentheses."""
    while (match := _SQRT_RE.search(text)) is not None:
        start, depth = match.end(), 1
        for pos in range(start, len(text)):
            depth += {"(": 1, ")": -1}.get(text[pos], 0)
            if depth == 0:
                break
        else:
            raise ValueError(f"unbalanced parentheses in {text!r}")
        text = f"{text[:match.start()]}(({text[start:pos]})**0.5){text[pos + 1:]}"
    return text


# --------------------------------------------------------------------------- dimensions

@lru_cache(maxsize=64)
def _dimensionality(dimension: str) -> pint.util.UnitsContainer:
    """The registry's dimensionality for a string such as ``"[angle] / [time]"``."""
    return registry().get_dimensionality(dimension)


def describe_dimension(dimension: str, example: str | None = None) -> str:
    """What a value must be, for messages: ``"an angular rate such as 'deg/h'"``.

    ``example`` replaces the dimension's default example (e.g. ``"57 deg"``).
    """
    word, default = _hint(dimension)
    example = example or default
    article = "an" if word[0] in "aeiou" else "a"
    return f"{article} {word} such as '{example}'"


def _hint(dimension: str) -> tuple[str, str]:
    if dimension in DIMENSION_HINTS:  # exact spelling: no need to build the registry
        return DIMENSION_HINTS[dimension]
    target = _dimensionality(dimension)
    for key, hint in DIMENSION_HINTS.items():
        if _dimensionality(key) == target:
            return hint
    return (dimension or "dimensionless number", "1")


def _format_dimensionality(dims: object) -> str:
    text = str(dims).replace(" / ", "/").replace(" * ", "*").replace(" ** ", "**")
    return "dimensionless" if text in ("", "dimensionless") else text


# --------------------------------------------------------------------------- parsing

def split_quantity(text: str) -> tuple[float, str]:
    """Split ``"0.01 deg / h"`` into ``(0.01, "deg/h")`` (unit normalised, checked by
    :func:`parse_unit`).

    The unit is returned as written, with the whitespace around operators removed;
    it is ``""`` for a bare number. Raises ``ValueError`` when there is no leading number.
    """
    match = _NUMBER_RE.match(text)
    if match is None:
        raise ValueError(f"{text.strip()!r} does not start with a number")
    return float(match["num"]), normalise_unit(match["rest"])


_EXPONENT_RE = re.compile(r"(?:\*\*|\^)\(?[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?(?:/\d+)?\)?")
_POWER_RE = re.compile(r"\*\*|\^")
_STRAY_RE = re.compile(r"""(?<![A-Za-z_])[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?  # a number
                           |[+]|(?<![A-Za-z])-|-(?![A-Za-z])  # a sum (a hyphen between letters is a name)""",
                       re.VERBOSE)


MAX_UNIT_LENGTH = 60
"""The longest unit text accepted (``deg/h/sqrt(Hz)`` is 14): pint never sees more."""


def _check_unit_text(unit: str) -> None:
    """Refuse a unit text that pint would read as more than one unit.

    A quantity is one number and one unit: ``12 345 ppm`` is not 12·345 ppm and
    ``0.5 arcsec 3`` not 1.5″, so a number or a ``+``/``-`` term outside an exponent
    is an error, as is a unit longer than :data:`MAX_UNIT_LENGTH` or an exponent
    beyond ±9.
    """
    text = unit.strip()
    if len(text) > MAX_UNIT_LENGTH:
        raise ValueError(f"unit text of {len(text)} characters (at most {MAX_UNIT_LENGTH})")
    if re.match(r",\d", text):
        raise ValueError(f"unparsable unit {text[:80]!r}: a decimal comma? write 0.01, not 0,01")
    stray = unexpected_in_unit(text)
    if stray is not None:
        raise ValueError(f"unexpected {stray!r} in the unit {text[:80]!r}: a quantity is one number "
                         "and one unit (no spaces inside a number, no factor or sum after the unit)")
    _check_powers(normalise_unit(text))
    for exponent in _EXPONENT_RE.findall(text):
        if abs(_exponent_value(exponent)) > 9:
            raise ValueError(f"exponent {exponent!r} in the unit {text[:80]!r} is out of range "
                             "(at most 9 in magnitude)")


def _check_powers(text: str) -> None:
    """Every ``**``/``^`` takes a plain number (``s^2``, ``h**-0.5``, ``h^(1/2)``) and no power
    is raised again (``deg**9**9``, ``deg**(9**9**9)``): pint would evaluate such a tower as an
    integer with hundreds of millions of digits (a hang) or overflow a float."""
    for power in _POWER_RE.finditer(text):
        exponent = _EXPONENT_RE.match(text, power.start())
        if exponent is None:
            raise ValueError(f"unparsable unit {text[:80]!r}: an exponent must be a number, such "
                             "as s^2 or h^(1/2)")
        if _POWER_RE.match(text, exponent.end()):
            raise ValueError(f"unparsable unit {text[:80]!r}: a power of a power (write one "
                             "exponent, such as s^2 or h^(1/2))")


def _exponent_value(exponent: str) -> float:
    body = exponent.lstrip("*^").strip("()")
    if "/" in body:
        num, den = body.split("/")
        return float(num) / float(den) if float(den) else math.inf
    return float(body)


def unexpected_in_unit(unit: str) -> str | None:
    """The first number or ``+``/``-`` term in a unit text outside an exponent, else ``None``.

    Digits inside a unit name (``h2``-style names are not defined here) and exponents
    (``s^2``, ``h**0.5``, ``s**-2``, ``h^(1/2)``) are allowed; ``345 ppm``, ``arcsec 3``,
    ``deg/h + 1`` are not.
    """
    remaining = _EXPONENT_RE.sub("", unit)
    if remaining == "1" or remaining.startswith("1/"):  # "1" and "1/s" are units, not factors
        remaining = remaining[1:]
    found = _STRAY_RE.search(remaining)
    if found is None:
        return None
    return found.group(0).strip() or found.group(0)


def normalise_unit(unit: str) -> str:
    """``" deg / sqrt( h ) "`` → ``"deg/sqrt(h)"``: whitespace collapsed, not converted."""
    unit = re.sub(r"\s+", " ", unit.strip())
    return re.sub(r"\s*([*/^()])\s*", r"\1", unit)


@lru_cache(maxsize=1024)
def parse_unit(unit: str) -> pint.Quantity:
    """The quantity ``1 unit`` (``""`` is dimensionless 1); ``ValueError`` if unknown.

    Memoised (a spec repeats a handful of units); do not modify the result in place.
    """
    ureg = registry()
    if not unit.strip():
        return ureg.Quantity(1.0)
    _check_unit_text(unit)
    try:
        parsed = ureg.parse_expression(unit)
    except Exception as exc:  # pint raises many types (undefined unit, syntax, token)
        raise ValueError(f"unknown or unparsable unit {unit.strip()!r} ({_reason(exc)})") from exc
    try:
        if not isinstance(parsed, ureg.Quantity):
            parsed = ureg.Quantity(float(parsed))
        size = float(parsed.to_base_units().magnitude)
    except (TypeError, ValueError, ArithmeticError):  # a complex factor (sqrt(-1)), an overflow
        size = math.nan
    if not (math.isfinite(size) and size > 0):
        hint = " (a decimal comma? write 0.01, not 0,01)" if re.match(r"\s*,\d", unit) else ""
        raise ValueError(f"unparsable unit {unit.strip()!r}: not a positive multiple of a "
                         f"unit{hint}")
    return parsed


def parse_quantity(text: str) -> pint.Quantity:
    """Parse ``"0.01 deg/h"``, ``"1 deg/sqrt(h)"``, ``"10 ppm"`` into a pint Quantity.

    Raises ``ValueError`` with a clear message when the text has no leading number or
    its unit is unknown or unparsable.
    """
    value, unit = split_quantity(text)
    return value * parse_unit(unit)


def _reason(exc: Exception) -> str:
    import pint

    if isinstance(exc, pint.UndefinedUnitError):
        names = ", ".join(repr(n) for n in exc.unit_names) if exc.unit_names else "?"
        return f"{names} is not a known unit"
    if "EOF" in str(exc):
        return "unbalanced parentheses"
    return " ".join(str(exc).split()) or type(exc).__name__


# --------------------------------------------------------------------------- conversion

def convert(value: object, dimension: str, *, field: str,
            example: str | None = None) -> Converted:
    """Parse a spec value and convert it to the SI unit of ``dimension``.

    ``value`` is a string (``"0.01 deg/h"``) or, for dimensionless terms only
    (``dimension == ""``), a bare number (as a number or a string without a unit), whose
    magnitude must be below :data:`BARE_RATIO_LIMIT` (0.1). Raises :class:`InputError` naming ``field``
    for a wrong type, unknown unit, wrong dimension, NaN or infinity; ``example``
    is shown in those messages instead of the dimension's default example unit.
    """
    expected = describe_dimension(dimension, example)
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise InputError(f"expected {expected}, got {show_value(value)}", field=field)
    if isinstance(value, str):
        number, unit, quantity = _parse_for_field(value, expected, field=field)
    else:
        number, unit, quantity = float(value), "", None
        if dimension:
            raise InputError(f"expected {expected}, got the bare number "
                             f"{value!r} (a unit is required)", field=field)
    if not math.isfinite(number):
        raise InputError(f"expected a finite number, got {show_value(value)}", field=field)
    si = number if quantity is None else _to_base(number, unit, quantity, dimension, value, expected, field)
    if si != 0 and not SI_RANGE[0] <= abs(si) <= SI_RANGE[1]:
        raise InputError(f"{show_value(value)} is out of range ({si:.3g} in SI units); expected 0 or "
                         f"a magnitude from {SI_RANGE[0]:g} to {SI_RANGE[1]:g} in SI units",
                         field=field)
    if not dimension and not unit and abs(number) >= BARE_RATIO_LIMIT:
        raise InputError(_bare_ratio_message(number), field=field)
    return Converted(value=number, unit=unit, value_si=si)


def _bare_ratio_message(number: float) -> str:
    shown = f"{number:g}"
    return (f"expected a ratio such as 1e-5 or '10 ppm'; the bare number {shown} would be "
            f"{number * 100:g} % (write '{shown} ppm' if you meant ppm)")


def to_si(value: object, dimension: str, *, field: str,
          example: str | None = None) -> tuple[float, str]:
    """``(value in the SI unit of dimension, unit as written and normalised)``.

    See :func:`convert` for what is accepted and the errors raised.
    """
    converted = convert(value, dimension, field=field, example=example)
    return converted.value_si, converted.unit


def from_si(value_si: float, dimension: str, unit: str) -> float:
    """Express an SI value of ``dimension`` in ``unit`` (``""`` = the SI unit itself).

    Raises ``ValueError`` if the unit is unknown or not of that dimension.
    """
    return value_si / si_factor(unit, dimension)


@lru_cache(maxsize=512)
def si_factor(unit: str, dimension: str) -> float:
    """How many SI units of ``dimension`` one ``unit`` is (memoised: units are multiplicative here).

    Raises ``ValueError`` if the unit is unknown or not of that dimension.
    """
    one = parse_unit(unit)
    if one.dimensionality != _dimensionality(dimension):
        raise ValueError(f"unit {unit!r} is not {describe_dimension(dimension)}")
    return _base_magnitude(unit)


def _parse_for_field(text: str, expected: str, *, field: str) -> tuple[float, str, object]:
    try:
        number, unit = split_quantity(text)
    except ValueError:
        raise InputError(f"expected {expected}, got {show_value(text)} (no leading number)",
                         field=field) from None
    if unit and not math.isfinite(number):
        raise InputError(f"expected a finite number, got {show_value(text)}", field=field)
    try:
        one = parse_unit(unit)
    except ValueError as exc:
        raise InputError(f"{exc}; expected {expected}", field=field) from None
    return number, unit, one


def _to_base(number: float, unit: str, one: object, dimension: str, original: object,
             expected: str, field: str) -> float:
    """number × (1 unit in SI), after checking the unit's dimension."""
    if one.dimensionality != _dimensionality(dimension):  # type: ignore[attr-defined]
        got = _format_dimensionality(one.dimensionality)  # type: ignore[attr-defined]
        if got == "dimensionless":
            misalignment = (field.removesuffix(".unit").removesuffix(".value").endswith("misalignment")
                            and "azimuth_error" not in field)  # reference.azimuth_error.*: an azimuth
            if dimension == "[angle]" and unit.strip() in CROSS_AXIS_UNITS and misalignment:
                return number * _base_magnitude(unit)  # a cross-axis sensitivity: 1 % is 0.01 rad
            got = ("no unit; a unit is required" if not unit
                   else f"{show_value(unit, 80)} is a dimensionless ratio")
        raise InputError(f"expected {expected}, got {show_value(original)} ({got})", field=field)
    si = number * _base_magnitude(unit)
    if not math.isfinite(si):
        raise InputError(f"expected a finite number, got {show_value(original)}", field=field)
    return si


@lru_cache(maxsize=1024)
def _base_magnitude(unit: str) -> float:
    """How many SI units one ``unit`` is (memoised by the unit's text)."""
    return float(parse_unit(unit).to_base_units().magnitude)


def in_unit(value_si: float, term_id: str, unit: str) -> float | None:
    """An SI value of the term ``term_id`` expressed in ``unit`` (None when infinite)."""
    if not math.isfinite(value_si):
        return None
    dimension = TERM_BY_ID[term_id].dimension
    if dimension == "[angle]" and unit.strip() in CROSS_AXIS_UNITS and term_id.endswith(".misalignment"):
        return value_si / _base_magnitude(unit)  # a cross-axis sensitivity, as read: 1 % is 0.01 rad
    return from_si(value_si, dimension, unit)


def parse_fraction(raw: object, *, open_interval: bool = False) -> float:
    """A percentage ('95 %', '10 %') or a bare fraction (0.95) as a fraction.

    ``open_interval``: in (0, 1), a confidence level; otherwise in [0, 1), a margin or a
    guard band. Raises ``ValueError`` with the message of an input error.
    """
    expected = "a percentage in (0 %, 100 %) such as '95 %'" if open_interval else \
        "a percentage from 0 % to below 100 % such as '10 %'"
    if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
        raise ValueError(f"expected {expected}, got {show_value(raw)}")
    if isinstance(raw, str):
        text = raw.strip()
        try:
            value = float(text.removesuffix("%")) / 100.0 if text.endswith("%") else math.nan
        except ValueError:
            value = math.nan
    else:
        value = float(raw)
    low_ok = value > 0.0 if open_interval else value >= 0.0
    if not (math.isfinite(value) and low_ok and value < 1.0):
        raise ValueError(f"expected {expected}, got {show_value(raw)}")
    return value
