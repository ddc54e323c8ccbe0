"""A LaTeX report with its figures, written as a folder or a ``.zip`` (the I/O edge).

``-o`` names a bundle when it is an existing directory, ends in ``/``, or ends in ``.zip``
(:func:`is_bundle_target`). The layout, in the folder or at the root of the archive::

    report.tex
    figures/contributions.pdf
    figures/waterfall.pdf
    ...

Writing is atomic: the folder is filled under a temporary name beside it and renamed into
place (an existing bundle is swapped with it, then removed); the archive is written to a
temporary file and renamed (:func:`gyroreq.report.output.write_atomic_with`). A failure
or Ctrl-C leaves the previous bundle, or nothing, never a half-written one. An existing
folder is replaced only if it holds nothing but a bundle (and what pdfLaTeX made of its
``report.tex``): a folder with other files is refused, so that no file of the user's is lost.
"""

from __future__ import annotations

import os
import secrets
import shutil
import tempfile
import time
import zipfile
from collections.abc import Mapping
from pathlib import Path

from gyroreq.errors import InputError
from gyroreq.inputfiles import input_named
from gyroreq.report.output import output_error, write_atomic_with

REPORT_TEX = "report.tex"
FIGURES = "figures"
"""The figures' folder in a bundle (``figures/<name>.pdf``)."""

LATEX_PRODUCTS = frozenset(f"report.{ext}" for ext in (
    "pdf", "aux", "log", "out", "toc", "lof", "lot", "fls", "fdb_latexmk", "synctex.gz", "xdv"))
"""What compiling ``report.tex`` in the folder makes: replaced along with the bundle."""

_ZIP_EPOCH = (1980, 1, 1, 0, 0, 0)


def is_bundle_target(path: str | None) -> bool:
    """Whether ``-o path`` names a bundle: an existing directory, a path ending in ``/``,
    or a ``.zip`` file."""
    if not path or path == "-":
        return False
    return (path.endswith(("/", os.sep)) or os.path.isdir(path)
            or Path(path).suffix.lower() == ".zip")


def figure_path(name: str) -> str:
    """The bundle's path of the figure ``name`` (as the ``.tex`` includes it)."""
    return f"{FIGURES}/{name}.pdf"


def _is_zip(path: str) -> bool:
    return (Path(path).suffix.lower() == ".zip" and not path.endswith(("/", os.sep))
            and not os.path.isdir(path))


def check_bundle_target(path: str, *, option: str = "--output") -> None:
    """Refuse, before any work, a bundle target that cannot be written (its folder missing,
    a file where a folder is named, a folder holding other files, an input file)."""
    if _is_zip(path):
        parent = os.path.dirname(path) or "."
        if not os.path.isdir(parent):
            raise output_error(path, FileNotFoundError(), option)
        return
    _folder_target(path, option)


def write_bundle(path: str, files: Mapping[str, bytes], *, option: str = "--output",
                 reproducible: bool = False) -> None:
    """Write ``files`` (bundle path → bytes) as the folder or the ``.zip`` ``path``, atomically.

    ``reproducible``: the archive's entries get a fixed date (1980-01-01), so that the same
    inputs give the same bytes; else the current time.
    """
    if _is_zip(path):
        stamp = _ZIP_EPOCH if reproducible else time.localtime()[:6]
        write_atomic_with(path, lambda tmp: _write_zip(tmp, files, stamp), option=option,
                          suffix=".zip")
    else:
        _write_folder(path, files, option)


def _write_zip(tmp: str, files: Mapping[str, bytes], stamp: tuple[int, ...]) -> None:
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(files, key=lambda n: (n != REPORT_TEX, n)):
            info = zipfile.ZipInfo(name, date_time=stamp)  # type: ignore[arg-type]
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, files[name])


def _folder_target(path: str, option: str) -> tuple[Path, bool]:
    """The folder ``path`` names (a symlink resolved) and whether it exists; refuses one that
    cannot be (re)written."""
    name = path.rstrip("/" + os.sep) or path
    folder = Path(name)
    if folder.is_symlink():
        folder = folder.resolve()
    if folder.exists() and not folder.is_dir():
        raise InputError("is a file, expected a folder (or a path ending in '/', or a .zip) for "
                         "the LaTeX report and its figures", file=path, field=option)
    if not folder.parent.is_dir():
        raise InputError(f"cannot write: the folder {str(folder.parent)!r} does not exist",
                         file=path, field=option)
    if str(folder.resolve()) == os.path.abspath(os.sep):
        raise InputError("is the root folder; expected a folder of its own for the bundle",
                         file=path, field=option)
    if not folder.exists():
        return folder, False
    for entry in sorted(folder.rglob("*")):
        relative = entry.relative_to(folder).as_posix()
        ours = (relative in (REPORT_TEX, FIGURES) or relative in LATEX_PRODUCTS
                or (relative.startswith(f"{FIGURES}/") and relative.count("/") == 1
                    and entry.suffix == ".pdf" and entry.is_file() and not entry.is_symlink()))
        if not ours:
            raise InputError(f"holds files other than a LaTeX bundle (e.g. {relative!r}); "
                             "expected an empty folder, a bundle gyroreq wrote, or a new path",
                             file=path, field=option)
        what = input_named(entry)
        if what is not None:
            raise InputError(f"holds a file this command read (its {what}: {relative}); "
                             "expected another folder", file=path, field=option)
    return folder, True


def _write_folder(path: str, files: Mapping[str, bytes], option: str) -> None:
    folder, exists = _folder_target(path, option)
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
            os.chmod(target, _new_file_mode())
        for sub in {(tmp / name).parent for name in files} - {tmp}:
            os.chmod(sub, _new_dir_mode())
        os.chmod(tmp, (folder.stat().st_mode & 0o7777) if exists else _new_dir_mode())
        _fsync_dir(tmp)
        if exists:
            _swap(tmp, folder)  # tmp now holds the previous bundle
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


def _new_file_mode() -> int:
    return 0o666 & ~_umask()


def _new_dir_mode() -> int:
    return 0o777 & ~_umask()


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
    import sys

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
