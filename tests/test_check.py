"""`gyroreq check`: the CI gate, its exit codes and output formats, on real and bad specs."""

import json
import math
import re
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest
import yaml
from conftest import ARCMIN, ROOT, TABLE1_VALUES_SI

from gyroreq.analyses.check import check_spec
from gyroreq.cli import main
from gyroreq.terms import TERM_IDS

BAD_SPECS = sorted((Path(__file__).parent / "bad_specs").glob("*.yaml"))
CYCLONE4 = str(ROOT / "specs" / "cyclone4.yaml")
BALANCED = str(ROOT / "specs" / "balanced.yaml")


def _cyclone4_overspec() -> dict[str, float]:
    """Over-specification factors tolerance/value of the paper's spec, from the paper's
    closed forms at its operating point (φ = 57°, T = 360 s, θ = 5°, ψ = 0 so c = 1,
    g = 9.81 m/s², w = ½, k_q = √2): with equal shares of 3′ RSS each term's tolerance
    is 3′/(√11·s_i) (0.905′ of ΔA each), and factor = tolerance_i/value_i. The paper's
    conclusion: "tens to hundreds of times"."""
    t, theta, g, time_s = math.tan(math.radians(57)), math.radians(5), 9.81, 360.0
    k_q, w = math.sqrt(2), 0.5
    s = {  # rad of azimuth per SI unit
        "gyro.scale_factor": t * 2 * math.sin(theta) * math.cos(theta),
        "accel.in_run_bias": w * t / (g * math.cos(theta)),
        "accel.scale_factor": t * math.tan(theta),
        "accel.misalignment": t * math.tan(theta),
        "accel.quantization": k_q * t / (g * time_s * math.cos(theta)),
    }
    values = dict(zip(TERM_IDS, TABLE1_VALUES_SI, strict=True))
    return {tid: 3 * ARCMIN / (math.sqrt(11) * s_i) / values[tid] for tid, s_i in s.items()}


CYCLONE4_OVERSPEC = _cyclone4_overspec()


def run(capsys, *args):
    code = main(["check", *args])
    return code, capsys.readouterr().out


def test_paper_spec_fails_on_balance_naming_terms_and_factors(capsys):
    code, out = run(capsys, CYCLONE4)
    assert code == 1
    found = {}
    for line in out.splitlines():
        m = re.match(r".*cyclone4\.yaml:(\d+): balance: (\S+) = .* is ([\d.e+]+)× tighter", line)
        if m:
            found[m.group(2)] = float(m.group(3))
            source_line = Path(CYCLONE4).read_text().splitlines()[int(m.group(1)) - 1]
            assert m.group(2).split(".")[1] + ":" in source_line  # points at the offending field
    assert found.keys() == CYCLONE4_OVERSPEC.keys()
    for term, factor in CYCLONE4_OVERSPEC.items():
        assert found[term] == pytest.approx(factor, rel=3e-3)


def test_balanced_spec_passes(capsys):
    code, out = run(capsys, BALANCED)
    assert code == 0
    assert "0 failed, 0 invalid" in out


def test_max_overspec_is_read_from_the_spec(tmp_path, capsys):
    data = yaml.safe_load(Path(CYCLONE4).read_text())
    data["check"] = {"max_overspec": 5000, "skip": {"requirement": "known: the paper's spec misses 3′"}}
    path = tmp_path / "lenient.yaml"
    path.write_text(yaml.safe_dump(data))
    code, out = run(capsys, str(path))
    assert code == 0, out
    outcomes = {o.check: o for o in check_spec(str(path))}
    assert outcomes["requirement"].status == "skip"
    assert "known: the paper's spec misses 3′" in outcomes["requirement"].reason


