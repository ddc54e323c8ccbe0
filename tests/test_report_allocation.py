"""`gyroreq report` with a requirement: balanced tolerances, JSON contract, exit codes, readiness."""

import json
import math
import subprocess
import sys

import pytest
from conftest import ROOT

import gyroreq
from gyroreq.analyses.reporting import SOLVE_FOR
from gyroreq.cli import main
from gyroreq.cli.report import SOLVE_FOR as CLI_SOLVE_FOR
from gyroreq.inputs.spec import load_spec
from gyroreq.model import sensitivities
from gyroreq.number_format import ARCMIN
from gyroreq.solve.inverse import compute_allocation, solve_readiness
from gyroreq.terms import CORE_TERM_IDS, TERM_IDS

CYCLONE = (ROOT / "specs" / "cyclone4.yaml").read_text()
TERM_KEYS = {"tolerance", "tolerance_unit", "tolerance_si", "contribution_arcmin", "ratio",
             "single_term_tolerance_si", "binding", "shadow_price"}
ALLOCATION_KEYS = {"method", "status", "objective", "total_arcmin", "budget_shadow_price", "margin",
                   "target_arcmin"}

# Table 1 of the paper, redone on one basis: with the paper model every term of the
# balanced allocation contributes 3′/√11 ≈ 0.9045′, and the ratio tolerance/spec value
# says how much tighter than needed (> 1) or too loose (< 1) the Cyclone-4 spec is.
# The paper's own ratios (on its 3′ single-term basis): gyro bias 0.7×, in-run bias
# 1.4×, scale factor 20×, misalignment 2.5×; accelerometer bias 6×, in-run bias 40×,
# scale factor 60×, misalignment 12×, pulse value 1000× (its column 4 says 0.1 m/s).


def balanced_ratios(spec) -> dict[str, float]:
    """tolerance/value of each term when every term contributes target/√11 (RSS):
    (target/√11)/(s_i·x_i), from the model's sensitivities and the spec's values."""
    direct = sensitivities(spec.op, spec.options) * spec.values_si()
    share = spec.requirement.azimuth / math.sqrt(len(CORE_TERM_IDS))
    return {tid: share / float(d) for tid, d in zip(TERM_IDS, direct, strict=True) if tid in CORE_TERM_IDS}


def write_spec(tmp_path, extra: str = "", text: str = CYCLONE, name: str = "spec.yaml"):
    path = tmp_path / name
    path.write_text(text + extra)
    return path


def report_json(path, *args):
    return subprocess.run([sys.executable, "-m", "gyroreq", "report", str(path), "--format",
                           "json", *args], capture_output=True, text=True, cwd=ROOT, timeout=120)


# --------------------------------------------------------------------------- the paper's case

