"""Property tests (Hypothesis) of the input layer: the quantity parser, the spec and datasheet
loaders and the CLI on hostile input never raise anything but a one-line InputError naming the
file (and the field), never hang, and never return a wrong or non-finite number.

The runs are derandomized (the same examples on every machine and in CI) and keep no example
database; ``GYROREQ_FUZZ_SCALE=10 pytest tests/test_fuzz_inputs.py`` runs ten times as many
examples. The regression tests at the end inline the mutants tests/fuzz/mutate.py found.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import signal
import tempfile
import warnings
from collections.abc import Callable, Iterator
from functools import lru_cache
from pathlib import Path
from typing import Any

import pytest
import yaml
from conftest import ROOT, one_line
from fuzz.mutate import NUMBER_TEXTS, RAW_SNIPPETS, UNITS, WORDS, field_paths, value_at
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from gyroreq.cli import main
from gyroreq.errors import InputError
from gyroreq.inputs.datasheet import Datasheet, load_datasheet
from gyroreq.inputs.spec import Spec, convert_quantity, load_spec
from gyroreq.inputs.units import DEFINITIONS_FILE, DIMENSION_HINTS, SI_RANGE, convert
from gyroreq.inputs.yamlio import load_yaml
from gyroreq.terms import TERMS

SCALE = float(os.environ.get("GYROREQ_FUZZ_SCALE", "1"))


def fuzz(examples: int) -> settings:
    """Reproducible settings: derandomized, no deadline, no database, ``examples`` × SCALE."""
    return settings(max_examples=max(1, int(examples * SCALE)), derandomize=True, deadline=None,
                    database=None, print_blob=False,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                           HealthCheck.data_too_large, HealthCheck.large_base_example])


SPECS = sorted((ROOT / "specs").glob("*.yaml"))
DATASHEETS = sorted((ROOT / "specs" / "datasheets").glob("*.yaml"))
DIMENSIONS = sorted({t.dimension for t in TERMS} | set(DIMENSION_HINTS))
MESSAGE_LIMIT = 300
"""The longest message of the quantity parser (without the file and the field)."""
ECHO_LIMIT = 80
"""Messages echo at most this many characters of a value."""
TIME_LIMIT_S = 10.0


@contextlib.contextmanager
def within(seconds: float = TIME_LIMIT_S) -> Iterator[None]:
    """Fail (TimeoutError) instead of hanging when the body runs longer than ``seconds``."""
    def expire(signum: int, frame: Any) -> None:
        raise TimeoutError(f"still running after {seconds} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def assert_no_long_echo(text: str, value: object) -> None:
    """``text`` holds no run of more than :data:`ECHO_LIMIT` characters of the string ``value``."""
    if isinstance(value, str) and len(value) > ECHO_LIMIT:
        for start in range(0, len(value) - ECHO_LIMIT, max(1, ECHO_LIMIT // 4)):
            assert value[start:start + ECHO_LIMIT + 1] not in text, text


def assert_one_line(text: str) -> None:
    assert text and text.isprintable(), repr(text)  # no newline, CR, escape or RTL override
    assert "Traceback" not in text


def check_quantity_error(err: InputError, value: object) -> None:
    assert_one_line(str(err))
    assert len(err.message) <= MESSAGE_LIMIT, err.message
    assert_no_long_echo(str(err), value)


def check_converted(value: object, dimension: str, *, field: str = "sensors.gyro.in_run_bias") -> None:
    """convert(value) is a finite SI value in range, or one short InputError line; nothing else."""
    try:
        with within():
            converted = convert(value, dimension, field=field)
    except InputError as err:
        check_quantity_error(err, value)
        assert err.field == field
    else:
        si = converted.value_si
        assert math.isfinite(si) and (si == 0 or SI_RANGE[0] <= abs(si) <= SI_RANGE[1]), converted
        assert math.isfinite(converted.value)


# --------------------------------------------------------------------------- the quantity parser

QUANTITY_CHARS = "0123456789.eE+-*/^() \tdegmsinhrzpHuµ°√′″'\"%_,abcflotwkKq"
ACCEPTED_UNITS = sorted({hint[1] for hint in DIMENSION_HINTS.values()} | {
    "deg/h", "deg/hr", "°/h", "°/hr", "rad/s", "deg/s", "deg/sqrt(h)", "deg/√h", "deg/rt-hr",
    "deg/h/sqrt(Hz)", "deg/h/√Hz", "deg/h/sqrt(h)", "m/s^2", "m/s**2", "g", "mg", "ug", "micro-g",
    "mG", "ug/sqrt(Hz)", "m/s/sqrt(h)", "m/s", "ppm", "ppb", "%", "arcsec", "arcmin", "deg", "°",
    "′", "″", "rad", "mrad", "s", "min", "h", "Hz", "deg/h/g", "deg/h/√h", "m/s^3/sqrt(Hz)"})
numbers_text = st.one_of(
    st.floats().map(repr),
    st.floats(allow_nan=False, allow_infinity=False).map(lambda x: f"{x:.17g}"),
    st.integers(min_value=-(10**45), max_value=10**45).map(str),
    st.sampled_from(NUMBER_TEXTS),
    st.from_regex(r"[-+]?[0-9]{0,6}(\.[0-9]{0,6})?([eE][-+]?[0-9]{1,4})?", fullmatch=True),
)
units_text = st.one_of(st.sampled_from(ACCEPTED_UNITS), st.sampled_from(UNITS),
                       st.text(alphabet=QUANTITY_CHARS, max_size=20), st.text(max_size=12))
spaces = st.sampled_from(("", " ", "  ", "\t", "\u00a0", "\u200b", " \n "))
trailing = st.sampled_from(("", "", " 3", " + 1", "*2", " deg", " # c", "\u200b", "\u202e", " " + "x" * 100,
                            "**9**9", "^(9^9)", ")"))
quantities = st.builds(lambda n, s, u, t: f"{n}{s}{u}{t}", numbers_text, spaces, units_text, trailing)


@fuzz(500)
@given(text=st.one_of(st.text(max_size=200), st.text(alphabet=QUANTITY_CHARS, max_size=60)),
       dimension=st.sampled_from(DIMENSIONS))
def test_arbitrary_text_is_a_finite_value_or_one_input_error(text: str, dimension: str) -> None:
    check_converted(text, dimension)


@fuzz(800)
@given(text=quantities, dimension=st.sampled_from(DIMENSIONS))
def test_number_and_unit_is_a_finite_value_or_one_input_error(text: str, dimension: str) -> None:
    check_converted(text, dimension)


scalar_values = st.one_of(st.floats(), st.integers(min_value=-(10**40), max_value=10**40), st.booleans(),
                          st.none(), st.text(max_size=20), numbers_text, st.lists(st.integers(), max_size=2),
                          st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))


@fuzz(400)
@given(mapping=st.fixed_dictionaries(
    {"value": scalar_values},
    optional={"unit": st.one_of(units_text, st.none(), st.integers(), st.floats()),
              "sigma": st.one_of(st.sampled_from((1, 2, 3, "bound", "typ")), st.floats())}),
    dimension=st.sampled_from(DIMENSIONS))
def test_value_unit_mapping_is_a_finite_value_or_one_input_error(mapping: dict[str, Any],
                                                                 dimension: str) -> None:
    try:
        with within():
            converted = convert_quantity(mapping, dimension, field="sensors.gyro.in_run_bias")
    except InputError as err:
        check_quantity_error(err, mapping.get("unit"))
    else:
        assert math.isfinite(converted.value_si) and math.isfinite(converted.value)


@pytest.mark.parametrize("text", [
    "10**10**10 deg", "1 deg**(9**9**9)", "1 deg**(9**9)", "1 deg^9^9^9", "1 deg^(9^9)",
    "1 (((h**9)**9)**9)**9", "1 h**9.9e9", "1 deg**10", "1 deg**-10", "1 h^(99/1)", "1 h^(1/0)",
    "1 ((h**9)*h)**9", "1 " + "sqrt(" * 30 + "h" + ")" * 30, "1 " + "√" * 200 + "h",
    "1 " + "(" * 5000 + "deg", "1" + "0" * 5000 + " deg", "1e" + "9" * 5000 + " deg",
    "0." + "0" * 5000 + "1 deg", "1 " + "deg*" * 20 + "deg",
])
def test_unit_caps_refuse_towers_and_huge_texts_quickly(text: str) -> None:
    """The caps on a unit's text (length, exponents at most 9, one exponent per power) keep pint
    from evaluating a power tower (a hang) or overflowing a float (a traceback)."""
    with within(5.0):
        try:
            converted = convert(text, "[angle]", field="f")
        except InputError as err:
            check_quantity_error(err, text)
        else:
            assert math.isfinite(converted.value_si)


@lru_cache(maxsize=1)
def independent_registry() -> Any:
    """A registry of the same definitions without gyroreq's preprocessing: pint spellings only."""
    import pint

    return pint.UnitRegistry(str(DEFINITIONS_FILE), cache_folder=None)


