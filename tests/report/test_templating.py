"""The shared page machinery: templates with autoescaping, the base layout's slots,
Markdown → HTML, and the one Markdown table writer."""

import jinja2
import pytest
from markupsafe import Markup

from anmrehab.provenance import Provenance
from anmrehab.report.templating import (
    environment,
    inline_html,
    markdown_html,
    markdown_table,
    render,
    stylesheet,
)

PROV = Provenance(
    version="9.9", commit="0123456789abcdef0123", dirty=True, date="2026-01-02T03:04:05+00:00",
    command="anmrehab reproduce world --scale smoke", machine={"cpu": "CPU X", "cores": 2},
    seeds=(0, 1),
)  # fmt: skip


TEST_TEMPLATES = {
    "page.html": "{% extends 'base.html' %}{% block content %}<p>{{ body }}</p>{% endblock %}",
    "escape.html": "{{ x }} {{ y }}",
    "escape.md": "{{ x }} {{ y }}",
}


def _env() -> jinja2.Environment:
    """The package's environment with a few test templates beside its own."""
    env = environment()
    loader = jinja2.ChoiceLoader([jinja2.DictLoader(TEST_TEMPLATES), env.loader])
    return env.overlay(loader=loader)


def _page(**context) -> str:
    slots = {"banner": None, "index_href": None, "provenance": None, "page_class": ""}
    return _env().get_template("page.html").render({**slots, **context})


def test_the_base_layout_has_its_slots_and_the_stylesheet_inlined():
    html = _page(title="T", body="hi", index_href="../index.html", provenance=PROV,
                 banner="SYNTHETIC DATA: x", page_class="report")  # fmt: skip
    assert html.startswith("<!doctype html>") and '<meta name="viewport"' in html
    assert str(stylesheet()).strip()[:40] in html  # the one stylesheet, inline
    assert '<body class="report">' in html
    assert '<div class="banner" role="alert">SYNTHETIC DATA: x</div>' in html
    assert '<a href="../index.html" id="back-to-index">' in html
    foot = html.split('<footer class="provenance"', 1)[1]
    for text in ("9.9", "0123456789ab (with changes to the source)", "2026-01-02T03:04:05",
                 "<code>anmrehab reproduce world --scale smoke</code>", "CPU X, 2 cores",
                 "0, 1"):  # fmt: skip
        assert text in foot, text
    # without the optional slots: no banner, no link back, no footer
    bare = _page(title="T", body="hi")
    assert "banner" not in bare.split("</style>")[1] and "back-to-index" not in bare
    assert "<footer" not in bare and "<body>" in bare


def test_html_templates_escape_and_markdown_templates_do_not():
    env = _env()
    assert env.autoescape("page.html") and not env.autoescape("page.md")
    bold = inline_html("**b**")
    assert env.get_template("escape.html").render(x="<script>", y=bold) == (
        "&lt;script&gt; <strong>b</strong>"
    )
    assert env.get_template("escape.md").render(x="<script>", y="**b**") == "<script> **b**"
    assert "&lt;b&gt;" in _page(title="T", body="<b>")  # a page's text is escaped
    with pytest.raises(jinja2.UndefinedError):  # a name the page does not get is an error
        env.get_template("escape.html").render(x="only x")
    with pytest.raises(jinja2.UndefinedError):
        render("base.html")  # no title


def test_markdown_to_html_is_a_parser_and_escapes_raw_html():
    assert inline_html("a **b** `c` *d* <i>x</i> & R²") == (
        "a <strong>b</strong> <code>c</code> <em>d</em> &lt;i&gt;x&lt;/i&gt; &amp; R²"
    )
    assert isinstance(inline_html("x"), Markup)
    block = markdown_html("para\n\n- one\n- two\n\n| a | b |\n|---|--:|\n| 1 | 2 |\n")
    assert block.startswith("<p>para</p>") and "<li>one</li>" in block
    assert '<th style="text-align:right">b</th>' in block  # tables are parsed too
    assert "table3_seeds.csv" in inline_html("see table3_seeds.csv")  # no stray emphasis


def test_markdown_tables_are_pipe_tables_with_alignment_and_escaping():
    text = markdown_table(["key", "DTW"], [["a|b", "30.00"], ["c", None]], ["left", "right"])
    lines = text.splitlines()
    assert lines[0].startswith("| key") and lines[0].endswith("DTW |")
    assert lines[1].startswith("|:") and lines[1].endswith(":|")  # left, right
    assert "a\\|b" in lines[2] and lines[3].split("|")[2].strip() == ""
    assert len({len(x) for x in lines}) == 1  # columns padded to one width
    with pytest.raises(ValueError, match="2 cells"):
        markdown_table(["a", "b"], [["only one"]])
    with pytest.raises(ValueError, match="align"):
        markdown_table(["a"], [["x"]], ["middle"])
