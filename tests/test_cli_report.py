"""`gyroreq report` end to end: Markdown, JSON contract, exit codes, fast start."""

import json
import subprocess
import sys

import pytest
from conftest import HAND_ARCMIN, ROOT

from gyroreq.cli import main
from gyroreq.terms import CORE_TERM_IDS


def run_cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "gyroreq", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=120)


def test_report_json_contract(cyclone4_path, capsys):
    code = main(["report", str(cyclone4_path), "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    assert code == 1  # 4.2′ of gyro bias alone exceeds 3′: requirement not met
    op = doc["operating_point"]
    assert op["latitude_deg"] == pytest.approx(57)
    assert op["alignment_time_s"] == pytest.approx(360)
    assert op["max_tilt_deg"] == pytest.approx(5)
    assert op["heading"] == pytest.approx(0)
    assert op["configuration"] == "three-axis"
    assert op["model"] == "paper"
    assert op["gravity_mps2"] == pytest.approx(9.81)
    assert [t["id"] for t in doc["terms"]] == list(CORE_TERM_IDS)
    first = doc["terms"][0]
    for key in ("id", "value", "unit", "value_si", "sensitivity_si", "azimuth_error_arcmin", "share"):
        assert key in first
    assert first["value"] == pytest.approx(0.01) and first["unit"] == "deg/h"
    assert first["value_si"] == pytest.approx(4.848137e-8, rel=1e-6)
    assert first["azimuth_error_arcmin"] == pytest.approx(HAND_ARCMIN["gyro.bias_repeatability"], abs=5e-3)
    assert sum(t["share"] for t in doc["terms"]) == pytest.approx(1.0)
    errors = [t["azimuth_error_arcmin"] for t in doc["terms"]]
    assert doc["total"]["rss_arcmin"] == pytest.approx(sum(e**2 for e in errors) ** 0.5)
    assert doc["total"]["sum_arcmin"] == pytest.approx(sum(errors))
    assert doc["total"]["rss_arcmin"] == pytest.approx(5.0, abs=0.1)
    req = doc["requirement"]
    assert req == {**req, "azimuth_arcmin": pytest.approx(3), "combine": "rss", "sigma": 1, "met": False}


def test_report_markdown_layout(cyclone4_path, capsys):
    main(["report", str(cyclone4_path)])
    out = capsys.readouterr().out
    assert out.index("Laser gyros") < out.index("Accelerometers")
    # units in Unicode, joined to their number by a no-break space (U+00A0)
    assert "| run-to-run bias Δω | `gyro.bias_repeatability` | 0.01\u00a0°/h | 4.20 |" in out
    assert "Total, RSS" in out and "Total, linear sum" in out
    assert "NOT met" in out
    assert "φ = 57°" in out and "T = 360\u00a0s" in out and "ψ = 0" in out, out
    assert "at 1σ" in out


def test_report_output_file_infers_format(cyclone4_path, tmp_path):
    target = tmp_path / "r.json"
    main(["report", str(cyclone4_path), "-o", str(target)])
    assert json.loads(target.read_text())["terms"][0]["id"] == "gyro.bias_repeatability"


def test_not_given_terms_are_reported(tmp_path, capsys):
    spec = tmp_path / "s.yaml"
    spec.write_text("gyroreq: 1\nname: partial\nsite: {latitude: 45 deg}\n"
                    "alignment: {time: 10 min}\nsensors:\n  gyro: {bias_repeatability: 0.003 deg/h}\n")
    assert main(["report", str(spec), "--format", "json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    missing = [t for t in doc["terms"] if not t["given"]]
    assert len(missing) == 10 and all(t["value"] is None and t["azimuth_error_arcmin"] == 0 for t in missing)
    assert any("accel.quantization was not given" in r for r in doc["remarks"])
    assert doc["requirement"] is None
    assert doc["operating_point"]["heading"] == "worst"
    assert doc["operating_point"]["model"] == "strict"


def test_three_sigma_value_is_converted(tmp_path, capsys):
    spec = tmp_path / "s.yaml"
    spec.write_text("gyroreq: 1\nname: s\nsite: {latitude: 45 deg}\nalignment: {time: 10 min}\n"
                    "requirement: {azimuth: 3 arcmin}\n"
                    "sensors:\n  gyro: {bias_repeatability: {value: 0.03, unit: deg/h, sigma: 3}}\n")
    main(["report", str(spec), "--format", "json"])
    doc = json.loads(capsys.readouterr().out)
    assert doc["terms"][0]["value_si"] == pytest.approx(0.01 * 4.848137e-6, rel=1e-6)
    assert any("3σ" in r and "1σ" in r for r in doc["remarks"])


HELP_HEAVY = ("cvxpy", "matplotlib", "pandas", "numpy", "pint")
REPORT_HEAVY = ("cvxpy", "matplotlib", "pandas")


@pytest.mark.parametrize(("args", "heavy"), [(["--help"], HELP_HEAVY),
                                             (["report", "specs/cyclone4.yaml"], REPORT_HEAVY)])
def test_fast_start_imports_neither_cvxpy_nor_matplotlib(args, heavy):
    code = (f"import sys, runpy; sys.argv=['gyroreq', *{args!r}]\n"
            "try:\n    runpy.run_module('gyroreq', run_name='__main__')\n"
            "except SystemExit:\n    pass\n"
            f"bad=[m for m in {heavy!r} if m in sys.modules]\n"
            "sys.stderr.write('HEAVY:'+','.join(bad))\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert proc.stderr.strip().endswith("HEAVY:"), proc.stderr


def test_console_entry_points(cyclone4_path):
    proc = run_cli("report", str(cyclone4_path), "--format", "json")
    assert proc.returncode == 1 and json.loads(proc.stdout)["requirement"]["met"] is False
    assert run_cli("--version").stdout.startswith("gyroreq ")


def test_schema_command_prints_json_schema(capsys):
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["type"] == "object"
    assert "sensors" in schema["properties"]
