"""paper_values.json: the paper's numbers, spot-checked by hand against paper.txt."""

import pytest

from anmrehab.experiments.paper import paper_frame, paper_values
from anmrehab.experiments.world import movements as world

SH, SW, SD, UP = "shrug", "swing", "side-lift", "up-lift"


def cell(table, **keys):
    recs = [
        r
        for r in paper_values()["tables"][table]["records"]
        if all(r[k] == v for k, v in keys.items())
    ]
    assert len(recs) == 1, (table, keys, recs)
    return recs[0]


def test_record_counts_and_shape():
    tables = paper_values()["tables"]
    counts = {n: len(t["records"]) for n, t in tables.items() if t["dataset"] == "world"}
    assert counts == {
        "3": 15,
        "4": 4,
        "5": 14,
        "6": 40,
        "7": 24,
        "8": 14,
        "9": 12,
        "10": 30,
        "11": 12,
    }
    for t in tables.values():
        assert {"title", "section", "dataset", "keys", "values", "records"} <= set(t)
        for r in t["records"]:
            assert set(r) == set(t["keys"]) | set(t["values"])
            for k in t["keys"]:
                if t["dataset"] == "world" and k in ("target", "from", "to"):
                    assert r[k] in world.combos()


@pytest.mark.parametrize(
    ("table", "keys", "field", "value"),
    [
        ("3", {"target": f"{SH}+{SD}"}, "r2", -17.08),
        ("3", {"target": f"{SH}+{SW}+{UP}"}, "improvement_rate_pct", 87.1),
        ("3", {"target": UP}, "dtw_600", 2.9),
        ("4", {"from": world.ALL4, "to": f"{SH}+{SD}+{UP}"}, "first", 28.6),
        ("5", {"from": world.ALL4, "to": f"{SW}+{SD}"}, "after", 5.4),
        ("6", {"from": f"{SH}+{SD}+{UP}", "to": UP}, "after", 12.4),
        ("6", {"from": f"{SH}+{SW}+{SD}", "to": f"{SD}+{UP}"}, "after", 3.1),
        ("7", {"from": f"{SD}+{UP}", "to": SH}, "after", 10.7),
        ("7", {"from": f"{SW}+{UP}", "to": SH}, "after", 0.9),
        ("8", {"target": f"{SW}+{SD}+{UP}"}, "with_tl_1", 2.2),
        ("8", {"target": SD}, "improvement_rate_1_pct", -69.9),
        ("8", {"target": f"{SW}+{SD}"}, "improvement_rate_800_pct", 48.5),
        ("9", {"from": SH, "to": SW}, "first_cycle_dtw", 5.0),
        ("9", {"from": UP, "to": SD}, "first_cycle_dtw", 10.5),
        ("10", {"from": f"{SW}+{SD}", "to": f"{SW}+{UP}"}, "first_cycle_dtw", 19.0),
        ("10", {"from": f"{SD}+{UP}", "to": f"{SH}+{UP}"}, "first_cycle_dtw", 7.9),
        ("11", {"from": f"{SW}+{SD}+{UP}", "to": f"{SH}+{SW}+{UP}"}, "first_cycle_dtw", 5.5),
        ("11", {"from": f"{SH}+{SW}+{SD}", "to": f"{SW}+{SD}+{UP}"}, "first_cycle_dtw", 18.6),
    ],
)
def test_spot_checked_cells(table, keys, field, value):
    assert cell(table, **keys)[field] == value


def test_internal_consistency_catches_typos():
    # Table 8's rates follow from its DTWs (Eq. 4), to the paper's rounding.
    for r in paper_values()["tables"]["8"]["records"]:
        rate1 = (r["without_tl_1"] - r["with_tl_1"]) / r["without_tl_1"] * 100
        rate800 = (r["without_tl_800"] - r["with_tl_800"]) / r["without_tl_800"] * 100
        assert rate1 == pytest.approx(r["improvement_rate_1_pct"], abs=1.0), r["target"]
        assert rate800 == pytest.approx(r["improvement_rate_800_pct"], abs=2.5), r["target"]
    # Table 4's rates follow from First and After; its After is Table 5's triples.
    for r in paper_values()["tables"]["4"]["records"]:
        assert (r["first"] - r["after"]) / r["first"] * 100 == pytest.approx(
            r["improvement_rate_pct"], abs=0.3
        )
        assert cell("5", **{"from": world.ALL4, "to": r["to"]})["after"] == r["after"]
    # The paper's "without TL at cycle 800" equals its Table 3 "at cycle 600", row by row.
    t3 = {r["target"]: r["dtw_600"] for r in paper_values()["tables"]["3"]["records"]}
    for r in paper_values()["tables"]["8"]["records"]:
        assert r["without_tl_800"] == t3[r["target"]]


def test_paper_frame_prefixes_values():
    df = paper_frame("3")
    assert list(df.columns) == ["target", "paper_dtw_600", "paper_improvement_rate_pct", "paper_r2"]


def test_table20_as_printed_with_h2_blank_on_the_right():
    t = paper_values()["tables"]["20"]
    assert (t["dataset"], t["patient"], t["compensation"]) == ("toronto", "P04", "LnFwr")
    rows = {}
    for r in t["records"]:
        rows.setdefault(f"{r['movement']}_{r['side']}", {})[r["healthy"]] = r["difference"]
    assert {k: len(v) for k, v in rows.items()} == {
        "Fwr_Bck_L": 10, "Fwr_Bck_R": 9, "Sd2Sd_Bck_L": 10, "Sd2Sd_Bck_R": 9,
    }  # fmt: skip
    assert "H02" not in rows["Fwr_Bck_R"] and "H02" not in rows["Sd2Sd_Bck_R"]
    # each row as the text extraction runs it together (paper.txt, Table 20)
    printed = {
        "Fwr_Bck_L": "4.44.47.317.72.512.02.312.32.20.8",
        "Fwr_Bck_R": "3.79.332.25.113.01.38.15.811.2",
        "Sd2Sd_Bck_L": "9.11.79.20.36.816.73.68.55.65.0",
        "Sd2Sd_Bck_R": "10.84.25.712.64.24.610.713.914.4",
    }
    for task, text in printed.items():
        assert "".join(f"{v:.1f}" for _, v in sorted(rows[task].items())) == text, task
    # the text (§4.2.2): P4 is closest to h10, h7, h4, and h3 and h6 (a tie)
    nearest = {k: {h for h, v in r.items() if v == min(r.values())} for k, r in rows.items()}
    assert nearest == {
        "Fwr_Bck_L": {"H10"}, "Fwr_Bck_R": {"H07"}, "Sd2Sd_Bck_L": {"H04"},
        "Sd2Sd_Bck_R": {"H03", "H06"},
    }  # fmt: skip
    assert cell("20", movement="Fwr_Bck", side="R", healthy="H04")["difference"] == 32.2
    assert cell("20", movement="Sd2Sd_Bck", side="L", healthy="H06")["difference"] == 16.7