@pytest.mark.parametrize("bad", BAD_SPECS, ids=[p.stem for p in BAD_SPECS])
def test_bad_spec_corpus_exits_2_naming_the_field(bad, capsys):
    header = dict(re.findall(r"^# expect-(\w+): ?(.*)$", bad.read_text(), re.M))
    code, out = run(capsys, str(bad))
    assert code == 2
    first = out.splitlines()[0]
    assert first.startswith(f"{bad}:"), first
    assert ": valid: " in first
    if header["field"]:
        assert f"valid: {header['field']}: " in first, first
    assert header["message"] in first


def test_corpus_is_large_enough():
    assert len(BAD_SPECS) >= 30


def test_several_specs_and_worst_exit_code(capsys):
    code, _ = run(capsys, BALANCED, CYCLONE4)
    assert code == 1
    code, _ = run(capsys, BALANCED, str(BAD_SPECS[0]))
    assert code == 2


def test_glob_of_specs(capsys):
    code, out = run(capsys, str(ROOT / "specs" / "*.yaml"))
    assert "cyclone4.yaml" in out or code in (0, 1)


def test_json_format(capsys):
    code, out = run(capsys, CYCLONE4, "--format", "json")
    doc = json.loads(out)
    assert doc["exit_code"] == code == 1
    checks = {c["id"]: c for c in doc["specs"][0]["checks"]}
    assert checks["valid"]["status"] == "pass"
    assert checks["balance"]["status"] == "fail"
    assert {f["term"] for f in checks["balance"]["findings"]} == set(CYCLONE4_OVERSPEC)


def test_junit_format_parses(capsys):
    _code, out = run(capsys, CYCLONE4, BALANCED, str(BAD_SPECS[0]), "--format", "junit")
    root = ET.fromstring(out.encode())
    suite = root.find("testsuite")
    cases = suite.findall("testcase")
    assert len(cases) == 3 * 5 and int(suite.get("tests")) == 15
    failures = [c for c in cases if c.find("failure") is not None]
    errors = [c for c in cases if c.find("error") is not None]
    assert {(c.get("classname").split("/")[-1], c.get("name")) for c in failures} == {
        ("cyclone4.yaml", "requirement"), ("cyclone4.yaml", "balance")}
    assert len(errors) == 1 and errors[0].get("name") == "valid"
    assert int(suite.get("failures")) == 2 and int(suite.get("errors")) == 1


def test_github_annotations(capsys):
    _code, out = run(capsys, CYCLONE4, "--format", "github")
    lines = [line for line in out.splitlines() if line.startswith("::error ")]
    assert len(lines) == 6
    assert all(re.match(r"::error file=[^,]+cyclone4\.yaml,line=\d+,title=gyroreq (balance|requirement)::",
                        line) for line in lines)


def test_stale_report_fails_and_fresh_report_passes(tmp_path, capsys):
    stored = tmp_path / "balanced.md"
    main(["report", BALANCED, "-o", str(stored)])
    code, out = run(capsys, BALANCED, "--report", str(stored))
    assert code == 0, out
    # the report writes the unit in Unicode after a no-break space (0.001 °/h, not 0.001 deg/h)
    stored.write_text(stored.read_text().replace("0.001\u00a0°/h", "0.002\u00a0°/h"))
    code, out = run(capsys, BALANCED, "--report", str(stored))
    assert code == 1
    line = next(f for o in check_spec(BALANCED, report_file=str(stored)) for f in o.findings).line
    assert "0.002\u00a0°/h" in stored.read_text().splitlines()[line - 1]
    assert "report: stale" in out


def test_report_path_from_the_spec(tmp_path, capsys):
    data = yaml.safe_load(Path(BALANCED).read_text())
    data["check"] = {"report": "out/report.json"}
    spec = tmp_path / "s.yaml"
    spec.write_text(yaml.safe_dump(data))
    (tmp_path / "out").mkdir()
    assert run(capsys, str(spec))[0] == 1  # stored report not found
    main(["report", str(spec), "-o", str(tmp_path / "out" / "report.json")])
    assert run(capsys, str(spec))[0] == 0


