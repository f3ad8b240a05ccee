"""How the Toronto runs are named and declared: trajectory names, random streams, record keys,
and :func:`cartesian_spec`, the one way a Toronto run spec is made.

A Toronto run carries its trajectories and bounds (a :class:`RunSpec` with the ``"cartesian"``
task factory), so its record depends on the spec alone. Every run of one (task, participant)
shares a random stream: the representative's adaptive run, its long direct run and its
progressive runs start from the same random ANM, so they differ only in what they learn
(paired comparisons).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from anmrehab.anm import ANMParams
from anmrehab.experiments.framework.spec import RunSpec, as_points
from anmrehab.tasks import CARTESIAN_RANGE, OutputRange

__all__ = [
    "ADAPTIVE",
    "ADAPTIVE_TABLES",
    "PROGRESSIVE",
    "PROGRESSIVE_TABLES",
    "cartesian_spec",
    "comp",
    "keys_as_text",
    "norm",
    "progressive_tasks",
    "rep_key",
    "representatives",
    "stream",
    "win_counts",
]

#: The experiments' names (the records' folders).
ADAPTIVE = "toronto_adaptive"
PROGRESSIVE = "toronto_progressive"
#: The paper's tables of adaptive learning: (representatives', members') per task.
ADAPTIVE_TABLES = {
    "Fwr_Bck_L": ("12", "13"),
    "Fwr_Bck_R": ("14", "15"),
    "Sd2Sd_Bck_L": ("16", "17"),
    "Sd2Sd_Bck_R": ("18", "19"),
}
#: The paper's tables of progressive learning: (fixed budget, until no improvement) per task.
PROGRESSIVE_TABLES = {
    "Fwr_Bck_L": ("22", "24"),
    "Sd2Sd_Bck_L": ("23", "25"),
    "Fwr_Bck_R": (None, None),
    "Sd2Sd_Bck_R": (None, None),
}


def comp(s: str) -> str:
    """The name of participant ``s``'s compensatory (LnFwr) central trajectory."""
    return f"{s}:compensatory"


def norm(s: str) -> str:
    """The name of participant ``s``'s normal central trajectory."""
    return f"{s}:normal"


def stream(task: str, subject: str) -> str:
    """The RNG stream of every run of ``subject`` on ``task`` (shared: paired comparisons)."""
    return f"toronto/{task}/{subject}"


def rep_key(task: str, cluster: int, rep: str) -> str:
    """The key of a cluster's run: the representative, then its members with TL."""
    return f"{task}.c{cluster}-{rep}"


def cartesian_spec(
    experiment: str,
    key: str,
    seed: int,
    params: ANMParams,
    bounds,
    trajectories: dict,
    stages,
    *,
    stream: str,
    output_range: str = CARTESIAN_RANGE,
) -> RunSpec:
    """A run of ``stages`` on Cartesian tasks over the named ``trajectories`` (N, 3 arrays)
    with fixed ``bounds`` (2, 3) and ``output_range`` (resolved over the run's trajectories
    unless it is already a box: see :func:`cluster_range`)."""
    return RunSpec(
        experiment,
        key,
        int(seed),
        tuple(stages),
        params,
        task="cartesian",
        bounds=as_points(bounds),
        trajectories=tuple((n, as_points(p)) for n, p in trajectories.items()),
        stream=stream,
        output_range=output_range,
    )


def cluster_range(td, rep: str) -> str:
    """The output range every run of ``rep``'s cluster shares (its adaptive chain, the
    members' runs from scratch, the representative's direct and progressive runs, so that
    paired runs learn the same tasks): :data:`~anmrehab.tasks.CARTESIAN_RANGE` resolved over
    the compensatory and normal movements of the representative and its members."""
    members = next((mem for r, mem in td.members().values() if r == rep), [])
    trajs = [a for p in (rep, *members) for a in (td.compensatory[p], td.normal[p])]
    return str(OutputRange.parse(CARTESIAN_RANGE).resolve(trajs))


def win_counts(frame: pd.DataFrame, keys: list[str], cols: list[str], summ: pd.DataFrame) -> None:
    """Put ``"k/n"`` win counts of the boolean columns ``cols`` per ``keys`` group in ``summ``."""
    g = frame.groupby(keys, sort=False)
    for w in cols:
        summ[w] = [f"{int(v.sum())}/{len(v)}" for _, v in g[w]]


def keys_as_text(frame: pd.DataFrame, cols: list[str]) -> pd.DataFrame:
    """Key columns as text ('' where missing), so an outer join's NaN does not turn a cluster
    number into '1.0'."""
    for c in cols:
        if c in frame.columns:
            frame[c] = [
                ""
                if v is None or (isinstance(v, float) and np.isnan(v))
                else str(int(v))
                if isinstance(v, float | np.floating | np.integer)
                else str(v)
                for v in frame[c]
            ]
    return frame


def progressive_tasks(data, scale) -> list[str]:
    """The tasks of Tables 22–25: those of the scale's arms (the paper's: the left arm)."""
    return [t for t, td in data.tasks.items() if td.side in scale.progressive_sides]


def representatives(data, task: str) -> list[tuple[int, str]]:
    """``(cluster, representative)`` of every cluster of ``task``."""
    return [(c, rep) for c, (rep, _) in data.tasks[task].members().items()]
