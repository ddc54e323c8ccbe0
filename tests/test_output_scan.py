"""Every file any command writes goes through the one writer, :mod:`gyroreq.report.output`.

A structural guard: the package's source (``gyroreq/``) is parsed and every direct write to
the file system outside ``gyroreq/report/output.py`` is a finding: ``open`` in a writing mode,
``os.open``, ``Path.write_text``/``write_bytes``, renames, removals, ``mkdir``, ``chmod``,
``tempfile`` and ``shutil`` files, ``np.save``/``savetxt``, ``DataFrame.to_csv``/``to_excel``…,
and ``savefig``/``save``/``ZipFile(…, "w")`` unless into an in-memory buffer (``io.BytesIO``
or ``io.StringIO``) made in the same function. A library that writes to a path writes to a
buffer, and the bytes are handed to the writer, which alone knows the write-through rule
(a device or FIFO is written into, never replaced) and the inputs it must not overwrite.

The guard is itself tested on a sample of what it must find and what it must let pass.
"""

from __future__ import annotations

import ast

from conftest import ROOT

PACKAGE = ROOT / "gyroreq"
WRITER = PACKAGE / "report" / "output.py"

ALLOWED: dict[str, str] = {}
"""Module (relative to the repository) → why it may write directly. Empty: none may."""

MODULE_FUNCTIONS: dict[str, frozenset[str] | None] = {
    "os": frozenset({"replace", "rename", "renames", "remove", "unlink", "rmdir", "removedirs",
                     "mkdir", "makedirs", "mkfifo", "mknod", "symlink", "link", "chmod", "chown",
                     "lchown", "truncate", "open", "fdopen", "write", "utime", "fsync"}),
    "shutil": None,  # every function of shutil but the read-only ones below
    "tempfile": frozenset({"mkstemp", "mkdtemp", "NamedTemporaryFile", "TemporaryFile",
                           "SpooledTemporaryFile", "TemporaryDirectory"}),
    "np": frozenset({"save", "savetxt", "savez", "savez_compressed"}),
    "numpy": frozenset({"save", "savetxt", "savez", "savez_compressed"}),
    "pickle": frozenset({"dump"}),
}
"""``module.function`` calls that write (None: all of the module's but :data:`READ_ONLY`)."""

READ_ONLY = frozenset({"shutil.which", "shutil.get_terminal_size", "shutil.disk_usage"})

METHODS = frozenset({"write_text", "write_bytes", "rename", "unlink", "touch", "mkdir", "rmdir",
                     "symlink_to", "hardlink_to", "chmod", "tofile", "to_csv", "to_excel",
                     "to_parquet", "to_hdf", "to_feather", "to_pickle", "to_stata", "to_sql"})
"""Methods that write to the file system whatever their receiver (a path, an array, a frame)."""

INTO_A_BUFFER = frozenset({"savefig", "save", "print_figure", "ZipFile", "TarFile"})
"""Calls allowed only with an in-memory buffer as their first argument."""

BUFFERS = frozenset({"BytesIO", "StringIO"})
READ_MODE = frozenset("rbtU")


def _name(node: ast.expr) -> str | None:
    """``a.b.c`` of a Name/Attribute chain, else None."""
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        head = _name(node.value)
        return f"{head}.{node.attr}" if head else None
    return None


def _is_buffer_call(node: ast.expr) -> bool:
    return (isinstance(node, ast.Call) and (_name(node.func) or "").rsplit(".", 1)[-1] in BUFFERS)


def _mode(call: ast.Call, index: int) -> ast.expr | None:
    for kw in call.keywords:
        if kw.arg == "mode":
            return kw.value
    return call.args[index] if len(call.args) > index else None


def _writes_by_mode(mode: ast.expr | None) -> bool:
    if mode is None:
        return False
    if isinstance(mode, ast.Constant) and isinstance(mode.value, str):
        return not set(mode.value) <= READ_MODE
    return True  # a mode the scan cannot read: taken as writing


