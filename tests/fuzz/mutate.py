"""Mutation fuzzer: mutated bundled specs and datasheets through every command, each in a capped child.

    python tests/fuzz/mutate.py --cases 3000 --seed 1
    python tests/fuzz/mutate.py --cases 50 --seed 7 --commands report,check
    python tests/fuzz/mutate.py --seed 1 --start 1234 --cases 1 -v      # replay one case

Each case takes one bundled spec (``specs/*.yaml``) or datasheet (``specs/datasheets/*.yaml``)
and applies one to three mutations drawn from ``random.Random(f"{seed}-{case}")`` (so a case
is reproduced by its seed and number alone): a value replaced by a hostile one (NaN, inf, huge,
negative, many-digit integers, strings with odd units, lists, mappings, null, booleans, long
strings, RTL/zero-width/Cyrillic text, YAML anchors, aliases and tags), a type swapped, a key
deleted, duplicated or renamed, a line of YAML specials injected, a unit changed, a number
scaled by 1e±300, the file truncated or bytes flipped. A few cases instead give a bundled spec
a hostile ``--set FIELD=VALUE``.

The mutant is written to a temporary folder and run through the commands asked for (report
md/html/json/tex, check, compare with a datasheet, simulate with 4 runs at 2 Hz, sweep of 3
points, diff against the original, export kalibr/matlab, schema; a datasheet mutant goes
through compare and ``report --sensors``). Every invocation runs in a child forked from this
process (which has imported and warmed up gyroreq, so a fork is cheap) with an address-space
cap (``RLIMIT_AS``, 1.5 GB) and an alarm (20 s); the child calls ``gyroreq.cli.main(argv)``
with stdout and stderr sent to files and exits with its code.

An invocation passes when: the exit code is 0, 1, 2 or 3; nothing shows a traceback; with
exit 2 or 3 stderr holds one line (besides ``gyroreq: warning:`` lines; ``check`` reports bad
specs in its output and may print none) that starts with ``gyroreq:``, names an input (the
mutant, or ``--set``), echoes no more than 80 characters of an injected value and is not
overlong; with exit 0 or 1 stderr holds warnings only, every requested output exists, a JSON
output has no NaN or Infinity; no file is left in the output folder but the requested output
(none after exit 2 or 3, except ``check``'s report), none in the temporary folder. Anything
else (a signal, the alarm, a hang, a MemoryError other than the one-line "out of memory"
message) is a failure; a run that hits the alarm is run once more (a loaded machine) and fails
only if it hits it again. The summary lists every failure with its argv, the first lines of
stderr and the mutant (kept in a folder it names); the exit code is 1 when any failed.

Importable: :func:`run_cases` returns the failures (and fills a :class:`Stats`).
"""

from __future__ import annotations

import argparse
import contextlib
import difflib
import io
import json
import multiprocessing
import os
import random
import re
import resource
import signal
import stat
import subprocess
import sys
import tempfile
import time
import traceback
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[2]
SPECS = sorted((ROOT / "specs").glob("*.yaml"))
DATASHEETS = sorted((ROOT / "specs" / "datasheets").glob("*.yaml"))
COMPARE_SPEC = ROOT / "specs" / "compare-45N.yaml"
PAIR_ACCEL = ROOT / "specs" / "datasheets" / "honeywell-hg9900.yaml"

ALL_COMMANDS = ("report", "check", "compare", "simulate", "sweep", "diff", "export", "schema")
"""What ``--commands`` may name (the default is all of them)."""

OK_CODES = frozenset({0, 1, 2, 3})
ALARM_S = 20
MEMORY_BYTES = 1536 * 2**20
"""The child's address-space cap; raised above the parent's own size plus 1 GB if that is larger."""
MAX_MESSAGE = 1000
"""The longest error line accepted, not counting the paths it names."""
OUT_OF_MEMORY = "gyroreq: out of memory"
"""The start of main's one line on a MemoryError (under the cap): allowed, and it names no file."""
KALIBR_ARW = "4.33e-4 m/s^3/sqrt(Hz)"
SIM = ["--runs", "4", "--rate", "2", "--workers", "1", "--no-progress"]
SWEEPS = (("site.latitude", "0 deg", "80 deg"), ("alignment.time", "1 min", "20 min"),
          ("alignment.max_tilt", "0 deg", "30 deg"), ("alignment.heading", "0 deg", "180 deg"))


# --------------------------------------------------------------------------- hostile values

class Raw(str):
    """YAML text put into the document as it is (anchors, aliases, tags, odd scalars)."""


SPECIAL_WORDS = ("@null-device@", "@zero-device@", "@fifo@", "@traversal@")
"""Placeholders of :data:`WORDS` for special files. No case names the machine's /dev/null,
/dev/zero or any system path: each case makes its own (:func:`special_files`) in its
temporary folder and the placeholders become their paths."""


@contextlib.contextmanager
def special_files(folder: Path) -> Iterator[dict[str, str]]:
    """Make the special files of one case in ``folder``; yield placeholder → path.

    ``@null-device@``, ``@zero-device@``: character devices like /dev/null (1, 3) and
    /dev/zero (1, 5) made here (without root they cannot be: the path then names nothing).
    ``@fifo@``: a FIFO with a writer (a shell loop, stopped on exit) that opens and closes it
    for every reader, so that a command reading it gets its end of file (an empty input,
    always the same) rather than waiting.
    ``@traversal@``: ``../`` climbed to the root and back down to a file of this folder.
    """
    places: dict[str, str] = {}
    for word, name, minor in (("@null-device@", "null", 3), ("@zero-device@", "zero", 5)):
        node = folder / name
        with contextlib.suppress(OSError):
            os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, minor))
        places[word] = str(node)
    fifo = folder / "fifo"
    os.mkfifo(fifo)
    places["@fifo@"] = str(fifo)
    outside = folder / "outside.yaml"
    outside.write_text("name: outside\n", encoding="utf-8")
    places["@traversal@"] = "../" * 12 + str(outside.resolve()).lstrip("/")
    writer = subprocess.Popen(["sh", "-c", 'while :; do : > "$0"; done', str(fifo)])
    try:
        yield places
    finally:
        writer.kill()
        writer.wait()


def put_special_files(text: str, places: dict[str, str]) -> str:
    """``text`` with every placeholder of :data:`SPECIAL_WORDS` replaced by its path."""
    for word, path in places.items():
        text = text.replace(word, path)
    return text


