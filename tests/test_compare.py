"""``gyroreq.analyses.compare`` on the real catalogue, checked against hand-computed closed forms.

Operating point of the hand computations: φ = 45°, T = 600 s, θ = 5°, worst heading
(ψ' = 45°, c = 1/cos ψ' = √2), three-axis, g = 9.81 m/s², model ``paper`` (docs/model.md),
requirement 3′ (1σ, RSS). With W = Ω cos φ and t = tan φ = 1:

    s(gyro bias) = c/W,            s(gyro in-run) = ½·c/W,     s(ARW) = c/(W√T),
    s(gyro SF) = tan ψ' + t·c·sin 2θ,  s(gyro misalignment) = t·c,
    s(accel bias) = t·c/(g cos θ), s(accel in-run) = ½·t·c/(g cos θ),
    s(accel SF) = s(accel misalignment) = t·c·tan θ.
"""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import pytest
from conftest import ROOT

from gyroreq.analyses.compare import (
    candidates_from_paths,
    candidates_from_spec,
    compare,
    compare_spec_candidates,
    pair,
    readiness_time,
    single,
    time_law,
)
from gyroreq.errors import InfeasibleError, InputError
from gyroreq.inputs.datasheet import load_datasheet
from gyroreq.inputs.spec import load_spec
from gyroreq.model import sensitivities
from gyroreq.model.operating_point import EARTH_RATE
from gyroreq.solve.inverse import compute_allocation
from gyroreq.terms import TERM_IDS

ARCMIN = math.pi / (180 * 60)
DEG_PER_H = math.pi / 180 / 3600
DEG_PER_SQRT_H = math.pi / 180 / 60
G0, G = 9.80665, 9.81
SHEETS = ROOT / "specs" / "datasheets"

PHI, T, THETA = math.radians(45), 600.0, math.radians(5)
W = EARTH_RATE * math.cos(PHI)
C = math.sqrt(2)
S = {
    "gyro.bias_repeatability": C / W,
    "gyro.in_run_bias": 0.5 * C / W,
    "gyro.random_walk": C / (W * math.sqrt(T)),
    "gyro.scale_factor": 1 + C * math.sin(2 * THETA),
    "gyro.misalignment": C,
    "accel.bias_repeatability": C / (G * math.cos(THETA)),
    "accel.in_run_bias": 0.5 * C / (G * math.cos(THETA)),
    "accel.scale_factor": C * math.tan(THETA),
    "accel.misalignment": C * math.tan(THETA),
}
ALLAN = math.sqrt(2 * math.log(2) / math.pi)  # 0.6643
BALANCED = 3 * ARCMIN / math.sqrt(11)  # each term's share of the 3' budget

SPEC: dict[str, Any] = {
    "gyroreq": 1,
    "name": "45N, 10 min",
    "site": {"latitude": "45 deg", "gravity": "9.81 m/s^2"},
    "alignment": {"time": "10 min", "max_tilt": "5 deg", "heading": "worst"},
    "model": {"form": "paper"},
    "requirement": {"azimuth": "3 arcmin", "combine": "rss", "sigma": 1},
}


def run(*names: str, spec: dict[str, Any] | None = None, **changes: Any):
    data = copy.deepcopy(spec or SPEC)
    data.update(changes)
    loaded = load_spec(data)
    return compare(loaded, [single(load_datasheet(SHEETS / n)) for n in names])


def by_name(result, fragment: str):
    return next(c for c in result.candidates if fragment in c.name)


def delta(c, term_id: str) -> float:
    return next(t for t in c.terms if t.id == term_id).azimuth_error


# --------------------------------------------------------------------------- hand-computed cases

