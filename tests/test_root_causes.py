"""One test per root cause of the hostile-input campaign: each states what went wrong before
and asserts what happens now. The detailed tests live beside the code they cover (the file
named in each docstring); this file is the index a reviewer can read top to bottom."""

from __future__ import annotations

import json
import math
import os
import re
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import ROOT, one_line

from gyroreq.cli import main
from gyroreq.solve.allocate import AllocationProblem, allocate

SPECS = ROOT / "specs"
CYCLONE4 = SPECS / "cyclone4.yaml"
BALANCED = SPECS / "balanced.yaml"


def spec_with(tmp_path: Path, base: Path, old: str, new: str) -> Path:
    text = base.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "spec.yaml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


def named(tmp_path: Path, name: str) -> Path:
    """cyclone4.yaml under another name (written as a JSON string: valid YAML, any text)."""
    return spec_with(tmp_path, CYCLONE4, "name: Cyclone-4 SINS alignment (paper, Table 1)",
                     f"name: {json.dumps(name, ensure_ascii=False)}")


def refused(capsys, argv: list[str], *words: str) -> str:
    start = time.perf_counter()
    assert main(argv) == 2
    assert time.perf_counter() - start < 10
    line = one_line(capsys)
    for word in words:
        assert word in line, line
    return line


# ------------------------------------------------------------------- numbers parsed wrongly

def test_01_a_space_inside_a_number(tmp_path, capsys):
    """Before: '12 345 ppm' was computed as 12 × 345 ppm = 4140 ppm."""
    path = spec_with(tmp_path, CYCLONE4, "scale_factor: 10 ppm", "scale_factor: 12 345 ppm")
    refused(capsys, ["report", str(path)], "gyro.scale_factor", "unexpected '345'")


def test_02_a_number_after_the_unit(tmp_path, capsys):
    """Before: '0.5 arcsec 3' was computed as 1.5″."""
    path = spec_with(tmp_path, CYCLONE4, "quantization: 0.5 arcsec", "quantization: 0.5 arcsec 3")
    refused(capsys, ["report", str(path)], "gyro.quantization")


def test_03_nan_in_a_plain_number_field(tmp_path, capsys):
    """Before: check.max_overspec: .nan made an unbalanced spec pass the balance check."""
    path = spec_with(tmp_path, BALANCED, "max_overspec: 10", "max_overspec: .nan")
    refused(capsys, ["report", str(path)], "check.max_overspec")
    assert main(["check", str(path), "--format", "json"]) == 2  # invalid, not "balanced"


# ------------------------------------------------------------------- solver answers

def test_04_reciprocal_cost_with_tiny_uniform_weights_uses_the_budget():
    """Before: weights of 1e-300 returned 'optimal' tolerances using 2.05′ of a 3′ budget."""
    sens = [3e-1, 2e-4, 5e0, 1e-2, 7e2, 4e-6]
    target = math.radians(3 / 60)
    tiny = allocate(AllocationProblem(sens, target, weights=[1e-300] * 6, objective="reciprocal-cost"))
    unit = allocate(AllocationProblem(sens, target, objective="reciprocal-cost"))
    assert tiny.worst_total == pytest.approx(target, rel=1e-9)
    assert tiny.tolerance == pytest.approx(unit.tolerance, rel=1e-9)


def test_05_a_solver_failure_keeps_the_report(monkeypatch, capsys):
    """Before: a solver failure exited 1 ('not met') and lost the whole report."""
    import gyroreq.solve.allocate as module

    def fail(*args, **kwargs):
        raise module.SolverError("Clarabel returned status 'solver_error'")

    monkeypatch.setattr(module, "solve_clarabel_raw", fail)
    assert main(["report", str(SPECS / "allocation.yaml"), "--format", "json"]) == 4
    doc = json.loads(capsys.readouterr().out)
    assert doc["allocation_failure"]["exit_code"] == 4 and doc["total"]["rss_arcmin"] > 0


# ------------------------------------------------------------------- output files