NUMBERS: tuple[object, ...] = (
    0, -0.0, -1, 1, 0.5, 1e-3, 7, 100, 1e308, -1e308, 5e-324, 1.7976931348623157e308, 10**29,
    -(10**29), 2**63, 2**64 + 1, 1e30, 1e-30, 3.0e-31, float("nan"), float("inf"), float("-inf"),
)
NUMBER_TEXTS = ("0", "-0", "1", "-1", "0.01", ".5", "5.", "+12", "1e-3", "1E5", "1e300", "1e-300",
                "1e308", "1e309", "1e-400", "1e400", "nan", "NaN", "inf", "-inf", "+Infinity",
                "0x1F", "1_000", "١٢", "１", "9" * 400 + ".5", "0." + "0" * 500 + "1", "1" + "0" * 40,
                "1e+", "--1", "1.2.3", "1e1e1", "12:30")
UNITS = (
    "deg/h", "deg/hr", "°/h", "°/hr", "rad/s", "deg/s", "mrad", "urad", "deg/sqrt(h)", "deg/√h",
    "deg/rt-hr", "deg/h/sqrt(Hz)", "deg/h/√Hz", "deg/h/sqrt(h)", "m/s^2", "m/s**2", "g", "mg", "ug",
    "micro-g", "mG", "ug/sqrt(Hz)", "m/s/sqrt(h)", "m/s", "m", "km", "ppm", "ppb", "%", "percent",
    "permille", "‰", "arcsec", "arcmin", "deg", "°", "′", "″", "rad", "s", "min", "h", "hr", "day",
    "Hz", "kHz", "1/s", "deg/h/g", "", " ", "1", "furlong/fortnight", "K", "degC", "kg", "dB",
    "rad**9", "rad**10", "s**-2", "s^-0.5", "h^(1/2)", "h^(1/0)", "h^(0/0)", "1/0", "deg/(h*0)",
    "0*deg", "deg*0", "deg**0", "sqrt(-1)", "sqrt(", "sqrt())", "√", "(((", ")))", "deg/h + 1",
    "deg h", "deg deg", "deg/h 3", "e", "E", "inf", "nan", "deg**(9**9)", "deg**9.9e9", "h**9e9",
    "deg**(9**9**9)", "(((h**9)**9)**9)**9", "deg^9^9^9", "deg" * 21, "x" * 61, "дeg/h",
    "deg/h\u200b", "deg\u202e/h", "°C", "ℎ", "µg", "μg", "Å", "_", "deg__h", "deg.h", "deg,h",
    "deg;h", "deg'", 'deg"', "%/h", "ppm/K", "deg/h/K", "deg/(h", "sqrt(sqrt(sqrt(h)))",
    "rt(rt(Hz))", "√√√h", "deg/h/h/h/h/h/h/h/h/h/h", "(deg/h)**-9", "1/(s**0.5)",
)
WORDS = ("", " ", "\t", "worst", "paper", "strict", "rss", "sum", "bound", "typ", "max",
         "unstated", "sigma", "allan_minimum", "density_one_sided", "average_std", "fitted",
         "limit", "single-axis", "three-axis", "atan2", "arcsin-arccos", "ramp", "step", "imu",
         "gyro", "accelerometer", "MEMS", "catalogue:honeywell-hg9900", "catalogue:nope",
         "@traversal@", "@null-device@", "@zero-device@", "@fifo@", "-", "*", "**", "datasheets/*.yaml",
         "datasheets/**/*.yaml", "[", "{", "%", "\\", "\x7f", "{{ 7*7 }}", "{% raw %}",
         "<script>alert(1)</script>", "\\input{@traversal@}", "$(id)", "' OR 1=1 --",
         "3 arcmin * sec(latitude)", "0.75 deg * sec(latitude) * sec(latitude)",
         "1 deg*sec(latitude)", "cos(latitude)", "10**10**10 deg", "1 deg**(9**9**9)",
         "9**9**9 deg", "1e400 deg/h", "nan deg/h", "inf arcmin", "-inf s", "(" * 100,
         "sqrt(" * 30 + "h", "√" * 50, "°" * 100, "deg/" * 30, "1/0", "0 deg/h", "-0.01 deg/h",
         "1 2 3 deg", "0,01 deg/h", "12 345 ppm", "0.5 arcsec 3", "\u202e0.01 deg/h",
         "0.01\u200b deg/h", "0.01 дeg/h", "٠٫٠١ deg/h", "0.01 °/h", "0.01 ° / √h", "😀",
         "\ufeff", "\u2028", "\u0085", "Ⅻ deg", "1\u00a0deg", "１ deg", "e\u0301", "ﬁ",
         "A" + "\u0300" * 100, "Гироскоп", "مرحبا", "שלום\u200f", "\u200d\u200c")
LONG_SIZES = (81, 300, 5000, 100_000)
RAW_SNIPPETS = (
    "&a 1", "*a", "*undefined", "&x [*x]", "&y {k: *y}", "!!python/object:os.system x",
    "!!python/name:os.system", "!!python/object/apply:os.system [echo]", "!!binary aGVsbG8=",
    "!!set {a, b}", "!!timestamp 2001-12-14", "2001-12-14", "2001-12-14T21:59:43.10-05:00",
    "!!float nan", "!!float 1e999", "!!int 1e3", "!!str 1", "!!omap [a: 1]", "!!pairs [a: 1]",
    "!!bool maybe", "!mytag x", "!<tag:example.com,2000:x> y", "{a: 1, a: 2}", "[" * 200 + "]" * 200,
    "[" * 3000 + "]" * 3000, "{a: " * 300 + "1" + "}" * 300, "~", "null", "yes", "no", "on", "off",
    "Y", "NO", "'unterminated", '"unterminated', "a: b: c", "- item", "...", "@reserved",
    "`backtick", '"\\ud800"', '"x\\udfff"', '"\\x00"', '"\\e\\a\\b"', '"\\U0001F600"',
    "? [a, b]", "{[a, b]: c}", "{? {a: 1}: 2}", "[a, b]: c", "!!null ''", ".NaN", "-.Inf", ".inf",
    "1e999", "-1e999", "!!bool maybe", "!!int", "!!float x", "!!timestamp x", "2001-13-45",
    "2001-02-30", "!!timestamp 2001-12-14t21:59:43.10+99:99", "0o777", "0b1010", "0x" + "f" * 40,
    "1" + "0" * 31, "1" + "0" * 5000,
    "-" + "9" * 31, "12:30:45", "190:20:30.15", "=", "<<: *a", "'''", "\\N",
)
SPECIAL_LINES = (
    "---", "--- !!map", "...", "%YAML 1.1", "%YAML 2.0", "%TAG ! tag:example.com,2000:", "\t", "\tx: 1",
    "&a", "*a", "? complex", ": value", "- dangling", "x-ext: &big [" + ", ".join(["a"] * 50) + "]",
    "<<: {gyroreq: 2}", "<<: [*a]", "gyroreq: 1", "gyroreq_datasheet: 1", "name: ~", "sensors: ~",
    "site: !!str x", "\ufeffname: bom", "\u2028", "\u0085", "#" + "x" * 10_000, "x" * 10_000 + ": 1",
    "key with spaces: 1", "'quoted key': 1", "1: numeric key", "~: null key", "? [a]\n: list key",
    "lol: &l1 [x, x, x, x, x, x, x, x, x, x]\nlol2: &l2 [*l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1, *l1]"
    "\nlol3: &l3 [*l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2, *l2]\nlol4: [*l3, *l3, *l3, *l3, *l3, *l3, "
    "*l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3, *l3]",
)