HG9900 = {  # ΔA in rad from the published values (all 1σ; ARW 'max' read as 1σ)
    "gyro.bias_repeatability": S["gyro.bias_repeatability"] * 0.0035 * DEG_PER_H,
    "gyro.random_walk": S["gyro.random_walk"] * 0.002 * DEG_PER_SQRT_H,
    "gyro.scale_factor": S["gyro.scale_factor"] * 5e-6,
    "accel.bias_repeatability": S["accel.bias_repeatability"] * 25e-6 * G0,
    "accel.scale_factor": S["accel.scale_factor"] * 100e-6,
}


def test_navigation_grade_rlg_meets_3_arcmin_at_45_deg_after_10_min():
    hand = {k: v / ARCMIN for k, v in HG9900.items()}
    # the hand numbers, for the record: 1.600′, 2.239′, 0.0214′, 0.1220′, 0.0425′
    assert [round(hand[k], 4) for k in HG9900] == [1.5999, 2.2394, 0.0214, 0.122, 0.0425]
    total = math.sqrt(sum(v**2 for v in hand.values()))
    assert total == pytest.approx(2.7553, abs=1e-4)
    c = run("honeywell-hg9900.yaml").candidates[0]
    for term_id, expected in HG9900.items():
        assert delta(c, term_id) == pytest.approx(expected, rel=1e-6), term_id
    assert c.total / ARCMIN == pytest.approx(total, rel=1e-6)
    assert c.met and c.margin / ARCMIN == pytest.approx(3 - total, rel=1e-5)
    assert c.dominant_term == "gyro.random_walk"
    assert c.missing_terms == ["gyro.in_run_bias", "gyro.misalignment", "gyro.quantization",
                               "accel.in_run_bias", "accel.misalignment", "accel.quantization"]
    # exceeding the balanced tolerances 3′/√11 = 0.9045′ per term: ARW ×2.476, bias ×1.769
    assert [(i, round(f, 3)) for i, f in c.exceeding] == \
        [("gyro.random_walk", 2.476), ("gyro.bias_repeatability", 1.769)]
    assert dict(c.exceeding)["gyro.random_walk"] == pytest.approx(
        HG9900["gyro.random_walk"] / BALANCED, rel=1e-6)


def test_navigation_grade_readiness_time():
    const = sum(v**2 for k, v in HG9900.items() if k != "gyro.random_walk")
    arw_600 = HG9900["gyro.random_walk"]
    # ΔA_arw(T)² = arw_600²·600/T; const + ΔA_arw(T)² = (3′)²  →  T = 600·arw_600²/((3′)² − const)
    t_ready = 600 * arw_600**2 / ((3 * ARCMIN) ** 2 - const)
    assert t_ready == pytest.approx(468.5, abs=0.1)
    c = run("honeywell-hg9900.yaml").candidates[0]
    assert c.readiness_time == pytest.approx(t_ready, rel=1e-9)


def test_budget_left_for_the_unassessed_terms():
    c = run("honeywell-hg9900.yaml").candidates[0]
    left = math.sqrt((3 * ARCMIN) ** 2 - sum(v**2 for v in HG9900.values()))
    assert c.budget_left / ARCMIN == pytest.approx(1.1867, abs=1e-4)
    assert c.budget_left == pytest.approx(left, rel=1e-9)
    # gyro in-run bias alone could take ½·c/W·δω = left → δω = left/(½·c/W) = 0.00519 deg/h
    alone = c.alone_tolerance("gyro.in_run_bias")
    assert alone == pytest.approx(left / S["gyro.in_run_bias"], rel=1e-9)
    assert alone / DEG_PER_H == pytest.approx(0.005192, abs=1e-6)
    tol = next(t for t in c.terms if t.id == "gyro.in_run_bias").tolerance_si
    assert tol == pytest.approx(BALANCED / S["gyro.in_run_bias"], rel=1e-9)


