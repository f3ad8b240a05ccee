"""A report page: headline and detail tables, DTWs with their ratio and cm a point, the
verdict at the top, figures beside their tables, unique ids, and the header's wall time."""

import json
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from anmrehab.report.document import Report, css_size, plural, seeds_phrase, write_report
from anmrehab.report.figures import DPI, ScatterFigure, ScatterSeries
from anmrehab.report.html import render_html
from anmrehab.report.markdown import render_markdown, slug
from anmrehab.report.tables import Column, Table, display_cells, display_frame, to_markdown
from anmrehab.report.verdict import Check, Verdict


def table(**kw) -> Table:
    summ = pd.DataFrame(
        {
            "k": ["a", "b"],
            "d": [30.0, 5.0],
            "d_q25": [25.0, 4.0],
            "d_q75": [35.0, 6.0],
            "bc": [60.0, 10.0],
            "x": [1.0, 2.0],
            "paper_d": [3.0, 4.0],
        }
    )
    cols = [
        Column("DTW", "d", "paper_d", dtw=True, paper_detail=True),
        Column("best constant", "bc", spread=False, dtw=True),
        Column("extra", "x", detail=True),
    ]
    defaults = {"constant": "bc", "points": 50}
    return Table("t9", "Table 9: a test", ["k"], ["key"], summ, summ, cols, **{**defaults, **kw})


def test_a_dtw_shows_its_ratio_and_cm_a_point():
    _, rows = display_cells(table(), "headline")
    dtw, bc = rows[0][1], rows[0][2]
    # 30 against a best constant of 60: 0.50×; over 50 points: 60 cm a point
    assert (dtw.text, dtw.spread, dtw.extra) == (
        "30.00",
        "25.00–35.00",
        ("0.50× b.c.", "60.0 cm/pt"),
    )
    assert bc.extra == ("120.0 cm/pt",)  # the constant itself: no ratio
    assert display_frame(table()).iloc[0, 1] == "30.00 [25.00–35.00]"  # no extras there
    assert "| a | 30.00 [25.00–35.00] · 0.50× b.c. · 60.0 cm/pt |" in to_markdown(table())
    # without the table's points or constant, what cannot be computed is left out
    _, rows = display_cells(table(constant=None, points=None))
    assert rows[0][1].extra == ()


def test_headline_and_detail_split_the_columns():
    head, _ = display_cells(table(), "headline")
    detail, _ = display_cells(table(), "detail")
    assert [h.text for h in head] == ["key", "DTW", "best constant"]
    assert [h.text for h in detail] == ["key", "DTW (paper)", "extra"]  # keys repeat
    everything, _ = display_cells(table())
    assert len(everything) == 5
    html = render_html([_section(table())], {}, title="T", header=[], reading=[])
    assert "<details class='more'>" in html and "More columns: DTW (paper), extra" in html
    assert html.count('<table class="t headline"') == 1 and "href='t9.csv'" in html


def test_marks_are_bold_and_missing_is_a_dash():
    t = table(marks=frozenset({(1, "d")}))
    t.summary.loc[0, "x"] = np.nan
    _, rows = display_cells(t)
    assert rows[1][1].bold and not rows[0][1].bold
    assert rows[0][-1].text == "—"
    assert "| **5.00 [4.00–6.00] · 0.50× b.c. · 10.0 cm/pt** |" in to_markdown(t)


def _section(*tables, figures=(), name="s"):
    return SimpleNamespace(
        name=name, title="Section", description="", tables=list(tables),
        figures=list(figures), discussion=[],
    )  # fmt: skip


SCAT = ScatterFigure("t9_scatter", "scatter", [ScatterSeries("k", np.arange(3.0), np.arange(3.0))],
                     "x", "y", table="t9")  # fmt: skip
LOOSE = ScatterFigure("loose", "loose", [ScatterSeries("k", np.arange(3.0), np.arange(3.0))],
                      "x", "y")  # fmt: skip


