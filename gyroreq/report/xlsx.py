"""``--format xlsx``: a report or comparison as a workbook (openpyxl, the ``xlsx`` extra).

One sheet per table, units in the headers, numbers as numbers (shares formatted as
percentages), and a cover sheet with the operating point, the requirement and the
provenance (tool version, the spec's SHA-256, the method's reference). Formatting only:
every number is the document's.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from gyroreq.errors import InputError
from gyroreq.report.formats import spreadsheet_safe

EXTRA_HINT = "pip install 'gyroreq[xlsx]' (openpyxl)"

BUDGET_COLUMNS: tuple[tuple[str, str, str | None], ...] = (
    ("id", "Id", None),
    ("name", "Error", None),
    ("value", "Value", None),
    ("unit", "Value unit", None),
    ("azimuth_error_arcmin", "ΔA, arcmin ({level})", "0.000"),
    ("bound_arcmin", "ΔA bound reading, arcmin", "0.000"),
    ("share", "Share of variance", "0.0%"),
    ("tolerance", "Balanced tolerance", "0.000E+00"),
    ("tolerance_unit", "Tolerance unit", None),
    ("contribution_arcmin", "ΔA at tolerance, arcmin", "0.000"),
    ("ratio", "Ratio tolerance/value", "0.00"),
    ("single_term_tolerance", "Single-term tolerance", "0.000E+00"),
    ("binding", "Binding bound", None),
)
"""(document key, header, number format) of the budget sheet."""


def _openpyxl() -> Any:
    try:
        import openpyxl
    except ImportError:
        raise InputError(f"--format xlsx needs openpyxl: {EXTRA_HINT}", field="--format") from None
    return openpyxl


def workbook(document: dict[str, Any]) -> Any:
    """The workbook of a ``report`` or ``compare`` document (not saved)."""
    openpyxl = _openpyxl()
    book = openpyxl.Workbook()
    cover = book.active
    cover.title = "Cover"
    _cover(cover, document)
    if document.get("kind") == "compare":
        from gyroreq.report.render import compare_csv_row

        rows = [compare_csv_row(c) for c in document["candidates"]]
        _table(book.create_sheet("Ranking"), _columns(rows), rows)
    else:
        level = document.get("statistical_level", "1σ")
        columns = [(k, h.format(level=level), f) for k, h, f in BUDGET_COLUMNS
                   if any(k in t for t in document["terms"])]
        _table(book.create_sheet("Budget"), columns, document["terms"])
        if "allocation" in document:
            from gyroreq.report.requirements import requirement_rows

            reqs = requirement_rows(document)
            _table(book.create_sheet("Requirements"), _columns(reqs), reqs)
        if "procedures" in document:
            rows = [{"procedure": r["procedure"]["name"], "positions": r["procedure"]["positions"],
                     "dwell_s": r["procedure"]["dwell_s"], "readiness_s": r["readiness_s"],
                     "least_arcmin": r["limit_arcmin"], "not_applicable": r["unavailable"]}
                    for r in document["procedures"]["rows"]]
            _table(book.create_sheet("Procedures"),
                   [("procedure", "Procedure", None), ("positions", "Positions", "0"),
                    ("dwell_s", "Dwell, s", "0.0"), ("readiness_s", "Readiness time, s", "0.0"),
                    ("least_arcmin", "Least ΔA, arcmin", "0.000"),
                    ("not_applicable", "Not applicable because", None)], rows)
    return book


def write_xlsx(document: dict[str, Any], path: str | None) -> None:
    """Save the workbook to ``path`` (a workbook needs a file: ``-o FILE.xlsx``), made in
    memory and written by :func:`gyroreq.report.output.write_bytes`."""
    import io

    from gyroreq.report.output import write_bytes

    if path in (None, "-"):
        raise InputError("--format xlsx writes a binary workbook: give -o FILE.xlsx",
                         field="--output")
    buf = io.BytesIO()
    workbook(document).save(buf)
    write_bytes(path, buf.getvalue())


def _cover(sheet: Any, document: dict[str, Any]) -> None:
    prov = document.get("provenance", {})
    op = document.get("operating_point", {})
    req = document.get("requirement") or {}
    rows: list[tuple[str, object, str]] = [
        ("Name", document.get("name"), ""),
        ("Document", document.get("kind", "report"), ""),
        ("Spec file", document.get("file"), ""),
        ("Tool", prov.get("tool") or f"gyroreq {document.get('gyroreq_version', '')}", ""),
        ("Spec SHA-256", prov.get("spec_sha256"), ""),
        ("What-ifs (--set)", "; ".join(prov.get("overrides", [])), ""),
        ("Reference", prov.get("reference"), ""),
        ("Statistical level", document.get("statistical_level"), ""),
        ("Latitude", op.get("latitude_deg"), "deg"),
        ("Alignment time", op.get("alignment_time_s"), "s"),
        ("Procedure", (op.get("procedure") or {}).get("name"), ""),
        ("Tilt bound", op.get("max_tilt_deg"), "deg"),
        ("Heading", op.get("heading"), "deg or 'worst'"),
        ("Configuration", op.get("configuration"), ""),
        ("Model", op.get("model"), ""),
        ("Estimator", op.get("algorithm"), ""),
        ("Requirement", req.get("azimuth_arcmin"), "arcmin"),
        ("Combination", req.get("combine"), ""),
        ("Verdict", req.get("verdict"), ""),
    ]
    sheet.append(("Field", "Value", "Unit"))
    for name, value, unit in rows:
        sheet.append((name, spreadsheet_safe(value) if value is not None else None, unit))
    sheet.column_dimensions["A"].width = 22
    sheet.column_dimensions["B"].width = 70


def _columns(rows: Sequence[dict[str, Any]]) -> list[tuple[str, str, str | None]]:
    keys: list[str] = []
    for row in rows:
        keys += [k for k in row if k not in keys]
    return [(k, k, None) for k in keys]


def _table(sheet: Any, columns: Sequence[tuple[str, str, str | None]],
           rows: Sequence[dict[str, Any]]) -> None:
    sheet.append([header for _, header, _ in columns])
    for row in rows:
        sheet.append([_value(row.get(key)) for key, _, _ in columns])
    for j, (_, _, fmt) in enumerate(columns, start=1):
        if fmt is None:
            continue
        for i in range(2, len(rows) + 2):
            sheet.cell(row=i, column=j).number_format = fmt
    sheet.freeze_panes = "A2"


def _value(value: object) -> object:
    if isinstance(value, bool) or value is None or isinstance(value, int | float):
        return value
    if isinstance(value, list | dict):
        return str(value)
    return spreadsheet_safe(str(value))