KNOWN_UNITS = [  # (as a spec writes it, as pint writes it, dimension)
    ("deg/h", "degree / hour", "[angle] / [time]"),
    ("°/hr", "degree / hour", "[angle] / [time]"),
    ("rad/s", "radian / second", "[angle] / [time]"),
    ("deg/sqrt(h)", "degree / hour ** 0.5", "[angle] / [time] ** 0.5"),
    ("deg/√h", "degree / hour ** 0.5", "[angle] / [time] ** 0.5"),
    ("deg/rt-hr", "degree / hour ** 0.5", "[angle] / [time] ** 0.5"),
    ("deg/h/sqrt(Hz)", "degree / hour / hertz ** 0.5", "[angle] / [time] ** 0.5"),
    ("deg/h/√h", "degree / hour ** 1.5", "[angle] / [time] ** 1.5"),
    ("m/s^2", "meter / second ** 2", "[length] / [time] ** 2"),
    ("ug", "1e-6 * standard_gravity", "[length] / [time] ** 2"),
    ("micro-g", "1e-6 * standard_gravity", "[length] / [time] ** 2"),
    ("mG", "1e-3 * standard_gravity", "[length] / [time] ** 2"),
    ("ug/sqrt(Hz)", "1e-6 * standard_gravity / hertz ** 0.5", "[length] / [time] ** 1.5"),
    ("m/s/sqrt(h)", "meter / second / hour ** 0.5", "[length] / [time] ** 1.5"),
    ("m/s", "meter / second", "[length] / [time]"),
    ("ppm", "ppm", ""),
    ("%", "percent", ""),
    ("arcsec", "arcsecond", "[angle]"),
    ("″", "arcsecond", "[angle]"),
    ("′", "arcminute", "[angle]"),
    ("°", "degree", "[angle]"),
    ("min", "minute", "[time]"),
    ("h", "hour", "[time]"),
    ("deg/h/g", "degree / hour / standard_gravity", "[angle] * [time] / [length]"),
    ("Hz", "hertz", "1 / [time]"),
    ("√h", "hour ** 0.5", "[time] ** 0.5"),
    ("sqrt(h)^2", "hour", "[time]"),
]


