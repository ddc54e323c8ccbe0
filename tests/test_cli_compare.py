"""``gyroreq compare``: exit codes, the JSON contract, every output format, bad datasheets."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import pytest
import yaml
from conftest import ROOT
from test_datasheet import BAD

from gyroreq.analyses.compare import pair as pair_candidate
from gyroreq.cli import main
from gyroreq.inputs.datasheet import load_datasheet
from gyroreq.inputs.spec import load_spec
from gyroreq.model import sensitivities
from gyroreq.model.combination import combine_rss, contributions
from gyroreq.terms import TERM_IDS

EXAMPLE = ROOT / "specs" / "compare-45N.yaml"
SHEETS = ROOT / "specs" / "datasheets"
CONTRACT = ("name", "total_rss_arcmin", "met", "margin_arcmin", "dominant_term",
            "readiness_time_s", "missing_terms", "exceeding")


def run_json(capsys, *args: str) -> tuple[int, dict]:
    code = main(["compare", *args, "--format", "json"])
    return code, json.loads(capsys.readouterr().out)


def test_example_spec_json_contract(capsys):
    code, doc = run_json(capsys, str(EXAMPLE))
    assert code == 1  # the HG9900 meets the requirement only on the terms its datasheet states
    assert doc["summary"]["met"] == 0 and doc["summary"]["met_partial"] == 1
    best = doc["candidates"][0]
    assert best["met"] and best["verdict"] == "met (partial)" and best["missing_terms"]
    assert doc["kind"] == "compare"
    cands = doc["candidates"]
    assert len(cands) == len(list(SHEETS.glob("*.yaml"))) + 1
    for c in cands:
        assert set(CONTRACT) <= set(c)
        assert all(set(e) == {"id", "factor"} and e["factor"] > 1 for e in c["exceeding"])
    possible = [c for c in cands if c["verdict"] != "impossible"]
    impossible = [c for c in cands if c["verdict"] == "impossible"]
    assert cands == possible + impossible  # impossible candidates rank last
    margins = [c["margin_arcmin"] for c in possible]
    assert margins == sorted(margins, reverse=True)
    # a unit whose horizontal-rate error reaches the horizontal Earth rate Ω·cos 45° = 10.6 °/h,
    # at its stated values or for more than 1 % of its units
    w_deg_h = 7.2921150e-5 * math.cos(math.radians(45)) * 180 / math.pi * 3600
    for c in impossible:
        assert c["met"] is False and c["total_arcmin"] is None and c["margin_arcmin"] is None
        reason = c["validity"]["reason"]
        if c["validity"]["status"] == "impossible":
            assert f"≥ horizontal Earth rate {w_deg_h:.3g} °/h at 45" in reason
        else:
            assert c["validity"]["status"] == "gyrocompassing_impossible"
            assert c["validity"]["impossible_fraction"] > 0.01
            assert f"(horizontal Earth rate {w_deg_h:.3g} °/h at 45" in reason
    top = cands[0]
    # σ reading with atan2: both the bias and the ARW combine by RSS over the gyros, with no
    # methodic factor: 0.0035 °/h / W = 1.13′ against R/(W·√T) = 0.002 °/√h / √(1/6 h) / W
    # = 1.58′ at 45°, 10 min: the HG9900's angle random walk dominates.
    assert (top["name"], top["met"], top["dominant_term"]) == \
        ("Honeywell HG9900", True, "gyro.random_walk")
    assert top["readiness_time_s"] < 600
    stim = next(c for c in cands if "STIM300" in c["name"])
    assert stim["met"] is False and stim["readiness_time_s"] is None
    assert "gyro.bias_repeatability" in stim["missing_terms"]
    unassessed = {u["id"]: u for u in stim["unassessed"]}
    assert "not run-to-run repeatability" in unassessed["gyro.bias_repeatability"]["remark"]


def test_none_meets_exits_1(capsys):
    code, doc = run_json(capsys, str(EXAMPLE), str(SHEETS / "sensonor-stim300.yaml"),
                         str(SHEETS / "adi-*.yaml"))
    assert code == 1
    totals = [c["total_arcmin"] for c in doc["candidates"] if c["total_arcmin"] is not None]
    assert doc["candidates"][0]["total_arcmin"] == min(totals)  # ranked by margin: least total first
    assert doc["summary"]["met"] == 0 and not any(c["met"] for c in doc["candidates"])


def test_gyro_and_accel_from_two_datasheets(capsys):
    code, doc = run_json(capsys, str(EXAMPLE), "--gyro", str(SHEETS / "emcore-dsp-1760.yaml"),
                         "--accel", str(SHEETS / "honeywell-hg9900.yaml"))
    assert code == 1
    (c,) = doc["candidates"]
    assert c["name"] == "EMCORE (formerly KVH Industries) DSP-1760 gyros + Honeywell HG9900 accelerometers"
    assert [s["groups"] for s in c["sources"]] == [["gyro"], ["accel"]]
    # the readiness time is where the direct budget of the same sensors reaches the 3′ target
    t = c["readiness_time_s"]
    spec = load_spec(EXAMPLE)
    pair = pair_candidate(load_datasheet(SHEETS / "emcore-dsp-1760.yaml"),
                          load_datasheet(SHEETS / "honeywell-hg9900.yaml"))
    values = pair.values_si(spec.requirement.sigma)
    at_t = combine_rss(contributions(sensitivities(spec.op.with_(alignment_time=t), spec.options), values))
    assert at_t == pytest.approx(spec.requirement.azimuth, rel=1e-5)
    assert t > spec.op.alignment_time  # the 10 minutes of the spec are not enough


@pytest.mark.parametrize("fmt", ["md", "html", "tex", "csv", "json"])
def test_every_format_renders_to_a_file(tmp_path, capsys, fmt):
    out = tmp_path / f"compare.{fmt}"
    assert main(["compare", str(EXAMPLE), "-o", str(out)]) == 1  # HG9900: met (partial)
    text = out.read_text(encoding="utf-8")
    assert "HG9900" in text
    if fmt == "csv":
        rows = list(csv.DictReader(io.StringIO(text)))
        assert rows[0]["name"] == "Honeywell HG9900" and rows[0]["met"] == "True"
        assert "dA_arcmin.gyro.random_walk" in rows[0]
    if fmt == "html":
        assert text.count('<tr class="candidate met"') == 1 and "<script" not in text
    if fmt == "md":
        assert "| 1 | Honeywell HG9900 |" in text


def test_mismatched_pairs_exit_2(capsys):
    assert main(["compare", str(EXAMPLE), "--gyro", str(SHEETS / "emcore-dsp-1760.yaml")]) == 2
    assert "--gyro and --accel come in pairs" in capsys.readouterr().err


def test_gyro_sheet_as_accelerometer_exits_2(capsys):
    code = main(["compare", str(EXAMPLE), "--gyro", str(SHEETS / "honeywell-hg9900.yaml"),
                 "--accel", str(SHEETS / "emcore-dsp-1760.yaml")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "no accelerometers" in err and len(err.splitlines()) == 1


def test_spec_without_requirement_exits_2(tmp_path, capsys):
    data = yaml.safe_load(EXAMPLE.read_text())
    del data["requirement"]
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(data))
    assert main(["compare", str(spec), str(SHEETS / "honeywell-hg9900.yaml")]) == 2
    assert "requirement" in capsys.readouterr().err


def test_infeasible_allocation_exits_3_with_the_reports_message(tmp_path, capsys):
    # compare-45N (strict model, worst heading) with a 1 deg/h floor on the gyro bias
    data = yaml.safe_load(EXAMPLE.read_text())
    data["allocation"] = {"bounds": {"gyro.bias_repeatability": {"min": "1 deg/h"}}}
    del data["candidates"]
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(data))
    out = tmp_path / "compare.md"
    assert main(["compare", str(spec), str(SHEETS / "honeywell-hg9900.yaml"), "-o", str(out)]) == 3
    compare_err = capsys.readouterr()
    assert main(["report", str(spec)]) == 3
    report_err = capsys.readouterr().err
    assert compare_err.out == "" and not out.exists()
    assert compare_err.err == report_err
    line = compare_err.err.strip()
    assert "\n" not in line
    # the floor alone: ΔA = s·1 °/h against 3′, a share (s·1 °/h / 3′)² of the variance budget
    loaded = load_spec(spec)
    s_bias = sensitivities(loaded.op, loaded.options)[TERM_IDS.index("gyro.bias_repeatability")]
    floor = s_bias * math.radians(1) / 3600 / (math.pi / 10800)
    share = f"{(floor / 3) ** 2:.1%}"
    assert line == (f"gyroreq: {spec}: infeasible requirement ΔA ≤ 3′ (RSS, 1σ): floors and "
                    f"fixed values alone use {share} of the budget: gyro.bias_repeatability "
                    f"(floor) {share}; the smallest feasible target is {floor:.4g}′")
    assert " rad" not in line and "infeasible. " not in line


def test_no_candidates_exits_2(tmp_path, capsys):
    data = yaml.safe_load(EXAMPLE.read_text())
    del data["candidates"]
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(data))
    assert main(["compare", str(spec)]) == 2
    assert "no candidates" in capsys.readouterr().err


def test_candidate_glob_without_match_names_the_spec_line(tmp_path, capsys):
    data = yaml.safe_load(EXAMPLE.read_text())
    data["candidates"] = ["nothing/*.yaml"]
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(data, sort_keys=False))
    assert main(["compare", str(spec)]) == 2
    err = capsys.readouterr().err
    assert f"{spec}:" in err and "candidates[0]" in err and "no datasheet matches" in err


def test_bad_candidate_entry_is_a_schema_error(tmp_path, capsys):
    data = yaml.safe_load(EXAMPLE.read_text())
    data["candidates"] = [{"gyr": "a.yaml", "accel": "b.yaml"}]
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(data, sort_keys=False))
    assert main(["compare", str(spec)]) == 2
    assert "candidates[0]" in capsys.readouterr().err


@pytest.mark.parametrize(("data", "field"), [(c[1], c[2]) for c in BAD], ids=[c[0] for c in BAD])
def test_bad_datasheet_exits_2_with_one_line(tmp_path: Path, capsys, data, field):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    out = tmp_path / "out.md"
    assert main(["compare", str(EXAMPLE), str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(bad) in err[0] and f": {field}: " in err[0]
    assert not out.exists()


def test_datasheet_file_not_found_exits_2(tmp_path, capsys):
    assert main(["compare", str(EXAMPLE), str(tmp_path / "absent.yaml")]) == 2
    assert "file not found" in capsys.readouterr().err