STIM300 = {  # 'unstated' read as 1σ; Allan minima × 1/0.6643; '±0.75 mg' a uniform bound
    "gyro.in_run_bias": S["gyro.in_run_bias"] * 0.5 * DEG_PER_H / ALLAN,
    "gyro.random_walk": S["gyro.random_walk"] * 0.15 * DEG_PER_SQRT_H,
    "gyro.scale_factor": S["gyro.scale_factor"] * 500e-6,
    "gyro.misalignment": S["gyro.misalignment"] * 1e-3,
    "accel.bias_repeatability": S["accel.bias_repeatability"] * 0.75e-3 * G0 / math.sqrt(3),
    "accel.in_run_bias": S["accel.in_run_bias"] * 0.05e-3 * G0 / ALLAN,
    "accel.scale_factor": S["accel.scale_factor"] * 300e-6,
    "accel.misalignment": S["accel.misalignment"] * 1e-3,
}


def test_tactical_mems_misses_by_degrees_dominated_by_its_bias():
    hand = {k: v / ARCMIN for k, v in STIM300.items()}
    assert round(hand["gyro.in_run_bias"], 1) == 172.0  # 2.87°
    assert round(hand["gyro.random_walk"], 1) == 168.0
    total = math.sqrt(sum(v**2 for v in hand.values()))
    assert total / 60 == pytest.approx(4.01, abs=0.01)  # degrees
    c = run("sensonor-stim300.yaml").candidates[0]
    for term_id, expected in STIM300.items():
        assert delta(c, term_id) == pytest.approx(expected, rel=1e-6), term_id
    assert c.total / ARCMIN == pytest.approx(total, rel=1e-6)
    assert not c.met and -c.margin / ARCMIN == pytest.approx(total - 3, rel=1e-6)
    assert c.dominant_term == "gyro.in_run_bias"
    assert c.readiness_time is None  # the in-run bias alone (172′) never averages out
    # the in-run 'bias instability' is not repeatability: that term stays unassessed
    assert "gyro.bias_repeatability" in c.missing_terms
    assert dict(c.exceeding)["gyro.in_run_bias"] == pytest.approx(
        STIM300["gyro.in_run_bias"] / BALANCED, rel=1e-6)


def test_mems_in_run_bias_by_degrees_adis16495():
    c = run("adi-adis16495-1.yaml").candidates[0]
    in_run = S["gyro.in_run_bias"] * 0.8 * DEG_PER_H / ALLAN
    arw = S["gyro.random_walk"] * 0.09 * DEG_PER_SQRT_H
    misalignment = S["gyro.misalignment"] * math.radians(0.05) / math.sqrt(3)  # '±0.05°' bound
    accel = S["accel.in_run_bias"] * 3.2e-6 * G0 / ALLAN
    total = math.sqrt(in_run**2 + arw**2 + misalignment**2 + accel**2)
    assert (in_run / ARCMIN, total / ARCMIN / 60) == (pytest.approx(275.2, abs=0.1),
                                                       pytest.approx(4.886, abs=0.001))
    assert c.total == pytest.approx(total, rel=1e-6)
    assert c.dominant_term == "gyro.in_run_bias" and not c.met


def test_fog_gyros_with_rlg_accelerometers_readiness():
    spec = load_spec(SPEC)
    dsp = load_datasheet(SHEETS / "emcore-dsp-1760.yaml")
    hg = load_datasheet(SHEETS / "honeywell-hg9900.yaml")
    c = compare(spec, [pair(dsp, hg)]).candidates[0]
    arw = S["gyro.random_walk"] * 0.012 * DEG_PER_SQRT_H  # 13.44′ at 600 s
    accel = [HG9900["accel.bias_repeatability"], HG9900["accel.scale_factor"]]
    assert arw / ARCMIN == pytest.approx(13.436, abs=1e-3)
    assert c.total == pytest.approx(math.sqrt(arw**2 + sum(a**2 for a in accel)), rel=1e-9)
    t_ready = 600 * arw**2 / ((3 * ARCMIN) ** 2 - sum(a**2 for a in accel))
    assert c.readiness_time == pytest.approx(t_ready, rel=1e-9)
    assert t_ready == pytest.approx(12058.1, abs=0.1)
    assert {t.id for t in c.terms if t.given} == {"gyro.random_walk",
                                                  "accel.bias_repeatability",
                                                  "accel.scale_factor"}


