"""Dask faults on a local cluster: each ends in seconds with one clear line, and what was
finished resumes to the tables of an uninterrupted run; a worker the cluster replaces does not
stop the run at all.

The cluster is real (``dask scheduler`` and ``dask worker`` processes, each in a session of
its own so that it can be killed whole); the reproduction runs in this process, with the
executor's time limits shortened.

A fault before any run is refused in one line. A fault mid-run comes after the progress lines
a log gets every 10 s (however slow the machine, there may be some): its error is the last
line, and the time it takes is counted from the fault, not from the start of the run.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil
import pytest

from anmrehab import cluster
from anmrehab.cli import main
from tests.helpers import run_cli

distributed = pytest.importorskip("distributed")

SMOKE = ["reproduce", "world", "--scale", "smoke", "--seeds", "1", "--no-plot"]
#: The runs of SMOKE.
RUNS = 16


class Cluster:
    """A scheduler, and workers added one by one (``env`` changes a worker's environment)."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        tmp.mkdir(parents=True, exist_ok=True)
        self.procs: list[subprocess.Popen] = []
        self.alive: list[subprocess.Popen] = []  # the workers not killed
        file = tmp / "scheduler.json"
        self.scheduler = self._start(
            ["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
             "--no-dashboard", "--scheduler-file", str(file)],
            "scheduler",
        )  # fmt: skip
        deadline = time.monotonic() + 60
        while not file.is_file() or not file.read_text().strip():
            assert time.monotonic() < deadline, "the scheduler did not start"
            time.sleep(0.1)
        time.sleep(0.2)
        self.address = json.loads(file.read_text())["address"]

    def _start(self, argv, log, env=None):
        proc = subprocess.Popen(
            [sys.executable, "-m", *argv],
            stdout=subprocess.DEVNULL,
            stderr=open(self.tmp / f"{log}.log", "ab"),
            env={**os.environ, **(env or {})},
            start_new_session=True,
        )
        self.procs.append(proc)
        return proc

    def worker(self, env=None, *, wait: bool = True) -> subprocess.Popen:
        proc = self._start(
            ["distributed.cli.dask_worker", self.address, "--nthreads", "1", "--no-dashboard"],
            f"worker{len(self.procs)}",
            env,
        )
        self.alive.append(proc)
        if wait:
            self.wait_workers(len(self.alive))
        return proc

    def wait_workers(self, n: int) -> None:
        with distributed.Client(self.address, timeout="10s", set_as_default=False) as c:
            c.wait_for_workers(n, timeout=60)

    def kill(self, proc: subprocess.Popen) -> None:
        """SIGKILL the process's whole session (a worker with its nanny)."""
        if proc in self.alive:
            self.alive.remove(proc)
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait(timeout=10)

    def close(self) -> None:
        for proc in self.procs:
            self.kill(proc)


@pytest.fixture
def local(tmp_path):
    c = Cluster(tmp_path)
    yield c
    c.close()


@pytest.fixture(autouse=True)
def _short_limits(monkeypatch):
    monkeypatch.setattr(cluster, "WORKER_TIMEOUT_S", 4.0)
    monkeypatch.setattr(cluster, "LOST_TIMEOUT_S", 2.0)
    monkeypatch.setattr(cluster, "COUNT_S", 0.5)


@pytest.fixture(scope="module")
def straight(tmp_path_factory):
    """The tables of the same reproduction run serially, uninterrupted."""
    out = tmp_path_factory.mktemp("straight") / "w"
    main([*SMOKE, "--workers", "1", "--out", str(out)])
    return {p.name: p.read_bytes() for p in out.glob("*.csv")}


#: A progress line of a reproduction in a log (``anmrehab: runs 3/16, …``).
PROGRESS = re.compile(r"^anmrehab: runs \d+/\d+, ")


def _refused(argv, capsys, expect, *, within: float, since=None):
    """Run ``argv``: exit 2 with the error ``expect`` as the last stderr line, within
    ``within`` seconds of the start (or of ``since["t"]``, the moment of a fault mid-run);
    before it only progress lines (none at all when there is no ``since``)."""
    t0 = time.monotonic()
    code, _, err = run_cli(argv, capsys)
    done = time.monotonic()
    lines = err.splitlines()
    assert code == 2 and lines, err
    *before, last = lines
    assert last.startswith("anmrehab: error: ") and expect in last, last
    assert "Traceback" not in err
    if since is None:
        assert not before, err
    else:
        assert all(PROGRESS.match(ln) for ln in before), err
        t0 = since["t"]
    assert done - t0 < within, f"took {done - t0:.1f} s"
    return last


def _records(out: Path) -> int:
    return len(list((out / "runs").glob("*/*.json"))) if (out / "runs").exists() else 0


def _when(pred, action, at: dict | None = None):
    """Run ``action`` in a thread once ``pred()`` holds; ``at["t"]`` is when it ran."""

    def watch():
        while not pred():
            time.sleep(0.02)
        action()
        if at is not None:
            at["t"] = time.monotonic()

    t = threading.Thread(target=watch, daemon=True)
    t.start()
    return t


def _same_tables(out: Path, straight: dict) -> None:
    for name, data in straight.items():
        assert (out / name).read_bytes() == data, name


def test_no_workers(local, tmp_path, capsys):
    argv = [*SMOKE, "--scheduler", local.address, "--out", tmp_path / "w"]
    _refused(argv, capsys, "has no workers after 4 s", within=30)
    assert not (tmp_path / "w").exists()


def test_workers_without_anmrehab(local, tmp_path, capsys):
    blocker = tmp_path / "blocker"
    blocker.mkdir()
    (blocker / "sitecustomize.py").write_text(
        "import sys\nfrom importlib.abc import MetaPathFinder\n"
        "class _Block(MetaPathFinder):\n"
        "    def find_spec(self, name, path=None, target=None):\n"
        "        if name.split('.')[0] == 'anmrehab':\n"
        "            raise ModuleNotFoundError(f'No module named {name!r}', name=name)\n"
        "sys.meta_path.insert(0, _Block())\n"
    )
    local.worker({"PYTHONPATH": str(blocker)})
    argv = [*SMOKE, "--scheduler", local.address, "--out", tmp_path / "w"]
    _refused(argv, capsys, "1 Dask worker(s) cannot import anmrehab", within=30)


def test_workers_with_another_version(local, tmp_path, capsys):
    fake = tmp_path / "fake" / "anmrehab-0.0.1.dist-info"
    fake.mkdir(parents=True)
    (fake / "METADATA").write_text("Metadata-Version: 2.1\nName: anmrehab\nVersion: 0.0.1\n")
    local.worker({"PYTHONPATH": str(fake.parent)})
    argv = [*SMOKE, "--scheduler", local.address, "--out", tmp_path / "w"]
    line = _refused(argv, capsys, "run another anmrehab version", within=30)
    assert "has 0.0.1" in line


def test_every_worker_lost_then_resume(local, tmp_path, capsys, straight):
    workers = [local.worker(), local.worker()]
    out = tmp_path / "w"
    argv = [*SMOKE, "--scheduler", local.address, "--out", out]
    fault = {}
    _when(lambda: _records(out) >= 3, lambda: [local.kill(w) for w in workers], fault)
    line = _refused(argv, capsys, "every Dask worker left the cluster", within=30, since=fault)
    assert "rerun the same command to resume" in line and "runs are recorded in" in line
    done = _records(out)
    assert 3 <= done < RUNS
    local.worker()
    code, stdout, err = run_cli(argv, capsys)
    assert code == 0 and f"{done} already done" in stdout, err
    _same_tables(out, straight)


def test_scheduler_lost_then_resume(tmp_path, capsys, straight):
    first = Cluster(tmp_path / "a")
    try:
        first.worker()
        out = tmp_path / "w"
        argv = [*SMOKE, "--scheduler", first.address, "--out", out]
        fault = {}
        _when(lambda: _records(out) >= 3, lambda: first.kill(first.scheduler), fault)
        line = _refused(
            argv, capsys, "lost the connection to the Dask scheduler", within=30, since=fault
        )
        assert "rerun the same command to resume" in line
    finally:
        first.close()
    done = _records(out)
    assert 3 <= done < RUNS
    second = Cluster(tmp_path / "b")
    try:
        second.worker()
        argv = [*SMOKE, "--scheduler", second.address, "--out", out]
        code, stdout, err = run_cli(argv, capsys)
    finally:
        second.close()
    assert code == 0 and f"{done} already done" in stdout, err
    _same_tables(out, straight)


def test_a_replaced_worker_still_completes(local, tmp_path, capsys, straight):
    nanny = local.worker()
    out = tmp_path / "w"
    killed = []

    def kill_the_worker_process():
        for child in psutil.Process(nanny.pid).children(recursive=True):
            if "spawn_main" in " ".join(child.cmdline()):
                child.kill()
                killed.append(child.pid)

    watcher = _when(lambda: _records(out) >= 3, kill_the_worker_process)
    code, stdout, err = run_cli([*SMOKE, "--scheduler", local.address, "--out", out], capsys)
    watcher.join(timeout=5)
    assert killed, "the worker was not killed mid-run"
    assert code == 0, err
    assert "Traceback" not in err and f"{RUNS} runs" in stdout
    _same_tables(out, straight)


def _worker_address(local) -> str:
    with distributed.Client(local.address, timeout="10s", set_as_default=False) as c:
        return next(iter(c.scheduler_info()["workers"]))


def test_a_workers_address(local, tmp_path, capsys):
    local.worker()
    argv = [*SMOKE, "--scheduler", _worker_address(local), "--out", tmp_path / "w"]
    line = _refused(argv, capsys, "this is a Dask worker's address, not the scheduler's", within=30)
    assert local.address in line
    assert not (tmp_path / "w").exists()


def test_tls_at_a_plain_scheduler(local, tmp_path, capsys):
    local.worker()
    argv = [*SMOKE, "--scheduler", local.address.replace("tcp://", "tls://"), "--out",
            tmp_path / "w"]  # fmt: skip
    _refused(argv, capsys, "tls:// needs Dask's TLS settings", within=30)
    assert not (tmp_path / "w").exists()
