"""The mutation fuzzer in the suite: mutated bundled specs and datasheets through every command,
each run in a capped child (tests/fuzz/mutate.py), with no failure.

A few hundred command runs here (``GYROREQ_FUZZ_CASES`` cases of seed ``GYROREQ_FUZZ_SEED``);
thousands on demand: ``python tests/fuzz/mutate.py --cases 3000 --seed 1``.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from fuzz.mutate import (
    ALL_COMMANDS,
    COMPARE_SPEC,
    SPECIAL_WORDS,
    WORDS,
    Invocation,
    Stats,
    classify,
    put_special_files,
    run_cases,
    run_child,
    special_files,
    summary,
)

CASES = int(os.environ.get("GYROREQ_FUZZ_CASES", "36"))
SEED = int(os.environ.get("GYROREQ_FUZZ_SEED", "2024"))


def test_mutants_through_every_command_keep_the_contract(capsys: pytest.CaptureFixture[str]) -> None:
    stats = Stats()
    failures = run_cases(CASES, SEED, ALL_COMMANDS, stats=stats)
    report = summary(failures, stats, SEED)
    with capsys.disabled():
        print("\n" + report.splitlines()[0])
    assert stats.invocations >= min(200, 6 * CASES), report
    assert set(stats.commands) >= {"report", "check", "compare", "simulate", "sweep", "diff", "export"}
    assert not failures, report


# --------------------------------------------------------------------------- the fuzzer's own checks
# A stand-in for gyroreq.cli.main (the forked child sees the patched attribute) shows that the
# caps hold and that the classification catches what it must.

def _invocation(tmp_path: Path) -> Invocation:
    out = tmp_path / "out"
    return Invocation("report", ["report", "spec.yaml", "-o", str(out / "r.md")], ("r.md",),
                      ("spec.yaml",), out)


def _fake_main(behaviour: str, out: Path) -> Callable[[object], int]:
    def fake(argv: object) -> int:
        if behaviour == "sleep":
            time.sleep(30)
        elif behaviour == "memory":
            try:
                block = bytearray(3 * 2**30)  # beyond the 1.5 GB cap (over the parent's own size)
            except MemoryError:
                print("gyroreq: out of memory: reduce the run's size", file=sys.stderr)
                return 2
            del block
            return 0
        elif behaviour == "raise":
            raise RuntimeError("boom")
        elif behaviour == "leftover":
            (out / "r.md").write_text("ok\n")
            (out / ".r.md.tmp1234").write_text("half\n")
            return 0
        elif behaviour == "two-lines":
            print("gyroreq: spec.yaml: one\nand two", file=sys.stderr)
            return 2
        elif behaviour == "no-file-named":
            print("gyroreq: something is wrong", file=sys.stderr)
            return 2
        elif behaviour == "written-on-error":
            (out / "r.md").write_text("half\n")
            print("gyroreq: spec.yaml: sensors: bad", file=sys.stderr)
            return 2
        elif behaviour == "exit-7":
            return 7
        elif behaviour == "ok":
            (out / "r.md").write_text("ok\n")
            print("gyroreq: warning: spec.yaml: site.latitude: far north", file=sys.stderr)
            return 1
        return 0
    return fake


@pytest.mark.parametrize(("behaviour", "expected"), [
    ("sleep", "alarm: still running"), ("memory", None), ("raise", "traceback (RuntimeError: boom)"),
    ("leftover", "left ['.r.md.tmp1234']"), ("two-lines", "2 lines on stderr with exit 2"),
    ("no-file-named", "the error line names no input"), ("written-on-error", "exit 2 left ['r.md']"),
    ("exit-7", "exit code 7"), ("ok", None),
])
def test_child_caps_and_classification(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, behaviour: str,
                                       expected: str | None) -> None:
    import gyroreq.cli

    inv = _invocation(tmp_path)
    monkeypatch.setattr(gyroreq.cli, "main", _fake_main(behaviour, inv.out_dir))
    code, stdout, stderr = run_child(inv.argv, inv.out_dir, alarm=1)
    reason = classify(inv, code, stdout, stderr)
    if expected is None:
        assert reason is None, (code, stderr)
        if behaviour == "memory":
            assert code == 2 and "out of memory" in stderr  # the cap, not the machine, said no
    else:
        assert reason is not None and reason.startswith(expected), (reason, code, stderr)


# --------------------------------------------------------------------------- special files

def test_the_value_lists_name_no_system_path():
    """The hostile values stand in for special files the case makes itself (never the machine's
    /dev/null, /dev/zero or /etc)."""
    for word in WORDS:
        assert "/dev/" not in word and "/etc" not in word and "/proc" not in word, word
    assert set(SPECIAL_WORDS) <= set(WORDS)


def test_each_case_makes_its_own_special_files(tmp_path):
    import stat

    with special_files(tmp_path) as places:
        assert set(places) == set(SPECIAL_WORDS)
        assert all(str(tmp_path) in path for path in places.values())
        for word, minor in (("@null-device@", 3), ("@zero-device@", 5)):
            node = Path(places[word])
            if node.exists():  # made only as root
                mode = os.stat(node)
                assert stat.S_ISCHR(mode.st_mode) and mode.st_rdev == os.makedev(1, minor)
        fifo = Path(places["@fifo@"])
        assert stat.S_ISFIFO(os.stat(fifo).st_mode)
        assert fifo.read_text() == fifo.read_text() == ""  # every reader gets its end of file
        outside = os.path.normpath(os.path.join(tmp_path / "in", places["@traversal@"]))
        assert Path(outside).read_text() == "name: outside\n"
        text = put_special_files("datasheet: @fifo@ # @null-device@", places)
        assert text == f"datasheet: {fifo} # {places['@null-device@']}"


@pytest.mark.parametrize("word", ["@null-device@", "@fifo@", "@traversal@"])
def test_a_special_file_as_a_datasheet_keeps_the_contract(tmp_path, word):
    """compare with the case's own device node, FIFO or a path climbing out of the folder as
    its datasheet: one line naming it, exit 2, no hang."""
    with special_files(tmp_path) as places:
        sheet = places[word]
        if word == "@null-device@" and not Path(sheet).exists():
            pytest.skip("making a device node needs root")
        out = tmp_path / "out"
        inv = Invocation("compare", ["compare", str(COMPARE_SPEC), sheet, "--format", "json",
                                     "-o", str(out / "c.json")], ("c.json",), (sheet,), out)
        code, stdout, stderr = run_child(inv.argv, out)
        assert classify(inv, code, stdout, stderr) is None, (code, stderr)
        assert code == 2
