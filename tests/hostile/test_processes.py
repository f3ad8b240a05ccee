"""Processes die with their parent, and signals work however a command was started.

Each test runs ``anmrehab`` as a process of its own (the point is the process): ``kill -9`` of
a reproduction leaves no worker, forkserver or resource tracker behind; a reproduction started
in the background by a shell without job control (SIGINT ignored) still stops on SIGINT; SIGTERM
stops ``learn`` like Ctrl-C; and what is left resumes to the same tables as an uninterrupted run.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from tests.helpers import run_cli

SMOKE = ["reproduce", "world", "--scale", "smoke", "--no-plot"]
QUICK = ["reproduce", "world", "--scale", "quick", "--seeds", "1", "--no-plot"]


def _anmrehab(*argv) -> list[str]:
    return [sys.executable, "-m", "anmrehab.cli", *map(str, argv)]


def _records(folder: Path) -> int:
    runs = folder / "runs"
    return len(list(runs.glob("*/*.json"))) if runs.exists() else 0


def _wait(pred, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not pred():
        assert time.monotonic() < deadline, f"{what} within {timeout} s"
        time.sleep(0.05)


def _workers(proc: psutil.Process) -> list[psutil.Process]:
    return [c for c in proc.children(recursive=True) if "forkserver" in " ".join(c.cmdline())]


def test_kill_9_leaves_no_process_behind(tmp_path):
    proc = subprocess.Popen(
        _anmrehab(*QUICK, "--workers", "2", "--out", tmp_path / "k"),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    parent = psutil.Process(proc.pid)
    try:
        _wait(lambda: len(_workers(parent)) >= 3, 60, "a forkserver and two workers")
        family = parent.children(recursive=True)  # tracker, forkserver, workers
        assert len(family) >= 4
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    _, alive = psutil.wait_procs(family, timeout=10)
    assert not alive, [p.cmdline()[-1][:60] for p in alive]


def test_sigint_works_in_the_background_and_resumes(tmp_path, capsys):
    out = tmp_path / "bg"
    cmd = " ".join(f"'{a}'" for a in _anmrehab(*SMOKE, "--seeds", "6", "--workers", "2",
                                               "--out", out))  # fmt: skip
    # a shell without job control starts `cmd &` with SIGINT ignored
    shell = subprocess.Popen(
        ["sh", "-c", f"{cmd} 2> '{tmp_path}/err' & echo $! > '{tmp_path}/pid'; wait $!; "
         f"echo $? > '{tmp_path}/rc'"],
        stdout=subprocess.DEVNULL,
    )  # fmt: skip
    # generous timeouts: on a loaded 2-core machine the workers' start-up alone can take a minute
    _wait(lambda: (tmp_path / "pid").is_file() and _records(out) >= 4, 300, "4 runs recorded")
    pid = int((tmp_path / "pid").read_text())
    family = psutil.Process(pid).children(recursive=True)
    os.kill(pid, signal.SIGINT)
    shell.wait(timeout=120)
    err = (tmp_path / "err").read_text()
    assert int((tmp_path / "rc").read_text()) == 130, err
    assert "interrupted" in err and "run the same command again" in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    _, alive = psutil.wait_procs(family, timeout=60)
    assert not alive
    partial = _records(out)
    assert 4 <= partial < 6 * 16
    code, stdout, _ = run_cli([*SMOKE, "--seeds", "6", "--workers", "1", "--out", out], capsys)
    assert code == 0 and f"{partial} already done" in stdout
    straight = tmp_path / "straight"
    assert run_cli([*SMOKE, "--seeds", "6", "--workers", "1", "--out", straight], capsys)[0] == 0
    for table in sorted(straight.glob("*.csv")):
        assert (out / table.name).read_bytes() == table.read_bytes(), table.name


def test_ctrl_c_while_the_workers_draw_leaves_a_folder_that_resumes(tmp_path, capsys):
    out = tmp_path / "fig"
    argv = [*SMOKE[:-1], "--seeds", "2", "--workers", "2", "--out", out]  # with figures
    with (tmp_path / "err").open("w") as err_file:
        proc = subprocess.Popen(
            _anmrehab(*argv), stdout=subprocess.DEVNULL, stderr=err_file, start_new_session=True
        )
        parent = psutil.Process(proc.pid)
        # every run recorded: the tables are made and the figures drawn in the workers now
        _wait(lambda: _records(out) >= 2 * 16, 300, "every run recorded")
        family = parent.children(recursive=True)
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=120)
    err = (tmp_path / "err").read_text()
    if proc.returncode == 0:  # the report was done before the signal came: nothing to test
        pytest.skip("the figures were drawn before the interrupt")
    assert proc.returncode == 130, err
    assert "interrupted; 32/32 runs are recorded" in err and "Traceback" not in err, err
    _, alive = psutil.wait_procs(family, timeout=60)
    assert not alive, [p.cmdline()[-1][:60] for p in alive]
    assert not (out / "report.md").exists()
    code, stdout, _ = run_cli([*argv[:-3], "1", "--out", out], capsys)
    assert code == 0 and "(0 run now" in stdout and (out / "table3_curves.png").is_file()


def test_sigterm_stops_learn_like_ctrl_c(box, tmp_path):
    out = tmp_path / "r"
    argv = _anmrehab("learn", "--input", box["W"], "--target", box["W2"], "--task", "cartesian",
                     "--cycles", "100000", "--set", "n_subnets=2", "--set",
                     "neurons_per_subnet=6", "--no-plot", "--out", out)  # fmt: skip
    env = {**os.environ, "ANMREHAB_PROGRESS_INTERVAL": "0"}
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    _wait(lambda: proc.stderr.readline().startswith(b"anmrehab: learn: cycle"), 60, "a cycle")
    proc.terminate()
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert b"Continue with: anmrehab learn --resume" in err and b"Traceback" not in err
    assert (out / "run.json").is_file() and (out / "checkpoint.npz").is_file()


@pytest.fixture(autouse=True)
def _no_strays():
    """Whatever a test started is gone when it ends."""
    before = {p.pid for p in psutil.Process().children(recursive=True)}
    yield
    strays = [p for p in psutil.Process().children(recursive=True) if p.pid not in before]
    _, alive = psutil.wait_procs(strays, timeout=10)
    assert not alive, [" ".join(p.cmdline())[:80] for p in alive]
