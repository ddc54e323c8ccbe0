"""Writing results: the one writer of every file any command writes (or standard output).

Every output goes through here (``tests/test_output_guard.py`` scans the package for any
other write): a command renders its output to text or bytes (a library that writes to a
path writes to an :class:`io.BytesIO` instead) and hands them over. The rules, for every
target:

* A target the command has read (a spec, a datasheet reached through ``candidates:`` or a
  glob, a stored report, a template, an Allan log: :mod:`gyroreq.inputfiles`) is refused.
* A symlink is resolved first: the file it points to is written and the link kept.
* A target that is not a regular file (a character or block device such as a terminal or
  ``/dev/null``, a FIFO, a socket) is written *through*: opened for writing and written
  into, never replaced, removed or made a regular file.
* A regular file (or a new one) is written atomically: a temporary file in the target's
  folder is filled, given the mode a plain ``open(..., "w")`` would give (or the replaced
  file's), fsync'ed and renamed over the target. A failure or Ctrl-C leaves neither a
  partial file nor a clobbered old one.

Several outputs of one command (:func:`write_outputs`) are written all or none: every
regular target is filled first, then the write-throughs are done, then the renames. A
folder of files (a LaTeX bundle) is written by :func:`write_folder`.
"""

from __future__ import annotations

import os
import secrets
import shutil
import stat
import sys
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from gyroreq.errors import InputError
from gyroreq.inputfiles import input_named


@dataclass(frozen=True)
class Output:
    """One output of a command: where (``path``), what (``data``), and the option naming it."""

    path: str | os.PathLike[str]
    data: bytes
    option: str = "--output"


def write_atomic(path: str | os.PathLike[str], text: str, *, option: str = "--output") -> None:
    """Write ``text`` (UTF-8) to ``path`` by the rules of this module."""
    write_outputs([Output(path, text.encode("utf-8"), option)])


def write_bytes(path: str | os.PathLike[str], data: bytes, *, option: str = "--output") -> None:
    """Write ``data`` to ``path`` by the rules of this module."""
    write_outputs([Output(path, data, option)])


@dataclass(frozen=True)
class _Target:
    output: Output
    target: Path
    """The file written: the path with a symlink resolved."""
    through: bool
    """Not a regular file: written into, never replaced."""


def _target(output: Output) -> _Target:
    path, option = output.path, output.option
    target = Path(check_output_path(path, option=option))
    what = input_named(target)
    if what is not None:
        raise InputError(f"is also a file this command read (its {what}); expected another file",
                         file=os.fspath(path), field=option)
    if target.is_symlink():
        target = target.resolve()
    return _Target(output, target, is_special(target))


