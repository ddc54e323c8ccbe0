"""Reports in Russian and Ukrainian: no English left, numbers as GOST 8.417 / DSTU write them.

Every bundled spec (``specs/*.yaml``) is rendered in ru and uk, Markdown and HTML, in the
main modes: ``report``, ``report --solve-for alignment.time`` (and ``alignment.positions``),
``compare specs/compare-45N.yaml`` (and ``--procedures``), ``report --sensors`` (a MEMS
datasheet), ``simulate --runs 20`` (and the noise study), ``sweep`` over a few steps, and
``diff`` (rendered from its document: the CLI has no ``--lang`` there). From each page what
a reader sees is kept (HTML: the text, plot labels included; no scripts, styles, comments or
SVG metadata) and what is not the program's wording is taken out: code spans (term ids, spec
fields, setting names), URLs, file names, version and checksum, and the strings of the
input files themselves (a spec's name and notes, a datasheet's vendor, model, title,
quotations and assumptions: the user's or the vendor's words, quoted as written). Then:

* no ASCII word of three or more letters may be left but the symbols of :data:`ALLOWED`;
* no number may be written with a decimal point (``\\d.\\d``);

while the CSV and JSON written under ``--lang ru`` keep their locale-neutral numbers.
"""

from __future__ import annotations

import html
import json
import re
from pathlib import Path

import pytest
import yaml
from conftest import ROOT

from gyroreq.cli import main
from gyroreq.number_format import format_number, localize
from gyroreq.report import i18n
from gyroreq.report.i18n import Translator
from gyroreq.report.render import render

SPECS = sorted((ROOT / "specs").glob("*.yaml"))
DATASHEETS = sorted((ROOT / "specs" / "datasheets").glob("*.yaml"))
LANGS = ("ru", "uk")
MEMS = "adi-adis16465-1"

ALLOWED = frozenset({
    "gyroreq",            # the program's name (provenance line)
    "SHA",                # SHA-256, the checksum's name
    "DOI",                # the paper's DOI
    "WGS",                # WGS-84, the ellipsoid's name
    "Davydov", "Dudko",   # the paper's authors (provenance line)
    "Clarabel",           # the solver's name
    "IEEE", "Std",        # IEEE Std 952, a standard's name
    "atan", "arcsin", "arccos", "log", "sec",  # mathematical functions (atan2, sec φ)
    "VRW",                # the velocity random walk's symbol (like R, K, Δω)
})
"""ASCII words a ru/uk page may hold: names and symbols, none of them an English word."""

INPUT_TEXT_KEYS = frozenset({"name", "notes", "title", "revision", "date", "note",
                             "as_published", "assumption", "vendor", "model", "source"})
"""Keys of a spec or datasheet whose string is the user's or the vendor's text."""


def _strings(node: object, keys: frozenset[str] = INPUT_TEXT_KEYS) -> set[str]:
    found: set[str] = set()
    if isinstance(node, dict):
        for key, value in node.items():
            if key in keys and isinstance(value, str):
                found.add(value.strip())
            found |= _strings(value, keys)
    elif isinstance(node, list):
        for item in node:
            found |= _strings(item, keys)
    return found


def _plain(text: str) -> str:
    """URLs and code spans out, white space collapsed: the form in which pages and data are
    compared."""
    text = re.sub(r"https?://[^\s<>()\]]+", " ", text)
    return re.sub(r"\s+", " ", re.sub(r"`[^`]*`", " ", text))


def input_strings() -> list[str]:
    """The free text of every bundled spec and datasheet (as :func:`_plain` writes it, with and
    without a closing full stop, and with a Markdown table's ``|`` escaped), longest first."""
    found: set[str] = set()
    for path in [*SPECS, *DATASHEETS]:
        found |= _strings(yaml.safe_load(path.read_text(encoding="utf-8")))
    forms = {_plain(v).strip() for s in found for v in (s, s.rstrip("."), s.replace("|", "\\|"))}
    return sorted((s for s in forms if len(s) > 2), key=len, reverse=True)


DATA = input_strings()


