"""`anmrehab learn`: run folders, interrupt and resume, transfer, bad input."""

import csv
import json
import os
import signal
import sys

import numpy as np
import pytest

from anmrehab.cli import main
from anmrehab.learning import learn_run, resume_run
from tests.helpers import run_cli

PARAMS = dict(n_subnets=4, neurons_per_subnet=6, n_high_level=4, block=4)


def _write(path, pts):
    np.savetxt(path, pts, delimiter=",", header="x,y,z", comments="")
    return path


@pytest.fixture
def files(tmp_path):
    t = np.linspace(0, 1, 12)
    inp = np.stack([0.3 * np.sin(np.pi * t), 0.1 * t, 0.05 * np.cos(3 * t)], 1)
    tgt = np.stack([0.25 * np.sin(np.pi * t), 0.05 * np.sin(2 * np.pi * t), 0.02 * t], 1)
    return _write(tmp_path / "in.csv", inp), _write(tmp_path / "tgt.csv", tgt)


def _params():
    from anmrehab.anm import ANMParams

    return ANMParams(**PARAMS)


def _history(folder):
    with open(folder / "history.csv") as fh:
        return list(csv.DictReader(fh))


def test_run_folder_contents(tmp_path, files):
    res = learn_run(
        *files, kind="cartesian", cycles=12, seed=3, out=tmp_path / "run", params=_params()
    )
    run = tmp_path / "run"
    for name in ("history.csv", "learned.csv", "checkpoint.npz", "run.json", "learning.png"):
        assert (run / name).is_file(), name
    rows = _history(run)
    assert [int(r["cycle"]) for r in rows] == list(range(1, 13))
    assert set(rows[0]) == {"cycle", "best_dtw", "level"}
    meta = json.loads((run / "run.json").read_text())
    assert meta["seed"] == 3 and meta["status"] == "done" and meta["cycles_done"] == 12
    assert meta["params"]["neurons_per_subnet"] == 6 and "anmrehab_version" in meta
    assert meta["best_constant_dtw"] > 0 and meta["wall_time_s"] >= 0
    assert res.final_dtw == float(rows[-1]["best_dtw"]) <= res.first_dtw


def test_interrupt_then_resume_equals_uninterrupted(tmp_path, files):
    straight = learn_run(
        *files,
        kind="cartesian",
        cycles=40,
        seed=5,
        out=tmp_path / "a",
        params=_params(),
        plot=False,
    )
    assert straight.status == "done"

    def ctrl_c_at_17(done, total, best, cps):
        if done == 17:
            os.kill(os.getpid(), signal.SIGINT)  # as a user's Ctrl-C

    res = learn_run(
        *files,
        kind="cartesian",
        cycles=40,
        seed=5,
        out=tmp_path / "b",
        params=_params(),
        progress=ctrl_c_at_17,
        plot=False,
    )
    assert res.status == "interrupted" and res.cycles == 17
    meta = json.loads((tmp_path / "b" / "run.json").read_text())
    assert meta["status"] == "interrupted" and meta["cycles_done"] == 17
    assert len(_history(tmp_path / "b")) == 17
    done = resume_run(tmp_path / "b", plot=False)
    assert done.status == "done" and done.cycles == 40
    assert _history(tmp_path / "b") == _history(tmp_path / "a")


def test_transfer_with_init_records_carry_over(tmp_path, files):
    learn_run(
        *files,
        kind="cartesian",
        cycles=10,
        seed=1,
        out=tmp_path / "src",
        params=_params(),
        plot=False,
    )
    inp, _ = files
    res = learn_run(
        inp,
        inp,
        kind="cartesian",
        cycles=5,
        seed=2,
        out=tmp_path / "tl",
        init=tmp_path / "src" / "checkpoint.npz",
        plot=False,
    )
    meta = json.loads((tmp_path / "tl" / "run.json").read_text())
    assert meta["start_cycle"] == 10 and meta["carry_over_dtw"] == res.carry_over_dtw
    assert res.first_dtw <= res.carry_over_dtw  # the elite is kept
    assert len(_history(tmp_path / "tl")) == 15  # the history carries the source's cycles


def _cli(capsys, *args):
    return run_cli(args, capsys)


def test_cli_learn_prints_best_constant(tmp_path, files, capsys):
    inp, tgt = files
    main(
        [
            "learn",
            "--input",
            str(inp),
            "--target",
            str(tgt),
            "--task",
            "cartesian",
            "--cycles",
            "5",
            "--out",
            str(tmp_path / "r"),
            "--no-plot",
            *[a for k, v in PARAMS.items() for a in ("--set", f"{k}={v}")],
        ]
    )
    out = capsys.readouterr().out
    assert "best-constant DTW" in out and "improvement rate" in out


@pytest.mark.parametrize(
    "mutate,match",
    [
        (lambda d, i, t: ["--input", str(d / "missing.csv")], "no such file"),
        (lambda d, i, t: ["--input", str(_bad(d))], "not a number"),
        (lambda d, i, t: ["--cycles", "0"], "--cycles"),
        (lambda d, i, t: ["--task", "arms"], "--task"),
        (lambda d, i, t: ["--set", "delta_mx=3"], "did you mean 'delta_max'"),
        (lambda d, i, t: ["--set", "delta_max=x"], "must be a whole number"),
        (lambda d, i, t: ["--init", str(i)], "not an .npz archive"),
        (lambda d, i, t: ["--set", "refractory_site=-1"], "must be in [0, 10000]"),
        (lambda d, i, t: ["--resume", str(d)], "cannot be used with --resume"),
    ],
)
def test_cli_learn_bad_input_is_one_line_exit_2(tmp_path, files, capsys, mutate, match):
    inp, tgt = files
    base = [
        "learn",
        "--input",
        str(inp),
        "--target",
        str(tgt),
        "--task",
        "cartesian",
        "--cycles",
        "3",
        "--out",
        str(tmp_path / "r"),
    ]
    code, _, err = _cli(capsys, *base, *mutate(tmp_path, inp, tgt))
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("anmrehab: error:") and match in err
    assert "Traceback" not in err


