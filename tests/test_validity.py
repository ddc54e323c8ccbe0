"""Where first order stops: exact estimator beside the linearisation, impossible and invalid cases.

Expected values come from closed forms of the estimators (not from the code's output):
a level unit with a bias b on the gyro whose axis points East reads a horizontal rate
(W, b) in the level frame, so atan2 returns the heading turned by atan(b/W) exactly,
while first order says b/W; and the estimate means nothing once b reaches W.
"""

import copy
import math

import numpy as np
import pytest
from conftest import ARCMIN, ROOT

from gyroreq.analyses.budget import compute_budget
from gyroreq.cli import main
from gyroreq.inputs.spec import load_spec
from gyroreq.model import ModelOptions, OperatingPoint, validity
from gyroreq.terms import TERM_IDS

DEG_PER_H = math.radians(1) / 3600
LEVEL_NORTH = OperatingPoint(latitude=math.radians(45), alignment_time=600.0, max_tilt=0.0, heading=0.0)
"""Level, x axis North: the y gyro points East and alone carries the heading information."""


def only(term_id: str, value_si: float) -> np.ndarray:
    values = np.zeros(len(TERM_IDS))
    values[TERM_IDS.index(term_id)] = value_si
    return values


@pytest.mark.parametrize("bias_deg_h", [0.01, 1.0, 5.0, 9.0])
def test_atan2_exact_error_is_atan_of_bias_over_w(bias_deg_h):
    op = LEVEL_NORTH
    b = bias_deg_h * DEG_PER_H
    w = op.horizontal_earth_rate
    checked = validity.check(op, ModelOptions(algorithm="atan2"), only("gyro.bias_repeatability", b))
    term = checked.terms["gyro.bias_repeatability"]
    # level at A = 0: only the y (East) gyro bias turns the heading; the worst sign gives +b/W
    assert term.first_order == pytest.approx(b / w, rel=1e-9)
    assert term.exact == pytest.approx(math.atan(b / w), rel=1e-6)
    assert term.ratio == pytest.approx(math.atan(b / w) / (b / w), rel=1e-6)


def test_arcsin_exact_error_is_asin_of_bias_over_w():
    """The paper's estimator at A = 0 reads A = asin(−ω_y/W): the bias gives asin(b/W)."""
    op = LEVEL_NORTH
    b = 5.0 * DEG_PER_H
    w = op.horizontal_earth_rate
    checked = validity.check(op, ModelOptions(algorithm="arcsin-arccos"), only("gyro.bias_repeatability", b))
    assert abs(checked.terms["gyro.bias_repeatability"].exact) == pytest.approx(math.asin(b / w), rel=1e-6)


def test_bias_reaching_the_horizontal_earth_rate_is_impossible():
    op = LEVEL_NORTH
    w = op.horizontal_earth_rate
    below = validity.check(op, ModelOptions(), only("gyro.bias_repeatability", 0.99 * w))
    at = validity.check(op, ModelOptions(), only("gyro.bias_repeatability", 1.0 * w))
    term = below.terms["gyro.bias_repeatability"]
    assert not term.agrees  # 0.99·W: atan(0.99) = 44.7° vs 56.7° first order
    assert term.exact == pytest.approx(math.atan(0.99), rel=1e-6)
    # the term's own realisation is defined, but a unit population of 1σ = 0.99·W per axis reads a
    # level (b_x, b_y) of Rayleigh length: P(|δω_h| ≥ W) = exp(−1/(2·0.99²)) = 60 % of the units
    assert below.status == "gyrocompassing_impossible"
    assert below.impossible_fraction == pytest.approx(math.exp(-0.5 / 0.99**2), rel=1e-6)
    assert at.status == "impossible" and at.terms["gyro.bias_repeatability"].exact is None
    assert at.impossible_terms == ["gyro.bias_repeatability"]


def test_small_errors_are_valid_and_first_order_holds_to_a_part_in_ten_thousand():
    spec = load_spec(ROOT / "specs" / "cyclone4.yaml")
    for options in (spec.options, ModelOptions(algorithm="atan2"), ModelOptions(algorithm="arcsin-arccos")):
        checked = validity.check(spec.op, options, spec.values_si())
        assert checked.status == "valid"
        for term in checked.terms.values():
            # the second-order remainder of 4′ of azimuth error is of order (4′)² ≈ 1e-6 rad
            assert term.ratio == pytest.approx(1.0, abs=2e-4), term.id