def test_06_a_fifo_is_written_through_not_replaced(tmp_path):
    """Before: -o replaced a device node, FIFO or symlink with a regular file (as root, -o
    /dev/null replaced the machine's /dev/null)."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    reader = subprocess.Popen(["cat", str(fifo)], stdout=subprocess.PIPE)
    assert main(["report", str(CYCLONE4), "-o", str(fifo)]) == 1
    text = reader.communicate(timeout=30)[0].decode("utf-8")
    assert stat.S_ISFIFO(os.stat(fifo).st_mode) and text.startswith("# Cyclone-4")


def test_07_an_input_reached_through_a_glob_is_not_overwritten(tmp_path, capsys):
    """Before: -o overwrote a datasheet the spec reached through candidates: (a glob)."""
    import shutil

    shutil.copy(SPECS / "compare-45N.yaml", tmp_path / "c.yaml")
    shutil.copytree(SPECS / "datasheets", tmp_path / "datasheets")
    target = tmp_path / "datasheets" / "xsens-mti-300.yaml"
    before = target.read_bytes()
    refused(capsys, ["compare", str(tmp_path / "c.yaml"), "--format", "md", "-o", str(target)],
            "this command read")
    assert target.read_bytes() == before


# ------------------------------------------------------------------- hangs and memory

def test_08_billion_laughs(tmp_path, capsys):
    """Before: a 700-byte YAML of nested aliases hung in schema validation."""
    lines = ["gyroreq: 1", "a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 9)]
    path = tmp_path / "laughs.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    assert len(path.read_bytes()) < 1000
    refused(capsys, ["report", str(path)], str(path))


def test_09_a_huge_power_in_a_unit(tmp_path, capsys):
    """Before: '(10**10**10) deg/h' hung in pint."""
    path = spec_with(tmp_path, CYCLONE4, "in_run_bias: 0.01 deg/h", "in_run_bias: (10**10**10) deg/h")
    refused(capsys, ["report", str(path)], "gyro.in_run_bias")


def test_10_a_thousand_scenarios_fit_in_memory():
    """Before: allocation memory grew with K² (1000 scenarios exhausted 24 GB)."""
    code = ("import resource, sys, numpy as np\n"
            "from gyroreq.solve.allocate import AllocationProblem, allocate\n"
            "rng = np.random.default_rng(3)\n"
            "sens = 10.0 ** rng.uniform(-6, 0, size=11) * rng.uniform(0.5, 1.5, size=(1000, 11))\n"
            "allocate(AllocationProblem(sens, 1e-3))\n"
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert int(out.stdout) < 1024 * 1024  # KiB: under 1 GiB


def test_11_simulate_options_have_bounds(capsys):
    """Before: --runs, --workers, --rate, --noise-records had no upper bounds."""
    refused(capsys, ["simulate", str(CYCLONE4), "--runs", str(10**12)], "--runs", "expected at most")


# ------------------------------------------------------------------- tracebacks

def test_12_an_integer_of_5000_digits(tmp_path, capsys):
    """Before: an integer literal over 4300 digits was a traceback (int conversion limit)."""
    path = spec_with(tmp_path, CYCLONE4, "scale_factor: 10 ppm", "scale_factor: " + "9" * 5000)
    line = refused(capsys, ["report", str(path)], "gyro.scale_factor")
    assert len(line) < 400


def test_13_a_unit_that_overflows(tmp_path, capsys):
    """Before: '1e308 deg/h * 1e308' overflowed inside pint: a traceback."""
    path = spec_with(tmp_path, CYCLONE4, "in_run_bias: 0.01 deg/h", "in_run_bias: 1e308 Mdeg/h")
    refused(capsys, ["report", str(path)], "gyro.in_run_bias")


def test_14_weights_of_1e308(tmp_path, capsys):
    """Before: allocation weights of 1e308 overflowed into a traceback."""
    path = spec_with(tmp_path, SPECS / "allocation.yaml", "weights: {gyro.random_walk: 2}",
                     "weights: {gyro.random_walk: 1e308, gyro.in_run_bias: 1e308}")
    assert main(["report", str(path), "--format", "json"]) in (0, 1)
    doc = json.loads(capsys.readouterr().out)
    assert doc["allocation"]["status"] == "optimal"
    import jsonschema

    from gyroreq.report.output_schemas import output_schema

    jsonschema.Draft202012Validator(output_schema("report")).validate(doc)


def test_15_mathtext_in_a_name_with_plot(tmp_path, capsys):
    """Before: a spec named '$\\frac{1}{0}$' crashed matplotlib's mathtext with --plot."""
    path = named(tmp_path, "$\\frac{1}{0}$ ^_ $ Cyclone-4")
    plot = tmp_path / "hist.png"
    assert main(["simulate", str(path), "--runs", "20", "--no-progress", "--plot", str(plot)]) in (0, 1)
    assert "Traceback" not in capsys.readouterr().err and plot.stat().st_size > 1000