def test_check_imports_no_solver(tmp_path):
    import subprocess
    import sys

    out_file = str(tmp_path / "check.md")
    code = ("import sys; from gyroreq.cli import main\n"
            f"main(['check', {BALANCED!r}, {CYCLONE4!r}, '-o', {out_file!r}])\n"
            "print('cvxpy' in sys.modules, 'matplotlib' in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert proc.stdout.split() == ["False", "False"], proc.stderr


def test_a_requirement_without_sensor_values_is_not_a_pass(tmp_path, capsys):
    """Nothing to verify is not a pass: the check fails and the report says 'not assessed'."""
    data = yaml.safe_load((ROOT / "specs" / "compare-45N.yaml").read_text())
    data.pop("check", None)
    data.pop("candidates", None)
    path = tmp_path / "empty.yaml"
    path.write_text(yaml.safe_dump(data))
    code, out = run(capsys, str(path))
    assert code == 1
    assert f"{path}:" in out and "requirement: no sensor values to verify the requirement against" in out
    from gyroreq.cli import main as cli

    assert cli(["report", str(path), "--format", "json"]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["requirement"]["verdict"] == "not_assessed" and doc["requirement"]["met"] is False
    assert doc["requirement"]["margin_arcmin"] is None
    assert cli(["report", str(path), "--solve-for", "alignment.time"]) == 2
    assert "no sensor values" in capsys.readouterr().err


def test_check_ids_match_the_schema():
    from gyroreq.analyses.check import CHECK_IDS, CHECKS
    from gyroreq.inputs.schema import CHECK_IDS as SKIPPABLE

    assert tuple(CHECKS) == SKIPPABLE
    assert ("valid", *SKIPPABLE) == CHECK_IDS


def test_candidates_must_meet(tmp_path, capsys):
    data = yaml.safe_load((ROOT / "specs" / "compare-45N.yaml").read_text())
    datasheets = ROOT / "specs" / "datasheets"
    data["check"] = {"candidates_must_meet": True,
                     "skip": {"balance": "no sensor values in this spec",
                              "requirement": "no sensor values in this spec"}}
    # the HG9900's sheet states 5 of the 11 terms: complete it with small values
    sheet = yaml.safe_load((datasheets / "honeywell-hg9900.yaml").read_text())
    extra = {"gyro": {"in_run_bias": "0.001 deg/h", "misalignment": "5 arcsec",
                      "quantization": "0.1 arcsec"},
             "accel": {"in_run_bias": "5 ug", "misalignment": "5 arcsec",
                       "quantization": "1e-5 m/s"}}
    for group, terms in extra.items():
        for term, text in terms.items():
            value, unit = text.split(" ")
            kind = {"in_run_bias": "ieee_b", "quantization": "pulse_value"}.get(term)
            sheet["sensors"][group][term] = {"value": float(value), "unit": unit, "sigma": 1,
                                             "as_published": f"{term}: {text} (test value)",
                                             **({"kind": kind} if kind else {})}
    complete = tmp_path / "hg9900-complete.yaml"
    complete.write_text(yaml.safe_dump(sheet))
    data["candidates"] = [str(complete)]
    passing = tmp_path / "nav.yaml"
    passing.write_text(yaml.safe_dump(data))
    assert run(capsys, str(passing))[0] == 0
    data["candidates"] = [str(datasheets / "honeywell-hg9900.yaml")]
    partial = tmp_path / "partial.yaml"
    partial.write_text(yaml.safe_dump(data))
    code, out = run(capsys, str(partial))
    assert code == 1 and "met (partial)" in out and "gyro.in_run_bias" in out
    data["candidates"] = [str(complete), str(datasheets / "sensonor-stim300.yaml")]
    failing = tmp_path / "mixed.yaml"
    failing.write_text(yaml.safe_dump(data))
    code, out = run(capsys, str(failing))
    assert code == 1
    lines = [line for line in out.splitlines() if ": candidates: " in line]
    assert len(lines) == 1 and "STIM300" in lines[0] and "misses the requirement" in lines[0]


# ------------------------------------------------------------ datasheets and other YAML

def test_a_datasheet_is_validated_as_one_and_its_spec_checks_skipped(capsys):
    sheet = str(ROOT / "specs" / "datasheets" / "honeywell-hg9900.yaml")
    code, out = run(capsys, sheet, "--format", "json")
    assert code == 0
    checks = {c["id"]: c for c in json.loads(out)["specs"][0]["checks"]}
    assert checks["valid"]["status"] == "pass"
    for check_id in ("requirement", "balance", "candidates", "report"):
        assert checks[check_id] == {**checks[check_id], "status": "skip",
                                    "reason": "a datasheet, not a spec"}


def test_an_invalid_datasheet_fails_valid_naming_its_field(tmp_path, capsys):
    text = (ROOT / "specs" / "datasheets" / "honeywell-hg9900.yaml").read_text()
    bad = tmp_path / "sheet.yaml"
    bad.write_text(text.replace("kind: imu", "kind: gyroscope"))
    code, out = run(capsys, str(bad))
    assert code == 2
    line = next(n for n, s in enumerate(bad.read_text().splitlines(), 1) if s.startswith("kind:"))
    assert out.splitlines()[0].startswith(f"{bad}:{line}: valid: kind: expected one of imu, gyro")


def test_yaml_that_is_neither_spec_nor_datasheet_is_invalid(tmp_path, capsys):
    other = tmp_path / "config.yaml"
    other.write_text("repos:\n  - repo: local\n")
    code, out = run(capsys, str(other), BALANCED)
    assert code == 2
    assert out.splitlines()[0] == (
        f"{other}:1: valid: gyroreq: missing required key 'gyroreq' (e.g. gyroreq: 1): "
        "neither a spec nor a datasheet (top-level 'gyroreq_datasheet: 1')")
    outcomes = check_spec(str(other))
    assert [o.status for o in outcomes] == ["error", "skip", "skip", "skip", "skip"]


def test_a_spec_with_a_datasheet_key_is_checked_as_a_spec(tmp_path, capsys):
    spec = tmp_path / "both.yaml"
    spec.write_text(Path(BALANCED).read_text() + "gyroreq_datasheet: 1\n")
    code, out = run(capsys, str(spec))
    assert code == 2
    assert "valid: gyroreq_datasheet: unknown key 'gyroreq_datasheet'" in out


def test_candidate_and_requirement_messages_use_plain_numbers(tmp_path, capsys):
    # a candidate ten times worse than the STIM300 (≈ 2500′): plain "2520′", not "2.52e+03′"
    text = (ROOT / "specs" / "datasheets" / "sensonor-stim300.yaml").read_text()
    assert "      value: 0.5\n      unit: deg/h\n" in text
    sheet = tmp_path / "worse.yaml"
    sheet.write_text(text.replace("      value: 0.5\n      unit: deg/h\n",
                                  "      value: 5\n      unit: deg/h\n", 1))
    data = yaml.safe_load((ROOT / "specs" / "compare-45N.yaml").read_text())
    data["check"] = {"candidates_must_meet": True,
                     "skip": {"balance": "no sensor values in this spec",
                              "requirement": "no sensor values in this spec"}}
    data["candidates"] = [str(sheet)]
    spec = tmp_path / "spec.yaml"
    spec.write_text(yaml.safe_dump(data))
    code, out = run(capsys, str(spec))
    assert code == 1
    line = next(line for line in out.splitlines() if ": candidates: " in line)
    m = re.search(r"gives (\S+)′: misses the requirement by (\S+)′", line)
    assert m, line
    total, missed = m.groups()
    assert "e" not in total + missed and float(total) > 1000, line
    assert float(total) - float(missed) == pytest.approx(3.0, abs=1)
    code, out = run(capsys, CYCLONE4)
    assert ("requirement: the spec's sensors give 4.99′ (RSS, 1σ) > 3.00′ required; dominant term "
            "gyro.bias_repeatability (4.20′)") in out
