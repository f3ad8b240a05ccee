"""The learner knows nothing of arms, datasets or patients (docs/architecture.md): ``anm/``
imports only the standard library, numpy, numba, the two ground helpers and itself."""

import ast
import sys

from tests.test_imports import PACKAGE, imports, modules

#: Everything ``anm/`` may import, beyond the standard library.
ANM_ALLOWED = (
    "numpy",
    "numba",
    "pydantic",
    "anmrehab.errors",
    "anmrehab.atomic",
    "anmrehab.schema.base",
    "anmrehab.anm",
)


def _allowed(mod: str) -> bool:
    top = mod.split(".")[0]
    return top in sys.stdlib_module_names or any(
        mod == a or mod.startswith(a + ".") for a in ANM_ALLOWED
    )


def test_anm_imports_only_its_allowlist():
    seen = []
    for name, path in modules(PACKAGE).items():
        if not name.startswith("anmrehab.anm"):
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for mod, line, _, _ in imports(tree, name, path.name == "__init__.py", top_level=False):
            seen.append(mod)
            assert _allowed(mod), (
                f"{path.name}:{line} imports {mod}, outside the learner's allowlist"
            )
    assert any(m.startswith("numpy") for m in seen) and any(m == "numba" for m in seen)


def test_the_allowlist_refuses_the_rest():
    assert _allowed("numpy.random") and _allowed("anmrehab.anm.genome") and _allowed("json")
    for mod in ("anmrehab.arm", "anmrehab.metrics", "anmrehab.tasks", "anmrehab", "pandas"):
        assert not _allowed(mod), mod
