"""The report layer: every format, languages, safety, atomic output, user templates."""

import contextlib
import csv
import io
import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT
from test_spec import FULL, write

import gyroreq
from gyroreq.cli import main
from gyroreq.number_format import format_number
from gyroreq.terms import CORE_TERM_IDS

HOSTILE = "<script>alert(1)</script> & 100% of_x {y} #1 $z ~ ^"


def report(tmp_path, spec_path, *args):
    out = tmp_path / "out"
    code = main(["report", str(spec_path), "-o", str(out), *args])
    return code, out.read_text(encoding="utf-8")


@pytest.mark.parametrize(("suffix", "probe"), [(".md", "| ***Laser gyros (LG)***"),
                                               (".html", "<!DOCTYPE html>"),
                                               (".tex", r"\begin{tabular}"),
                                               (".csv", "id,group,name"),
                                               (".json", '"operating_point"')])
def test_output_suffix_selects_the_format(tmp_path, cyclone4_path, suffix, probe):
    target = tmp_path / f"report{suffix}"
    main(["report", str(cyclone4_path), "-o", str(target)])
    assert probe in target.read_text(encoding="utf-8")


def test_csv_has_one_row_per_term_with_the_json_columns(tmp_path, cyclone4_path, capsys):
    main(["report", str(cyclone4_path), "--format", "csv"])
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    main(["report", str(cyclone4_path), "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    assert [r["id"] for r in rows] == list(CORE_TERM_IDS)
    flat = {f"{k}.{sub}" if isinstance(v, dict) else k: v
            for k, v in doc["terms"][0].items() for sub in (v if isinstance(v, dict) else [None])}
    assert set(flat) <= set(rows[0])
    assert float(rows[0]["azimuth_error_arcmin"]) == pytest.approx(doc["terms"][0]["azimuth_error_arcmin"])
    assert rows[0]["unit"] == "deg/h" and rows[0]["si_unit"] == "rad/s"


def test_csv_flattens_the_published_values_into_columns(cyclone4_path, capsys):
    # the paper's Table 1 (spec `reference`): one column per field, never a dict repr
    main(["report", str(cyclone4_path), "--format", "csv"])
    text = capsys.readouterr().out
    rows = list(csv.DictReader(io.StringIO(text)))
    assert "{" not in text and "published" not in rows[0]
    assert [k for k in rows[0] if k.startswith("published.")] == [
        "published.text", "published.unit", "published.arcmin", "published.upper_bound",
        "published.tolerance_arcmin", "published.model_in_unit", "published.reproduced",
        "published.unit_display"]  # the unit's display form (Unicode) was added after the rest
    assert sum(r["published.reproduced"] == "True" for r in rows) == 7
    by_id = {r["id"]: r for r in rows}
    first = by_id["gyro.bias_repeatability"]
    assert first["published.text"] == "4.2 arcmin"
    assert float(first["published.arcmin"]) == pytest.approx(4.2)
    assert float(first["published.model_in_unit"]) == pytest.approx(4.1965, abs=1e-4)
    assert by_id["gyro.scale_factor"]["published.reproduced"] == "False"
    # a term the paper does not publish: empty cells
    assert by_id["accel.quantization"]["published.text"] == ""


def test_html_is_self_contained_with_its_svg_plots(tmp_path, cyclone4_path):
    _, html = report(tmp_path, cyclone4_path, "--format", "html")
    # contributions, cumulative-RSS waterfall, ΔA(T), ΔA(φ), tolerance/value ratios (the
    # paper's form has no procedures: no ΔA against dwell)
    assert html.count("<svg") == 5
    for key in ("contributions", "waterfall", "time", "latitude", "ratios"):
        assert f'id="plot-{key}"' in html
    assert len(re.findall(r'<tr class="term', html)) == 11
    # no request to any other host: no external src/href, no @import, no url(http…)
    assert not re.search(r'(src|href)\s*=\s*"(https?:)?//', html)
    assert "@import" not in html and "url(http" not in html


def test_html_escapes_hostile_names(tmp_path):
    spec = write(tmp_path, {**FULL, "name": HOSTILE, "notes": HOSTILE})
    _, html = report(tmp_path, spec, "--format", "html")
    assert "<script>" not in html
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in html


def test_markdown_and_json_do_not_import_matplotlib_or_cvxpy(cyclone4_path, tmp_path):
    for fmt in ("md", "json", "csv"):
        out_file = str(tmp_path / f"report.{fmt}")
        code = ("import sys; from gyroreq.cli import main\n"
                f"main(['report', {str(cyclone4_path)!r}, '--format', '{fmt}', '-o', {out_file!r}])\n"
                "print(','.join(m for m in ('matplotlib', 'cvxpy') if m in sys.modules))")
        proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
        assert proc.stdout.strip() == "", (fmt, proc.stdout, proc.stderr)


@pytest.mark.parametrize(("lang", "probes"), [
    ("en", ["Laser gyros (LG)", "run-to-run bias", "pulse value"]),
    ("ru", ["Лазерные гироскопы (ЛГ)", "невоспроизводимость нуля", "цена импульса",
            "смещение нуля в запуске"]),
    ("uk", ["Лазерні гіроскопи (ЛГ)", "невідтворюваність нуля", "ціна імпульсу"]),
])
@pytest.mark.parametrize("fmt", ["md", "html", "tex"])
def test_languages_render(tmp_path, cyclone4_path, lang, probes, fmt):
    _, text = report(tmp_path, cyclone4_path, "--format", fmt, "--lang", lang)
    for probe in probes:
        assert probe in text, (lang, fmt, probe)


def test_tex_escapes_specials(tmp_path):
    spec = write(tmp_path, {**FULL, "name": HOSTILE})
    _, tex = report(tmp_path, spec, "--format", "tex", "--standalone")
    assert r"100\% of\_x \{y\} \#1 \$z" in tex
    assert r"\textless{}script\textgreater{}" in tex


def test_tex_fragment_is_a_booktabs_table(tmp_path, cyclone4_path):
    _, tex = report(tmp_path, cyclone4_path, "--format", "tex")
    assert r"\toprule" in tex and r"\midrule" in tex and r"\bottomrule" in tex
    assert r"\documentclass" not in tex
    assert len(re.findall(r"\\texttt\{gyro\.|\\texttt\{accel\.", tex)) == 11


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed")
@pytest.mark.parametrize("lang", ["en", "ru", "uk"])
def test_standalone_tex_compiles(tmp_path, lang):
    spec = write(tmp_path, {**FULL, "name": HOSTILE, "notes": HOSTILE})
    target = tmp_path / "report.tex"
    main(["report", str(spec), "-o", str(target), "--standalone", "--lang", lang])
    proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", target.name],
                          cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert (tmp_path / "report.pdf").stat().st_size > 1000


def test_failing_render_leaves_no_partial_file(tmp_path, cyclone4_path):
    template = tmp_path / "mine.md.j2"
    template.write_text("partial {{ doc.name }}\n{{ doc.no_such_key }}\n")
    target = tmp_path / "report.md"
    target.write_text("old report\n")
    assert main(["report", str(cyclone4_path), "--template", str(template), "-o", str(target)]) == 2
    assert target.read_text() == "old report\n"
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".report")] == []


