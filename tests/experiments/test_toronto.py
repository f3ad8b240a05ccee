"""`anmrehab reproduce toronto` at smoke scale; Toronto run specs, records and paper values."""

import json

import numpy as np
import pandas as pd
import pytest

from anmrehab.cli import main
from anmrehab.experiments.framework.chain import execute
from anmrehab.experiments.framework.history import stage_history
from anmrehab.experiments.paper import paper_values
from anmrehab.experiments.scales import SCALES
from anmrehab.experiments.toronto.data import load_or_synthesize, prepare
from anmrehab.experiments.toronto.reproduce import plan


def run(argv, capsys):
    try:
        main(argv)
        code = 0
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    root = tmp_path_factory.mktemp("trsp")
    from anmrehab.data.trsp.synth import write_synthetic

    write_synthetic(root, seed=0, profile="tiny")
    return root


@pytest.fixture(scope="module")
def data(tiny):
    ds, info = load_or_synthesize(tiny)
    return prepare(ds, info)


def test_smoke_writes_every_table_labelled_synthetic(tiny, tmp_path, capsys):
    out = tmp_path / "t"
    args = ["reproduce", "toronto", "--scale", "smoke", "--seeds", "1", "--workers", "1",
            "--trsp", str(tiny), "--out", str(out)]  # fmt: skip
    code, stdout, err = run(args, capsys)
    assert code == 0, err
    assert "report.md" in stdout and "SYNTHETIC DATA" in err
    ids = [f"table{i}" for i in (*range(12, 21), 22, 23, 24, 25)]
    ids += ["toronto_bounds", "toronto_stage_inputs", "toronto_nearest"]
    for tid in ids:
        for suffix in (".csv", "_seeds.csv", ".md"):
            assert (out / f"{tid}{suffix}").is_file(), tid + suffix
        assert (out / f"{tid}.csv").read_text().startswith("# SYNTHETIC DATA")
        assert (out / f"{tid}.md").read_text().startswith("**SYNTHETIC DATA")
    t12 = pd.read_csv(out / "table12.csv", comment="#")
    assert {"first", "after", "rate", "paper_first", "paper_after", "best_constant"} <= set(t12)
    t24 = pd.read_csv(out / "table24.csv", comment="#")
    assert {"carry_over_2", "carry_over_3", "direct_same_cycles", "wins_vs_same_cycles",
            "cycles", "wall_time_s"} <= set(t24)  # fmt: skip
    assert set(t24["method"]) == {"adaptive", "progressive"}
    md = (out / "report.md").read_text()
    assert md.startswith("# SYNTHETIC DATA") and "(paper)" in md and "carry-over" in md
    html = (out / "report.html").read_text()
    pngs = sorted(p.name for p in out.glob("*.png"))
    tasks = ("Fwr_Bck_L", "Fwr_Bck_R", "Sd2Sd_Bck_L", "Sd2Sd_Bck_R")
    figs = {f"fig12_{t}.png" for t in tasks} | {f"fig13_{t}.png" for t in tasks}
    assert figs <= set(pngs) and len(pngs) == 12  # the dendrograms, heat maps and 4 more
    assert all(f'src="{p}"' in html for p in pngs)
    # Table 20 (P04 against the healthy participants) holds ours beside the paper's
    t20 = pd.read_csv(out / "table20.csv", comment="#")
    assert {"healthy", "Fwr_Bck_L", "paper_Fwr_Bck_L", "Fwr_Bck_L_m"} <= set(t20)
    assert t20.set_index("healthy").loc["H10", "paper_Fwr_Bck_L"] == 0.8
    assert t20["Fwr_Bck_L"].notna().sum() == 4  # the tiny cohort: H01–H04
    verdicts = json.loads((out / "report_verdict.json").read_text())
    assert "table20" in {t["id"] for t in verdicts["tables"]}
    man = json.loads((out / "manifest.json").read_text())
    assert man["command"] == "anmrehab reproduce toronto" and man["synthetic"] is True
    assert man["settings"]["dataset"] == "toronto" and man["status"] == "done"
    # the same command again resumes (nothing to run); other settings are refused
    code, stdout, _ = run(args, capsys)
    assert code == 0 and "0 run now" in stdout
    code, _, err = run([*args[:5], "2", *args[6:]], capsys)
    last = err.strip().splitlines()[-1]  # after the SYNTHETIC DATA line
    assert code == 2 and last.startswith("anmrehab: error:") and "other settings" in last


def test_bad_scale_is_one_line(capsys, tmp_path):
    code, _, err = run(["reproduce", "toronto", "--scale", "papr", "--out", str(tmp_path)],
                       capsys)  # fmt: skip
    assert code == 2 and "did you mean 'paper'" in err


def test_specs_are_pure_and_paired(data):
    sc = SCALES.get_scale("toronto", "smoke")
    p = plan(sc, 1, "unused", data)
    by_key = {s.key: s for s in p.specs}
    task = "Fwr_Bck_L"
    c, (rep, members) = next(iter(data.tasks[task].members().items()))
    chain = by_key[f"{task}.c{c}-{rep}"]
    a, b = execute(chain), execute(chain)
    assert a["stages"] == b["stages"]  # the same spec gives the same record
    assert len(a["stages"]) == 1 + len(members)
    assert all(st["carry_over"] is not None for st in a["stages"][1:])
    # the long direct run shares the representative's stream: its first cycles are the
    # adaptive run's, bit for bit
    direct = execute(by_key[f"{task}.{rep}-direct"])
    n = sc.adaptive_cycles
    assert np.array_equal(stage_history(direct["stages"][0])[:n],
                          stage_history(a["stages"][0]))  # fmt: skip
    prog = execute(by_key[f"{task}.{rep}-progressive-previous_output-until"])
    assert [st["after"] for st in prog["stages"]] == [None, 0, 1]
    assert prog["stages"][0]["carry_over"] is None
    assert all(st["carry_over"] is not None for st in prog["stages"][1:])
    assert {st["stopped"] for st in prog["stages"]} <= {"no_improvement", "max_cycles"}
    assert json.loads(json.dumps(prog)) == prog  # JSON-ready


def test_paper_values_of_the_toronto_tables():
    tables = paper_values()["tables"]
    counts = {
        n: len(tables[n]["records"])
        for n in ("12", "13", "14", "15", "16", "17", "18", "19", "22", "23", "24", "25")
    }
    assert counts == {"12": 3, "13": 7, "14": 3, "15": 6, "16": 3, "17": 7, "18": 4, "19": 5,
                      "22": 6, "23": 6, "24": 6, "25": 6}  # fmt: skip
    for n, t in tables.items():
        if t["dataset"] != "toronto" or n == "20":  # Table 20 holds distances: its own test
            continue
        for r in t["records"]:
            assert set(r) == set(t["keys"]) | set(t["values"])
            first = r.get("first", r.get("without_tl_1"))
            after = r.get("after", r.get("with_tl_1"))
            pct = r.get("improvement_rate_pct", r.get("improvement_rate_1_pct"))
            assert (first - after) / first * 100 == pytest.approx(pct, abs=0.35), (n, r)
    h5 = next(r for r in tables["13"]["records"] if r["subject"] == "H01")
    assert (h5["without_tl_1"], h5["with_tl_1"], h5["representative"]) == (91.0, 20.2, "H05")
    assert tables["24"]["records"][0] == {"cluster": 1, "representative": "H05",
                                          "method": "adaptive", "first": 73.3, "after": 7.1,
                                          "improvement_rate_pct": 90.3}  # fmt: skip
