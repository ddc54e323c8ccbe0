"""Writing results: atomically to a file, or to standard output."""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from gyroreq.errors import InputError
from gyroreq.inputfiles import input_named


def write_atomic(path: str | os.PathLike[str], text: str, *, option: str = "--output") -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically: see :func:`write_atomic_with`."""

    def write(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)

    write_atomic_with(path, write, option=option)


def write_atomic_with(path: str | os.PathLike[str], write: Callable[[str], None], *,
                      option: str = "--output", suffix: str = ".tmp") -> None:
    """Let ``write(tmp_path)`` fill a temporary file in the target's folder, then rename it.

    The file gets the mode a plain ``open(..., "w")`` would give (or the replaced file's).
    A failure leaves neither a partial file nor a clobbered existing one. A path that
    cannot be written (no such folder, a directory, no permission) is an
    :class:`~gyroreq.errors.InputError` naming the path and ``option``.

    A target the command has read (a spec, a datasheet reached through ``candidates:`` or a
    glob, a stored report, a template: :mod:`gyroreq.inputfiles`) is refused. A target that is
    not a regular file (a device such as ``/dev/null``, a FIFO, a
    socket) is written straight through, never replaced; a symlink is resolved first,
    so the file it points to is replaced and the link kept. The data are fsync'ed
    before the rename.
    """
    target = Path(check_output_path(path, option=option))
    what = input_named(target)
    if what is not None:
        raise InputError(f"is also a file this command read (its {what}); expected another file",
                         file=os.fspath(path), field=option)
    if target.is_symlink():
        target = target.resolve()
    if target.exists() and not target.is_file():
        _write_through(target, write, path, option)
        return
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix,
                                   dir=target.parent if str(target.parent) else ".")
        os.close(fd)
    except OSError as exc:
        raise output_error(path, exc, option) from None
    try:
        write(tmp)
        os.chmod(tmp, file_mode(target))
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise output_error(path, exc, option) from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _write_through(target: Path, write: Callable[[str], None], path: str | os.PathLike[str],
                   option: str) -> None:
    """Write into a device, FIFO or socket by a temporary file copied into it."""
    with tempfile.TemporaryDirectory() as folder:
        tmp = os.path.join(folder, "out")
        write(tmp)
        try:
            with open(tmp, "rb") as src, open(target, "wb") as dst:
                while chunk := src.read(1 << 16):
                    dst.write(chunk)
        except OSError as exc:
            raise output_error(path, exc, option) from None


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
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def emit(text: str, path: str | None) -> None:
    """Write to ``path`` atomically, or to stdout when ``path`` is None or '-'."""
    if path in (None, "-"):
        sys.stdout.write(text)
    else:
        write_atomic(path, text)
