"""Safe YAML loading that remembers where every field is.

Only :class:`yaml.SafeLoader` is used (a subclass that adds nothing but YAML 1.2
floats such as ``1e-3``, which YAML 1.1 reads as a string), so tags such as
``!!python/object`` are rejected. Besides the data, :func:`load_yaml` returns the
1-based line of every mapping key and sequence item under its dotted path
(``sensors.gyro.bias_repeatability``, ``candidates[0].name``; ``""`` is the document).
Every failure is an :class:`~gyroreq.errors.InputError` naming the file and the line.
"""

from __future__ import annotations

import copy
import hashlib
import math
import os
import re
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar

import yaml

from gyroreq.errors import InputError, join_field, one_line, show_value
from gyroreq.inputfiles import record as record_input

_FLOAT_1_2 = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+
        |[-+]?\.[0-9][0-9_]*[eE][-+]?[0-9]+)$""",
    re.VERBOSE,
)


_BaseLoader: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""libyaml's safe loader when PyYAML was built with it (≈ 10× faster), else the pure one."""


class _SafeLoader(_BaseLoader):
    """SafeLoader that also reads exponent floats without a dot (``1e-3``) as floats."""

    yaml_implicit_resolvers: ClassVar[dict[str, list]] = {
        key: list(value) for key, value in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }


_SafeLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_1_2,
                                  list("-+0123456789."))

MAX_EXPANDED_NODES = 100_000
"""The most YAML nodes a document may hold once its aliases are expanded (a spec has a few
hundred): a 700-byte "billion laughs" document is refused before anything walks it."""

MAX_INTEGER_DIGITS = 30
"""The longest integer literal accepted; Python refuses to convert past 4300 digits, and
no spec field needs more than a handful."""

_INT_TAG = "tag:yaml.org,2002:int"

STDIN = "-"
"""The path that means standard input (the command-line convention)."""

STDIN_NAME = "<stdin>"
"""How messages and documents name standard input."""

_stdin_text: str | None = None


FIELD_LIMIT = 80
"""The most characters of a dotted field a message shows (a spec's longest is about 50; a
longer one holds a user's key, and messages echo at most 80 characters of what a user wrote)."""


def shown_field(field: str, limit: int = FIELD_LIMIT) -> str:
    """A dotted field as a message shows it: control, format and line-break characters of a
    key escaped (a key may be any YAML string, ``"a\\nb"`` too), at most ``limit`` characters."""
    if not field.isprintable():
        field = "".join(c if c.isprintable() else repr(c)[1:-1] for c in field)
    return field if len(field) <= limit else field[: limit - 3] + "..."


def read_stdin() -> str:
    """Standard input as UTF-8 text, read once per process (later calls return the same text).

    Non-UTF-8 input is an :class:`InputError` naming ``<stdin>``.
    """
    global _stdin_text
    if _stdin_text is None:
        data = sys.stdin.buffer.read() if hasattr(sys.stdin, "buffer") else sys.stdin.read().encode()
        try:
            _stdin_text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise InputError(f"not UTF-8 text (byte {exc.start})", file=STDIN_NAME) from None
    return _stdin_text


def display_name(path: str) -> str:
    """How messages and documents name the input at ``path`` (``<stdin>`` for ``-``)."""
    return STDIN_NAME if path == STDIN else path


def source_digest(file: str | None) -> str | None:
    """SHA-256 (hex) of the bytes a spec was read from: the file, or standard input for
    ``<stdin>``; ``None`` for a mapping (no file) or a file that is no longer there."""
    if file == STDIN_NAME and _stdin_text is not None:
        return hashlib.sha256(_stdin_text.encode("utf-8")).hexdigest()
    if file and Path(file).is_file():
        return hashlib.sha256(Path(file).read_bytes()).hexdigest()
    return None


def load_yaml(source: str | os.PathLike[str], *, file: str | None = None,
              ) -> tuple[object, dict[str, int]]:
    """Load one YAML document whose top level must be a mapping.

    ``source`` is a path (any :class:`os.PathLike`, e.g. :class:`pathlib.Path`) or the
    YAML text itself (a ``str``). ``file`` names the source in messages (default: the
    path, or ``<input>``). Returns ``(data, lines)`` with ``lines`` mapping dotted
    field paths to 1-based line numbers.
    """
    if isinstance(source, os.PathLike):
        file = file or os.fspath(source)
        text = read_text(Path(source), file=file)
    else:
        text = source
    return _parse(text, file=file or "<input>")


