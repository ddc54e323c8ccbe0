"""The LaTeX report carries everything the Markdown one does, with its figures, on A4 or letter.

* parity: for each bundled spec (and ``--solve-for alignment.time``, ``alignment.positions``,
  a failed allocation), every section heading of the Markdown report (found in its output
  and mapped back to the translator's keys) is in the standalone ``.tex``, which compiles;
* ``-o FOLDER/`` and ``-o FILE.zip``: ``report.tex`` and its figures as PDF
  (``figures/*.pdf``) included by ``\\includegraphics``; both compile; written atomically;
* ``pdffonts``: every font of the compiled PDFs is embedded and none is Type 3 (Latin Modern
  and cm-super Type 1, the figures' DejaVu Sans as TrueType);
* ``--paper a4|letter`` (A4 by default for ru/uk): the page size (``pdfinfo``) and the
  HTML print stylesheet; an unknown size is a usage error (exit 2, one line).

The compiled A4 ru and letter en reports, and their ``pdffonts`` output, are kept in
``test-artifacts/`` (report-ru-a4.pdf/.txt, report-en-letter.pdf/.txt).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest
from conftest import ROOT

from gyroreq.cli import main
from gyroreq.report import output
from gyroreq.report.i18n import _MESSAGES, Translator
from gyroreq.report.render import latex_escape

ARTIFACTS = ROOT / "test-artifacts"
SPECS = sorted((ROOT / "specs").glob("*.yaml"))
A4_PT, LETTER_PT = (595, 842), (612, 792)

needs_pdflatex = pytest.mark.skipif(shutil.which("pdflatex") is None,
                                    reason="pdflatex not installed (see .ci/system-packages)")
needs_poppler = pytest.mark.skipif(shutil.which("pdffonts") is None or shutil.which("pdfinfo") is None,
                                   reason="poppler-utils (pdffonts, pdfinfo) not installed")


def compile_tex(target: Path) -> Path:
    """pdfLaTeX ``target`` in its folder (again only if LaTeX asks for it: longtable widths);
    asserts success; the PDF."""
    for _ in range(2):
        proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", target.name],
                              cwd=target.parent, capture_output=True, text=True, errors="replace",
                              timeout=120)
        assert proc.returncode == 0, proc.stdout[-3000:]
        log = target.with_suffix(".log").read_text(encoding="latin-1")
        if "Rerun LaTeX" not in log and "Table widths have changed" not in log:
            break
    assert "Font Warning: Font shape `T2A" not in log, "Cyrillic in a default shape (no bold, italic)"
    return target.with_suffix(".pdf")


def pdffonts(pdf: Path) -> tuple[str, list[dict[str, str]]]:
    """``pdffonts`` output and its rows (name, type, emb) — the type may have a space."""
    out = subprocess.run(["pdffonts", str(pdf)], capture_output=True, text=True, check=True,
                         timeout=60).stdout
    lines = out.splitlines()
    header, rule = lines[0], lines[1]
    spans = [(m.start(), m.end()) for m in re.finditer(r"-+", rule)]
    names = ["name", "type", "encoding", "emb", "sub", "uni", "object", "id"]
    rows = [{n: line[a:b + 1].strip() for n, (a, b) in zip(names, spans, strict=False)}
            for line in lines[2:] if line.strip()]
    assert header.startswith("name") and rows, out
    return out, rows


def assert_vector_fonts(pdf: Path) -> str:
    out, rows = pdffonts(pdf)
    for row in rows:
        assert "Type 3" not in row["type"], out
        assert row["emb"] == "yes", out
    return out


def page_size(pdf: Path) -> tuple[int, int]:
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True).stdout
    w, h = re.search(r"^Page size:\s+([\d.]+) x ([\d.]+) pts", info, re.M).groups()
    return round(float(w)), round(float(h))


def run(capsys, *argv: str) -> tuple[int, str]:
    code = main(list(argv))
    return code, capsys.readouterr().out


def heading_keys(md: str, tr: Translator, *, strict: bool = True) -> set[str]:
    """The translator keys of the Markdown report's section headings: its ``##`` headings,
    bold run-in headings (``**Requirement.**``) and lead-in lines (``Balanced tolerances per
    procedure:``). ``strict``: asserts that each heading is one of the translator's texts
    (else those that are not, a candidate's name, are left out)."""
    headings = re.findall(r"^\*\*([^*\n]+?)[.:]?\*\*", md, re.M)
    headings += re.findall(r"^##+ (.+)$", md, re.M)
    headings += [line[:-1] for line in md.splitlines()
                 if line.endswith(":") and not line.startswith(("-", "|", "*", "_"))]
    texts: dict[str, set[str]] = {}
    for key, text in _MESSAGES["en"].items():
        if "{" not in text:
            texts.setdefault(tr(key).rstrip(".:"), set()).add(key)
    keys: set[str] = set()
    for heading in headings:
        assert heading in texts or not strict, f"the Markdown heading {heading!r} is no translator text"
        keys |= texts.get(heading, set())
    return keys


CASES = [(spec.stem, spec, ()) for spec in SPECS] + [
    ("allocation-readiness", ROOT / "specs" / "allocation.yaml", ("--solve-for", "alignment.time")),
    ("north-finder-procedures", ROOT / "specs" / "north-finder.yaml",
     ("--solve-for", "alignment.positions")),
]


@needs_pdflatex
@pytest.mark.parametrize(("name", "spec", "extra"), CASES, ids=[c[0] for c in CASES])
def test_tex_has_every_markdown_section_and_compiles(tmp_path, capsys, name, spec, extra):
    lang = "uk" if "procedures" in name else "ru" if "readiness" in name else "en"
    tr = Translator(lang)
    _, md = run(capsys, "report", str(spec), "--lang", lang, *extra)
    target = tmp_path / f"{name}.tex"
    main(["report", str(spec), "--lang", lang, "--format", "tex", "--standalone", "-o", str(target),
          *extra])
    tex = target.read_text(encoding="utf-8")
    keys = heading_keys(md, tr)
    assert {"operating_point", "conventions", "requirement"} <= keys
    for key in sorted(keys):
        assert latex_escape(tr(key)).rstrip(".") in tex, key
    if "readiness" in name:
        assert "readiness" in keys
    if "procedures" in name:
        assert {"procedures", "procedure_tolerances"} <= keys
    _, text = run(capsys, "report", str(spec), "--format", "json", *extra)
    doc = json.loads(text)
    published = [t["published"]["text"] for t in doc["terms"] if t.get("published")]
    assert ("reference_title" in keys) == bool(published)
    for value in published:  # the published values' table: each row's printed value
        assert latex_escape(value) in tex, value
    for remark in [*doc["remarks"], *doc["warnings"]]:
        assert latex_escape(remark) in tex, remark
    assert r"\begin{longtable}" in tex and r"\toprule" in tex and r"\includegraphics" not in tex
    compile_tex(target)


@needs_pdflatex
def test_a_failed_allocation_is_said_in_tex_as_in_markdown(tmp_path, capsys, monkeypatch):
    import gyroreq.solve.allocate as allocate

    def fail(*args, **kwargs):
        raise allocate.SolverError("Clarabel returned status 'solver_error'")

    monkeypatch.setattr(allocate, "solve_clarabel_raw", fail)
    monkeypatch.setattr(allocate, "allocate_exact", fail)
    spec = ROOT / "specs" / "balanced.yaml"
    code, md = run(capsys, "report", str(spec))
    assert code == 4
    target = tmp_path / "failed.tex"
    assert main(["report", str(spec), "--format", "tex", "--standalone", "-o", str(target)]) == 4
    tex = target.read_text(encoding="utf-8")
    tr = Translator("en")
    keys = heading_keys(md, tr)
    assert "allocation_failed" in keys and "allocation" not in keys
    for key in keys:
        assert latex_escape(tr(key)).rstrip(".") in tex, key
    assert "solver\\_error" in tex
    compile_tex(target)


@needs_pdflatex
def test_compare_tex_has_every_markdown_section_and_compiles(tmp_path, capsys):
    """The comparison too: the ranking, the procedures' table, each candidate's sources and
    notes, the warnings."""
    args = ["compare", str(ROOT / "specs" / "compare-45N.yaml"), "--procedures", "1,2", "--lang", "ru"]
    tr = Translator("ru")
    _, md = run(capsys, *args)
    target = tmp_path / "compare.tex"
    main([*args, "--format", "tex", "--standalone", "-o", str(target)])
    capsys.readouterr()
    tex = target.read_text(encoding="utf-8")
    keys = heading_keys(md, tr, strict=False)
    assert {"ranking", "procedures_compare", "sources", "requirement", "notes"} <= keys
    for key in sorted(keys):
        assert latex_escape(tr(key)).rstrip(".") in tex, key
    compile_tex(target)


def bundle_figures(tex: str) -> list[str]:
    return re.findall(r"\\includegraphics\[[^]]*\]\{(figures/[\w-]+\.pdf)\}", tex)


@needs_pdflatex
@needs_poppler
def test_folder_bundle_ru_a4_compiles_with_vector_fonts(tmp_path):
    """The A4 ru report of specs/balanced.yaml as a folder: report.tex and its figures; the
    compiled PDF (kept: test-artifacts/report-ru-a4.pdf and its pdffonts output, .txt)."""
    out = tmp_path / "bundle"
    assert main(["report", str(ROOT / "specs" / "balanced.yaml"), "--format", "tex", "--lang", "ru",
                 "--paper", "a4", "-o", f"{out}/"]) == 0
    files = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    drawn = ("contributions", "time", "latitude", "procedures", "waterfall", "ratios")  # as shown
    assert files == sorted([*(f"figures/{n}.pdf" for n in drawn), "report.tex"])
    tex = (out / "report.tex").read_text(encoding="utf-8")
    assert bundle_figures(tex) == [f"figures/{n}.pdf" for n in drawn]
    tr = Translator("ru")
    for caption in ("plot_contributions", "plot_waterfall", "plot_ratios"):
        assert latex_escape(tr(caption)) in tex
    assert r"\usepackage{graphicx}" in tex and "a4paper" in tex and r"\begin{figure}" in tex
    for figure in files[:-1]:
        assert (out / figure).read_bytes().startswith(b"%PDF")
    pdf = compile_tex(out / "report.tex")
    assert page_size(pdf) == A4_PT
    fonts = assert_vector_fonts(pdf)
    assert "LMRoman" in fonts and "SFRM" in fonts and "DejaVuSans" in fonts  # Latin, Cyrillic, plots
    ARTIFACTS.mkdir(exist_ok=True)
    shutil.copy(pdf, ARTIFACTS / "report-ru-a4.pdf")
    (ARTIFACTS / "report-ru-a4.txt").write_text(fonts, encoding="utf-8")


@needs_pdflatex
@needs_poppler
def test_zip_bundle_en_letter_compiles_with_vector_fonts(tmp_path):
    """The en letter report of specs/north-finder.yaml (procedures) as a .zip, unzipped and
    compiled (kept: test-artifacts/report-en-letter.pdf and .txt)."""
    archive = tmp_path / "report.zip"
    assert main(["report", str(ROOT / "specs" / "north-finder.yaml"), "--format", "tex",
                 "--solve-for", "alignment.positions", "--reproducible", "-o", str(archive)]) == 0
    with zipfile.ZipFile(archive) as zf:
        names = zf.namelist()
        assert names[0] == "report.tex" and sorted(names[1:]) == sorted(
            f"figures/{n}.pdf" for n in ("contributions", "waterfall", "ratios", "time",
                                         "latitude", "procedures"))
        assert {i.date_time for i in zf.infolist()} == {(1980, 1, 1, 0, 0, 0)}  # --reproducible
        zf.extractall(tmp_path / "unzipped")
    tex = tmp_path / "unzipped" / "report.tex"
    assert "letterpaper" in tex.read_text(encoding="utf-8")
    pdf = compile_tex(tex)
    assert page_size(pdf) == LETTER_PT
    fonts = assert_vector_fonts(pdf)
    ARTIFACTS.mkdir(exist_ok=True)
    shutil.copy(pdf, ARTIFACTS / "report-en-letter.pdf")
    (ARTIFACTS / "report-en-letter.txt").write_text(fonts, encoding="utf-8")


def test_every_figure_draws_from_a_document_with_curves():
    """The bundle's CLI documents carry no curves (so no ΔA(T), ΔA(φ) figures); a document
    that has them (the HTML report's) gets all six, each a PDF with TrueType fonts."""
    from gyroreq.analyses.reporting import build_report
    from gyroreq.inputs.spec import load_spec
    from gyroreq.report.pdf_figures import BUDGET_FIGURES, pdf_figures

    doc = build_report(load_spec(ROOT / "specs" / "north-finder.yaml"), with_curves=True).document
    figures = pdf_figures(doc, "uk")
    assert list(figures) == list(BUDGET_FIGURES)
    for data in figures.values():
        assert data.startswith(b"%PDF") and b"/FontType 3" not in data and b"/Type3" not in data


def test_existing_folder_is_replaced_atomically_and_foreign_files_are_kept(tmp_path, capsys,
                                                                           monkeypatch):
    spec = str(ROOT / "specs" / "balanced.yaml")
    out = tmp_path / "existing"
    out.mkdir()
    assert main(["report", spec, "--format", "tex", "-o", str(out)]) == 0  # an existing, empty one
    assert (out / "report.tex").is_file() and (out / "figures" / "contributions.pdf").is_file()
    (out / "report.pdf").write_bytes(b"%PDF compiled before")  # what pdfLaTeX made of it
    before = (out / "report.tex").read_text(encoding="utf-8")

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    with monkeypatch.context() as m:  # Ctrl-C while the new folder takes the old one's place
        m.setattr(output, "_exchange", interrupted)
        assert main(["report", spec, "--format", "tex", "--lang", "ru", "-o", str(out)]) != 0
    assert (out / "report.tex").read_text(encoding="utf-8") == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["existing"]  # no temporary folder left
    capsys.readouterr()

    assert main(["report", spec, "--format", "tex", "--lang", "ru", "-o", str(out)]) == 0
    assert "russian" in (out / "report.tex").read_text(encoding="utf-8")
    assert not (out / "report.pdf").exists() and sorted(p.name for p in tmp_path.iterdir()) == [
        "existing"]

    (out / "mine.txt").write_text("keep me")
    assert main(["report", spec, "--format", "tex", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "mine.txt" in err[0] and "--output" in err[0]
    assert (out / "mine.txt").read_text() == "keep me"


def test_failed_zip_leaves_nothing(tmp_path, capsys, monkeypatch):
    """The disk fills while the archive is written (the archive is made in memory and written
    by the one writer, whose fsync reports it)."""
    archive = tmp_path / "r.zip"

    def broken(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(output.os, "fsync", broken)
    assert main(["report", str(ROOT / "specs" / "balanced.yaml"), "--format", "tex",
                 "-o", str(archive)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "No space left" in err[0]
    assert list(tmp_path.iterdir()) == []


def test_a_tex_file_or_stdout_stays_one_file_without_figures(tmp_path, capsys):
    spec = str(ROOT / "specs" / "balanced.yaml")
    target = tmp_path / "report.tex"
    assert main(["report", spec, "--standalone", "-o", str(target)]) == 0
    assert list(tmp_path.iterdir()) == [target]
    _, stdout = run(capsys, "report", spec, "--format", "tex", "--standalone")
    for tex in (target.read_text(encoding="utf-8"), stdout):
        assert r"\includegraphics" not in tex and "graphicx" not in tex and "figures/" not in tex


@pytest.mark.parametrize(("args", "latex", "css"), [
    (("--lang", "ru"), "a4paper", "size: A4;"),
    (("--lang", "uk"), "a4paper", "size: A4;"),
    (("--lang", "en"), "letterpaper", "size: letter;"),
    (("--lang", "ru", "--paper", "letter"), "letterpaper", "size: letter;"),
    (("--lang", "en", "--paper", "a4"), "a4paper", "size: A4;"),
])
def test_paper_sets_the_latex_page_and_the_print_stylesheet(capsys, args, latex, css):
    spec = str(ROOT / "specs" / "cyclone4.yaml")
    _, tex = run(capsys, "report", spec, "--format", "tex", "--standalone", *args)
    _, html = run(capsys, "report", spec, "--format", "html", *args)
    assert f"\\documentclass[10pt,{latex}]" in tex and f"\\usepackage[{latex},margin=2cm]" in tex
    assert f"@page {{ {css} margin: 15mm; }}" in html


@pytest.mark.parametrize("command", [["report"], ["compare"], ["simulate", "--runs", "10"]])
def test_unknown_paper_size_is_exit_2_one_line(capsys, command):
    with pytest.raises(SystemExit) as exit_:
        main([*command, str(ROOT / "specs" / "balanced.yaml"), "--paper", "a3"])
    assert exit_.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--paper" in err[0] and "'a3'" in err[0]


@pytest.mark.parametrize("target", ["report.zip", "out/"])
def test_a_zip_or_folder_target_is_a_latex_bundle_with_the_curve_figures(tmp_path, target):
    """-o x.zip or -o folder/ needs no --format: it is the LaTeX bundle, and the report
    computes the curves its figures draw (ΔA against T, latitude and dwell)."""
    out = tmp_path / target
    name = str(out) + ("/" if target.endswith("/") else "")  # a Path drops the trailing '/'
    assert main(["report", str(ROOT / "specs" / "balanced.yaml"), "-o", name]) == 0
    if target.endswith(".zip"):
        names = set(zipfile.ZipFile(out).namelist())
    else:
        names = {str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()}
    assert "report.tex" in names
    assert {f"figures/{n}.pdf" for n in ("contributions", "time", "latitude", "procedures")} <= names


def test_units_are_typeset_by_siunitx_and_labels_follow_the_technology(capsys):
    """LaTeX writes quantities as \\SI{value}{units} (siunitx, decimal comma for ru/uk) and
    names the sensor groups by their technology, as Markdown and HTML do."""
    assert main(["report", str(ROOT / "specs" / "cyclone4.yaml"), "--format", "tex",
                 "--standalone"]) == 1
    tex = capsys.readouterr().out
    assert r"\SI{0.01}{\degree\per\hour}" in tex and r"\usepackage{siunitx}" in tex
    assert Translator("en").group_label("gyro", {"gyro": "RLG"}) in tex  # the paper's laser gyros
    assert main(["report", str(ROOT / "specs" / "compare-45N.yaml"), "--format", "tex",
                 "--sensors", "catalogue:adi-adis16465-1", "--lang", "ru", "--standalone"]) == 1
    tex = capsys.readouterr().out
    assert "output-decimal-marker={,}" in tex
    mems = Translator("ru").group_label("gyro", {"gyro": "MEMS"})
    assert mems in tex and Translator("ru").group_label("gyro", {"gyro": "RLG"}) not in tex


@needs_poppler
def test_simulation_figures_are_in_the_reports_language(tmp_path, capsys):
    """The PDF histogram of `simulate` is labelled in --lang (it fell back to English)."""
    from gyroreq.report.pdf_figures import pdf_figures

    assert main(["simulate", str(ROOT / "specs" / "cyclone4.yaml"), "--runs", "20",
                 "--no-progress", "--format", "json"]) in (0, 1)
    document = json.loads(capsys.readouterr().out)
    for lang in ("ru", "en"):
        pdf = tmp_path / f"hist-{lang}.pdf"
        pdf.write_bytes(pdf_figures(document, lang)["histogram"])
        text = " ".join(subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True,
                                       text=True, check=True).stdout.split())
        assert " ".join(Translator(lang)("sim_plot_runs").split()) in text
        other = "en" if lang == "ru" else "ru"
        assert " ".join(Translator(other)("sim_plot_runs").split()) not in text
