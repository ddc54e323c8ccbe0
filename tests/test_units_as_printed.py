"""Units as IMU datasheets print them, each converted to the value worked out by hand."""

import math

import pytest

from gyroreq.cli import main
from gyroreq.errors import InputError
from gyroreq.inputs.units import convert

DEG = math.pi / 180
G0 = 9.80665
ARW = "[angle] / [time] ** 0.5"
RATE = "[angle] / [time]"
ACCEL = "[length] / [time] ** 2"
VRW_DENSITY = "[length] / [time] ** 1.5"

SPELLINGS = [
    ("0.1 deg/rt-hr", ARW, 0.1 * DEG / 60),               # 1 deg/√h = 1/60 deg/√s
    ("0.1 deg/rthr", ARW, 0.1 * DEG / 60),
    ("0.1 deg/root-hr", ARW, 0.1 * DEG / 60),
    ("6 deg/hr/rt-Hz", ARW, 0.1 * DEG / 60),               # 1 deg/√h = 60 deg/h/√Hz
    ("25 ug/rt-Hz", VRW_DENSITY, 25e-6 * G0),              # 1 m/s²/√Hz = 1 m/s/√s
    ("50 micro-g", ACCEL, 50e-6 * G0),
    ("2 milli-g", ACCEL, 2e-3 * G0),
    ("3 mG", ACCEL, 3e-3 * G0),                            # mG: milli-g in IMU datasheets
    ("10 °/hr", RATE, 10 * DEG / 3600),
    ("5 dph", RATE, 5 * DEG / 3600),
    ("0.5 deg/h/sqrt(Hz)", ARW, 0.5 / 60 * DEG / 60),
]


@pytest.mark.parametrize(("text", "dimension", "si"), SPELLINGS, ids=[s[0] for s in SPELLINGS])
def test_datasheet_spellings(text, dimension, si):
    assert convert(text, dimension, field="x").value_si == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize(("text", "si"), [("0.1 %", 1e-3), ("500 ppm", 5e-4), ("2 permille", 2e-3)])
def test_misalignment_as_cross_axis_sensitivity(text, si):
    """A cross-axis sensitivity of 1 % is a skew of 0.01 rad (small angle)."""
    assert convert(text, "[angle]", field="sensors.gyro.misalignment").value_si == pytest.approx(si)


def test_a_ratio_for_a_rate_names_the_unit_instead_of_saying_no_unit():
    with pytest.raises(InputError) as info:
        convert("5 ppm", RATE, field="sensors.gyro.bias_repeatability")
    assert "'ppm' is a dimensionless ratio" in str(info.value) and "no unit" not in str(info.value)
    with pytest.raises(InputError, match="ratio"):
        convert("1 %", "[angle]", field="alignment.max_tilt")  # only misalignments take a ratio


def test_datasheet_where_a_spec_is_expected_and_the_reverse(capsys):
    from conftest import ROOT

    sheet = ROOT / "specs" / "datasheets" / "honeywell-hg1700.yaml"
    spec = ROOT / "specs" / "cyclone4.yaml"
    assert main(["report", str(sheet)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "this is a datasheet" in err and str(sheet) in err
    assert main(["compare", str(ROOT / "specs" / "compare-45N.yaml"), str(spec)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "this is a spec" in err and str(spec) in err


def test_report_with_the_sensors_of_a_datasheet(capsys):
    """The HG1700's 1 °/h bias (1σ) at 45°, level-free worst heading: the σ reading of three
    gyros' biases, the same figure compare gives for that candidate."""
    import json

    from conftest import ROOT

    from gyroreq.analyses.compare import compare, single
    from gyroreq.inputs.datasheet import load_datasheet
    from gyroreq.inputs.spec import load_spec

    spec_path = ROOT / "specs" / "compare-45N.yaml"
    sheet = ROOT / "specs" / "datasheets" / "honeywell-hg1700.yaml"
    assert main(["report", str(spec_path), "--sensors", str(sheet), "--format", "json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    cand = compare(load_spec(spec_path), [single(load_datasheet(sheet))]).candidates[0]
    assert doc["total"]["rss_arcmin"] == pytest.approx(cand.total * 10800 / math.pi, rel=1e-12)
    given = {t["id"] for t in doc["terms"] if t["given"]}
    assert given == set(load_datasheet(sheet).values)


def test_example_writes_a_spec_whose_candidates_come_from_the_bundled_catalogue(tmp_path, capsys):
    """`gyroreq example compare-45N` outside a checkout: candidates as catalogue:NAME."""
    import json

    out = tmp_path / "spec.yaml"
    assert main(["example", "compare-45N", "-o", str(out)]) == 0
    text = out.read_text()
    assert "catalogue:*" in text and "datasheets/" not in text.split("candidates:")[1]
    assert main(["compare", str(out), "--format", "json"]) == 1  # HG9900: met (partial)
    doc = json.loads(capsys.readouterr().out)
    from gyroreq.inputs.catalogue import catalogue_paths

    assert len(doc["candidates"]) == len(catalogue_paths("catalogue:*")) + 1  # and the pair
    assert main(["example", "no-such"]) == 2
    assert "no bundled example 'no-such'" in capsys.readouterr().err
