"""The sandbox of a user's own template (``--template``) and its limits.

A user template runs in jinja2's sandbox (:func:`sandbox_class`, its environment built by
:func:`gyroreq.report.render.render`) with limits: its time (:data:`TEMPLATE_TIME_LIMIT_S`,
a watchdog thread and a check at each call, filter, operator and write), its output and the
strings it builds (:data:`TEMPLATE_OUTPUT_LIMIT`), its lists (:data:`TEMPLATE_ITEMS_LIMIT`)
and integers (:data:`TEMPLATE_INT_BITS_LIMIT`); over one, :class:`TemplateLimitError`
(:func:`render_limited`). The operations jinja2's sandbox refuses (attributes starting with
``_``, unsafe methods) stay refused.
"""

from __future__ import annotations

import io
import re
import time
from collections.abc import Callable, Iterable, Mapping
from contextvars import ContextVar
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, cast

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


def guarded_finalize(finalize: Callable[[Any], Any] | None, fmt: str) -> Callable[[Any], Any]:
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
def sandbox_class() -> Any:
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


def render_limited(env: Any, name: str, context: dict[str, Any]) -> str:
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
