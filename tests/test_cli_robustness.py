"""Bad input across every subcommand and option: exit 2 (3 if infeasible), ONE line on stderr
naming the file (or the option) and the field, no traceback, nothing half-written."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
from conftest import ROOT, one_line
from test_spec import FULL, with_, write

from gyroreq.cli import main

SPEC = ROOT / "specs" / "cyclone4.yaml"
COMPARE_SPEC = ROOT / "specs" / "compare-45N.yaml"
DATASHEETS = ROOT / "specs" / "datasheets"
SIM = ["--runs", "4", "--workers", "1", "--no-progress"]


def console(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "gyroreq", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=120)


def no_json_constants(text: str) -> object:
    """json.loads that rejects NaN and Infinity (not JSON: the contract must stay parseable)."""
    def reject(name: str) -> None:
        raise AssertionError(f"{name} in the JSON output")
    return json.loads(text, parse_constant=reject)


# ------------------------------------------------------------------- output files

COMMANDS = {
    "report": ["report", str(SPEC)],
    "compare": ["compare", str(COMPARE_SPEC)],
    "check": ["check", str(SPEC)],
    "schema": ["schema"],
    "simulate": ["simulate", str(SPEC), *SIM],
    "sweep": ["sweep", str(SPEC), "--over", "alignment.time", "--from", "1 min", "--to", "10 min"],
}


@pytest.mark.parametrize("command", list(COMMANDS))
def test_output_into_a_missing_folder(tmp_path, capsys, command):
    target = tmp_path / "no-such-folder" / "out.json"
    assert main([*COMMANDS[command], "-o", str(target)]) == 2
    line = one_line(capsys)
    assert str(target) in line and "--output" in line and "does not exist" in line
    assert not target.parent.exists()


@pytest.mark.parametrize("command", ["report", "check", "schema"])
def test_output_onto_a_directory(tmp_path, capsys, command):
    folder = tmp_path / "existing"
    folder.mkdir()
    (folder / "keep.txt").write_text("kept\n")
    assert main([*COMMANDS[command], "-o", str(folder)]) == 2
    line = one_line(capsys)
    assert str(folder) in line and "is a directory" in line
    assert [p.name for p in folder.iterdir()] == ["keep.txt"]


def test_output_suffix_of_a_format_the_command_cannot_write(tmp_path, capsys):
    target = tmp_path / "sweep.tex"
    assert main([*COMMANDS["sweep"], "-o", str(target)]) == 2
    line = one_line(capsys)
    assert str(target) in line and "--output" in line and "tex" in line
    assert not target.exists()  # not Markdown under a .tex name


FORMAT_COMMANDS = ("report", "compare", "simulate", "sweep")


@pytest.mark.parametrize("command", [*FORMAT_COMMANDS, "check", "schema"])
def test_output_with_an_unknown_suffix(tmp_path, capsys, command):
    target = tmp_path / "out.xyz"
    assert main([*COMMANDS[command], "-o", str(target)]) == 2
    line = one_line(capsys)
    assert line.startswith(f"gyroreq: {target}: --output: unknown output format (the suffix '.xyz'); "
                           "expected one of the suffixes "), line
    assert ".json" in line
    assert ("--format" in line) == (command != "schema")  # schema writes JSON only
    assert not target.exists()  # not Markdown (or text) under a .xyz name


@pytest.mark.parametrize("command", FORMAT_COMMANDS)
def test_output_with_an_unknown_suffix_and_an_explicit_format(tmp_path, capsys, command):
    target = tmp_path / "out.xyz"
    assert main([*COMMANDS[command], "--format", "json", "-o", str(target)]) in (0, 1)
    assert isinstance(json.loads(target.read_text()), dict)


@pytest.mark.parametrize("command", FORMAT_COMMANDS)
def test_output_without_a_suffix_is_markdown(tmp_path, capsys, command):
    target = tmp_path / "out"
    assert main([*COMMANDS[command], "-o", str(target)]) in (0, 1)
    assert target.read_text().lstrip().startswith(("#", "|", "**", "*"))
    with pytest.raises(json.JSONDecodeError):
        json.loads(target.read_text())


@pytest.mark.parametrize(("name", "fmt"), [("c.json", "json"), ("c.xml", "junit"), ("c.txt", "text"),
                                          ("c", "text"), ("c.xyz", "github")])
def test_check_output_suffix_picks_the_format(tmp_path, capsys, name, fmt):
    target = tmp_path / name
    explicit = ["--format", fmt] if name == "c.xyz" else []
    assert main([*COMMANDS["check"], *explicit, "-o", str(target)]) == 1
    text = target.read_text()
    if fmt == "json":
        assert json.loads(text)["exit_code"] == 1
    elif fmt == "junit":
        assert text.startswith("<?xml") and "<testsuite " in text
    elif fmt == "github":
        assert text.startswith("::error file=")
    else:
        assert ": balance: " in text and not text.startswith(("{", "<", "::"))


def test_check_output_suffix_of_a_report_format(tmp_path, capsys):
    target = tmp_path / "check.md"
    assert main([*COMMANDS["check"], "-o", str(target)]) == 2
    assert one_line(capsys) == (
        f"gyroreq: {target}: --output: this command cannot write md (the suffix '.md'); "
        "expected one of the suffixes .txt, .json, .xml (or --format text|json|junit|github)")
    assert not target.exists()


def test_schema_output_suffix(tmp_path, capsys):
    assert main(["schema", "-o", str(tmp_path / "schema.md")]) == 2
    assert "cannot write md" in one_line(capsys)
    for name in ("schema.json", "schema"):
        assert main(["schema", "-o", str(tmp_path / name)]) == 0
        assert json.loads((tmp_path / name).read_text())["$schema"]
    assert main(["schema", "-o", "-"]) == 0


def test_output_with_an_empty_name(capsys):
    assert main(["report", str(SPEC), "-o", ""]) == 2
    assert one_line(capsys) == "gyroreq: --output: expected a file name, got an empty string"


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0,
                    reason="root writes into read-only folders")
def test_output_into_a_read_only_folder(tmp_path, capsys):
    folder = tmp_path / "ro"
    folder.mkdir()
    (folder / "report.md").write_text("previous\n")
    folder.chmod(0o555)
    try:
        assert main(["report", str(SPEC), "-o", str(folder / "report.md")]) == 2
        assert "permission denied" in one_line(capsys)
        assert (folder / "report.md").read_text() == "previous\n"
        assert [p.name for p in folder.iterdir()] == ["report.md"]  # no temporary left
    finally:
        folder.chmod(0o755)


def test_output_failure_has_no_traceback_from_the_console(tmp_path):
    proc = console("report", str(SPEC), "-o", str(tmp_path / "missing" / "r.md"))
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr


# ------------------------------------------------------------------- simulate options

def test_negative_seed(capsys):
    assert main(["simulate", str(SPEC), *SIM, "--seed", "-1"]) == 2
    assert one_line(capsys) == "gyroreq: --seed: expected a non-negative integer, got -1"


@pytest.mark.parametrize("name", ["histogram.docx", "histogram.txt"])
def test_plot_with_an_unknown_suffix(tmp_path, capsys, name):
    plot = tmp_path / name
    assert main(["simulate", str(SPEC), *SIM, "--plot", str(plot)]) == 2
    line = one_line(capsys)
    assert str(plot) in line and "--plot" in line and ".png" in line
    assert list(tmp_path.iterdir()) == []


def test_plot_into_a_missing_folder_or_onto_a_directory(tmp_path, capsys):
    missing = tmp_path / "nowhere" / "h.png"
    assert main(["simulate", str(SPEC), *SIM, "--plot", str(missing)]) == 2
    assert "--plot" in one_line(capsys)
    assert main(["simulate", str(SPEC), *SIM, "--plot", str(tmp_path)]) == 2
    assert "is a directory" in one_line(capsys)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("args", "start"), [
    (["simulate", str(SPEC), "--runs", "0"], "gyroreq: --runs: "),
    (["simulate", str(SPEC), "--rate", "nan"], "gyroreq: --rate: "),
    (["simulate", str(SPEC), "--workers", "0"], "gyroreq: --workers: "),
    (["simulate", str(SPEC), "--noise-study", "--noise-records", "0"], "gyroreq: --noise-records: "),
    (["compare", str(COMPARE_SPEC), "--gyro", str(DATASHEETS / "honeywell-hg9900.yaml")],
     "gyroreq: --gyro: "),
    (["check", str(SPEC), "--report", "a.md", "--report", "b.md"], "gyroreq: --report: "),
], ids=["runs", "rate", "workers", "noise-records", "gyro-unpaired", "check-reports"])
def test_option_errors_name_the_option_not_a_pseudo_file(capsys, args, start):
    assert main(args) == 2
    line = one_line(capsys)
    assert line.startswith(start) and "<input>" not in line


# ------------------------------------------------------------------- warnings

def test_warning_names_the_file_once(tmp_path, capsys):
    path = write(tmp_path, with_(FULL, "site.latitude", "89.999 deg"))
    main(["report", str(path)])
    err = capsys.readouterr().err
    assert err.count(str(path)) == 1, err
    assert err.startswith(f"gyroreq: warning: {path}: site.latitude: ")


# ------------------------------------------------------------------- user templates

@pytest.mark.parametrize(("body", "what"), [
    ("{{ 1 / 0 }}", "ZeroDivisionError"),
    ('{{ 1 + "a" }}', "TypeError"),
    ("{{ doc.name | num }}", "TypeError"),
    ("{{ range(10**9) | list | length }}", "OverflowError"),
    ('{% include "absent.j2" %}', "absent.j2"),
    ('{% extends "absent.html" %}', "absent.html"),
])
def test_template_runtime_errors_are_one_line(tmp_path, capsys, body, what):
    template = tmp_path / "mine.md.j2"
    template.write_text(f"# {{{{ doc.name }}}}\n\n{body}\n", encoding="utf-8")
    out = tmp_path / "out.md"
    assert main(["report", str(SPEC), "--template", str(template), "-o", str(out)]) == 2
    line = one_line(capsys)
    assert line.startswith(f"gyroreq: {template}:3: template error: ") and what in line
    assert not out.exists()


def test_template_not_utf8_or_a_directory(tmp_path, capsys):
    template = tmp_path / "latin.j2"
    template.write_bytes("caf\xe9 {{ doc.name }}".encode("latin-1"))
    assert main(["report", str(SPEC), "--template", str(template)]) == 2
    assert "not UTF-8" in one_line(capsys)
    assert main(["report", str(SPEC), "--template", str(tmp_path)]) == 2
    assert "is a directory" in one_line(capsys)


# ------------------------------------------------------------------- check --report

def test_check_stored_report_not_utf8(tmp_path, capsys):
    stored = tmp_path / "report.md"
    stored.write_bytes(b"\xff\xfe garbage")
    assert main(["check", str(SPEC), "--report", str(stored)]) == 1
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    assert f"{stored}: report: stale: not UTF-8" in captured.out


def test_check_stored_report_is_a_directory(tmp_path, capsys):
    assert main(["check", str(SPEC), "--report", str(tmp_path)]) == 1
    assert f"{tmp_path}: report: stored report is a directory" in capsys.readouterr().out


def test_check_glob_that_matches_nothing(tmp_path, capsys):
    pattern = str(tmp_path / "none" / "*.yaml")
    assert main(["check", pattern]) == 2
    assert f"{pattern}: valid: file not found" in capsys.readouterr().out


# ------------------------------------------------------------------- units and magnitudes

@pytest.mark.parametrize(("value", "hint"), [
    ("0.01 sqrt(-1)*deg/h", "unexpected '-1'"),
    ("0.01 deg/h*(-1)**0.5", "unexpected '-1'"),
    ("0,01 deg/h", "decimal comma"),
], ids=["sqrt-negative", "complex-power", "decimal-comma"])
def test_unit_with_a_complex_or_zero_factor(tmp_path, capsys, value, hint):
    path = write(tmp_path, with_(FULL, "sensors.gyro.bias_repeatability", value))
    assert main(["report", str(path)]) == 2
    line = one_line(capsys)
    assert str(path) in line and ": sensors.gyro.bias_repeatability: " in line and hint in line


@pytest.mark.parametrize(("field", "value"), [
    ("sensors.gyro.bias_repeatability", "1e300 deg/h"),
    ("sensors.gyro.bias_repeatability", "1e-300 deg/h"),
    ("sensors.gyro.scale_factor", 1e300),
    ("requirement.azimuth", "1e300 arcmin"),
    ("requirement.azimuth", "1e-300 arcmin"),
    ("site.gravity", "1e-300 m/s^2"),
    ("alignment.time", "1e300 s"),
], ids=["huge-bias", "tiny-bias", "huge-ratio", "huge-requirement", "tiny-requirement",
        "tiny-gravity", "huge-time"])
@pytest.mark.parametrize("command", ["report", "check"])
def test_out_of_range_magnitudes_are_input_errors(tmp_path, capsys, field, value, command):
    path = write(tmp_path, with_(FULL, field, value))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow RuntimeWarning reaches stderr
        code = main([command, str(path)])
    assert code == 2
    captured = capsys.readouterr()
    text = captured.err if command == "report" else captured.out
    assert f": {field}: " in text and "out of range" in text and str(path) in text
    if command == "report":
        assert len(captured.err.strip().splitlines()) == 1


def test_out_of_range_allocation_bound(tmp_path, capsys):
    data = dict(FULL, allocation={"bounds": {"gyro.bias_repeatability": {"max": "1e300 deg/h"}}})
    path = write(tmp_path, data)
    assert main(["report", str(path)]) == 2
    assert ": allocation.bounds.gyro.bias_repeatability.max: " in one_line(capsys)


@pytest.mark.parametrize(("key", "value", "words"), [
    ("value", 1e300, "out of range"),
    ("unit", "sqrt(-1)*deg/h", "unexpected '-1'"),
])
def test_datasheet_out_of_range_or_complex(tmp_path, capsys, key, value, words):
    import yaml

    sheet = yaml.safe_load((DATASHEETS / "adi-adis16495-1.yaml").read_text(encoding="utf-8"))
    sheet["sensors"]["gyro"]["in_run_bias"][key] = value
    path = tmp_path / "sheet.yaml"
    path.write_text(yaml.safe_dump(sheet, allow_unicode=True), encoding="utf-8")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert main(["compare", str(COMPARE_SPEC), str(path)]) == 2
    line = one_line(capsys)
    assert str(path) in line and "sensors.gyro.in_run_bias" in line and words in line


@pytest.mark.parametrize(("field", "value"), [
    ("site.latitude", "89.999 deg"),
    ("alignment.time", "1e-9 s"),
    ("alignment.max_tilt", "89.9 deg"),
    ("alignment.heading", "1e6 deg"),
    ("requirement.azimuth", "179 deg"),
    ("sensors.gyro.bias_repeatability", "1e-20 deg/h"),
])
def test_extreme_but_valid_values_give_parseable_json(tmp_path, capsys, field, value):
    path = write(tmp_path, with_(FULL, field, value))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code = main(["report", str(path), "--format", "json"])
    assert code in (0, 1)
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    document = no_json_constants(captured.out)
    rss = document["total"]["rss_arcmin"]
    # no azimuth error beyond 180° is printed: such a total is null and the validity says why
    assert (rss is None and document["validity"]["status"] != "valid") or 0 < rss <= 180 * 60


def test_single_axis_north_south_heading_in_a_scenario(tmp_path, capsys):
    data = with_(FULL, "alignment.configuration", "single-axis")
    data["allocation"] = {"scenarios": [{"alignment": {"heading": "90 deg"}}]}
    path = write(tmp_path, data)
    assert main(["report", str(path)]) == 2
    line = one_line(capsys)
    assert f"{path}:" in line and "allocation.scenarios[0].alignment.heading" in line


def test_infeasible_allocation_is_exit_3_and_one_line(tmp_path, capsys):
    data = dict(FULL, allocation={"fixed": {"gyro.bias_repeatability": "1 deg/h"}})
    path = write(tmp_path, data)
    out = tmp_path / "report.md"
    assert main(["report", str(path), "-o", str(out)]) == 3
    line = one_line(capsys)
    assert str(path) in line and "infeasible" in line and "gyro.bias_repeatability" in line
    assert not out.exists()


def test_paper_model_in_the_southern_hemisphere(tmp_path, capsys):
    path = write(tmp_path, with_(FULL, "site.latitude", "-57 deg"))
    assert main(["report", str(path), "--format", "json"]) == 1
    document = json.loads(capsys.readouterr().out)
    assert all(t["azimuth_error_arcmin"] >= 0 for t in document["terms"])


# ------------------------------------------------------------------- files

def test_candidate_that_is_a_directory(tmp_path, capsys):
    (tmp_path / "datasheets").mkdir()
    path = write(tmp_path, dict(FULL, candidates=["datasheets"]))
    assert main(["compare", str(path)]) == 2
    line = one_line(capsys)
    assert "candidates[0]" in line and "is a directory" in line


def test_spec_and_datasheet_swapped(capsys):
    sheet = DATASHEETS / "adi-adis16495-1.yaml"
    assert main(["report", str(sheet)]) == 2
    assert f"{sheet}:" in one_line(capsys)
    assert main(["compare", str(COMPARE_SPEC), str(SPEC)]) == 2
    assert f"{SPEC}:" in one_line(capsys)


@pytest.mark.parametrize("variant", ["bom", "crlf", "bom-crlf"])
def test_bom_and_crlf_read_like_the_plain_file(tmp_path, capsys, variant):
    text = SPEC.read_text(encoding="utf-8")
    if "crlf" in variant:
        text = text.replace("\n", "\r\n")
    if "bom" in variant:
        text = "\ufeff" + text
    path = tmp_path / "spec.yaml"
    path.write_bytes(text.encode("utf-8"))
    assert main(["report", str(path), "--format", "json"]) == 1
    ours = json.loads(capsys.readouterr().out)
    assert main(["report", str(SPEC), "--format", "json"]) == 1
    theirs = json.loads(capsys.readouterr().out)
    for doc, file in ((ours, str(path)), (theirs, str(SPEC))):
        for t in doc["terms"]:   # each value names the file it came from
            assert t["source"].pop("file") == (file if t["source"]["from"] == "spec" else None)
    assert ours["total"] == theirs["total"] and ours["terms"] == theirs["terms"]


def test_ten_megabytes(tmp_path, capsys):
    big = tmp_path / "big.yaml"
    big.write_text(SPEC.read_text(encoding="utf-8") + ("# " + "x" * 98 + "\n") * 100_000,
                   encoding="utf-8")
    assert main(["report", str(big)]) == 1
    capsys.readouterr()
    garbage = tmp_path / "garbage.yaml"
    garbage.write_bytes(bytes(range(256)) * 40_000)
    assert main(["report", str(garbage)]) == 2
    assert str(garbage) in one_line(capsys)


def test_nul_and_control_characters(tmp_path, capsys):
    path = Path(tmp_path / "nul.yaml")
    path.write_bytes(b"gyroreq: 1\x00\nname: x\n")
    assert main(["report", str(path)]) == 2
    assert str(path) in one_line(capsys)


@pytest.mark.parametrize("command", [["report"], ["sweep", "--over", "site.latitude", "--from", "0 deg",
                                                   "--to", "10 deg"], ["simulate", "--runs", "5"]])
def test_output_never_overwrites_the_spec(tmp_path, capsys, command):
    spec = write(tmp_path, FULL)
    before = spec.read_text()
    name, *options = command
    assert main([name, str(spec), *options, "-o", str(spec)]) == 2
    err = capsys.readouterr().err
    assert "--output" in err and "input" in err and len(err.strip().splitlines()) == 1
    assert spec.read_text() == before


def test_unknown_term_name_in_a_user_template_is_shown_as_is(tmp_path, capsys, cyclone4_path):
    template = tmp_path / "t.md.j2"
    template.write_text("{{ term_name('gyro.bogus') }}|{{ term_name('gyro.quantization') }}\n")
    main(["report", str(cyclone4_path), "--template", str(template)])
    assert capsys.readouterr().out.strip() == "gyro.bogus|pulse value"


def test_output_to_a_device_is_written_through_not_replaced(null_device, cyclone4_path):
    """-o onto a character device (one of the test's own, like /dev/null) keeps it a
    character device (as root, -o /dev/null replaced the machine's /dev/null by a file)."""
    import stat

    before = os.stat(null_device)
    assert main(["report", str(cyclone4_path), "-o", str(null_device)]) == 1
    after = os.stat(null_device)
    assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev
    assert sorted(p.name for p in null_device.parent.iterdir()) == ["null"]


def test_output_through_a_symlink_replaces_its_target_and_keeps_the_link(tmp_path, cyclone4_path):
    real = tmp_path / "real.md"
    real.write_text("old\n")
    link = tmp_path / "link.md"
    link.symlink_to(real)
    assert main(["report", str(cyclone4_path), "-o", str(link)]) == 1
    assert link.is_symlink() and real.read_text().startswith("# Cyclone-4")


def test_output_into_a_fifo_is_written_through(tmp_path, cyclone4_path):
    import threading

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_text()))
    reader.start()
    assert main(["report", str(cyclone4_path), "-o", str(fifo)]) == 1
    reader.join(timeout=30)
    assert fifo.exists() and not fifo.is_file() and received[0].startswith("# Cyclone-4")