def test_the_page_has_a_viewport_contents_verdict_and_figures_beside_tables():
    t = table(
        verdict=Verdict("rates", (Check(True, "inside"), Check(False, "ranks differ"))),
        standing=["beats the flat line"],
    )
    other = Table("t10", "Other", ["k"], ["key"], t.summary, t.summary, [Column("x", "x")])
    html = render_html(
        [_section(t, other, figures=[LOOSE, SCAT])], {}, title="T", header=[], reading=["r"],
        verdict_note="How.", figure_sizes={"t9_scatter": (600, 400)},
    )  # fmt: skip
    assert "<meta name='viewport' content='width=device-width, initial-scale=1'>" in html
    assert "href='#verdict'" in html and "href='#sec-s'" in html and "href='#t9'" in html
    assert "<span class='badge st-partly'>partly</span>" in html
    assert "<li class='pass'>inside</li>" in html and "<li class='fail'>ranks differ</li>" in html
    assert "beats the flat line" in html.split("id='standing'")[1]
    # the figure of t9 comes right after t9's block, before t10; the loose one at the end
    at = html.index
    assert at("id='t9'") < at("fig-t9_scatter") < at("id='t10'") < at("fig-loose")
    assert "width='600' height='400'" in html
    md = render_markdown([_section(t, other, figures=[LOOSE, SCAT])], {}, title="T", header=[],
                         reading=["r"], verdict_note="How.")  # fmt: skip
    assert (
        "## Verdict" in md and "| Table 9 | rates | **partly** | ✓ inside<br>✗ ranks differ |" in md
    )
    assert md.index("](t9_scatter.png)") < md.index("### Other") < md.index("](loose.png)")
    assert f"- [Table 9: a test](#{slug('Table 9: a test')})" in md


def test_ids_are_unique_or_the_page_is_refused():
    a, b = table(), table()
    with pytest.raises(ValueError, match="t9"):
        render_html([_section(a), _section(b, name="s2")], {}, title="T", header=[], reading=[])
    # a section named like a table is no clash: sections are sec-<name>
    render_html([_section(a, name="t9")], {}, title="T", header=[], reading=[])


def test_undecided_and_statuses():
    assert Verdict("m").status == "undecided"
    assert Verdict("m", (Check(None, "?"),)).status == "undecided"
    assert Verdict("m", (Check(None, "?"), Check(True, "y"))).status == "reproduces"
    assert Verdict("m", (Check(False, "n"),)).status == "does not reproduce"


def test_the_report_writes_its_verdict_and_takes_the_finished_manifest(tmp_path):
    t = table(verdict=Verdict("rates", (Check(True, "inside"),)), standing=["ahead"])
    man = {"settings": {"seeds": [0, 1], "scale": {"name": "smoke"}}, "wall_time_s": 1.0}
    finished = {**man, "wall_time_s": 99.0, "status": "done"}
    style = Report("R", header=lambda m: [f"- wall {m['wall_time_s']}"], stem="rep")
    write_report(tmp_path, [_section(t, figures=[SCAT])], man, style, finish=lambda: finished)
    assert "<li>wall 99.0</li>" in (tmp_path / "rep.html").read_text()
    v = json.loads((tmp_path / "rep_verdict.json").read_text())
    assert v["page"] == "rep.html" and v["scale"] == "smoke" and v["seeds"] == [0, 1]
    assert v["tables"] == [
        {"id": "t9", "title": "Table 9: a test", "standing": ["ahead"], "status": "reproduces",
         "measure": "rates", "checks": [{"passed": True, "text": "inside"}]}
    ]  # fmt: skip
    # the figure is shown at its own size: pixels × 96 / dpi
    w, h = css_size(tmp_path / "t9_scatter.png")
    assert f"width='{w}' height='{h}'" in (tmp_path / "rep.html").read_text()
    assert 560 <= w <= 620  # 6.2 in at 96 CSS px an inch (trimmed by bbox_inches="tight")
    from PIL import Image

    with Image.open(tmp_path / "t9_scatter.png") as im:
        assert round(im.info["dpi"][0]) == DPI


def test_plurals():
    assert plural(1, "seed") == "1 seed" and plural(3, "seed") == "3 seeds"
    assert seeds_phrase([0]) == "1 seed (0)" and seeds_phrase([0, 1]) == "2 seeds (0, 1)"
