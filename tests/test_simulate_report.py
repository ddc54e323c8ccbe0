"""`gyroreq simulate` through the report layer: HTML with the histogram, LaTeX that compiles."""

import re
import shutil
import subprocess

import pytest

from gyroreq.cli import main


def test_simulate_html_has_histogram_and_noise_plots(tmp_path, cyclone4_path):
    page = tmp_path / "sim.html"
    main(["simulate", str(cyclone4_path), "--runs", "50", "--noise-study", "--noise-records", "2",
          "--no-progress", "-o", str(page)])
    html = page.read_text(encoding="utf-8")
    assert html.count("<svg") == 2
    assert 'id="plot-histogram"' in html and 'id="plot-noise"' in html
    assert len(re.findall(r'<tr class="term"', html)) == 11
    assert "±1σ" in html and "±3σ" in html  # the analytic marks in the histogram legend
    assert not re.search(r'(src|href)\s*=\s*"(https?:)?//', html)


def test_simulate_tex_table(tmp_path, cyclone4_path):
    target = tmp_path / "sim.tex"
    main(["simulate", str(cyclone4_path), "--runs", "50", "--per-term", "--no-progress",
          "--standalone", "-o", str(target)])
    tex = target.read_text(encoding="utf-8")
    from conftest import TABLE1_VALUES

    assert r"\toprule" in tex
    plain = tex.replace(r"\allowbreak{}", "")  # ids may break after '.' and '_'
    for tid in TABLE1_VALUES:  # the paper's 11 terms, each a row of the per-term table
        assert r"\texttt{" + tid.replace("_", r"\_") + "}" in plain
    if shutil.which("pdflatex") is None:
        pytest.skip("pdflatex not installed")
    proc = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", target.name],
                          cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]


def test_plot_file_has_normal_permissions(tmp_path, cyclone4_path):
    import os
    import stat

    plot = tmp_path / "hist.png"
    main(["simulate", str(cyclone4_path), "--runs", "20", "--no-progress", "--plot", str(plot),
          "-o", str(tmp_path / "sim.md")])
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(plot.stat().st_mode) == 0o666 & ~umask
    assert plot.read_bytes()[:4] == b"\x89PNG"
