"""Hierarchical clustering of healthy participants' central trajectories (paper §4.2.1, Fig. 12).

Per movement and arm, each healthy participant's central trajectory (the mean of their
repetitions, 30 points; :func:`anmrehab.data.trsp.central_trajectory`) is compared with every
other's, and the participants are clustered hierarchically.

* **Distance** [default]: ``euclidean`` is the norm of the difference of the flattened 30 × 3
  trajectories, ``‖A − B‖ = sqrt(Σ_i |a_i − b_i|²)`` in metres (the ordinary Euclidean distance
  of two points in R⁹⁰). ``dtw`` is the per-axis DTW of Eq. 3 (:func:`anmrehab.metrics.dtw`).
* **Linkage** [default]: ``average`` (UPGMA): it works with any distance, DTW included.
  ``ward`` is offered for the Euclidean distance only.
* **Cluster count** [default]: the k in 2 … min(5, n − 1) with the largest mean silhouette
  (Rousseeuw 1987) on the same distances; a tie goes to the smaller k. The paper reports
  3–4 groups (Fig. 12) without naming a criterion.
* **Representative** [default]: each cluster's medoid, the member with the smallest summed
  distance to the other members (ties: the first subject in order). It learns from scratch;
  the other members start from its state (Tables 12–19).

Clusters are numbered 1, 2, … in the order their first member appears (H01 first).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import squareform

from anmrehab.data.trajectory import Trajectory
from anmrehab.data.trsp import (
    MOVEMENTS,
    N_POINTS,
    SIDES,
    Dataset,
    centrals,
    normalise_movement,
    normalise_side,
)
from anmrehab.errors import DatasetError, OptionError
from anmrehab.metrics import dtw
from anmrehab.report.trsp_figures import dendrogram_figure

__all__ = [
    "LINKAGES",
    "METRICS",
    "ClusterResult",
    "choose_k",
    "cluster_healthy",
    "cluster_movement",
    "cluster_trajectories",
    "distance_matrix",
    "medoid",
    "plot_dendrogram",
    "silhouette",
    "trajectory_distance",
]

METRICS = ("euclidean", "dtw")
LINKAGES = ("average", "complete", "single", "ward")
K_RANGE = (2, 5)


def _check_metric(metric: str) -> str:
    if metric not in METRICS:
        raise OptionError(f"unknown metric {metric!r}; choose one of {', '.join(METRICS)}")
    return metric


def trajectory_distance(a, b, metric: str = "euclidean") -> float:
    """Distance of two equal-length trajectories: the flattened Euclidean norm, or DTW (Eq. 3)."""
    _check_metric(metric)
    pa = a.points if isinstance(a, Trajectory) else np.asarray(a, dtype=np.float64)
    pb = b.points if isinstance(b, Trajectory) else np.asarray(b, dtype=np.float64)
    if metric == "dtw":
        return float(dtw(pa, pb))
    if pa.shape != pb.shape:
        raise DatasetError(
            f"euclidean distance needs trajectories of the same shape, got {pa.shape} and "
            f"{pb.shape}; resample them to the same length first"
        )
    return float(np.linalg.norm(pa - pb))


def distance_matrix(trajectories: Sequence, metric: str = "euclidean") -> np.ndarray:
    """The symmetric (n, n) matrix of :func:`trajectory_distance` with a zero diagonal."""
    n = len(trajectories)
    D = np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1, n):
            D[i, j] = D[j, i] = trajectory_distance(trajectories[i], trajectories[j], metric)
    return D


def silhouette(D: np.ndarray, labels) -> float:
    """Mean silhouette of a clustering from a distance matrix (Rousseeuw 1987).

    For point i, a = mean distance to the other members of its cluster, b = the smallest mean
    distance to the members of another cluster, s = (b − a) / max(a, b); s = 0 for a member of
    a singleton cluster. Needs 2 ≤ number of clusters ≤ n − 1.
    """
    D = np.asarray(D, dtype=np.float64)
    labels = np.asarray(labels)
    ids = np.unique(labels)
    if not 2 <= len(ids) <= len(labels) - 1:
        raise OptionError(
            f"silhouette needs between 2 and n − 1 = {len(labels) - 1} clusters, got {len(ids)}"
        )
    s = np.zeros(len(labels))
    for i, li in enumerate(labels):
        same = labels == li
        if same.sum() == 1:
            continue
        a = D[i, same].sum() / (same.sum() - 1)
        b = min(D[i, labels == c].mean() for c in ids if c != li)
        m = max(a, b)
        s[i] = 0.0 if m == 0 else (b - a) / m
    return float(s.mean())


def _renumber(labels) -> np.ndarray:
    """Clusters numbered 1, 2, … in order of first appearance."""
    order: dict = {}
    for lab in labels:
        order.setdefault(lab, len(order) + 1)
    return np.array([order[lab] for lab in labels], dtype=np.int64)


def choose_k(D: np.ndarray, Z: np.ndarray, k_range=K_RANGE) -> tuple[int, dict[int, float]]:
    """The k in ``k_range`` (clipped to 2 … n − 1) with the largest silhouette; ties → smaller."""
    n = D.shape[0]
    lo, hi = k_range[0], min(k_range[1], n - 1)
    if n < 3 or lo > hi:
        raise DatasetError(f"choosing a cluster count needs at least 3 participants, got {n}")
    scores: dict[int, float] = {}
    for k in range(lo, hi + 1):
        labels = fcluster(Z, k, criterion="maxclust")
        if len(np.unique(labels)) != k:  # tied merge heights: this k is not reachable
            continue
        scores[k] = silhouette(D, labels)
    if not scores:
        raise DatasetError("no cluster count in range gives distinct clusters (tied distances)")
    best = max(scores.values())
    k = min(k for k, v in scores.items() if np.isclose(v, best, rtol=0, atol=1e-12))
    return k, scores


def medoid(D: np.ndarray, members) -> int:
    """The index into D of the member (of ``members``, indices into D) with the smallest
    summed distance to the other members; ties go to the first."""
    members = list(members)
    sums = [D[i, members].sum() for i in members]
    return members[int(np.argmin(sums))]


@dataclass(frozen=True, eq=False)
class ClusterResult:
    """The clustering of one movement and arm."""

    movement: str
    side: str
    metric: str
    method: str
    subjects: tuple[str, ...]
    distances: pd.DataFrame
    linkage: np.ndarray
    k: int
    scores: dict
    labels: tuple[int, ...]
    representatives: dict
    synthetic: bool = False
    k_chosen_by: str = "silhouette"

    @property
    def task(self) -> str:
        return f"{self.movement}_{self.side}"

    @property
    def cut_height(self) -> float:
        """A height between the merges that leave k clusters and k − 1 (for dendrograms)."""
        h = np.sort(self.linkage[:, 2])
        n = len(self.subjects)
        lo = h[n - self.k - 1] if n - self.k - 1 >= 0 else 0.0
        hi = h[n - self.k] if n - self.k < len(h) else lo
        return float(0.5 * (lo + hi))

    def table(self) -> pd.DataFrame:
        """One row per participant: movement, side, subject, cluster, is_representative."""
        reps = set(self.representatives.values())
        return pd.DataFrame(
            {
                "movement": self.movement,
                "side": self.side,
                "subject": list(self.subjects),
                "cluster": list(self.labels),
                "is_representative": [s in reps for s in self.subjects],
            }
        )

    def scores_table(self) -> pd.DataFrame:
        return pd.DataFrame(
            {
                "movement": self.movement,
                "side": self.side,
                "k": list(self.scores),
                "silhouette": list(self.scores.values()),
                "chosen": [k == self.k for k in self.scores],
            }
        )


def cluster_trajectories(
    names: Sequence[str],
    trajectories: Sequence,
    *,
    metric: str = "euclidean",
    method: str = "average",
    k: int | None = None,
    k_range=K_RANGE,
) -> dict:
    """Cluster named trajectories; returns the pieces of a :class:`ClusterResult` as a dict
    (distances, linkage, k, scores, labels, representatives, k_chosen_by)."""
    _check_metric(metric)
    if method not in LINKAGES:
        raise OptionError(f"unknown linkage {method!r}; choose one of {', '.join(LINKAGES)}")
    if method == "ward" and metric != "euclidean":
        raise OptionError("ward linkage needs the euclidean metric; use --linkage average")
    names = list(names)
    n = len(names)
    if n < 3:
        raise DatasetError(f"clustering needs at least 3 participants, got {n}: {names}")
    D = distance_matrix(trajectories, metric)
    Z = linkage(squareform(D, checks=False), method=method)
    if k is None:
        k_best, scores = choose_k(D, Z, k_range)
        chosen_by = "silhouette"
    else:
        if not (isinstance(k, int) and 1 <= k <= n):
            raise OptionError(f"k must be an integer in 1 … {n}, got {k!r}")
        k_best, chosen_by = k, "given"
        scores = {k: silhouette(D, fcluster(Z, k, "maxclust"))} if 2 <= k <= n - 1 else {}
    labels = _renumber(fcluster(Z, k_best, criterion="maxclust"))
    reps = {}
    for c in sorted(set(labels.tolist())):
        members = np.nonzero(labels == c)[0]
        reps[int(c)] = names[medoid(D, members)]
    return {
        "distances": pd.DataFrame(D, index=names, columns=names),
        "linkage": Z,
        "k": len(set(labels.tolist())),
        "scores": scores,
        "labels": tuple(int(x) for x in labels),
        "representatives": reps,
        "k_chosen_by": chosen_by,
    }


def cluster_movement(
    dataset: Dataset,
    movement: str,
    side: str,
    *,
    metric: str = "euclidean",
    method: str = "average",
    k: int | None = None,
    k_range=K_RANGE,
    n: int = N_POINTS,
    reference: str = "spine_base",
) -> ClusterResult:
    """Cluster the healthy participants' normal central trajectories of one movement and arm."""
    movement, side = normalise_movement(movement), normalise_side(side)
    cents = centrals(
        dataset,
        group="healthy",
        movement=movement,
        side=side,
        compensation=None,
        n=n,
        reference=reference,
    )
    names = [key[0] for key in cents]
    if len(names) < 3:
        raise DatasetError(
            f"clustering {movement}_{side} needs at least 3 healthy participants with that "
            f"normal movement; found {len(names)}: {', '.join(names) or 'none'}"
        )
    parts = cluster_trajectories(
        names, list(cents.values()), metric=metric, method=method, k=k, k_range=k_range
    )
    return ClusterResult(
        movement=movement,
        side=side,
        metric=metric,
        method=method,
        subjects=tuple(names),
        synthetic=dataset.synthetic,
        **parts,
    )


def cluster_healthy(
    dataset: Dataset,
    *,
    movements: Sequence[str] = MOVEMENTS,
    sides: Sequence[str] = SIDES,
    **kwargs,
) -> dict[tuple[str, str], ClusterResult]:
    """:func:`cluster_movement` for every movement × arm (Fig. 12 a–d)."""
    return {
        (normalise_movement(m), normalise_side(s)): cluster_movement(dataset, m, s, **kwargs)
        for m in movements
        for s in sides
    }


def plot_dendrogram(result: ClusterResult, path, *, title: str | None = None) -> Path:
    """The dendrogram of ``result`` (:func:`anmrehab.report.trsp_figures.dendrogram_figure`)."""
    return dendrogram_figure(result, path, title=title)
