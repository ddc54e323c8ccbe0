"""Published values in the report: the paper's Table 1 column 3, row by row."""

import json

import pytest
import yaml
from conftest import HAND_ARCMIN, ROOT
from test_spec import FULL, with_, write

from gyroreq.analyses.reference import printed_half_unit
from gyroreq.cli import main

REPRODUCED = {"gyro.bias_repeatability", "gyro.in_run_bias", "gyro.misalignment", "gyro.quantization",
              "gyro.random_walk", "accel.bias_repeatability", "accel.scale_factor"}
NOT_REPRODUCED = {"gyro.scale_factor", "accel.in_run_bias", "accel.misalignment"}


@pytest.mark.parametrize(("text", "half"), [("4.2", 0.05), ("0.05", 0.005), ("2", 0.5), ("2e-3", 5e-4),
                                            ("1.50", 0.005), ("3.0e2", 5.0)])
def test_printed_half_unit(text, half):
    assert printed_half_unit(text) == pytest.approx(half)


def test_cyclone4_reproduces_seven_of_ten_rows(cyclone4_path, capsys):
    main(["report", str(cyclone4_path), "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    assert doc["reference"]["reproduced"] == 7 and doc["reference"]["compared"] == 10
    rows = {t["id"]: t["published"] for t in doc["terms"] if t["published"]}
    assert {k for k, v in rows.items() if v["reproduced"]} == REPRODUCED
    assert {k for k, v in rows.items() if not v["reproduced"]} == NOT_REPRODUCED
    assert rows["accel.misalignment"]["upper_bound"] is True
    model_arcsec = rows["accel.misalignment"]["model_in_unit"]  # 2.02″
    assert model_arcsec == pytest.approx(HAND_ARCMIN["accel.misalignment"] * 60, rel=1e-2)
    assert rows["gyro.bias_repeatability"]["tolerance_arcmin"] == pytest.approx(0.05)


@pytest.mark.parametrize("fmt", ["md", "html"])
def test_reference_table_is_rendered(cyclone4_path, tmp_path, fmt):
    out = tmp_path / f"r.{fmt}"
    main(["report", str(cyclone4_path), "-o", str(out)])
    text = out.read_text(encoding="utf-8")
    assert "Published values" in text and "7 of 10" in text


@pytest.mark.parametrize(("value", "fragment"), [
    ({"gyro.bias_repeatability": "4.2 deg/h"}, "expected an angle"),
    ({"gyro.bias_repetability": "4.2 arcmin"}, "did you mean"),
    ({"gyro.bias_repeatability": {"value": 1, "unit": "arcsec", "bound": "lower"}}, "reference"),
])
def test_bad_reference_exits_2(tmp_path, capsys, value, fragment):
    path = write(tmp_path, with_(FULL, "reference", {"azimuth_error": value}))
    assert main(["report", str(path)]) == 2
    err = capsys.readouterr().err
    assert "reference.azimuth_error" in err and fragment in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(("overrides", "changed"), [
    ((), []),
    (("site.latitude=57 deg",), []),                  # the value the spec states
    (("requirement.azimuth=2 arcmin", "requirement.combine=sum"), []),  # no term's ΔA changes
    (("site.latitude=60 deg",), ["site.latitude"]),
    (("alignment.time=10 min", "alignment.max_tilt=3 deg"), ["alignment.time", "alignment.max_tilt"]),
    (("alignment.heading=worst",), ["alignment.heading"]),
    (("requirement.sigma=3",), ["requirement.sigma"]),
    (("requirement.statistic=bound",), ["requirement.statistic"]),
    (("gyro.bias_repeatability=0.02 deg/h",), ["sensors"]),
    (("model.form=strict",), ["model.form", "alignment.algorithm"]),
])
def test_published_values_are_compared_only_at_the_inputs_the_spec_states(
        cyclone4_path, capsys, overrides, changed):
    """Table 1 column 3 holds at φ = 57°, T = 6 min, θ = 5°, ψ = 0, the paper's model and the
    Cyclone-4 sensors: at 60° the model matches 2 of the 10 printed rows, which says nothing
    about the model. The report compares only where the inputs are the spec's own."""
    args = [f"--set={o}" for o in overrides]
    main(["report", str(cyclone4_path), "--format", "json", *args])
    doc = json.loads(capsys.readouterr().out)
    published = {t["id"] for t in doc["terms"] if t["published"]}
    if changed:
        assert doc["reference"] == {"source": "Davydov & Dudko (2017), Table 1, column 3",
                                    "reproduced": 0, "compared": 0, "not_compared": changed}
        assert published == set()
    else:
        assert (doc["reference"]["reproduced"], doc["reference"]["compared"]) == (7, 10)
        assert doc["reference"]["not_compared"] is None
        assert published == REPRODUCED | NOT_REPRODUCED


def test_published_values_are_not_compared_with_a_datasheet(cyclone4_path, capsys):
    main(["report", str(cyclone4_path), "--sensors", "catalogue:honeywell-hg1700"])
    out = capsys.readouterr().out
    assert ("not compared: the published values hold for the inputs the spec states, and this "
            "report's differ in `sensors`.") in out
    assert "reproduces" not in out and "| Published ΔA |" not in out


def test_what_ifs_that_make_the_spec_valid_leave_no_inputs_as_written(tmp_path, capsys):
    """Without a name the file alone is not a spec: nothing states the inputs, so the
    published values are not compared; the field the what-if set is named."""
    raw = yaml.safe_load((ROOT / "specs" / "cyclone4.yaml").read_text(encoding="utf-8"))
    del raw["name"]
    path = tmp_path / "nameless.yaml"
    path.write_text(yaml.safe_dump(raw), encoding="utf-8")
    main(["report", str(path), "--format", "json", "--set", "name=Cyclone-4"])
    doc = json.loads(capsys.readouterr().out)
    assert doc["reference"]["not_compared"] == ["name"] and doc["reference"]["compared"] == 0