def test_user_template_renders_with_documented_variables(tmp_path, cyclone4_path):
    template = tmp_path / "mine.md.j2"
    template.write_text("{{ doc.name }}|{{ doc.terms|length }}|{{ tr('gyros') }}|"
                        "{{ term_name('gyro.quantization') }}|{{ doc.total.rss_arcmin|num }}|{{ lang }}\n")
    _, text = report(tmp_path, cyclone4_path, "--template", str(template), "--lang", "ru")
    # under --lang ru the num filter writes a decimal comma (GOST 8.417), as the bundled templates do
    assert text.strip() == ("Cyclone-4 SINS alignment (paper, Table 1)|11|Лазерные гироскопы (ЛГ)|"
                            "цена импульса|4,99|ru")


def test_user_template_is_sandboxed(tmp_path, cyclone4_path, capsys):
    template = tmp_path / "evil.md.j2"
    template.write_text("{{ ''.__class__.__mro__[1].__subclasses__() }}\n")
    assert main(["report", str(cyclone4_path), "--template", str(template)]) == 2
    err = capsys.readouterr().err
    assert str(template) in err and len(err.strip().splitlines()) == 1


def test_user_template_syntax_error_names_the_line(tmp_path, cyclone4_path, capsys):
    template = tmp_path / "bad.md.j2"
    template.write_text("ok\n{% for x in %}\n")
    assert main(["report", str(cyclone4_path), "--template", str(template)]) == 2
    assert f"{template}:2:" in capsys.readouterr().err


