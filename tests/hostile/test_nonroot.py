"""As an unprivileged user: read-only folders are refused before any work, and a read-only
install (the package's files and their ``__pycache__`` not writable, no writable home) works.

The tests run ``anmrehab`` as the user ``nobody`` (``setpriv``), so they need root; they skip
without it unless ``CI`` is set, where they must run. The user gets an interpreter it may run
(this one, or the system's Python of the same version with this one's packages on its path),
``HOME=/nonexistent`` and no cache variables.
"""

from __future__ import annotations

import functools
import os
import pwd
import shutil
import site
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

import anmrehab
from tests.hostile.conftest import snapshot

CI = os.environ.get("CI", "").lower() not in ("", "0", "false")


def _needs(reason: str):
    if CI:
        pytest.fail(f"CI must run the non-root tests: {reason}")
    pytest.skip(reason)


@functools.cache
def _user() -> int | None:
    if os.geteuid() != 0 or not shutil.which("setpriv"):
        return None
    try:
        return pwd.getpwnam("nobody").pw_uid
    except KeyError:
        return None


def _env() -> dict[str, str]:
    paths = [*site.getsitepackages(), str(Path(anmrehab.__file__).parents[1])]
    return {
        "PATH": "/usr/local/bin:/usr/bin:/bin",
        "HOME": "/nonexistent",
        "LANG": "C.UTF-8",
        "PYTHONPATH": os.pathsep.join(paths),
    }


def _as_user(
    argv: list[str], *, cwd: Path, timeout: float = 120, env_extra: dict | None = None
) -> subprocess.CompletedProcess:
    uid = _user()
    cmd = ["setpriv", f"--reuid={uid}", f"--regid={uid}", "--clear-groups", *argv]
    env = {**_env(), **(env_extra or {})}
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


@functools.cache
def _python() -> str | None:
    """An interpreter ``nobody`` may run, and may start again from itself (glfw does)."""
    v = f"{sys.version_info.major}.{sys.version_info.minor}"
    probe = "import subprocess, sys; subprocess.run([sys.executable, '-c', '0'], check=True); "
    probe += "import anmrehab.cli"
    for python in (sys.executable, f"/usr/bin/python{v}", f"/usr/local/bin/python{v}"):
        if Path(python).exists():
            res = _as_user([python, "-c", probe], cwd=Path("/"))
            if res.returncode == 0:
                return python
    return None


@pytest.fixture(scope="module")
def place(box):
    """A folder ``nobody`` can read: inputs, a read-only folder, a root-owned run, a
    writable folder."""
    if _user() is None:
        _needs("root and setpriv are needed to run as the user nobody")
    if _python() is None:
        _needs("no Python that the user nobody may run")
    root = Path(tempfile.mkdtemp(prefix="anmrehab-nonroot-"))
    root.chmod(0o755)
    for name in ("W", "W2"):
        shutil.copy(box[name], root / f"{name}.csv")
    shutil.copytree(box["run"], root / "run")
    shutil.copytree(box["trsp"], root / "trsp")
    (root / "ro").mkdir()
    (root / "free").mkdir()
    (root / "free").chmod(0o777)
    for p in root.rglob("*"):
        if p.is_dir() and p.name != "free":
            p.chmod(0o755)
        elif p.is_file():
            p.chmod(0o644)
    yield root
    shutil.rmtree(root, ignore_errors=True)


def _anmrehab(*argv) -> list[str]:
    return [_python(), "-m", "anmrehab.cli", *map(str, argv)]


_LEARN = ("learn", "--input", "W.csv", "--target", "W2.csv", "--task", "cartesian", "--cycles", "5")


@pytest.mark.parametrize(
    ("argv", "expect"),
    [
        ((*_LEARN, "--out", "ro/sub"), "--out ro/sub: cannot create it in ro"),
        ((*_LEARN, "--out", "ro"), "--out ro: cannot write in ro"),
        (("learn", "--resume", "run", "--cycles", "50"), "--resume run: cannot write in run"),
        (("reproduce", "world", "--scale", "smoke", "--out", "ro/w"), "no permission"),
        (("compare", "--scale", "smoke", "--out", "ro"), "no permission"),
        (("plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L", "--trsp", "trsp",
          "--scale", "smoke", "--out", "ro/p"), "no permission"),
        (("world", "--out", "ro"), "no permission"),
        (("trsp", "synth", "--profile", "tiny", "--out", "ro"), "no permission"),
        (("trsp", "match", "trsp", "--movement", "Fwr_Bck", "--side", "L", "--out", "ro"),
         "no permission"),
    ],
)  # fmt: skip
def test_a_read_only_folder_is_refused_before_any_work(place, argv, expect):
    before = snapshot(place)
    t0 = time.monotonic()
    res = _as_user(_anmrehab(*argv), cwd=place)
    lines = res.stderr.splitlines()
    assert res.returncode == 2, res.stderr
    assert len(lines) == 1 and lines[0].startswith("anmrehab: error: "), res.stderr
    assert expect in lines[0] and "Traceback" not in res.stderr
    assert snapshot(place) == before
    assert time.monotonic() - t0 < 60  # refused at once, not after the work


def test_a_read_only_install_works_without_a_writable_home(place):
    pkg = Path(anmrehab.__file__).parent
    assert _as_user(["test", "-w", str(pkg)], cwd=place).returncode != 0  # read-only for nobody
    res = _as_user(_anmrehab("dtw", "W.csv", "W2.csv"), cwd=place)
    assert res.returncode == 0, res.stderr
    assert res.stdout.startswith("DTW (exact): ") and res.stderr == ""
    res = _as_user(_anmrehab("world", "--no-plot", "--out", "free/world"), cwd=place)
    assert res.returncode == 0 and res.stderr == "", res.stderr
    assert len(list((place / "free" / "world").glob("*.csv"))) == 15