def hostile(rng: random.Random, long_values: list[str]) -> object:
    """A value to put into a document: a Python object (dumped as YAML) or :class:`Raw` text."""
    kind = rng.choice(("number", "number_text", "quantity", "quantity", "word", "long", "unicode",
                       "list", "mapping", "mapping", "const", "raw", "raw", "deep"))
    if kind == "number":
        return rng.choice(NUMBERS)
    if kind == "number_text":
        return Raw(rng.choice(NUMBER_TEXTS))
    if kind == "quantity":
        return f"{rng.choice(NUMBER_TEXTS)} {rng.choice(UNITS)}".strip()
    if kind == "word":
        return rng.choice(WORDS)
    if kind == "long":
        text = rng.choice(("x", "deg/", "1", "é", "\u200b", "0.01 deg/h ")) * rng.choice(LONG_SIZES)
        long_values.append(text)
        return text
    if kind == "unicode":
        base = rng.choice(("0.01 deg/h", "57 deg", "6 min", "3 arcmin", "10 ppm", "name"))
        pos = rng.randrange(len(base) + 1)
        return base[:pos] + rng.choice(("\u202e", "\u200b", "\u200f", "\ufeff", "е", "о", "\u0301",
                                        "\u00a0", "\u3000", "\u2028", "😀", "\U000e0001")) + base[pos:]
    if kind == "list":
        return rng.choice(([], [None], [1, 2, 3], ["57 deg", "60 deg"], ["60 deg", "57 deg"],
                           ["-90 deg", "90 deg"], [[[]]], ["1 deg"] * 1000, [{"a": 1}], ["x"] * 5,
                           [float("nan")], ["0.01 deg/h", {"value": 1}]))
    if kind == "mapping":
        number = rng.choice((*NUMBERS, "0.01", "x", None, True, [1], {"x": 0.1, "y": 0.2},
                             {"x": 0.1, "y": "a"}, {}))
        mapping: dict[object, object] = {"value": number, "unit": rng.choice(UNITS)}
        if rng.random() < 0.4:
            mapping["sigma"] = rng.choice((0, -1, 1, 2, 3, 4, 1.5, "bound", "typ", "max", None, "x"))
        if rng.random() < 0.3:
            mapping["as_published"] = rng.choice(("x", "", None, 5))
        if rng.random() < 0.2:
            del mapping[rng.choice(("value", "unit"))]
        return rng.choice((mapping, mapping, {}, {"a": {"b": {"c": None}}}, {1: 2}, {None: 1},
                           {True: "x"}, {"value": True, "unit": "deg"}))
    if kind == "const":
        return rng.choice((None, True, False))
    if kind == "deep":  # nested lists and mappings, as flow text (PyYAML cannot dump them this deep)
        depth = rng.choice((50, 500, 2000, 20_000))
        opens = [rng.choice(("[", "{value: ", "{a: [")) for _ in range(depth)]
        closes = {"[": "]", "{value: ": "}", "{a: [": "]}"}
        return Raw("".join(opens) + "1 deg" + "".join(closes[o] for o in reversed(opens)))
    return Raw(rng.choice(RAW_SNIPPETS))


def render(value: object, indent: str = "") -> str:
    """``value`` as YAML text for a ``key: `` position (flow style, one line where possible)."""
    if isinstance(value, Raw):
        return str(value)
    text = yaml.safe_dump(value, default_flow_style=True, allow_unicode=True, width=10**9)
    text = text.removesuffix("\n").removesuffix("\n...").removesuffix("...")
    return text.replace("\n", "\n" + indent + "  ")


# --------------------------------------------------------------------------- mutations

KEY_LINE = re.compile(r"^(?P<indent>[ ]*)(?P<dash>-[ ]+)?(?P<key>[^\s#:'\"\-][^:#]*?|'[^']*'|\"[^\"]*\"):"
                      r"(?P<sep>[ ]+|$)(?P<value>.*)$")
NUMBER_TOKEN = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")


@dataclass
class Mutant:
    """A mutated document: its bytes and what was done to it."""

    data: bytes
    steps: list[str]
    long_values: list[str] = field(default_factory=list)


def _key_lines(lines: list[str]) -> list[tuple[int, re.Match[str]]]:
    out = []
    for i, line in enumerate(lines):
        if line.lstrip().startswith("#"):
            continue
        match = KEY_LINE.match(line)
        if match:
            out.append((i, match))
    return out


def _block_end(lines: list[str], start: int) -> int:
    """The index after the key line ``start`` and the lines indented below it."""
    indent = len(lines[start]) - len(lines[start].lstrip(" "))
    match = KEY_LINE.match(lines[start])
    if match and match["dash"]:
        indent += len(match["dash"])
    end = start + 1
    while end < len(lines):
        line = lines[end]
        if line.strip() and len(line) - len(line.lstrip(" ")) <= indent:
            break
        end += 1
    return end


def _value_of(match: re.Match[str]) -> str:
    value = match["value"]
    comment = re.search(r"\s#", value)
    return value[:comment.start()] if comment else value


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _pick_key(rng: random.Random, text: str) -> tuple[list[str], int, re.Match[str]] | None:
    """The text's lines, and one mapping key's line and match, drawn at random (None: no key)."""
    lines = text.split("\n")
    keys = _key_lines(lines)
    if not keys:
        return None
    i, match = rng.choice(keys)
    return lines, i, match


def op_replace_value(rng: random.Random, text: str, m: Mutant) -> str | None:
    picked = _pick_key(rng, text)
    if picked is None:
        return None
    lines, i, match = picked
    value = hostile(rng, m.long_values)
    end = _block_end(lines, i)
    prefix = match["indent"] + (match["dash"] or "") + match["key"] + ": "
    lines[i:end] = [prefix + render(value, match["indent"])]
    m.steps.append(f"replace value of line {i + 1} key {match['key']!r} with {_short(value)}")
    return "\n".join(lines)


def field_paths(data: object, path: tuple[object, ...] = ()) -> list[tuple[object, ...]]:
    """Every path (keys and list indexes) into a parsed YAML document, parents first."""
    out = [path] if path else []
    if isinstance(data, dict):
        for key, value in data.items():
            out += field_paths(value, (*path, key))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            out += field_paths(value, (*path, index))
    return out


