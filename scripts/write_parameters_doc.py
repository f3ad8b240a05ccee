"""Regenerate the parameter tables of the docs from the schema: docs/parameters.md (the ANM's
parameters, the learners' options, the command line's bounds, the environment variables and
the files read back), and the SynthParams table inside docs/trsp.md."""

import argparse
from pathlib import Path

from anmrehab.data.trsp.synth import synth_params_markdown
from anmrehab.schema.doc import params_markdown

DOCS = Path(__file__).parents[1] / "docs"
START, END = "<!-- synth-params:start -->\n", "<!-- synth-params:end -->"


def write_trsp_table(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    a, b = text.index(START) + len(START), text.index(END)
    path.write_text(text[:a] + synth_params_markdown() + text[b:], encoding="utf-8")


if __name__ == "__main__":
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    out = DOCS / "parameters.md"
    out.write_text(params_markdown(), encoding="utf-8")
    print(f"wrote {out}")
    write_trsp_table(DOCS / "trsp.md")
    print(f"wrote the SynthParams table in {DOCS / 'trsp.md'}")
