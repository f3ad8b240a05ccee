"""What every committed file under results/ must hold, and must not: no temporary paths."""

from pathlib import Path

from PIL import Image

from tests.report.paths import scan, temporary_paths

RESULTS = Path(__file__).parents[2] / "results"


def test_the_pattern_finds_temporary_paths():
    assert temporary_paths('"source": "/tmp/anmrehab-trsp-i5rix1uq/data_new"')
    assert temporary_paths("C:\\Users\\me\\AppData\\Local\\Temp\\x")
    assert temporary_paths("/private/var/folders/ab/T/pytest-of-me/pytest-1/x")
    assert temporary_paths("made in tmpab12cd3x") and temporary_paths("x", "x")
    assert temporary_paths('"source": "/home/me/.cache/anmrehab/trsp-synth/g1-seed0.npz"')
    assert temporary_paths("read from /data/mine/trsp-synth/g1-seed0-full-0123.npz")
    assert not temporary_paths("generated in a temporary folder; results/world/table3.csv")
    assert not temporary_paths("the attempt/tmpfile, template_tmp, /tmpl")


def test_no_committed_file_holds_a_temporary_path():
    found = scan(RESULTS)
    assert not found, f"temporary paths in committed results: {found}"


#: The resolution every committed figure has at least (dots per inch).
MIN_DPI = 149.5


def _low_dpi(folder: Path) -> list[str]:
    out = []
    for p in sorted(folder.rglob("*.png")):
        with Image.open(p) as im:
            dpi = im.info.get("dpi", (0, 0))[0]
        if dpi < MIN_DPI:
            out.append(f"{p.relative_to(folder)}: {dpi:.0f} dpi")
    return out


def test_every_committed_figure_is_at_least_150_dpi():
    low = _low_dpi(RESULTS)
    assert not low, low


def test_the_resolution_check_sees_a_low_resolution_figure(tmp_path):
    Image.new("RGB", (8, 8)).save(tmp_path / "a.png", dpi=(80, 80))
    Image.new("RGB", (8, 8)).save(tmp_path / "b.png", dpi=(150, 150))
    assert _low_dpi(tmp_path) == ["a.png: 80 dpi"]
