"""ruff and mypy run once in .ci/run, beside the README's test command (not inside a test,
which would pay mypy's cold start on every run). This checks that they are there, on the
configuration of pyproject.toml (``[tool.ruff]``, ``[tool.mypy]``), after the test command."""

from __future__ import annotations

from conftest import ROOT

LINT = ".venv/bin/ruff check gyroreq tests benchmarks validation examples docs"
TYPES = ".venv/bin/mypy"


def test_ci_runs_ruff_and_mypy_after_the_tests() -> None:
    script = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    command = next(line.strip() for line in readme.splitlines()
                   if "pip install -q '.[test]'" in line and "pytest" in line)
    assert command in script
    after = script[script.index(command) + len(command):]
    assert LINT in after and TYPES in after


def test_the_mypy_configuration_checks_the_package() -> None:
    config = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert 'files = ["gyroreq"]' in config and "[tool.mypy]" in config