def value_at(data: Any, path: tuple[object, ...]) -> Any:
    """The value at ``path`` in a parsed document."""
    for part in path:
        data = data[part]
    return data


def _parse(text: str) -> object:
    from gyroreq.errors import InputError
    from gyroreq.inputs.yamlio import load_yaml

    try:
        return load_yaml(text)[0]
    except InputError:
        return None


def _dump(rng: random.Random, data: object) -> str:
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=rng.random() < 0.7,
                          default_flow_style=rng.random() < 0.1, width=rng.choice((80, 10**9)))


def op_replace_data(rng: random.Random, text: str, m: Mutant) -> str | None:
    data = _parse(text)
    paths = field_paths(data)
    if not paths:
        return None
    path = rng.choice(paths)
    value = hostile(rng, m.long_values)
    if isinstance(value, Raw):
        value = str(value)  # a string here: the raw forms go in by the text operators
    value_at(data, path[:-1])[path[-1]] = value
    m.steps.append(f"set {'.'.join(map(str, path))} to {_short(value)}")
    return _dump(rng, data)


def op_swap_type(rng: random.Random, text: str, m: Mutant) -> str | None:
    data = _parse(text)
    paths = field_paths(data)
    if not paths:
        return None
    path = rng.choice(paths)
    old = value_at(data, path)
    choices: list[tuple[str, object]] = [("a list of it", [old]), ("{value: it}", {"value": old}),
                                         ("its string", str(old)), ("null", None)]
    if isinstance(old, str):
        number = NUMBER_TOKEN.search(old)
        if number:
            choices.append(("its number", float(number.group(0))))
            choices.append(("{value, unit}", {"value": float(number.group(0)),
                                              "unit": old[number.end():].strip()}))
    if isinstance(old, (int, float)) and not isinstance(old, bool):
        choices.append(("its string with a unit", f"{old} {rng.choice(UNITS)}"))
        choices.append(("true", True))
    if isinstance(old, list) and old:
        choices.append(("its first item", old[0]))
    if isinstance(old, dict) and old:
        choices.append(("its first value", next(iter(old.values()))))
        choices.append(("its keys", list(old)))
    what, new = rng.choice(choices)
    value_at(data, path[:-1])[path[-1]] = new
    m.steps.append(f"swap {'.'.join(map(str, path))} for {what}")
    return _dump(rng, data)


def op_delete_key(rng: random.Random, text: str, m: Mutant) -> str | None:
    picked = _pick_key(rng, text)
    if picked is None:
        return None
    lines, i, match = picked
    end = _block_end(lines, i)
    if match["dash"]:  # keep the list item: drop only this key's block
        lines[i:end] = [match["indent"] + match["dash"] + "x-deleted: 1"] if rng.random() < 0.3 else []
    else:
        del lines[i:end]
    m.steps.append(f"delete key {match['key']!r} (line {i + 1})")
    return "\n".join(lines)


def op_duplicate_key(rng: random.Random, text: str, m: Mutant) -> str | None:
    picked = _pick_key(rng, text)
    if picked is None:
        return None
    lines, i, match = picked
    end = _block_end(lines, i)
    block = lines[i:end]
    if match["dash"]:
        block = [block[0].replace(match["dash"], " " * len(match["dash"]), 1), *block[1:]]
    if rng.random() < 0.5:
        copy = [match["indent"] + " " * len(match["dash"] or "") + match["key"] + ": "
                + render(hostile(rng, m.long_values), match["indent"])]
    else:
        copy = block
    lines[end:end] = copy
    m.steps.append(f"duplicate key {match['key']!r} (line {i + 1})")
    return "\n".join(lines)


def op_rename_key(rng: random.Random, text: str, m: Mutant) -> str | None:
    picked = _pick_key(rng, text)
    if picked is None:
        return None
    lines, i, match = picked
    key = match["key"]
    new = rng.choice((key + "x", key.upper(), key[:-1], key.replace("e", "е", 1),
                      key.replace("a", "а", 1), key + " ", "\u200b" + key, key + "\u200b",
                      "'" + key + " '", '""', key * 3, "x" * 200, "sigma", "value", "unit", "gyroreq",
                      "sensors", "<<", "? " + key, key.replace("_", "-"), key.title(), "1", "~",
                      "true", "[a]", "{a: 1}", '"' + key + '\\n"', '"a\\nb"', '"\\e[31m' + key + '"',
                      '"' + key + '\\u202e"', '"\\r' + key + '"', "x-" + "y" * 300))
    if len(new) > 80:
        m.long_values.append(new.strip("'\""))
    start = match.start("key")
    lines[i] = lines[i][:start] + new + lines[i][match.end("key"):]
    m.steps.append(f"rename key {key!r} to {new!r} (line {i + 1})")
    return "\n".join(lines)


def op_inject(rng: random.Random, text: str, m: Mutant) -> str | None:
    lines = text.split("\n")
    pos = rng.randrange(len(lines) + 1)
    special = rng.choice(SPECIAL_LINES)
    if rng.random() < 0.5 and pos < len(lines):  # at that line's indentation
        indent = lines[pos][: len(lines[pos]) - len(lines[pos].lstrip(" "))]
        special = indent + special.replace("\n", "\n" + indent)
    lines.insert(pos, special)
    m.steps.append(f"insert {_short(special)} before line {pos + 1}")
    return "\n".join(lines)


def op_change_unit(rng: random.Random, text: str, m: Mutant) -> str | None:
    lines = text.split("\n")
    spots = []
    for i, match in _key_lines(lines):
        value = _value_of(match).strip()
        if match["key"] == "unit" and value:
            spots.append((i, match, None))
        elif NUMBER_TOKEN.match(value.strip("'\"")) and re.search(r"[A-Za-z%°′″√µμ‰]", value):
            spots.append((i, match, NUMBER_TOKEN.match(value.strip("'\""))))
    if not spots:
        return None
    i, match, number = rng.choice(spots)
    unit = rng.choice(UNITS)
    head = match["indent"] + (match["dash"] or "") + match["key"] + ": "
    new_value = unit if number is None else f"{number.group(0)} {unit}"
    lines[i] = head + render(new_value)
    m.steps.append(f"unit of {match['key']!r} (line {i + 1}) to {unit!r}")
    return "\n".join(lines)


def op_scale_number(rng: random.Random, text: str, m: Mutant) -> str | None:
    lines = text.split("\n")
    spots = [(i, match, token) for i, match in _key_lines(lines)
             for token in NUMBER_TOKEN.finditer(_value_of(match))]
    if not spots:
        return None
    i, match, token = rng.choice(spots)
    power = rng.choice((300, -300, 308, -308, 309, -330, 30, -30, 31, -31, 400, -400, 15, -15))
    old = token.group(0)
    base, _, exp = old.lower().partition("e")
    new = f"{base}e{int(exp or 0) + power}"
    start = match.start("value") + token.start()
    lines[i] = lines[i][:start] + new + lines[i][match.start("value") + token.end():]
    m.steps.append(f"scale {old} by 1e{power} in {match['key']!r} (line {i + 1})")
    return "\n".join(lines)


