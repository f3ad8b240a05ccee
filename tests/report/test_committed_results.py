"""What every committed file under results/ must hold, and must not: no temporary paths."""

from pathlib import Path

import pytest
from PIL import Image

from tests.report.paths import scan, temporary_paths

RESULTS = Path(__file__).parents[2] / "results"
#: Committed files known to hold a temporary path, and why. Each is a strict expected
#: failure: when the file is fixed, the test says to drop it from this list.
KNOWN: dict[str, str] = {}


def test_the_pattern_finds_temporary_paths():
    assert temporary_paths('"source": "/tmp/anmrehab-trsp-i5rix1uq/data_new"')
    assert temporary_paths("C:\\Users\\me\\AppData\\Local\\Temp\\x")
    assert temporary_paths("/private/var/folders/ab/T/pytest-of-me/pytest-1/x")
    assert temporary_paths("made in tmpab12cd3x") and temporary_paths("x", "x")
    assert not temporary_paths("generated in a temporary folder; results/world/table3.csv")
    assert not temporary_paths("the attempt/tmpfile, template_tmp, /tmpl")


def test_no_committed_file_holds_a_temporary_path():
    found = {k: v for k, v in scan(RESULTS).items() if k not in KNOWN}
    assert not found, f"temporary paths in committed results: {found}"


@pytest.mark.parametrize("name", sorted(KNOWN))
def test_the_known_exceptions_still_hold_one(name):
    if not temporary_paths((RESULTS / name).read_text(encoding="utf-8")):
        pytest.fail(f"results/{name} holds no temporary path any more: drop it from KNOWN")
    pytest.xfail(f"results/{name}: {KNOWN[name]}")


#: The resolution every committed figure has at least (dots per inch).
MIN_DPI = 149.5
#: Committed figures known to be below it, and why (strict expected failures, as above).
LOW_DPI: dict[str, str] = {}


def _low_dpi(folder: Path) -> list[str]:
    out = []
    for p in sorted(folder.rglob("*.png")):
        with Image.open(p) as im:
            dpi = im.info.get("dpi", (0, 0))[0]
        if dpi < MIN_DPI:
            out.append(f"{p.relative_to(RESULTS)}: {dpi:.0f} dpi")
    return out


def test_every_committed_figure_is_at_least_150_dpi():
    low = [x for x in _low_dpi(RESULTS) if x.split("/", 1)[0] not in LOW_DPI]
    assert not low, low


@pytest.mark.parametrize("name", sorted(LOW_DPI))
def test_the_known_low_resolution_figures_are_still_low(name):
    if not _low_dpi(RESULTS / name):
        pytest.fail(f"results/{name}: every figure is ≥ 150 dpi now: drop it from LOW_DPI")
    pytest.xfail(f"results/{name}: {LOW_DPI[name]}")
