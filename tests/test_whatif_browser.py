"""The HTML report's What-if section driven in a real headless Chromium (Debian's chromium +
chromium-driver), checked against the CLI's own answer for the same change (``--set``).

Types a new value into a term's input (firing its input event), reads the per-term ΔA, the
RSS and sum totals (full precision from ``data-arcmin``, and as displayed) and the verdict from
the page, and compares them with ``gyroreq report SPEC --set FIELD=VALUE --format json``:
a given term of ``specs/balanced.yaml`` (met → not met), a term the north finder does not give
(``specs/north-finder.yaml``, its input in the balanced tolerance's unit), the statistical
levels (a 3σ value and a not-given term under a 95 % requirement), and the page the CLI
itself writes for ``specs/cyclone4.yaml``. The other pages are the report template rendered
from the CLI's JSON document (``render(doc, "html")``): the same page without the ΔA(T) and
ΔA(φ) plots, whose strict-model curves take the CLI some 15 s for balanced.yaml. Keeps a
screenshot of the changed balanced page in ``test-artifacts/whatif.png``.
"""

import json
import math

import pytest
from browser import chromium, external_requests, full_page_screenshot, needs_chromium
from conftest import ROOT

from gyroreq.cli import main
from gyroreq.number_format import ARCMIN, format_number
from gyroreq.report.render import render

pytestmark = needs_chromium
BALANCED = ROOT / "specs" / "balanced.yaml"
NORTH_FINDER = ROOT / "specs" / "north-finder.yaml"
CYCLONE4 = ROOT / "specs" / "cyclone4.yaml"
REL = 1e-9


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    yield from chromium(tmp_path_factory.mktemp("profile"))


_ANSWERS: dict[tuple[str, ...], str] = {}


def cli_json(tmp_path, spec, *sets: str) -> dict:
    """``gyroreq report SPEC [--set …] --format json`` as a document (exit 0 met, 1 not met);
    each command is run once per session (the allocation takes the CLI a second or more)."""
    args = ["report", str(spec), *[a for s in sets for a in ("--set", s)], "--format", "json"]
    if tuple(args) not in _ANSWERS:
        out = tmp_path / f"cli-{len(list(tmp_path.glob('cli-*.json')))}.json"
        assert main([*args, "-o", str(out)]) in (0, 1)
        _ANSWERS[tuple(args)] = out.read_text(encoding="utf-8")
    return json.loads(_ANSWERS[tuple(args)])


def open_report(browser, tmp_path, spec, lang: str = "en") -> None:
    """Open the page ``gyroreq report SPEC --format html`` writes."""
    page = tmp_path / f"{spec.stem}-{lang}.html"
    assert main(["report", str(spec), "--format", "html", "--lang", lang, "-o", str(page)]) in (0, 1)
    browser.get(page.as_uri())


def open_document(browser, tmp_path, doc: dict, lang: str = "en") -> None:
    """Open the HTML rendering of a report document (the CLI's JSON): the same template and
    What-if section, without the ΔA(T) and ΔA(φ) curves that take the CLI seconds to compute."""
    page = tmp_path / f"doc-{lang}-{len(list(tmp_path.glob('doc-*.html')))}.html"
    page.write_text(render(doc, "html", lang=lang), encoding="utf-8")
    browser.get(page.as_uri())


def type_value(browser, term_id: str, text: str) -> None:
    """Type ``text`` into the term's what-if input and fire its input event."""
    field = browser.find_element("id", f"whatif-input-{term_id}")
    field.clear()
    field.send_keys(text)
    browser.execute_script("arguments[0].dispatchEvent(new Event('input', {bubbles: true}))", field)


def page_state(browser) -> dict:
    """What the What-if section shows: per-term ΔA, totals (text and data-arcmin), verdict."""
    return browser.execute_script("""
        const cell = id => { const e = document.getElementById(id);
                             return {text: e.textContent, value: Number(e.getAttribute('data-arcmin'))}; };
        const terms = {};
        for (const row of document.querySelectorAll('#whatif-table tr.whatif-term')) {
            terms[row.dataset.id] = cell('whatif-da-' + row.dataset.id);
        }
        const v = document.getElementById('whatif-verdict');
        return {terms: terms, rss: cell('whatif-rss'), sum: cell('whatif-sum'),
                verdict: {text: v.textContent, met: v.getAttribute('data-met'),
                          margin: Number(v.getAttribute('data-margin-arcmin'))}};
    """)


def assert_matches(state: dict, doc: dict) -> None:
    """The page's numbers are the document's: within 1e-9 relative, and as the report prints them."""
    for key in ("rss", "sum"):
        cli = doc["total"][f"{key}_arcmin"]
        assert state[key]["value"] == pytest.approx(cli, rel=REL), key
        assert state[key]["text"] == format_number(cli), key
    for term in doc["terms"]:
        shown, cli = state["terms"][term["id"]], term["azimuth_error_arcmin"]
        assert shown["value"] == pytest.approx(cli, rel=REL, abs=1e-15), term["id"]
        assert shown["text"] == format_number(cli), term["id"]
    req = doc["requirement"]
    assert state["verdict"]["met"] == ("true" if req["met"] else "false")
    assert state["verdict"]["margin"] == pytest.approx(req["margin_arcmin"], rel=REL)
    margin = req["margin_arcmin"]
    words = f"margin {format_number(margin)}′" if margin >= 0 else f"exceeded by {format_number(-margin)}′"
    assert state["verdict"]["text"] == f"Verdict: {'met' if req['met'] else 'NOT met'}, {words}"