def op_unicode(rng: random.Random, text: str, m: Mutant) -> str | None:
    picked = _pick_key(rng, text)
    if picked is None:
        return None
    lines, i, match = picked
    line = lines[i]
    pos = rng.randrange(match.start("key"), len(line) + 1)
    char = rng.choice(("\u202e", "\u200b", "\u200f", "\ufeff", "\u00a0", "\u3000", "\u0301", "е", "а",
                       "😀", "\x85", "\u2028", "\t", "\x00", "\x1b", "\r", "\udcff"))
    lines[i] = line[:pos] + char + line[pos:]
    m.steps.append(f"insert {char!r} into line {i + 1} at column {pos + 1}")
    return "\n".join(lines)


def op_anchor(rng: random.Random, text: str, m: Mutant) -> str | None:
    lines = text.split("\n")
    keys = [(i, match) for i, match in _key_lines(lines) if _value_of(match).strip()]
    if len(keys) < 2:
        return None
    (i, first), (j, second) = sorted(rng.sample(keys, 2), key=lambda k: k[0])
    if rng.random() < 0.5:  # alias a later value to an earlier one
        lines[i] = lines[i][:first.start("value")] + "&v " + lines[i][first.start("value"):]
        lines[j] = lines[j][:second.start("value")] + "*v"
        m.steps.append(f"alias line {j + 1} to the anchor on line {i + 1}")
    else:  # an alias before its anchor, or one to nothing
        lines[i] = lines[i][:first.start("value")] + "*v"
        m.steps.append(f"alias line {i + 1} to an undefined anchor")
    return "\n".join(lines)


def op_long_string(rng: random.Random, text: str, m: Mutant) -> str | None:
    lines = text.split("\n")
    keys = [(i, match) for i, match in _key_lines(lines) if _value_of(match).strip()]
    if not keys:
        return None
    i, match = rng.choice(keys)
    value = _value_of(match).strip().strip("'\"")
    long = (value + " ") * rng.choice((20, 200, 5000)) if rng.random() < 0.5 else \
        value + rng.choice(("x", " ", "0", "/h")) * rng.choice(LONG_SIZES)
    m.long_values.append(long)
    lines[i] = match["indent"] + (match["dash"] or "") + match["key"] + ": " + render(long)
    m.steps.append(f"lengthen {match['key']!r} (line {i + 1}) to {len(long)} characters")
    return "\n".join(lines)


TEXT_OPS: tuple[tuple[Callable[[random.Random, str, Mutant], str | None], int], ...] = (
    (op_replace_value, 6), (op_replace_data, 5), (op_swap_type, 3), (op_delete_key, 3),
    (op_duplicate_key, 2), (op_rename_key, 2), (op_inject, 2), (op_change_unit, 4),
    (op_scale_number, 3), (op_unicode, 2), (op_anchor, 1), (op_long_string, 1),
)


def mutate(rng: random.Random, original: str) -> Mutant:
    """One to three mutations of ``original`` (the last may truncate or flip bytes)."""
    m = Mutant(b"", [])
    text = original
    for _ in range(rng.choice((1, 1, 1, 2, 2, 3))):
        for _attempt in range(5):
            op = rng.choices([o for o, _ in TEXT_OPS], weights=[w for _, w in TEXT_OPS])[0]
            new = op(rng, text, m)
            if new is not None:
                text = new
                break
    data = text.encode("utf-8", errors="surrogatepass")
    roll = rng.random()
    if roll < 0.06:
        cut = rng.randrange(len(data) + 1)
        data = data[:cut]
        m.steps.append(f"truncate to {cut} bytes")
    elif roll < 0.12 and data:
        flips = [rng.randrange(len(data)) for _ in range(rng.choice((1, 1, 2, 5)))]
        array = bytearray(data)
        for pos in flips:
            array[pos] ^= 1 << rng.randrange(8)
        data = bytes(array)
        m.steps.append(f"flip a bit of bytes {sorted(flips)}")
    m.data = data
    return m


# --------------------------------------------------------------------------- invocations

@dataclass
class Invocation:
    """One command run on a case: ``argv`` for ``main``, the output files it may leave in its
    folder, and the texts that may name the input in an error line."""

    command: str
    argv: list[str]
    outputs: tuple[str, ...]
    names: tuple[str, ...]
    out_dir: Path


@dataclass
class Failure:
    """One invocation that broke the contract."""

    case: int
    source: str
    steps: list[str]
    argv: list[str]
    exit_code: int | None
    reason: str
    stderr: str
    stdout: str
    mutant: str | None
    diff: str

    def describe(self) -> str:
        err = "\n".join("      " + line for line in self.stderr.strip().splitlines()[:6])
        diff = "\n".join("      " + line[:200] for line in self.diff.splitlines()[:14])
        return (f"FAIL case {self.case} ({self.source}: {'; '.join(self.steps) or 'no mutation'})\n"
                f"    {self.reason} (exit {self.exit_code})\n"
                f"    argv: {' '.join(_quote(a) for a in self.argv)}\n"
                f"    mutant: {self.mutant}\n"
                f"    stderr:\n{err or '      (empty)'}\n"
                f"    diff:\n{diff or '      (none)'}")


@dataclass
class Stats:
    """What a run did: cases by kind, invocations by command, exit codes, seconds."""

    cases: Counter[str] = field(default_factory=Counter)
    commands: Counter[str] = field(default_factory=Counter)
    exit_codes: Counter[int | None] = field(default_factory=Counter)
    retried: int = 0
    """Runs that hit the alarm once and were run again (a failure only if they hit it again)."""
    seconds: float = 0.0

    @property
    def invocations(self) -> int:
        return sum(self.commands.values())


def _quote(arg: str) -> str:
    return arg if re.fullmatch(r"[\w./:=,+-]+", arg) else repr(arg)


