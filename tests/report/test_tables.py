"""Rendering tables: ours median [q25–q75] beside the paper's; exact CSV."""

import io

import numpy as np
import pandas as pd

from anmrehab.report.tables import (
    Column,
    Table,
    display_frame,
    format_cell,
    minus_signs,
    to_csv,
    to_markdown,
)


def table():
    summ = pd.DataFrame(
        {
            "name": ["a", "b"],
            "m": [1.5, 2.0],
            "m_q25": [1.0, 2.0],
            "m_q75": [2.25, 2.0],
            "paper_m": [3.0, np.nan],
            "ok": [True, False],
        }
    )
    return Table(
        "t",
        "Title",
        ["name"],
        ["movement"],
        summ,
        summ[["name", "m"]],
        [
            Column("DTW", "m", "paper_m", paper_header="DTW at 600"),
            Column("flag", "ok", spread=False, fmt=""),
        ],
        notes=["a note"],
    )


def test_display_frame():
    df = display_frame(table())
    assert list(df.columns) == ["movement", "DTW", "DTW at 600 (paper)", "flag"]
    assert df.iloc[0].tolist() == ["a", "1.50 [1.00–2.25]", "3.00", "yes"]
    # no spread when q25 = q75 = median; a missing value is a dash
    assert df.iloc[1].tolist() == ["b", "2.00", "—", "no"]


def test_format_cell():
    assert format_cell(-1.234, ".1f") == "−1.2"
    assert format_cell(float("nan")) == "" and format_cell(None) == ""
    assert format_cell(float("-inf")) == "−inf"
    assert format_cell(12.5, ".1f", " %") == "12.5 %"


def test_markdown():
    md = to_markdown(table())
    assert md.startswith("### Title")
    lines = md.splitlines()
    head, rule = lines[2], lines[3]
    assert [c.strip() for c in head.strip("|").split("|")] == [
        "movement", "DTW", "DTW at 600 (paper)", "flag"
    ]  # fmt: skip
    # keys left, values right; the columns padded to one width
    assert rule.startswith("|:--") and rule.count("--:|") == 3 and len(rule) == len(head)
    assert "- a note" in md and "More columns" not in md  # no detail columns here


def test_csv_round_trips_floats_exactly():
    df = pd.DataFrame({"x": [0.1 + 0.2, 1 / 3, 1e-17]})
    back = pd.read_csv(io.StringIO(to_csv(df)))
    assert back["x"].tolist() == df["x"].tolist()


def test_minus_signs_in_sentences():
    text = "a rank correlation of -0.37 (range 1–-2); 4-DOF, H01-H10, --seeds 2"
    want = "a rank correlation of −0.37 (range 1–−2); 4-DOF, H01-H10, --seeds 2"
    assert minus_signs(text) == want