@fuzz(500)
@given(x=st.floats(allow_nan=False, allow_infinity=False), known=st.sampled_from(KNOWN_UNITS),
       spaces=st.sampled_from((" ", "  ", " \t")))
def test_number_and_unit_is_the_number_times_pints_factor(x: float, known: tuple[str, str, str],
                                                          spaces: str) -> None:
    written, pint_spelling, dimension = known
    factor = float(independent_registry().parse_expression(pint_spelling).to_base_units().magnitude)
    expected = x * factor
    assume(math.isfinite(expected) and (x == 0 or SI_RANGE[0] <= abs(expected) <= SI_RANGE[1]))
    converted = convert(f"{x!r}{spaces}{written}", dimension, field="f")
    assert converted.value == x
    assert math.isclose(converted.value_si, expected, rel_tol=1e-12, abs_tol=0.0)


# --------------------------------------------------------------------------- the loaders

def _all_keys(data: object) -> set[str]:
    keys: set[str] = set()
    if isinstance(data, dict):
        for key, value in data.items():
            keys.add(str(key))
            keys |= _all_keys(value)
    elif isinstance(data, list):
        for item in data:
            keys |= _all_keys(item)
    return keys


DOCUMENTS = {path: load_yaml(path)[0] for path in (*SPECS, *DATASHEETS)}
KEYS = sorted(set().union(*(_all_keys(d) for d in DOCUMENTS.values())))
TRICKY = ("\u202e", "\u200b", "\u200f", "\ufeff", "е", "а", "\u0301", "😀", "\u00a0", "\u2028", "\x85")