def test_16_memory_error_is_one_line(monkeypatch, capsys):
    """Before: a MemoryError anywhere was a traceback."""
    import gyroreq.analyses.reporting as reporting

    def exhausted(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(reporting, "build_report", exhausted)
    assert main(["report", str(CYCLONE4)]) == 2
    assert one_line(capsys).startswith("gyroreq: out of memory")


def test_17_ctrl_c_is_one_line(tmp_path):
    """Before: Ctrl-C printed a 29-line traceback."""
    import signal

    from test_cli_conventions import interruptible

    proc = subprocess.Popen([sys.executable, "-m", "gyroreq", "simulate", str(CYCLONE4), "--runs",
                             "200000", "--no-progress", "-o", str(tmp_path / "x.json")],
                            stderr=subprocess.PIPE, text=True, preexec_fn=interruptible)
    time.sleep(3)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=60) == 130
    assert proc.stderr is not None and proc.stderr.read() == "gyroreq: interrupted\n"
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------- injection

def test_18_javascript_urls_are_not_links(tmp_path):
    """Before: a datasheet's 'javascript:' source URL became a live link in the compare HTML."""
    sheet = (SPECS / "datasheets" / "honeywell-hg9900.yaml").read_text(encoding="utf-8")
    url = re.search(r"^  url: (.+)$", sheet, re.M)
    assert url is not None
    hostile = tmp_path / "hostile.yaml"
    hostile.write_text(sheet.replace(url.group(0), "  url: 'javascript:alert(1)'", 1), encoding="utf-8")
    out = tmp_path / "c.html"
    assert main(["compare", str(SPECS / "compare-45N.yaml"), str(hostile), "-o", str(out)]) in (0, 1)
    html = out.read_text(encoding="utf-8")
    assert "javascript:alert(1)" in html  # shown as text
    assert not re.search(r"href\s*=\s*[\"']?\s*javascript:", html, re.I)


def test_19_csv_formulas_are_quoted(tmp_path, capsys):
    """Before: a CSV cell starting with '=' was written verbatim (a formula in a spreadsheet)."""
    path = named(tmp_path, '=HYPERLINK("http://x")')
    assert main(["report", str(path), "--format", "csv"]) in (0, 1)
    out = capsys.readouterr().out
    assert not re.search(r"(^|,)\"?=", out, re.M)


def test_20_a_pipe_in_a_vendor_does_not_shift_markdown_cells(tmp_path):
    """Before: a '|' in a datasheet vendor shifted the Markdown table's cells."""
    from conftest import datasheet_with

    path = datasheet_with(tmp_path, vendor="Evil | Vendor", model="X")
    out = tmp_path / "c.md"
    main(["compare", str(BALANCED), str(path), "-o", str(out)])
    lines = out.read_text(encoding="utf-8").splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("| # |"))
    row = next(line for line in lines[header + 2:] if "Evil" in line)
    assert row.replace("\\|", "").count(" | ") == lines[header].count(" | ")


def test_21_jinja2_is_pinned_past_the_sandbox_escapes():
    """Before: jinja2>=3.1 admitted versions with published sandbox escapes."""
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert re.search(r'"jinja2>=3\.1\.6"', text)


# ------------------------------------------------------------------- LaTeX

def _compiles(tmp_path: Path, argv: list[str]) -> None:
    import shutil

    if shutil.which("pdflatex") is None:
        pytest.skip("pdflatex not installed (see .ci/system-packages)")
    tex = tmp_path / "r.tex"
    assert main([*argv, "--format", "tex", "--standalone", "-o", str(tex)]) in (0, 1)
    run = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "r.tex"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-2000:]


def test_22_a_cyrillic_name_under_lang_en_compiles(tmp_path):
    """Before: --standalone did not compile with a Cyrillic name under --lang en."""
    path = named(tmp_path, "Циклон-4 Cyclone-4")
    _compiles(tmp_path, ["report", str(path), "--lang", "en"])


def test_23_a_blank_line_in_a_name_compiles(tmp_path):
    """Before: a blank line in a name broke the LaTeX document."""
    path = named(tmp_path, "first\n\nsecond")
    _compiles(tmp_path, ["report", str(path)])
