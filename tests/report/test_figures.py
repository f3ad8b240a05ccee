"""Every figure kind draws a readable PNG; the HTML report links every figure."""

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from anmrehab.report.document import Report, render_markdown, write_report
from anmrehab.report.figures import (
    Band,
    BarFigure,
    BarSeries,
    CurveFigure,
    Grid,
    HeatmapFigure,
    Panel,
    ScatterFigure,
    ScatterSeries,
    draw,
)
from anmrehab.report.page import report_page
from anmrehab.report.tables import Column, Table

X = np.arange(1, 51)
CURVE = CurveFigure(
    "c",
    "curves",
    [
        Panel(
            "p",
            [Band("b", X, 10 / X, 8 / X, 12 / X)],
            hlines=[(3.0, "const")],
            vlines=[(25, "switch")],
        ),
        Panel("q", [Band("b", X, 5 / X, 4 / X, 6 / X)], muted=True),
    ],
)
BARS = BarFigure(
    "b",
    "bars",
    ["g1", "g2"],
    [BarSeries("s", np.ones(2), np.zeros(2), 2 * np.ones(2))],
    markers=[(np.array([1.5, 0.5]), "m")],
)
HEAT = HeatmapFigure(
    "h", "heat", [Grid("g", ["a", "b"], ["a", "b"], np.array([[np.nan, 1.0], [2.0, np.nan]]))]
)
SCAT = ScatterFigure(
    "s", "scatter", [ScatterSeries("k", np.arange(3.0), np.arange(3.0))], "x", "y", diagonal=True
)


@pytest.mark.parametrize("spec", [CURVE, BARS, HEAT, SCAT], ids=lambda s: type(s).__name__)
def test_draw_png(tmp_path, spec):
    path = draw(spec, tmp_path / f"{spec.id}.png")
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_draw_rejects_unknown():
    with pytest.raises(TypeError):
        draw(object(), "x.png")


def test_reports_gather_tables_and_figures(tmp_path):
    summ = pd.DataFrame({"k": ["a"], "m": [1.0], "paper_m": [2.0]})
    t = Table(
        "t1", "T1 <x>", ["k"], ["k"], summ, summ, [Column("m", "m", "paper_m")], findings=["found"]
    )
    sec = SimpleNamespace(
        name="s",
        title="Section",
        description="`code` and **bold**",
        tables=[t],
        figures=[SCAT],
        discussion=["why"],
    )
    man = {"settings": {"seeds": [0], "scale": {"name": "smoke"}}, "invocations": [{}]}
    style = Report("R", header=lambda m: [f"- seeds {m['settings']['seeds']}"], reading=["read"])
    written = write_report(tmp_path, [sec], man, style)
    names = {p.name for p in written}
    assert {"t1.csv", "t1_seeds.csv", "t1.md", "s.png", "report.md", "report.html"} <= names
    html = (tmp_path / "report.html").read_text()
    assert '<img src="s.png" width=' in html and "T1 &lt;x&gt;" in html
    assert "<code>code</code>" in html and "<strong>bold</strong>" in html
    assert 'class="num paper"' in html and "<li>seeds [0]</li>" in html

    def md(**kw):
        return render_markdown(report_page([sec], man, title="R", **kw))

    text = md(header=["- h"], reading=["read"])
    assert "![scatter](s.png)" in text and "- found" in text and "- why" in text
    assert text.startswith("# R\n\nscale **smoke** · 1 seed · [how these numbers were made]")
    assert "\n## Contents\n\n- [How to read the tables]" in text
    assert "\n## How to read the tables\n\n- read\n" in text
    assert text.endswith("## How these numbers were made\n\n- h\n")
    assert "How to read" not in md(header=[], reading=[])
    write_report(tmp_path / "np", [sec], man, style, figures=False)
    assert not list((tmp_path / "np").glob("*.png"))
    assert "<img" not in (tmp_path / "np" / "report.html").read_text()


def test_a_banner_flags_every_file(tmp_path):
    summ = pd.DataFrame({"k": ["a"], "m": [1.0]})
    t = Table("t1", "T1", ["k"], ["k"], summ, summ, [Column("m", "m")])
    sec = SimpleNamespace(
        name="s", title="S", description="", tables=[t], figures=[SCAT], discussion=[]
    )
    style = Report("Title", header=lambda m: [], banner=lambda m: "FAKE", stem="rep")
    write_report(tmp_path, [sec], {}, style, figures=False)
    assert (tmp_path / "t1.csv").read_text().startswith("# FAKE\nk,m\n")
    assert (tmp_path / "t1_seeds.csv").read_text().startswith("# FAKE\n")
    assert (tmp_path / "t1.md").read_text().startswith("**FAKE**\n\n### T1")
    assert (tmp_path / "rep.md").read_text().startswith("# SYNTHETIC DATA — Title\n\n**FAKE**")
    assert SCAT.title == "scatter"  # the sections given are not changed
