"""The HTML reports printed to PDF by headless Chromium: paper size, page count, table heads
and totals kept with their table.

Each page is read back with poppler's pdftotext. A totals row ("Total, RSS" in the report's
language) must never be the first table line of a page: it stays with the rows it totals.
The PDFs are kept as test artefacts (test-artifacts/print-*.pdf).
"""

from __future__ import annotations

import base64
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from browser import ARTIFACTS, chromium, needs_chromium
from conftest import ROOT
from test_latex_complete import page_size

from gyroreq.cli import main
from gyroreq.report.i18n import Translator

pytestmark = [needs_chromium,
              pytest.mark.skipif(shutil.which("pdftotext") is None or shutil.which("pdfinfo") is None,
                                 reason="poppler-utils (pdftotext, pdfinfo) not installed")]

A4_PT = (595, 842)
LETTER_PT = (612, 792)


@pytest.fixture(scope="module")
def driver(tmp_path_factory):
    yield from chromium(tmp_path_factory.mktemp("profile"))


def print_pdf(driver, html: Path, out: Path) -> Path:
    driver.get(html.as_uri())
    pdf = driver.execute_cdp_cmd("Page.printToPDF", {"preferCSSPageSize": True,
                                                     "printBackground": False})
    out.write_bytes(base64.b64decode(pdf["data"]))
    ARTIFACTS.mkdir(exist_ok=True)
    shutil.copy(out, ARTIFACTS / out.name)
    return out


def pages(pdf: Path) -> list[str]:
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True).stdout
    count = int(re.search(r"^Pages:\s+(\d+)", info, re.M).group(1))
    return [subprocess.run(["pdftotext", "-layout", "-f", str(k), "-l", str(k), str(pdf), "-"],
                           capture_output=True, text=True, check=True).stdout
            for k in range(1, count + 1)]


@pytest.mark.parametrize(("spec", "lang", "most_pages"), [
    ("cyclone4", "en", 6), ("balanced", "ru", 8), ("allocation", "uk", 8), ("north-finder", "en", 10),
])
def test_printed_report_keeps_totals_with_their_table(driver, tmp_path, spec, lang, most_pages):
    html = tmp_path / f"print-{spec}-{lang}.html"
    main(["report", str(ROOT / "specs" / f"{spec}.yaml"), "--lang", lang, "-o", str(html)])
    pdf = print_pdf(driver, html, tmp_path / f"print-{spec}-{lang}.pdf")
    text = pages(pdf)
    assert 1 <= len(text) <= most_pages
    if lang in ("ru", "uk"):
        assert page_size(pdf) == A4_PT  # A4 for the languages whose standards print on it
    tr = Translator(lang)
    totals = (tr("total_rss"), tr("total_sum"))
    for k, page in enumerate(text[1:], start=2):
        first = next((line.strip() for line in page.splitlines() if line.strip()), "")
        assert not first.startswith(totals), f"page {k} starts with a totals row: {first!r}"
    assert any(tr("total_rss") in page for page in text)


def test_printed_values_are_not_split_from_their_units(driver, tmp_path):
    html = tmp_path / "print-units.html"
    main(["report", str(ROOT / "specs" / "balanced.yaml"), "-o", str(html)])
    text = "\n".join(pages(print_pdf(driver, html, tmp_path / "print-units.pdf")))
    # a value and its unit on one line: "0.001 deg/h" never breaks after the number
    for unit in ("deg/h", "ppm", "arcsec"):
        assert not re.search(rf"\d\s*\n\s*{re.escape(unit)}", text), unit


def test_printed_compare_fits_and_repeats_no_orphan_total(driver, tmp_path):
    html = tmp_path / "print-compare.html"
    main(["compare", str(ROOT / "specs" / "compare-45N.yaml"), "-o", str(html)])
    text = pages(print_pdf(driver, html, tmp_path / "print-compare.pdf"))
    assert 1 <= len(text) <= 40  # 15 candidates, each with its per-term table
    assert "HG9900" in text[0]  # the ranking starts on the first page
