"""-o never overwrites a file the command read, however it was reached: a datasheet through a
spec's ``candidates:`` list or one of its globs, a check's stored report, a template, a JSON
report given to diff, an Allan log, or any of them through a symlink. Each refusal is one
line naming the output option, exit 2, and the file is left as it was."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT, one_line

from gyroreq.cli import main

SPECS = ROOT / "specs"


@pytest.fixture
def compare_folder(tmp_path: Path) -> Path:
    """compare-45N with its datasheets beside it (its candidates: list names them by glob)."""
    shutil.copy(SPECS / "compare-45N.yaml", tmp_path / "compare.yaml")
    shutil.copytree(SPECS / "datasheets", tmp_path / "datasheets")
    return tmp_path


def refused(capsys, argv: list[str], target: Path, option: str = "--output") -> None:
    before = target.read_bytes()
    assert main(argv) == 2
    line = one_line(capsys)
    assert str(target) in line and option in line and line.endswith("expected another file")
    assert target.read_bytes() == before
    assert not [p for p in target.parent.iterdir() if p.name.startswith(f".{target.name}.")]


def test_a_datasheet_reached_through_the_candidates_glob(compare_folder, capsys):
    target = compare_folder / "datasheets" / "sensonor-stim300.yaml"  # only the glob names it
    refused(capsys, ["compare", str(compare_folder / "compare.yaml"), "--format", "md",
                     "-o", str(target)], target)


def test_a_datasheet_named_by_a_gyro_accel_pair(compare_folder, capsys):
    target = compare_folder / "datasheets" / "emcore-dsp-1760.yaml"
    refused(capsys, ["compare", str(compare_folder / "compare.yaml"), "--format", "json",
                     "-o", str(target)], target)


def test_a_symlink_to_a_candidate(compare_folder, capsys):
    link = compare_folder / "link.yaml"
    link.symlink_to(compare_folder / "datasheets" / "honeywell-hg9900.yaml")
    before = link.resolve().read_bytes()
    assert main(["compare", str(compare_folder / "compare.yaml"), "--format", "md",
                 "-o", str(link)]) == 2
    assert "this command read" in one_line(capsys)
    assert link.is_symlink() and link.resolve().read_bytes() == before


def with_stored_report(folder: Path) -> Path:
    """balanced.yaml whose check section names a stored report, stored.md beside it."""
    spec = folder / "spec.yaml"
    text = (SPECS / "balanced.yaml").read_text(encoding="utf-8")
    spec.write_text(text.replace("check:\n", "check:\n  report: stored.md\n", 1), encoding="utf-8")
    return spec


def test_the_stored_report_of_a_check(tmp_path, capsys):
    spec = with_stored_report(tmp_path)
    assert main(["report", str(spec), "-o", str(tmp_path / "stored.md")]) in (0, 1)
    capsys.readouterr()
    refused(capsys, ["check", str(spec), "--format", "text", "-o", str(tmp_path / "stored.md")],
            tmp_path / "stored.md")


def test_the_junit_file_may_not_be_the_stored_report(tmp_path, capsys):
    spec = with_stored_report(tmp_path)
    main(["report", str(spec), "-o", str(tmp_path / "stored.md")])
    capsys.readouterr()
    refused(capsys, ["check", str(spec), "--junit", str(tmp_path / "stored.md")],
            tmp_path / "stored.md", option="--junit")


def test_a_json_report_given_to_diff(tmp_path, capsys):
    old = tmp_path / "old.json"
    main(["report", str(SPECS / "cyclone4.yaml"), "--format", "json", "-o", str(old)])
    capsys.readouterr()
    refused(capsys, ["diff", str(old), str(SPECS / "balanced.yaml"), "--format", "json",
                     "-o", str(old)], old)


def test_an_allan_log(tmp_path, capsys):
    pytest.importorskip("allantools")
    log = tmp_path / "gyro.yaml"  # a CSV log under the name the datasheet output would take
    rng = np.random.default_rng(0)
    np.savetxt(log, rng.normal(0, 1e-3, size=(4096, 1)))
    refused(capsys, ["allan", str(log), "--rate", "100", "--unit", "deg/s", "-o", str(log)], log)


def test_a_template_through_a_symlink(tmp_path, capsys):
    template = tmp_path / "mine.md.j2"
    template.write_text("{{ doc.name }}\n", encoding="utf-8")
    link = tmp_path / "out.md"
    link.symlink_to(template)
    assert main(["report", str(SPECS / "cyclone4.yaml"), "--template", str(template),
                 "-o", str(link)]) == 2
    assert "--output" in one_line(capsys)
    assert template.read_text(encoding="utf-8") == "{{ doc.name }}\n"


def test_other_outputs_still_work_and_the_record_is_per_command(compare_folder, capsys):
    out = compare_folder / "ranking.md"
    assert main(["compare", str(compare_folder / "compare.yaml"), "-o", str(out)]) in (0, 1)
    assert out.read_text(encoding="utf-8").startswith("#")
    # a later command that does not read the datasheet may write over it (it is not its input)
    target = compare_folder / "datasheets" / "sensonor-stim300.yaml"
    assert main(["example", "cyclone4", "-o", str(target)]) == 0
    assert "Cyclone-4" in target.read_text(encoding="utf-8")


# --------------------------------------------------------------------------- devices and FIFOs
# Every output option of allan aims at the test's own device node or FIFO (never the machine's
# /dev/null): the node stays what it was, the FIFO's reader gets the whole output.

ALLAN_OUTPUTS = [("-o", b"# A datasheet measured"), ("--html", b"<!DOCTYPE html>"),
                 ("--png", b"\x89PNG\r\n\x1a\n")]


@pytest.fixture
def allan_log(tmp_path: Path) -> Path:
    pytest.importorskip("allantools")
    log = tmp_path / "gyro.csv"
    np.savetxt(log, np.random.default_rng(0).normal(0, 1e-3, size=(4096, 1)))
    return log


@pytest.mark.parametrize(("option", "start"), ALLAN_OUTPUTS, ids=[o for o, _ in ALLAN_OUTPUTS])
def test_allan_output_to_a_device_leaves_the_device(tmp_path, allan_log, option, start, capsys):
    """Before: allan renamed a regular file over the node (as root, -o /dev/null replaced the
    machine's /dev/null)."""
    import os
    import stat

    from conftest import own_null_device

    node = own_null_device(tmp_path)
    before = os.stat(node)
    assert main(["allan", str(allan_log), "--rate", "10", "--unit", "deg/s", option,
                 str(node)]) == 0
    after = os.stat(node)
    assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev
    assert sorted(p.name for p in tmp_path.iterdir()) == ["gyro.csv", "null"]  # no temporary
    if option != "-o":  # the datasheet went to stdout
        assert capsys.readouterr().out.startswith("# A datasheet measured")


@pytest.mark.parametrize(("option", "start"), ALLAN_OUTPUTS, ids=[o for o, _ in ALLAN_OUTPUTS])
def test_allan_output_into_a_fifo_is_written_through(tmp_path, allan_log, option, start):
    import os
    import stat
    import threading

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()), daemon=True)
    reader.start()
    others = {"-o": tmp_path / "sheet.yaml", "--html": tmp_path / "page.html",
              "--png": tmp_path / "plot.png"}
    argv = ["allan", str(allan_log), "--rate", "10", "--unit", "deg/s", option, str(fifo)]
    for other, path in others.items():  # the other outputs beside it, as regular files
        if other != option:
            argv += [other, str(path)]
    assert main(argv) == 0
    reader.join(timeout=60)
    assert not reader.is_alive()
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert received and received[0].startswith(start)
    for other, path in others.items():
        if other != option:
            assert path.is_file() and path.stat().st_size > 0


def test_several_outputs_are_written_all_or_none(tmp_path):
    """A target that cannot be written (its folder is missing) leaves the others as they were,
    with no temporary file; two outputs naming one file (through a symlink) are refused."""
    from gyroreq.errors import InputError
    from gyroreq.report.output import Output, write_outputs

    kept = tmp_path / "kept.yaml"
    kept.write_text("old\n", encoding="utf-8")
    with pytest.raises(InputError, match="--png: cannot write: the folder"):
        write_outputs([Output(kept, b"new\n"), Output(tmp_path / "nope" / "p.png", b"x", "--png")])
    assert kept.read_text(encoding="utf-8") == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kept.yaml"]
    link = tmp_path / "link.yaml"
    link.symlink_to(kept)
    with pytest.raises(InputError, match="is also the file of --output"):
        write_outputs([Output(kept, b"a"), Output(link, b"b", "--html")])
    assert kept.read_text(encoding="utf-8") == "old\n"
