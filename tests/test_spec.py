"""Spec loading: a good spec in SI with defaults, and one test per kind of bad input."""

from __future__ import annotations

import copy
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from gyroreq.errors import InputError
from gyroreq.inputs.spec import GivenValue, Requirement, Spec, load_spec, to_level
from gyroreq.model.earth import NORMAL_GRAVITY_FORMULA, normal_gravity
from gyroreq.terms import CORE_TERM_IDS, TERM_IDS

ROOT = Path(__file__).resolve().parents[1]
ARCMIN = math.pi / (180 * 60)
ARCSEC = ARCMIN / 60
DEG_PER_H = math.pi / 180 / 3600

MINIMAL: dict[str, Any] = {
    "gyroreq": 1,
    "name": "minimal",
    "site": {"latitude": "57 deg"},
    "alignment": {"time": "6 min"},
}

FULL: dict[str, Any] = {
    "gyroreq": 1,
    "name": "full",
    "notes": "test spec",
    "site": {"latitude": "57 deg", "gravity": "9.81 m/s^2"},
    "alignment": {"time": "6 min", "max_tilt": "5 deg", "heading": "0 deg",
                  "configuration": "three-axis"},
    "model": {"form": "paper", "axes": "worst", "in_run_weight": 0.5, "quantization": "paper"},
    "requirement": {"azimuth": "3 arcmin", "combine": "rss", "sigma": 1},
    "sensors": {
        "gyro": {"bias_repeatability": "0.01 deg/h", "in_run_bias": "0.01 deg/h",
                 "scale_factor": "10 ppm", "misalignment": "15 arcsec",
                 "quantization": "0.5 arcsec", "random_walk": "0.001 deg/sqrt(h)"},
        "accel": {"bias_repeatability": "1e-3 m/s^2", "in_run_bias": "3e-4 m/s^2",
                  "scale_factor": "100 ppm", "misalignment": "15 arcsec",
                  "quantization": "1e-4 m/s"},
    },
}


def write(tmp_path: Path, data: dict[str, Any] | str, name: str = "spec.yaml") -> Path:
    path = tmp_path / name
    text = data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False)
    path.write_text(text, encoding="utf-8")
    return path


def with_(base: dict[str, Any], dotted: str, value: object) -> dict[str, Any]:
    """A deep copy of ``base`` with ``dotted`` set to ``value`` (``DELETE`` removes it)."""
    data = copy.deepcopy(base)
    *parents, last = dotted.split(".")
    node = data
    for key in parents:
        node = node.setdefault(key, {})
    if value is DELETE:
        del node[last]
    else:
        node[last] = value
    return data


DELETE = object()


# ----------------------------------------------------------------- good specs

def test_cyclone4_round_trip(cyclone4_path: Path) -> None:
    spec = load_spec(cyclone4_path)
    assert spec.name == "Cyclone-4 SINS alignment (paper, Table 1)"
    assert spec.file == str(cyclone4_path)
    assert spec.op.latitude == pytest.approx(math.radians(57))
    assert spec.op.alignment_time == 360.0
    assert spec.op.max_tilt == pytest.approx(math.radians(5))
    assert spec.op.heading == 0.0
    assert spec.op.configuration == "three-axis"
    assert spec.op.gravity == 9.81 and spec.gravity_source == "given"
    assert (spec.options.form, spec.options.axes, spec.options.quantization) == \
        ("paper", "worst", "paper")
    assert spec.options.in_run_factor == 0.5 and spec.options.algorithm == "arcsin-arccos"
    assert spec.requirement == Requirement(azimuth=pytest.approx(3 * ARCMIN), combine="rss",
                                           sigma=1.0)
    expected = {"gyro.bias_repeatability": 0.01 * DEG_PER_H, "gyro.in_run_bias": 0.01 * DEG_PER_H,
                "gyro.scale_factor": 1e-5, "gyro.misalignment": 15 * ARCSEC,
                "gyro.quantization": 0.5 * ARCSEC, "gyro.random_walk": 0.001 * math.radians(1) / 60,
                "accel.bias_repeatability": 1e-3, "accel.in_run_bias": 3e-4,
                "accel.scale_factor": 1e-4, "accel.misalignment": 15 * ARCSEC,
                "accel.quantization": 1e-4}
    np.testing.assert_allclose(spec.values_si(), [expected.get(t, 0.0) for t in TERM_IDS], rtol=1e-12)
    assert [t for t, g in zip(TERM_IDS, spec.given_mask(), strict=True) if g] == list(CORE_TERM_IDS)
    assert list(spec.sensors) == list(CORE_TERM_IDS)
    assert spec.warnings == []


