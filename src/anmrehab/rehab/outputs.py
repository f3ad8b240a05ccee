"""Clustering (Fig. 12) and patient matching (Table 20, Fig. 13) written to a folder, as
``anmrehab trsp cluster`` and ``anmrehab trsp match`` make them.

Every CSV and Markdown file made from synthetic data opens with the line that says so
(:func:`anmrehab.data.trsp.inventory.dataset_banner`); a JSON file beside them records where
the data came from (:func:`anmrehab.data.trsp.inventory.provenance`).
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.data.trsp import MOVEMENTS, SIDES, Dataset, normalise_movement, normalise_side
from anmrehab.data.trsp.inventory import dataset_banner, provenance
from anmrehab.folders import check_output, folder_error, replace_folder
from anmrehab.rehab.clustering import ClusterResult, cluster_movement, plot_dendrogram
from anmrehab.rehab.matching import MatchResult, match_patients, plot_heatmap

__all__ = ["markdown_table", "write_clusters", "write_csv", "write_matches"]


def write_csv(frame: pd.DataFrame, path, banner: str | None, **kwargs) -> Path:
    """Write a DataFrame as CSV; synthetic data gets a first '# SYNTHETIC DATA' line."""
    head = f"# {banner}\n" if banner else ""
    return atomic_write_text(path, head + frame.to_csv(lineterminator="\n", **kwargs))


def markdown_table(frame: pd.DataFrame, *, index: bool = True, floatfmt: str = ".3f") -> str:
    """A frame as a Markdown table; missing values are '–', never 0."""
    cols = ([frame.index.name or ""] if index else []) + [str(c) for c in frame.columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for idx, row in frame.iterrows():
        cells = [str(idx)] if index else []
        for v in row:
            if isinstance(v, float):
                cells.append("–" if v != v else format(v, floatfmt))
            else:
                cells.append("–" if v is None else str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_clusters(
    dataset: Dataset,
    out,
    *,
    metric: str = "euclidean",
    method: str = "average",
    k: int | None = None,
    movements=(),
    sides=(),
    plot: bool = True,
    force: bool = False,
) -> tuple[list[ClusterResult], list[Path]]:
    """Cluster the healthy participants per movement and arm (default: all) and write
    ``clusters.csv``, ``cluster_scores.csv``, ``distances_<task>.csv``, the dendrograms,
    ``clusters.md`` and ``clusters.json`` to ``out``; return the results and the files. A folder
    holding other files is refused unless ``force`` (:func:`anmrehab.folders.check_output`)."""
    check_output(out, "anmrehab trsp cluster", force=force, inputs=[dataset.root])
    banner = dataset_banner(dataset)
    mvs = [normalise_movement(m) for m in movements] or list(MOVEMENTS)
    sds = [normalise_side(s) for s in sides] or list(SIDES)
    results = [
        cluster_movement(dataset, m, s, metric=metric, method=method, k=k) for m in mvs for s in sds
    ]

    def write(folder: Path) -> list[Path]:
        written = []
        tables = pd.concat([r.table() for r in results], ignore_index=True)
        scores = pd.concat([r.scores_table() for r in results], ignore_index=True)
        written.append(write_csv(tables, folder / "clusters.csv", banner, index=False))
        written.append(write_csv(scores, folder / "cluster_scores.csv", banner, index=False))
        md = [
            f"**{banner}**\n\n" if banner else "",
            "# Healthy participants' clusters (Fig. 12)\n\n",
            f"Metric {metric}, {method} linkage, k by "
            f"{'silhouette over 2–5' if k is None else 'request'}.\n",
        ]
        for r in results:
            written.append(
                write_csv(
                    r.distances, folder / f"distances_{r.task}.csv", banner, float_format="%.6f"
                )
            )
            if plot:
                written.append(plot_dendrogram(r, folder / f"dendrogram_{r.task}.png"))
            md.append(f"\n## {r.task}: k = {r.k}\n\n")
            md.append(
                markdown_table(r.table()[["subject", "cluster", "is_representative"]], index=False)
            )
        written.append(atomic_write_text(folder / "clusters.md", "".join(md)))
        written.append(
            atomic_write_json(
                folder / "clusters.json",
                provenance(
                    dataset,
                    metric=metric,
                    linkage=method,
                    k_requested=k,
                    k={r.task: r.k for r in results},
                    representatives={r.task: r.representatives for r in results},
                    silhouette={r.task: r.scores for r in results},
                ),
            )
        )
        return written

    try:
        written = replace_folder(out, write, "anmrehab trsp cluster", drop_stale=False)
    except OSError as exc:
        raise folder_error("--out", out, exc) from None
    return results, written


def write_matches(
    dataset: Dataset,
    tasks,
    out,
    *,
    metric: str = "euclidean",
    plot: bool = True,
    force: bool = False,
) -> tuple[list[tuple[MatchResult, pd.DataFrame]], list[Path]]:
    """Each patient's distance to each healthy LnFwr movement (Table 20, Fig. 13), for each
    ``(movement, side)`` of ``tasks``, written to ``out`` in one go: per task
    ``match_<task>_<metric>.csv/.md/.json``, ``nearest_…csv`` and the heat map. Returns each
    task's result with its nearest participants, and the files. A folder holding other files
    is refused unless ``force`` (:func:`anmrehab.folders.check_output`); files of other tasks
    written there before are kept."""
    check_output(out, "anmrehab trsp match", force=force, inputs=[dataset.root])
    banner = dataset_banner(dataset)
    results = []
    for movement, side in tasks:
        r = match_patients(dataset, movement, side, metric=metric)
        results.append((r, r.nearest()))

    def write(folder: Path) -> list[Path]:
        written = []
        for r, nearest in results:
            written += _write_match(dataset, r, nearest, folder, metric, plot, banner)
        return written

    try:
        written = replace_folder(out, write, "anmrehab trsp match", drop_stale=False)
    except OSError as exc:
        raise folder_error("--out", out, exc) from None
    return results, written


def _write_match(dataset, r: MatchResult, nearest, folder: Path, metric, plot, banner):
    stem = f"{r.task}_{metric}"
    written = [
        write_csv(
            r.distances, folder / f"match_{stem}.csv", banner, na_rep="NaN", float_format="%.6f"
        ),
        write_csv(
            nearest,
            folder / f"nearest_{stem}.csv",
            banner,
            index=False,
            na_rep="NaN",
            float_format="%.6f",
        ),
    ]
    if plot:
        written.append(plot_heatmap(r, folder / f"heatmap_{stem}.png"))
    md = [
        f"**{banner}**\n\n" if banner else "",
        f"# {r.task}: patients vs healthy {r.compensation} ({metric})\n\n",
        "Missing cells are –, never 0.\n\n",
        markdown_table(r.distances),
        "\n## Nearest healthy participant\n\n",
        markdown_table(nearest, index=False),
    ]
    written.append(atomic_write_text(folder / f"match_{stem}.md", "".join(md)))
    written.append(
        atomic_write_json(
            folder / f"match_{stem}.json",
            provenance(
                dataset,
                movement=r.movement,
                side=r.side,
                metric=metric,
                compensation=r.compensation,
                row_order=r.row_order(),
                clustered=list(r.clustered),
            ),
        )
    )
    return written