def test_cyclone4_balanced_tolerances_and_ratios(cyclone4_path, capsys):
    code = main(["report", str(cyclone4_path), "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 1  # the spec's sensors do not meet 3′ (gyro bias alone gives 4.2′)
    spec = load_spec(cyclone4_path)
    ratios = balanced_ratios(spec)
    share = 3 / math.sqrt(11)
    assert share == pytest.approx(0.9045, abs=1e-4)
    for t in doc["terms"]:
        assert set(t) >= TERM_KEYS
        assert t["contribution_arcmin"] == pytest.approx(share, rel=1e-9)
        assert t["binding"] is None and t["shadow_price"] == 0
        assert t["tolerance_unit"] == t["unit"]
        # in the spec's own unit: the ratio times the value as written
        expected_tolerance = ratios[t["id"]] * spec.sensors[t["id"]].value
        assert t["tolerance"] == pytest.approx(expected_tolerance, rel=1e-3)
        assert t["ratio"] == pytest.approx(ratios[t["id"]], rel=1e-3)
        assert t["ratio"] == pytest.approx(t["tolerance_si"] / t["value_si"])
        # alone, a term may use the whole 3′: √11 times its balanced tolerance
        assert t["single_term_tolerance_si"] == pytest.approx(t["tolerance_si"] * math.sqrt(11))
    alloc = doc["allocation"]
    assert set(alloc) == ALLOCATION_KEYS
    assert alloc["method"] == "exact" and alloc["status"] == "optimal"
    assert alloc["objective"] == "balanced"
    assert [e["binding"] for e in alloc["total_arcmin"]] == [True]
    assert alloc["total_arcmin"][0]["total_arcmin"] == pytest.approx(3.0, rel=1e-12)
    assert alloc["budget_shadow_price"] == pytest.approx(11.0)
    # the paper's imbalance at a glance: pulse value over-specified by thousands, the gyro
    # bias 4.6× too loose
    worst = max(doc["terms"], key=lambda t: t["ratio"])
    assert worst["id"] == "accel.quantization" and worst["ratio"] > 1000


def test_cyclone4_markdown_shows_the_columns_with_their_basis(cyclone4_path, capsys):
    main(["report", str(cyclone4_path)])
    out = capsys.readouterr().out
    assert "Balanced tolerance (ΔA ≤ 3.00′ RSS, 1σ, balanced)" in out
    assert "Ratio tolerance/value (> 1: the spec is tighter than needed)" in out
    assert "Single-term tolerance (alone uses the whole 3.00′)" in out
    # the paper's convention counts a pulse as k_q = √2; the σ reading as 1/√6 and the bound as 1
    paper = float(gyroreq.budget(cyclone4_path).loc["accel.quantization", "azimuth_error_arcmin"])
    sigma, bound = paper / math.sqrt(2) / math.sqrt(6), paper / math.sqrt(2)
    # units in Unicode, joined to their number (and % to its) by a no-break space
    assert (f"| pulse value q | `accel.quantization` | 0.0001\u00a0m/s | 0.000213 | {sigma:.3g} | "
            f"{bound:.6f} | 0.0\u00a0% | 0.425\u00a0m/s | 0.905 | **4251** | 1.41\u00a0m/s |") in out
    assert "| run-to-run bias Δω | `gyro.bias_repeatability` | 0.01\u00a0°/h | 4.20 |" in out
    total = next(line for line in out.splitlines() if line.startswith("| **Total, RSS**"))
    assert "**4.99**" in total and "**3.00**" in total  # the spec's, and the allocation's = target


def test_no_requirement_keeps_the_budget_only_report(tmp_path, capsys):
    text = CYCLONE.split("requirement:")[0] + "sensors:" + CYCLONE.split("sensors:")[1]
    path = write_spec(tmp_path, text=text)
    assert main(["report", str(path), "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert "allocation" not in doc and "tolerance" not in doc["terms"][0]
    main(["report", str(path)])
    out = capsys.readouterr().out
    assert "Balanced tolerance" not in out and "No requirement given" in out
    assert "| Error | Id | Value | ΔA, ′ (1σ) | σ reading, ′ | bound, ′ | Share of variance |\n" in out


def test_the_exact_path_does_not_import_cvxpy(cyclone4_path, tmp_path):
    out_file = str(tmp_path / "report.json")
    code = ("import sys; from gyroreq.cli import main; "
            f"main(['report', {str(cyclone4_path)!r}, '--format', 'json', '-o', {out_file!r}]); "
            "print('cvxpy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert out.stdout.strip() == "False"


# --------------------------------------------------------------------------- allocation section

def test_floors_fixed_weights_and_units(tmp_path):
    path = write_spec(tmp_path, """
allocation:
  fixed: {accel.quantization: 1e-3 m/s}
  weights: {gyro.random_walk: 4}
  bounds:
    gyro.bias_repeatability: {min: 0.003 deg/h}
    accel.misalignment: {max: 20 arcsec}
""")
    inv = compute_allocation(load_spec(path))
    by_id = {t.id: t for t in inv.terms}
    assert by_id["gyro.bias_repeatability"].binding == "min"
    assert by_id["gyro.bias_repeatability"].tolerance == pytest.approx(0.003)
    assert by_id["gyro.bias_repeatability"].shadow_price > 0
    assert by_id["accel.misalignment"].binding == "max"
    assert by_id["accel.misalignment"].tolerance == pytest.approx(20)
    assert by_id["accel.quantization"].binding == "fixed"
    assert by_id["accel.quantization"].ratio == pytest.approx(10)
    free = [t for t in inv.terms if t.binding is None]
    # weight 4 → √4 = 2 × the share of an unweighted free term (RSS, balanced)
    rw = by_id["gyro.random_walk"].contribution
    others = {round(t.contribution / rw, 9) for t in free if t.id != "gyro.random_walk"}
    assert others == {0.5}
    assert inv.allocation.totals[0] == pytest.approx(inv.requirement.azimuth, rel=1e-12)


def test_tolerance_units_follow_the_spec(tmp_path):
    text = CYCLONE.replace("bias_repeatability: 1e-3 m/s^2", "bias_repeatability: 100 ug")
    text = text.replace("    scale_factor: 100 ppm\n", "")  # accel.scale_factor not given
    inv = compute_allocation(load_spec(write_spec(tmp_path, text=text)))
    by_id = {t.id: t for t in inv.terms}
    assert by_id["accel.bias_repeatability"].unit == "ug"
    assert by_id["accel.bias_repeatability"].tolerance == pytest.approx(
        by_id["accel.bias_repeatability"].tolerance_si / 9.80665e-6)
    assert by_id["accel.scale_factor"].unit == "ppm" and by_id["accel.scale_factor"].ratio is None


def test_scenarios_go_through_clarabel_and_every_budget_holds(tmp_path):
    path = write_spec(tmp_path, """
allocation:
  scenarios:
    - {site: {latitude: 5 deg}}
    - {site: {latitude: 62 deg}, alignment: {time: 10 min}, name: north}
""")
    proc = report_json(path)
    assert proc.returncode == 1, proc.stderr
    alloc = json.loads(proc.stdout)["allocation"]
    assert alloc["method"] == "clarabel" and alloc["status"] == "optimal"
    totals = alloc["total_arcmin"]
    assert [e["scenario"] for e in totals] == ["base", "latitude 5 deg", "north"]
    assert all(e["total_arcmin"] <= 3 * (1 + 1e-9) for e in totals)
    binding = [e for e in totals if e["binding"]]
    assert binding and all(e["total_arcmin"] == pytest.approx(3, rel=1e-9) for e in binding)
    assert totals[2]["latitude_deg"] == pytest.approx(62) and totals[2]["alignment_time_s"] == 600
    assert sum(e["shadow_price"] for e in totals) == pytest.approx(alloc["budget_shadow_price"])


def test_reciprocal_cost_with_one_scenario_takes_the_exact_path(tmp_path):
    path = write_spec(tmp_path, "\nallocation: {objective: reciprocal-cost}\n")
    inv = compute_allocation(load_spec(path))
    assert inv.allocation.method == "exact"  # separable KKT; Clarabel only where it is needed
    # equal weights: the same balanced answer
    assert all(t.contribution == pytest.approx(inv.terms[0].contribution, rel=1e-9)
               for t in inv.terms)


def test_infeasible_requirement_exit_3_names_the_terms(tmp_path):
    path = write_spec(tmp_path, """
allocation:
  fixed: [gyro.bias_repeatability]
  bounds: {gyro.in_run_bias: {min: 0.01 deg/h}}
""")
    proc = report_json(path)
    assert proc.returncode == 3
    line = proc.stderr.strip()
    assert "\n" not in line and "Traceback" not in line
    assert line.startswith(f"gyroreq: {path}: infeasible requirement ΔA ≤ 3′ (RSS, 1σ)")
    # the fixed gyro bias (its sensor value) and the in-run floor (0.01 deg/h), each
    # s_i·x_i against 3′: their shares (s_i·x_i/3′)² of the variance budget
    spec = load_spec(path)
    s = dict(zip(TERM_IDS, sensitivities(spec.op, spec.options), strict=True))
    fixed = s["gyro.bias_repeatability"] * spec.sensors["gyro.bias_repeatability"].value_si_req
    floor = s["gyro.in_run_bias"] * math.radians(0.01) / 3600
    fixed_share, floor_share = (fixed / (3 * ARCMIN)) ** 2, (floor / (3 * ARCMIN)) ** 2
    assert f"gyro.bias_repeatability (fixed) {fixed_share:.1%}" in line
    assert f"gyro.in_run_bias (floor) {floor_share:.1%}" in line
    assert f"floors and fixed values alone use {fixed_share + floor_share:.1%} of the budget" in line
    smallest = math.hypot(fixed, floor) / ARCMIN
    assert f"the smallest feasible target is {smallest:.4g}′" in line
    assert proc.stdout == ""


def test_unreachable_budget_reports_margin_and_binding_ceilings(tmp_path):
    bounds = "\n".join(f"    {tid}: {{max: {v}}}" for tid, v in [
        ("gyro.bias_repeatability", "0.001 deg/h"), ("gyro.in_run_bias", "0.001 deg/h"),
        ("gyro.scale_factor", "10 ppm"), ("gyro.misalignment", "5 arcsec"),
        ("gyro.quantization", "0.1 arcsec"), ("gyro.random_walk", "0.0001 deg/sqrt(h)"),
        ("accel.bias_repeatability", "1e-4 m/s^2"), ("accel.in_run_bias", "1e-4 m/s^2"),
        ("accel.scale_factor", "10 ppm"), ("accel.misalignment", "5 arcsec"),
        ("accel.quantization", "1e-4 m/s")])
    path = write_spec(tmp_path, f"\nallocation:\n  bounds:\n{bounds}\n")
    proc = report_json(path)
    doc = json.loads(proc.stdout)
    assert all(t["binding"] == "max" for t in doc["terms"])
    assert doc["allocation"]["budget_shadow_price"] == 0
    assert doc["allocation"]["total_arcmin"][0]["binding"] is False
    remark = next(r for r in doc["remarks"] if r.startswith("The ceilings of"))
    assert "the target 3′ is met with a margin of" in remark


def test_bad_allocation_input_exit_2(tmp_path):
    path = write_spec(tmp_path, "\nallocation: {bounds: {gyro.bias_repeatability: "
                                "{min: 0.3 deg/h, max: 0.1 deg/h}}}\n")
    proc = report_json(path)
    assert proc.returncode == 2
    line = len(CYCLONE.splitlines()) + 2
    assert proc.stderr.strip() == (f"gyroreq: {path}:{line}: "
                                   "allocation.bounds.gyro.bias_repeatability: "
                                   "min (0.3 deg/h) is above max (0.1 deg/h)")


# --------------------------------------------------------------------------- readiness

def test_readiness_time_when_the_biases_fit(tmp_path):
    text = (CYCLONE.replace("bias_repeatability: 0.01 deg/h", "bias_repeatability: 0.003 deg/h")
            .replace("in_run_bias: 0.01 deg/h", "in_run_bias: 0.003 deg/h"))
    spec = load_spec(write_spec(tmp_path, text=text))
    rd = solve_readiness(spec)
    assert rd.feasible and rd.alignment_time is not None
    from gyroreq.model import sensitivities
    from gyroreq.model.combination import combine_rss

    def total(t):
        return combine_rss(sensitivities(spec.op.with_(alignment_time=t), spec.options)
                           * spec.values_si())
    assert total(rd.alignment_time) == pytest.approx(spec.requirement.azimuth, rel=1e-8)
    assert total(0.99 * rd.alignment_time) > spec.requirement.azimuth
    assert rd.limit < spec.requirement.azimuth
    proc = report_json(write_spec(tmp_path, text=text), "--solve-for", "alignment.time")
    doc = json.loads(proc.stdout)
    assert doc["readiness"]["feasible"] is True
    assert doc["readiness"]["alignment_time_s"] == pytest.approx(rd.alignment_time)
    assert any(p["alignment_time_s"] == pytest.approx(rd.alignment_time)
               and p["total_arcmin"] == pytest.approx(3) for p in doc["readiness"]["curve"])


def test_readiness_infeasible_for_cyclone4(cyclone4_path, capsys):
    main(["report", str(cyclone4_path), "--format", "json", "--solve-for", "alignment.time"])
    rd = json.loads(capsys.readouterr().out)["readiness"]
    assert rd["feasible"] is False and rd["alignment_time_s"] is None
    assert rd["limit_arcmin"] == pytest.approx(4.74, abs=0.01)  # biases alone exceed 3′
    main(["report", str(cyclone4_path), "--solve-for", "alignment.time"])
    out = capsys.readouterr().out
    assert "**Readiness time.** No alignment time meets ΔA ≤ 3.00′ (RSS)" in out
    assert "| ΔA, ′ (RSS) |" in out


def test_solve_for_needs_a_requirement(tmp_path):
    text = CYCLONE.split("requirement:")[0] + "sensors:" + CYCLONE.split("sensors:")[1]
    proc = report_json(write_spec(tmp_path, text=text), "--solve-for", "alignment.time")
    assert proc.returncode == 2 and "needs a requirement" in proc.stderr


def test_solve_for_choices_agree():
    assert CLI_SOLVE_FOR == SOLVE_FOR


def test_every_term_is_reported(cyclone4_path):
    inv = compute_allocation(load_spec(cyclone4_path))
    assert [t.id for t in inv.terms] == list(CORE_TERM_IDS)


def test_infeasible_in_a_scenario_names_it(tmp_path):
    path = write_spec(tmp_path, """
allocation:
  fixed: [gyro.in_run_bias]
  scenarios:
    - {site: {latitude: 75 deg}, name: arctic}
""")
    proc = report_json(path)
    assert proc.returncode == 3
    assert "of the budget in scenario 'arctic': gyro.in_run_bias (fixed)" in proc.stderr
