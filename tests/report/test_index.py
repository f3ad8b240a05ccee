"""results/index.html: every report and plan linked, with its verdict; made from the files."""

import json
import re
from pathlib import Path

from anmrehab.plan.views.html import PLOTLY_FILE, plotly_bundle, write_missing_bundles
from anmrehab.report.index import find_entries, index_page, write_index

RESULTS = Path(__file__).parents[2] / "results"


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")


def _tree(root: Path) -> Path:
    settings = {"scale": {"name": "quick"}, "seeds": [0, 1], "anmrehab_version": "9"}
    man = {"command": "anmrehab reproduce world", "status": "done", "settings": settings,
           "finished": "2026-01-02T03:04"}  # fmt: skip
    _write(root / "world" / "manifest.json", json.dumps(man))
    _write(root / "world" / "report.html", "<html></html>")
    _write(root / "world" / "report.md", "# Artificial World\n")
    verdict = {
        "title": "Artificial World", "tables": [
            {"id": "table3", "title": "Table 3: perpetual", "status": "partly", "measure": "rates",
             "standing": ["beats the flat line"]},
            {"id": "table4", "title": "Table 4: adaptive", "status": "reproduces", "standing": []},
        ],
    }  # fmt: skip
    _write(root / "world" / "report_verdict.json", json.dumps(verdict))
    tor = {**man, "command": "anmrehab compare", "synthetic": True,
           "settings": {**man["settings"], "suite": "toronto"}}  # fmt: skip
    _write(root / "compare" / "toronto" / "manifest.json", json.dumps(tor))
    _write(root / "compare" / "toronto" / "compare.md", "# SYNTHETIC DATA — Baselines\n")
    plan = {"patient": "P04", "movement": "Fwr_Bck", "side": "L", "synthetic": True,
            "match": {"healthy": "H02", "metric": "euclidean"},
            "stages": [{"accepted": True}, {"accepted": False}]}  # fmt: skip
    _write(root / "plan_P04" / "plan.json", json.dumps(plan))
    _write(root / "plan_P04" / "plan.md", "# plan\n")
    _write(root / "notes.md", "# Does it learn?\n\n**Yes: it does.**\n\n| a |\n|---|\n")
    _write(root / "notes.html", "<html></html>")
    # a run folder's files are no report; a folder without a manifest is none either
    _write(root / "world" / "runs" / "x" / "report.html", "")
    _write(root / "loose" / "report.html", "")
    return root


def test_entries_in_order_with_their_links_and_verdicts(tmp_path):
    root = _tree(tmp_path)
    entries = find_entries(root)
    assert [(e.kind, e.folder) for e in entries] == [
        ("report", "world"),
        ("report", "compare/toronto"),
        ("plan", "plan_P04"),
        ("note", ""),
    ]
    world, comp, plan, note = entries
    assert world.title == "Artificial World" and not world.synthetic
    assert world.links == [("page", "world/report.html"), ("Markdown", "world/report.md"),
                           ("manifest", "world/manifest.json")]  # fmt: skip
    assert [t["status"] for t in world.tables] == ["partly", "reproduces"]
    assert world.tables[0]["href"] == "world/report.html#table3"
    assert world.standing == [("Table 3", ["beats the flat line"])]
    assert "made with `anmrehab reproduce world --scale quick --seeds 2 --out world`" in world.meta
    # the comparison has only its Markdown, no verdict file: it says so
    assert comp.synthetic and comp.title == "Baselines" and comp.links[0][1].endswith(".md")
    assert "No verdict recorded" in comp.note
    assert plan.synthetic and "2 stages, 1 passed the limit checks, 1 refused" in plan.meta[0]
    assert note.links == [("page", "notes.html"), ("Markdown", "notes.md")]
    assert note.title == "Does it learn?" and note.meta == ["**Yes: it does.**"]


def test_the_page_links_only_files_that_exist_and_is_the_same_each_time(tmp_path):
    root = _tree(tmp_path)
    page = write_index(root).read_text()
    assert page == index_page(root)  # made from the files alone
    hrefs = set(re.findall(r'href="([^"]+)"', page))
    assert hrefs and all((root / h.split("#")[0]).is_file() for h in hrefs)
    assert "Verdict on 2 of the paper&#39;s tables: 1 reproduces, 1 partly." in page
    assert '<span class="synthetic">SYNTHETIC DATA</span>' in page
    assert "runs/" not in page and "loose" not in page
    assert '<meta name="viewport"' in page and "<strong>Yes: it does.</strong>" in page
    assert 'id="provenance"' in page and "write_results_index.py" in page


def test_the_committed_index_is_up_to_date():
    """results/index.html is what scripts/write_results_index.py writes from results/."""
    page = (RESULTS / "index.html").read_text(encoding="utf-8")
    assert page == index_page(RESULTS), "run: python scripts/write_results_index.py"
    for href in re.findall(r'href="([^"]+)"', page):
        assert (RESULTS / href.split("#")[0]).is_file(), href


def test_missing_plotly_bundles_are_written_beside_plan_pages(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "plan.html").write_text("<html></html>")
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "plan.html").write_text("<html></html>")
    (tmp_path / "b" / PLOTLY_FILE).write_text("kept")
    assert write_missing_bundles(tmp_path) == [tmp_path / "a" / PLOTLY_FILE]
    assert (tmp_path / "a" / PLOTLY_FILE).read_text() == plotly_bundle()
    assert (tmp_path / "b" / PLOTLY_FILE).read_text() == "kept"
    assert write_missing_bundles(tmp_path) == []
