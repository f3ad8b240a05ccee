"""`anmrehab compare` at smoke scale, in the test suite (issue 7)."""

import json

import numpy as np
import pytest

from anmrehab.cli import main
from anmrehab.experiments.compare import reproduce as compare
from anmrehab.experiments.compare.context import SOURCE
from anmrehab.experiments.compare.learners import BOUNDS, LEARNERS
from anmrehab.experiments.compare.legs import leg_history
from anmrehab.experiments.framework.chain import execute
from anmrehab.experiments.framework.store import RunStore


def run(args, capsys):
    main(["compare", *args])
    return capsys.readouterr()


@pytest.fixture(scope="module")
def world_smoke(tmp_path_factory):
    out = tmp_path_factory.mktemp("cmp") / "w"
    main(["compare", "--scale", "smoke", "--workers", "1", "--out", str(out)])
    return out


def test_smoke_writes_tables_plots_and_report(world_smoke):
    out = world_smoke
    for stem in ("compare_world_summary", "compare_world_tasks", "compare_transfer",
                 "compare_world_progressive"):  # fmt: skip
        for suffix in (".csv", "_seeds.csv", ".md"):
            assert (out / f"{stem}{suffix}").is_file(), stem + suffix
    pngs = {p.name for p in out.glob("*.png")}
    assert {
        "compare_world_pooled.png",
        "compare_world_curves.png",
        "compare_transfer_bars.png",
        "compare_world_progressive_bars.png",
    } <= pngs
    html = (out / "compare.html").read_text()
    assert all(f'src="{p}"' in html for p in pngs)
    md = (out / "compare.md").read_text()
    assert "anmrehab compare --suite world --scale smoke" in md and "CMA-ES" in md
    man = json.loads((out / "manifest.json").read_text())
    assert man["status"] == "done" and man["settings"]["seeds"] == [0, 1]
    assert man["settings"]["learners"] == list(LEARNERS)


def test_every_learner_spends_its_budget(world_smoke):
    for path in (world_smoke / "runs").rglob("*.json"):
        rec = json.loads(path.read_text())
        learner = rec["spec"]["learner"]
        for leg in rec["stages"]:
            if learner in BOUNDS:
                assert leg["n_evals"] == 1
            elif learner == "anm":  # smoke: at most 4 evaluations a cycle (repeats are free)
                assert leg["budget"] - 4 < leg["n_evals"] <= leg["budget"]
                assert leg["budget"] % 4 == 0
            else:
                assert leg["n_evals"] == leg["budget"] and leg["budget"] % 4 == 0
            assert leg["wall_s"] >= 0


def test_the_target_bound_is_zero_and_summary_has_every_learner(world_smoke):
    import pandas as pd

    seeds = pd.read_csv(world_smoke / "compare_world_summary_seeds.csv")
    assert (seeds[seeds.learner == "target"]["final"] == 0).all()
    assert (seeds[seeds.learner == "ik"]["final"] < 1e-6).all()
    summ = pd.read_csv(world_smoke / "compare_world_summary.csv")
    assert list(summ.learner) == [*LEARNERS, *BOUNDS]


def test_transfer_source_is_the_beginning_of_the_world_run(world_smoke):
    """The source leg shares the world run's random stream: its history is that run's prefix."""
    store = RunStore(world_smoke / "runs")
    p = compare.plan("world", "smoke", 2, world_smoke)
    by_name = {s.name: s for s in p.specs}
    for learner in LEARNERS:
        src = store.load(by_name[f"transfer/{learner}/from-{SOURCE}.s0"])["stages"][0]
        full = store.load(by_name[f"world/{learner}/{SOURCE}.s0"])["stages"][0]
        h_src, h_full = leg_history(src), leg_history(full)
        n = src["n_evals"]  # what the source spent (the ANM may stop short of its budget)
        assert n > 0 and h_src.size == src["budget"]
        np.testing.assert_array_equal(h_src[:n], h_full[:n])
        assert np.all(h_src[n:] == h_src[n - 1])  # held at its final value


def test_rerun_skips_done_and_refuses_other_settings(world_smoke, capsys):
    tables = (world_smoke / "compare_world_summary.csv").read_text()
    again = run(["--scale", "smoke", "--workers", "1", "--no-plot", "--out", str(world_smoke)],
                capsys)  # fmt: skip
    assert "(0 run now" in again.out
    assert (world_smoke / "compare_world_summary.csv").read_text() == tables
    with pytest.raises(SystemExit) as exc:
        run(["--scale", "smoke", "--seeds", "3", "--out", str(world_smoke)], capsys)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "other settings" in err and err.count("\n") == 1


def test_execute_is_pure():
    p = compare.plan("world", "smoke", 1, "unused")
    spec = next(s for s in p.specs if s.experiment == "progressive" and s.learner == "anm")
    a, b = execute(spec), execute(spec)
    for rec in (a, b):
        rec.pop("elapsed_s")
        rec.pop("timing")
        for leg in rec["stages"]:
            leg.pop("wall_s")
    assert a == b
    assert [leg["label"] for leg in a["stages"]] == ["path1", "path2", "normal"]
    assert all(leg["carry_over"] is not None for leg in a["stages"][1:])


def test_toronto_smoke_uses_the_synthetic_stand_in(tmp_path, capsys):
    out = tmp_path / "t"
    res = run(["--suite", "toronto", "--scale", "smoke", "--seeds", "1", "--workers", "1",
               "--no-plot", "--out", str(out)], capsys)  # fmt: skip
    assert "compare.md" in res.out
    md = (out / "compare.md").read_text()
    assert "synthetic" in md and "Progressive against direct" in md
    assert (out / "compare_toronto_summary.csv").is_file()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--suite", "torronto"], "did you mean 'toronto'"),
        (["--scale", "quik"], "did you mean 'quick'"),
        (["--scale", "smoke", "--data", "/nowhere"], "--data is for --suite toronto"),
    ],
)
def test_bad_options_say_what_to_do(args, message, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        run([*args, "--out", str(tmp_path / "x")], capsys)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and message in err
