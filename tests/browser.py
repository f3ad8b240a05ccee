"""A headless-browser helper for the tests: load a local page in Chromium and report what it did.

It drives the machine's own Chromium (Debian's ``chromium``) through Playwright, with no
browser download. :func:`require_chromium` skips a test where Chromium (or Playwright) is
missing, except in CI (``CI`` set), where it fails instead: CI must run the browser tests.

:func:`load_page` opens a ``file://`` page, lets it settle, and returns a :class:`PageReport`:
every console message and page error, every request the page made (any that would leave the
machine is blocked and recorded), every image with whether it loaded, and a screenshot.

:data:`PAGE_CHECKS` are the JavaScript expressions a report page is checked with (pass them as
``evaluate``): element ids used twice, links to anchors that do not exist, headline table
columns outside the visible width, figures shown smaller than their own size, whether the page
scrolls sideways, and where a long table's header row is when the window is scrolled halfway
down that table (it should stick to the top).
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import pytest

#: Schemes a page may load from without leaving the machine.
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:")


def find_chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        path = shutil.which(name)
        if path:
            return path
    return None


def require_chromium() -> str:
    """The Chromium executable; skips (outside CI) or fails (in CI) when it cannot run."""
    in_ci = bool(os.environ.get("CI"))
    exe = find_chromium()
    try:
        import playwright.sync_api  # noqa: F401  (the test extra)
    except ImportError:
        exe = None
        why = 'Playwright is not installed (pip install "anmrehab[test]")'
    else:
        why = "Chromium is not installed (Debian: apt-get install chromium)"
    if exe is None:
        if in_ci:
            pytest.fail(f"CI must run the browser tests, but {why}")
        pytest.skip(why)
    return exe


#: What a report page is checked with (name → JavaScript expression; see the module doc).
PAGE_CHECKS = {
    "duplicate_ids": "(() => { const ids = [...document.querySelectorAll('[id]')].map(e => e.id);"
    " return [...new Set(ids.filter((x, i) => ids.indexOf(x) !== i))]; })()",
    "broken_anchors": "[...document.querySelectorAll('a[href^=\"#\"]')]"
    ".map(a => a.getAttribute('href').slice(1))"
    ".filter(id => !document.getElementById(decodeURIComponent(id)))",
    # every header cell of a headline table inside the window and inside its table's box
    "hidden_columns": "(() => { const W = document.documentElement.clientWidth; const out = [];"
    " for (const t of document.querySelectorAll('table.headline')) {"
    "  const box = t.parentElement.getBoundingClientRect();"
    "  for (const th of t.querySelectorAll('thead th')) { const r = th.getBoundingClientRect();"
    "   if (r.left < -0.5 || r.right > Math.min(W, box.right) + 0.5)"
    "    out.push([t.dataset.table, th.textContent, Math.round(r.right)]); } }"
    " return out; })()",
    "headline_tables": "document.querySelectorAll('table.headline').length",
    "page_scrolls_sideways": "document.documentElement.scrollWidth >"
    " document.documentElement.clientWidth",
    # a figure shown below 97 % of its width attribute (its own size, 96 CSS px an inch)
    "shrunk_figures": "[...document.querySelectorAll('figure img[width]')]"
    ".filter(i => i.clientWidth < 0.97 * Number(i.getAttribute('width')))"
    ".map(i => [i.getAttribute('src'), i.clientWidth, Number(i.getAttribute('width'))])",
    # scroll halfway down the longest headline table: its header row's top (0 if it sticks)
    "sticky_header": "(() => { let best = null; for (const t of document.querySelectorAll("
    "'table.headline')) if (!best || t.rows.length > best.rows.length) best = t;"
    " if (!best || best.rows.length < 12) return null; const r = best.getBoundingClientRect();"
    " window.scrollTo(0, window.scrollY + r.top + r.height / 2);"
    " const top = best.querySelector('thead th').getBoundingClientRect().top;"
    " window.scrollTo(0, 0); return [best.dataset.table, best.rows.length, Math.round(top)]; })()",
}


@dataclass
class PageReport:
    console: list[tuple[str, str]] = field(default_factory=list)  # (type, text)
    page_errors: list[str] = field(default_factory=list)
    requests: list[str] = field(default_factory=list)
    blocked: list[str] = field(default_factory=list)  # requests that would leave the machine
    images: list[dict] = field(default_factory=list)  # src, complete, width
    attributes: dict = field(default_factory=dict)  # body attributes after loading
    screenshot: Path | None = None
    evaluated: dict = field(default_factory=dict)

    @property
    def console_errors(self) -> list[str]:
        return [text for kind, text in self.console if kind == "error"]


def load_page(
    page_path,
    screenshot,
    *,
    width: int = 1280,
    height: int = 1000,
    wait_for: str | None = None,
    timeout_ms: int = 60_000,
    evaluate: dict[str, str] | None = None,
) -> PageReport:
    """Open ``page_path`` in headless Chromium at ``width`` px, wait for the selector
    ``wait_for`` (if given) and the network to be idle, evaluate the JavaScript expressions
    ``evaluate`` (name → expression), and save a full-page screenshot to ``screenshot``."""
    from playwright.sync_api import sync_playwright  # the test extra

    exe = require_chromium()
    report = PageReport()
    url = Path(page_path).resolve().as_uri()
    args = ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
            "--disable-component-update", "--disable-sync"]  # fmt: skip
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=exe, args=args, headless=True)
        try:
            page = browser.new_page(viewport={"width": width, "height": height})
            page.on("console", lambda m: report.console.append((m.type, m.text)))
            page.on("pageerror", lambda e: report.page_errors.append(str(e)))
            page.on("request", lambda r: report.requests.append(r.url))

            def route(r):
                if r.request.url.startswith(LOCAL_SCHEMES):
                    r.continue_()
                else:
                    report.blocked.append(r.request.url)
                    r.abort()

            page.route("**/*", route)
            page.goto(url, wait_until="load", timeout=timeout_ms)
            if wait_for:
                page.wait_for_selector(wait_for, timeout=timeout_ms, state="attached")
            page.wait_for_load_state("networkidle", timeout=timeout_ms)
            report.images = page.evaluate(
                "Array.from(document.images).map(i => ({src: i.getAttribute('src'), "
                "complete: i.complete, width: i.naturalWidth, height: i.naturalHeight}))"
            )
            report.attributes = page.evaluate(
                "Object.fromEntries(Array.from(document.body.attributes)"
                ".map(a => [a.name, a.value]))"
            )
            for name, expr in (evaluate or {}).items():
                report.evaluated[name] = page.evaluate(expr)
            screenshot = Path(screenshot)
            screenshot.parent.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(screenshot), full_page=True)
            report.screenshot = screenshot
        finally:
            browser.close()
    return report
