"""``gyroreq diff OLD NEW``: what changed, and exit 1 when the verdict got worse."""

from __future__ import annotations

import json

import pytest
import yaml
from conftest import ROOT, one_line

from gyroreq.cli import main

BALANCED = ROOT / "specs" / "balanced.yaml"


def variant(tmp_path, name: str, **sensors: str) -> str:
    data = yaml.safe_load(BALANCED.read_text(encoding="utf-8"))
    for key, value in sensors.items():
        group, term = key.split("__")
        data["sensors"][group][term] = value
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    return str(path)


def diff_json(tmp_path, old: str, new: str) -> tuple[int, dict]:
    out = tmp_path / "d.json"
    code = main(["diff", old, new, "-o", str(out)])
    return code, json.loads(out.read_text(encoding="utf-8"))


def test_identical_specs_have_no_difference(tmp_path):
    code, doc = diff_json(tmp_path, str(BALANCED), variant(tmp_path, "same"))
    assert code == 0 and doc["terms"] == [] and doc["operating_point"] == []
    assert doc["verdict"] == {"old": "met", "new": "met", "worse": False}


def test_a_worse_verdict_exits_1_and_lists_the_change(tmp_path):
    new = variant(tmp_path, "worse", gyro__bias_repeatability="0.02 deg/h")
    code, doc = diff_json(tmp_path, str(BALANCED), new)
    assert code == 1 and doc["verdict"]["worse"] and doc["verdict"]["new"] == "not_met"
    (row,) = doc["terms"]
    assert row["id"] == "gyro.bias_repeatability"
    assert (row["value_old"], row["value_new"]) == (0.001, 0.02)
    # ΔA is linear in the value: 20× the value, 20× the error
    assert row["azimuth_error_arcmin_new"] == pytest.approx(20 * row["azimuth_error_arcmin_old"])
    assert doc["total"]["rss_arcmin_new"] > 3.0 > doc["total"]["rss_arcmin_old"]
    assert main(["diff", new, str(BALANCED)]) == 0  # the reverse is an improvement


def test_stored_json_report_and_spec_give_the_same_diff(tmp_path):
    stored = tmp_path / "old.json"
    main(["report", str(BALANCED), "-o", str(stored)])
    new = variant(tmp_path, "new", accel__scale_factor="800 ppm")
    _, from_spec = diff_json(tmp_path, str(BALANCED), new)
    _, from_json = diff_json(tmp_path, str(stored), new)
    assert from_spec["terms"] == from_json["terms"] and from_spec["total"] == from_json["total"]
    assert [t["id"] for t in from_spec["terms"]] == ["accel.scale_factor"]


def test_operating_point_changes_are_listed(tmp_path):
    data = yaml.safe_load(BALANCED.read_text(encoding="utf-8"))
    data["site"]["latitude"] = "60 deg"
    data["alignment"]["positions"] = 2
    path = tmp_path / "moved.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    _, doc = diff_json(tmp_path, str(BALANCED), str(path))
    fields = {f["field"]: (f["old"], f["new"]) for f in doc["operating_point"]}
    assert fields["latitude_deg"][1] == pytest.approx(60.0) and fields["procedure"] == ("1", "2")
    md = tmp_path / "d.md"
    main(["diff", str(BALANCED), str(path), "-o", str(md)])
    assert "`procedure` | 1 | 2" in md.read_text(encoding="utf-8")


@pytest.mark.parametrize(("other", "fragment"), [
    (ROOT / "specs" / "datasheets" / "honeywell-hg9900.yaml", "datasheet"),
    ("missing.yaml", "not found"),
])
def test_diff_refuses_what_is_not_a_spec(tmp_path, capsys, other, fragment):
    assert main(["diff", str(BALANCED), str(other)]) == 2
    assert fragment in one_line(capsys)


def test_diff_refuses_a_compare_json(tmp_path, capsys):
    cmp = tmp_path / "c.json"
    main(["compare", str(ROOT / "specs" / "compare-45N.yaml"), "-o", str(cmp)])
    capsys.readouterr()
    assert main(["diff", str(BALANCED), str(cmp)]) == 2
    assert "compare document" in one_line(capsys)


def test_html_diff(tmp_path):
    new = variant(tmp_path, "worse", gyro__bias_repeatability="0.02 deg/h")
    out = tmp_path / "d.html"
    assert main(["diff", str(BALANCED), new, "-o", str(out)]) == 1
    page = out.read_text(encoding="utf-8")
    assert page.startswith("<!DOCTYPE html>") and 'data-id="gyro.bias_repeatability"' in page
    # the verdicts are written in words (not_met → "not met"), as in every language
    assert 'class="verdict not-met"' in page and "met → not met" in page