def test_given_values_keep_unit_and_line(cyclone4_path: Path) -> None:
    spec = load_spec(cyclone4_path)
    bias = spec.sensors["gyro.bias_repeatability"]
    assert (bias.value, bias.unit, bias.sigma) == (0.01, "deg/h", 1.0)
    text = cyclone4_path.read_text().splitlines()
    assert "bias_repeatability: 0.01 deg/h" in text[bias.line - 1]
    assert spec.lines["sensors.gyro.random_walk"] == spec.sensors["gyro.random_walk"].line
    assert "latitude" in text[spec.lines["site.latitude"] - 1]


def test_defaults(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, MINIMAL))
    # the requirement's default statistic is sigma: RSS over axes, a pulse count at its 1σ
    assert (spec.options.form, spec.options.axes, spec.options.quantization) == \
        ("strict", "rss", "sigma")
    assert spec.options.in_run_weight is None and spec.options.in_run == "ramp"
    assert spec.options.in_run_factor == 0.5 and spec.options.algorithm == "atan2"
    assert spec.options.repeatability_law == "independent"  # the conservative one
    assert spec.op.heading is None
    assert spec.op.max_tilt == pytest.approx(math.radians(5))
    assert spec.op.configuration == "three-axis"
    assert spec.requirement is None
    assert spec.notes is None
    assert spec.sensors == {}
    assert not spec.given_mask().any()
    np.testing.assert_array_equal(spec.values_si(), np.zeros(len(TERM_IDS)))


@pytest.mark.parametrize("law", ["independent", "cumulative"])
def test_repeatability_law_is_read_beside_its_term(tmp_path: Path, law: str) -> None:
    data = with_(MINIMAL, "sensors.indexing", {"repeatability": "0.01 deg/h",
                                               "repeatability_law": law})
    spec = load_spec(write(tmp_path, data))
    assert spec.options.repeatability_law == law
    assert set(spec.sensors) == {"indexing.repeatability"}
    assert spec.sensors["indexing.repeatability"].value_si == pytest.approx(0.01 * DEG_PER_H)


def test_gravity_default_is_normal_gravity(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, MINIMAL))
    assert spec.op.gravity == pytest.approx(9.8168, abs=1e-4)
    assert spec.op.gravity == normal_gravity(math.radians(57))
    assert spec.gravity_source == NORMAL_GRAVITY_FORMULA


def test_requirement_defaults(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, with_(MINIMAL, "requirement", {"azimuth": "3 arcmin"})))
    assert spec.requirement == Requirement(pytest.approx(3 * ARCMIN), "rss", 1.0)


def test_sensor_term_absent_is_zero_and_not_given(tmp_path: Path) -> None:
    data = with_(FULL, "sensors.gyro.random_walk", DELETE)
    spec = load_spec(write(tmp_path, data))
    assert "gyro.random_walk" not in spec.sensors
    i = TERM_IDS.index("gyro.random_walk")
    assert spec.values_si()[i] == 0.0 and not spec.given_mask()[i]
    assert spec.given_mask().sum() == 10


def test_three_sigma_value_converted_to_requirement_level(tmp_path: Path) -> None:
    data = with_(FULL, "sensors.gyro.bias_repeatability",
                 {"value": 0.03, "unit": "deg/h", "sigma": 3})
    spec = load_spec(write(tmp_path, data))
    bias = spec.sensors["gyro.bias_repeatability"]
    assert bias == GivenValue("gyro.bias_repeatability", 0.03, "deg/h", 3.0,
                              pytest.approx(0.03 * DEG_PER_H), pytest.approx(0.01 * DEG_PER_H),
                              bias.line)
    assert spec.values_si()[0] == pytest.approx(0.01 * DEG_PER_H)


def test_values_follow_a_three_sigma_requirement(tmp_path: Path) -> None:
    data = with_(FULL, "requirement.sigma", 3)
    spec = load_spec(write(tmp_path, data))
    assert spec.values_si()[0] == pytest.approx(0.03 * DEG_PER_H)
    assert spec.sensors["gyro.bias_repeatability"].value_si == pytest.approx(0.01 * DEG_PER_H)