def test_gyro_only_sheet_leaves_accelerometers_unassessed():
    c = run("emcore-dsp-1760.yaml").candidates[0]
    assert c.candidate.accel is None
    assert set(c.missing_terms) >= {t for t in S if t.startswith("accel.")}
    assert len(c.missing_terms) == 10 and "gyro.random_walk" not in c.missing_terms


def test_ranked_by_margin_and_strict_model_close_to_paper():
    names = ["honeywell-hg9900.yaml", "sensonor-stim300.yaml", "honeywell-hg1700.yaml",
             "adi-adis16495-1.yaml"]
    paper = run(*names)
    margins = [c.margin for c in paper.candidates]
    assert margins == sorted(margins, reverse=True)
    assert paper.candidates[0].name == "Honeywell HG9900"
    # strict with the paper's estimator linearises what the paper's forms approximate; the
    # complete skew sets add terms the paper leaves out, so it may only be above
    arcsin = run(*names, model={"form": "strict"},
                 alignment={**SPEC["alignment"], "algorithm": "arcsin-arccos"})
    for c in arcsin.candidates:
        ratio = c.total / by_name(paper, c.name).total
        assert 1.0 <= ratio <= 1.25, (c.name, ratio)


def test_requirement_at_three_sigma_scales_one_sigma_values():
    one = run("honeywell-hg9900.yaml").candidates[0]
    three = run("honeywell-hg9900.yaml",
                requirement={"azimuth": "9 arcmin", "combine": "rss", "sigma": 3}).candidates[0]
    assert three.total == pytest.approx(3 * one.total, rel=1e-12)
    assert three.margin == pytest.approx(3 * one.margin, rel=1e-9)


def test_sum_requirement_uses_the_linear_total():
    c = run("honeywell-hg9900.yaml",
            requirement={"azimuth": "5 arcmin", "combine": "sum"}).candidates[0]
    assert c.total == pytest.approx(sum(HG9900.values()), rel=1e-9)
    assert c.budget_left == pytest.approx(5 * ARCMIN - c.total, rel=1e-9)


def test_scenarios_judge_each_candidate_on_its_worst():
    spec = {**SPEC, "allocation": {"scenarios": [{"name": "60N", "site": {"latitude": "60 deg"}}]}}
    result = run("honeywell-hg9900.yaml", spec=spec)
    c = result.candidates[0]
    assert [s.name for s in result.scenarios] == ["base", "60N"]
    assert c.totals[1] > c.totals[0] and c.binding == 1
    # the bias and ARW terms scale as 1/cos φ: at 60° they are √2 times those at 45°
    bias = next(t for t in c.terms if t.id == "gyro.bias_repeatability")
    assert bias.azimuth_errors[1] / bias.azimuth_errors[0] == pytest.approx(math.sqrt(2))
    assert not c.met  # 2.76′ at 45° becomes 3.8′ at 60°
    assert c.readiness_time is None or c.readiness_time > 600


def test_readiness_without_the_time_law_agrees():
    spec = load_spec(SPEC)
    values = np.zeros(len(TERM_IDS))
    values[TERM_IDS.index("gyro.random_walk")] = 0.002 * DEG_PER_SQRT_H  # ARW only
    law = time_law(spec.op, spec.options, sensitivities(spec.op, spec.options))
    fast, no_floor = readiness_time([spec.op], spec.options, values, 3 * ARCMIN, "rss", [law])
    slow, _ = readiness_time([spec.op], spec.options, values, 3 * ARCMIN, "rss", [None])
    assert no_floor is None
    expected = 600 * (S["gyro.random_walk"] * values[TERM_IDS.index("gyro.random_walk")]) ** 2 \
        / (3 * ARCMIN) ** 2
    assert fast == pytest.approx(expected, rel=1e-9)
    assert slow == pytest.approx(expected, rel=1e-5)