def test_the_model_is_linear_in_the_document(tmp_path):
    """What the page relies on: ΔA_i = s_i·value_si/ARCMIN, the totals RSS and Σ|·| of them."""
    doc = cli_json(tmp_path, BALANCED)
    for t in doc["terms"]:
        assert t["azimuth_error_arcmin"] == pytest.approx(t["sensitivity_si"] * t["value_si"] / ARCMIN,
                                                          rel=1e-12)
    errors = [t["azimuth_error_arcmin"] for t in doc["terms"]]
    assert doc["total"]["rss_arcmin"] == pytest.approx(math.hypot(*errors), rel=1e-12)
    assert doc["total"]["sum_arcmin"] == pytest.approx(sum(map(abs, errors)), rel=1e-12)


def test_whatif_follows_a_changed_term_like_the_cli(tmp_path, browser):
    open_document(browser, tmp_path, cli_json(tmp_path, BALANCED))
    # as opened, the section shows the spec's own budget
    assert_matches(page_state(browser), cli_json(tmp_path, BALANCED))
    field = browser.find_element("id", "whatif-input-gyro.bias_repeatability")
    assert field.get_attribute("value") == "0.001"

    type_value(browser, "gyro.bias_repeatability", "0.02")
    state = page_state(browser)
    doc = cli_json(tmp_path, BALANCED, "gyro.bias_repeatability=0.02 deg/h")
    assert doc["requirement"]["met"] is False
    assert_matches(state, doc)
    assert "NOT met" in state["verdict"]["text"]
    assert browser.find_element("id", "whatif-verdict").get_attribute("class") == "whatif-verdict not-met"
    row = browser.find_element("css selector", 'tr.whatif-term[data-id="gyro.bias_repeatability"]')
    assert "whatif-changed" in row.get_attribute("class")

    path = full_page_screenshot(browser, "whatif.png")
    assert path.is_file() and path.stat().st_size > 0
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert external_requests(browser) == []

    # not a number: no verdict; back to the spec's values: the spec's budget again
    type_value(browser, "gyro.bias_repeatability", "0.0x")
    assert browser.find_element("id", "whatif-verdict").text == "Enter a number in every field."
    browser.find_element("id", "whatif-reset").click()
    assert_matches(page_state(browser), cli_json(tmp_path, BALANCED))


def test_the_page_the_cli_writes_has_a_working_whatif(tmp_path, browser):
    """End to end: ``gyroreq report specs/cyclone4.yaml --format html`` (a quicker spec than
    balanced.yaml, whose strict-model curves take the CLI some 15 s)."""
    open_report(browser, tmp_path, CYCLONE4)
    assert_matches(page_state(browser), cli_json(tmp_path, CYCLONE4))
    type_value(browser, "gyro.bias_repeatability", "0.004")
    doc = cli_json(tmp_path, CYCLONE4, "gyro.bias_repeatability=0.004 deg/h")
    assert doc["requirement"]["met"] is False
    assert_matches(page_state(browser), doc)
    assert external_requests(browser) == []


def test_whatif_sets_a_term_the_spec_does_not_give(tmp_path, browser):
    before = cli_json(tmp_path, NORTH_FINDER)
    term = next(t for t in before["terms"] if t["id"] == "gyro.in_run_bias")
    assert not term["given"] and term["tolerance_unit"] == "deg/h"
    open_document(browser, tmp_path, before)
    assert browser.find_element("id", "whatif-input-gyro.in_run_bias").get_attribute("value") == "0"
    type_value(browser, "gyro.in_run_bias", "0.005")
    doc = cli_json(tmp_path, NORTH_FINDER, "gyro.in_run_bias=0.005 deg/h")
    assert doc["requirement"]["met"] is True
    assert_matches(page_state(browser), doc)


def test_whatif_keeps_the_statistical_levels(tmp_path, browser):
    """A value given at 3σ is typed at 3σ; a term not given at 1σ (like a spec value), under a
    95 % requirement whose figures are at 1.96σ."""
    text = BALANCED.read_text(encoding="utf-8")
    for old, new in (("  sigma: 1\n", "  confidence: 0.95\n"),
                     ("bias_repeatability: 0.001 deg/h",
                      "bias_repeatability: {value: 0.003, unit: deg/h, sigma: 3}"),
                     ("    quantization: 0.3 m/s\n", "")):
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    spec = tmp_path / "levels.yaml"
    spec.write_text(text, encoding="utf-8")
    before = cli_json(tmp_path, spec)
    assert [t["sigma_given"] for t in before["terms"][:2]] == [3, 1]
    assert before["statistical_level"] == "95 % (1.96σ)"
    open_document(browser, tmp_path, before)
    assert_matches(page_state(browser), before)
    unit = 'tr.whatif-term[data-id="{}"] td:nth-child(4)'
    # the unit as a person reads it (Unicode), no longer as typed (deg/h)
    assert browser.find_element("css selector", unit.format("gyro.bias_repeatability")).text == "°/h (3σ)"
    assert browser.find_element("css selector", unit.format("accel.quantization")).text == "m/s (1σ)"
    type_value(browser, "gyro.bias_repeatability", "0.06")
    type_value(browser, "accel.quantization", "0,5")  # a decimal comma is accepted
    doc = cli_json(tmp_path, spec, "gyro.bias_repeatability={value: 0.06, unit: deg/h, sigma: 3}",
                   "accel.quantization=0.5 m/s")
    assert_matches(page_state(browser), doc)


def test_whatif_labels_in_russian(tmp_path, browser):
    open_document(browser, tmp_path, cli_json(tmp_path, BALANCED), "ru")
    assert browser.find_element("css selector", "#whatif h2").text == "Что если"
    type_value(browser, "gyro.bias_repeatability", "0.02")
    assert "НЕ выполнено" in browser.find_element("id", "whatif-verdict").text
