"""The solver never loses the report: when every retry fails, `gyroreq report` writes the direct
budget, marks the allocation as failed, and exits 4.

The failure is injected (Clarabel and the exact path both raising SolverError) because the
random-allocation fuzzer (tests/test_fuzz_allocation.py) finds no feasible problem they fail
on; the retries themselves are tested there and in tests/test_allocate.py.
"""

from __future__ import annotations

import json
import math

import jsonschema
import pytest
from conftest import ROOT, one_line

import gyroreq.solve.allocate as allocate
from gyroreq.analyses.budget import compute_budget
from gyroreq.cli import main
from gyroreq.inputs.spec import load_spec
from gyroreq.number_format import ARCMIN
from gyroreq.report.output_schemas import output_schema

ALLOCATION = ROOT / "specs" / "allocation.yaml"  # several scenarios: Clarabel
BALANCED = ROOT / "specs" / "balanced.yaml"      # one scenario: the exact path
NORTH_FINDER = ROOT / "specs" / "north-finder.yaml"
REASON = "Clarabel returned status 'solver_error' (only 'optimal' is accepted)"


@pytest.fixture
def failing_solver(monkeypatch):
    attempts = []

    def fail(*args, **kwargs):
        attempts.append(args)
        raise allocate.SolverError(REASON)

    monkeypatch.setattr(allocate, "solve_clarabel_raw", fail)
    monkeypatch.setattr(allocate, "allocate_exact", fail)
    return attempts


@pytest.mark.parametrize("spec", [ALLOCATION, BALANCED, NORTH_FINDER], ids=lambda p: p.stem)
def test_a_failed_allocation_keeps_the_direct_budget_and_exits_4(failing_solver, capsys, spec):
    assert main(["report", str(spec), "--format", "json"]) == 4
    doc = json.loads(capsys.readouterr().out)
    assert failing_solver  # the solver was asked
    failure = doc["allocation_failure"]
    assert failure["reason"] == REASON and failure["exit_code"] == 4
    assert "allocation" not in doc and "procedures" not in doc
    # the direct budget is the one computed without any solver
    budget = compute_budget(load_spec(spec))
    assert math.isclose(doc["total"]["rss_arcmin"], budget.rss / ARCMIN, rel_tol=1e-12)
    assert [t["azimuth_error_arcmin"] for t in doc["terms"]] == pytest.approx(
        [t.azimuth_error / ARCMIN for t in budget.terms], rel=1e-12)
    jsonschema.Draft202012Validator(output_schema("report")).validate(doc)


@pytest.mark.parametrize("fmt", ["md", "html", "tex", "csv", "xlsx"])
def test_every_format_says_the_allocation_failed(failing_solver, tmp_path, fmt):
    out = tmp_path / f"report.{fmt}"
    assert main(["report", str(ALLOCATION), "-o", str(out)]) == 4
    assert out.stat().st_size > 0
    if fmt in ("md", "html", "tex"):
        assert "The allocation failed" in out.read_text(encoding="utf-8")


@pytest.mark.parametrize("fmt", ["reqs", "reqif"])
def test_requirements_are_not_written_without_an_allocation(failing_solver, tmp_path, capsys, fmt):
    out = tmp_path / f"report.{fmt}"
    assert main(["report", str(ALLOCATION), "--format", fmt, "-o", str(out)]) == 4
    assert "no requirements to write" in one_line(capsys)
    assert not out.exists()


def test_the_readiness_time_needs_no_allocation(failing_solver, capsys):
    assert main(["report", str(BALANCED), "--format", "json", "--solve-for",
                 "alignment.time"]) == 4
    doc = json.loads(capsys.readouterr().out)
    assert doc["readiness"]["feasible"] is True and "allocation_failure" in doc


@pytest.mark.parametrize("lang", ["ru", "uk"])
def test_the_notice_is_translated(failing_solver, capsys, lang):
    assert main(["report", str(ALLOCATION), "--lang", lang]) == 4
    text = capsys.readouterr().out
    assert "The allocation failed" not in text
    assert {"ru": "Распределение не вычислено", "uk": "Розподіл не обчислено"}[lang] in text
