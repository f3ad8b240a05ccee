"""The system against the commands: a full disk, and files or folders another user cannot read.

**A full disk** is a real one: a tmpfs of a few hundred KiB mounted for the test (root is
needed, as in CI). Where no file system can be mounted, the same cases run with ``ENOSPC``
raised at the write layer (:mod:`anmrehab.atomic`, where every file of the project is
written), which says the same about the messages but less about the file system. Every
command ends in one line (exit 2); a command that writes its folder whole, or a learning run
whose first files do not fit, leaves the folder as it was; a reproduction keeps the runs it
recorded (it resumes).

**Unreadable data** (a TRSP folder, a trial, a checkpoint that only root may read) is refused
in one line when the command runs as the user ``nobody`` (``tests/hostile/test_nonroot.py``).
"""

from __future__ import annotations

import errno
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest

from anmrehab import atomic
from tests.helpers import run_cli
from tests.hostile import test_nonroot
from tests.hostile.conftest import TINY, snapshot
from tests.hostile.test_nonroot import _anmrehab, _as_user

place = test_nonroot.place  # the non-root tests' folder, a fixture

#: The size of the full disk: room for a folder or two, not for a command's output.
SIZE = "160k"


def _mount(path: Path) -> bool:
    if os.geteuid() != 0 or not shutil.which("mount"):
        return False
    res = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={SIZE},mode=0777", "tmpfs", str(path)],
        capture_output=True,
    )
    return res.returncode == 0


class Disk:
    """A folder on a disk that fills up (:func:`full`)."""

    def __init__(self, path: Path, counter: dict | None):
        self.path, self._counter = path, counter

    def fill(self) -> None:
        """Use up what is left."""
        if self._counter is not None:
            self._counter["n"] = LIMIT
            return
        with open(self.path / "filler", "wb") as fh:
            try:
                while True:
                    fh.write(b"\0" * 65536)
                    fh.flush()
            except OSError:
                pass


#: The fake disk's size, in bytes written through anmrehab.atomic.
LIMIT = 160_000


