"""paper_values.json: the paper's numbers, spot-checked by hand against paper.txt."""

import pytest

from anmrehab.experiments import paper_values, world
from anmrehab.experiments.common import paper_frame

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
