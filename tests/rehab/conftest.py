import subprocess
import sys

import pytest

from tests.helpers import run_cli

__all__ = ["run_cli", "smoke_plan"]


@pytest.fixture(scope="session")
def smoke_plan(tiny_trsp, tmp_path_factory):
    """A whole plan (figures, animations, plan.html) at smoke scale, made once by the CLI:
    its folder, exit status, stdout and stderr."""
    out = tmp_path_factory.mktemp("plan") / "P04"
    argv = [sys.executable, "-m", "anmrehab.cli", "plan", "--patient", "P04", "--movement",
            "Fwr_Bck", "--side", "L", "--stages", "2", "--scale", "smoke", "--trsp",
            str(tiny_trsp), "--seed", "0", "--out", str(out)]  # fmt: skip
    res = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    return out, res.returncode, res.stdout, res.stderr
