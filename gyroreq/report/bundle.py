"""A LaTeX report with its figures, written as a folder or a ``.zip`` (the I/O edge).

``-o`` names a bundle when it is an existing directory, ends in ``/``, or ends in ``.zip``
(:func:`is_bundle_target`). The layout, in the folder or at the root of the archive::

    report.tex
    figures/contributions.pdf
    figures/waterfall.pdf
    ...

Writing is atomic, by the one writer of :mod:`gyroreq.report.output`: the folder is filled
under a temporary name beside it and renamed into place (an existing bundle is swapped with
it, then removed: :func:`~gyroreq.report.output.write_folder`); the archive is made in
memory and written like any output (:func:`~gyroreq.report.output.write_bytes`). A failure
or Ctrl-C leaves the previous bundle, or nothing, never a half-written one. An existing
folder is replaced only if it holds nothing but a bundle (and what pdfLaTeX made of its
``report.tex``): a folder with other files is refused, so that no file of the user's is lost.
"""

from __future__ import annotations

import io
import os
import time
import zipfile
from collections.abc import Mapping
from pathlib import Path

from gyroreq.errors import InputError
from gyroreq.inputfiles import input_named
from gyroreq.report.output import output_error, write_bytes, write_folder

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
        write_bytes(path, _zip_bytes(files, stamp), option=option)
    else:
        folder, exists = _folder_target(path, option)
        write_folder(folder, files, exists=exists, path=path, option=option)


def _zip_bytes(files: Mapping[str, bytes], stamp: tuple[int, ...]) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(files, key=lambda n: (n != REPORT_TEX, n)):
            info = zipfile.ZipInfo(name, date_time=stamp)  # type: ignore[arg-type]
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, files[name])
    return buf.getvalue()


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
