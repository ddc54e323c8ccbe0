"""Bad input through the CLI: exit code 2, one line on stderr naming file and field, no traceback."""

import subprocess
import sys

import pytest
from conftest import ROOT
from test_spec import BAD_FIELDS, BAD_FILES, FULL, with_, write

from gyroreq.cli import main


@pytest.mark.parametrize(("data", "field"), [(c[1], c[2]) for c in BAD_FIELDS],
                         ids=[c[0] for c in BAD_FIELDS])
def test_bad_spec_exits_2_with_one_line(tmp_path, capsys, data, field):
    path = write(tmp_path, data)
    out_file = tmp_path / "report.md"
    assert main(["report", str(path), "-o", str(out_file)]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert str(path) in lines[0] and f": {field}: " in lines[0]
    assert captured.out == ""
    assert not out_file.exists()  # nothing half-written


@pytest.mark.parametrize("text", [c[1] for c in BAD_FILES], ids=[c[0] for c in BAD_FILES])
def test_bad_file_exits_2(tmp_path, capsys, text):
    path = write(tmp_path, text)
    assert main(["report", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(path) in err


def test_single_axis_north_south_heading_names_the_field(tmp_path, capsys):
    data = with_(with_(FULL, "alignment.configuration", "single-axis"), "alignment.heading", "90 deg")
    path = write(tmp_path, data)
    assert main(["report", str(path)]) == 2
    err = capsys.readouterr().err
    assert "alignment.heading" in err and "unobservable" in err and str(path) in err


def test_existing_report_is_not_clobbered_by_a_failure(tmp_path, capsys):
    good = tmp_path / "report.md"
    good.write_text("previous report\n")
    bad = write(tmp_path, with_(FULL, "alignment.time", "0 s"))
    assert main(["report", str(bad), "-o", str(good)]) == 2
    assert good.read_text() == "previous report\n"


@pytest.mark.parametrize("case", ["missing", "tag", "dimension", "usage"])
def test_no_traceback_from_the_console(tmp_path, case):
    if case == "missing":
        args = ["report", str(tmp_path / "absent.yaml")]
    elif case == "tag":
        args = ["report", str(write(tmp_path, "gyroreq: 1\nname: !!python/object:os.system x\n"))]
    elif case == "dimension":
        args = ["report", str(write(tmp_path, with_(FULL, "sensors.gyro.bias_repeatability",
                                                        "0.01 m/s")))]
    else:
        args = ["report", "--format", "docx", "x.yaml"]
    proc = subprocess.run([sys.executable, "-m", "gyroreq", *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr


def test_high_latitude_warns_on_stderr(tmp_path, capsys):
    path = write(tmp_path, with_(FULL, "site.latitude", "85 deg"))
    main(["report", str(path)])
    err = capsys.readouterr().err
    assert "warning" in err and "site.latitude" in err


def test_unknown_repeatability_law_through_set_names_the_option(tmp_path, capsys):
    """``--set indexing.repeatability_law=…`` is the term-id shortcut for
    ``sensors.indexing.repeatability_law``: a good law reaches the report, an unknown one
    exits 2 with one line naming the option."""
    import json

    path = write(tmp_path, FULL)
    assert main(["report", str(path), "--format", "json",
                 "--set", "indexing.repeatability_law=cumulative"]) in (0, 1)
    assert json.loads(capsys.readouterr().out)["operating_point"]["repeatability_law"] == "cumulative"
    out_file = tmp_path / "report.md"
    assert main(["report", str(path), "-o", str(out_file),
                 "--set", "indexing.repeatability_law=sometimes"]) == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert "--set indexing.repeatability_law=sometimes: expected one of independent, cumulative" \
        in lines[0]
    assert not out_file.exists()