class _Scan(ast.NodeVisitor):
    def __init__(self, file: str) -> None:
        self.file = file
        self.findings: list[str] = []
        self.buffers: list[set[str]] = [set()]
        self.call_funcs: set[int] = set()

    def flag(self, node: ast.AST, what: str) -> None:
        self.findings.append(f"{self.file}:{getattr(node, 'lineno', '?')}: {what}")

    def _function(self, node: ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda) -> None:
        names = {t.id for sub in ast.walk(node) if isinstance(sub, (ast.Assign, ast.AnnAssign))
                 and sub.value is not None and _is_buffer_call(sub.value)
                 for t in (sub.targets if isinstance(sub, ast.Assign) else [sub.target])
                 if isinstance(t, ast.Name)}
        names |= {item.optional_vars.id for sub in ast.walk(node) if isinstance(sub, ast.With)
                  for item in sub.items if _is_buffer_call(item.context_expr)
                  and isinstance(item.optional_vars, ast.Name)}
        self.buffers.append(names | self.buffers[-1])
        self.generic_visit(node)
        self.buffers.pop()

    def visit_FunctionDef(self, node: ast.FunctionDef) -> None:
        self._function(node)

    def visit_AsyncFunctionDef(self, node: ast.AsyncFunctionDef) -> None:
        self._function(node)

    def visit_Lambda(self, node: ast.Lambda) -> None:
        self._function(node)

    def _into_buffer(self, call: ast.Call) -> bool:
        first = call.args[0] if call.args else next(
            (kw.value for kw in call.keywords if kw.arg in ("fname", "file", "filename", "fp",
                                                              "fileobj", "filename_or_obj")), None)
        if first is None:
            return False
        return _is_buffer_call(first) or (isinstance(first, ast.Name)
                                          and first.id in self.buffers[-1])

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            if alias.name in ("shutil", "tempfile"):
                self.flag(node, f"import {alias.name}")
        self.generic_visit(node)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        allowed = MODULE_FUNCTIONS.get(node.module or "", frozenset())
        for alias in node.names:
            dotted = f"{node.module}.{alias.name}"
            if dotted in READ_ONLY:
                continue
            if node.module in MODULE_FUNCTIONS and (allowed is None or alias.name in allowed):
                self.flag(node, f"from {node.module} import {alias.name}")
        self.generic_visit(node)

    def visit_Call(self, node: ast.Call) -> None:
        self.call_funcs.add(id(node.func))
        dotted = _name(node.func) or ""
        module, _, attr = dotted.rpartition(".")
        last = dotted.rsplit(".", 1)[-1] if dotted else (
            node.func.attr if isinstance(node.func, ast.Attribute) else "")
        if module in MODULE_FUNCTIONS and dotted not in READ_ONLY and (
                MODULE_FUNCTIONS[module] is None or attr in MODULE_FUNCTIONS[module]):  # type: ignore[operator]
            self.flag(node, f"{dotted}()")
        elif dotted == "open" or (last == "open" and module in ("io", "codecs", "gzip", "bz2",
                                                                "lzma", "tarfile")):
            if _writes_by_mode(_mode(node, 1)):
                self.flag(node, f"{dotted}() in a writing mode")
        elif isinstance(node.func, ast.Attribute) and last == "open":  # Path.open(mode)
            if _writes_by_mode(_mode(node, 0)):
                self.flag(node, ".open() in a writing mode")
        elif isinstance(node.func, ast.Attribute) and last in METHODS:
            self.flag(node, f".{last}()")
        elif isinstance(node.func, ast.Attribute) and last == "replace" and len(node.args) == 1 \
                and not node.keywords:
            self.flag(node, ".replace(target) (Path.replace: a rename)")
        elif last in INTO_A_BUFFER:
            reading = last in ("ZipFile", "TarFile") and not _writes_by_mode(_mode(node, 1))
            if not reading and not self._into_buffer(node):
                self.flag(node, f"{last}() not into an in-memory buffer")
        self.generic_visit(node)

    def visit_Attribute(self, node: ast.Attribute) -> None:
        # a writing method handed on uncalled (e.g. ``book.save`` as a callback): whoever
        # calls it writes to a path the scan cannot see
        if id(node) not in self.call_funcs and isinstance(node.ctx, ast.Load) \
                and node.attr in METHODS | INTO_A_BUFFER:
            self.flag(node, f".{node.attr} handed on (not called here)")
        self.generic_visit(node)


