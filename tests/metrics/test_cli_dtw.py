"""`anmrehab dtw A.csv B.csv [--fast] [--radius R]`: a value on stdout, or one error line."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from tests.helpers import run_cli

from anmrehab.data.trajectory import Trajectory, write_csv
from anmrehab.metrics import dtw, fastdtw_distance


@pytest.fixture
def pair(tmp_path):
    rng = np.random.default_rng(42)
    A = np.cumsum(rng.normal(size=(30, 3)), axis=0)
    B = np.cumsum(rng.normal(size=(25, 3)), axis=0)
    pa = write_csv(Trajectory(A, name="a"), tmp_path / "a.csv")
    pb = write_csv(Trajectory(B, name="b"), tmp_path / "b.csv", with_time=False)
    return str(pa), str(pb), A, B


def assert_one_error_line(code, out, err):
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("anmrehab: error:")
    assert "Traceback" not in err


def test_exact(pair, capsys):
    pa, pb, A, B = pair
    code, out, err = run_cli(["dtw", pa, pb], capsys)
    assert code == 0, err
    assert out == f"DTW (exact): {dtw(A, B):.6f}\n"


def test_fast(pair, capsys):
    pytest.importorskip("fastdtw")
    pa, pb, A, B = pair
    code, out, _ = run_cli(["dtw", pa, pb, "--fast"], capsys)
    assert code == 0
    assert out == f"FastDTW (approximate, radius 1): {fastdtw_distance(A, B):.6f}\n"
    code, out, _ = run_cli(["dtw", pa, pb, "--fast", "--radius", "3"], capsys)
    assert code == 0
    assert out.startswith("FastDTW (approximate, radius 3): ")


def test_missing_file(pair, tmp_path, capsys):
    pa, _, _, _ = pair
    code, out, err = run_cli(["dtw", pa, str(tmp_path / "nope.csv")], capsys)
    assert_one_error_line(code, out, err)
    assert "nope.csv" in err


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("1,2,3\n4,5,6\n", "header"),
        ("x,y,z\n1,2,3\n4,nan,6\n", "line 3"),
        ("x,y,z\n1,2,3\n4,five,6\n", "five"),
        ("", "empty"),
        ("x,y,z\n1,2,3\n", "at least 2"),
    ],
    ids=["no-header", "nan", "text-cell", "empty", "one-point"],
)
def test_malformed_csv(pair, tmp_path, capsys, text, needle):
    pa, _, _, _ = pair
    bad = tmp_path / "bad.csv"
    bad.write_text(text)
    code, out, err = run_cli(["dtw", pa, str(bad)], capsys)
    assert_one_error_line(code, out, err)
    assert "bad.csv" in err and needle in err


@pytest.mark.parametrize(
    "extra",
    [["--fast", "--radius", "0"], ["--fast", "--radius", "x"], ["--radius", "2"], ["--nope"]],
    ids=["radius-0", "radius-text", "radius-without-fast", "unknown-option"],
)
def test_usage_errors(pair, capsys, extra):
    pa, pb, _, _ = pair
    code, out, err = run_cli(["dtw", pa, pb, *extra], capsys)
    assert_one_error_line(code, out, err)


def test_missing_argument(pair, capsys):
    pa, _, _, _ = pair
    assert_one_error_line(*run_cli(["dtw", pa], capsys))


def test_subprocess_one_line(tmp_path):
    """The real entry point, in a fresh interpreter: no traceback, exit 2."""
    proc = subprocess.run(
        [sys.executable, "-m", "anmrehab.cli", "dtw", str(tmp_path / "x.csv"), "y.csv"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and proc.stderr.startswith("anmrehab: error:")
