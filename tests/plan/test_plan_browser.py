"""plan.html in a real browser: every image and the 3-D view load, offline, without errors.

Runs headless Chromium (Debian's ``chromium``) through :mod:`tests.browser`. It skips where
Chromium is missing, except in CI, where it must run. The screenshot is saved beside the plan
(and copied to ``$ANMREHAB_SCREENSHOTS``, if set) for a person to look at.
"""

import os
import shutil
from pathlib import Path

from PIL import Image

from tests.browser import LOCAL_SCHEMES, load_page, require_chromium


def test_plan_html_loads_offline_in_chromium(smoke_plan):
    require_chromium()
    out, plan = smoke_plan
    shot = out / "plan_screenshot.png"
    report = load_page(
        out / "plan.html",
        shot,
        width=1280,
        wait_for="body[data-view3d=ready]",
        evaluate={
            "plots": "document.querySelectorAll('#view3d.js-plotly-plot').length",
            "canvases": "document.querySelectorAll('#view3d canvas').length",
            "frames": "(document.getElementById('view3d')._transitionData || {})"
            "._frames ? document.getElementById('view3d')._transitionData._frames.length : 0",
            "banner": "document.querySelector('.banner') ? "
            "document.querySelector('.banner').textContent : ''",
            "words": "Array.from(document.querySelectorAll('#summary p')).map(p => p.textContent)",
            "buttons": "document.getElementById('view3d')._fullLayout.updatemenus[0].buttons"
            ".map(b => [b.label, b.args[1].frame.duration])",
            "slider_labels": "document.getElementById('view3d')._fullLayout.sliders[0].steps"
            ".map(s => s.label).filter(l => l)",
            "review_cards": "document.querySelectorAll('section.card.review').length",
            "card_text_colour": "getComputedStyle(document.querySelector('section.card dd')).color",
            "gif_durations": "Array.from(document.images).filter(i => i.src.endsWith('.gif'))"
            ".length",
        },
    )
    # every image loaded, and the page shows what the plan has
    srcs = [im["src"] for im in report.images]
    assert all(im["complete"] and im["width"] > 0 for im in report.images), report.images
    for name in (
        "stage1_path1.gif",
        "stage3_normal.gif",
        "stage2_path2_joints.png",
        "stages_filmstrip.png",
        "match_heatmap.png",
        "dendrogram.png",
    ):
        assert name in srcs, name
    # the interactive view drew, with its frames: one every 0.1 s of every exported stage
    assert report.attributes.get("data-view3d") == "ready"
    assert report.evaluated["plots"] == 1 and report.evaluated["canvases"] >= 1
    facts = plan.facts
    total = sum(r["retimed_duration_s"] for r in facts if r["retimed_duration_s"] is not None)
    assert report.evaluated["frames"] >= 10 * total - len(facts)
    # it plays in real time (100 ms a frame at 10 frames a second) and pauses
    (play, ms), (pause, _) = report.evaluated["buttons"]
    assert "play" in play and ms == 100 and "pause" in pause
    # the slider names each stage where it starts, nothing else (no cut labels)
    assert report.evaluated["slider_labels"] == [f"stage {r['stage']}" for r in facts]
    # the top says in words what the patient will do, how accurate it is, the mirroring
    words = report.evaluated["words"]
    assert "will reach forward and back with the left arm, about" in words[0]
    assert "within the 2 cm tolerance" in words[2] and "% of its" in words[2]
    assert "mirrored" in words[4] and "gravity compensation" in words[5]
    review = [r for r in facts if r["status"] == "review"]
    assert report.evaluated["review_cards"] == len(review)
    if review:
        assert "need review" in words[3] or "needs review" in words[3]
    assert report.evaluated["card_text_colour"] == "rgb(29, 35, 48)"  # facts in plain text
    assert report.evaluated["banner"].startswith("SYNTHETIC DATA")
    # no errors, and nothing left the machine
    assert not report.page_errors and not report.console_errors, report.console
    assert not report.blocked
    assert report.requests and all(u.startswith(LOCAL_SCHEMES) for u in report.requests)
    # a screenshot a person can look at
    with Image.open(shot) as im:
        assert im.size[0] == 1280 and im.size[1] > 2000
    keep = os.environ.get("ANMREHAB_SCREENSHOTS")
    if keep:
        Path(keep).mkdir(parents=True, exist_ok=True)
        shutil.copy(shot, Path(keep) / "plan_smoke.png")


def test_without_its_script_the_3d_view_says_what_to_do(smoke_plan, tmp_path):
    require_chromium()
    out, _ = smoke_plan
    bare = tmp_path / "bare"
    shutil.copytree(out, bare)
    (bare / "plotly.min.js").unlink()
    report = load_page(
        bare / "plan.html",
        tmp_path / "shot.png",
        evaluate={"message": "document.querySelector('#view3d .missing').textContent"},
    )
    assert report.attributes.get("data-view3d") == "missing"
    assert "plotly.min.js" in report.evaluated["message"]
    assert "scripts/write_results_index.py" in report.evaluated["message"]
    assert not report.page_errors
