"""End-points, segmentation into repetitions, central trajectories, bounds."""

import warnings

import numpy as np
import pytest

from anmrehab.data.trajectory import Trajectory
from anmrehab.data.trsp import (
    TaskName,
    Trial,
    TRSPWarning,
    central_trajectory,
    centrals,
    coordinate_bounds,
    dataset_bounds,
    endpoint,
    load_dataset,
    segment_repetitions,
)
from anmrehab.data.trsp.constants import JOINT_INDEX
from anmrehab.data.trsp.synth import plan, synth_trial


def _as_trial(st):
    t = st.task
    group = "healthy" if st.subject[0] == "H" else "patient"
    return Trial(st.subject, group, t.movement, t.compensation, t.side, t.repeat,
                 st.positions, st.labels)  # fmt: skip


@pytest.fixture(scope="module")
def tiny(tiny_trsp):
    return load_dataset(tiny_trsp)


def test_endpoint_is_the_moving_hand():
    st = synth_trial(0, "H01", TaskName("Sd2Sd_Bck", "R"))
    tr = _as_trial(st)
    raw = endpoint(tr, reference="camera", despike=1)
    assert np.array_equal(raw, st.positions[:, JOINT_INDEX["HandRight"]])
    rel = endpoint(tr)
    assert abs(np.median(rel[:, 2])) < 0.6  # relative to SpineBase, not 2–3 m away


@pytest.mark.parametrize("seed", [0, 1])
def test_segmentation_recovers_known_boundaries(seed):
    checked = 0
    for subject, task in plan("tiny"):
        st = synth_trial(seed, subject, task, profile="tiny")
        with warnings.catch_warnings():
            warnings.simplefilter("error", TRSPWarning)
            seg = segment_repetitions(endpoint(_as_trial(st)), name=subject)
        assert seg.method == "peaks" and len(seg.bounds) == 5
        truth = np.array(st.boundaries)
        err = np.abs(np.array(seg.bounds) - truth)
        length = (truth[:, 1] - truth[:, 0])[:, None]
        # thresholding at 5 % of the excursion trims the slow ends of minimum-jerk reaches
        assert (err <= np.maximum(0.25 * length, 4)).all(), (subject, task, seg.bounds, truth)
        checked += 1
    assert checked == len(plan("tiny"))


def test_segmentation_full_profile_patients():
    # slow, shorter, tremulous affected-side reaches of every patient
    for subject in ("P01", "P02", "P05", "P09"):
        from anmrehab.data.trsp.constants import AFFECTED_SIDE

        task = TaskName("Fwr_Bck", AFFECTED_SIDE[subject])
        if subject == "P05":
            task = TaskName("Sd2Sd_Bck", "L")
        st = synth_trial(2, subject, task)
        seg = segment_repetitions(endpoint(_as_trial(st)))
        truth = np.array(st.boundaries)
        length = (truth[:, 1] - truth[:, 0])[:, None]
        assert (np.abs(np.array(seg.bounds) - truth) <= 0.25 * length).all()


def test_fallback_equal_split_warns():
    rng = np.random.default_rng(0)
    flat = rng.normal(0, 0.001, (300, 3))
    with pytest.warns(TRSPWarning, match="equal parts"):
        seg = segment_repetitions(flat, name="flat")
    assert seg.method == "equal"
    assert seg.bounds[0] == (0, 60) and seg.bounds[-1] == (240, 300)


def test_too_many_peaks_keeps_most_prominent():
    t = np.arange(600) / 30
    s = np.sin(2 * np.pi * t / 3.0 - np.pi / 2) * 0.5 + 0.5  # 6+ peaks
    s[s.size // 2 :] *= 0.5
    pts = np.stack([s * 0.3, 0 * s, 0 * s], axis=1)
    with pytest.warns(TRSPWarning, match="most prominent"):
        seg = segment_repetitions(pts)
    assert len(seg.bounds) == 5


def test_central_trajectory(tiny):
    tr = tiny.get("H01", "Fwr_Bck", "L")
    c = central_trajectory(tr)
    assert isinstance(c, Trajectory) and c.points.shape == (30, 3)
    assert c.name == "H01_Fwr_Bck_L_central"
    assert 0.5 / 29 < c.dt < 3.0 / 29  # mean repetition duration / 29
    # the middle of a repetition is the far point: farther from the start than the ends
    d = np.linalg.norm(c.points - c.points[0], axis=1)
    assert d[10:20].max() > 0.1 and d[-1] < 0.05
    pooled = central_trajectory(tiny.find(subject="P01", movement="Fwr_Bck", side="R"))
    assert pooled.name == "P01_Fwr_Bck_R_central"


def test_centrals_and_bounds(tiny):
    cs = centrals(tiny, group="healthy", compensation=None)
    assert ("H02", "Fwr_Bck", "R", None) not in cs
    assert ("H01", "Sd2Sd_Bck", "R", None) in cs
    assert all(v.points.shape == (30, 3) for v in cs.values())
    b = dataset_bounds(tiny)
    allp = np.concatenate([v.points for v in centrals(tiny).values()])
    assert (b.lo < allp.min(0)).all() and (b.hi > allp.max(0)).all()
    u = b.normalise(allp)
    assert u.min() > 0 and u.max() < 1
    assert np.allclose(b.denormalise(u), allp)
    tight = coordinate_bounds([np.array([[0, 0, 0], [1, 2, 0]])], margin=0.1)
    assert np.allclose(tight.lo, [-0.1, -0.2, -0.006]) and np.allclose(tight.hi, [1.1, 2.2, 0.006])