leaves = st.one_of(
    st.floats(), st.integers(min_value=-(10**40), max_value=10**40),
    st.sampled_from((10**29, 10**30, 10**31, -(10**35), 2**64, 1e308, 5e-324, 1e-300)),
    st.booleans(), st.none(), st.text(max_size=30), quantities, st.sampled_from(WORDS),
    st.text(alphabet=st.sampled_from(TRICKY + tuple("degh/ 0.1")), max_size=12),
    st.builds(lambda c, n: c * n, st.sampled_from(("x", "é", "\u200b", "1", "deg/")),
              st.sampled_from((81, 500, 5000))),
)
values = st.recursive(leaves, lambda children: st.one_of(
    st.lists(children, max_size=4),
    st.dictionaries(st.one_of(st.sampled_from(KEYS), st.text(max_size=8)), children, max_size=4)),
    max_leaves=8)
new_keys = st.one_of(st.sampled_from(KEYS), st.text(max_size=10),
                     st.sampled_from(("a\nb", "\x1b[31m", "x" * 300, "", " ", "<<", "~")))


PLACEHOLDER = "FUZZ-PLACEHOLDER"


@st.composite
def mutated_documents(draw: st.DrawFn) -> tuple[Path, str, str]:
    """(bundled file, mutated YAML text, what was done): one field replaced by a drawn value
    (or raw YAML: anchors, aliases, tags), a key deleted, renamed or duplicated, or two fields
    made one object (dumped as an anchor and an alias)."""
    import copy

    source = draw(st.sampled_from(sorted(DOCUMENTS)))
    data = copy.deepcopy(DOCUMENTS[source])
    paths = field_paths(data)
    path = draw(st.sampled_from(paths))
    parent, key = value_at(data, path[:-1]), path[-1]
    op = draw(st.sampled_from(("replace", "replace", "replace", "raw", "delete", "rename",
                               "duplicate", "alias")))
    raw = None
    if op == "replace":
        parent[key] = draw(values)
    elif op == "raw":
        parent[key] = PLACEHOLDER
        raw = draw(st.sampled_from(RAW_SNIPPETS))
    elif op == "delete":
        del parent[key]
    elif op == "rename" and isinstance(parent, dict):
        parent[draw(new_keys)] = parent.pop(key)
    elif op == "alias":
        shared = draw(st.one_of(st.lists(leaves, max_size=3), st.dictionaries(st.sampled_from(KEYS), leaves,
                                                                               max_size=3)))
        parent[key] = shared
        other = draw(st.sampled_from(paths))
        with contextlib.suppress(KeyError, IndexError, TypeError):
            value_at(data, other[:-1])[other[-1]] = shared
    text = yaml.safe_dump(data, sort_keys=False, allow_unicode=draw(st.booleans()), width=10**6)
    if raw is not None:
        text = text.replace(PLACEHOLDER, raw)
    if op == "duplicate":
        lines = text.split("\n")
        candidates = [i for i, line in enumerate(lines) if line.lstrip().startswith(f"{key}:")]
        if candidates:
            i = draw(st.sampled_from(candidates))
            lines.insert(i + 1, lines[i].replace("- ", "  ", 1))
        text = "\n".join(lines)
    return source, text, f"{op} {'.'.join(map(str, path))}"


