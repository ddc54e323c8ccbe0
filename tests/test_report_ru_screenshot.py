"""The Russian HTML report of ``specs/balanced.yaml`` in a real headless Chromium, kept as
``test-artifacts/report-ru.png``: Russian wording, decimal commas and Unicode units on the page
as the browser shows it, the What-if numbers too (its script writes them, the page's locale
script rewrites them as the rest of the page is written), before and after a change.

(The file runs after ``test_report_browser.py``, whose Cyclone-4 pages are kept under the same
folder: this one is the ``report-ru.png`` the issue asks for.)
"""

import re

import pytest
from browser import chromium, external_requests, full_page_screenshot, needs_chromium
from conftest import ROOT

from gyroreq.cli import main

pytestmark = needs_chromium
BALANCED = ROOT / "specs" / "balanced.yaml"


@pytest.fixture
def browser(tmp_path):
    yield from chromium(tmp_path / "profile")


def _text(browser, selector: str) -> str:
    return browser.find_element("css selector", selector).text


def test_the_russian_report_as_the_browser_shows_it(tmp_path, browser):
    page = tmp_path / "report-ru.html"
    assert main(["report", str(BALANCED), "--lang", "ru", "-o", str(page)]) in (0, 1)
    browser.get(page.as_uri())

    rows = browser.find_elements("css selector", "table#table1 tr.term")
    assert len(rows) == 11
    first = rows[0].text
    assert "невоспроизводимость нуля" in first and "0,001 °/ч" in first  # .text: U+00A0 as a space
    assert "0,001\u00a0°/ч" in page.read_text(encoding="utf-8")
    assert [g.text for g in browser.find_elements("css selector", "table#table1 tr.group th")] == \
        ["Гироскопы", "Акселерометры"]  # the spec states no technology: no "Laser" label
    assert "выполнено" in _text(browser, ".verdict")
    body = browser.find_element("tag name", "body").text
    assert "Итого, СКО" in body and "RSS" not in body

    # the What-if numbers, as the script wrote them on load, in the page's convention
    for cell in ("#whatif-rss", "#whatif-sum", "#whatif-verdict"):
        text = _text(browser, cell)
        assert not re.search(r"\d\.\d", text), (cell, text)
    assert "," in _text(browser, "#whatif-rss")
    field = browser.find_element("id", "whatif-input-gyro.bias_repeatability")
    field.clear()
    field.send_keys("0,02")  # a decimal comma is typed as it is read
    browser.execute_script("arguments[0].dispatchEvent(new Event('input', {bubbles: true}))", field)
    verdict = _text(browser, "#whatif-verdict")
    assert "НЕ выполнено" in verdict and re.search(r"\d,\d", verdict) and "." not in verdict

    browser.find_element("id", "whatif-reset").click()
    path = full_page_screenshot(browser, "report-ru.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 10000
    assert external_requests(browser) == []
