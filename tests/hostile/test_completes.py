"""Hostile inputs that must complete correctly (with a warning where one is due), and the
friction the corpus found: a plan written whole, trimmed data noted in plan.md, progress in a
log, marked required options, a lazy command line."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import warnings

import pytest

from anmrehab import parallel
from anmrehab.cli.app import COMMANDS
from anmrehab.resources import available_cores
from tests.helpers import run_cli
from tests.hostile.conftest import check_refused

# no range-of-motion margin: with the default 5° the synthetic P04's first stage is refused
# (exit 3, docs/plan.md), and these tests are about folders, not limits
_PLAN = ["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L", "--scale",
         "smoke", "--no-plot", "--rom-margin", "0"]  # fmt: skip


def test_too_many_workers_are_capped_at_the_cores():
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        ex = parallel.make_executor(1000)
    with ex:
        assert ex.workers == available_cores() or isinstance(ex, parallel.SerialExecutor)
        assert sorted(r for _, r in ex.map_unordered(abs, [-3, 2, -1])) == [1, 2, 3]
    assert any(f"has {available_cores()} core" in str(w.message) for w in seen)


def test_workers_1000_reproduces_with_a_warning(tmp_path, capsys):
    code, out, err = run_cli(
        ["reproduce", "world", "--scale", "smoke", "--seeds", "1", "--workers", "1000",
         "--no-plot", "--out", tmp_path / "w"],
        capsys,
    )  # fmt: skip
    assert code == 0, err
    assert "--workers 1000: this machine has" in err and "Traceback" not in err
    assert "16 runs (16 run now" in out and (tmp_path / "w" / "table8.csv").is_file()


def test_a_plan_is_written_whole(box, tmp_path, capsys):
    out = tmp_path / "P"
    assert run_cli([*_PLAN, "--stages", "2", "--trsp", box["trsp"], "--out", out], capsys)[0] == 0
    assert (out / "stage3_normal_target.csv").is_file()
    (out / "notes.txt").write_text("mine")
    line = check_refused(
        [*_PLAN, "--stages", "1", "--trsp", box["trsp"], "--out", out], capsys, [out, box["root"]]
    )
    assert "notes.txt" in line and "--force" in line
    code, _, err = run_cli(
        [*_PLAN, "--stages", "1", "--trsp", box["trsp"], "--out", out, "--force"], capsys
    )
    assert code == 0, err
    names = sorted(p.name for p in out.iterdir())
    assert not [n for n in names if n.startswith("stage3")], names  # nothing stale survives
    assert "stage2_normal_target.csv" in names and (out / "notes.txt").read_text() == "mine"
    assert json.loads((out / "plan.json").read_text())["stages"][-1]["target"] == "normal"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no leftovers


def test_a_trimmed_trial_is_noted_in_plan_md(box, tmp_path, capsys):
    data = tmp_path / "trsp"
    shutil.copytree(box["trsp"], data)
    pos = next(data.glob("data_new/P04*/Rch_Fwr_Bck_L")) / "Joint_Positions.csv"
    pos.write_text(pos.read_text() + "0.1,0.2,0.3\n0.1,0.2,0.3\n")  # a partial frame
    code, _, err = run_cli([*_PLAN, "--trsp", data, "--out", tmp_path / "P"], capsys)
    assert code == 0, err
    assert "partial frame" in err and "noted in plan.md" in err
    md = (tmp_path / "P" / "plan.md").read_text()
    assert "## Data warnings" in md and "partial frame" in md
    assert json.loads((tmp_path / "P" / "plan.json").read_text())["data_warnings"]


def test_many_stages_warn_but_not_before_a_refusal(box, tmp_path, capsys):
    code, _, err = run_cli(
        [*_PLAN, "--stages", "50", "--patient", "P99", "--trsp", box["trsp"], "--out",
         tmp_path / "P"],
        capsys,
    )  # fmt: skip
    lines = err.splitlines()
    assert code == 2 and len(lines) == 1, err  # the refusal alone: the warning is dropped
    assert "P99" in lines[0] and "--stages" not in lines[0]


def test_a_cut_record_is_run_again_and_counted(tmp_path, capsys):
    argv = ["reproduce", "world", "--scale", "smoke", "--seeds", "1", "--workers", "1",
            "--no-plot", "--out", tmp_path / "w"]  # fmt: skip
    assert run_cli(argv, capsys)[0] == 0
    table = (tmp_path / "w" / "table3.csv").read_text()
    rec = sorted((tmp_path / "w" / "runs" / "perpetual").glob("*.json"))[0]
    rec.write_bytes(rec.read_bytes()[:100])
    code, out, err = run_cli(argv, capsys)
    assert code == 0 and "(1 run now, 15 already done)" in out
    assert "were run again" in err and rec.name in err
    assert (tmp_path / "w" / "table3.csv").read_text() == table


def test_learn_force_writes_beside_other_files(box, tmp_path, capsys):
    out = tmp_path / "r"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    argv = ["learn", "--input", box["W"], "--target", box["W2"], "--task", "cartesian",
            "--cycles", "2", "--set", "n_subnets=2", "--set", "neurons_per_subnet=6",
            "--no-plot", "--out", out]  # fmt: skip
    check_refused(argv, capsys, [out, box["root"]], "notes.txt")
    code, _, err = run_cli([*argv, "--force"], capsys)
    assert code == 0, err
    assert (out / "run.json").is_file() and (out / "notes.txt").read_text() == "mine"


def test_progress_goes_to_stderr_in_a_log(box, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ANMREHAB_PROGRESS_INTERVAL", "0")
    code, out, err = run_cli(
        ["learn", "--input", box["W"], "--target", box["W2"], "--task", "cartesian",
         "--cycles", "80", "--set", "n_subnets=2", "--set", "neurons_per_subnet=6",
         "--no-plot", "--out", tmp_path / "r"],
        capsys,
    )  # fmt: skip
    assert code == 0, err
    lines = [x for x in err.splitlines() if x.startswith("anmrehab: learn: cycle")]
    # the display starts once the time estimate is made (at most 50 cycles or 0.3 s in),
    # then counts every cycle to the last
    counts = [int(x.split()[3].split("/")[0]) for x in lines]
    assert counts and counts == list(range(counts[0], 81)) and counts[0] <= 50, err
    assert all(x.split()[3].endswith("/80,") for x in lines), err
    assert "best DTW" in lines[0] and "elapsed" in lines[0] and "anmrehab:" not in out
    code, out, err = run_cli(
        ["reproduce", "world", "--scale", "smoke", "--seeds", "1", "--workers", "1",
         "--no-plot", "--out", tmp_path / "w"],
        capsys,
    )  # fmt: skip
    runs = [x for x in err.splitlines() if x.startswith("anmrehab: runs ")]
    assert code == 0 and runs and runs[-1].startswith("anmrehab: runs 16/16, 374 of 374 cycles")


def test_help_marks_what_is_required(capsys):
    code, out, _ = run_cli(["learn", "--help"], capsys)
    assert code == 0 and out.count("Required, unless --resume.") == 3
    assert "angles.csv" in out and "--max-rows" in out and "--force" in out


def test_cma_missing_is_one_line_before_any_work(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "cma", None)
    line = check_refused(
        ["compare", "--scale", "smoke", "--out", tmp_path / "c"], capsys, [tmp_path], "pycma"
    )
    assert "pip install cma" in line


@pytest.mark.parametrize(
    "argv",
    [["--help"], ["--version"], *([c, "--help"] for c in COMMANDS),
     *(["reproduce", c, "--help"] for c in ("world", "toronto")),
     *(["trsp", c, "--help"] for c in ("info", "synth", "cluster", "match")),
     ["lern"], ["learn", "--cycles", "0"], ["plan", "--patient", "P04"]],
)  # fmt: skip
def test_help_and_usage_errors_import_nothing_heavy(argv):
    code = (
        "import sys\nfrom anmrehab.cli import main\ntry:\n    main(sys.argv[1:])\n"
        "except SystemExit:\n    pass\nheavy = [m for m in ('numpy', 'numba', 'mujoco', "
        "'matplotlib', 'pandas') if m in sys.modules]\nprint('HEAVY', heavy)"
    )
    res = subprocess.run(
        [sys.executable, "-c", code, *argv], capture_output=True, text=True, timeout=60
    )
    assert "HEAVY []" in res.stdout, (res.stdout, res.stderr)
