"""The Python API and its example."""

import subprocess
import sys

import pytest
from conftest import HAND_ARCMIN, ROOT

import gyroreq


def test_budget_dataframe(cyclone4_path):
    df = gyroreq.budget(gyroreq.load_spec(cyclone4_path))
    assert len(df) == 11
    assert df.loc["gyro.bias_repeatability", "azimuth_error_arcmin"] == pytest.approx(
        HAND_ARCMIN["gyro.bias_repeatability"], abs=5e-3)
    assert df.loc["gyro.random_walk", "azimuth_error_arcmin"] == pytest.approx(
        HAND_ARCMIN["gyro.random_walk"], abs=5e-3)
    assert df.attrs["operating_point"]["latitude_deg"] == pytest.approx(57)
    assert df.attrs["total"]["rss_arcmin"] == pytest.approx((df["azimuth_error_arcmin"] ** 2).sum() ** 0.5)


def test_load_spec_from_mapping():
    spec = gyroreq.load_spec({"gyroreq": 1, "name": "m", "site": {"latitude": "30 deg"},
                              "alignment": {"time": "5 min"},
                              "sensors": {"gyro": {"bias_repeatability": "0.01 deg/h"}}})
    df = gyroreq.budget(spec)
    assert df.loc["gyro.bias_repeatability", "value_si"] == pytest.approx(4.848137e-8, rel=1e-6)


def test_example_runs():
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / "budget_api.py")],
                          capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "gyro.bias_repeatability" in proc.stdout and "RSS total" in proc.stdout


# --------------------------------------------------------------------------- every command

import json  # noqa: E402
import math  # noqa: E402

import gyroreq.api  # noqa: E402
from gyroreq.cli import main  # noqa: E402

BALANCED = str(ROOT / "specs" / "balanced.yaml")


def cli_json(tmp_path, *argv: str) -> dict:
    out = tmp_path / "out.json"
    main([*argv, "-o", str(out)])
    return json.loads(out.read_text(encoding="utf-8"))


def test_allocate_and_report_match_the_cli(tmp_path):
    doc = cli_json(tmp_path, "report", BALANCED, "--set", "site.latitude=40 deg")
    table = gyroreq.allocate(BALANCED, set=["site.latitude=40 deg"]).table
    rows = [t for t in doc["terms"] if "tolerance_si" in t]
    assert list(table.index) == [t["id"] for t in rows]
    for t in rows:
        assert table.loc[t["id"], "tolerance"] == pytest.approx(t["tolerance"], rel=1e-12)
        assert table.loc[t["id"], "tolerance_unit"] == t["tolerance_unit"]
    assert table.attrs["statistical_level"] == "1σ"
    result = gyroreq.api.report(BALANCED, set=["gyro.bias_repeatability=0.02 deg/h"])
    assert result.met is False and result.table.loc["gyro.bias_repeatability", "value"] == 0.02


def test_compare_sweep_diff_match_the_cli(tmp_path):
    spec = str(ROOT / "specs" / "compare-45N.yaml")
    doc = cli_json(tmp_path, "compare", spec)
    table = gyroreq.compare(spec).table
    assert list(table["name"]) == [c["name"] for c in doc["candidates"]]
    assert list(table["rank"]) == list(range(1, len(doc["candidates"]) + 1))
    sweep_doc = cli_json(tmp_path, "sweep", BALANCED, "--over", "alignment.time", "--from",
                         "2 min", "--to", "20 min", "--steps", "4", "--log")
    points = gyroreq.sweep(BALANCED, "alignment.time", "2 min", "20 min", steps=4, log=True).table
    assert list(points["total_rss_arcmin"]) == pytest.approx(
        [p["total_rss_arcmin"] for p in sweep_doc["points"]], rel=1e-12)
    same = gyroreq.diff(BALANCED, BALANCED)
    assert same.table.empty and same.document["verdict"]["worse"] is False


def test_simulate_is_the_cli_run(tmp_path):
    doc = cli_json(tmp_path, "simulate", BALANCED, "--runs", "40", "--rate", "5", "--seed", "7")
    result = gyroreq.simulate(BALANCED, runs=40, seed=7, rate_hz=5)
    assert result.document["simulated"] == doc["simulated"]
    assert list(result.table.index) == [t["id"] for t in doc["terms"]]


def test_load_datasheet_table():
    result = gyroreq.load_datasheet(str(ROOT / "specs" / "datasheets" / "honeywell-hg9900.yaml"))
    row = result.table.loc["gyro.bias_repeatability"]
    assert row["unit"] == "deg/h"
    assert row["value_si"] == pytest.approx(row["value"] * math.pi / 180 / 3600, rel=1e-12)
    assert result.extra["datasheet"].vendor == result.document["vendor"] == "Honeywell"


def test_commands_example_runs():
    proc = subprocess.run([sys.executable, str(ROOT / "examples" / "commands_api.py")],
                          capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "what-if RSS total" in proc.stdout and "readiness_s" in proc.stdout