def load_source(source: object, *, file: str | None, what: str,
                ) -> tuple[dict[str, Any], dict[str, int], str | None]:
    """``(raw mapping, lines, file)`` from a YAML path or an already parsed mapping.

    ``"-"`` reads standard input (named ``<stdin>`` in messages). A mapping is
    deep-copied and has no line numbers; anything else is an
    :class:`InputError` saying a ``what`` (e.g. "spec") file path or mapping was expected.
    """
    if isinstance(source, Mapping):
        return copy.deepcopy(dict(source)), {}, file
    if source == STDIN:
        data, lines = load_yaml(read_stdin(), file=STDIN_NAME)
        return data, lines, STDIN_NAME  # type: ignore[return-value]  # load_yaml guarantees a mapping
    if isinstance(source, (str, os.PathLike)):
        file = file or os.fspath(source)
        data, lines = load_yaml(Path(source), file=file)
        return data, lines, file  # type: ignore[return-value]  # load_yaml guarantees a mapping
    raise InputError(f"expected a {what} file path or a mapping, got {type(source).__name__}",
                     file=file)


def parse_value(text: str, *, option: str) -> object:
    """One YAML value given on the command line, read like a spec's (finite numbers, no
    aliases beyond the cap); errors name ``option``."""
    try:
        data, _ = _parse(f"value: {text}\n", file=option)
    except InputError as err:
        raise InputError(err.message, field=option) from None
    assert isinstance(data, dict)  # the text is "value: …", a mapping by construction
    return data.get("value")


def read_text(path: Path, *, file: str) -> str:
    """The file's text (UTF-8), or an :class:`InputError` saying why it cannot be read (the
    path is recorded as an input of the command: :mod:`gyroreq.inputfiles`)."""
    try:
        text = path.read_text(encoding="utf-8")
        record_input(path, "input")
        return text
    except FileNotFoundError:
        raise InputError("file not found", file=file) from None
    except IsADirectoryError:
        raise InputError("is a directory, expected a YAML file", file=file) from None
    except PermissionError:
        raise InputError("permission denied", file=file) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start})", file=file) from None
    except OSError as exc:
        raise InputError(f"cannot read the file ({exc.strerror})", file=file) from None


def _parse(text: str, *, file: str) -> tuple[object, dict[str, int]]:
    try:
        loader = _SafeLoader(text)
    except UnicodeEncodeError as exc:  # a lone surrogate: an undecodable byte of a --set argument
        raise InputError("not UTF-8 text (an undecodable byte)", file=file,
                         line=text.count("\n", 0, exc.start) + 1) from None
    try:
        node = loader.get_single_node()
        if node is None:
            raise InputError("the file is empty; expected a YAML mapping", file=file, line=1)
        too_long = _check_expanded_size(node, file=file)
        lines: dict[str, int] = {"": node.start_mark.line + 1}
        _record_lines(node, "", lines, set(), file=file)
        if too_long is not None:  # named by its field now that the fields' lines are known
            line = too_long.start_mark.line + 1
            field = max((path for path, at in lines.items() if at == line and path),
                        key=len, default=None)
            raise InputError(f"an integer of {len(str(too_long.value))} digits; expected a number "
                             f"of at most {MAX_INTEGER_DIGITS} digits", file=file,
                             field=shown_field(field) if field else None, line=line)
        try:
            data = loader.construct_document(node)
        except (ValueError, TypeError, KeyError, IndexError, AttributeError, OverflowError):
            raise _scalar_error(node, file=file) from None  # e.g. !!int 1e3, a date 2001-13-45
        _check_numbers(data, "", lines, file=file)
    except yaml.MarkedYAMLError as exc:
        raise _yaml_error(exc, file=file) from None
    except yaml.reader.ReaderError as exc:  # a character YAML does not allow: no mark, a position
        line = text.count("\n", 0, exc.position) + 1
        shown = f"U+{exc.character:04X}" if isinstance(exc.character, int) else repr(exc.character)
        raise InputError(f"malformed YAML: the character {shown} is not allowed ({exc.reason})",
                         file=file, line=line) from None
    except yaml.YAMLError as exc:
        raise InputError(f"malformed YAML: {one_line(str(exc))}", file=file) from None
    except RecursionError:
        raise InputError("YAML nested too deeply or recursive", file=file) from None
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise InputError(f"the top level must be a mapping of keys, got a {_kind(data)}",
                         file=file, line=1)
    return data, lines


def _check_expanded_size(root: yaml.Node, *, file: str) -> yaml.ScalarNode | None:
    """Refuse a document whose aliases expand to more than :data:`MAX_EXPANDED_NODES` nodes.

    Sizes are memoised per node, so the check costs one visit per distinct node however
    often an alias repeats it. Returns the first integer scalar longer than
    :data:`MAX_INTEGER_DIGITS` digits (None if none): it must be refused before it is
    converted, under its field's name.
    """
    too_long: yaml.ScalarNode | None = None
    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()  # the nodes being sized: the path from the root (depth first)
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        if id(node) in sizes:
            continue
        children = _children(node)
        if not children_done:
            if any(id(child) in open_nodes or child is node for child in children):
                raise InputError("a YAML alias refers to a node that contains it (a recursive "
                                 "structure); expected a plain spec without anchors and aliases",
                                 file=file, line=node.start_mark.line + 1)
            open_nodes.add(id(node))
            stack.append((node, True))
            stack.extend((child, False) for child in children if id(child) not in sizes)
            continue
        if (too_long is None and isinstance(node, yaml.ScalarNode) and node.tag == _INT_TAG
                and len(str(node.value).lstrip("+-")) > MAX_INTEGER_DIGITS):
            too_long = node
        open_nodes.discard(id(node))
        sizes[id(node)] = 1 + sum(sizes.get(id(child), 1) for child in children)
        if sizes[id(node)] > MAX_EXPANDED_NODES:
            raise InputError(f"YAML aliases expand to more than {MAX_EXPANDED_NODES} nodes "
                             "(expected a plain spec; anchors and aliases are not needed)",
                             file=file, line=node.start_mark.line + 1)
    return too_long


