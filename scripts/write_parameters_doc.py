"""Regenerate docs/parameters.md from the ANMParams dataclass."""

from pathlib import Path

from anmrehab.anm.params import params_markdown

if __name__ == "__main__":
    out = Path(__file__).parents[1] / "docs" / "parameters.md"
    out.write_text(params_markdown(), encoding="utf-8")
    print(f"wrote {out}")