def visible_text(page: str, fmt: str) -> str:
    """What a reader of ``page`` sees that is the program's own wording (see the module)."""
    text = page
    if fmt == "html":
        text = re.sub(r"<(script|style|metadata)\b.*?</\1>", " ", text, flags=re.S)
        text = re.sub(r"<!--.*?-->", " ", text, flags=re.S)
        text = re.sub(r"<code>.*?</code>", " ", text, flags=re.S)
        text = re.sub(r"<title>.*?</title>", " ", text, flags=re.S)  # the same as the h1
        text = html.unescape(re.sub(r"<[^>]+>", " ", text))
    else:
        text = re.sub(r"\]\([^)]*\)", "]", text)  # link targets
    text = _plain(text)
    for data in DATA:
        text = text.replace(data, " ")
    text = re.sub(r"gyroreq \d+\.\d+\.\d+\S*", "gyroreq", text)  # the version
    text = re.sub(r"\b[0-9a-f]{64}\b", " ", text)  # the spec's SHA-256
    text = re.sub(r"DOI \S+", "DOI", text)
    text = re.sub(r"\S*/?[\w.-]+\.(?:ya?ml|md|json|html|pdf)\b", " ", text)  # file names
    text = re.sub(r"\bcatalogue:[\w.*-]+", " ", text)  # bundled datasheets, as named
    return text


def english_words(text: str) -> list[str]:
    return sorted({w for w in re.findall(r"[A-Za-z]{3,}", text) if w not in ALLOWED})


def decimal_points(text: str) -> list[str]:
    return sorted({m.group(0) for m in re.finditer(r"\S*\d\.\d\S*", text)})


# --------------------------------------------------------------------------- the pages

def _run(tmp: Path, args: list[str], fmt: str, lang: str) -> str:
    out = tmp / f"page-{len(list(tmp.iterdir()))}.{fmt}"
    code = main([*args, "--format", fmt, "--lang", lang, "-o", str(out)])
    assert code in (0, 1), (args, code)
    return out.read_text(encoding="utf-8")


def _with_sensors(path: Path) -> bool:
    return "sensors" in yaml.safe_load(path.read_text(encoding="utf-8"))


MODES: dict[str, list[str]] = {}
for _spec in SPECS:
    _rel = str(_spec.relative_to(ROOT))
    MODES[f"report {_spec.stem}"] = ["report", _rel]
    MODES[f"sweep {_spec.stem}"] = ["sweep", _rel, "--over", "site.latitude", "--from", "10 deg",
                                    "--to", "60 deg", "--steps", "3"]
    if _with_sensors(_spec):
        MODES[f"readiness {_spec.stem}"] = ["report", _rel, "--solve-for", "alignment.time"]
        MODES[f"simulate {_spec.stem}"] = ["simulate", _rel, "--runs", "20", "--per-term",
                                           "--no-progress"]
MODES["compare"] = ["compare", "specs/compare-45N.yaml"]
MODES["compare procedures"] = ["compare", "specs/compare-45N.yaml", "--procedures", "1,2,4-symmetric"]
MODES["positions north-finder"] = ["report", "specs/north-finder.yaml", "--solve-for",
                                   "alignment.positions"]
MODES["positions cyclone4"] = ["report", "specs/cyclone4.yaml", "--solve-for", "alignment.positions"]
MODES["datasheet"] = ["report", "specs/compare-45N.yaml", "--sensors", f"catalogue:{MEMS}"]
MODES["datasheets merged"] = ["report", "specs/cyclone4.yaml", "--gyro", "catalogue:emcore-dsp-1760",
                              "--accel", "catalogue:honeywell-hg9900"]
MODES["noise study"] = ["simulate", "specs/cyclone4.yaml", "--runs", "20", "--noise-study",
                        "--noise-records", "4", "--no-progress"]


@pytest.fixture(scope="module")
def pages(tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, str, str], str]:
    """Every mode's page in each of ru/uk × md/html (run once for the module)."""
    import os

    tmp = tmp_path_factory.mktemp("locale")
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        out = {(mode, lang, fmt): _run(tmp, args, fmt, lang)
               for mode, args in MODES.items() for lang in LANGS for fmt in ("md", "html")}
        old, new = tmp / "old.yaml", tmp / "new.yaml"
        text = (ROOT / "specs" / "cyclone4.yaml").read_text(encoding="utf-8")
        old.write_text(text, encoding="utf-8")
        new.write_text(text.replace("latitude: 57 deg", "latitude: 60 deg")
                       .replace("heading: 0 deg", "heading: worst"), encoding="utf-8")
        doc_path = tmp / "diff.json"
        assert main(["diff", str(old), str(new), "--format", "json", "-o", str(doc_path)]) in (0, 1)
        doc = json.loads(doc_path.read_text(encoding="utf-8"))
        for lang in LANGS:
            for fmt in ("md", "html"):
                out[("diff", lang, fmt)] = render(doc, fmt, lang=lang)
    finally:
        os.chdir(cwd)
    return out