def spec_invocations(rng: random.Random, mutant: Path, original: Path, out: Path,
                     commands: Sequence[str]) -> list[Invocation]:
    m = str(mutant)
    names = (m,)
    plan: list[tuple[str, list[str], str]] = []
    if "report" in commands:
        for fmt in ("md", "html", "json", "tex"):
            plan.append(("report", ["report", m], f"report.{fmt}"))
        if rng.random() < 0.15:
            plan.append(("report", ["report", m, "--solve-for",
                                    rng.choice(("alignment.time", "alignment.positions")),
                                    "--format", "json"], "solve.json"))
    if "check" in commands:
        plan.append(("check", ["check", m, "--format", "json"], "check.json"))
    if "compare" in commands:
        sheets = [str(rng.choice(DATASHEETS))] if rng.random() < 0.7 else []  # else the candidates
        plan.append(("compare", ["compare", m, *sheets, "--format", "json"], "compare.json"))
    if "simulate" in commands:
        plan.append(("simulate", ["simulate", m, *SIM, "--seed", str(rng.randrange(100))], "simulate.json"))
    if "sweep" in commands:
        over, low, high = rng.choice(SWEEPS)
        plan.append(("sweep", ["sweep", m, "--over", over, "--from", low, "--to", high, "--steps", "3"],
                     "sweep.json"))
    if "diff" in commands:
        plan.append(("diff", ["diff", str(original), m], "diff.md"))
    if "export" in commands:
        tolerances = ["--tolerances"] if rng.random() < 0.3 else []
        plan.append(("export", ["export", "kalibr", m, *tolerances, "--rate", "200",
                                "--accel-random-walk", KALIBR_ARW], "imu.yaml"))
        plan.append(("export", ["export", "matlab", m, *tolerances, "--rate", "200"], "imu.m"))
    if "schema" in commands and rng.random() < 0.1:
        plan.append(("schema", ["schema", rng.choice(("spec", "datasheet", "report"))], "schema.json"))
    return _invocations(plan, out, names)


def datasheet_invocations(rng: random.Random, mutant: Path, out: Path,
                          commands: Sequence[str]) -> list[Invocation]:
    m = str(mutant)
    plan: list[tuple[str, list[str], str]] = []
    if "compare" in commands:
        if rng.random() < 0.7:
            plan.append(("compare", ["compare", str(COMPARE_SPEC), m, "--format", "json"], "compare.json"))
        else:
            plan.append(("compare", ["compare", str(COMPARE_SPEC), "--gyro", m, "--accel", str(PAIR_ACCEL)],
                         "compare.md"))
    if "report" in commands:
        fmt = rng.choice(("md", "html", "json", "tex"))
        plan.append(("report", ["report", str(COMPARE_SPEC), "--sensors", m], f"report.{fmt}"))
    return _invocations(plan, out, (m,))


def set_invocations(rng: random.Random, original: Path, out: Path, commands: Sequence[str],
                    long_values: list[str]) -> tuple[list[Invocation], str]:
    data = _parse(original.read_text(encoding="utf-8"))
    fields = [".".join(map(str, p)) for p in field_paths(data) if not any(isinstance(x, int) for x in p)]
    fields += ["gyro.bias_repeatability", "accel.scale_factor", "site.gravity", "nope.nope", "a..b",
               "", "sensors", "sensors.gyro", "candidates", "x" * 200, "site.latitude.x"]
    name = rng.choice(fields)
    value = hostile(rng, long_values)
    text = render(value).replace("\n", " ") if rng.random() < 0.9 else render(value) + "\nx\r\x1b[2J"
    option = f"{name}={text}" if rng.random() < 0.95 else name
    plan: list[tuple[str, list[str], str]] = []
    for command in ("report", "check", "sweep", "simulate"):
        if command not in commands:
            continue
        extra = {"report": ["--format", "json"], "check": ["--format", "json"],
                 "sweep": ["--over", "alignment.time", "--from", "1 min", "--to", "9 min", "--steps", "3"],
                 "simulate": SIM}[command]
        suffix = "json"
        plan.append((command, [command, str(original), *extra, "--set", option], f"{command}.{suffix}"))
    return _invocations(plan, out, (str(original), "--set")), f"--set {_short(option)}"


def _invocations(plan: list[tuple[str, list[str], str]], out: Path,
                 names: tuple[str, ...]) -> list[Invocation]:
    result = []
    for k, (command, argv, output) in enumerate(plan):
        folder = out / f"{k:02d}-{command}"
        result.append(Invocation(command, [*argv, "-o", str(folder / output)], (output,), names, folder))
    return result


# --------------------------------------------------------------------------- the child

def _address_space_cap() -> int:
    try:
        status = Path("/proc/self/status").read_text()
        size = int(re.search(r"VmSize:\s+(\d+) kB", status)[1]) * 1024  # type: ignore[index]
    except (OSError, TypeError):
        return MEMORY_BYTES
    return max(MEMORY_BYTES, size + 2**30)


def _child(argv: list[str], out_path: str, err_path: str, tmp: str, alarm: int, memory: int) -> None:
    """Runs in the forked child: caps, redirections, ``main(argv)``, exit with its code."""
    import warnings

    code = 1
    try:
        signal.signal(signal.SIGALRM, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        empty, unused = os.pipe()  # stdin at its end of file (not the machine's /dev/null)
        os.close(unused)
        os.dup2(empty, 0)
        os.close(empty)
        for fd, path in ((1, out_path), (2, err_path)):
            target = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(target, fd)
            os.close(target)
        sys.stdin = open(0, encoding="utf-8", closefd=False)  # noqa: SIM115
        sys.stdout = io.TextIOWrapper(io.FileIO(1, "w", closefd=False), encoding="utf-8")
        sys.stderr = io.TextIOWrapper(io.FileIO(2, "w", closefd=False), encoding="utf-8",
                                      errors="backslashreplace", line_buffering=True)
        os.environ["TMPDIR"] = tmp
        tempfile.tempdir = tmp
        warnings.resetwarnings()  # as a fresh interpreter shows them (pytest's capture is gone)
        warnings.simplefilter("default")
        warnings.showwarning = _show_warning
        signal.alarm(alarm)
    except BaseException:
        os._exit(99)
    try:
        from gyroreq.cli import main

        code = main(argv)
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        if isinstance(exc.code, str):
            print(exc.code, file=sys.stderr)
    except BaseException:
        traceback.print_exc()
        code = 1
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except BaseException:
        with contextlib.suppress(BaseException):
            os.write(2, ("Exception ignored on flushing stdout: Traceback\n"
                         + traceback.format_exc()).encode("utf-8", "backslashreplace"))
        os._exit(120)
    os._exit(code if isinstance(code, int) and 0 <= code < 256 else 98)


def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: Any = None, line: str | None = None) -> None:
    import warnings

    sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8", errors="backslashreplace") if path.exists() else ""