def test_uniform_bound_is_a_over_sqrt3(tmp_path: Path) -> None:
    data = with_(FULL, "sensors.accel.misalignment",
                 {"value": 15 * math.sqrt(3), "unit": "arcsec", "sigma": "bound"})
    spec = load_spec(write(tmp_path, data))
    given = spec.sensors["accel.misalignment"]
    assert given.sigma == "bound"
    assert given.value_si_req == pytest.approx(15 * ARCSEC)
    assert to_level(3.0, "bound", 3) == pytest.approx(3 * math.sqrt(3))
    assert to_level(3.0, 3, 1) == pytest.approx(1.0)


@pytest.mark.parametrize("value", [1e-5, "1e-5", "10 ppm", "0.001 %", {"value": 10, "unit": "ppm"},
                                   {"value": 1e-5}])
def test_scale_factor_spellings(tmp_path: Path, value: object) -> None:
    spec = load_spec(write(tmp_path, with_(FULL, "sensors.gyro.scale_factor", value)))
    assert spec.sensors["gyro.scale_factor"].value_si_req == pytest.approx(1e-5)


def test_bare_exponent_float_in_yaml(tmp_path: Path) -> None:
    text = yaml.safe_dump(FULL, sort_keys=False).replace("scale_factor: 10 ppm",
                                                         "scale_factor: 1e-5")
    spec = load_spec(write(tmp_path, text))
    assert spec.raw["sensors"]["gyro"]["scale_factor"] == 1e-5
    assert spec.sensors["gyro.scale_factor"].unit == ""


def test_zero_sensor_value_is_allowed(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, with_(FULL, "sensors.gyro.in_run_bias", "0 deg/h")))
    assert spec.sensors["gyro.in_run_bias"].value_si == 0.0
    assert spec.given_mask()[1]


def test_heading_worst_and_single_axis(tmp_path: Path) -> None:
    data = with_(with_(FULL, "alignment.heading", "worst"), "alignment.configuration",
                 "single-axis")
    spec = load_spec(write(tmp_path, data))
    assert spec.op.heading is None and spec.op.configuration == "single-axis"


def test_high_latitude_warns(tmp_path: Path) -> None:
    path = write(tmp_path, with_(MINIMAL, "site.latitude", "-85 deg"))
    spec = load_spec(path)
    assert len(spec.warnings) == 1
    assert str(path) in spec.warnings[0] and "site.latitude" in spec.warnings[0]
    assert "80" in spec.warnings[0]


def test_far_gravity_warns(tmp_path: Path) -> None:
    spec = load_spec(write(tmp_path, with_(MINIMAL, "site.gravity", "9.5 m/s^2")))
    assert spec.op.gravity == 9.5
    assert any("site.gravity" in w for w in spec.warnings)


def test_mapping_input_and_spec_passthrough() -> None:
    spec = load_spec(FULL)
    assert isinstance(spec, Spec) and spec.file is None and spec.lines == {}
    assert load_spec(spec) is spec
    assert spec.raw == FULL and spec.raw is not FULL
    with pytest.raises(InputError, match=r"^<input>: site\.latitude: "):
        load_spec(with_(FULL, "site.latitude", "91 deg"))
    with pytest.raises(InputError, match=r"^given\.yaml: name: "):
        load_spec(with_(FULL, "name", 1), file="given.yaml")


def test_extension_sections_are_accepted(tmp_path: Path) -> None:
    data = {**FULL, "allocation": {"objective": "balanced"}, "candidates": ["a.yaml"],
            "check": {"max_overspec": 20, "skip": {"balance": "accepted"}}}
    assert load_spec(write(tmp_path, data)).name == "full"


def test_jsonschema_is_imported_lazily() -> None:
    code = ("import sys, gyroreq.inputs.spec; assert 'jsonschema' not in sys.modules; "
            "import gyroreq.inputs.schema; gyroreq.inputs.schema.spec_schema(); "
            "assert 'jsonschema' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT,
                   env={"PYTHONPATH": str(ROOT), "PATH": ""})


# ----------------------------------------------------------------- bad specs

