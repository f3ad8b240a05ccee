"""A report page: headline and detail tables, DTWs with their ratio and cm a point, the
verdict at the top, figures beside their tables, unique ids, and the header's wall time."""

import json
from html import unescape
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from anmrehab.report.document import (
    Report,
    css_size,
    plural,
    render_html,
    render_markdown,
    seeds_phrase,
    write_report,
)
from anmrehab.report.figures import DPI, ScatterFigure, ScatterSeries
from anmrehab.report.page import github_slug, report_page
from anmrehab.report.tables import Column, Table, display_cells, display_frame, to_markdown
from anmrehab.report.verdict import Check, Verdict


def page_html(sections, manifest, **kw) -> str:
    return render_html(report_page(sections, manifest, **kw))


def page_md(sections, manifest, **kw) -> str:
    return render_markdown(report_page(sections, manifest, **kw))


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


def test_a_dtw_leads_with_its_ratio_or_cm_a_point_and_names_its_units():
    head, rows = display_cells(table(), "headline")
    dtw, bc = rows[0][1], rows[0][2]
    # 30 against a best constant of 60: 0.50×, its IQR 25–35 as 0.42–0.58; the raw DTW beside
    assert (dtw.text, dtw.spread, dtw.extra) == ("0.50×", "0.42–0.58", ("30.00 m",))
    # the best constant itself: 60 over 50 points is 120 cm a point
    assert (bc.text, bc.extra) == ("120.0", ("60.00 m",))
    assert [h.text for h in head] == ["key", "DTW (× b.c.; raw m)", "best constant (cm/pt; raw m)"]
    assert display_frame(table()).iloc[0, 1] == "0.50× [0.42–0.58]"  # no extras there
    assert "0.50× [0.42–0.58] · 30.00 m" in to_markdown(table())
    # without the table's constant: cm a point; without its points either: the raw DTW in m
    _, rows = display_cells(table(constant=None))
    assert (rows[0][1].text, rows[0][1].spread) == ("60.0", "50.0–70.0")
    head, rows = display_cells(table(constant=None, points=None))
    assert (rows[0][1].text, rows[0][1].extra) == ("30.00", ()) and head[1].text == "DTW (m)"


def test_headline_and_detail_split_the_columns():
    head, _ = display_cells(table(), "headline")
    detail, _ = display_cells(table(), "detail")
    assert [h.text.split(" (")[0] for h in head] == ["key", "DTW", "best constant"]
    assert [h.text for h in detail] == ["key", "DTW (paper)", "extra"]  # keys repeat
    everything, _ = display_cells(table())
    assert len(everything) == 5
    html = page_html([_section(table())], {}, title="T", header=[], reading=[])
    assert '<details class="more">' in html and "More columns: DTW (paper), extra" in html
    assert html.count('<table class="t headline"') == 1 and 'href="t9.csv"' in html
    md = to_markdown(table())  # the Markdown too: a headline table, then the other columns
    assert md.index("| key") < md.index("More columns:") < md.index("DTW (paper)")


def test_marks_are_bold_and_missing_is_a_dash():
    t = table(marks=frozenset({(1, "d")}))
    t.summary.loc[0, "x"] = np.nan
    _, rows = display_cells(t)
    assert rows[1][1].bold and not rows[0][1].bold
    assert rows[0][-1].text == "—"
    assert "**0.50× [0.40–0.60] · 5.00 m**" in to_markdown(t)


def _section(*tables, figures=(), name="s"):
    return SimpleNamespace(
        name=name, title="Section", description="", tables=list(tables),
        figures=list(figures), discussion=[],
    )  # fmt: skip


SCAT = ScatterFigure("t9_scatter", "scatter", [ScatterSeries("k", np.arange(3.0), np.arange(3.0))],
                     "x", "y", table="t9")  # fmt: skip
LOOSE = ScatterFigure("loose", "loose", [ScatterSeries("k", np.arange(3.0), np.arange(3.0))],
                      "x", "y")  # fmt: skip


