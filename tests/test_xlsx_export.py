"""``--format xlsx``: the report and the comparison as workbooks, read back with openpyxl."""

from __future__ import annotations

import hashlib
import json

import pytest
from conftest import ROOT, one_line

from gyroreq.cli import main

openpyxl = pytest.importorskip("openpyxl")

NORTH = ROOT / "specs" / "north-finder.yaml"


def test_report_workbook_reads_back_with_numbers_as_numbers(tmp_path):
    book_path, json_path = tmp_path / "r.xlsx", tmp_path / "r.json"
    main(["report", str(NORTH), "--solve-for", "alignment.positions", "-o", str(book_path)])
    main(["report", str(NORTH), "--solve-for", "alignment.positions", "-o", str(json_path)])
    doc = json.loads(json_path.read_text(encoding="utf-8"))
    book = openpyxl.load_workbook(book_path)
    assert book.sheetnames == ["Cover", "Budget", "Requirements", "Procedures"]
    cover = {row[0]: row[1] for row in book["Cover"].iter_rows(min_row=2, values_only=True)}
    assert cover["Spec SHA-256"] == hashlib.sha256(NORTH.read_bytes()).hexdigest()
    assert cover["Latitude"] == pytest.approx(45.0) and cover["Alignment time"] == 9000
    assert cover["Procedure"] == "2" and "10.20535" in cover["Reference"]
    budget = list(book["Budget"].iter_rows(values_only=True))
    header = budget[0]
    assert "ΔA, arcmin (1σ)" in header and "Balanced tolerance" in header
    col = header.index("ΔA, arcmin (1σ)")
    by_id = {row[0]: row for row in budget[1:]}
    for t in doc["terms"]:
        value = by_id[t["id"]][col]
        assert isinstance(value, float | int) and value == pytest.approx(t["azimuth_error_arcmin"])
    share = header.index("Share of variance")
    assert book["Budget"].cell(row=2, column=share + 1).number_format == "0.0%"
    procedures = list(book["Procedures"].iter_rows(values_only=True))
    assert [r[0] for r in procedures[1:]] == [r["procedure"]["name"] for r in doc["procedures"]["rows"]]
    assert len(list(book["Requirements"].iter_rows())) == 1 + sum("tolerance_si" in t for t in doc["terms"])


def test_compare_workbook(tmp_path):
    path = tmp_path / "c.xlsx"
    main(["compare", str(ROOT / "specs" / "compare-45N.yaml"), "-o", str(path)])
    book = openpyxl.load_workbook(path)
    assert book.sheetnames == ["Cover", "Ranking"]
    rows = list(book["Ranking"].iter_rows(values_only=True))
    assert len(rows) > 10 and rows[1][rows[0].index("rank")] == 1


def test_workbook_needs_a_file(tmp_path, capsys):
    assert main(["report", str(NORTH), "--format", "xlsx"]) == 2
    assert "-o FILE.xlsx" in one_line(capsys)
