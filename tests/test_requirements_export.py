"""``--format reqs``: one requirement row per allocated term, traceable to the spec and the method."""

from __future__ import annotations

import csv
import hashlib
import io
import json
from pathlib import Path

import pytest
import yaml
from conftest import ROOT, datasheet_with, one_line

from gyroreq import __version__
from gyroreq.cli import main

BALANCED = ROOT / "specs" / "balanced.yaml"


def rows_of(tmp_path, spec, *extra: str) -> list[dict[str, str]]:
    out = tmp_path / "reqs.csv"
    main(["report", str(spec), "--format", "reqs", "-o", str(out), *extra])
    return list(csv.DictReader(io.StringIO(out.read_text(encoding="utf-8"))))


def test_rows_are_the_allocation(tmp_path):
    rows = rows_of(tmp_path, BALANCED)
    doc_path = tmp_path / "r.json"
    main(["report", str(BALANCED), "-o", str(doc_path)])
    doc = json.loads(doc_path.read_text(encoding="utf-8"))
    allocated = [t for t in doc["terms"] if "tolerance_si" in t]
    assert [r["term"] for r in rows] == [t["id"] for t in allocated]
    digest = hashlib.sha256(BALANCED.read_bytes()).hexdigest()
    shares = 0.0
    for row, t in zip(rows, allocated, strict=True):
        assert float(row["value"]) == pytest.approx(t["tolerance"], rel=1e-12)
        assert row["unit"] == t["tolerance_unit"] and row["statistic"] == "1σ"
        assert row["shall"].startswith("The ") and "shall not exceed" in row["shall"]
        assert row["tool"] == f"gyroreq {__version__}" and row["spec_sha256"] == digest
        assert "10.20535/0203-3771342017130250" in row["reference"]
        assert row["verification"]
        shares += (t["contribution_arcmin"] / doc["allocation"]["target_arcmin"]) ** 2
    # the budget binds: the variance shares of the balanced tolerances add up to the target
    assert shares == pytest.approx(1.0, rel=1e-9)
    assert rows[0]["id"] == "GYROREQ-GYRO-BIAS_REPEATABILITY"


def test_cancelled_terms_are_stated_as_unconstrained(tmp_path):
    rows = {r["term"]: r for r in rows_of(tmp_path, ROOT / "specs" / "north-finder.yaml")}
    bias = rows["gyro.bias_repeatability"]
    assert bias["value"] == "" and "not constrained" in bias["shall"]
    assert "shall not exceed" in rows["gyro.random_walk"]["shall"]


def test_no_requirement_is_an_input_error(tmp_path, capsys):
    data = yaml.safe_load(BALANCED.read_text(encoding="utf-8"))
    del data["requirement"], data["check"]
    path = tmp_path / "no-req.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    out = tmp_path / "x.csv"
    assert main(["report", str(path), "--format", "reqs", "-o", str(out)]) == 2
    assert "requirement" in one_line(capsys) and not out.exists()


def test_csv_cells_never_start_a_formula(tmp_path):
    """A datasheet vendor '=1+2' reaches the compare CSV as text, not as a formula."""
    path = datasheet_with(tmp_path, vendor="=1+2", model="@SUM(A1)")
    out = tmp_path / "c.csv"
    main(["compare", str(BALANCED), str(path), "--format", "csv", "-o", str(out)])
    text = out.read_text(encoding="utf-8")
    cells = [c for row in csv.reader(io.StringIO(text)) for c in row]
    assert not any(c[:1] in ("=", "+", "@") for c in cells)
    assert any(c.startswith("'=1+2") for c in cells)


@pytest.mark.parametrize("argv", [
    ["report", str(BALANCED)],
    ["compare", str(ROOT / "specs" / "compare-45N.yaml")],
    ["sweep", str(BALANCED), "--over", "alignment.time", "--from", "2 min", "--to", "4 min",
     "--steps", "2"],
])
def test_every_csv_carries_its_provenance(tmp_path, argv):
    out = tmp_path / "x.csv"
    main([*argv, "--format", "csv", "-o", str(out)])
    rows = list(csv.DictReader(io.StringIO(out.read_text(encoding="utf-8"))))
    digest = hashlib.sha256(Path(argv[1]).read_bytes()).hexdigest()
    assert rows and all(r["tool"] == f"gyroreq {__version__}" and r["spec_sha256"] == digest
                        and "10.20535" in r["reference"] for r in rows)


@pytest.mark.parametrize("fmt", ["md", "html", "tex"])
def test_human_formats_carry_the_provenance(tmp_path, fmt):
    out = tmp_path / f"r.{fmt}"
    main(["report", str(BALANCED), "-o", str(out)])
    text = out.read_text(encoding="utf-8")
    assert hashlib.sha256(BALANCED.read_bytes()).hexdigest() in text
    assert f"gyroreq {__version__}" in text and "10.20535/0203-3771342017130250" in text
