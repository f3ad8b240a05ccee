"""Patients matched to healthy compensatory movements, Table 20 and Fig. 13 (paper §4.2.2).

Per movement and arm, the distance between each patient's movement and each healthy
participant's simulated lean-forward (LnFwr) compensation
(:func:`anmrehab.rehab.matching.match_patients`: the Euclidean norm of the difference of the
flattened 30-point central trajectories). No learning run is involved.

- **Table 20**: patient P04 (the paper's) against every healthy participant, for the four
  movements and arms, ours beside the paper's. Ours is shown as the RMS distance a point in cm
  (the norm over √30, :func:`anmrehab.report.trsp_figures.per_point_factor`); the paper's units
  are not stated, so what compares is which participant is nearest and how the participants
  rank. The smallest of each column is in bold, as in the paper.
- every patient's nearest healthy participant, per movement and arm (the match a plan uses);
- the heat maps of every patients × healthy matrix (Fig. 13), beside that table.

The dendrograms of the healthy participants' clustering (Fig. 12) sit beside Tables 12, 14, 16
and 18 (:func:`dendrograms`), whose clusters they show.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pandas as pd

from anmrehab.data.trsp import N_POINTS
from anmrehab.experiments.framework.result import ExperimentResult
from anmrehab.experiments.paper import paper_frame
from anmrehab.experiments.scales import TorontoScale
from anmrehab.experiments.toronto.data import TorontoData
from anmrehab.experiments.toronto.runs import ADAPTIVE_TABLES
from anmrehab.experiments.verdicts import MIN_RANK, spearman, verdict
from anmrehab.report.figures import ImageFigure
from anmrehab.report.tables import Column, Table
from anmrehab.report.trsp_figures import dendrogram_figure, match_heatmap, per_point_factor
from anmrehab.report.verdict import Check

__all__ = ["EXPERIMENT", "PATIENT", "dendrograms", "specs", "tables"]

EXPERIMENT = "toronto_matching"
#: The patient of the paper's Table 20.
PATIENT = "P04"
#: Table 20's columns (ours: its rows), in the paper's order.
TASKS = ("Fwr_Bck_L", "Fwr_Bck_R", "Sd2Sd_Bck_L", "Sd2Sd_Bck_R")


def specs(data: TorontoData, scale: TorontoScale, seeds: list[int]) -> list:
    """No learning runs: the matching is computed from the data."""
    return []


def _paper() -> pd.DataFrame:
    """The paper's Table 20 as healthy × task (NaN where the paper's cell is blank)."""
    pf = paper_frame("20")
    pf["task"] = pf["movement"] + "_" + pf["side"]
    return pf.pivot(index="healthy", columns="task", values="paper_difference")


def _cm(td) -> float:
    return per_point_factor(td.match.metric, N_POINTS)


def table20(data: TorontoData) -> Table:
    paper = _paper()
    tasks = [t for t in TASKS if t in paper.columns]
    ours = {}
    for t in tasks:
        td = data.tasks.get(t)
        if td is not None and td.match is not None and PATIENT in td.match.distances.index:
            ours[t] = td.match.distances.loc[PATIENT]
    healthy = sorted(set(paper.index) | {h for row in ours.values() for h in row.index})
    summ = pd.DataFrame({"healthy": healthy})
    for t in tasks:
        raw = (
            ours[t].reindex(healthy).to_numpy(float) if t in ours else np.full(len(healthy), np.nan)
        )
        summ[f"{t}_m"] = raw
        summ[t] = raw * (_cm(data.tasks[t]) if t in ours else np.nan)
        summ[f"paper_{t}"] = paper[t].reindex(healthy).to_numpy(float)
    marks = set()
    for t in tasks:
        for col in (t, f"paper_{t}"):
            v = summ[col].to_numpy(float)
            if np.isfinite(v).any():
                marks |= {(int(i), col) for i in np.flatnonzero(v == np.nanmin(v))}
    cols = [
        Column(f"{t}, cm a point", t, f"paper_{t}", fmt=".1f", spread=False, paper_header=t)
        for t in tasks
    ]
    return Table(
        "table20",
        f"Table 20: patient {PATIENT} against each healthy participant's lean-forward "
        f"compensation (the smallest of each column in bold)",
        ["healthy"],
        ["healthy"],
        summ,
        summ,
        cols,
        ("20",),
        notes=[
            f"Ours: the Euclidean distance between {PATIENT}'s central trajectory and the "
            f"participant's LnFwr one (flattened, {N_POINTS} points), as the RMS distance a point "
            f"in cm (the distance over √{N_POINTS}); the CSV has it in metres (`<task>_m`). The "
            "paper's: its units are not stated.",
            "A dash: no trial (the paper's H2 has no right-arm data). Bold: the nearest "
            "participant of the column, the one a progressive plan starts from.",
        ],
        findings=_findings(summ, tasks),
        verdict=_verdict(summ, tasks),
        marks=frozenset(marks),
    )


def _nearest(summ: pd.DataFrame, col: str) -> set[str]:
    v = summ[col].to_numpy(float)
    if not np.isfinite(v).any():
        return set()
    return set(summ["healthy"][v == np.nanmin(v)])


def _findings(summ: pd.DataFrame, tasks) -> list[str]:
    out = []
    for t in tasks:
        ours, paper = _nearest(summ, t), _nearest(summ, f"paper_{t}")
        if not ours:
            continue
        rho = spearman(summ[t], summ[f"paper_{t}"])
        out.append(
            f"{t}: our nearest participant is {', '.join(sorted(ours))}, the paper's "
            f"{' and '.join(sorted(paper))}; the participants rank alike with a rank "
            f"correlation of {rho:.2f}."
        )
    return out


def _verdict(summ: pd.DataFrame, tasks):
    agree, rhos = [], []
    for t in tasks:
        ours, paper = _nearest(summ, t), _nearest(summ, f"paper_{t}")
        if ours and paper:
            agree.append(bool(ours & paper))
            rhos.append(spearman(summ[t], summ[f"paper_{t}"]))
    rhos = [r for r in rhos if np.isfinite(r)]
    checks = []
    if agree:
        checks.append(
            Check(
                sum(agree) > len(agree) / 2,
                f"Our nearest participant is the "
                f"paper's in {sum(agree)} of {len(agree)} movements and arms.",
            )
        )
    if rhos:
        med = float(np.median(rhos))
        checks.append(
            Check(
                med >= MIN_RANK,
                f"The participants rank alike with a median rank "
                f"correlation of {med:.2f} over {len(rhos)} movements and arms.",
            )
        )
    return verdict(f"{PATIENT}'s nearest healthy participant and their ranking", *checks)


def nearest_table(data: TorontoData) -> Table:
    """Every patient's nearest healthy participant per movement and arm."""
    rows: dict[str, dict] = {}
    cols = []
    for t in TASKS:
        td = data.tasks.get(t)
        if td is None or td.match is None:
            continue
        cm = _cm(td)
        for _, r in td.match.nearest().iterrows():
            row = rows.setdefault(r["patient"], {"patient": r["patient"]})
            row[f"{t}_nearest"] = r["nearest"] if r["n_compared"] else ""
            row[f"{t}_cm"] = r["distance"] * cm if r["n_compared"] else np.nan
            row[f"{t}_compared"] = int(r["n_compared"])
        cols += [
            Column(f"{t}: nearest", f"{t}_nearest", fmt="", spread=False),
            Column("cm a point", f"{t}_cm", fmt=".1f", spread=False),
        ]
    summ = pd.DataFrame(list(rows.values()))
    return Table(
        "toronto_nearest",
        "Every patient's nearest healthy participant (lean-forward compensation), per movement "
        "and arm",
        ["patient"],
        ["patient"],
        summ,
        summ,
        cols,
        (),
        notes=[
            "Distance as in Table 20 (RMS a point, cm). A dash: the patient has no trial of that "
            "movement and arm.",
        ],
    )


