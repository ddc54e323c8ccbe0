"""A small SVG chart writer: curves and horizontal bars on linear or log axes, legends
beside the data, for the budget report's inline plots (:mod:`gyroreq.report.plots`).

Why not matplotlib or a chart library: the HTML report must cost at most 1.5x the
Markdown one (benchmarks/html_report.py). matplotlib's import alone (0.6 s here) exceeds
that, and pygal (0.12 s import, 0.18 s per log-axis chart) would too. This writes the same
content in about 10 ms: fixed layout in points, ticks per decade on log axes, text widths
from DejaVu Sans advances, coordinates rounded so the same document gives the same bytes.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

FONT_FAMILY = "DejaVu Sans, Bitstream Vera Sans, Verdana, Arial, sans-serif"
FONT_SIZE = 9.0
"""Tick and axis labels (pt, as matplotlib's ``font.size`` in :data:`STYLE`)."""
SMALL_SIZE = 7.0
"""Legends and bar annotations (pt)."""
AXES_WIDTH = 340.0
"""The data area's width (pt) in every plot; the figure grows with its labels and legend."""
CURVE_HEIGHT = 190.0
"""The data area's height (pt) of the curve plots."""
BAR_PITCH = 16.0
"""The data area's height (pt) per bar of the bar plots."""
MIN_BARS = 3
"""The bar plots' data area is at least this many bars high (fewer bars are centred)."""
TARGET_RED, MARKER_GREY = "#d62728", "#7f7f7f"
DASHED, DOTTED = "3.7,1.6", "1,1.65"
"""matplotlib's ``--`` and ``:`` at a 1 pt line."""
CYCLE = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2")
"""Lines without a term of their own (the procedures): matplotlib's default colours, red
(the target's) left out."""
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
_ADVANCE = {
    **dict.fromkeys("0123456789", 0.636), " ": 0.318, ".": 0.318, ",": 0.318, ":": 0.337,
    ";": 0.337, "-": 0.361, "−": 0.838, "/": 0.337, "(": 0.39, ")": 0.39, "%": 0.95,
    "×": 0.838, "′": 0.35, "·": 0.318, "a": 0.613, "b": 0.635, "c": 0.55, "d": 0.635,
    "e": 0.615, "f": 0.352, "g": 0.635, "h": 0.634, "i": 0.278, "j": 0.278, "k": 0.579,
    "l": 0.278, "m": 0.974, "n": 0.634, "o": 0.612, "p": 0.635, "q": 0.635, "r": 0.411,
    "s": 0.521, "t": 0.392, "u": 0.634, "v": 0.592, "w": 0.818, "x": 0.592, "y": 0.592,
    "z": 0.525, "I": 0.295, "J": 0.295, "M": 0.863, "W": 0.989,
    **dict.fromkeys("жшщюыМЖШЩЮЫДФ", 0.9),
}
"""Approximate advances (em) of DejaVu Sans, for layout only (others: 0.7, a little wide)."""


def text_width(text: str, size: float) -> float:
    """The approximate width (pt) of ``text`` at ``size``: enough room, never an overlap."""
    return size * sum(_ADVANCE.get(ch, 0.7) for ch in text)


def _num(value: float) -> str:
    """A coordinate in the SVG: two decimals, no trailing zeros (the same text every run)."""
    text = f"{value:.2f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


@dataclass(frozen=True)
class Line:
    """A legend entry's line style (and the style of what it stands for)."""

    color: str
    width: float = 1.0
    dash: str | None = None
    label: str = ""

    def attributes(self) -> str:
        dash = f' stroke-dasharray="{self.dash}"' if self.dash else ""
        return f'fill="none" stroke="{self.color}" stroke-width="{_num(self.width)}"{dash}'


@dataclass(frozen=True)
class Scale:
    """Data [lo, hi] → position [start, end] (pt), linear or log10."""

    lo: float
    hi: float
    log: bool
    start: float
    end: float

    def __call__(self, value: float) -> float:
        if self.log:
            t = (math.log10(value) - math.log10(self.lo)) / (math.log10(self.hi) - math.log10(self.lo))
        else:
            t = (value - self.lo) / (self.hi - self.lo)
        return self.start + t * (self.end - self.start)

    def inside(self, value: float) -> bool:
        low, high = min(self.lo, self.hi), max(self.lo, self.hi)
        return low * (1 - 1e-9) - 1e-12 <= value <= high * (1 + 1e-9) + 1e-12


def data_limits(values: Sequence[float], log: bool, margin: float = 0.05,
                zero: bool = False) -> tuple[float, float]:
    """The axis range of ``values`` (non-finite ones, and non-positive ones on a log axis,
    left out) widened by ``margin`` of the span on each side (in log10 on a log axis), as
    matplotlib's autoscale; ``zero``: start exactly at 0 (bars)."""
    shown = [v for v in values if math.isfinite(v) and (v > 0 or not log)]
    if not shown:
        return (1.0, 10.0) if log else (0.0, 1.0)
    lo, hi = min(shown), max(shown)
    if log:
        a, b = math.log10(lo), math.log10(hi)
        if b - a < 1e-12:
            a, b = a - 0.5, b + 0.5
        span = b - a
        return 10 ** (a - margin * span), 10 ** (b + margin * span)
    if zero:
        lo = min(lo, 0.0)
    if hi - lo < 1e-300:
        lo, hi = (lo - 1.0, hi + 1.0) if lo == 0 else (lo - 0.05 * abs(lo), hi + 0.05 * abs(hi))
    span = hi - lo
    return (lo if zero and lo == 0 else lo - margin * span), hi + margin * span


@dataclass(frozen=True)
class Ticks:
    """Major ticks with their labels, minor ticks without."""

    major: list[tuple[float, str]]
    minor: list[float]


def linear_ticks(lo: float, hi: float, bins: int) -> Ticks:
    """At most about ``bins`` ticks on a 1-2-2.5-5 step (matplotlib's ``MaxNLocator``),
    labelled with the decimals the step needs."""
    raw = (hi - lo) / bins
    magnitude = 10.0 ** math.floor(math.log10(raw))
    step, factor = 10 * magnitude, 10.0
    for factor in (1.0, 2.0, 2.5, 5.0, 10.0):
        if factor * magnitude >= raw * (1 - 1e-9):
            step = factor * magnitude
            break
    decimals = max(0, -math.floor(math.log10(step) + 1e-9)) + (1 if factor == 2.5 else 0)
    first, last = math.ceil(lo / step - 1e-9), math.floor(hi / step + 1e-9)
    major = []
    for k in range(first, last + 1):
        text = f"{k * step:.{decimals}f}"
        major.append((k * step, text.lstrip("-") if float(text) == 0 else text.replace("-", "−")))
    return Ticks(major, [])


def log_ticks(lo: float, hi: float) -> Ticks:
    """Decades, labelled 10ⁿ, and minor ticks at 2…9 of each decade; when the range holds
    fewer than two decades, the minor ticks at 2, 3 and 5 are labelled too (all of them
    below half a decade), as matplotlib's ``LogFormatter`` does."""
    k_lo, k_hi = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
    scale = Scale(lo, hi, True, 0.0, 1.0)
    decades = [k for k in range(k_lo, k_hi + 1) if scale.inside(10.0 ** k)]
    minor = [(m, k) for k in range(k_lo, k_hi + 1) for m in range(2, 10) if scale.inside(m * 10.0 ** k)]
    labelled: set[int] = set()
    if len(decades) < 2:
        labelled = {2, 3, 5} if math.log10(hi / lo) > 0.5 else set(range(2, 10))
    major = [(10.0 ** k, "10" + str(k).translate(_SUPERSCRIPT)) for k in decades]
    major += [(m * 10.0 ** k, f"{m * 10.0 ** k:g}") for m, k in minor if m in labelled]
    return Ticks(sorted(major), [m * 10.0 ** k for m, k in minor if m not in labelled])


class Svg:
    """The elements of one SVG figure, written in order (later on top)."""

    def __init__(self) -> None:
        self.parts: list[str] = []

    def path(self, points: Sequence[tuple[float, float]], style: str, close: bool = False) -> None:
        if len(points) < 2 and not close:
            return
        d = "M" + " L".join(f"{_num(x)} {_num(y)}" for x, y in points) + (" Z" if close else "")
        self.parts.append(f'<path d="{d}" {style}/>')

    def rect(self, x: float, y: float, width: float, height: float, fill: str) -> None:
        """A bar, as a closed path."""
        self.path([(x, y), (x + width, y), (x + width, y + height), (x, y + height)],
                  f'fill="{fill}" stroke="none"', close=True)

    def text(self, x: float, y: float, text: str, size: float, anchor: str = "start",
             middle: bool = False, rotate: bool = False) -> None:
        """Text at (x, y): its baseline there, or (``middle``) its middle height."""
        if middle:
            y += 0.35 * size
        attributes = f'x="{_num(x)}" y="{_num(y)}" font-size="{_num(size)}"'
        if anchor != "start":
            attributes += f' text-anchor="{anchor}"'
        if rotate:
            attributes += f' transform="rotate(-90 {_num(x)} {_num(y)})"'
        self.parts.append(f"<text {attributes}>{_escape(text)}</text>")

    def document(self, width: float, height: float) -> str:
        head = (f'<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{_num(width)}pt" '
                f'height="{_num(height)}pt" viewBox="0 0 {_num(width)} {_num(height)}" '
                f'font-family="{FONT_FAMILY}">')
        background = f'<rect width="{_num(width)}" height="{_num(height)}" fill="#ffffff"/>'
        return "\n".join([head, background, *self.parts, "</svg>"]) + "\n"


TICK, TICK_PAD, LABEL_PAD, EDGE = 3.5, 3.5, 4.0, 4.0
LINE_HEIGHT = 1.2 * FONT_SIZE


def _x_axis(svg: Svg, x: Scale, ticks: Ticks, bottom: float, top: float, label: str,
            grid: bool) -> float:
    """Ticks, labels and the label of the x axis below ``bottom``; returns the y under it."""
    for value in ticks.minor:
        svg.path([(x(value), bottom), (x(value), bottom + 2.0)], 'stroke="#000000" stroke-width="0.6"')
    for value, text in ticks.major:
        if grid:
            svg.path([(x(value), top), (x(value), bottom)],
                     'stroke="#b0b0b0" stroke-opacity="0.3" stroke-width="0.8"')
        svg.path([(x(value), bottom), (x(value), bottom + TICK)], 'stroke="#000000" stroke-width="0.8"')
        svg.text(x(value), bottom + TICK + TICK_PAD + FONT_SIZE, text, FONT_SIZE, "middle")
    under = bottom + TICK + TICK_PAD + LINE_HEIGHT + LABEL_PAD
    svg.text((x.start + x.end) / 2, under + FONT_SIZE, label, FONT_SIZE, "middle")
    return under + LINE_HEIGHT


def _y_axis(svg: Svg, y: Scale, ticks: Ticks, left: float, right: float, label: str | None) -> None:
    """Ticks, grid and labels of a numeric y axis left of ``left`` (the label at x = EDGE)."""
    for value in ticks.minor:
        svg.path([(left - 2.0, y(value)), (left, y(value))], 'stroke="#000000" stroke-width="0.6"')
    for value, text in ticks.major:
        svg.path([(left, y(value)), (right, y(value))],
                 'stroke="#b0b0b0" stroke-opacity="0.3" stroke-width="0.8"')
        svg.path([(left - TICK, y(value)), (left, y(value))], 'stroke="#000000" stroke-width="0.8"')
        svg.text(left - TICK - TICK_PAD, y(value), text, FONT_SIZE, "end", middle=True)
    if label:
        svg.text(EDGE + FONT_SIZE, (y.start + y.end) / 2, label, FONT_SIZE, "middle", rotate=True)


def _tick_labels_width(ticks: Ticks) -> float:
    return max((text_width(text, FONT_SIZE) for _, text in ticks.major), default=0.0)


LEGEND_PAD, HANDLE = 0.4 * SMALL_SIZE, 2.0 * SMALL_SIZE
ROW = 1.5 * SMALL_SIZE
NOTE_GAP = 0.3 * SMALL_SIZE


def legend_size(entries: Sequence[Line], columns: int = 1) -> tuple[float, float]:
    """Width and height (pt) of a legend of ``entries`` in ``columns``."""
    if not entries:
        return 0.0, 0.0
    widths = _column_widths(entries, columns)
    rows = math.ceil(len(entries) / columns)
    return sum(widths) + 2 * LEGEND_PAD + SMALL_SIZE * (len(widths) - 1), rows * ROW + 2 * LEGEND_PAD


def _column_widths(entries: Sequence[Line], columns: int) -> list[float]:
    rows = math.ceil(len(entries) / columns)
    return [max(HANDLE + 0.8 * SMALL_SIZE + text_width(e.label, SMALL_SIZE)
                for e in entries[c * rows:(c + 1) * rows])
            for c in range(columns) if entries[c * rows:(c + 1) * rows]]


def draw_legend(svg: Svg, entries: Sequence[Line], x: float, y: float, columns: int = 1) -> None:
    """A framed legend with its top left corner at (x, y), filled column by column."""
    if not entries:
        return
    width, height = legend_size(entries, columns)
    svg.parts.append(f'<rect x="{_num(x)}" y="{_num(y)}" width="{_num(width)}" height="{_num(height)}" '
                     'rx="2" fill="#ffffff" fill-opacity="0.8" stroke="#cccccc" stroke-width="0.8"/>')
    rows = math.ceil(len(entries) / columns)
    left = x + LEGEND_PAD
    for c, column_width in enumerate(_column_widths(entries, columns)):
        for r, entry in enumerate(entries[c * rows:(c + 1) * rows]):
            middle = y + LEGEND_PAD + (r + 0.5) * ROW
            svg.path([(left, middle), (left + HANDLE, middle)], entry.attributes())
            svg.text(left + HANDLE + 0.8 * SMALL_SIZE, middle, entry.label, SMALL_SIZE, middle=True)
        left += column_width + SMALL_SIZE


@dataclass(frozen=True)
class Series:
    """A polyline of the curve plots; points where y is not positive and finite are gaps."""

    x: Sequence[float]
    y: Sequence[float]
    line: Line


def curve_chart(series: Sequence[Series], xlabel: str, ylabel: str, logx: bool,
                hline: Line | None = None, hline_at: float | None = None,
                vline: Line | None = None, vline_at: float | None = None) -> str:
    """Lines on a log y axis (x linear or log), a horizontal line (the requirement) and a
    vertical one (the spec's value) across the data area, the legend outside it on the right."""
    xs = [v for s in series for v in s.x] + ([vline_at] if vline_at is not None else [])
    ys = [v for s in series for v in s.y] + ([hline_at] if hline_at is not None else [])
    x_lo, x_hi = data_limits(xs, logx)
    y_lo, y_hi = data_limits(ys, True)
    x_ticks = log_ticks(x_lo, x_hi) if logx else linear_ticks(x_lo, x_hi, 9)
    y_ticks = log_ticks(y_lo, y_hi)
    entries = [s.line for s in series] + [line for line in (hline, vline) if line is not None]
    legend_w, legend_h = legend_size(entries)
    left = EDGE + LINE_HEIGHT + LABEL_PAD + _tick_labels_width(y_ticks) + TICK_PAD + TICK
    top = EDGE + FONT_SIZE / 2
    right = left + AXES_WIDTH
    bottom = top + CURVE_HEIGHT
    x = Scale(x_lo, x_hi, logx, left, right)
    y = Scale(y_lo, y_hi, True, bottom, top)
    svg = Svg()
    _y_axis(svg, y, y_ticks, left, right, ylabel)
    under = _x_axis(svg, x, x_ticks, bottom, top, xlabel, grid=True)
    for s in series:
        run: list[tuple[float, float]] = []
        for xv, yv in [*zip(s.x, s.y, strict=True), (math.nan, math.nan)]:
            if math.isfinite(yv) and yv > 0 and math.isfinite(xv) and (xv > 0 or not logx):
                run.append((x(xv), y(yv)))
            else:  # masked, not clamped
                svg.path(run, s.line.attributes())
                run = []
    if hline is not None and hline_at is not None:
        svg.path([(left, y(hline_at)), (right, y(hline_at))], hline.attributes())
    if vline is not None and vline_at is not None:
        svg.path([(x(vline_at), top), (x(vline_at), bottom)], vline.attributes())
    svg.path([(left, top), (right, top), (right, bottom), (left, bottom)],
             'fill="none" stroke="#000000" stroke-width="0.8"', close=True)
    legend_x = right + 0.01 * AXES_WIDTH
    draw_legend(svg, entries, legend_x, top)
    return svg.document(legend_x + legend_w + EDGE, max(under, top + legend_h) + EDGE)


@dataclass(frozen=True)
class Bar:
    """One horizontal bar from ``start`` to ``end`` (data units), its label on the y axis and
    its annotation right of its end."""

    label: str
    start: float
    end: float
    color: str
    note: str


def bar_chart(bars: Sequence[Bar], xlabel: str, lines: Sequence[tuple[Line, float]],
              x_range: tuple[float, float], logx: bool = False, columns: int = 1) -> str:
    """Horizontal bars, the first on top; vertical ``lines`` (requirement, limits) across the
    data area; the legend of those lines centred under the x label, outside the data. The
    x range is widened on the right until every annotation fits inside the data area."""
    x_lo, x_hi = x_range
    for bar in bars:  # room for the annotations: end + note within the data area
        width = NOTE_GAP + text_width(bar.note, SMALL_SIZE)
        if width < AXES_WIDTH and (bar.end > 0 or not logx):
            if logx:
                span = (math.log10(bar.end) - math.log10(x_lo)) * AXES_WIDTH / (AXES_WIDTH - width)
                x_hi = max(x_hi, 10 ** (math.log10(x_lo) + span))
            else:
                x_hi = max(x_hi, x_lo + (bar.end - x_lo) * AXES_WIDTH / (AXES_WIDTH - width))
    x_ticks = log_ticks(x_lo, x_hi) if logx else linear_ticks(x_lo, x_hi, 9)
    label_w = max((text_width(b.label, FONT_SIZE) for b in bars), default=0.0)
    left = EDGE + label_w + TICK_PAD + TICK
    top = EDGE + FONT_SIZE / 2
    right = left + AXES_WIDTH
    bottom = top + BAR_PITCH * (max(len(bars), MIN_BARS) + 0.4)
    offset = top + BAR_PITCH * (0.2 + (max(len(bars), MIN_BARS) - len(bars)) / 2)
    x = Scale(x_lo, x_hi, logx, left, right)
    svg = Svg()
    under = _x_axis(svg, x, x_ticks, bottom, top, xlabel, grid=True)
    for k, bar in enumerate(bars):
        middle = offset + (k + 0.5) * BAR_PITCH
        start = x(max(bar.start, x_lo)) if logx else x(bar.start)
        end = x(bar.end) if (bar.end > 0 or not logx) else start
        svg.rect(start, middle - 0.4 * BAR_PITCH, max(end - start, 0.0), 0.8 * BAR_PITCH, bar.color)
        svg.path([(left - TICK, middle), (left, middle)], 'stroke="#000000" stroke-width="0.8"')
        svg.text(left - TICK - TICK_PAD, middle, bar.label, FONT_SIZE, "end", middle=True)
        svg.text(end + NOTE_GAP, middle, bar.note, SMALL_SIZE, middle=True)
    for line, at in lines:
        svg.path([(x(at), top), (x(at), bottom)], line.attributes())
    svg.path([(left, top), (right, top), (right, bottom), (left, bottom)],
             'fill="none" stroke="#000000" stroke-width="0.8"', close=True)
    entries = [line for line, _ in lines]
    legend_w, legend_h = legend_size(entries, columns)
    legend_x = max(EDGE, (left + right) / 2 - legend_w / 2)
    if entries:
        under += LABEL_PAD
        draw_legend(svg, entries, legend_x, under, columns)
        under += legend_h
    width = max(right + EDGE, legend_x + legend_w + EDGE)
    return svg.document(width, under + EDGE)


# --- the budget report's plots ----------------------------------------------------------
