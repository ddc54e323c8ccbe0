"""``--set FIELD=VALUE``: a what-if equals the same edit made in the YAML file, on every command."""

from __future__ import annotations

import json

import pytest
import yaml
from conftest import ROOT, one_line

from gyroreq.cli import main

BALANCED = ROOT / "specs" / "balanced.yaml"


def edited(tmp_path, changes: dict) -> str:
    """The balanced spec with ``changes`` ({dotted field: value}) written into its YAML."""
    data = yaml.safe_load(BALANCED.read_text(encoding="utf-8"))
    for dotted, value in changes.items():
        node = data
        *parents, last = dotted.split(".")
        for key in parents:
            node = node.setdefault(key, {})
        node[last] = value
    path = tmp_path / "edited.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    return str(path)


def run_json(tmp_path, argv: list[str], name: str) -> dict:
    out = tmp_path / f"{name}.json"
    main([*argv, "-o", str(out)])
    return json.loads(out.read_text(encoding="utf-8"))


def test_report_what_if_equals_the_edited_file(tmp_path):
    changes = {"sensors.gyro.bias_repeatability": "0.005 deg/h", "site.latitude": "60 deg",
               "alignment.time": "10 min"}
    by_set = run_json(tmp_path, ["report", str(BALANCED), "--set",
                                 "gyro.bias_repeatability=0.005 deg/h",  # a term id: sensors.…
                                 "--set", "site.latitude=60 deg",
                                 "--set", "alignment.time='10 min'"], "set")
    by_file = run_json(tmp_path, ["report", edited(tmp_path, changes)], "file")
    assert by_set["operating_point"] == by_file["operating_point"]
    for a, b in zip(by_set["terms"], by_file["terms"], strict=True):
        assert a["id"] == b["id"] and a["azimuth_error_arcmin"] == b["azimuth_error_arcmin"]
        assert a.get("tolerance") == b.get("tolerance")
    assert by_set["total"] == by_file["total"]
    plain = run_json(tmp_path, ["report", str(BALANCED)], "plain")
    assert plain["total"] != by_set["total"]  # the what-if changed something


def test_every_command_takes_the_what_if(tmp_path, capsys):
    # check: a 3′ spec that passes fails when the requirement is 0.1′
    assert main(["check", str(BALANCED)]) == 0
    assert main(["check", str(BALANCED), "--set", "requirement.azimuth=0.1 arcmin"]) == 1
    capsys.readouterr()
    # compare: the candidates are judged at the changed latitude
    spec = ROOT / "specs" / "compare-45N.yaml"
    doc = run_json(tmp_path, ["compare", str(spec), "--set", "site.latitude=30 deg"], "cmp")
    assert doc["operating_point"]["latitude_deg"] == pytest.approx(30.0)
    # simulate: the changed alignment time is simulated
    doc = run_json(tmp_path, ["simulate", str(BALANCED), "--runs", "20", "--rate", "5",
                              "--set", "alignment.time=2 min"], "sim")
    assert doc["operating_point"]["alignment_time_s"] == pytest.approx(120.0)
    # sweep: the what-if applies to every point
    doc = run_json(tmp_path, ["sweep", str(BALANCED), "--over", "alignment.time", "--from", "1 min",
                              "--to", "4 min", "--steps", "2", "--set", "site.latitude=20 deg"],
                   "sweep")
    assert doc["operating_point"]["latitude_deg"] == pytest.approx(20.0)


@pytest.mark.parametrize(("option", "fragment"), [
    ("gyro.nonsense=1 deg/h", "sensors.gyro has no field 'nonsense'"),
    ("sité.latitude=1 deg", "the spec has no field 'sité'"),
    ("gyro.bias_repeatability=5 m", "expected an angular rate"),
    ("site.latitude=2 s", "expected an angle"),
    ("site.latitude", "expected FIELD=VALUE"),
    ("=3", "expected FIELD=VALUE"),
    ("site..latitude=1 deg", "expected a dotted field"),
    ("candidates=catalogue:x", "candidates is a list"),
    ("allocation.scenarios.name=x", "allocation.scenarios is a list"),
    ("site.latitude=.nan", "expected a finite number"),
    ("site.latitude=[1 deg, 2 deg, 3 deg]", "site.latitude"),
    ("site.latitude=95 deg", "poles"),
    ("alignment.positions=7", "unknown procedure"),
    ("site.latitude={a: 1", "--set"),
])
def test_bad_what_ifs_exit_2_with_one_line(tmp_path, capsys, option, fragment):
    out = tmp_path / "r.md"
    assert main(["report", str(BALANCED), "--set", option, "-o", str(out)]) == 2
    line = one_line(capsys)
    assert "--set" in line and fragment in line, line
    assert not out.exists()


def test_dpi_sets_the_png_resolution(tmp_path, capsys):
    """A PNG written at --dpi 60 has half the pixels per side of one at --dpi 120."""
    from PIL import Image

    sizes = {}
    for dpi in (60, 120):
        png = tmp_path / f"h{dpi}.png"
        assert main(["simulate", str(BALANCED), "--runs", "20", "--rate", "5", "--plot", str(png),
                     "--dpi", str(dpi), "-o", str(tmp_path / "s.json")]) in (0, 1)
        sizes[dpi] = Image.open(png).size
    assert sizes[120][0] == 2 * sizes[60][0] and sizes[120][1] == 2 * sizes[60][1]
    for bad in ("0", "5000", "nan"):
        assert main(["simulate", str(BALANCED), "--runs", "5", "--plot", str(tmp_path / "x.png"),
                     "--dpi", bad]) == 2
        assert "--dpi" in one_line(capsys)
