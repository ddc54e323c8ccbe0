"""The HTML report opened in a real headless Chromium (Debian's chromium + chromium-driver).

Checks from the rendered page that Table 1 has 11 term rows and that the three
plots render with a real size; keeps a screenshot in ``test-artifacts/``.
"""

import pytest
from browser import chromium, external_requests, full_page_screenshot, needs_chromium

from gyroreq.cli import main

pytestmark = needs_chromium


@pytest.fixture
def browser(tmp_path):
    yield from chromium(tmp_path / "profile")


@pytest.mark.parametrize("lang", ["en", "ru"])
def test_html_report_renders_in_chromium(tmp_path, browser, cyclone4_path, lang):
    page = tmp_path / "report.html"
    main(["report", str(cyclone4_path), "-o", str(page), "--lang", lang])
    browser.get(page.as_uri())
    rows = browser.find_elements("css selector", "table#table1 tr.term")
    assert len(rows) == 11
    assert rows[0].get_attribute("data-id") == "gyro.bias_repeatability"
    assert ("4.20" if lang == "en" else "4,20") in rows[0].text  # ru: a decimal comma (GOST 8.417)
    plots = browser.find_elements("css selector", "figure.plot svg")
    assert len(plots) == 5  # contributions, waterfall, ΔA(T), ΔA(φ), ratios
    for svg in plots:
        assert svg.size["width"] > 200 and svg.size["height"] > 100
    # every plot drew something: paths inside each SVG
    for svg in plots:
        assert len(svg.find_elements("css selector", "path")) > 10
    verdict = browser.find_element("css selector", ".verdict").text
    assert ("NOT met" in verdict) if lang == "en" else ("НЕ выполнено" in verdict)
    full_page_screenshot(browser, f"report-{lang}.png")
    assert external_requests(browser) == []  # nothing was fetched from any other host