# (id, data (a mapping, or YAML text), field that must be named, message fragment)
BAD_FIELDS: list[tuple[str, dict[str, Any] | str, str, str]] = [
    ("unknown-top-key", {**FULL, "sensor": {}}, "sensor", "did you mean 'sensors'?"),
    ("unknown-term", with_(FULL, "sensors.gyro.bias_repeatabilty", "0.01 deg/h"),
     "sensors.gyro.bias_repeatabilty", "did you mean 'bias_repeatability'?"),
    ("unknown-value-key", with_(FULL, "sensors.gyro.bias_repeatability",
                                {"value": 0.01, "unit": "deg/h", "sigm": 3}),
     "sensors.gyro.bias_repeatability.sigm", "did you mean 'sigma'?"),
    ("missing-latitude", with_(FULL, "site.latitude", DELETE), "site.latitude",
     "missing required key 'latitude'"),
    ("missing-time", with_(FULL, "alignment.time", DELETE), "alignment.time",
     "missing required key 'time'"),
    ("missing-name", with_(FULL, "name", DELETE), "name", "missing required key 'name'"),
    ("missing-version", with_(FULL, "gyroreq", DELETE), "gyroreq",
     "missing required key 'gyroreq'"),
    ("missing-value-unit", with_(FULL, "sensors.gyro.in_run_bias", {"value": 0.01}),
     "sensors.gyro.in_run_bias.unit", "missing required key 'unit'"),
    ("type-name", with_(FULL, "name", 3), "name", "expected a string, got 3"),
    ("type-site", with_(FULL, "site", "57 deg"), "site", "expected a mapping"),
    ("type-weight", with_(FULL, "model.in_run_weight", "half"), "model.in_run_weight",
     "expected a number"),
    ("type-bool-ratio", with_(FULL, "sensors.gyro.scale_factor", True),
     "sensors.gyro.scale_factor", "got True"),
    ("wrong-dimension", with_(FULL, "sensors.gyro.bias_repeatability", "0.01 m/s"),
     "sensors.gyro.bias_repeatability",
     "expected an angular rate such as 'deg/h', got '0.01 m/s' ([length]/[time])"),
    ("angle-as-ratio", with_(FULL, "sensors.accel.scale_factor", "1 deg"),
     "sensors.accel.scale_factor", "([angle])"),
    ("mass-is-not-accel", with_(FULL, "sensors.accel.bias_repeatability", "1 gram"),
     "sensors.accel.bias_repeatability", "'gram' is not a known unit"),
    ("negative-sensor", with_(FULL, "sensors.gyro.bias_repeatability", "-0.01 deg/h"),
     "sensors.gyro.bias_repeatability", "non-negative"),
    ("requirement-half-turn", with_(FULL, "requirement.azimuth", "400 deg"), "requirement.azimuth",
     "below 180 deg"),
    ("zero-requirement", with_(FULL, "requirement.azimuth", "0 arcmin"),
     "requirement.azimuth", "expected a positive value"),
    ("zero-gravity", with_(FULL, "site.gravity", "0 m/s^2"), "site.gravity", "positive"),
    ("nan-string", with_(FULL, "sensors.gyro.in_run_bias", "nan deg/h"),
     "sensors.gyro.in_run_bias", "finite"),
    ("nan-mapping", with_(FULL, "sensors.accel.in_run_bias",
                          {"value": float("nan"), "unit": "m/s^2"}),
     "sensors.accel.in_run_bias.value", "finite"),
    ("inf-time", with_(FULL, "alignment.time", "inf s"), "alignment.time", "finite"),
    ("inf-ratio", with_(FULL, "sensors.gyro.scale_factor", float("inf")),
     "sensors.gyro.scale_factor", "finite"),
    ("unparsable-unit", with_(FULL, "sensors.gyro.in_run_bias", "0.01 dgr/h"),
     "sensors.gyro.in_run_bias", "unknown or unparsable unit 'dgr/h'"),
    ("unbalanced-unit", with_(FULL, "sensors.gyro.random_walk", "0.001 deg/sqrt(h"),
     "sensors.gyro.random_walk", "unbalanced parentheses"),
    ("no-number", with_(FULL, "site.latitude", "north"), "site.latitude",
     "no leading number"),
    ("bare-number-angle", with_(FULL, "site.latitude", 57), "site.latitude",
     "bare number 57 (a unit is required)"),
    ("latitude-pole", with_(FULL, "site.latitude", "90 deg"), "site.latitude",
     "gyrocompassing is impossible"),
    ("latitude-beyond", with_(FULL, "site.latitude", "-95 deg"), "site.latitude",
     "|latitude| < 90 deg"),
    ("time-zero", with_(FULL, "alignment.time", "0 s"), "alignment.time", "positive"),
    ("time-negative", with_(FULL, "alignment.time", "-1 min"), "alignment.time", "positive"),
    ("time-wrong-dimension", with_(FULL, "alignment.time", "6 deg"), "alignment.time",
     "expected a time such as '6 min'"),
    ("tilt-90", with_(FULL, "alignment.max_tilt", "90 deg"), "alignment.max_tilt",
     "below 90 deg"),
    ("tilt-negative", with_(FULL, "alignment.max_tilt", "-1 deg"), "alignment.max_tilt",
     "from 0 deg"),
    ("heading-word", with_(FULL, "alignment.heading", "worse"), "alignment.heading",
     "or 'worst'"),
    ("enum-form", with_(FULL, "model.form", "papr"), "model.form",
     "expected one of strict, paper; got 'papr' (did you mean 'paper'?)"),
    ("enum-configuration", with_(FULL, "alignment.configuration", "3-axis"),
     "alignment.configuration", "three-axis, single-axis"),
    ("enum-combine", with_(FULL, "requirement.combine", "max"), "requirement.combine",
     "rss, sum"),
    ("enum-sigma", with_(FULL, "sensors.gyro.bias_repeatability",
                         {"value": 0.01, "unit": "deg/h", "sigma": 4}),
     "sensors.gyro.bias_repeatability.sigma", "1, 2, 3, bound"),
    ("weight-range", with_(FULL, "model.in_run_weight", 1.5), "model.in_run_weight",
     "from 0 to 1"),
    ("version-2", with_(FULL, "gyroreq", 2), "gyroreq", "unsupported spec format version 2"),
    ("empty-name", with_(FULL, "name", ""), "name", "non-empty"),
    ("duplicate-key", yaml.safe_dump(FULL, sort_keys=False) + "name: again\n", "name",
     "duplicate key"),
    # The estimator, the in-run law and the optional terms.
    ("algorithm-misspelt", with_(FULL, "alignment.algorithm", "atan"), "alignment.algorithm",
     "expected one of atan2, arcsin-arccos; got 'atan' (did you mean 'atan2'?)"),
    ("algorithm-single-axis", with_(with_(FULL, "alignment.configuration", "single-axis"),
                                    "alignment.algorithm", "atan2"), "alignment.algorithm",
     "one gyro has only the arcsin-arccos estimator"),
    ("algorithm-paper", with_(FULL, "alignment.algorithm", "atan2"), "alignment.algorithm",
     "form: paper models the paper's arcsin-arccos estimator"),
    ("in-run-law-unknown", with_(FULL, "model.in_run", "linear"), "model.in_run",
     "expected one of ramp, random_walk, step"),
    ("repeatability-law-unknown", with_(FULL, "sensors.indexing.repeatability_law", "random_walk"),
     "sensors.indexing.repeatability_law", "expected one of independent, cumulative; got "
     "'random_walk'"),
    ("g-sensitivity-dimension", with_(FULL, "sensors.gyro.g_sensitivity", "0.01 deg/h"),
     "sensors.gyro.g_sensitivity", "expected a g-dependent bias such as 'deg/h/g'"),
    ("rrw-negative", with_(FULL, "sensors.gyro.rate_random_walk", "-0.005 deg/h/sqrt(h)"),
     "sensors.gyro.rate_random_walk", "non-negative"),
    ("vrw-dimension", with_(FULL, "sensors.accel.velocity_random_walk", "0.01 m/s"),
     "sensors.accel.velocity_random_walk", "expected a velocity random walk such as 'm/s/sqrt(h)'"),
    # Statistics: readings, confidence, guard band, margin.
    ("statistic-unknown", with_(FULL, "requirement.statistic", "mean"), "requirement.statistic",
     "expected one of sigma, bound"),
    ("confidence-zero", with_(with_(FULL, "requirement.sigma", DELETE), "requirement.confidence", "0 %"),
     "requirement.confidence", "expected a percentage in (0 %, 100 %)"),
    ("confidence-hundred", with_(with_(FULL, "requirement.sigma", DELETE), "requirement.confidence",
                                 "100 %"), "requirement.confidence", "in (0 %, 100 %)"),
    ("confidence-no-percent", with_(with_(FULL, "requirement.sigma", DELETE), "requirement.confidence",
                                    "95"), "requirement.confidence", "such as '95 %'"),
    ("confidence-and-sigma", with_(FULL, "requirement.confidence", "95 %"), "requirement.confidence",
     "either sigma or confidence, not both"),
    ("guard-band-negative", with_(FULL, "requirement.guard_band", "-10 %"), "requirement.guard_band",
     "from 0 % to below 100 %"),
    # A quantity is one number and one unit: pint would multiply or add the rest.
    ("space-in-number", with_(FULL, "sensors.accel.scale_factor", "12 345 ppm"),
     "sensors.accel.scale_factor", "unexpected '345'"),
    ("number-after-unit", with_(FULL, "sensors.gyro.quantization", "0.5 arcsec 3"),
     "sensors.gyro.quantization", "unexpected '3'"),
    ("sum-after-unit", with_(FULL, "sensors.gyro.bias_repeatability", "0.01 deg/h + 1 deg/h"),
     "sensors.gyro.bias_repeatability", "unexpected '+'"),
    ("factor-in-mapping-unit", with_(FULL, "sensors.gyro.in_run_bias",
                                     {"value": 0.01, "unit": "(10**10**10) deg/h"}),
     "sensors.gyro.in_run_bias", "unexpected '10'"),
    ("huge-exponent", with_(FULL, "alignment.time", "1 s**99999"), "alignment.time",
     "out of range"),
    ("long-unit", with_(FULL, "alignment.time", "1 " + "s*" * 40 + "s"), "alignment.time",
     "at most 60"),
    # Plain-number fields need finite numbers: NaN compares false against every bound.
    ("nan-plain-number", yaml.safe_dump(FULL, sort_keys=False) + "check: {max_overspec: .nan}\n",
     "check.max_overspec", "expected a finite number, got nan"),
    ("inf-plain-number", with_(FULL, "model.in_run_weight", float("inf")), "model.in_run_weight",
     "expected a finite number, got inf"),
]


