"""The files the running command has read, so that no output of it overwrites one.

A command reads some inputs directly (its arguments) and others through them: the
datasheets of a spec's ``candidates:`` list and its globs, a check's stored report, a
``--template``, an Allan log, a JSON report given to ``diff``. Every reader records the
path here (:func:`record`); :func:`gyroreq.report.output.write_outputs` refuses a target
that is one of them (:func:`input_named`). The CLI starts each command with :func:`clear`.
"""

from __future__ import annotations

import os
from pathlib import Path

_READ: dict[str, str] = {}


def _key(path: str | os.PathLike[str]) -> str:
    return os.path.realpath(os.fspath(path))


def record(path: str | os.PathLike[str], what: str) -> None:
    """Remember that the command read ``path`` (``what`` names it in a refusal: "spec",
    "datasheet", "stored report", …)."""
    _READ.setdefault(_key(path), what)


def input_named(path: str | os.PathLike[str]) -> str | None:
    """What ``path`` was read as by this command, or None when it was not read."""
    if not _READ:
        return None
    return _READ.get(_key(path)) if Path(path).exists() else None


def clear() -> None:
    """Forget every file read (a new command starts)."""
    _READ.clear()
