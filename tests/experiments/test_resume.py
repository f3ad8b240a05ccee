"""Kill a reproduction mid-way (SIGKILL), rerun it: the tables equal an uninterrupted run's."""

import os
import signal
import subprocess
import sys
import time

from anmrehab.cli import main

ARGS = ["reproduce", "world", "--scale", "smoke", "--seeds", "6", "--no-plot"]


def _records(folder):
    runs = folder / "runs"
    return list(runs.glob("*/*.json")) if runs.exists() else []


def test_resume_after_sigkill_equals_uninterrupted(tmp_path, capsys):
    killed = tmp_path / "killed"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "anmrehab.cli", *ARGS, "--workers", "1", "--out", str(killed)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        env=env,
    )
    deadline = time.monotonic() + 60
    try:
        while len(_records(killed)) < 4:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, "no run recorded within 60 s"
            time.sleep(0.005)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
        proc.stderr.close()
    partial = len(_records(killed))
    total = 6 * 16
    assert 4 <= partial < total, partial  # really killed mid-way
    assert not (killed / "table3.csv").exists()

    main([*ARGS, "--workers", "1", "--out", str(killed)])  # resume
    assert f"{partial} already done" in capsys.readouterr().out
    straight = tmp_path / "straight"
    main([*ARGS, "--workers", "1", "--out", str(straight)])
    capsys.readouterr()
    csvs = sorted(p.name for p in straight.glob("*.csv"))
    assert len(csvs) == 18
    for name in csvs:
        assert (killed / name).read_text() == (straight / name).read_text(), name