@pytest.mark.parametrize(("data", "field", "fragment"),
                         [case[1:] for case in BAD_FIELDS], ids=[c[0] for c in BAD_FIELDS])
def test_bad_field(tmp_path: Path, data: dict[str, Any] | str, field: str,
                   fragment: str) -> None:
    path = write(tmp_path, data)
    with pytest.raises(InputError) as info:
        load_spec(path)
    err = info.value
    message = str(err)
    assert err.exit_code == 2
    assert "\n" not in message
    assert message.startswith(f"{path}:"), message
    assert err.field == field, message
    assert f": {field}: " in message, message
    assert fragment in message, message
    assert err.line is not None, message


def test_error_line_points_at_the_field(tmp_path: Path) -> None:
    path = write(tmp_path, with_(FULL, "sensors.gyro.bias_repeatability", "0.01 m/s"))
    with pytest.raises(InputError) as info:
        load_spec(path)
    line = path.read_text().splitlines()[info.value.line - 1]  # type: ignore[operator]
    assert "bias_repeatability: 0.01 m/s" in line


BAD_FILES: list[tuple[str, str, str]] = [
    ("malformed", "gyroreq: 1\nname: [unclosed\nsite: {}\n", "malformed YAML"),
    ("bad-indent", "gyroreq: 1\n name: x\n", "malformed YAML"),
    ("tab", "gyroreq: 1\nsite:\n\tlatitude: 57 deg\n", "malformed YAML"),
    ("python-tag", "gyroreq: 1\nname: !!python/object/apply:os.system [ls]\n",
     "YAML tag '!!python/object/apply:os.system' is not allowed"),
    ("custom-tag", "gyroreq: 1\nname: !secret x\n", "YAML tag '!secret' is not allowed"),
    ("empty", "", "empty"),
    ("top-level-list", "- gyroreq: 1\n", "top level must be a mapping"),
    ("top-level-scalar", "just text\n", "top level must be a mapping"),
    ("billion-laughs", "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [*{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, "
        f"*{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}]\n"
        for i in range(8)), "aliases expand to more than"),
    ("huge-integer", "gyroreq: " + "9" * 5000 + "\nname: x\n", "integer of 5000 digits"),
]


@pytest.mark.parametrize(("text", "fragment"), [c[1:] for c in BAD_FILES],
                         ids=[c[0] for c in BAD_FILES])
def test_bad_file(tmp_path: Path, text: str, fragment: str) -> None:
    path = write(tmp_path, text)
    with pytest.raises(InputError) as info:
        load_spec(path)
    message = str(info.value)
    assert message.startswith(f"{path}:"), message
    assert info.value.line is not None
    assert fragment in message and "\n" not in message, message


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nope.yaml"
    with pytest.raises(InputError) as info:
        load_spec(path)
    assert str(info.value) == f"{path}: file not found"
    with pytest.raises(InputError, match="is a directory"):
        load_spec(tmp_path)


def test_not_a_path_or_mapping() -> None:
    with pytest.raises(InputError, match="expected a spec file path or a mapping"):
        load_spec(42)  # type: ignore[arg-type]
