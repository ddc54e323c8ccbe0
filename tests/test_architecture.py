"""The direction of dependencies (docs/architecture.md).

Data flow one way: ``inputs`` (YAML, schema, units, specs, datasheets) and ``model``
(physics only) → ``solve`` (the inverse problem) → ``analyses`` (use cases) →
``cli``. The ``report`` layer formats result objects and documents: besides itself it
imports only ``inputs`` (unit conversion, datasheet conventions) at run time, and result
types under TYPE_CHECKING; it never calls physics, the solver or a use case, so use
cases may call it to render. Shared vocabulary (``errors``, ``number_format``, ``terms``)
is importable from everywhere; ``cli`` from nowhere but ``__main__``.
"""

import ast
from pathlib import Path

import pytest
from conftest import ROOT

PACKAGE = ROOT / "gyroreq"
BASE = {"gyroreq", "gyroreq.errors", "gyroreq.number_format", "gyroreq.terms", "gyroreq.inputfiles"}
"""Shared vocabulary: importable from every layer."""

ALLOWED: dict[str, set[str]] = {
    "model": {"model"},
    "inputs": {"model", "inputs"},
    "solve": {"model", "inputs", "solve"},
    "analyses": {"model", "inputs", "solve", "analyses", "report"},
    "report": {"report", "inputs"},
    "facade": {"model", "inputs", "solve", "analyses", "report", "facade"},
    "cli": {"model", "inputs", "solve", "analyses", "report", "cli"},
}
"""Per layer: the layers it may import at run time (besides :data:`BASE`)."""

TYPING_ONLY_ALLOWED: dict[str, set[str]] = {"report": {"model", "inputs", "solve", "analyses"}}
"""Imports allowed under ``if TYPE_CHECKING:`` only (annotations, never calls)."""

PHYSICS_CALLS = {"compute_budget", "compute_allocation", "allocate", "sensitivities",
                 "scenario_sensitivities", "build_problem", "contributions", "compare"}
"""Entry points of the model, budget, allocation and use cases: never named in report/."""


def layer_of(path: Path, package: Path = PACKAGE) -> str:
    parts = path.relative_to(package).parts
    if len(parts) == 1:
        return "cli" if parts[0] == "__main__.py" else ("facade" if parts[0] in ("__init__.py", "api.py")
                                                        else "base")
    return parts[0]


def target_layer(module: str) -> str | None:
    if module in BASE or not module.startswith("gyroreq"):
        return None
    if module == "gyroreq.api":
        return "facade"
    return module.split(".")[1] if module.count(".") >= 1 else None


def imports(path: Path) -> list[tuple[int, str, bool]]:
    """(line, module, typing_only) of every gyroreq import in ``path``, function bodies included."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    typing_only = {id(n) for block in ast.walk(tree) if isinstance(block, ast.If)
                   and isinstance(block.test, ast.Name) and block.test.id == "TYPE_CHECKING"
                   for stmt in block.body for n in ast.walk(stmt)}
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            found += [(node.lineno, node.module, id(node) in typing_only)]
        elif isinstance(node, ast.Import):
            found += [(node.lineno, a.name, id(node) in typing_only) for a in node.names]
    return [f for f in found if f[1].startswith("gyroreq")]


MODULES = sorted(PACKAGE.rglob("*.py"))


def direction_violations(path: Path, package: Path = PACKAGE) -> list[str]:
    own = layer_of(path, package)
    bad = []
    for line, module, typing in imports(path):
        target = target_layer(module)
        if target is None:
            continue
        if own == "base":
            bad.append(f"{line}: {module} (shared vocabulary imports no layer)")
        elif target not in ALLOWED[own] and not (typing and target in TYPING_ONLY_ALLOWED.get(own, ())):
            bad.append(f"{line}: {module}")
    return bad


@pytest.mark.parametrize("path", MODULES, ids=[str(p.relative_to(PACKAGE)) for p in MODULES])
def test_imports_point_one_way(path):
    assert direction_violations(path) == []


def test_the_rule_catches_a_wrong_direction(tmp_path):
    """The checker itself: a model module importing a spec, a report module calling the
    budget, and a base module importing a layer are all flagged."""
    fake = {"model/bad.py": "from gyroreq.inputs.spec import Spec\n",
            "report/bad.py": "def f():\n    from gyroreq.analyses.budget import compute_budget\n",
            "numbers2.py": "import gyroreq.model\n"}
    root = tmp_path / "gyroreq"
    for rel, text in fake.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    assert all(direction_violations(root / rel, root) for rel in fake)
    (root / "model" / "good.py").write_text("from gyroreq.terms import TERMS\nfrom gyroreq.model import x\n")
    assert direction_violations(root / "model" / "good.py", root) == []


def test_every_layer_exists_and_is_scanned():
    names = {p.relative_to(PACKAGE).parts[0] for p in MODULES}
    assert {"model", "inputs", "solve", "analyses", "report", "cli"} <= names


def _report_calls(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", None)
            if name in PHYSICS_CALLS:
                found.append(f"{node.lineno}: calls {name}()")
    return found


REPORT_MODULES = sorted((PACKAGE / "report").glob("*.py"))


@pytest.mark.parametrize("path", REPORT_MODULES, ids=[p.stem for p in REPORT_MODULES])
def test_report_modules_do_not_call_the_model_budget_or_allocation(path):
    assert _report_calls(path) == []


def test_the_architecture_page_states_these_rules():
    """docs/architecture.md's layer table lists, per layer, exactly the layers ALLOWED here."""
    page = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    rows = {}
    for line in page.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[0] in ALLOWED:
            rows[cells[0]] = {c.strip() for c in cells[3].split(",")}
    assert rows == ALLOWED