def _scalar_error(root: yaml.Node, *, file: str) -> InputError:
    """The error for the first scalar whose tag (explicit, or resolved such as a timestamp)
    cannot construct it: PyYAML raises plain ValueError, KeyError, … for those."""
    probe = _SafeLoader("")
    seen: set[int] = set()
    stack = [root]
    try:
        while stack:
            node = stack.pop()
            if id(node) in seen:
                continue
            seen.add(id(node))
            stack.extend(reversed(_children(node)))
            if not isinstance(node, yaml.ScalarNode):
                continue
            try:
                probe.construct_object(node, deep=True)
            except Exception as exc:
                tag = str(node.tag).removeprefix("tag:yaml.org,2002:")
                why = f" ({one_line(str(exc))[:80]})" if tag == "timestamp" and isinstance(exc, ValueError) \
                    else ""  # "month must be in 1..12"; int()'s and the others' say nothing more
                return InputError(f"{show_value(node.value)} cannot be read as a YAML {tag}{why}; quote it "
                                  "to make it a string", file=file, line=node.start_mark.line + 1)
    finally:
        probe.dispose()
    return InputError("malformed YAML: a value its tag cannot construct", file=file)


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        return [part for pair in node.value for part in pair]
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    return []


def _check_numbers(data: object, path: str, lines: Mapping[str, int], *, file: str) -> None:
    """Every number in the document is finite: ``.nan`` and ``.inf`` are refused anywhere.

    (A quantity string such as ``'nan deg/h'`` is refused by the unit parser; this covers
    the plain-number fields, where NaN would compare false against every bound.)
    """
    if isinstance(data, float) and not math.isfinite(data):
        raise InputError(f"expected a finite number, got {data}", file=file,
                         line=lines.get(path), field=shown_field(path) or None)
    if isinstance(data, dict):
        for key, value in data.items():
            _check_numbers(value, join_field(path, str(key)), lines, file=file)
    elif isinstance(data, list):
        for index, item in enumerate(data):
            _check_numbers(item, f"{path}[{index}]", lines, file=file)


def _record_lines(node: yaml.Node, path: str, lines: dict[str, int], seen: set[int], *,
                  file: str) -> None:
    """Fill ``lines`` for every key and item below ``node`` (aliases visited once)."""
    if id(node) in seen:
        return
    seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        keys_here: set[str] = set()
        for key_node, value_node in node.value:
            key = str(key_node.value) if isinstance(key_node, yaml.ScalarNode) else "?"
            line = key_node.start_mark.line + 1
            if key in keys_here and key != "<<":
                raise InputError("duplicate key", file=file, line=line,
                                 field=shown_field(join_field(path, key)))
            keys_here.add(key)
            child = join_field(path, key)
            lines.setdefault(child, line)
            _record_lines(value_node, child, lines, seen, file=file)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            child = f"{path}[{index}]"
            lines.setdefault(child, item.start_mark.line + 1)
            _record_lines(item, child, lines, seen, file=file)


def _yaml_error(exc: yaml.MarkedYAMLError, *, file: str) -> InputError:
    mark = exc.problem_mark or exc.context_mark
    line = mark.line + 1 if mark is not None else None
    problem = one_line(exc.problem or "")
    tag = re.search(r"tag '?tag:yaml\.org,2002:([^' ]+)'?", problem)
    if isinstance(exc, yaml.constructor.ConstructorError) and tag:
        return InputError(f"YAML tag '!!{tag[1]}' is not allowed (plain YAML only: "
                          "mappings, lists, strings, numbers)", file=file, line=line)
    if isinstance(exc, yaml.constructor.ConstructorError) and "constructor for the tag" in problem:
        found = re.search(r"tag '([^']+)'", problem)
        shown = found[1] if found else "?"
        return InputError(f"YAML tag '{shown}' is not allowed (plain YAML only)",
                          file=file, line=line)
    context = one_line(exc.context or "")
    detail = f"{problem} ({context})" if context and context not in problem else problem
    return InputError(f"malformed YAML: {detail}", file=file, line=line)


def _kind(value: object) -> str:
    names = {list: "list", str: "string", int: "number", float: "number", bool: "boolean",
             type(None): "null"}
    return names.get(type(value), type(value).__name__)