def run_child(argv: list[str], folder: Path, alarm: int = ALARM_S,
              memory: int | None = None) -> tuple[int | None, str, str]:
    """``main(argv)`` in a forked child with caps: (exit code or -signal, None if hung; stdout; stderr)."""
    folder.mkdir(parents=True, exist_ok=True)
    logs = folder.parent / f".{folder.name}.logs"
    logs.mkdir(exist_ok=True)
    tmp = logs / "tmp"
    tmp.mkdir(exist_ok=True)
    out_path, err_path = logs / "stdout", logs / "stderr"
    context = multiprocessing.get_context("fork")
    process = context.Process(target=_child, args=(argv, str(out_path), str(err_path), str(tmp), alarm,
                                                   memory or _address_space_cap()))
    process.start()
    process.join(alarm + 15)
    code: int | None = process.exitcode
    if process.is_alive():
        process.kill()
        process.join()
        code = None
    stray = sorted(p.name for p in tmp.iterdir())
    stdout, stderr = _read(out_path), _read(err_path)
    if stray:
        stderr += f"\n[fuzzer] left in the temporary folder: {stray}"
    return code, stdout, stderr


# --------------------------------------------------------------------------- classification

def _no_constants(text: str) -> None:
    def reject(name: str) -> None:
        raise ValueError(f"{name} in the JSON output")
    json.loads(text, parse_constant=reject)


def classify(inv: Invocation, code: int | None, stdout: str, stderr: str,
             long_values: Sequence[str] = ()) -> str | None:
    """Why this invocation broke the contract, or None when it kept it."""
    if code is None:
        return "hung: still running after the alarm (killed)"
    if code < 0:
        name = signal.Signals(-code).name if -code in signal.Signals._value2member_map_ else str(-code)
        if -code == signal.SIGALRM:
            return f"alarm: still running after {ALARM_S} s"
        return f"killed by {name}"
    if code == 99:
        return "the fuzzer's child could not set up"
    if "Traceback" in stderr or "Traceback" in stdout:
        last = [line for line in stderr.splitlines() if line.strip()][-1:] or ["?"]
        return f"traceback ({last[0].strip()[:160]})"
    if "[fuzzer] left in the temporary folder" in stderr:
        return "a file left in the temporary folder"
    if code not in OK_CODES:
        return f"exit code {code}"
    lines = [line for line in stderr.splitlines() if line.strip()]
    others = [line for line in lines if not line.startswith("gyroreq: warning:")]
    present = sorted(p.name for p in inv.out_dir.iterdir()) if inv.out_dir.exists() else []
    if code in (2, 3):
        if len(others) > 1 or (not others and inv.command != "check"):
            return f"{len(others)} lines on stderr with exit {code}"
        if others:
            line = others[0]
            if not line.startswith("gyroreq"):
                return "the error line does not start with 'gyroreq'"
            if not any(name in line for name in inv.names) and not line.startswith(OUT_OF_MEMORY):
                return "the error line names no input (file or option)"
            bare = line
            for name in inv.names:
                bare = bare.replace(name, "")
            if len(bare) > MAX_MESSAGE:
                return f"an error line of {len(bare)} characters (beyond the paths)"
            for value in long_values:
                if len(value) > 80 and value[:81] in line:
                    return "the error line echoes more than 80 characters of a value"
        allowed = set(inv.outputs) if inv.command == "check" else set()
        extra = [p for p in present if p not in allowed]
        if extra:
            return f"exit {code} left {extra} in the output folder"
        return None
    if others:
        return f"stray stderr with exit {code}: {others[0][:160]}"
    extra = [p for p in present if p not in inv.outputs]
    if extra:
        return f"left {extra} in the output folder"
    missing = [p for p in inv.outputs if p not in present]
    if missing:
        return f"exit {code} without the requested output {missing}"
    for name in inv.outputs:
        if name.endswith(".json"):
            try:
                _no_constants((inv.out_dir / name).read_text(encoding="utf-8"))
            except (ValueError, UnicodeDecodeError) as exc:
                return f"bad JSON output: {str(exc)[:160]}"
    return None


# --------------------------------------------------------------------------- running

_warmed: set[str] = set()


def warm_up(commands: Sequence[str]) -> None:
    """Run each command once here on a bundled file, so that every child inherits the imports."""
    todo = [c for c in commands if c not in _warmed]
    if not todo:
        return
    from gyroreq.cli import main

    spec, sheet = str(ROOT / "specs" / "balanced.yaml"), str(DATASHEETS[0])
    with tempfile.TemporaryDirectory() as tmp:
        runs = {
            "report": [["report", spec, "-o", f"{tmp}/r.{f}"] for f in ("md", "html", "json", "tex")]
            + [["report", str(COMPARE_SPEC), "--sensors", sheet, "-o", f"{tmp}/s.md"]],
            "check": [["check", spec, "--format", "json", "-o", f"{tmp}/c.json"]],
            "compare": [["compare", str(COMPARE_SPEC), sheet, "--format", "json", "-o", f"{tmp}/k.json"]],
            "simulate": [["simulate", spec, *SIM, "-o", f"{tmp}/s.json"]],
            "sweep": [["sweep", spec, "--over", "alignment.time", "--from", "1 min", "--to", "2 min",
                       "--steps", "2", "-o", f"{tmp}/w.json"]],
            "diff": [["diff", spec, spec, "-o", f"{tmp}/d.md"]],
            "export": [["export", "matlab", spec, "--rate", "200", "-o", f"{tmp}/e.m"],
                       ["export", "kalibr", spec, "--rate", "200", "--accel-random-walk", KALIBR_ARW,
                        "-o", f"{tmp}/e.yaml"]],
            "schema": [["schema", "-o", f"{tmp}/schema.json"]],
        }
        sink = io.StringIO()
        with contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
            for command in todo:
                for argv in runs[command]:
                    main(argv)
    _warmed.update(todo)