def test_the_page_answers_first_then_contents_and_figures_beside_tables():
    t = table(
        verdict=Verdict("rates", (Check(True, "inside"), Check(False, "ranks differ"))),
        standing=["beats the flat line"],
    )
    other = Table("t10", "Other", ["k"], ["key"], t.summary, t.summary, [Column("x", "x")])
    secs = [_section(t, other, figures=[LOOSE, SCAT])]
    man = {"settings": {"seeds": [0, 1], "scale": {"name": "smoke"}}}
    html = page_html(
        secs, man, title="T", header=["- made so"], reading=["r"], verdict_note="How.",
        rule="The rule.", figure_sizes={"t9_scatter": (600, 400)}, index_href="../index.html",
    )  # fmt: skip
    assert '<meta name="viewport" content="width=device-width, initial-scale=1">' in html
    at = html.index
    # the answer first: the title, the lead, the verdict (a badge per table), the baselines,
    # what each verdict rests on with the rule; then the contents; how it was made at the end
    assert at('id="back-to-index"') < at("<h1>") < at('id="verdict"') < at('id="standing"')
    assert at('id="standing"') < at('id="checks"') < at("The rule.") < at('id="contents"')
    assert at('id="contents"') < at('id="reading"') < at('id="t9"') < at('id="runs"')
    assert "Of the paper's 1 table compared here: 1 partly." in unescape(html)
    assert '<span class="badge st-partly">partly</span>' in html
    assert '<li class="pass">inside</li>' in html and '<li class="fail">ranks differ</li>' in html
    assert "beats the flat line" in html.split('id="standing"')[1]
    assert 'href="#verdict"' in html and 'href="#sec-s"' in html and 'href="#t9"' in html
    # the figure of t9 comes right after t9's block, before t10; the loose one at the end
    assert at('id="t9"') < at("fig-t9_scatter") < at('id="t10"') < at("fig-loose")
    assert 'width="600" height="400"' in html
    md = page_md(secs, man, title="T", header=["- made so"], reading=["r"], verdict_note="How.",
                 rule="The rule.", index_href="../index.html")  # fmt: skip
    assert md.index("[← All results](../index.html)") < md.index("## Verdict")
    assert "| [Table 9](#table-9-a-test) | **partly**" in md
    assert "✓ inside<br>✗ ranks differ" in md
    assert md.index("](t9_scatter.png)") < md.index("### Other") < md.index("](loose.png)")
    assert f"- [Table 9: a test](#{github_slug('Table 9: a test')})" in md


def test_anchors_are_the_ones_a_code_host_makes():
    assert github_slug("Table 3: perpetual learning, improvement rate and R² (runs)") == (
        "table-3-perpetual-learning-improvement-rate-and-r-runs"
    )
    assert github_slug("Table 7: from two DOF to one (4 → T → P → S)") == (
        "table-7-from-two-dof-to-one-4--t--p--s"
    )
    assert github_slug("Side-lift × 1−DOF_x") == "side-lift--1dof_x"


def test_ids_are_unique_or_the_page_is_refused():
    a, b = table(), table()
    with pytest.raises(ValueError, match="t9"):
        report_page([_section(a), _section(b, name="s2")], {}, title="T", header=[], reading=[])
    # a section named like a table is no clash: sections are sec-<name>
    report_page([_section(a, name="t9")], {}, title="T", header=[], reading=[])


def test_a_verdict_claims_no_more_than_its_checks():
    yes, no, unsure = Check(True, "y"), Check(False, "n"), Check(None, "?")
    assert Verdict("m").status == "undecided"
    assert Verdict("m", (unsure,)).status == "undecided"
    assert Verdict("m", (yes,)).status == "reproduces"
    assert Verdict("m", (yes, yes)).status == "reproduces"
    assert Verdict("m", (unsure, yes)).status == "undecided"  # a check that could not decide
    assert Verdict("m", (no,)).status == "does not reproduce"
    assert Verdict("m", (no, unsure)).status == "does not reproduce"
    assert Verdict("m", (yes, no, unsure)).status == "partly"


def test_the_report_writes_its_verdict_and_takes_the_finished_manifest(tmp_path):
    t = table(verdict=Verdict("rates", (Check(True, "inside"),)), standing=["ahead"])
    man = {"settings": {"seeds": [0, 1], "scale": {"name": "smoke"}}, "wall_time_s": 1.0}
    finished = {**man, "wall_time_s": 99.0, "status": "done"}
    style = Report("R", header=lambda m: [f"- wall {m['wall_time_s']}"], stem="rep")
    write_report(tmp_path, [_section(t, figures=[SCAT])], man, style, finish=lambda: finished)
    html = (tmp_path / "rep.html").read_text()
    assert "<li>wall 99.0</li>" in html
    v = json.loads((tmp_path / "rep_verdict.json").read_text())
    assert v["page"] == "rep.html" and v["scale"] == "smoke" and v["seeds"] == [0, 1]
    assert v["provenance"] is None  # this manifest records none
    assert v["tables"] == [
        {"id": "t9", "title": "Table 9: a test", "standing": ["ahead"], "status": "reproduces",
         "measure": "rates", "checks": [{"passed": True, "text": "inside"}]}
    ]  # fmt: skip
    # the figure is shown at its own size: pixels × 96 / dpi
    w, h = css_size(tmp_path / "t9_scatter.png")
    assert f'width="{w}" height="{h}"' in html
    assert 560 <= w <= 620  # 6.2 in at 96 CSS px an inch (trimmed by bbox_inches="tight")
    from PIL import Image

    with Image.open(tmp_path / "t9_scatter.png") as im:
        assert round(im.info["dpi"][0]) == DPI


def test_plurals():
    assert plural(1, "seed") == "1 seed" and plural(3, "seed") == "3 seeds"
    assert seeds_phrase([0]) == "1 seed (0)" and seeds_phrase([0, 1]) == "2 seeds (0, 1)"