def _bad(d):
    p = d / "bad.csv"
    p.write_text("x,y,z\n0,0,0\n1,oops,0\n")
    return p


def test_cli_learn_warns_when_target_is_out_of_reach(tmp_path, capsys):
    pts = np.zeros((10, 3))
    pts[:, 0] = np.linspace(0, 5.0, 10)  # 5 m away: no arm reaches that
    f = _write(tmp_path / "far.csv", pts)
    code = 0
    try:
        main(
            [
                "learn",
                "--input",
                str(f),
                "--target",
                str(f),
                "--task",
                "arm",
                "--cycles",
                "1",
                "--out",
                str(tmp_path / "r"),
                "--no-plot",
            ]
        )
    except SystemExit as ex:
        code = ex.code
    err = capsys.readouterr().err
    assert code in (0, None)
    assert "anmrehab: warning:" in err and "outside" in err


def test_learn_module_runs_as_script(tmp_path, files):
    import subprocess

    inp, tgt = files
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "anmrehab.cli",
            "learn",
            "--input",
            str(inp),
            "--target",
            str(tgt),
            "--cycles",
            "2",
            "--out",
            str(tmp_path / "r"),
            "--task",
            "cartesian",
            "--no-plot",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr


def test_cli_init_with_a_checkpoint_that_does_not_fit(tmp_path, files, capsys):
    inp, tgt = files
    learn_run(
        inp,
        tgt,
        kind="cartesian",
        cycles=2,
        seed=1,
        out=tmp_path / "src",
        params=_params(),
        plot=False,
    )  # 6 neurons per subnet: 3 groups, not 4 motors
    code, _, err = _cli(
        capsys,
        "learn",
        "--input",
        str(inp),
        "--target",
        str(tgt),
        "--task",
        "arm",
        "--cycles",
        "2",
        "--out",
        str(tmp_path / "r"),
        "--init",
        str(tmp_path / "src" / "checkpoint.npz"),
    )
    assert code == 2 and "this checkpoint is for another task" in err and "Traceback" not in err
    assert "use --task cartesian" in err and err.count("\n") == 1


def test_output_range_is_recorded_and_kept_on_resume(tmp_path, files):
    inp, tgt = files
    main(
        [
            "learn",
            "--input",
            str(inp),
            "--target",
            str(tgt),
            "--task",
            "cartesian",
            "--output-range",
            "residual:0.2",
            "--cycles",
            "6",
            "--out",
            str(tmp_path / "r"),
            "--no-plot",
            *[a for k, v in PARAMS.items() for a in ("--set", f"{k}={v}")],
        ]
    )
    meta = json.loads((tmp_path / "r" / "run.json").read_text())
    assert meta["output_range"] == "residual:0.2"
    learned = np.loadtxt(tmp_path / "r" / "learned.csv", delimiter=",", skiprows=1)[:, 1:]
    assert np.all(np.abs(learned - np.loadtxt(inp, delimiter=",", skiprows=1)) <= 0.2 + 1e-9)
    done = resume_run(tmp_path / "r", cycles=9, plot=False)
    assert done.status == "done" and done.cycles == 9
    # an "around" box is recorded resolved: a resume gets the very same box
    res = learn_run(
        inp,
        tgt,
        kind="cartesian",
        cycles=3,
        seed=1,
        out=tmp_path / "a",
        params=_params(),
        plot=False,
        output_range="around:0.5",
    )
    rec = json.loads((res.out / "run.json").read_text())["output_range"]
    assert rec.startswith("box:")


def test_an_arm_run_refuses_an_output_range(tmp_path, files, capsys):
    inp, tgt = files
    args = ["learn", "--input", str(inp), "--target", str(tgt), "--output-range", "around"]
    with pytest.raises(SystemExit) as exc:
        main([*args, "--cycles", "2", "--out", str(tmp_path / "r"), "--no-plot"])
    assert exc.value.code == 2
    assert "Cartesian tasks only" in capsys.readouterr().err


def _slow_first_step(monkeypatch, seconds):
    """ANM.step taking ``seconds`` longer the first time (as numba compiling on a fresh
    install); returns the list the time estimates are appended to."""
    import time

    from anmrehab import learning
    from anmrehab.anm import ANM

    step, calls, seen = ANM.step, [], []

    def slow(self):
        calls.append(1)
        if len(calls) == 1:
            time.sleep(seconds)
        return step(self)

    monkeypatch.setattr(ANM, "step", slow)
    monkeypatch.setattr(learning, "check_time", lambda s, **kw: seen.append(s))
    return seen


def test_the_time_estimate_leaves_the_compiling_first_cycle_out(tmp_path, files, monkeypatch):
    seen = _slow_first_step(monkeypatch, 0.6)
    learn_run(*files, kind="cartesian", cycles=40, seed=0, out=tmp_path / "r",
              params=_params(), plot=False)  # fmt: skip
    # with the first cycle in, the 39 cycles left would be estimated at ≥ 39 × 0.6 s
    assert len(seen) == 1 and seen[0] < 39 * 0.6 / 4, seen


def test_a_one_cycle_run_is_estimated_on_its_one_cycle(tmp_path, files, monkeypatch):
    seen = _slow_first_step(monkeypatch, 0.0)
    learn_run(*files, kind="cartesian", cycles=1, seed=0, out=tmp_path / "r",
              params=_params(), plot=False)  # fmt: skip
    assert seen == [0.0]