def is_special(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` exists and is not a regular file (a device, a FIFO, a socket; a
    symlink followed): an output there is written through, never replaced."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return not stat.S_ISREG(mode) and not stat.S_ISDIR(mode)


def write_outputs(outputs: Sequence[Output]) -> None:
    """Write every output, all or none (see the module docstring).

    Every target is checked before anything is written (:func:`check_output_path`, the
    inputs, two outputs naming one file). Then each regular target's temporary file is
    filled and fsync'ed; then the non-regular targets are written through; then the
    temporary files are renamed over their targets. A failure before the renames leaves
    every regular target as it was and no temporary file. A path that cannot be written
    (no such folder, no permission) is an :class:`~gyroreq.errors.InputError` naming the
    path and its option.
    """
    targets = [_target(o) for o in outputs]
    seen: dict[str, str] = {}
    for t in targets:
        key = os.path.realpath(t.target)
        if key in seen:
            raise InputError(f"is also the file of {seen[key]}; expected another file",
                             file=os.fspath(t.output.path), field=t.output.option)
        seen[key] = t.output.option
    staged: list[tuple[_Target, str]] = []
    try:
        for t in targets:
            if not t.through:
                staged.append((t, _stage(t)))
        for t in targets:
            if t.through:
                _write_through(t)
    except BaseException:
        for _, tmp in staged:
            Path(tmp).unlink(missing_ok=True)
        raise
    for index, (t, tmp) in enumerate(staged):
        try:
            os.replace(tmp, t.target)
        except BaseException as exc:
            for _, rest in staged[index:]:
                Path(rest).unlink(missing_ok=True)
            if isinstance(exc, OSError):
                raise output_error(t.output.path, exc, t.output.option) from None
            raise


def _stage(t: _Target) -> str:
    """A temporary file beside ``t.target`` holding the data (its mode set, fsync'ed)."""
    path, option = t.output.path, t.output.option
    folder = t.target.parent if str(t.target.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{t.target.name}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise output_error(path, exc, option) from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(t.output.data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, file_mode(t.target))
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise output_error(path, exc, option) from None
        raise
    return tmp


def _write_through(t: _Target) -> None:
    """Write into a device, FIFO or socket: opened for writing as it is (no O_CREAT, no
    O_TRUNC), so it stays what it is."""
    try:
        fd = os.open(t.target, os.O_WRONLY | getattr(os, "O_NOCTTY", 0))
        with os.fdopen(fd, "wb") as fh:
            fh.write(t.output.data)
    except OSError as exc:
        raise output_error(t.output.path, exc, t.output.option) from None


def check_output_path(path: str | os.PathLike[str], *, option: str = "--output") -> str:
    """``path`` as a string if it can name an output file: not empty, not an existing directory."""
    name = os.fspath(path)
    if not name:
        raise InputError("expected a file name, got an empty string", field=option)
    if os.path.isdir(name):
        raise InputError("is a directory, expected a file name", file=name, field=option)
    return name


def output_error(path: str | os.PathLike[str], exc: OSError, option: str) -> InputError:
    """The one-line input error for an output file that cannot be written."""
    name = os.fspath(path)
    if isinstance(exc, FileNotFoundError):
        folder = os.path.dirname(name) or "."
        reason = f"cannot write: the folder {folder!r} does not exist"
    elif isinstance(exc, IsADirectoryError):
        reason = "is a directory, expected a file name"
    elif isinstance(exc, PermissionError):
        reason = "cannot write: permission denied"
    else:
        reason = f"cannot write: {exc.strerror or exc}"
    return InputError(reason, file=name, field=option)


def file_mode(target: Path) -> int:
    """The existing file's mode, else what a plain ``open(..., "w")`` would give (0666 & ~umask)."""
    try:
        return target.stat().st_mode & 0o7777
    except FileNotFoundError:
        return 0o666 & ~_umask()


def emit(text: str, path: str | None) -> None:
    """Write to ``path`` by the rules of this module, or to stdout when ``path`` is None or '-'."""
    if path in (None, "-"):
        sys.stdout.write(text)
    else:
        write_atomic(path, text)


# --------------------------------------------------------------------------- folders

def write_folder(folder: Path, files: Mapping[str, bytes], *, exists: bool, path: str,
                 option: str = "--output") -> None:
    """Write ``files`` (relative path → bytes) as the folder ``folder``, atomically.

    The folder is filled under a temporary name beside it and renamed into place; an
    existing folder (``exists``: the caller has checked that it may be replaced) is swapped
    with it, then removed. A failure or Ctrl-C leaves the previous folder, or nothing.
    ``path`` and ``option`` name the target in an error.
    """
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", suffix=".tmp", dir=folder.parent))
    except OSError as exc:
        raise output_error(path, exc, option) from None
    try:
        for name, data in files.items():
            target = tmp / name
            target.parent.mkdir(parents=True, exist_ok=True)
            with open(target, "wb") as fh:
                fh.write(data)
                fh.flush()
                os.fsync(fh.fileno())
            os.chmod(target, 0o666 & ~_umask())
        for sub in {(tmp / name).parent for name in files} - {tmp}:
            os.chmod(sub, 0o777 & ~_umask())
        os.chmod(tmp, (folder.stat().st_mode & 0o7777) if exists else 0o777 & ~_umask())
        _fsync_dir(tmp)
        if exists:
            _swap(tmp, folder)  # tmp now holds the previous folder
        else:
            os.rename(tmp, folder)
        _fsync_dir(folder.parent)
    except OSError as exc:
        shutil.rmtree(tmp, ignore_errors=True)
        raise output_error(path, exc, option) from None
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    shutil.rmtree(tmp, ignore_errors=True)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _swap(new: Path, old: Path) -> None:
    """Put the folder ``new`` in the place of ``old``; afterwards ``new`` holds the old one.

    One atomic exchange on Linux (``renameat2(RENAME_EXCHANGE)``); elsewhere two renames,
    the first undone if the second fails or is interrupted."""
    if _exchange(new, old):
        return
    backup = old.parent / f".{old.name}.{os.getpid()}.{secrets.token_hex(4)}.old"
    os.rename(old, backup)
    try:
        os.rename(new, old)
    except BaseException:
        os.rename(backup, old)
        raise
    os.rename(backup, new)


def _exchange(a: Path, b: Path) -> bool:
    """Exchange two paths atomically where the system can (Linux 3.15+); False if it cannot."""
    import ctypes

    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    result = renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange)
    return bool(result == 0)
