"""The one way report/ makes pages: Jinja2 templates, Markdown to HTML, Markdown tables.

- :func:`environment` is the Jinja2 environment over the package's templates
  (``report/templates/``). Templates named ``*.html`` are **autoescaped**: a value put into a
  page is escaped unless it is :class:`~markupsafe.Markup` (what :func:`markdown_html` and
  :func:`inline_html` return). Other templates (``*.md``) are not escaped. An undefined name
  is an error, not an empty string.
- :func:`render` renders one template. Every HTML page extends ``base.html``: the document
  head with :func:`stylesheet` inlined (a page needs no other file to look right, and no
  network), an optional banner (``banner``: e.g. synthetic data), the link back to the results'
  landing page (``index_href``), the page's ``content`` block, and a footer that shows where
  the page came from (``provenance``: a :class:`~anmrehab.provenance.Provenance`, rendered by
  ``_provenance.html``). ``page_class`` is the ``<body>`` class (``"report"``, ``"plan"``, …),
  which the stylesheet's page-specific rules are scoped by.
- :func:`markdown_html` (a block: paragraphs, lists, tables) and :func:`inline_html` (one line,
  no paragraph) turn Markdown into HTML with markdown-it-py (CommonMark and its table
  extension). Raw HTML in the text is escaped, never passed through. In a template they are
  the filters ``md`` and ``md_inline``.
- :func:`markdown_table` is the one writer of Markdown tables (GitHub's pipe tables, by
  ``tabulate``).
- :func:`nobreak` (the filter ``nobreak``) keeps hyphenated words whole on a page
  ("Side-lift" never breaks after its hyphen), in their own characters.

Nothing here knows what a report or a plan holds.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from functools import lru_cache
from importlib import resources

import jinja2
from markdown_it import MarkdownIt
from markupsafe import Markup, escape
from tabulate import tabulate

__all__ = [
    "ALIGN",
    "environment",
    "inline_html",
    "markdown_html",
    "markdown_table",
    "nobreak",
    "render",
    "stylesheet",
]

#: The folder of templates inside :mod:`anmrehab.report`, and the stylesheet in it.
TEMPLATES = "templates"
STYLESHEET = "style.css"
#: What the base layout's slots hold when a page does not set them.
SLOTS = {"banner": None, "index_href": None, "provenance": None, "page_class": ""}
#: The column alignments :func:`markdown_table` takes.
ALIGN = ("left", "right", "center")


@lru_cache(maxsize=1)
def _markdown() -> MarkdownIt:
    return MarkdownIt("commonmark", {"html": False}).enable("table")


def markdown_html(text: str) -> Markup:
    """Markdown ``text`` (paragraphs, lists, tables, emphasis, code, links) as HTML."""
    return Markup(_markdown().render(str(text)))


def inline_html(text: str) -> Markup:
    """One line of Markdown (emphasis, code, links) as HTML, with no enclosing paragraph."""
    return Markup(_markdown().renderInline(str(text)))


_HYPHENATED = re.compile(r"[^\s<>&]*\w-\w[^\s<>&]*")


def nobreak(text: str) -> Markup:
    """``text`` escaped, with every hyphenated word in a ``<span class="nowrap">``."""
    return Markup(_HYPHENATED.sub(r'<span class="nowrap">\g<0></span>', str(escape(str(text)))))


@lru_cache(maxsize=1)
def stylesheet() -> Markup:
    """The one stylesheet of every page (``report/templates/style.css``)."""
    css = resources.files("anmrehab.report").joinpath(TEMPLATES, STYLESHEET)
    return Markup(css.read_text(encoding="utf-8"))


@lru_cache(maxsize=1)
def environment() -> jinja2.Environment:
    """The Jinja2 environment over ``report/templates/`` (the module docstring)."""
    env = jinja2.Environment(
        loader=jinja2.PackageLoader("anmrehab.report", TEMPLATES),
        autoescape=jinja2.select_autoescape(enabled_extensions=("html",), default=False),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
    )
    env.filters["md"] = markdown_html
    env.filters["md_inline"] = inline_html
    env.filters["nobreak"] = nobreak
    env.globals["stylesheet"] = stylesheet
    return env


def render(name: str, /, **context) -> str:
    """Template ``name`` rendered with ``context`` (the base layout's slots default to
    empty: no banner, no link back to the index, no provenance footer)."""
    return environment().get_template(name).render({**SLOTS, **context})


def _cell(value) -> str:
    return "" if value is None else str(value).replace("|", "\\|").replace("\n", " ")


def markdown_table(
    headers: Sequence[str], rows: Sequence[Sequence], align: Sequence[str] | None = None
) -> str:
    """A GitHub Markdown (pipe) table: ``headers``, then ``rows`` of cells written as given
    (Markdown inline allowed; ``|`` is escaped, a line break becomes a space; None is empty).
    ``align`` gives each column's alignment ("left", "right" or "center"; default left)."""
    n = len(headers)
    if any(len(r) != n for r in rows):
        raise ValueError(f"markdown_table: every row needs {n} cells, as the headers")
    align = list(align) if align is not None else ["left"] * n
    if len(align) != n or any(a not in ALIGN for a in align):
        raise ValueError(f"markdown_table: align needs {n} of {ALIGN}, got {align}")
    return tabulate(
        [[_cell(c) for c in r] for r in rows],
        headers=[_cell(h) for h in headers],
        tablefmt="pipe",
        colalign=align,
        disable_numparse=True,
    )