def dendrograms(data: TorontoData) -> list[ImageFigure]:
    """Fig. 12: the clustering of each movement and arm, beside its representatives' table."""
    out = []
    for task, (t_rep, _) in ADAPTIVE_TABLES.items():
        td = data.tasks.get(task)
        if td is None:
            continue
        c = td.clusters
        out.append(
            ImageFigure(
                f"fig12_{task}",
                f"Fig. 12, {task}: the healthy participants' normal movements clustered "
                f"(k = {c.k}); bold: the representatives",
                partial(_dendrogram, c),
                caption=f"Hierarchical clustering ({c.method} linkage, {c.metric} distance of "
                "the central trajectories); the dashed line is the cut.",
                table=f"table{t_rep}",
            )
        )
    return out


def _dendrogram(result, path, title):
    return dendrogram_figure(result, path, title=title)


def _heatmap(result, path, title):
    return match_heatmap(result, path, title=title, points=N_POINTS)


def heatmaps(data: TorontoData) -> list[ImageFigure]:
    """Fig. 13: every patients × healthy matrix, beside the nearest-participant table."""
    out = []
    for task in TASKS:
        td = data.tasks.get(task)
        if td is None or td.match is None:
            continue
        out.append(
            ImageFigure(
                f"fig13_{task}",
                f"Fig. 13, {task}: patients against healthy LnFwr movements (cm a point); "
                "red: nearest, grey: no trial",
                partial(_heatmap, td.match),
                caption="Rows in the order of the patients' clustering (dendrogram at the "
                "left); cells: RMS distance a point, cm.",
                table="toronto_nearest",
            )
        )
    return out


def tables(
    records: dict, data: TorontoData, scale: TorontoScale, seeds: list[int]
) -> ExperimentResult:
    t20 = table20(data)
    near = nearest_table(data)
    return ExperimentResult(
        EXPERIMENT,
        "Patients matched to healthy compensations (Table 20, Fig. 13)",
        f"Per movement and arm, each patient's movement against each healthy participant's "
        f"lean-forward compensation (Euclidean distance of the central trajectories, "
        f"{N_POINTS} points); Table 20 is the paper's patient, {PATIENT}. No learning.",
        [t20, near] if not near.summary.empty else [t20],
        heatmaps(data),
        DISCUSSION,
    )


DISCUSSION = [
    "The paper does not say how its distance is normalised; ours is the norm of the difference "
    "of the flattened trajectories (docs/trsp.md), shown per point in cm. Only which "
    "participant is nearest and how they rank compare.",
    "On synthetic data the patients and participants are drawn by the generator, so agreement "
    "with the paper's Table 20 would be chance.",
]
