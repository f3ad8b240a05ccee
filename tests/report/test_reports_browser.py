"""Every report page in a real browser (headless Chromium, through :mod:`tests.browser`).

The reports of ``reproduce world``, ``reproduce toronto`` (on the tiny synthetic stand-in) and
``compare`` (both suites) at smoke scale, and the landing page over them, are opened at 1280 px.
Through the DOM, each must: load every image; use no element id twice; link only to anchors that
exist; show every header of its headline tables inside the visible width (the columns the
findings quote), without scrolling sideways; show its figures at their own size; keep a long
table's header row at the top of the window when scrolled halfway down it; and request nothing
from outside the machine. Each report must also answer first: its verdict (a badge per table)
and the ANM-against-baselines lines end inside the first 900 px; link back to the landing page
(a file that exists); name the units of every DTW column it shows; hold no temporary path (not
even the folder it was written to); and show only figures of 150 dpi or more. The screenshots are
saved for a person to look at (and copied to ``$ANMREHAB_SCREENSHOTS``, if set). Skips where
Chromium is missing, except in CI.
"""

import json
import os
import re
import shutil
from pathlib import Path

import pytest
from PIL import Image

from anmrehab.data.trsp.synth import write_synthetic
from anmrehab.experiments.compare import reproduce as compare
from anmrehab.experiments.toronto.data import load_or_synthesize, prepare
from anmrehab.experiments.toronto.reproduce import reproduce_toronto
from anmrehab.experiments.world import reproduce
from anmrehab.parallel import SerialExecutor
from anmrehab.report.document import fmt_seconds
from anmrehab.report.index import write_index
from anmrehab.report.page import github_slug
from tests.browser import LOCAL_SCHEMES, PAGE_CHECKS, load_page, require_chromium
from tests.report.paths import temporary_paths

PAGES = {
    "world": "world/report.html",
    "toronto": "toronto/report.html",
    "compare_world": "compare/world/compare.html",
    "compare_toronto": "compare/toronto/compare.html",
    "index": "index.html",
}


#: How far down a report's answer must end (CSS px, at 1280 px wide).
FOLD = 900
#: A DTW column's header names its units: × b.c. or cm/pt and the raw m, or m.
DTW_UNITS = ("(× b.c.; raw m)", "(cm/pt; raw m)", "(m)")
#: The report checks (name → JavaScript), run at the top of the page before PAGE_CHECKS.
REPORT_CHECKS = {
    # where the answer ends: the verdict's badges and the baselines' lines (page px)
    "answer": "(() => { const y = e => e ? Math.round(e.getBoundingClientRect().bottom"
    " + window.scrollY) : null; return {verdict: y(document.querySelector('#verdict ul.tables')),"
    " standing: y(document.querySelector('#verdict ul.standing')),"
    " has_verdict: !!document.getElementById('verdict')}; })()",
    "back_link": "(() => { const a = document.getElementById('back-to-index');"
    " return a ? a.getAttribute('href') : null; })()",
    # every header of our side that names a DTW (the paper's columns are its own units)
    "dtw_headers": "[...document.querySelectorAll('table.t thead th:not(.paper)')]"
    ".map(th => th.textContent).filter(t => /DTW/.test(t))",
}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """A results folder of smoke-scale reports and its landing page."""
    root = tmp_path_factory.mktemp("results")
    trsp = tmp_path_factory.mktemp("trsp")
    write_synthetic(trsp, seed=0, profile="tiny")
    ex = SerialExecutor()
    reproduce.reproduce_world("smoke", 2, root / "world", ex, report=True)
    ds, info = load_or_synthesize(trsp)
    reproduce_toronto("smoke", 2, root / "toronto", ex, prepare(ds, info), report=True)
    compare.compare("world", "smoke", 2, root / "compare" / "world", ex, report=True)
    compare.compare("toronto", "smoke", 2, root / "compare" / "toronto", ex, data=str(trsp),
                    report=True)  # fmt: skip
    write_index(root)
    return root