CASES = [(mode, lang, fmt) for mode in [*MODES, "diff"] for lang in LANGS for fmt in ("md", "html")]


@pytest.mark.parametrize("case", CASES, ids=[" ".join(c) for c in CASES])
def test_no_english_word_is_left(pages, case):
    words = english_words(visible_text(pages[case], case[2]))
    assert words == [], f"English left in {' '.join(case)}: {words}"


@pytest.mark.parametrize("case", CASES, ids=[" ".join(c) for c in CASES])
def test_no_decimal_point_in_ru_uk(pages, case):
    points = decimal_points(visible_text(pages[case], case[2]))
    assert points == [], f"decimal points in {' '.join(case)}: {points}"


def test_the_pages_are_in_the_language(pages):
    """The checks above see real pages: the Russian and Ukrainian wording is there."""
    assert "Бюджет ошибки определения азимута" in pages[("report cyclone4", "ru", "html")]
    assert "Лазерные гироскопы (ЛГ)" in pages[("report cyclone4", "ru", "md")]
    assert "Лазерні гіроскопи (ЛГ)" in pages[("report cyclone4", "uk", "md")]
    assert "| 0,01\u00a0°/ч |" in pages[("report cyclone4", "ru", "md")]
    assert "0,01\u00a0°/год" in pages[("report cyclone4", "uk", "html")]
    assert "4,99" in pages[("report cyclone4", "ru", "md")]
    assert "Итого, СКО" in pages[("report cyclone4", "ru", "md")]
    assert "моделирование во временной области" in pages[("simulate cyclone4", "ru", "md")]


def test_data_strings_are_what_is_stripped():
    """Only the input files' free text is taken out: none of it is the program's wording."""
    for key in i18n.SENTENCE_KEYS:
        assert i18n._MESSAGES["en"][key] not in DATA


# --------------------------------------------------------------------------- CSV and JSON

def test_csv_and_json_stay_locale_neutral(tmp_path):
    spec = str(ROOT / "specs" / "cyclone4.yaml")
    texts = {}
    for lang in ("en", "ru"):
        for fmt in ("csv", "json"):
            out = tmp_path / f"{lang}.{fmt}"
            assert main(["report", spec, "--format", fmt, "--lang", lang, "--reproducible",
                         "-o", str(out)]) == 1
            texts[lang, fmt] = out.read_text(encoding="utf-8")
    assert texts["ru", "csv"] == texts["en", "csv"]
    assert texts["ru", "json"] == texts["en", "json"]
    assert re.search(r"\b4\.19\d+", texts["ru", "csv"])  # ΔA of gyro.bias_repeatability
    assert "\u202f" not in texts["ru", "csv"] and "\u202f" not in texts["ru", "json"]
    doc = json.loads(texts["ru", "json"])
    assert doc["terms"][0]["unit"] == "deg/h"  # the contract: the ASCII unit, as written


# --------------------------------------------------------------------------- the rule

@pytest.mark.parametrize(("value", "digits", "ru"), [
    (4.99, 3, "4,99"),
    (0.000213, 3, "0,000213"),
    (1234.0, 4, "1234"),          # four digits: not grouped
    (12345.6, 6, "12\u202f345,6"),
    (3264.0, 3, "3264"),
    (41569.0, 5, "41\u202f569"),
    (1234567.0, 7, "1,234567·10⁶"),
    (-0.0021, 2, "\u22120,0021"),
    (6.14e-05, 3, "6,14·10⁻⁵"),
    (7.2921150e-05, 8, "7,2921150·10⁻⁵"),
    (0.0, 3, "0"),
    (None, 3, "—"),
])
def test_the_number_rule(value, digits, ru):
    assert format_number(value, digits, "ru") == ru
    assert format_number(value, digits, "uk") == ru
    assert "," not in format_number(value, digits)  # English: as before