@pytest.fixture(scope="module")
def fuzz_dir() -> Iterator[Path]:
    with tempfile.TemporaryDirectory(prefix="gyroreq-fuzz-inputs-") as folder:
        yield Path(folder)


def check_loaded(load: Callable[[Path], object], path: Path) -> None:
    """``load(path)``: a valid object with finite values, or one InputError line naming the file."""
    try:
        with within(), warnings.catch_warnings():
            warnings.simplefilter("error")
            result = load(path)
    except InputError as err:
        text = str(err)
        assert_one_line(text)
        assert err.file == str(path) and text.startswith(f"{path}:"), text
        assert err.field is not None or err.line is not None or "UTF-8" in text, text
        assert len(text) - len(str(path)) <= 1000, text
    else:
        if isinstance(result, Spec):
            assert all(math.isfinite(v) for v in result.values_si())
            assert math.isfinite(result.op.latitude) and result.op.alignment_time > 0
        else:
            assert isinstance(result, Datasheet)
            assert all(math.isfinite(v.term_si) for v in result.values.values())


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    return path


yaml_lines = st.lists(st.builds(
    lambda indent, dash, key, value: f"{'  ' * indent}{dash}{key}: {value}",
    st.integers(0, 3), st.sampled_from(("", "", "- ")), st.one_of(st.sampled_from(KEYS), st.text(max_size=6)),
    st.one_of(st.sampled_from(RAW_SNIPPETS), leaves.map(lambda v: yaml.safe_dump(
        v, default_flow_style=True, allow_unicode=True, width=10**6).removesuffix("\n").removesuffix(
        "\n...").replace("\n", " ")), st.just(""))), max_size=14)


@fuzz(300)
@given(text=st.one_of(st.text(max_size=300), yaml_lines.map("\n".join),
                      yaml_lines.map(lambda lines: "gyroreq: 1\n" + "\n".join(lines)),
                      yaml_lines.map(lambda lines: "gyroreq_datasheet: 1\n" + "\n".join(lines))))
def test_yaml_ish_text_loads_or_is_one_input_error(fuzz_dir: Path, text: str) -> None:
    path = _write(fuzz_dir, "text.yaml", text)
    check_loaded(load_spec, path)
    check_loaded(load_datasheet, path)


@fuzz(800)
@given(mutated=mutated_documents())
def test_mutated_bundled_file_loads_or_is_one_input_error(fuzz_dir: Path,
                                                          mutated: tuple[Path, str, str]) -> None:
    source, text, _ = mutated
    path = _write(fuzz_dir, source.name, text)
    check_loaded(load_datasheet if source.parent.name == "datasheets" else load_spec, path)


@fuzz(120)
@given(mutated=mutated_documents(), command=st.sampled_from(("check", "report")))
def test_mutated_bundled_file_through_the_cli(fuzz_dir: Path, mutated: tuple[Path, str, str],
                                              command: str) -> None:
    source, text, _ = mutated
    path = _write(fuzz_dir, source.name, text)
    out = fuzz_dir / "out" / "report.json"
    out.parent.mkdir(exist_ok=True)
    for stale in out.parent.iterdir():
        stale.unlink()
    if source.parent.name == "datasheets":
        argv = ["report", str(ROOT / "specs" / "compare-45N.yaml"), "--sensors", str(path)]
    else:
        argv = [command, str(path)]
    stderr, stdout = io.StringIO(), io.StringIO()
    with within(30.0), warnings.catch_warnings(), contextlib.redirect_stderr(stderr), \
            contextlib.redirect_stdout(stdout):
        warnings.simplefilter("error")
        code = main([*argv, "-o", str(out)])
    lines = [line for line in stderr.getvalue().splitlines() if not line.startswith("gyroreq: warning:")]
    assert code in (0, 1, 2, 3), (code, stderr.getvalue())
    assert "Traceback" not in stderr.getvalue() + stdout.getvalue()
    if code in (2, 3) and argv[0] == "report":
        assert len(lines) == 1 and lines[0].startswith("gyroreq: ") and str(path) in lines[0], lines
        assert_one_line(lines[0])
        assert not out.exists()
    elif code in (0, 1):
        assert not lines, lines
        assert out.exists()
    names = sorted(p.name for p in out.parent.iterdir())
    assert names in ([], ["report.json"]), names  # no temporary file left


