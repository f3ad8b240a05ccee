"""Who writes what: every command's output folder, by command (one source of truth).

An :class:`Output` names the command as users type it, its marker file (the file that says a
finished or resumable folder is its own; None: it leaves none), the names it writes (glob
patterns of the folder's top-level entries, as narrow as the command's names allow, so that
``--force`` can tell a file the command would replace from a user's file beside it), and
whether the folder is written whole (``whole``: built aside and swapped in at the end) or kept
resumable while the command runs (a learning run, a reproduction).

Every folder a command writes also gets :data:`RECORD`, a small hidden JSON file naming the
command and every entry it wrote (:mod:`anmrehab.folders.ownership`).
"""

from __future__ import annotations

import fnmatch
from dataclasses import dataclass

__all__ = ["OUTPUTS", "RECORD", "Output", "is_ours_hidden"]

#: The hidden file in every output folder that names its command and the entries it wrote.
RECORD = ".anmrehab.json"
#: Hidden names of anmrehab's own making: the record, the staging and trash folders of a
#: folder written whole, and the temporary files of :mod:`anmrehab.atomic` (``.NAME.XXXX.tmp``).
_OUR_HIDDEN = (RECORD, ".anmrehab-new-*", ".anmrehab-old-*", ".*.tmp", ".anmrehab-probe-*")


def is_ours_hidden(name: str) -> bool:
    """Whether the hidden entry ``name`` is anmrehab's own (see :data:`_OUR_HIDDEN`)."""
    return any(fnmatch.fnmatchcase(name, p) for p in _OUR_HIDDEN)


@dataclass(frozen=True)
class Output:
    """What one command writes into its folder (module docstring)."""

    command: str
    marker: str | None
    patterns: tuple[str, ...]
    whole: bool

    def owns(self, name: str) -> bool:
        """Whether ``name`` is one of the names this command writes."""
        return any(fnmatch.fnmatchcase(name, p) for p in self.patterns)


#: A reproduction's tables and report (world: table*, toronto: fig*/toronto_*).
_REPORT = ("manifest.json", "runs", "report.md", "report.html", "report_verdict.json")
_WORLD_TABLES = ("table[0-9]*.csv", "table[0-9]*.md", "table[0-9]*.png")
_TORONTO_TABLES = (*_WORLD_TABLES, "fig[0-9]*.png", "toronto_*")
_COMPARE = ("manifest.json", "runs", "compare.md", "compare.html", "compare_*")
#: The Artificial World's movements: the four single movements and their "+" combinations.
_MOVEMENTS = tuple(f"{m}*.csv" for m in ("shrug", "swing", "side-lift", "up-lift"))

OUTPUTS: dict[str, Output] = {
    o.command: o
    for o in (
        Output(
            "anmrehab learn",
            "run.json",
            (
                "run.json",
                "history.csv",
                "learned.csv",
                "angles.csv",
                "checkpoint.npz",
                "learning.png",
            ),
            whole=False,
        ),
        Output("anmrehab reproduce world", "manifest.json", (*_REPORT, *_WORLD_TABLES), False),
        Output("anmrehab reproduce toronto", "manifest.json", (*_REPORT, *_TORONTO_TABLES), False),
        Output("anmrehab compare", "manifest.json", _COMPARE, whole=False),
        Output(
            "anmrehab plan",
            "plan.json",
            (
                "plan.json",
                "plan.md",
                "plan.html",
                "plotly.min.js",
                "arm.urdf",
                "joint_limits.yaml",
                "arm_scene.xml",
                "stages.csv",
                "stage[0-9]*",
                "stages_*.png",
                "dendrogram.png",
                "match_heatmap.png",
            ),
            whole=True,
        ),
        Output("anmrehab world", None, (*_MOVEMENTS, "world_*.png"), whole=True),
        Output(
            "anmrehab trsp synth",
            "SYNTHETIC.json",
            ("data_new", "SYNTHETIC.json", "demographics.csv"),
            whole=True,
        ),
        Output(
            "anmrehab trsp cluster",
            None,
            (
                "clusters.csv",
                "clusters.md",
                "clusters.json",
                "cluster_scores.csv",
                "distances_*.csv",
                "dendrogram_*.png",
            ),
            whole=True,
        ),
        Output(
            "anmrehab trsp match",
            None,
            ("match_*.csv", "match_*.md", "match_*.json", "nearest_*.csv", "heatmap_*.png"),
            whole=True,
        ),
    )
}
