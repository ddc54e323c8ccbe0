"""Command-line conventions: Ctrl-C, ``-`` for standard input, shell completion, EXAMPLES
epilogs, ``check --junit`` beside another format, ``--reproducible``, MemoryError."""

from __future__ import annotations

import hashlib
import io
import json
import shlex
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from conftest import ROOT, one_line

import gyroreq.inputs.yamlio as yamlio
import gyroreq.report.output as output
from gyroreq.cli import INTERRUPTED, build_parser, main
from gyroreq.cli.help_examples import EXAMPLES

SPEC = ROOT / "specs" / "cyclone4.yaml"
BALANCED = ROOT / "specs" / "balanced.yaml"


def gyroreq(*args: str, stdin: bytes | None = None, cwd: Path = ROOT) -> subprocess.CompletedProcess[bytes]:
    return subprocess.run([sys.executable, "-m", "gyroreq", *args], cwd=cwd, input=stdin,
                          capture_output=True, timeout=300)


@pytest.fixture
def stdin(monkeypatch: pytest.MonkeyPatch):
    """Feed bytes to the in-process CLI's standard input (read once per process, so reset)."""
    def feed(data: bytes) -> None:
        monkeypatch.setattr(yamlio, "_stdin_text", None)
        monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(data), encoding="utf-8"))
    yield feed
    yamlio._stdin_text = None


# ------------------------------------------------------------------- Ctrl-C

