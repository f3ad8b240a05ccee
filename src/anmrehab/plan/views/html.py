"""``plan.html``: a rehabilitation plan as one page that works offline, rendered from a Jinja2
template with autoescaping (``templates/plan.html``) on the project's page layout and its one
stylesheet (:mod:`anmrehab.report.templating`: ``base.html``, ``style.css``, the rules of
``body.plan``).

The page loads nothing from the network: its images sit beside it, and the interactive view
uses ``plotly.min.js`` written beside it from the ``plotly`` package's own bundle
(:func:`plotly_bundle`); without the script, the view's box says what to do. :func:`plan_page`
takes the page's content as plain data (strings, rows, file names) and knows nothing of how
it was computed; every text is escaped by the template.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import jinja2
from plotly.offline import get_plotlyjs

from anmrehab.atomic import atomic_write_text
from anmrehab.report.templating import SLOTS, environment

__all__ = [
    "PLOTLY_FILE",
    "StageCard",
    "plan_page",
    "plotly_bundle",
    "write_bundle",
    "write_missing_bundles",
]

#: The Plotly bundle's file name, beside plan.html.
PLOTLY_FILE = "plotly.min.js"


@lru_cache(maxsize=1)
def plan_environment() -> jinja2.Environment:
    """The project's Jinja2 environment (autoescaped ``*.html``, strict names, its filters and
    stylesheet) seeing the plan's templates before its own."""
    env = environment()
    return env.overlay(
        loader=jinja2.ChoiceLoader(
            [jinja2.PackageLoader("anmrehab.plan.views", "templates"), env.loader]
        )
    )


@dataclass
class StageCard:
    """One stage's box: its title, status (``passed``, ``review``, ``refused``), the facts
    and its pictures."""

    title: str
    status: str
    status_words: str
    refusal: str | None = None
    facts: list[tuple[str, str]] = field(default_factory=list)
    animation: str | None = None  # file name of the GIF
    joints: str | None = None  # file name of the joint plot

    @property
    def status_class(self) -> str:
        return {"passed": "ok", "review": "review", "refused": "bad"}[self.status]


def plotly_bundle() -> str:
    """The plotly.js bundle that ships inside the ``plotly`` package (no download)."""
    return get_plotlyjs()


def write_bundle(folder) -> Path:
    """Write the bundle beside a plan page, as ``folder/plotly.min.js``."""
    return atomic_write_text(Path(folder) / PLOTLY_FILE, plotly_bundle())


def write_missing_bundles(root) -> list[Path]:
    """Write the bundle beside every ``plan.html`` under ``root`` that lacks it. The committed
    plans leave it out (4.8 MB, the same in every plan, and inside the installed package)."""
    return [
        write_bundle(page.parent)
        for page in sorted(Path(root).rglob("plan.html"))
        if not (page.parent / PLOTLY_FILE).is_file()
    ]


def plan_page(**content) -> str:
    """The page, from ``content`` (the template's names; see ``templates/plan.html``)."""
    fig = content.get("figure_json")
    if fig is not None:  # inside a <script>: no "</" may end it early
        content["figure_json"] = fig.replace("</", "<\\/")
    page = plan_environment().get_template("plan.html")
    return page.render({**SLOTS, "page_class": "plan", "plotly_file": PLOTLY_FILE, **content})