def test_compare_needs_a_requirement_and_candidates():
    data = {k: v for k, v in SPEC.items() if k != "requirement"}
    with pytest.raises(InputError, match="needs a requirement"):
        compare(load_spec(data), [single(load_datasheet(SHEETS / "honeywell-hg9900.yaml"))])
    with pytest.raises(InputError, match="no candidates"):
        compare(load_spec(SPEC), [])


def test_pair_checks_the_groups():
    dsp = load_datasheet(SHEETS / "emcore-dsp-1760.yaml")
    with pytest.raises(InputError, match="no accelerometers") as err:
        pair(dsp, dsp)
    assert err.value.field == "--accel"


def test_candidates_from_the_example_spec(tmp_path):
    spec = load_spec(ROOT / "specs" / "compare-45N.yaml")
    candidates = candidates_from_spec(spec)
    assert len(candidates) == len(list(SHEETS.glob("*.yaml"))) + 1
    summary = compare_spec_candidates(spec)
    assert summary[0].name == "Honeywell HG9900" and summary[0].met
    assert summary[0].line == spec.lines["candidates[0]"]
    assert sum(s.met for s in summary) == 1
    assert len(candidates_from_paths([str(SHEETS / "honeywell-*.yaml")])) == 2
    with pytest.raises(InputError, match="no datasheet matches"):
        candidates_from_paths([str(tmp_path / "none-*.yaml")])


def test_infeasible_allocation_raises_the_reports_infeasible_error():
    # a floor of 1 deg/h on the gyro bias: s = √2/(Ω cos 45°) = 27427 s, ΔA = 457.1′ > 3′
    spec = {**SPEC, "allocation": {"bounds": {"gyro.bias_repeatability": {"min": "1 deg/h"}}}}
    with pytest.raises(InfeasibleError) as info:
        run("honeywell-hg9900.yaml", spec=spec)
    assert info.value.exit_code == 3
    with pytest.raises(InfeasibleError) as same:
        compute_allocation(load_spec(copy.deepcopy(spec)))
    assert str(info.value) == str(same.value)
    assert str(info.value) == (
        "<input>: infeasible requirement ΔA ≤ 3′ (RSS, 1σ): floors and fixed values alone use "
        "2321710.0% of the budget: gyro.bias_repeatability (floor) 2321710.0%; the smallest "
        "feasible target is 457.1′")


def test_infeasible_allocation_still_gives_verdicts_when_tolerances_are_not_required():
    # gyroreq check's candidates check: the verdicts need no tolerances
    spec = {**SPEC, "allocation": {"bounds": {"gyro.bias_repeatability": {"min": "1 deg/h"}}}}
    loaded = load_spec(spec)
    result = compare(loaded, [single(load_datasheet(SHEETS / "honeywell-hg9900.yaml"))],
                     require_tolerances=False)
    assert result.tolerances.values_si is None
    assert result.tolerances.note.startswith("infeasible requirement ΔA ≤ 3′ (RSS, 1σ)")
    assert result.tolerances.note.endswith("the smallest feasible target is 457.1′")
    c = result.candidates[0]
    assert c.met and c.total / ARCMIN == pytest.approx(2.7553, abs=1e-4)
    assert c.exceeding == [] and all(t.ratio is None for t in c.terms)
    with_candidates = {**spec, "candidates": [str(SHEETS / "honeywell-hg9900.yaml")]}
    summary = compare_spec_candidates(load_spec(with_candidates))
    assert [s.met for s in summary] == [True]