def test_templates_ship_in_the_wheel(tmp_path):
    pytest.importorskip("hatchling")
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                           "-q", "-w", str(tmp_path), str(ROOT)], capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.skip(f"cannot build a wheel here: {proc.stderr[-300:]}")
    import zipfile

    wheel = next(Path(tmp_path).glob("gyroreq-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    for name in ("report.md.j2", "report.html.j2", "report.tex.j2"):
        assert f"gyroreq/templates/{name}" in names
    assert "gyroreq/inputs/units.txt" in names
    # the catalogue and the example specs, so that catalogue:* and `gyroreq example` work
    # after a plain pip install
    for name in ("specs/cyclone4.yaml", "specs/compare-45N.yaml", "specs/datasheets/honeywell-hg9900.yaml"):
        assert f"gyroreq/{name}" in names


@pytest.mark.parametrize("fmt", ["md", "html", "tex"])
def test_report_from_another_directory(tmp_path, cyclone4_path, fmt):
    """Run as an installed program from a folder that is not the source tree: templates are found."""
    target = tmp_path / f"report.{fmt}"
    proc = subprocess.run([sys.executable, "-m", "gyroreq", "report", str(cyclone4_path), "-o", str(target)],
                          cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120)
    assert proc.returncode == 1, proc.stderr  # the paper's sensors miss 3′
    probe = r"gyro.bias\_repeatability" if fmt == "tex" else "gyro.bias_repeatability"
    assert probe in target.read_text(encoding="utf-8")


def test_html_and_tex_carry_the_allocation_and_readiness(tmp_path):
    spec = ROOT / "specs" / "allocation.yaml"
    html = tmp_path / "a.html"
    tex = tmp_path / "a.tex"
    for target in (html, tex):
        assert main(["report", str(spec), "--solve-for", "alignment.time", "--standalone",
                     "-o", str(target)]) == 0
    budget = gyroreq.budget(spec)
    # Readiness worked out here: ΔA²(T) = bias² + rw²·T0/T + quant²·(T0/T)² = target², a quadratic in T0/T.
    t0 = budget.attrs["operating_point"]["alignment_time_s"]
    errors = budget["azimuth_error_arcmin"] ** 2
    noise_rw, quant = errors["gyro.random_walk"], errors[["gyro.quantization", "accel.quantization"]].sum()
    bias = errors.sum() - noise_rw - quant
    u = (-noise_rw + math.sqrt(noise_rw**2 + 4 * quant * (3.0**2 - bias))) / (2 * quant)
    readiness = f"{float(format_number(t0 / u, 4)):g}"  # the shortest T meeting 3′ (shown to 4 digits)
    allocation = json.loads(_report_json(spec))
    base_total = format_number(math.hypot(*[t["contribution_arcmin"] for t in allocation["terms"]]))
    page = html.read_text(encoding="utf-8")
    assert 'class="allocation-summary"' in page and "clarabel" in page
    assert page.count("(held)") == 1 and page.count("(ceiling)") == 1
    assert 'id="scenarios"' in page and ">binding<" in page
    assert 'id="readiness"' in page and readiness in page
    assert f'<td class="num allocation-total">{base_total}</td>' in page  # base scenario at the tolerances
    text = tex.read_text(encoding="utf-8")
    assert "Single-term tolerance" in text and "(ceiling)" in text and readiness in text
    assert "(binding)" in text


def _report_json(spec) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        main(["report", str(spec), "--format", "json"])
    return out.getvalue()


# en: letter, no longer "auto": the @page size follows --paper, whose default is letter for en
# and A4 for ru/uk (tests/test_latex_complete.py checks --paper itself)
@pytest.mark.parametrize(("lang", "size"), [("en", "letter"), ("ru", "A4")])
def test_html_has_a_print_stylesheet(tmp_path, cyclone4_path, lang, size):
    _, html = report(tmp_path, cyclone4_path, "--format", "html", "--lang", lang)
    assert f"@page {{ size: {size}; margin: 15mm; }}" in html
    print_css = html[html.index("@media print"):]
    for rule in ("thead { display: table-header-group; }", "tr.total { break-before: avoid; }",
                 "white-space: nowrap", "tr.overspecified td { background: none !important;"):
        assert rule in print_css, rule


def test_markdown_names_cannot_shift_table_cells(tmp_path):
    """A '|' or a line break in a name or a vendor stays inside its cell."""
    from conftest import datasheet_with

    path = datasheet_with(tmp_path, vendor="Evil | Vendor", model="X\nY")
    out = tmp_path / "c.md"
    main(["compare", str(ROOT / "specs" / "balanced.yaml"), str(path), "-o", str(out)])
    lines = out.read_text(encoding="utf-8").splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("| # |"))
    cells = lines[header].count(" | ")
    row = next(line for line in lines[header + 2:] if "Evil" in line)
    assert "Evil \\| Vendor X Y" in row
    assert row.replace("\\|", "").count(" | ") == cells