def interruptible() -> None:
    """In the child: SIGINT back to its default. A test run in the background (nohup, '&' in a
    script) inherits SIGINT ignored, and Python then keeps ignoring it, as a shell job should."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupt(args: list[str], after: float, cwd: Path) -> tuple[int, str]:
    proc = subprocess.Popen([sys.executable, "-m", "gyroreq", *args], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=interruptible)
    time.sleep(after)
    assert proc.poll() is None, "the command ended before the interrupt; give it more work"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    return proc.returncode, err


@pytest.mark.parametrize("args", [
    ["simulate", str(SPEC), "--runs", "100000", "--no-progress", "-o", "out.json"],
    ["sweep", str(ROOT / "specs" / "north-finder.yaml"), "--over", "site.latitude", "--from",
     "0 deg", "--to", "80 deg", "--steps", "10000", "-o", "out.html"],
], ids=["simulate", "sweep"])
def test_ctrl_c_is_one_line_exit_130_and_leaves_no_file(tmp_path, args):
    code, err = _interrupt(args, after=3.0, cwd=tmp_path)
    assert code == INTERRUPTED == 130
    assert err == "gyroreq: interrupted\n"
    assert list(tmp_path.iterdir()) == []


def test_an_interrupt_while_writing_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    target = tmp_path / "report.md"
    target.write_text("old\n", encoding="utf-8")

    def interrupted(fd: int) -> None:  # Ctrl-C once the temporary file holds the data
        raise KeyboardInterrupt

    monkeypatch.setattr(output.os, "fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        output.write_atomic(target, "new\n")
    assert target.read_text(encoding="utf-8") == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["report.md"]


def test_memory_error_is_one_line(monkeypatch, capsys):
    import gyroreq.analyses.reporting as reporting

    def exhausted(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(reporting, "build_report", exhausted)
    assert main(["report", str(SPEC)]) == 2
    line = one_line(capsys)
    assert line.startswith("gyroreq: out of memory") and "--runs" in line


# ------------------------------------------------------------------- standard input

def test_a_spec_from_stdin_gives_the_same_report(stdin, capsys):
    data = SPEC.read_bytes()
    assert main(["report", str(SPEC), "--format", "json"]) in (0, 1)
    from_file = json.loads(capsys.readouterr().out)
    stdin(data)
    assert main(["report", "-", "--format", "json"]) in (0, 1)
    from_stdin = json.loads(capsys.readouterr().out)
    assert from_stdin["file"] == "<stdin>"
    assert from_stdin["provenance"]["spec_sha256"] == hashlib.sha256(data).hexdigest()
    assert from_stdin["provenance"]["spec_sha256"] == from_file["provenance"]["spec_sha256"]
    for doc in (from_file, from_stdin):
        assert {t["source"]["file"] for t in doc["terms"] if t["source"]["from"] == "spec"} == {
            doc.pop("file")}
        for t in doc["terms"]:
            t["source"].pop("file")
    assert from_stdin == from_file


def test_stdin_through_a_pipe_in_a_real_process():
    out = gyroreq("report", "-", stdin=SPEC.read_bytes())
    assert out.returncode == 1  # the paper's sensors miss their 3′ requirement (4.99′ RSS)
    assert "4.99′" in out.stdout.decode("utf-8")


@pytest.mark.parametrize(("text", "line", "field"), [
    (SPEC.read_text(encoding="utf-8").replace("latitude: 57 deg", "latitude: 95 deg"), None,
     "site.latitude"),
    ("gyroreq: 1\nname: x\n", 1, "site"),
    ("gyroreq: 1\nname: [unclosed\n", None, None),
])
def test_bad_stdin_is_reported_as_stdin_line(stdin, capsys, text, line, field):
    stdin(text.encode("utf-8"))
    assert main(["report", "-"]) == 2
    message = one_line(capsys)
    assert message.startswith("gyroreq: <stdin>:")
    if line is not None:
        assert message.startswith(f"gyroreq: <stdin>:{line}:")
    if field is not None:
        assert f" {field}:" in message
    if "95 deg" in text:
        expected = 1 + text.splitlines().index(next(t for t in text.splitlines() if "95 deg" in t))
        assert message.startswith(f"gyroreq: <stdin>:{expected}:")


def test_stdin_that_is_not_utf8(stdin, capsys):
    data = b"gyroreq: 1\nname: \xff\xfe\n"
    stdin(data)
    assert main(["report", "-"]) == 2
    assert one_line(capsys) == f"gyroreq: <stdin>: not UTF-8 text (byte {data.index(0xff)})"


def test_stdin_can_stand_for_one_input_only(stdin, capsys):
    stdin(SPEC.read_bytes())
    assert main(["diff", "-", "-"]) == 2
    assert "standard input ('-') given for 2 inputs" in one_line(capsys)


def test_check_reads_a_spec_from_stdin(stdin, capsys):
    stdin(BALANCED.read_bytes())
    code = main(["check", "-", "--format", "json", "--reproducible"])
    doc = json.loads(capsys.readouterr().out)
    assert [s["file"] for s in doc["specs"]] == ["<stdin>"]
    assert code == doc["exit_code"]


# ------------------------------------------------------------------- completion

def _subcommands() -> list[str]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return sorted(sub.choices)


@pytest.mark.parametrize("shell", ["bash", "zsh"])
def test_completion_names_every_subcommand_and_option(capsys, shell):
    assert main(["completion", shell]) == 0
    script = capsys.readouterr().out
    for command in _subcommands():
        assert command in script
    for option in ("--solve-for", "--per-term", "--junit", "--reproducible", "--set"):
        assert option in script


@pytest.mark.skipif(shutil.which("bash") is None, reason="bash not installed")
def test_bash_completion_script_is_valid_bash(tmp_path):
    out = gyroreq("completion", "bash", "-o", str(tmp_path / "gyroreq.bash"))
    assert out.returncode == 0, out.stderr
    check = subprocess.run(["bash", "-n", str(tmp_path / "gyroreq.bash")], capture_output=True)
    assert check.returncode == 0, check.stderr
    # the script completes the subcommands of a real command line
    probe = subprocess.run(["bash", "-c", f"source {tmp_path / 'gyroreq.bash'}; "
                            "COMP_WORDS=(gyroreq rep); COMP_CWORD=1; COMP_LINE='gyroreq rep'; "
                            "COMP_POINT=${#COMP_LINE}; _shtab_gyroreq; printf '%s\\n' \"${COMPREPLY[@]}\""],
                           capture_output=True, text=True)
    assert probe.stdout.split() == ["report"], probe.stderr


def test_completion_without_shtab_names_the_extra(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "shtab", None)
    assert main(["completion", "bash"]) == 2
    assert "pip install 'gyroreq[completion]'" in one_line(capsys)


# ------------------------------------------------------------------- EXAMPLES

def test_every_subcommand_has_examples_in_its_help(capsys):
    assert sorted(EXAMPLES) == _subcommands()
    for command in _subcommands():
        with pytest.raises(SystemExit):
            main([command, "--help"])
        help_text = capsys.readouterr().out
        assert "examples:" in help_text
        for line, _ in EXAMPLES[command]:
            assert line in help_text  # printed as written, not re-wrapped


@pytest.mark.parametrize("command", sorted(EXAMPLES))
def test_every_example_parses(command):
    parser = build_parser()
    for line, _ in EXAMPLES[command]:
        for part in line.split(" | "):
            words = shlex.split(part.split(" > ")[0])  # the command, without a shell redirection
            assert words[0] == "gyroreq"
            parser.parse_args(words[1:])  # argparse exits 2 on an unknown option


RUNNABLE = [line for command in ("report", "check", "schema", "example")
            for line, _ in EXAMPLES[command] if " -o " not in line and " | " not in line]
"""The examples that read only bundled files and write to stdout."""


@pytest.mark.parametrize("line", RUNNABLE)
def test_examples_run(line, capsys):
    code = main(shlex.split(line)[1:])
    assert code in (0, 1), capsys.readouterr().err
    assert capsys.readouterr().out


# ------------------------------------------------------------------- check --junit

def test_check_writes_junit_beside_another_format(tmp_path):
    out = gyroreq("check", "specs/*.yaml", "--format", "json", "-o", str(tmp_path / "c.json"),
                  "--junit", str(tmp_path / "c.xml"))
    doc = json.loads((tmp_path / "c.json").read_text(encoding="utf-8"))
    assert out.returncode == doc["exit_code"] == 1
    suite = ET.parse(tmp_path / "c.xml").getroot().find("testsuite")
    cases = suite.findall("testcase")
    statuses = [c["status"] for s in doc["specs"] for c in s["checks"]]
    assert len(cases) == len(statuses) == int(suite.get("tests"))
    assert int(suite.get("failures")) == statuses.count("fail") > 0
    assert int(suite.get("skipped")) == statuses.count("skip")
    for case, status in zip(cases, statuses, strict=True):
        assert (case.find("failure") is not None) == (status == "fail")


def test_junit_and_output_cannot_be_the_same_file(tmp_path, capsys):
    target = tmp_path / "c.xml"
    assert main(["check", str(BALANCED), "-o", str(target), "--junit", str(target)]) == 2
    assert "--junit: is also the --output file" in one_line(capsys)
    assert not target.exists()


def test_junit_cannot_overwrite_the_spec(tmp_path, capsys):
    spec = tmp_path / "s.yaml"
    spec.write_bytes(BALANCED.read_bytes())
    assert main(["check", str(spec), "--junit", str(spec)]) == 2
    assert "--junit: is also the command's input" in one_line(capsys)
    assert spec.read_bytes() == BALANCED.read_bytes()


# ------------------------------------------------------------------- --reproducible

def test_reproducible_junit_has_no_times(tmp_path):
    for name in ("a.xml", "b.xml"):
        gyroreq("check", str(BALANCED), "--junit", str(tmp_path / name), "--reproducible")
    a, b = (tmp_path / "a.xml").read_bytes(), (tmp_path / "b.xml").read_bytes()
    assert a == b and b"time=" not in a
    gyroreq("check", str(BALANCED), "--junit", str(tmp_path / "c.xml"))
    assert b"time=" in (tmp_path / "c.xml").read_bytes()
