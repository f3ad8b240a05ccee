"""Who may import whom (docs/architecture.md), read from the source tree with ``ast``.

- No import cycle among the package's modules. An edge is a module-level import: ``import
  a.b`` and ``from a.b import c`` lead to ``a.b`` (or to the module ``a.b.c`` when ``c`` is
  one), and also to each package above it that does not contain the importer, since Python
  runs those packages' ``__init__`` first.
- No import inside a function or class, except of an optional extra (:data:`OPTIONAL`),
  whose absence must be a clear error at the point of use rather than at import.
(``tests/anm/test_imports.py`` holds ``anm/`` to its allowlist.)
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

import anmrehab

PACKAGE = Path(anmrehab.__file__).parent
#: Optional extras: imported where they are used, so that a missing one is a clear error.
OPTIONAL = {"distributed", "dask", "cma", "fastdtw", "yourdfpy"}
#: Platform back-ends of a core dependency, present only on some machines.
OPTIONAL_MODULES = {"mujoco.egl", "mujoco.osmesa"}


def module_name(path: Path, root: Path) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules(root: Path) -> dict[str, Path]:
    return {module_name(p, root): p for p in sorted(root.rglob("*.py"))}


def _absolute(node: ast.ImportFrom, name: str, is_package: bool) -> str:
    if not node.level:
        return node.module or ""
    base = name.split(".") if is_package else name.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports(tree: ast.Module, name: str, is_package: bool, *, top_level: bool):
    """``(imported module, line, inside a function or class)`` of every import statement."""
    out = []

    def visit(node, nested: bool):
        for child in ast.iter_child_nodes(node):
            inner = nested or isinstance(
                child, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef | ast.Lambda
            )
            if isinstance(child, ast.Import):
                out.extend((a.name, child.lineno, nested, ()) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                mod = _absolute(child, name, is_package)
                out.append((mod, child.lineno, nested, tuple(a.name for a in child.names)))
            visit(child, inner)

    visit(tree, False)
    return [x for x in out if not (top_level and x[2])]


def import_graph(root: Path) -> dict[str, set[str]]:
    """Module → the package's modules its module-level imports run (see the docstring)."""
    mods = modules(root)
    top = root.name
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for name, path in mods.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        is_pkg = path.name == "__init__.py"
        for mod, _, _, names in imports(tree, name, is_pkg, top_level=True):
            if mod != top and not mod.startswith(top + "."):
                continue
            targets = [f"{mod}.{n}" for n in names if f"{mod}.{n}" in mods]
            if len(targets) < len(names) or not names:
                targets.append(mod)
            for t in targets:
                parts = t.split(".")
                for k in range(1, len(parts) + 1):
                    anc = ".".join(parts[:k])
                    inside = name == anc or name.startswith(anc + ".")
                    if anc in mods and (k == len(parts) or not inside) and anc != name:
                        graph[name].add(anc)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []
    counter = [0]
    sys.setrecursionlimit(max(10_000, sys.getrecursionlimit()))

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            strong(v)
    return out


def local_imports(root: Path) -> list[str]:
    """``file:line module`` of every import inside a function or class (extras excepted)."""
    bad = []
    for name, path in modules(root).items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        is_pkg = path.name == "__init__.py"
        for mod, line, nested, _ in imports(tree, name, is_pkg, top_level=False):
            if nested and mod.split(".")[0] not in OPTIONAL and mod not in OPTIONAL_MODULES:
                bad.append(f"{path.relative_to(root.parent)}:{line} {mod}")
    return bad


# ----------------------------------------------------------------------------- the rules
def test_no_import_cycle():
    found = cycles(import_graph(PACKAGE))
    assert not found, "import cycles among modules: " + "; ".join(" ↔ ".join(c) for c in found)


def test_no_function_local_import_but_optional_extras():
    bad = local_imports(PACKAGE)
    assert not bad, "imports inside functions (move them to the top): " + ", ".join(bad)


# ----------------------------------------------------------------------------- the checkers
def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "anmrehab"
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return root


def test_the_checkers_find_what_they_look_for(tmp_path):
    root = _tree(
        tmp_path,
        {
            "__init__.py": "",
            "a.py": "from anmrehab import b\n",
            "b.py": "import anmrehab.pkg.c\n",
            "pkg/__init__.py": "from anmrehab.pkg import c\n",
            "pkg/c.py": "from anmrehab.pkg.d import x\n\ndef f():\n    import cma\n",
            "pkg/d.py": "x = 1\n\ndef g():\n    from anmrehab import a\n",
            "e.py": "from anmrehab.pkg import d\n",
            "f.py": "import anmrehab.e\n",
        },
    )
    graph = import_graph(root)
    assert graph["anmrehab.a"] == {"anmrehab.b"}
    assert graph["anmrehab.b"] == {"anmrehab.pkg", "anmrehab.pkg.c"}  # pkg/__init__ runs first
    assert graph["anmrehab.pkg.c"] == {"anmrehab.pkg.d"}  # inside pkg: no edge to pkg
    assert graph["anmrehab.pkg.d"] == set()  # a function-local import is no edge
    assert cycles(graph) == []
    (root / "pkg" / "d.py").write_text("from anmrehab import a\n")
    assert cycles(import_graph(root)) == [
        ["anmrehab.a", "anmrehab.b", "anmrehab.pkg", "anmrehab.pkg.c", "anmrehab.pkg.d"]
    ]
    (root / "pkg" / "d.py").write_text("x = 1\n\ndef g():\n    from anmrehab import a\n")
    assert local_imports(root) == ["anmrehab/pkg/d.py:4 anmrehab"]  # cma is an extra


@pytest.mark.parametrize(
    "name", ["anmrehab.cli", "anmrehab.experiments.world.reproduce", "anmrehab.anm"]
)
def test_the_graph_sees_the_package(name):
    graph = import_graph(PACKAGE)
    assert graph.get(name), name


#: What the plan package may import of the project (docs/architecture.md): the learner only
#: through its parameters and the baselines registry, never the command line, the
#: experiments or the run machinery.
PLAN_ALLOWED = (
    "anmrehab", "anmrehab.errors", "anmrehab.atomic", "anmrehab.folders", "anmrehab.arm",
    "anmrehab.data", "anmrehab.metrics", "anmrehab.tasks", "anmrehab.rehab",
    "anmrehab.baselines", "anmrehab.report", "anmrehab.plan", "anmrehab.anm",
)  # fmt: skip
PLAN_FORBIDDEN = ("anmrehab.cli", "anmrehab.experiments", "anmrehab.learning",
                  "anmrehab.parallel", "anmrehab.cluster")  # fmt: skip


def _plan_allowed(mod: str) -> bool:
    if not mod.startswith("anmrehab"):
        return True
    if any(mod == f or mod.startswith(f + ".") for f in PLAN_FORBIDDEN):
        return False
    return any(mod == a or mod.startswith(a + ".") for a in PLAN_ALLOWED)


def test_the_plan_imports_only_its_allowlist():
    bad = []
    for name, path in modules(PACKAGE).items():
        if not name.startswith("anmrehab.plan"):
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for mod, line, _, _ in imports(tree, name, path.name == "__init__.py", top_level=False):
            if not _plan_allowed(mod):
                bad.append(f"{path.relative_to(PACKAGE.parent)}:{line} {mod}")
    assert not bad, "the plan imports outside its allowlist: " + ", ".join(bad)
    assert not _plan_allowed("anmrehab.cli.run") and _plan_allowed("anmrehab.baselines.base")
