"""What an acceptance review found, each with the check that fails on the code before it.

* A report whose sensors make gyrocompassing impossible printed a readiness floor and a ΔA
  curve after saying that no azimuth error means anything.
* The validity sentence printed fractions such as "3.95e-21 %": below a thousandth of a per
  cent the figure is the integration's noise.
* ``compare --procedures`` named neither the table nor the vertical rate of the turned
  procedures, and ticked a candidate that meets the requirement only on the terms its
  datasheets state as met.
* A bound requirement that combines by RSS said "totals a linear sum" beside a verdict on
  the RSS.
"""

from __future__ import annotations

import json

from conftest import ROOT

from gyroreq.cli import main
from gyroreq.report.i18n import Translator

MEMS7 = """gyroreq: 1
name: 7 deg/h MEMS
site: {latitude: 45 deg}
alignment: {time: 10 min, max_tilt: 5 deg}
requirement: {azimuth: 3 arcmin}
sensors:
  gyro: {bias_repeatability: 7 deg/h, random_walk: 0.3 deg/sqrt(h)}
  accel: {bias_repeatability: 20 mg}
"""


def test_no_readiness_numbers_when_gyrocompassing_is_impossible(tmp_path, capsys):
    spec = tmp_path / "mems7.yaml"
    spec.write_text(MEMS7, encoding="utf-8")
    out = tmp_path / "r.md"
    assert main(["report", str(spec), "--solve-for", "alignment.time", "-o", str(out)]) == 1
    text = out.read_text(encoding="utf-8")
    assert "gyrocompassing_impossible" in json.dumps(_json(spec, capsys)["validity"])
    readiness = text[text.index("**Readiness time.**"):].split("\n\n")[0]
    assert "Not assessed: gyrocompassing is impossible" in readiness
    assert "Floor" not in text and "| T, s |" not in text


def _json(spec, capsys):
    main(["report", str(spec), "--format", "json"])
    return json.loads(capsys.readouterr().out)


def test_small_fractions_read_as_below_a_thousandth_of_a_percent():
    en, ru = Translator("en"), Translator("ru")
    assert en.fraction_percent(0.0) == "0"
    assert en.fraction_percent(3.95e-23) == "< 0.001"
    assert ru.fraction_percent(3.95e-23) == "< 0,001"
    assert en.fraction_percent(0.0123) == "1.23"


def test_compare_procedures_names_the_estimator_and_marks_a_partial_meet(tmp_path, capsys):
    spec = ROOT / "specs" / "compare-45N.yaml"
    assert main(["compare", str(spec), "--procedures", "1,2", "--format", "json"]) == 1
    doc = json.loads(capsys.readouterr().out)["procedures"]
    one, two = doc["procedures"]
    assert one["turns"] == 0 and one["vertical_rate"] == "measured"
    assert two["turns"] == 1 and two["table"] == "case" and two["vertical_rate"] == "known"
    best = doc["ranking"][0]
    assert best["name"] == "Honeywell HG9900"
    assert len(best["rows"]) == 2
    assert all(r["met"] is False and r["met_partial"] is True for r in best["rows"])
    out = tmp_path / "c.md"
    main(["compare", str(spec), "--procedures", "1,2", "-o", str(out)])
    text = out.read_text(encoding="utf-8")
    assert "`2`: 2 positions (0°, 180°)" in text and "vertical Earth rate taken as known" in text
    assert "✓ (partial)" in text


def test_a_bound_requirement_combined_by_rss_says_so(tmp_path):
    out = tmp_path / "b.md"
    main(["report", str(ROOT / "specs" / "balanced.yaml"), "--set", "requirement.statistic=bound",
          "-o", str(out)])
    text = out.read_text(encoding="utf-8")
    assert "requirement.combine: rss override the rules of the bound reading" in text


def test_settings_that_cannot_apply_are_said_to_have_no_effect(tmp_path, capsys):
    out = tmp_path / "w.md"
    main(["report", str(ROOT / "specs" / "balanced.yaml"), "--set", "alignment.table=levelled",
          "--set", "indexing.repeatability_law=cumulative", "-o", str(out)])
    err = capsys.readouterr().err
    assert "alignment.table: levelled has no effect: one position turns nothing" in err
    assert "sensors.indexing.repeatability_law has no effect: one position has no turn" in err
