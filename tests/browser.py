"""A headless-browser helper for the tests: load a local page in Chromium and report what it did.

It drives the machine's own Chromium (Debian's ``chromium``) through Playwright, with no
browser download. :func:`require_chromium` skips a test where Chromium (or Playwright) is
missing, except in CI (``CI`` set), where it fails instead: CI must run the browser tests.

:func:`load_page` opens a ``file://`` page, lets it settle, and returns a :class:`PageReport`:
every console message and page error, every request the page made (any that would leave the
machine is blocked and recorded), every image with whether it loaded, and a screenshot.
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
