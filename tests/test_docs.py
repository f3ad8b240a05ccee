"""The repository stands on its own: every citation of ``docs/model.md §N`` names a section
that exists, and nothing cites a document a clone does not hold."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "docs" / "model.md"
SOURCES = [
    *sorted((ROOT / "src").rglob("*.py")),
    *sorted((ROOT / "docs").glob("*.md")),
    *sorted((ROOT / "scripts").glob("*.py")),
    *sorted((ROOT / "benchmarks").glob("*.py")),
    ROOT / "README.md",
]
CITATION = re.compile(r"docs/model\.md`? (§\d+(?:[–-]§?\d+)?(?:(?:,| and) §\d+)*)")


def _sections() -> set[int]:
    return {int(m) for m in re.findall(r"^## §(\d+) ", MODEL.read_text(encoding="utf-8"), re.M)}


def _cited(text: str) -> set[int]:
    out = set()
    for group in CITATION.findall(text):
        for a, b in re.findall(r"§?(\d+)(?:[–-]§?(\d+))?", group):
            out |= set(range(int(a), int(b or a) + 1))
    return out


def test_model_sections_are_numbered_in_order():
    numbers = sorted(_sections())
    assert numbers == list(range(1, len(numbers) + 1)) and len(numbers) >= 10


def test_every_model_citation_names_a_section():
    sections = _sections()
    seen = set()
    for path in SOURCES:
        cited = _cited(path.read_text(encoding="utf-8"))
        missing = cited - sections
        assert not missing, f"{path.relative_to(ROOT)} cites docs/model.md §{sorted(missing)}"
        seen |= cited
    assert len(seen) >= 8  # the sections are cited, the pattern finds them


@pytest.mark.parametrize("word", ["SP" + "EC", "shared" + "/"])
def test_nothing_cites_what_a_clone_does_not_hold(word):
    hits = [
        f"{p.relative_to(ROOT)}:{i}"
        for p in [*SOURCES, *sorted((ROOT / "tests").rglob("*.py"))]
        for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if word in line
    ]
    assert not hits, f"{word!r} in " + ", ".join(hits[:5])


def test_the_citation_pattern():
    assert _cited("see docs/model.md §4–§5 and `docs/model.md` §11 and §12") == {4, 5, 11, 12}
    assert _cited("docs/model.md §2-3 one neuron") == {2, 3}
