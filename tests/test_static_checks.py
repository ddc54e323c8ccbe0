"""Static checks are part of the test command: ruff and mypy report zero findings.

Both run as child processes with the interpreter of the tests, on the configuration in
pyproject.toml (``[tool.ruff]``, ``[tool.mypy]``), so that CI and a developer's
``pytest`` see the same findings.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from conftest import ROOT


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)


def test_ruff_finds_nothing() -> None:
    out = _run("ruff", "check", "gyroreq", "tests", "benchmarks", "validation", "examples", "docs")
    assert out.returncode == 0, out.stdout + out.stderr


def test_mypy_finds_nothing(tmp_path: Path) -> None:
    out = _run("mypy", "--cache-dir", str(tmp_path / "mypy-cache"))
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Success: no issues found" in out.stdout


def test_mypy_would_report_a_finding(tmp_path: Path) -> None:
    """The check can fail: the same configuration flags a wrongly typed call."""
    bad = tmp_path / "bad.py"
    bad.write_text("from gyroreq.model.alignment import wrap_angle\n"
                   "x: str = wrap_angle(1.0)\n", encoding="utf-8")
    out = _run("mypy", "--cache-dir", str(tmp_path / "mypy-cache"), str(bad))
    assert out.returncode == 1
    assert "bad.py:2: error" in out.stdout
