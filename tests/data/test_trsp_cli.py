"""`anmrehab trsp ...`: exit codes, outputs, and the synthetic label on everything."""

import json

import pandas as pd
import pytest

from tests.helpers import run_cli


@pytest.fixture(scope="module")
def tiny(tiny_trsp):
    return tiny_trsp


def test_synth_then_info(tmp_path, capsys):
    code, out, _ = run_cli(["trsp", "synth", "--out", str(tmp_path), "--seed", "2",
                        "--profile", "tiny"], capsys)  # fmt: skip
    assert code == 0 and "SYNTHETIC DATA" in out
    code, out, err = run_cli(["trsp", "info", str(tmp_path)], capsys)
    assert code == 0
    assert "SYNTHETIC DATA" in out and "seed 2" in out
    assert "H02: Rch_Fwr_Bck_R, Rch_Sd2Sd_Bck_R" in out
    assert "warnings: none" in out
    code, _, err = run_cli(["trsp", "synth", "--out", str(tmp_path), "--profile", "tiny"], capsys)
    assert code == 2 and err.startswith("anmrehab: error:") and "--force" in err
    assert err.count("\n") == 1


def test_info_reports_warnings(tmp_path, capsys):
    trial = tmp_path / "data_new" / "H01" / "Rch_Fwr_Bck_L"
    trial.mkdir(parents=True)
    (trial / "Joint_Positions.csv").write_text("0,0,0\n" * 30)
    (trial / "Labels.csv").write_text("1\n")
    (tmp_path / "data_new" / "H01" / "Rch_Wave_L").mkdir()
    code, out, _ = run_cli(["trsp", "info", str(tmp_path)], capsys)
    assert code == 0
    assert "SYNTHETIC" not in out
    assert "not a multiple of 25" in out and "'Rch_Wave_L' is not a task name" in out


@pytest.mark.parametrize(
    "argv",
    [
        ["trsp", "info", "/no/such/folder"],
        ["trsp", "match", "{tiny}", "--movement", "Fwr", "--side", "L", "--out", "{out}"],
        ["trsp", "match", "{tiny}", "--movement", "Fwr_Bck", "--side", "X", "--out", "{out}"],
        ["trsp", "match", "{tiny}", "--movement", "Fwr_Bck", "--side", "L", "--side", "up",
         "--out", "{out}"],
        ["trsp", "cluster", "{tiny}", "--side", "left-ish", "--out", "{out}"],
        ["trsp", "match", "{tiny}", "--movement", "Fwr_Bck", "--side", "L", "--metric", "cos",
         "--out", "{out}"],
        ["trsp", "synth", "--out", "{out}", "--profile", "huge"],
        ["trsp", "synth", "--out", "{out}", "--seed", "-3"],
        ["trsp", "cluster", "{out}", "--out", "{out}"],
    ],
)  # fmt: skip
def test_bad_input_is_one_line_exit_2(argv, tiny, tmp_path, capsys):
    argv = [a.format(tiny=tiny, out=tmp_path / "o") for a in argv]
    (tmp_path / "o").mkdir()
    code, _, err = run_cli(argv, capsys)
    assert code == 2
    assert err.startswith("anmrehab: error:") and err.count("\n") == 1


def test_cluster_outputs(tiny, tmp_path, capsys):
    out_dir = tmp_path / "out"
    code, out, _ = run_cli(["trsp", "cluster", str(tiny), "--out", str(out_dir)], capsys)
    assert code == 0 and "SYNTHETIC DATA" in out
    first = (out_dir / "clusters.csv").read_text().splitlines()[0]
    assert first.startswith("# SYNTHETIC DATA")
    table = pd.read_csv(out_dir / "clusters.csv", comment="#")
    assert set(table.columns) >= {"subject", "cluster", "is_representative"}
    assert len(list(out_dir.glob("dendrogram_*.png"))) == 4
    assert (out_dir / "clusters.md").read_text().startswith("**SYNTHETIC DATA")
    meta = json.loads((out_dir / "clusters.json").read_text())
    assert meta["synthetic"] is True and meta["synthetic_info"]["seed"] == 0


def test_match_outputs(tiny, tmp_path, capsys):
    out_dir = tmp_path / "out"
    argv = ["trsp", "match", str(tiny), "--movement", "sd2sd_bck", "--side", "L", "--out",
            str(out_dir)]  # fmt: skip
    code, out, _ = run_cli(argv, capsys)
    assert code == 0 and "SYNTHETIC DATA" in out
    csv = out_dir / "match_Sd2Sd_Bck_L_euclidean.csv"
    assert csv.read_text().startswith("# SYNTHETIC DATA")
    M = pd.read_csv(csv, comment="#", index_col=0)
    assert M.loc["P01"].isna().all() and (M.loc["P04"] > 0).all()  # NaN, never 0
    assert (out_dir / "heatmap_Sd2Sd_Bck_L_euclidean.png").is_file()
    assert (out_dir / "nearest_Sd2Sd_Bck_L_euclidean.csv").is_file()
    assert "never 0" in (out_dir / "match_Sd2Sd_Bck_L_euclidean.md").read_text()


def test_match_writes_all_four_matrices_by_default(tiny, tmp_path, capsys):
    out_dir = tmp_path / "all"
    code, out, _ = run_cli(["trsp", "match", str(tiny), "--out", str(out_dir)], capsys)
    assert code == 0
    tasks = ["Fwr_Bck_L", "Fwr_Bck_R", "Sd2Sd_Bck_L", "Sd2Sd_Bck_R"]
    for t in tasks:
        assert (out_dir / f"match_{t}_euclidean.csv").is_file(), t
        assert (out_dir / f"heatmap_{t}_euclidean.png").is_file(), t
        assert f"{t}: nearest healthy LnFwr movement" in out
    # --side narrows it to one arm, both movements
    code, out, _ = run_cli(
        ["trsp", "match", str(tiny), "--side", "r", "--out", str(tmp_path / "r")], capsys
    )
    assert code == 0
    assert sorted(p.name for p in (tmp_path / "r").glob("match_*.csv")) == [
        "match_Fwr_Bck_R_euclidean.csv",
        "match_Sd2Sd_Bck_R_euclidean.csv",
    ]


def test_info_lists_a_subject_with_no_readable_trial(tiny, tmp_path, capsys):
    import shutil

    root = tmp_path / "copy"
    shutil.copytree(tiny, root)
    for f in (root / "data_new" / "P04").glob("*/Joint_Positions.csv"):
        f.write_text("not,a,number\n")
    code, out, _ = run_cli(["trsp", "info", str(root)], capsys)
    assert code == 0
    assert "unusable" in out and "P04" in out.split("unusable", 1)[1].splitlines()[0]
