"""The learner knows nothing of arms, datasets or patients (ARCHITECTURE.md)."""

import ast
from pathlib import Path

import anmrehab.anm

FORBIDDEN = (
    "anmrehab.arm",
    "anmrehab.data",
    "anmrehab.rehab",
    "anmrehab.experiments",
    "anmrehab.tasks",
    "anmrehab.metrics",
    "anmrehab.baselines",
    "anmrehab.cli",
)


def test_anm_imports_neither_arm_nor_data():
    pkg = Path(anmrehab.anm.__file__).parent
    seen = []
    for f in pkg.glob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            for n in names:
                seen.append(n)
                assert not n.startswith(FORBIDDEN), f"{f.name} imports {n}"
    assert any(n.startswith("numpy") for n in seen)
