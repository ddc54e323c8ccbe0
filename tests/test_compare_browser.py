"""The ``gyroreq compare`` HTML page opened in a real headless Chromium.

Opens the page for ``specs/compare-45N.yaml`` and checks from the rendered page
that the ranking table has one row per candidate, that the one inline plot
renders with a real size and a bar per candidate, that every candidate has its
section with 11 term rows, and that nothing was fetched from another host; keeps a
screenshot in ``test-artifacts/compare.png`` (and ``compare-ru.png``).
"""

import pytest
from browser import chromium, external_requests, full_page_screenshot, needs_chromium
from conftest import ROOT

from gyroreq.cli import main

pytestmark = needs_chromium
EXAMPLE = ROOT / "specs" / "compare-45N.yaml"


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    yield from chromium(tmp_path_factory.mktemp("profile"))


@pytest.mark.parametrize("lang", ["en", "ru"])
def test_compare_page_renders_in_chromium(tmp_path, browser, lang):
    page = tmp_path / "compare.html"
    assert main(["compare", str(EXAMPLE), "-o", str(page), "--lang", lang]) == 1  # HG9900: met (partial)
    browser.get(page.as_uri())
    rows = browser.find_elements("css selector", "table#ranking tbody tr.candidate")
    assert len(rows) == len(list((ROOT / "specs" / "datasheets").glob("*.yaml"))) + 1
    assert [r.get_attribute("data-rank") for r in rows] == [str(k) for k in range(1, len(rows) + 1)]
    assert "HG9900" in rows[0].text and "met" in rows[0].get_attribute("class").split()
    assert all("not-met" in r.get_attribute("class").split() for r in rows[1:])
    header = browser.find_element("css selector", "table#ranking thead").text
    assert ("Margin" in header) if lang == "en" else ("Запас" in header)

    (svg,) = browser.find_elements("css selector", "figure.plot svg")
    assert svg.size["width"] > 300 and svg.size["height"] > 200
    # one bar per candidate: the bars are the filled rectangles (patches) of the axes
    assert len(svg.find_elements("css selector", "g[id^='patch_']")) >= 10
    assert "HG9900" in svg.text  # the candidate labels are text in the SVG (svg.fonttype none)

    sections = browser.find_elements("css selector", "section.candidate")
    assert len(sections) == len(rows)
    for section in sections:
        assert len(section.find_elements("css selector", "tr.term")) >= 11  # and optional terms
    top = sections[0]
    exceeding = [r.get_attribute("data-id") for r in top.find_elements("css selector", "tr.exceeds")]
    assert "gyro.bias_repeatability" in exceeding
    # provenance shown as text, not only as a link target
    assert "aerospace.honeywell.com" in top.find_element("css selector", "ul.sources").text

    full_page_screenshot(browser, "compare.png" if lang == "en" else f"compare-{lang}.png")
    assert external_requests(browser) == []