def test_worst_sign_total_beyond_five_degrees_is_first_order_invalid_when_judged_by_sum():
    # 1 °/h at 45° gives ≈ 8° worst-sign (exact within 1 %): outside the small-angle domain of a
    # worst-sign sum, the reading of a requirement that says combine: sum
    op = LEVEL_NORTH.with_(heading=None, max_tilt=math.radians(5))
    checked = validity.check(op, ModelOptions(), only("gyro.bias_repeatability", 1.0 * DEG_PER_H),
                             combine="sum")
    assert checked.status == "first_order_invalid"
    assert checked.total.first_order > math.radians(5)
    assert abs(checked.total.ratio - 1) < 0.1


MEMS = {
    "gyroreq": 1, "name": "consumer MEMS",
    "site": {"latitude": "45 deg"}, "alignment": {"time": "10 min"},
    "requirement": {"azimuth": "3 arcmin"},
    "sensors": {"gyro": {"bias_repeatability": "0.5 deg/s", "random_walk": "0.3 deg/sqrt(h)"},
                "accel": {"bias_repeatability": "20 mg"}},
}


def test_impossible_budget_prints_no_azimuth_error_and_exits_1(tmp_path, capsys):
    import json

    import yaml

    path = tmp_path / "mems.yaml"
    path.write_text(yaml.safe_dump(MEMS))
    assert main(["report", str(path), "--format", "json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["validity"]["status"] == "impossible"
    w_deg_h = 7.2921150e-5 * math.cos(math.radians(45)) * 180 / math.pi * 3600
    assert doc["validity"]["horizontal_earth_rate_deg_h"] == pytest.approx(w_deg_h, rel=1e-9)
    assert doc["validity"]["reason"].startswith("gyrocompassing impossible: gyro.bias_repeatability")
    assert f"≥ horizontal Earth rate {w_deg_h:.3g} °/h at 45" in doc["validity"]["reason"]
    assert all(t["azimuth_error_arcmin"] is None for t in doc["terms"])
    assert set(doc["total"].values()) == {None}
    assert doc["requirement"]["verdict"] == "impossible" and doc["requirement"]["met"] is False
    # without a requirement it still fails: there is no meaningful azimuth at all
    data = copy.deepcopy(MEMS)
    del data["requirement"]
    path.write_text(yaml.safe_dump(data))
    assert main(["report", str(path)]) == 1
    text = capsys.readouterr().out
    assert "gyrocompassing impossible" in text
    totals = [line for line in text.splitlines() if line.startswith("| **Total")]
    assert totals and all("**—**" in line for line in totals)  # the totals rows show no number


def test_no_report_prints_more_than_180_degrees(tmp_path, capsys):
    """A 20 °/h gyro at the worst heading is 'valid' for no estimator: whatever is printed is ≤ 180°."""
    import json

    import yaml

    data = copy.deepcopy(MEMS)
    data["sensors"] = {"gyro": {"bias_repeatability": "6 deg/h"}, "accel": {"misalignment": "3 deg"}}
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    main(["report", str(path), "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    values = [t["azimuth_error_arcmin"] for t in doc["terms"]] + [t["exact_arcmin"] for t in doc["terms"]] \
        + list(doc["total"].values())
    assert all(v is None or abs(v) <= 180 * 60 for v in values)
    assert doc["validity"]["status"] in ("first_order_invalid", "gyrocompassing_impossible", "impossible")


def test_single_axis_domain_and_warning():
    """ψ' within 1° of 90° is an input error; from 70° on the spec loads with a warning."""
    from gyroreq.errors import InputError

    base = load_spec(ROOT / "specs" / "single-axis.yaml").raw
    for heading, outcome in (("89.5 deg", "error"), ("-90.8 deg", "error"), ("88.5 deg", "warning"),
                             ("75 deg", "warning"), ("60 deg", "clean")):
        raw = copy.deepcopy(base)
        raw["alignment"]["heading"] = heading
        if outcome == "error":
            with pytest.raises(InputError, match="within 1° of North-South"):
                load_spec(raw)
            continue
        spec = load_spec(raw)
        assert any("from East-West" in w for w in spec.warnings) == (outcome == "warning"), heading


def test_exact_total_tracks_compute_budget(tmp_path):
    spec = load_spec(ROOT / "specs" / "balanced.yaml")
    result = compute_budget(spec)
    assert result.validity is not None and result.validity.status == "valid"
    # the worst-sign linear sum of the validity check is at one case, the budget's sum takes each
    # term at its own worst case: never more than the budget's sum
    assert result.validity.total.first_order <= result.sum * (1 + 1e-9)
    assert result.sum / ARCMIN > 0