def test_unstated_terms_are_filled_with_the_grade_median_and_judged_for_plausibility():
    """For each unstated term the median of what the other candidates of the same grade state
    (at the requirement's level) times the term's sensitivity; plausible when the assessed
    total with those still meets the target."""
    names = ["adi-adis16495-1.yaml", "adi-adis16488a.yaml", "sensonor-stim300.yaml",
             "honeywell-hg1700.yaml"]
    result = run(*names)
    spec = load_spec(SPEC)
    s = sensitivities(spec.op, spec.options)
    for c in result.candidates:
        assert c.fill_in is not None and set(c.fill_in) <= set(c.missing_terms)
        for tid, delta_a in c.fill_in.items():
            group = tid.split(".")[0]
            grade = (c.candidate.sheet_for(group) or c.candidate.gyro).grade
            peers = [o.candidate.value(tid).at_level(1.0) for o in result.candidates
                     if (sheet := o.candidate.sheet_for(group)) is not None and sheet.grade == grade
                     and o.candidate.value(tid) is not None]
            assert delta_a == pytest.approx(float(np.median(peers)) * s[TERM_IDS.index(tid)], rel=1e-12)
        if c.fill_in:
            total = math.sqrt(c.total**2 + sum(v**2 for v in c.fill_in.values()))
            assert c.plausible == (total <= c.target)


def test_the_spec_turntable_counts_for_every_candidate(tmp_path, capsys):
    """A unit's datasheet states gyro and accelerometer terms; the turntable's terms
    (``sensors.indexing``) are the set-up's: compare counts the spec's for every candidate, as
    ``report --sensors`` does (the same total to rounding; without them the HG9900 total would
    be its sensors' alone, 1.61′ against 2.45′ here)."""
    import json

    from gyroreq.cli import main

    spec = tmp_path / "turntable.yaml"
    spec.write_text("""gyroreq: 1
name: turntable
site: {latitude: 45 deg}
alignment: {time: 10 min, positions: 2-symmetric, heading: 30 deg, index_time: 10 s}
requirement: {azimuth: 3 arcmin}
sensors:
  gyro: {bias_repeatability: 1 deg/h}
  indexing: {angle_error: 20 arcsec, repeatability: 0.01 deg/h}
""", encoding="utf-8")
    main(["compare", str(spec), "catalogue:honeywell-hg9900", "--format", "json"])
    candidate = json.loads(capsys.readouterr().out)["candidates"][0]
    main(["report", str(spec), "--sensors", "catalogue:honeywell-hg9900", "--format", "json"])
    report = json.loads(capsys.readouterr().out)
    assert candidate["total_arcmin"] == pytest.approx(report["total"]["rss_arcmin"], rel=1e-12)
    assert not {"indexing.angle_error", "indexing.repeatability"} & set(candidate["missing_terms"])
    turntable = {t["id"]: t["azimuth_error_arcmin"] for t in report["terms"]
                 if t["id"].startswith("indexing.")}
    assert min(turntable.values()) > 0
    sensors_only = math.sqrt(report["total"]["rss_arcmin"] ** 2 - sum(v**2 for v in turntable.values()))
    assert candidate["total_arcmin"] > sensors_only * 1.1


def test_readiness_floor_names_the_terms_that_do_not_average():
    """A bias alone never averages: no T meets 3′, and the floor is that term's ΔA."""
    spec = load_spec(SPEC)
    values = np.zeros(len(TERM_IDS))
    i = TERM_IDS.index("gyro.bias_repeatability")
    values[i] = 1 * math.radians(1) / 3600   # 1 °/h: far above what 3′ allows
    law = time_law(spec.op, spec.options, sensitivities(spec.op, spec.options))
    found, floor = readiness_time([spec.op], spec.options, values, 3 * ARCMIN, "rss", [law])
    assert found is None and floor is not None
    assert [tid for tid, _ in floor.terms] == ["gyro.bias_repeatability"]
    assert floor.limit == pytest.approx(S["gyro.bias_repeatability"] * values[i], rel=1e-9)