def test_localize_keeps_what_is_not_a_number():
    for text in ("—", "inf", "nan", "abc", "", "1.2.3"):
        assert localize(text, "ru") == text
    assert localize("1e-05", "ru") == "1·10⁻⁵"
    assert localize("1.5e+06", "uk") == "1,5·10⁶"
    assert localize("10", "ru") == "10"


def test_the_filters_follow_the_language():
    doc = {"kind": "report"}
    from gyroreq.report.render import _environment

    env = _environment("md")
    template = env.from_string("{{ x|num }} {{ y|g }} {{ z|pct }} {{ w|numg(4) }} "
                               "{{ y|g|qty('deg/h') }} {{ 57|numg|qty('deg') }}")
    values = {"x": 1234.5678, "y": 0.01, "z": 0.707, "w": 12345.67, "doc": doc}
    assert template.render(lang="ru", **values) == \
        "1235 0,01 70,7\u00a0% 12\u202f346 0,01\u00a0°/ч 57°"
    assert template.render(lang="en", **values) == \
        "1235 0.01 70.7\u00a0% 12346 0.01\u00a0°/h 57°"
    tex = _environment("tex").from_string("{{ x|num }} {{ x|lnum(6) }} {{ y|siqty('deg/h') }}")
    assert tex.render(lang="ru", x=12345.6, y=0.01) == \
        r"12346 12\,345,6 \SI{0.01}{\degree\per\hour}"


# --------------------------------------------------------------------------- the tables

def test_the_tables_have_the_same_keys():
    for table in (i18n._MESSAGES, i18n._TERM_NAMES):
        assert set(table["ru"]) == set(table["en"])
        assert set(table["uk"]) == set(table["en"])


def _fields(text: str) -> set[str]:
    import string

    return {name for _, name, _, _ in string.Formatter().parse(text) if name}


def test_every_translation_has_the_english_fields():
    for key, english in i18n._MESSAGES["en"].items():
        for lang in LANGS:
            assert _fields(i18n._MESSAGES[lang][key]) == _fields(english), (lang, key)


def test_no_translation_holds_an_english_word():
    for lang in LANGS:
        for key, text in i18n._MESSAGES[lang].items():
            bare = re.sub(r"\{[a-z_0-9]+\}|`[^`]*`", " ", text)
            assert english_words(bare) == [], (lang, key, english_words(bare))


def test_the_datasheet_conventions_have_their_meaning_translated():
    """The meanings of gyroreq.inputs.conventions are sentences of the tables, word for word."""
    from gyroreq.inputs.conventions import CONVENTIONS

    for by_kind in CONVENTIONS.values():
        for kind, convention in by_kind.items():
            assert i18n._MESSAGES["en"][f"conv_meaning_{kind}"] == convention.meaning
            assert Translator("ru").text(convention.meaning) == i18n._MESSAGES["ru"][f"conv_meaning_{kind}"]


@pytest.mark.parametrize(("english", "russian"), [
    ("gyro.in_run_bias was not given: counted as zero.",
     "`gyro.in_run_bias` не задана: считается равной нулю."),
    ("accel.misalignment: converted from bound to 1σ (× 0.5774).",
     "`accel.misalignment`: приведена к уровню 1σ (в описании — граница; × 0,5774)."),
    ("gyro.quantization not stated: not assessed. Balanced tolerance 4.11 arcsec; alone it could "
     "take at most 10.4 arcsec.",
     "`gyro.quantization` не указана: не оценена. Согласованный допуск 4,11″; одна она могла бы "
     "составлять не более 10,4″."),
    ("WGS-84 normal gravity (Somigliana, ellipsoid surface)",
     "нормальная сила тяжести WGS-84 (формула Сомильяны, на поверхности эллипсоида)"),
    ("Partial: 2 of 11 terms have no value from a datasheet or the spec and count as zero, so "
     "the verdict does not cover them: gyro.in_run_bias, accel.quantization.",
     "Частичная оценка: для 2 из 11 погрешностей нет значения ни в техническом описании, ни в "
     "ТЗ; они считаются равными нулю, и вывод их не охватывает: `gyro.in_run_bias`, "
     "`accel.quantization`."),
    ("A user's own note.", "A user's own note."),  # not the program's: as written
])
def test_sentences_are_translated_with_their_values(english, russian):
    assert Translator("ru").text(english) == russian
    assert Translator("en").text(english) == english
