"""``--format tex --standalone`` compiles whatever a name holds, in every ``--lang``.

Root causes, each with its regression test:

* the preamble loaded Cyrillic fonts (T2A) for ``--lang ru/uk`` only, so a Cyrillic name
  under ``--lang en`` (and any Cyrillic in ``simulate``) stopped pdfLaTeX ("Unicode character
  Г not set up"); and its fonts were bitmaps, the PDF's text not searchable;
* the escape filter passed line breaks through (a blank line is a ``\\par``: it breaks a
  table cell or a heading) and any character no font has (CJK, emoji, Hebrew, Greek
  capitals, combining accents).
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import datasheet_with
from test_spec import FULL, write

from gyroreq.cli import main
from gyroreq.report.render import latex_escape, tex_scripts

SPECIALS = "100% & #1_{x}^~\\$"

NAMES = [  # (id, name, --lang, texts the PDF's text layer must hold)
    ("cyrillic-under-en", "Гироскоп Ёжик", "en", ["Гироскоп Ёжик"]),
    ("ukrainian-under-ru", "Гіроскоп їжак Ґ", "ru", ["Гіроскоп їжак Ґ"]),
    ("greek-under-uk", "Γυροσκόπιο ΑΒΓ Gyro", "uk", ["Gyro"]),
    ("cjk", "陀螺仪 Gyro", "en", ["Gyro", "U+9640"]),
    ("emoji", "Gyro 😀 ok", "ru", ["Gyro U+1F600 ok"]),
    ("hebrew-rtl", "ג'ירו Gyro", "uk", ["Gyro"]),
    ("combining-accents", "Cafe\u0301 Ре\u0301зус", "en", ["Café Резус"]),
    ("blank-lines", "alpha\n\nbeta\r\n\tgamma", "ru", ["alpha beta gamma"]),
    ("tex-specials", SPECIALS, "uk", [SPECIALS]),
]

needs_pdflatex = pytest.mark.skipif(shutil.which("pdflatex") is None,
                                    reason="pdflatex not installed")


def compile_tex(target: Path) -> str:
    """pdfLaTeX the file in its folder: asserts success; the PDF's text (whitespace
    collapsed), or "" when pdftotext is not installed."""
    proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", target.name],
                          cwd=target.parent, capture_output=True, text=True, errors="replace",
                          timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:]
    pdf = target.with_suffix(".pdf")
    if shutil.which("pdftotext") is None:
        return ""
    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True,
                          check=True, timeout=60).stdout
    return " ".join(text.split())


def test_tex_escape_leaves_no_line_break_and_no_unknown_character():
    """Before: ``a\\n\\nb`` stayed a paragraph break, 😀 and Α (capital alpha) stayed raw,
    ``ά`` became ``$\\tonos$``. After: spaces, code points, letters pdfLaTeX knows."""
    assert latex_escape("a\n\nb\r\n\tc\x00\u2028d") == "a  b   c  d"
    assert latex_escape("😀 中") == r"\texttt{U+1F600} \texttt{U+4E2D}"
    assert latex_escape("ΑΓά ο") == r"A$\Gamma\alpha$ o"
    assert latex_escape("e\u0301 q\u0303 \u200b") == r"é \~{q} "
    assert latex_escape(SPECIALS) == (r"100\% \& \#1\_\{x\}\textasciicircum{}\textasciitilde{}"
                                      r"\textbackslash{}\$")
    assert tex_scripts({"a": ["x", {"b": "Ж"}]}) == {"cyrillic"} and not tex_scripts({"a": "é"})


@needs_pdflatex
@pytest.mark.parametrize(("name", "lang", "texts"), [n[1:] for n in NAMES],
                         ids=[n[0] for n in NAMES])
def test_standalone_report_compiles_with_any_name_in_any_language(tmp_path, name, lang, texts):
    """Before: a Cyrillic name under --lang en, a blank line, CJK or an emoji stopped
    pdfLaTeX. After: it compiles, and the PDF's text holds the name's Latin and Cyrillic."""
    spec = write(tmp_path, {**FULL, "name": name, "notes": name})
    target = tmp_path / "report.tex"
    assert main(["report", str(spec), "--format", "tex", "--standalone", "--lang", lang,
                 "-o", str(target)]) in (0, 1)
    text = compile_tex(target)
    for wanted in texts if text else []:
        assert wanted in text, text[:600]


@needs_pdflatex
@pytest.mark.parametrize("lang", ["en", "uk"])
def test_standalone_compare_compiles_with_hostile_vendor_and_model(tmp_path, capsys, lang):
    """A datasheet's vendor, model, title and URL with LaTeX's specials, Cyrillic, an emoji
    and a blank line: the comparison compiles, the vendor and model are in its text."""
    sheet = datasheet_with(tmp_path, vendor=SPECIALS, model="Гироскоп 😀\n\nМ2", source={
        "title": "Sheet % #1 & {x}", "url": "https://example.com/a_b%20c#x&y=~z", "revision": "1",
        "date": "2024"})
    target = tmp_path / "compare.tex"
    assert main(["compare", str(write(tmp_path, {**FULL, "name": "Сравнение"})), str(sheet),
                 "--standalone", "--lang", lang, "-o", str(target)]) in (0, 1)
    capsys.readouterr()
    text = compile_tex(target)
    if text:
        assert "Сравнение" in text and f"{SPECIALS} Гироскоп U+1F600 М2" in text


@needs_pdflatex
def test_standalone_simulate_compiles_with_a_cyrillic_name(tmp_path):
    """Before: simulate.tex.j2 loaded T1 only: a Cyrillic name (or --lang ru's wording)
    stopped pdfLaTeX. After: it uses the shared preamble."""
    spec = write(tmp_path, {**FULL, "name": f"Гіроскоп {SPECIALS} 😀\n\nx"})
    target = tmp_path / "sim.tex"
    assert main(["simulate", str(spec), "--runs", "20", "--no-progress", "--standalone",
                 "--lang", "ru", "-o", str(target)]) in (0, 1)
    text = compile_tex(target)
    if text:
        assert f"Гіроскоп {SPECIALS} U+1F600 x" in text
