"""Requirements over a latitude range and requirements that scale with sec φ.

The check here is independent of the solver's own adequacy grid: the tolerances are
evaluated at every 0.05° of the range with the model itself, and each latitude's total must
stay within its requirement (to the solver's 1e-6, plus 1e-9 of rounding), with the budget
used up somewhere (the allocation is balanced, not merely feasible).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml
from conftest import ROOT, one_line

from gyroreq.cli import main
from gyroreq.inputs.spec import load_spec
from gyroreq.model import sensitivities
from gyroreq.model.combination import combine_rss, contributions
from gyroreq.model.earth import normal_gravity
from gyroreq.solve.latitude_range import allocate_over_range

ARCMIN = math.pi / 10800
SPEC = {
    "gyroreq": 1,
    "name": "Cyclone-4 sensors over 0-70 deg",
    "site": {"latitude": ["0 deg", "70 deg"]},
    "alignment": {"time": "6 min", "max_tilt": "5 deg", "heading": "30 deg"},
    "requirement": {"azimuth": "0.75 deg * sec(latitude)"},
    # the Cyclone-4 sensor values, as the paper's spec states them
    "sensors": yaml.safe_load((ROOT / "specs" / "cyclone4.yaml").read_text(encoding="utf-8"))["sensors"],
}


def write(tmp_path, data: dict, name: str = "spec.yaml") -> str:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    return str(path)


def test_tolerances_hold_at_every_latitude_of_the_range(tmp_path):
    spec = load_spec(write(tmp_path, SPEC))
    ranged = allocate_over_range(spec)
    x = np.nan_to_num(ranged.inverse.tolerances_si(), nan=0.0)
    ratios = []
    for deg in np.arange(0.0, 70.0 + 1e-9, 0.05):
        phi = math.radians(deg)
        op = spec.op.with_(latitude=phi, gravity=normal_gravity(phi))
        total = float(combine_rss(contributions(sensitivities(op, spec.options), x)))
        ratios.append(total / (0.75 * math.pi / 180 / math.cos(phi)))
    assert max(ratios) <= 1.0 + 1e-6 + 1e-9
    assert max(ratios) >= 1.0 - 1e-3  # the budget is used up where it binds
    binding = math.radians(0.05 * int(np.argmax(ratios)))
    assert ranged.binding_latitude == pytest.approx(binding, abs=math.radians(0.1))


def test_sec_form_at_one_latitude(tmp_path):
    data = {**SPEC, "site": {"latitude": "60 deg"}}
    out = tmp_path / "r.json"
    main(["report", write(tmp_path, data), "-o", str(out)])
    doc = json.loads(out.read_text(encoding="utf-8"))
    assert doc["requirement"]["azimuth_arcmin"] == pytest.approx(45.0 / math.cos(math.radians(60)))


def test_report_names_the_binding_latitude(tmp_path):
    out = tmp_path / "r.json"
    main(["report", write(tmp_path, SPEC), "-o", str(out)])
    doc = json.loads(out.read_text(encoding="utf-8"))
    rng = doc["latitude_range"]
    assert (rng["low_deg"], rng["high_deg"]) == pytest.approx((0.0, 70.0))
    assert rng["requirement_form"] == "45′ · sec φ" and rng["worst_ratio"] <= 1 + 1e-6
    assert doc["operating_point"]["latitude_deg"] == pytest.approx(rng["budget_latitude_deg"])
    assert any("the allocation binds at φ" in r for r in doc["remarks"])


@pytest.mark.parametrize(("change", "fragment"), [
    ({"site": {"latitude": ["0 deg", "90 deg"]}}, "within ±90 deg"),
    ({"site": {"latitude": ["-90 deg", "10 deg"]}}, "within ±90 deg"),
    ({"site": {"latitude": ["40 deg", "10 deg"]}}, "low < high"),
    ({"site": {"latitude": ["10 deg"]}}, "site.latitude"),
    ({"requirement": {"azimuth": "0.75 deg * cos(latitude)"}}, "'0.75 deg * sec(latitude)'"),
    ({"requirement": {"azimuth": "0.75 deg * sec(lat)"}}, "'0.75 deg * sec(latitude)'"),
    ({"requirement": {"azimuth": "sec(latitude)"}}, "requirement.azimuth"),
    ({"requirement": {"azimuth": "100 deg * sec(latitude)"}}, "below 180 deg"),
])
def test_bad_ranges_and_forms_exit_2(tmp_path, capsys, change, fragment):
    out = tmp_path / "r.md"
    assert main(["report", write(tmp_path, {**SPEC, **change}), "-o", str(out)]) == 2
    line = one_line(capsys)
    assert fragment in line, line
    assert not out.exists()