def run_case(case: int, seed: int, commands: Sequence[str], stats: Stats, keep: Callable[[], Path],
             alarm: int = ALARM_S, verbose: bool = False) -> list[Failure]:
    """Make case ``case``'s mutant, run its invocations, return the failures."""
    rng = random.Random(f"{seed}-{case}")
    kind = rng.choices(("spec", "datasheet", "set"), weights=(60, 30, 10))[0]
    if kind == "datasheet" and not {"compare", "report"} & set(commands):
        kind = "spec"
    if kind == "set" and not {"report", "check", "sweep", "simulate"} & set(commands):
        kind = "spec"
    source = rng.choice(DATASHEETS if kind == "datasheet" else SPECS)
    original = source.read_text(encoding="utf-8")
    failures: list[Failure] = []
    with tempfile.TemporaryDirectory(prefix=f"gyroreq-fuzz-{case}-") as tmp, \
            special_files(Path(tmp)) as places:
        work = Path(tmp)
        (work / "in").mkdir()
        (work / "in" / "datasheets").symlink_to(ROOT / "specs" / "datasheets")  # for candidates: lists
        mutant_path = work / "in" / source.name
        long_values: list[str] = []
        if kind == "set":
            invocations, step = set_invocations(rng, source, work / "out", commands, long_values)
            steps, data = [step], original.encode("utf-8")
            mutant_path = source
            for inv in invocations:
                inv.argv = [put_special_files(a, places) for a in inv.argv]
        else:
            mutant = mutate(rng, original)
            steps, data, long_values = mutant.steps, mutant.data, mutant.long_values
            for word, path in places.items():
                data = data.replace(word.encode("utf-8"), path.encode("utf-8"))
            mutant_path.write_bytes(data)
            if kind == "datasheet":
                invocations = datasheet_invocations(rng, mutant_path, work / "out", commands)
            else:
                invocations = spec_invocations(rng, mutant_path, source, work / "out", commands)
        long_values = [put_special_files(v, places) for v in long_values]
        stats.cases[kind] += 1
        for inv in invocations:
            code, stdout, stderr = run_child(inv.argv, inv.out_dir, alarm)
            stats.commands[inv.command] += 1
            stats.exit_codes[code] += 1
            reason = classify(inv, code, stdout, stderr, long_values)
            if code is None or code == -signal.SIGALRM:  # once more: a loaded machine, or a real hang?
                for stale in inv.out_dir.iterdir():
                    stale.unlink()
                code, stdout, stderr = run_child(inv.argv, inv.out_dir, alarm)
                retry = classify(inv, code, stdout, stderr, long_values)
                stats.retried += 1
                reason = None if retry is None else f"{reason}, and again: {retry}"
            if verbose:
                first = (stderr.strip().splitlines() or [""])[0][:150]
                print(f"  case {case} {inv.command}: exit {code} {first}", flush=True)
            if reason is None:
                continue
            kept = None
            if kind != "set":
                kept_path = keep() / f"case-{seed}-{case}-{source.name}"
                kept_path.write_bytes(data)
                kept = str(kept_path)
            diff = mutant_diff(original, data, source.name)
            failures.append(Failure(case, source.name, steps, inv.argv, code, reason, stderr, stdout,
                                    kept, diff))
    return failures


def mutant_diff(original: str, data: bytes, name: str) -> str:
    """The mutant against the original: as text, or (when a whole document was dumped anew and
    still parses) between both documents dumped alike."""
    text = data.decode("utf-8", errors="backslashreplace")
    diff = "".join(difflib.unified_diff(original.splitlines(True), text.splitlines(True), name,
                                        "mutant", n=1))
    parsed = _parse(text) if diff.count("\n") > 40 else None
    if parsed is not None:
        def dump(value: object) -> list[str]:
            return yaml.safe_dump(value, sort_keys=False, allow_unicode=True, width=10**9).splitlines(True)
        diff = "".join(difflib.unified_diff(dump(_parse(original)), dump(parsed), f"{name} (as data)",
                                            "mutant (as data)", n=1))
    return diff


def run_cases(n: int, seed: int, commands: Sequence[str] = ALL_COMMANDS, *, start: int = 0,
              stats: Stats | None = None, keep_dir: Path | None = None, alarm: int = ALARM_S,
              verbose: bool = False, progress: bool = False) -> list[Failure]:
    """Run cases ``start`` … ``start + n - 1`` of ``seed`` through ``commands``; the failures.

    ``stats`` (if given) is filled with the counts; failing mutants are copied to ``keep_dir``
    (default: a new temporary folder, made on the first failure).
    """
    unknown = [c for c in commands if c not in ALL_COMMANDS]
    if unknown:
        raise ValueError(f"unknown commands {unknown}; expected some of {', '.join(ALL_COMMANDS)}")
    stats = stats if stats is not None else Stats()
    folder: list[Path] = [keep_dir] if keep_dir is not None else []

    def keep() -> Path:
        if not folder:
            folder.append(Path(tempfile.mkdtemp(prefix="gyroreq-fuzz-failures-")))
        folder[0].mkdir(parents=True, exist_ok=True)
        return folder[0]

    began = time.perf_counter()
    warm_up(commands)
    failures: list[Failure] = []
    for case in range(start, start + n):
        found = run_case(case, seed, commands, stats, keep, alarm, verbose)
        failures += found
        if progress and (found or (case - start + 1) % 100 == 0):
            print(f"[{case - start + 1}/{n}] {stats.invocations} invocations, {len(failures)} failures, "
                  f"{time.perf_counter() - began:.0f} s", file=sys.stderr, flush=True)
            for failure in found:
                print(failure.describe(), file=sys.stderr, flush=True)
    stats.seconds = time.perf_counter() - began
    return failures


def summary(failures: Sequence[Failure], stats: Stats, seed: int) -> str:
    codes = ", ".join(f"{k}: {v}" for k, v in sorted(stats.exit_codes.items(), key=lambda kv: str(kv[0])))
    per_command = ", ".join(f"{k} {v}" for k, v in sorted(stats.commands.items()))
    kinds = ", ".join(f"{k} {v}" for k, v in sorted(stats.cases.items()))
    head = (f"gyroreq mutation fuzzer: seed {seed}, {sum(stats.cases.values())} cases ({kinds}), "
            f"{stats.invocations} command runs ({per_command}); exit codes {{{codes}}}; "
            f"{stats.retried} run again after the alarm; {len(failures)} failures; {stats.seconds:.1f} s")
    groups = Counter(f"{f.argv[0]}: {f.reason[:100]}" for f in failures)
    lines = [head]
    if failures:
        lines.append("failures by command and reason:")
        lines += [f"  {count:4d}  {what}" for what, count in groups.most_common()]
        lines += [f.describe() for f in failures]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="mutate.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=100, help="number of cases (default 100)")
    parser.add_argument("--seed", type=int, default=0, help="the run's seed (default 0)")
    parser.add_argument("--start", type=int, default=0, help="number of the first case (default 0)")
    parser.add_argument("--commands", default=",".join(ALL_COMMANDS),
                        help=f"comma-separated commands (default: {','.join(ALL_COMMANDS)})")
    parser.add_argument("--keep", type=Path, default=None, help="folder for the failing mutants")
    parser.add_argument("--alarm", type=int, default=ALARM_S, help="seconds per command run")
    parser.add_argument("-v", "--verbose", action="store_true", help="one line per command run")
    args = parser.parse_args(argv)
    commands = [c.strip() for c in args.commands.split(",") if c.strip()]
    stats = Stats()
    try:
        failures = run_cases(args.cases, args.seed, commands, start=args.start, stats=stats,
                             keep_dir=args.keep, alarm=args.alarm, verbose=args.verbose, progress=True)
    except ValueError as exc:
        parser.error(str(exc))
    print(summary(failures, stats, args.seed))
    return 1 if failures else 0


if __name__ == "__main__":
    for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(name, "1")  # no BLAS threads in the process the children fork from
    sys.path.insert(0, str(ROOT))
    sys.exit(main())
