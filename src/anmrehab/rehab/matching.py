"""Patients matched to healthy compensatory movements (paper §4.2.2, Table 20, Fig. 13).

For one movement and arm, the distance between each patient's movement and each healthy
participant's simulated LnFwr compensation (paper §4.2: "all use the lean-forward (LnFwr)
compensation action"):

* a patient's movement is the central trajectory of their normal trial(s) for that movement
  and arm (repeated sessions ``_1``/``_2`` pooled); a healthy participant's is the central
  trajectory of their ``…_LnFwr_<side>`` trial; both resampled to N = 30;
* **distance** [default] ``euclidean``: the norm of the difference of the flattened 30 × 3
  trajectories, in metres (:func:`~anmrehab.rehab.clustering.trajectory_distance`), or
  ``dtw`` (Eq. 3);
* a trial that is missing leaves its cells **NaN**, never zero (Table 20 has gaps).

The patients × healthy matrix is a DataFrame. Each patient's nearest healthy participant is
the column with the smallest distance (NaN cells ignored; a patient with no cells has none).

**Clustering the rows with NaN** [default]: the distance between two patients is the
Euclidean distance over the healthy participants both have, scaled up by
sqrt(columns / shared columns) (the "nan-Euclidean" distance, as in scikit-learn's
``nan_euclidean_distances``). Patients with no value at all are left out of the clustering;
two patients sharing no column get the largest distance seen. Linkage is average.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.cluster.hierarchy import leaves_list, linkage
from scipy.spatial.distance import squareform

from anmrehab.data.trsp import (
    N_POINTS,
    Dataset,
    central_trajectory,
    normalise_compensation,
    normalise_movement,
    normalise_side,
)
from anmrehab.errors import DatasetError
from anmrehab.rehab.clustering import _check_metric, trajectory_distance
from anmrehab.report.trsp_figures import match_heatmap

__all__ = ["MatchResult", "match_patients", "nan_euclidean", "plot_heatmap"]


def nan_euclidean(M: np.ndarray) -> np.ndarray:
    """Pairwise row distances of a matrix with NaN: sqrt(p / p_ij · Σ_shared (x_i − x_j)²),
    p the number of columns, p_ij the columns both rows have; NaN when they share none."""
    M = np.asarray(M, dtype=np.float64)
    n, p = M.shape
    D = np.zeros((n, n))
    ok = ~np.isnan(M)
    for i in range(n):
        for j in range(i + 1, n):
            both = ok[i] & ok[j]
            m = both.sum()
            if m == 0:
                D[i, j] = D[j, i] = np.nan
                continue
            d2 = np.sum((M[i, both] - M[j, both]) ** 2)
            D[i, j] = D[j, i] = np.sqrt(p / m * d2)
    return D


@dataclass(frozen=True, eq=False)
class MatchResult:
    """Patients × healthy distances for one movement and arm, with the nearest matches and
    the clustering of the rows."""

    movement: str
    side: str
    metric: str
    compensation: str
    distances: pd.DataFrame  # index: patients, columns: healthy; NaN = missing
    row_linkage: np.ndarray | None  # over `clustered`, average linkage
    clustered: tuple[str, ...]  # patients in the clustering (those with any value)
    synthetic: bool = False

    @property
    def task(self) -> str:
        return f"{self.movement}_{self.side}"

    def nearest(self) -> pd.DataFrame:
        """One row per patient: nearest healthy participant, its distance, and how many
        healthy participants could be compared (NaN/empty when none)."""
        rows = []
        for patient, row in self.distances.iterrows():
            valid = row.dropna()
            if valid.empty:
                rows.append((patient, None, np.nan, 0))
            else:
                rows.append((patient, valid.idxmin(), float(valid.min()), int(valid.size)))
        return pd.DataFrame(rows, columns=["patient", "nearest", "distance", "n_compared"])

    def row_order(self) -> list[str]:
        """Patients in dendrogram leaf order, then those that could not be clustered."""
        rest = [p for p in self.distances.index if p not in self.clustered]
        if self.row_linkage is None:
            return list(self.clustered) + rest

        return [self.clustered[i] for i in leaves_list(self.row_linkage)] + rest

    def long_table(self) -> pd.DataFrame:
        """Tidy form: movement, side, patient, healthy, distance (NaN kept)."""
        t = self.distances.stack(future_stack=True).rename("distance").reset_index()
        t.columns = ["patient", "healthy", "distance"]
        t.insert(0, "side", self.side)
        t.insert(0, "movement", self.movement)
        return t


def _central_or_none(trials, *, n, reference, name):
    if not trials:
        return None
    return central_trajectory(trials, n=n, reference=reference, name=name)


def match_patients(
    dataset: Dataset,
    movement: str,
    side: str,
    *,
    metric: str = "euclidean",
    compensation: str = "LnFwr",
    n: int = N_POINTS,
    reference: str = "spine_base",
) -> MatchResult:
    """Distances between every patient's movement and every healthy participant's
    ``compensation`` movement, for one movement and arm (Table 20)."""
    movement, side = normalise_movement(movement), normalise_side(side)
    _check_metric(metric)
    comp = normalise_compensation(compensation)
    if comp is None:
        raise DatasetError("matching compares patients with a compensation; give one (LnFwr)")
    patients = dataset.subjects("patient")
    healthy = dataset.subjects("healthy")
    if not patients or not healthy:
        raise DatasetError(
            f"matching needs patients and healthy participants; found {len(patients)} "
            f"patient(s) and {len(healthy)} healthy in {dataset.root}"
        )
    p_traj = {
        p: _central_or_none(
            dataset.find(subject=p, movement=movement, side=side, compensation=None),
            n=n,
            reference=reference,
            name=f"{p}_{movement}_{side}_central",
        )
        for p in patients
    }
    h_traj = {
        h: _central_or_none(
            dataset.find(subject=h, movement=movement, side=side, compensation=comp),
            n=n,
            reference=reference,
            name=f"{h}_{movement}_{comp}_{side}_central",
        )
        for h in healthy
    }
    M = np.full((len(patients), len(healthy)), np.nan)
    for i, p in enumerate(patients):
        for j, h in enumerate(healthy):
            if p_traj[p] is not None and h_traj[h] is not None:
                M[i, j] = trajectory_distance(p_traj[p], h_traj[h], metric)
    distances = pd.DataFrame(
        M, index=pd.Index(patients, name="patient"), columns=pd.Index(healthy, name="healthy")
    )
    keep = [i for i in range(len(patients)) if not np.isnan(M[i]).all()]
    clustered = tuple(patients[i] for i in keep)
    Z = None
    if len(keep) >= 2:
        D = nan_euclidean(M[keep])
        finite = D[np.isfinite(D)]
        D[np.isnan(D)] = finite.max() if finite.size else 1.0
        Z = linkage(squareform(D, checks=False), method="average")
    return MatchResult(
        movement=movement,
        side=side,
        metric=metric,
        compensation=comp,
        distances=distances,
        row_linkage=Z,
        clustered=clustered,
        synthetic=dataset.synthetic,
    )


def plot_heatmap(result: MatchResult, path, *, title: str | None = None) -> Path:
    """The heat map of ``result`` (:func:`anmrehab.report.trsp_figures.match_heatmap`)."""
    return match_heatmap(result, path, title=title)
