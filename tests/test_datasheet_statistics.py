"""A datasheet value's ``statistic`` as printed, per-axis values, evidence and condition."""

import copy
import math

import pytest
import yaml

from gyroreq.errors import InputError
from gyroreq.inputs.datasheet import load_datasheet

DEG_H = math.radians(1) / 3600
G0 = 9.80665
SHEET = {
    "gyroreq_datasheet": 1, "vendor": "Test", "model": "T1", "kind": "imu", "technology": "MEMS",
    "grade": "tactical",
    "source": {"title": "t", "url": "https://example.com", "revision": "A", "date": "2024"},
    "sigma_map": {"typ": 1},
    "sensors": {"gyro": {"bias_repeatability": {"value": 1.0, "unit": "deg/h", "as_published": "1"}},
                "accel": {}},
}


def sheet_with(tmp_path, **value):
    data = copy.deepcopy(SHEET)
    data["sensors"]["gyro"]["bias_repeatability"].update(value)
    path = tmp_path / "sheet.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    return path


@pytest.mark.parametrize(("statistic", "one_sigma"), [
    ("1sigma", 1.0),                    # the value is 1σ
    ("typ", 1.0),                       # sigma_map: {typ: 1}
    ("min_max_3sigma", 1.0 / 3),        # ±3σ limits: σ = limit/3
    ("limit", 1.0 / math.sqrt(3)),      # a bound ±a read as uniform: σ = a/√3
    ("rms_over_temperature", 1.0),      # an RMS is a σ
    ("fitted", 1.0),
])
def test_statistic_sets_the_level(tmp_path, statistic, one_sigma):
    extra = {"fit": FIT} if statistic == "fitted" else {}
    value = load_datasheet(sheet_with(tmp_path, statistic=statistic, **extra)
                           ).values["gyro.bias_repeatability"]
    assert value.at_level(1.0) == pytest.approx(one_sigma * DEG_H, rel=1e-12)
    assert value.statistic == statistic


def test_per_axis_values_use_the_worst_axis_and_say_so(tmp_path):
    path = sheet_with(tmp_path, value={"x": 0.5, "y": 2.0, "z": 1.0}, evidence="production-tested",
                      condition="full temperature range")
    value = load_datasheet(path).values["gyro.bias_repeatability"]
    assert value.at_level(1.0) == pytest.approx(2.0 * DEG_H, rel=1e-12)
    assert "worst (y)" in value.assumption
    assert (value.evidence, value.condition) == ("production-tested", "full temperature range")


FIT = {"interval": [0.9, 1.2], "confidence": 0.683, "tau_range": ["0.1 s", "20 min"],
       "record": "3 h", "samples": 1080000, "log": "gyro.csv"}


def test_fit_provenance_is_kept_in_seconds(tmp_path):
    value = load_datasheet(sheet_with(tmp_path, statistic="fitted", fit=FIT)
                           ).values["gyro.bias_repeatability"]
    assert value.fit.interval == (0.9, 1.2) and value.fit.confidence == 0.683
    assert value.fit.tau_range_s == (0.1, 1200.0) and value.fit.record_s == 10800.0
    assert value.fit.samples == 1080000 and value.fit.log == "gyro.csv"
    assert "68.3% interval 0.9–1.2 deg/h" in value.fit.describe("deg/h")


@pytest.mark.parametrize(("change", "fragment"), [
    ({"statistic": "median"}, "statistic"),
    ({"statistic": "fitted"}, "fit: a fitted value needs its provenance"),
    ({"statistic": "1sigma", "fit": FIT}, "fit: 'fit' describes a fitted value"),
    ({"statistic": "fitted", "fit": {**FIT, "interval": [1.1, 1.2]}}, "fit.interval: expected low"),
    ({"statistic": "fitted", "fit": {**FIT, "tau_range": ["10 s", "1 s"]}}, "fit.tau_range"),
    ({"statistic": "fitted", "fit": {**FIT, "tau_range": ["1 m", "10 s"]}}, "fit.tau_range"),
    ({"statistic": "fitted", "fit": {**FIT, "record": "10 min"}}, "fit.record: the record"),
    ({"statistic": "fitted", "fit": {**FIT, "confidence": 68.3}}, "fit.confidence"),
    ({"statistic": "fitted", "fit": {k: v for k, v in FIT.items() if k != "record"}}, "record"),
    ({"statistic": "1sigma", "sigma": 1}, "either sigma or statistic"),
    ({"evidence": "hearsay"}, "evidence"),
    ({"value": {"x": -1, "y": 1, "z": 1}}, "value"),
])
def test_bad_statistic_fields(tmp_path, change, fragment):
    with pytest.raises(InputError) as info:
        load_datasheet(sheet_with(tmp_path, **change))
    assert "sensors.gyro.bias_repeatability" in str(info.value) and fragment in str(info.value)


@pytest.mark.parametrize(("density", "warned"), [
    ("6 deg/h/sqrt(Hz)", False),     # 0.1 deg/√h as a two-sided density: agrees
    ("8.49 deg/h/sqrt(Hz)", False),  # √2 × 6: agrees as a one-sided density
    ("7.2 deg/h/sqrt(Hz)", True),    # 1.2× two-sided, 0.85× one-sided: neither within 10 %
])
def test_arw_and_density_are_cross_checked(tmp_path, density, warned):
    data = copy.deepcopy(SHEET)
    data["sensors"]["gyro"]["random_walk"] = {"value": 0.1, "unit": "deg/sqrt(h)",
                                              "kind": "angle_random_walk", "as_published": "ARW 0.1"}
    number, unit = density.split(" ")
    data["other"] = [{"name": "rate noise density", "as_published": density, "value": float(number),
                      "unit": unit}]
    path = tmp_path / "sheet.yaml"
    path.write_text(yaml.safe_dump(data))
    warnings = load_datasheet(path).warnings
    assert bool(warnings) == warned
    if warned:
        assert "more than 10 % apart" in warnings[0] and str(path) in warnings[0]