# --------------------------------------------------------------------------- regressions
# Mutants that tests/fuzz/mutate.py (and the properties above) found, inlined.

BALANCED = (ROOT / "specs" / "balanced.yaml").read_text(encoding="utf-8")


def _spec_error(tmp_path: Path, text: str, capsys: pytest.CaptureFixture[str]) -> str:
    path = _write(tmp_path, "spec.yaml", text)
    with within(10.0):
        assert main(["report", str(path), "-o", str(tmp_path / "r.md")]) == 2
    line = one_line(capsys)
    assert line.startswith(f"gyroreq: {path}:") and line.isprintable(), line
    assert not (tmp_path / "r.md").exists()
    return line


@pytest.mark.parametrize("alias", ["&x [*x]", "&y {k: *y}", "&z [1, [2, *z]]"])
def test_recursive_alias_is_refused_not_a_hang(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                               alias: str) -> None:
    """Was: `notes: &x [*x]` looped for ever in the alias-expansion check (a hang)."""
    line = _spec_error(tmp_path, BALANCED.replace("model:", f"x-loop: {alias}\nmodel:"), capsys)
    assert "recursive" in line


def test_aliases_to_one_node_from_many_places_still_load() -> None:
    data, _ = load_yaml("a: &a [1]\nb: [*a, *a, {c: *a}]\n")
    assert data == {"a": [1], "b": [[1], [1], {"c": [1]}]}


@pytest.mark.parametrize(("unit", "before"), [
    ("deg/h**(9**9**9)", "a hang: pint evaluated 9**387420489"),
    ("deg/h**(9**9)", "OverflowError: (34, 'Numerical result out of range')"),
    ("deg/h^9^9", "OverflowError"),
    ("deg/h**9.9e9", "OverflowError"),
    ("deg/(h**9*h)**9", "OverflowError"),
])
def test_unit_power_tower_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str], unit: str,
                                      before: str) -> None:
    line = _spec_error(tmp_path, BALANCED.replace("in_run_bias: 0.002 deg/h",
                                                  f"in_run_bias: 0.002 {unit}"), capsys)
    assert ": sensors.gyro.in_run_bias: " in line


def test_square_root_raised_to_a_power_is_the_power_of_the_root() -> None:
    """Was: '1 √h^2' read as h**(0.5**2) = h**0.25, a time to the quarter."""
    assert convert("1 √h^2", "[time]", field="f").value_si == pytest.approx(3600.0, rel=1e-12)
    assert convert("1 sqrt(h)^2", "[time]", field="f").value_si == pytest.approx(3600.0, rel=1e-12)
    assert convert("2 deg/√h^3", "[angle] / [time] ** 1.5", field="f").value_si == pytest.approx(
        2 * math.pi / 180 / 3600**1.5, rel=1e-12)


@pytest.mark.parametrize(("mutant", "field"), [
    ('"che\\nck": 1\ncheck:', "che\\nck"),             # an unknown key with a newline: was 3 lines
    ('"\\e[31mred": 1\ncheck:', "\\x1b[31mred"),        # a terminal escape: was sent raw
    ('"x-a\\nb": .nan\ncheck:', "x-a\\nb"),             # NaN under such a key: was 2 lines
    ('"a\\u202eb": 1\ncheck:', "a\\u202eb"),           # a right-to-left override: was sent raw
])
def test_key_with_a_control_character_is_escaped_in_one_line(tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str],
                                                             mutant: str, field: str) -> None:
    line = _spec_error(tmp_path, BALANCED.replace("check:", mutant, 1), capsys)
    assert f": {field}: " in line