def scan(source: str, file: str = "<source>") -> list[str]:
    """The direct file-system writes in ``source`` (one line each: file, line, what)."""
    visitor = _Scan(file)
    visitor.visit(ast.parse(source, filename=file))
    return visitor.findings


def test_no_module_writes_a_file_but_the_writer():
    findings: list[str] = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(ROOT).as_posix()
        if path == WRITER or rel in ALLOWED:
            continue
        findings += scan(path.read_text(encoding="utf-8"), rel)
    assert not findings, "direct writes outside gyroreq/report/output.py:\n" + "\n".join(findings)


def test_the_writer_is_where_the_scan_says():
    assert WRITER.is_file() and scan(WRITER.read_text(encoding="utf-8"))  # it does write


FORBIDDEN = {
    "open(path, 'w')": "open(path, 'w')",
    "open(path, mode='ab')": "open(path, mode='ab')",
    "open(path, mode)": "open(path, mode)",
    "Path.open('w')": "Path(p).open('w')",
    "write_text": "Path(p).write_text('x')",
    "write_bytes": "p.write_bytes(b'x')",
    "os.replace": "os.replace(a, b)",
    "os.rename": "os.rename(a, b)",
    "os.open": "os.open(p, os.O_WRONLY)",
    "os.unlink": "os.unlink(p)",
    "Path.unlink": "p.unlink(missing_ok=True)",
    "Path.replace": "p.replace(q)",
    "Path.rename": "p.rename(q)",
    "mkdir": "p.mkdir(parents=True)",
    "chmod": "os.chmod(p, 0o644)",
    "tempfile": "import tempfile",
    "mkstemp": "from tempfile import mkstemp",
    "shutil.copy": "shutil.copy(a, b)",
    "shutil.move from": "from shutil import move",
    "np.save": "np.save(p, a)",
    "np.savetxt": "numpy.savetxt(p, a)",
    "tofile": "a.tofile(p)",
    "to_csv": "frame.to_csv(p)",
    "to_excel": "frame.to_excel(p)",
    "savefig to a path": "fig.savefig(path, format='png')",
    "savefig to a name not a buffer": "def f(fig, tmp):\n    fig.savefig(tmp)",
    "save to a path": "book.save('x.xlsx')",
    "save handed on": "write(path, book.save)",
    "savefig handed on": "callback = fig.savefig",
    "ZipFile for writing": "zipfile.ZipFile(path, 'w')",
    "pickle.dump": "pickle.dump(obj, fh)",
}
ALLOWED_SAMPLES = {
    "open for reading": "open(path, 'rb')",
    "open, default mode": "open(path, encoding='utf-8')",
    "Path.open for reading": "p.open()",
    "str.replace": "text.replace('a', 'b')",
    "dataclasses.replace": "dataclasses.replace(obj, a=1)",
    "savefig into a buffer": "def f(fig):\n    buf = io.BytesIO()\n    fig.savefig(buf, format='png')",
    "savefig into a text buffer": "def f(fig):\n    buf = io.StringIO()\n    fig.savefig(buf)",
    "save into a buffer": "def f(book):\n    buf = BytesIO()\n    book.save(buf)",
    "ZipFile into a buffer": "def f():\n    buf = io.BytesIO()\n    zipfile.ZipFile(buf, 'w')",
    "ZipFile for reading": "zipfile.ZipFile(path)",
    "np.load": "np.load(p, allow_pickle=False)",
    "shutil.which": "shutil.which('pdflatex')",
    "sys.stdout.write": "sys.stdout.write(text)",
}


def test_the_scan_finds_every_kind_of_direct_write():
    missed = [what for what, code in FORBIDDEN.items() if not scan(code)]
    assert not missed, missed


def test_the_scan_lets_reads_and_buffers_pass():
    flagged = {what: scan(code) for what, code in ALLOWED_SAMPLES.items() if scan(code)}
    assert not flagged, flagged