@pytest.fixture(params=["tmpfs", "fake"])
def full(request, tmp_path, monkeypatch):
    """A tiny tmpfs (skipped where none can be mounted, except in CI), and writes through
    :mod:`anmrehab.atomic` that raise ENOSPC once :data:`LIMIT` bytes are written (module
    docstring)."""
    disk = Path(tempfile.mkdtemp(prefix="anmrehab-full-", dir=tmp_path))
    if request.param == "tmpfs":
        if not _mount(disk):
            if os.environ.get("CI", "").lower() not in ("", "0", "false"):
                pytest.fail("CI runs as root and must mount the full disk (a tmpfs)")
            pytest.skip("no tmpfs can be mounted here (root is needed)")
        yield Disk(disk, None)
        subprocess.run(["umount", "-l", str(disk)], check=False)
        return
    written = {"n": 0}
    real = atomic.os.fsync

    def fsync(fd):
        written["n"] += -(-os.fstat(fd).st_size // 4096) * 4096  # whole pages, as on tmpfs
        if written["n"] > LIMIT:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(fd)

    monkeypatch.setattr(atomic.os, "fsync", fsync)
    yield Disk(disk, written)


def _one_line(code, err):
    lines = err.splitlines()
    assert code == 2, err
    assert len(lines) == 1 and lines[0].startswith("anmrehab: error: "), err
    assert "Traceback" not in err
    return lines[0]


_SETS = [x for k, v in TINY.items() for x in ("--set", f"{k}={v}")]

WHOLE = {
    "world": ["world", "--out", "{out}"],
    "trsp-synth": ["trsp", "synth", "--profile", "tiny", "--out", "{out}"],
    "trsp-match": ["trsp", "match", "{trsp}", "--out", "{out}"],
    "trsp-cluster": ["trsp", "cluster", "{trsp}", "--out", "{out}"],
    "learn": ["learn", "--input", "{W}", "--target", "{W2}", "--task", "cartesian", "--cycles",
              "3", *_SETS, "--out", "{out}"],
}  # fmt: skip


@pytest.mark.parametrize("command", list(WHOLE))
def test_a_full_disk_leaves_nothing(command, full, box, capsys):
    names = {k: str(v) for k, v in box.items()} | {"out": str(full.path / "out")}
    argv = [a.format(**names) for a in WHOLE[command]]
    before = snapshot(full.path)
    line = _one_line(*run_cli(argv, capsys)[::2])
    assert "no space left on" in line.lower() or "disk is full" in line, line
    assert snapshot(full.path) == before, "a partial folder was left"


def test_a_full_disk_in_a_reproduction_keeps_what_it_recorded(full, capsys):
    out = full.path / "w"
    argv = ["reproduce", "world", "--scale", "smoke", "--seeds", "1", "--workers", "1",
            "--no-plot", "--out", str(out)]  # fmt: skip
    line = _one_line(*run_cli(argv, capsys)[::2])
    assert "disk is full" in line, line
    for rec in (out / "runs").rglob("*.json") if (out / "runs").exists() else []:
        assert rec.read_text().startswith("{")  # whole records only


def test_a_full_disk_when_a_run_resumes(full, box, capsys):
    run = full.path / "run"
    shutil.copytree(box["run"], run)
    full.fill()
    line = _one_line(*run_cli(["learn", "--resume", str(run), "--cycles", "400"], capsys)[::2])
    assert "disk is full" in line, line
    assert (run / "checkpoint.npz").is_file() and (run / "run.json").is_file()


# ----------------------------------------------------------------------------- unreadable
def _secret(place: Path, name: str, src: Path, inner: str | None = None) -> Path:
    """A copy of ``src`` in ``place`` that only root may read (``inner``: only that part)."""
    dst = place / name
    if not dst.exists():
        if src.is_dir():
            shutil.copytree(src, dst, symlinks=True)
        else:
            shutil.copy(src, dst)
        for p in [dst, *dst.rglob("*")]:
            p.chmod(0o755 if p.is_dir() else 0o644)
        locked = next(dst.glob(inner)) if inner else dst
        locked.chmod(0o700 if locked.is_dir() else 0o600)
    return dst


UNREADABLE = {
    "trsp-folder": (("trsp", "info", "{tree}"), "cannot be read (Permission denied)"),
    "trsp-folder-match": (("trsp", "match", "{tree}", "--out", "free/m1"),
                          "cannot be read (Permission denied)"),
    "trsp-trial": (("trsp", "match", "{trial}", "--movement", "Fwr_Bck", "--side", "L",
                    "--out", "free/m2"), "cannot be read (Permission denied)"),
    "checkpoint": (("learn", "--input", "W.csv", "--target", "W2.csv", "--task", "cartesian",
                    "--init", "{ckpt}", "--out", "free/l1"), "cannot be read (Permission denied)"),
    "trajectory": (("dtw", "{csv}", "W.csv"), "is not readable"),
    "trajectory-learn": (("learn", "--input", "{csv}", "--target", "W.csv", "--out", "free/l2"),
                         "cannot be read (Permission denied)"),
}  # fmt: skip


@pytest.mark.parametrize(("argv", "expect"), list(UNREADABLE.values()), ids=list(UNREADABLE))
def test_unreadable_data_is_one_line_as_another_user(place, box, argv, expect):
    names = {
        "tree": _secret(place, "secret_trsp", box["trsp"]),
        "trial": _secret(place, "secret_trial", box["trsp"], "data_new/P04*/Rch_Fwr_Bck_L"),
        "ckpt": _secret(place, "secret.npz", box["run"] / "checkpoint.npz"),
        "csv": _secret(place, "secret.csv", box["W"]),
    }
    argv = [str(a).format(**names) for a in argv]
    before = snapshot(place)
    res = _as_user(_anmrehab(*argv), cwd=place)
    lines = res.stderr.splitlines()
    assert res.returncode == 2, res.stderr
    assert len(lines) == 1 and lines[0].startswith("anmrehab: error: "), res.stderr
    assert expect in lines[0] and "Traceback" not in res.stderr
    assert snapshot(place) == before
