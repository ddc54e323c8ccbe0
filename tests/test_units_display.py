"""Units as a reader sees them: one converter (gyroreq.report.unit_text) for every format.

The documents keep the ASCII unit as typed (``deg/sqrt(h)``: the JSON/CSV contract) and add
its display form (``unit_display``: ``°/√h``); Markdown and HTML write the Unicode form (the
Russian and Ukrainian designations under ``--lang ru``/``uk``), joined to its number by a
no-break space; LaTeX gets siunitx macros (``\\SI{0.01}{\\degree\\per\\hour}``) through the
``siunit``/``siqty`` filters, and every one of them compiles.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess

import pytest
import yaml
from conftest import ROOT

from gyroreq.cli import main
from gyroreq.report.render import _environment
from gyroreq.report.unit_text import _parse_or_none, quantity, siunitx, siunitx_quantity, unit_text
from gyroreq.terms import TERMS

NBSP = "\u00a0"

UNITS: list[tuple[str, str, str, str, str]] = [
    # ASCII (as typed), Unicode (en), ru, uk, siunitx
    ("deg/h", "°/h", "°/ч", "°/год", r"\degree\per\hour"),
    ("deg/hr", "°/h", "°/ч", "°/год", r"\degree\per\hour"),
    ("deg/sqrt(h)", "°/√h", "°/√ч", "°/√год", r"\degree\per\hour\tothe{0.5}"),
    ("deg/sqrt(hr)", "°/√h", "°/√ч", "°/√год", r"\degree\per\hour\tothe{0.5}"),
    ("deg/h**0.5", "°/√h", "°/√ч", "°/√год", r"\degree\per\hour\tothe{0.5}"),
    ("deg/h/sqrt(h)", "°/h/√h", "°/ч/√ч", "°/год/√год", r"\degree\per\hour\per\hour\tothe{0.5}"),
    ("deg/h/g", "°/h/g", "°/ч/g", "°/год/g", r"\degree\per\hour\per\text{g}"),
    ("deg/s", "°/s", "°/с", "°/с", r"\degree\per\second"),
    ("deg/s/g", "°/s/g", "°/с/g", "°/с/g", r"\degree\per\second\per\text{g}"),
    ("deg/s/sqrt(Hz)", "°/s/√Hz", "°/с/√Гц", "°/с/√Гц", r"\degree\per\second\per\hertz\tothe{0.5}"),
    ("deg/sec/sqrt(hz)", "°/s/√Hz", "°/с/√Гц", "°/с/√Гц", r"\degree\per\second\per\hertz\tothe{0.5}"),
    ("deg", "°", "°", "°", r"\degree"),
    ("arcsec", "″", "″", "″", r"\arcsecond"),
    ("arcmin", "′", "′", "′", r"\arcminute"),
    ("mrad", "mrad", "мрад", "мрад", r"\milli\radian"),
    ("rad/s", "rad/s", "рад/с", "рад/с", r"\radian\per\second"),
    ("rad/s**0.5", "rad/√s", "рад/√с", "рад/√с", r"\radian\per\second\tothe{0.5}"),
    ("rad/s**1.5", "rad/(s·√s)", "рад/(с·√с)", "рад/(с·√с)", r"\radian\per\second\tothe{1.5}"),
    ("rad*s/m", "rad·s/m", "рад·с/м", "рад·с/м", r"\radian\second\per\metre"),
    ("ppm", "ppm", "млн⁻¹", "млн⁻¹", r"\text{ppm}"),
    ("%", "%", "%", "%", r"\percent"),
    ("m/s", "m/s", "м/с", "м/с", r"\metre\per\second"),
    ("m/s^2", "m/s²", "м/с²", "м/с²", r"\metre\per\second\squared"),
    ("m/s**2", "m/s²", "м/с²", "м/с²", r"\metre\per\second\squared"),
    ("m/s**1.5", "m/(s·√s)", "м/(с·√с)", "м/(с·√с)", r"\metre\per\second\tothe{1.5}"),
    ("m/s/sqrt(h)", "m/s/√h", "м/с/√ч", "м/с/√год", r"\metre\per\second\per\hour\tothe{0.5}"),
    ("m/s/sqrt(hr)", "m/s/√h", "м/с/√ч", "м/с/√год", r"\metre\per\second\per\hour\tothe{0.5}"),
    ("m/sec/sqrt(hr)", "m/s/√h", "м/с/√ч", "м/с/√год", r"\metre\per\second\per\hour\tothe{0.5}"),
    ("ft/s/sqrt(h)", "ft/s/√h", "фут/с/√ч", "фут/с/√год", r"\text{ft}\per\second\per\hour\tothe{0.5}"),
    ("fps/sqrt(hr)", "ft/s/√h", "фут/с/√ч", "фут/с/√год", r"\text{ft}\per\second\per\hour\tothe{0.5}"),
    ("ug", "µg", "мкg", "мкg", r"\micro\text{g}"),
    ("μg", "µg", "мкg", "мкg", r"\micro\text{g}"),
    ("mg", "mg", "мg", "мg", r"\milli\text{g}"),
    ("ug/sqrt(Hz)", "µg/√Hz", "мкg/√Гц", "мкg/√Гц", r"\micro\text{g}\per\hertz\tothe{0.5}"),
    ("mg/sqrt(hz)", "mg/√Hz", "мg/√Гц", "мg/√Гц", r"\milli\text{g}\per\hertz\tothe{0.5}"),
    ("m/s^3/sqrt(Hz)", "m/s³/√Hz", "м/с³/√Гц", "м/с³/√Гц", r"\metre\per\second\cubed\per\hertz\tothe{0.5}"),
    ("s", "s", "с", "с", r"\second"),
    ("min", "min", "мин", "хв", r"\minute"),
    ("Hz", "Hz", "Гц", "Гц", r"\hertz"),
    ("deg/rt-hr", "°/√h", "°/√ч", "°/√год", r"\degree\per\hour\tothe{0.5}"),
]
"""Every unit the terms, the bundled specs and datasheets use (and their spellings)."""


@pytest.mark.parametrize(("ascii_unit", "en", "ru", "uk", "tex"), UNITS, ids=[u[0] for u in UNITS])
def test_the_unit_forms(ascii_unit, en, ru, uk, tex):
    assert unit_text(ascii_unit) == en
    assert unit_text(ascii_unit, "ru") == ru
    assert unit_text(ascii_unit, "uk") == uk
    assert siunitx(ascii_unit) == tex


def test_a_unit_keeps_the_structure_it_was_typed_in():
    assert unit_text("deg/h/sqrt(h)") == "°/h/√h"  # not pint's deg/h¹⋅⁵
    assert unit_text("deg*s/m") == "°·s/m"
    assert unit_text("(m/s)^2") == "(m/s)²"
    assert unit_text("s**-1") == "s⁻¹"


def test_a_unit_that_does_not_parse_is_shown_as_written():
    assert unit_text("furlong/fortnight") == "furlong/fortnight"
    assert unit_text("deg/sqrt(h") == "°/√(h"  # unbalanced: the common spellings only
    assert unit_text(None) == "" and unit_text("") == ""


def test_number_and_unit_do_not_break_apart():
    assert quantity("57", "deg") == "57°"
    assert quantity("15", "arcsec") == "15″"
    assert quantity("0.01", "deg/h") == f"0.01{NBSP}°/h"
    assert quantity("70.7", "%") == f"70.7{NBSP}%"
    assert quantity("3", None) == "3"
    assert siunitx_quantity("0.01", "deg/h") == r"\SI{0.01}{\degree\per\hour}"
    assert siunitx_quantity("3", "1") == r"\num{3}"


def test_every_term_unit_is_in_the_table():
    shown = {u[0] for u in UNITS}
    for term in TERMS:
        assert term.display_unit in shown or _parse_or_none(term.display_unit) is not None
        assert _parse_or_none(term.si_unit) is not None


def _units_of(node: object) -> set[str]:
    found: set[str] = set()
    if isinstance(node, dict):
        for key, value in node.items():
            if key in ("unit", "tolerance_unit", "si_unit", "published_unit") and isinstance(value, str):
                found.add(value)
            found |= _units_of(value)
    elif isinstance(node, list):
        for item in node:
            found |= _units_of(item)
    return found


def _display_checked(node: object) -> int:
    """Every ``unit`` has its ``unit_display`` (and ``tolerance_unit`` its own) beside it."""
    count = 0
    if isinstance(node, dict):
        for key in ("unit", "tolerance_unit"):
            if key in node and isinstance(node[key], str | type(None)) and key + "_display" in node:
                assert node[key + "_display"] == (None if node[key] is None else unit_text(node[key]))
                count += 1
            elif key in node and key == "unit":
                pytest.fail(f"a unit without its display form: {node}")
        count += sum(_display_checked(v) for v in node.values())
    elif isinstance(node, list):
        count += sum(_display_checked(v) for v in node)
    return count


@pytest.fixture(scope="module")
def documents(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("units")
    runs = {f"report {p.stem}": ["report", str(p)] for p in sorted((ROOT / "specs").glob("*.yaml"))}
    runs["compare"] = ["compare", str(ROOT / "specs" / "compare-45N.yaml")]
    runs["simulate"] = ["simulate", str(ROOT / "specs" / "cyclone4.yaml"), "--runs", "10", "--no-progress"]
    runs["sweep"] = ["sweep", str(ROOT / "specs" / "cyclone4.yaml"), "--over", "alignment.time",
                     "--from", "1 min", "--to", "10 min", "--steps", "3"]
    runs["datasheet"] = ["report", str(ROOT / "specs" / "compare-45N.yaml"), "--sensors",
                         "catalogue:honeywell-hg9900"]
    docs = {}
    for name, args in runs.items():
        out = tmp / f"{len(docs)}.json"
        assert main([*args, "--format", "json", "-o", str(out)]) in (0, 1), name
        docs[name] = json.loads(out.read_text(encoding="utf-8"))
    return docs


def test_the_documents_carry_the_display_form(documents):
    for name, doc in documents.items():
        assert _display_checked(doc) > 0, name


def test_every_unit_of_the_bundled_files_parses(documents):
    units = set().union(*(_units_of(d) for d in documents.values()))
    for path in (ROOT / "specs" / "datasheets").glob("*.yaml"):
        units |= _units_of(yaml.safe_load(path.read_text(encoding="utf-8")))
    assert {"deg/h", "deg/sqrt(h)", "ug", "m/s^2"} <= units
    assert [u for u in sorted(units) if _parse_or_none(u) is None] == []


ASCII_UNITS = re.compile(r"deg/|sqrt\(|\^2|\w\*\*\d|(?<![\w.])(?:ug|arcsec|arcmin|deg)(?![\w])")


@pytest.mark.parametrize("spec", ["cyclone4", "balanced", "north-finder"])
@pytest.mark.parametrize("fmt", ["md", "html"])
def test_the_reports_write_units_in_unicode(tmp_path, spec, fmt):
    out = tmp_path / f"r.{fmt}"
    assert main(["report", str(ROOT / "specs" / f"{spec}.yaml"), "-o", str(out)]) in (0, 1)
    text = out.read_text(encoding="utf-8")
    text = re.sub(r"`[^`]*`|<code>.*?</code>|<script.*?</script>|<title>.*?</title>", " ", text,
                  flags=re.S)
    data = yaml.safe_load((ROOT / "specs" / f"{spec}.yaml").read_text(encoding="utf-8"))
    for free in (data["name"], data.get("notes")):
        if free:
            text = text.replace(free, " ")
    text = text.replace("Davydov & Dudko (2017), Table 1, column 3", " ")
    assert ASCII_UNITS.findall(text) == []
    assert re.search(r"\d\u00a0(?:°/h|ppm|m/s²|µg)", text)  # values joined to their unit


def test_the_filters(tmp_path):
    md = _environment("md").from_string("{{ 'deg/sqrt(h)'|unit }}|{{ 0.001|g|qty('deg/sqrt(h)') }}|"
                                        "{{ 'deg/h'|siunit }}|{{ 0.01|siqty('deg/h') }}")
    assert md.render(lang="en") == \
        rf"°/√h|0.001{NBSP}°/√h|\degree\per\hour|\SI{{0.01}}{{\degree\per\hour}}"
    assert md.render(lang="ru").startswith(f"°/√ч|0,001{NBSP}°/√ч|")
    tex = _environment("tex").from_string(r"{{ 0.01|siqty('deg/h') }} {{ 'm/s^2'|siunit }}")
    assert tex.render(lang="ru") == r"\SI{0.01}{\degree\per\hour} \metre\per\second\squared"


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed")
@pytest.mark.parametrize("options", ["", r"\sisetup{per-mode=symbol}"])
def test_every_siunitx_form_compiles(tmp_path, options):
    rows = "\n".join(rf"{siunitx_quantity('0.5', u[0])}\par" for u in UNITS)
    (tmp_path / "units.tex").write_text(
        "\\documentclass{article}\n\\usepackage[T1]{fontenc}\n\\usepackage{siunitx}\n"
        f"{options}\n\\begin{{document}}\n{rows}\n\\end{{document}}\n", encoding="utf-8")
    proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "units.tex"],
                          cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    log = (tmp_path / "units.log").read_text(encoding="utf-8", errors="replace")
    assert "siunitx Warning" not in log and "siunitx Error" not in log
