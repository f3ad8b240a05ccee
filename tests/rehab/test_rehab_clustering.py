"""Hierarchical clustering of healthy participants (Fig. 12)."""

import numpy as np
import pytest

from anmrehab.data.trsp import load_dataset
from anmrehab.errors import DatasetError, OptionError
from anmrehab.rehab.clustering import (
    cluster_healthy,
    cluster_movement,
    cluster_trajectories,
    plot_dendrogram,
    silhouette,
    trajectory_distance,
)


@pytest.fixture(scope="module")
def tiny(tiny_trsp):
    return load_dataset(tiny_trsp)


def test_every_task_has_2_to_5_clusters_one_representative_each(tiny):
    results = cluster_healthy(tiny)
    assert set(results) == {(m, s) for m in ("Fwr_Bck", "Sd2Sd_Bck") for s in "LR"}
    for (_, side), r in results.items():
        n = len(r.subjects)
        assert n == (3 if side == "R" else 4)  # H02 has no right-arm normal movements
        assert 2 <= r.k <= min(5, n - 1)
        t = r.table()
        assert list(t.columns) == ["movement", "side", "subject", "cluster", "is_representative"]
        assert sorted(t["cluster"].unique()) == list(range(1, r.k + 1))
        per_cluster = t.groupby("cluster")["is_representative"].sum()
        assert (per_cluster == 1).all()
        assert r.synthetic


def test_euclidean_is_flattened_norm():
    a = np.zeros((30, 3))
    b = np.ones((30, 3))
    assert trajectory_distance(a, b) == pytest.approx(np.sqrt(90))
    with pytest.raises(OptionError, match="unknown metric"):
        trajectory_distance(a, b, "cosine")


def test_silhouette_reference_values():
    # two tight pairs far apart: silhouette near 1
    D = np.array([[0, 1, 10, 10], [1, 0, 10, 10], [10, 10, 0, 1], [10, 10, 1, 0]], float)
    assert silhouette(D, [1, 1, 2, 2]) == pytest.approx(0.9)
    assert silhouette(D, [1, 2, 2, 2]) < 0.5
    with pytest.raises(OptionError):
        silhouette(D, [1, 1, 1, 1])


def test_known_structure_found_and_medoid_chosen():
    rng = np.random.default_rng(0)
    centres = [np.zeros((30, 3)), np.full((30, 3), 0.2), np.full((30, 3), -0.2)]
    names, trajs, truth = [], [], []
    for c, centre in enumerate(centres):
        for j in range(3):
            names.append(f"H{3 * c + j + 1:02d}")
            trajs.append(centre + rng.normal(0, 0.005, (30, 3)))
            truth.append(c)
    trajs[1] = centres[0]  # exactly at the centre: the medoid of cluster 1
    out = cluster_trajectories(names, trajs)
    assert out["k"] == 3
    assert out["labels"] == (1, 1, 1, 2, 2, 2, 3, 3, 3)
    assert out["representatives"][1] == "H02"
    forced = cluster_trajectories(names, trajs, k=2)
    assert forced["k"] == 2 and forced["k_chosen_by"] == "given"


def test_linkage_options(tiny):
    r = cluster_movement(tiny, "Fwr_Bck", "L", method="ward")
    assert r.method == "ward"
    with pytest.raises(OptionError, match="ward"):
        cluster_movement(tiny, "Fwr_Bck", "L", method="ward", metric="dtw")
    with pytest.raises(OptionError, match="unknown linkage"):
        cluster_movement(tiny, "Fwr_Bck", "L", method="centroidish")


def test_dtw_option(tiny):
    r = cluster_movement(tiny, "Sd2Sd_Bck", "L", metric="dtw")
    assert r.metric == "dtw" and 2 <= r.k <= 3
    D = r.distances.to_numpy()
    assert (
        np.allclose(D, D.T)
        and (np.diag(D) == 0).all()
        and (D[~np.eye(len(D), dtype=bool)] > 0).all()
    )


def test_too_few_participants():
    with pytest.raises(DatasetError, match="at least 3"):
        cluster_trajectories(["H01", "H02"], [np.zeros((30, 3)), np.ones((30, 3))])


def test_dendrogram_png(tiny, tmp_path):
    r = cluster_movement(tiny, "Fwr_Bck", "L")
    path = plot_dendrogram(r, tmp_path / "d.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