def test_duplicate_key_with_a_newline_is_one_line(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    line = _spec_error(tmp_path, BALANCED + '"a\\nb": 1\n"a\\nb": 2\n', capsys)
    assert line.endswith(": a\\nb: duplicate key")


def test_nested_unknown_key_with_a_newline_is_one_line(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    text = BALANCED.replace("    in_run_bias: 0.002 deg/h", '    "in_run\\nbias": 0.002 deg/h')
    line = _spec_error(tmp_path, text, capsys)
    assert ": sensors.gyro.in_run\\nbias: unknown key 'in_run\\nbias' (did you mean 'in_run_bias'?)" in line


def test_long_unknown_key_is_clipped(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Was: a 300-character key echoed twice in full (field and message)."""
    key = "x" * 300
    line = _spec_error(tmp_path, BALANCED.replace("check:", f"{key}: 1\ncheck:"), capsys)
    assert_no_long_echo(line, key)
    assert "unknown key 'xxx" in line and "expected one of: gyroreq, name" in line


@pytest.mark.parametrize(("option", "fragment"), [
    ("site.lat\nitude=5 deg", "--set site.lat\\nitude=5 deg: site has no field 'lat\\nitude'"),
    ("x" * 200 + "=1", "the spec has no field 'xxx"),
    ("sensors.gyro." + "y" * 200 + "=1 deg/h", "sensors.gyro has no field 'yyy"),
])
def test_set_option_with_a_newline_or_a_long_field(capsys: pytest.CaptureFixture[str], option: str,
                                                   fragment: str) -> None:
    """Was: a newline in --set split the message; a long field was echoed in full."""
    assert main(["report", str(ROOT / "specs" / "balanced.yaml"), "--set", option]) == 2
    line = one_line(capsys)
    assert line.isprintable() and fragment in line, line
    assert_no_long_echo(line, option)


def test_empty_per_axis_value_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Was: `value: {}` (per axis, no axis) → ValueError: max() arg is an empty sequence."""
    sheet = (ROOT / "specs" / "datasheets" / "adi-adis16465-1.yaml").read_text(encoding="utf-8")
    mutant = sheet.replace("    misalignment:\n      value: 0.05\n", "    misalignment:\n      value: {}\n")
    assert mutant != sheet
    path = _write(tmp_path, "sheet.yaml", mutant)
    with pytest.raises(InputError) as caught:
        load_datasheet(path)
    assert str(caught.value).startswith(f"{path}:")
    assert ": sensors.gyro.misalignment.value: " in str(caught.value) and "empty" in str(caught.value)
    assert main(["report", str(ROOT / "specs" / "compare-45N.yaml"), "--sensors", str(path)]) == 2
    assert str(path) in one_line(capsys)


def test_control_character_error_names_the_line(tmp_path: Path) -> None:
    """Was: `unacceptable character #x001f ... "<unicode string>", position 0` with no line."""
    path = _write(tmp_path, "spec.yaml", "gyroreq: 1\nname: a\x1fb\n")
    with pytest.raises(InputError) as caught:
        load_spec(path)
    assert caught.value.line == 2
    assert str(caught.value) == (f"{path}:2: malformed YAML: the character U+001F is not allowed "
                                 "(control characters are not allowed)")


def test_undecodable_byte_in_a_set_value_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    """Was: `--set name=ab<0xff>` (argv decodes it to a lone surrogate) → UnicodeEncodeError."""
    assert main(["report", str(ROOT / "specs" / "balanced.yaml"), "--set", "name=ab\udcff"]) == 2
    assert one_line(capsys) == "gyroreq: --set name=ab\\udcff: not UTF-8 text (an undecodable byte)"


def test_unknown_term_id_with_a_line_separator_is_one_line(tmp_path: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    """Was: allocation.fixed: ['6\\u2028 min'] echoed raw: two lines on a terminal."""
    spec = (ROOT / "specs" / "allocation.yaml").read_text(encoding="utf-8")
    mutant = spec.replace("fixed: [gyro.quantization]", 'fixed: ["6\\u2028 min"]')
    assert mutant != spec
    line = _spec_error(tmp_path, mutant, capsys)
    assert ": allocation.fixed[0]: unknown term id '6\\u2028 min'; expected one of: " in line


def test_unit_with_a_zero_width_space_is_escaped() -> None:
    """Was: '0.0 %\\u200b' for a frequency echoed the unit raw (an invisible character)."""
    with pytest.raises(InputError) as caught:
        convert("0.0 %\u200b", "1 / [time]", field="f")
    assert str(caught.value) == ("<input>: f: expected a frequency such as 'Hz', got '0.0 %\\u200b' "
                                 "('%\\u200b' is a dimensionless ratio)")


@pytest.mark.parametrize(("snippet", "before"), [
    ("!!int 1e3", "ValueError: invalid literal for int() with base 10: '1e3'"),
    ("!!int", "IndexError: string index out of range"),
    ("!!float x", "ValueError: could not convert string to float: 'x'"),
    ("!!bool maybe", "KeyError: 'maybe'"),
    ("!!timestamp x", "AttributeError: 'NoneType' object has no attribute 'groupdict'"),
    ("2001-13-45", "ValueError: month must be in 1..12"),
    ("[rss, 2001-02-30]", "ValueError: day is out of range for month"),
])
def test_scalar_its_tag_cannot_construct_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                     snippet: str, before: str) -> None:
    """Was a traceback: PyYAML's constructors raise plain exceptions for these scalars."""
    text = BALANCED.replace("  combine: rss", f"  combine: {snippet}")
    line = _spec_error(tmp_path, text, capsys)
    number = text.splitlines().index(f"  combine: {snippet}") + 1
    assert line.startswith(f"gyroreq: {tmp_path / 'spec.yaml'}:{number}: ")
    assert "cannot be read as a YAML" in line


@pytest.mark.parametrize(("unit", "factor"), [("permille", 1e-3), ("%", 1e-2), ("ppm", 1e-6), ("‰", 1e-3)])
def test_misalignment_as_a_cross_axis_ratio_is_reported_in_its_unit(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], unit: str, factor: float) -> None:
    """Was: `accel.misalignment: 20 permille` loaded (0.02 rad) but every command with a
    requirement crashed: ValueError: unit 'permille' is not an angle such as 'arcsec' (in_unit)."""
    from gyroreq.inputs.units import in_unit

    assert in_unit(0.02, "accel.misalignment", unit) == pytest.approx(0.02 / factor, rel=1e-12)
    assert in_unit(0.02, "gyro.misalignment", unit) == pytest.approx(0.02 / factor, rel=1e-12)
    with pytest.raises(ValueError, match="is not an angle"):
        in_unit(0.02, "gyro.quantization", unit)  # a ratio is no pulse value
    path = _write(tmp_path, "spec.yaml",
                  BALANCED.replace("misalignment: 20 arcsec", f"misalignment: 20 {unit}"))
    for command in (["report", str(path), "--format", "json"], ["check", str(path)],
                    ["report", str(path), "--solve-for", "alignment.time"]):
        assert main(command) in (0, 1), capsys.readouterr().err
    assert "Traceback" not in capsys.readouterr().err


def test_long_integer_under_a_control_character_key_is_escaped(tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    """Was: the 31-digit integer's field printed its key's raw U+001F."""
    text = BALANCED.replace("check:", 'x-big:\n  "\\x1F": 1' + "0" * 30 + "\ncheck:", 1)
    line = _spec_error(tmp_path, text, capsys)
    assert ": x-big.\\x1f: an integer of 31 digits" in line


def test_reference_azimuth_error_of_a_misalignment_is_no_ratio(tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    """Was: `reference.azimuth_error.gyro.misalignment: .5 ‰` read as a cross-axis ratio (the
    field ends in 'misalignment'), then every report crashed: ValueError: unit '‰' is not an angle."""
    spec = (ROOT / "specs" / "cyclone4.yaml").read_text(encoding="utf-8")
    mutant = spec.replace("    gyro.misalignment: 0.4 arcmin", "    gyro.misalignment: .5 ‰")
    assert mutant != spec
    line = _spec_error(tmp_path, mutant, capsys)
    assert ": reference.azimuth_error.gyro.misalignment: expected an angle such as '4.2 arcmin', got " \
           "'.5 ‰' ('‰' is a dimensionless ratio)" in line