@pytest.mark.parametrize("name", list(PAGES))
def test_a_report_page_reads_in_chromium(results, name):
    require_chromium()
    page = results / PAGES[name]
    shot = results / "screenshots" / f"{name}.png"
    report = load_page(page, shot, width=1280, evaluate={**REPORT_CHECKS, **PAGE_CHECKS})
    got = report.evaluated
    # every image loaded, and nothing left the machine
    assert all(im["complete"] and im["width"] > 0 for im in report.images), report.images
    assert not report.blocked
    assert report.requests and all(u.startswith(LOCAL_SCHEMES) for u in report.requests)
    assert not report.page_errors and not report.console_errors, report.console
    # no id twice, no link to a missing anchor
    assert got["duplicate_ids"] == [] and got["broken_anchors"] == []
    # every headline column visible at 1280 px, and no sideways scrolling
    assert got["hidden_columns"] == [] and not got["page_scrolls_sideways"]
    assert not got["shrunk_figures"], got["shrunk_figures"]
    # no temporary path: not /tmp, not pytest's folders, not the folder it was written to
    for text in (page.read_text(), page.with_suffix(".md").read_text() if name != "index" else ""):
        assert not temporary_paths(text, str(results)), temporary_paths(text, str(results))
    # every figure at 150 dpi or more
    for im in report.images:
        with Image.open(page.parent / im["src"]) as png:
            assert png.info.get("dpi", (0, 0))[0] >= 149.5, (im["src"], png.info.get("dpi"))
    if name != "index":
        # the answer first: the verdict and the baselines' lines inside the first 900 px
        answer = got["answer"]
        assert answer["has_verdict"], "a report without its verdict"
        for part in ("verdict", "standing"):
            if answer[part] is not None:
                assert answer[part] <= FOLD, (part, answer)
        assert answer["verdict"] or answer["standing"]
        # a link back to the landing page, which exists
        assert got["back_link"] and (page.parent / got["back_link"]).resolve() == (
            results / "index.html"
        ), got["back_link"]
        # every DTW column names its units
        assert got["dtw_headers"], "no DTW column"
        bad = [h for h in got["dtw_headers"] if not h.endswith(DTW_UNITS)]
        assert not bad, bad
        assert got["headline_tables"] >= 3
        assert report.images, "a report without figures"
        sticky = got["sticky_header"]
        if sticky is not None:  # a table long enough to scroll by: its header row stays
            assert abs(sticky[2]) <= 1, sticky
    with Image.open(shot) as im:
        assert im.size[0] == 1280
    keep = os.environ.get("ANMREHAB_SCREENSHOTS")
    if keep:
        Path(keep).mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, Path(keep) / f"report_{name}.png")


def test_the_synthetic_pages_say_so(results):
    for name in ("toronto", "compare_toronto"):
        html = (results / PAGES[name]).read_text()
        assert '<div class="banner" role="alert">SYNTHETIC DATA:' in html, name
        assert "<h1>SYNTHETIC DATA — " in html, name
    index = (results / "index.html").read_text()
    assert index.count('<span class="synthetic">SYNTHETIC DATA</span>') == 2
    for page in PAGES.values():
        if page != "index.html":
            assert f'href="{page}"' in index, page


@pytest.mark.parametrize("name", ["world", "toronto", "compare_world", "compare_toronto"])
def test_the_header_wall_time_is_the_manifests(results, name):
    folder = (results / PAGES[name]).parent
    manifest = json.loads((folder / "manifest.json").read_text())
    md = (folder / PAGES[name].rsplit("/", 1)[1].replace(".html", ".md")).read_text()
    line = next(x for x in md.splitlines() if x.startswith("- Runs:"))
    assert f"wall time {fmt_seconds(manifest['wall_time_s'])}," in line, line
    assert "1 seeds" not in md and "2 seeds" in md


@pytest.mark.parametrize("name", ["world", "toronto", "compare_world", "compare_toronto"])
def test_every_page_and_manifest_says_where_it_came_from(results, name):
    folder = (results / PAGES[name]).parent
    prov = json.loads((folder / "manifest.json").read_text())["provenance"]
    assert set(prov) == {"version", "commit", "dirty", "date", "command", "machine", "seeds"}
    assert prov["seeds"] == [0, 1] and "--scale smoke --seeds 2" in prov["command"]
    assert prov["command"].endswith("--out DIR")
    assert prov["machine"]["cores"] >= 1 and prov["date"].endswith("+00:00")
    html = (results / PAGES[name]).read_text()
    foot = html.split('<footer class="provenance"', 1)[1]
    for label in ("anmrehab", "commit", "date", "command", "machine", "seeds"):
        assert f"<dt>{label}</dt>" in foot, label
    assert prov["command"] in foot and prov["date"] in foot


#: The most columns a headline table has, so that it reads in a code host's ~1,000 px column:
#: about 8 (Table 20 and the patients' nearest participants show a key and 8 short numbers).
MAX_HEADLINE = 9


def _md_tables(text: str) -> list[list[str]]:
    """The Markdown tables of ``text``, each as its lines."""
    tables, cur = [], []
    for line in text.splitlines():
        if line.startswith("|"):
            cur.append(line)
        elif cur:
            tables.append(cur)
            cur = []
    return tables + ([cur] if cur else [])


@pytest.mark.parametrize("name", ["world", "toronto", "compare_world", "compare_toronto"])
def test_the_markdown_reads_on_a_code_host(results, name):
    page = results / PAGES[name]
    folder = page.parent
    md = page.with_suffix(".md").read_text()
    # every headline table (the first of each <id>.md) has at most 9 columns; more go below it
    for table_md in sorted(folder.glob("*.md")):
        if table_md.name == page.with_suffix(".md").name:
            continue
        first = _md_tables(table_md.read_text())[0]
        assert first[0].count("|") - 1 <= MAX_HEADLINE, (table_md.name, first[0])
    # every link to an anchor names a heading of the page, as a code host makes its anchors
    anchors = {github_slug(h.lstrip("#").strip()) for h in md.splitlines() if h.startswith("#")}
    links = set(re.findall(r"\]\(#([^)]+)\)", md))
    assert links and not links - anchors, links - anchors
