"""Patients against healthy LnFwr movements (Table 20, Fig. 13)."""

import numpy as np
import pytest

from anmrehab.data.trsp import load_dataset
from anmrehab.errors import DatasetError
from anmrehab.rehab.matching import match_patients, nan_euclidean, plot_heatmap


@pytest.fixture(scope="module")
def tiny(tiny_trsp):
    return load_dataset(tiny_trsp)


def test_matrix_shape_and_missing_cells_stay_nan(tiny):
    r = match_patients(tiny, "Sd2Sd_Bck", "L")  # P01 has no Sd2Sd_Bck_L trial
    M = r.distances
    assert list(M.index) == ["P01", "P04"] and list(M.columns) == ["H01", "H02", "H03", "H04"]
    assert M.loc["P01"].isna().all()
    assert (M.loc["P04"] > 0).all()
    near = r.nearest().set_index("patient")
    assert near.loc["P01", "n_compared"] == 0 and np.isnan(near.loc["P01", "distance"])
    assert near.loc["P04", "nearest"] == M.loc["P04"].idxmin()
    assert "P01" not in r.clustered and r.row_order()[-1] == "P01"
    assert r.row_linkage is None  # one patient with values: nothing to cluster
    both = match_patients(tiny, "Fwr_Bck", "L")
    assert both.clustered == ("P01", "P04") and both.row_linkage.shape == (1, 4)


def test_repeats_are_pooled(tiny):
    r = match_patients(tiny, "Fwr_Bck", "R")  # P01 has Rch_Fwr_Bck_R_1 and _2
    assert r.distances.loc["P01"].notna().all()
    # H02 has a right-arm LnFwr trial even without right-arm normal movements
    assert r.distances["H02"].notna().all()


def test_dtw_metric(tiny):
    e = match_patients(tiny, "Fwr_Bck", "L")
    d = match_patients(tiny, "Fwr_Bck", "L", metric="dtw")
    assert d.metric == "dtw"
    assert d.distances.notna().to_numpy().sum() == e.distances.notna().to_numpy().sum()
    assert not np.allclose(d.distances.to_numpy(), e.distances.to_numpy())


def test_nan_euclidean():
    M = np.array([[1.0, 2.0, np.nan], [1.0, 4.0, 3.0], [np.nan, np.nan, 5.0]])
    D = nan_euclidean(M)
    assert D[0, 1] == pytest.approx(np.sqrt(3 / 2 * 4))
    assert D[1, 2] == pytest.approx(np.sqrt(3 / 1 * 4))
    assert np.isnan(D[0, 2])
    assert np.allclose(D, D.T, equal_nan=True)


def test_needs_both_groups(tiny):
    from anmrehab.data.trsp import Dataset

    healthy_only = Dataset([t for t in tiny.trials if t.group == "healthy"])
    with pytest.raises(DatasetError, match="patients and healthy"):
        match_patients(healthy_only, "Fwr_Bck", "L")
    with pytest.raises(DatasetError, match="compensation"):
        match_patients(tiny, "Fwr_Bck", "L", compensation=None)


def test_heatmap_png(tiny, tmp_path):
    r = match_patients(tiny, "Sd2Sd_Bck", "L")
    path = plot_heatmap(r, tmp_path / "h.png")
    assert path.read_bytes()[:4] == b"\x89PNG"
