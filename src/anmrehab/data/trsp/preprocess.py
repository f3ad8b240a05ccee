"""From TRSP trials to the 30-point end-point trajectories the experiments use (paper §3.4, §4.2.1).

1. **End-point**: the hand joint of the moving arm (``HandLeft`` for side L, ``HandRight`` for
   R), despiked with a running median (5 frames by default). By default it is expressed
   relative to the trial's median ``SpineBase`` (the pelvis of a seated person hardly moves,
   even when leaning), which removes where the chair stood relative to the camera;
   ``reference="camera"`` keeps raw Kinect camera coordinates.
2. **Segmentation** (:func:`segment_repetitions`): a trial holds 5 repetitions recorded
   continuously. The hand path is smoothed (running median 7 frames, then a Gaussian of
   σ = 3 frames) and projected on its first principal axis, oriented so that rest is low
   (a trial starts and ends at rest: the first and last 10 frames lie below mid-range), and
   scaled to [0, 1] between its 2nd and 98th percentiles. Peaks are found with
   :func:`scipy.signal.find_peaks` (prominence ≥ 0.3, ≥ 0.4 s apart). A repetition starts at
   the last frame before its peak, and ends at the first frame after it, that lies within 5 %
   of the excursion above the rest level on that side (the median of the frames in the lowest
   quarter of the excursion between this peak and the neighbouring one). On minimum-jerk
   reaches this trims the slow first and last ~15 % of each phase's duration.
   With more peaks than repetitions the most prominent are kept; with fewer, or when the hand
   moves less than 3 cm, the trial is split into equal parts. Both cases warn
   (:class:`TRSPWarning`).
3. **Central trajectory** (paper §4.2.1): each repetition is resampled linearly to N = 30
   points (docs/model.md §12) and the central trajectory is their point-wise mean. A patient's
   repeated sessions (``_1``, ``_2``) are pooled. Its ``dt`` is the mean repetition duration
   divided by N − 1.
4. **Bounds** (:func:`coordinate_bounds`): per-axis min/max of the end-point trajectories,
   widened by a margin, which the learner normalises inputs and outputs to.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d, median_filter
from scipy.signal import find_peaks

from anmrehab.data.trajectory import Trajectory, resample
from anmrehab.data.trsp.constants import DT, JOINT_INDEX, TRSPWarning
from anmrehab.data.trsp.dataset import Dataset, Trial
from anmrehab.errors import DatasetError, OptionError

__all__ = [
    "N_POINTS",
    "N_REPS",
    "REFERENCES",
    "Bounds",
    "Segmentation",
    "central_trajectory",
    "centrals",
    "coordinate_bounds",
    "dataset_bounds",
    "endpoint",
    "repetitions",
    "segment_repetitions",
]

#: Points per Toronto trajectory (paper §3.4).
N_POINTS = 30
#: Repetitions per trial (paper §3.3.2, II).
N_REPS = 5
REFERENCES = ("spine_base", "camera")

# Segmentation constants [default]; docs/trsp.md explains them.
_SMOOTH_MEDIAN = 7  # frames: removes 1–3-frame tracking spikes
_SMOOTH_SIGMA = 3.0  # frames: Gaussian smoothing before peak finding
_PROMINENCE = 0.3  # of the 2–98 % range of the projected signal
_MIN_PEAK_GAP = 0.4  # s between two peaks
_EDGE = 0.05  # onset/offset: this share of the rise/fall from the neighbouring valley
_REST_BAND = 0.25  # frames this low (share of the excursion) count as rest for its level
_MIN_EXCURSION = 0.03  # m: a hand moving less than this (2–98 % range) is not reaching
_END_FRAMES = 10  # frames at each end of a trial taken as rest, to orient the signal


def _check_reference(reference: str) -> str:
    if reference not in REFERENCES:
        raise OptionError(f"unknown reference {reference!r}; choose one of {', '.join(REFERENCES)}")
    return reference


def endpoint(trial: Trial, *, reference: str = "spine_base", despike: int = 5) -> np.ndarray:
    """The (frames, 3) end-point of ``trial``: the moving arm's hand joint.

    ``despike`` is the running-median width in frames (1 turns it off).
    """
    _check_reference(reference)
    hand = trial.positions[:, JOINT_INDEX["HandLeft" if trial.side == "L" else "HandRight"]]
    hand = np.array(hand, dtype=np.float64)
    if despike and despike > 1 and hand.shape[0] >= despike:
        hand = median_filter(hand, size=(int(despike), 1), mode="nearest")
    if reference == "spine_base":
        hand = hand - np.median(trial.positions[:, JOINT_INDEX["SpineBase"]], axis=0)
    return hand


@dataclass(frozen=True)
class Segmentation:
    """Repetitions as half-open frame ranges ``[start, stop)``; ``method`` is ``peaks`` or
    ``equal`` (the fallback); ``n_found`` is how many peaks the detector saw."""

    bounds: tuple[tuple[int, int], ...]
    method: str
    n_found: int


def _reach_signal(points: np.ndarray) -> tuple[np.ndarray, float]:
    """The smoothed hand path on its first principal axis, rest low, scaled to ~[0, 1];
    and the 2–98 % range in metres it was scaled by."""
    x = median_filter(points, size=(min(_SMOOTH_MEDIAN, points.shape[0]), 1), mode="nearest")
    x = gaussian_filter1d(x, _SMOOTH_SIGMA, axis=0, mode="nearest")
    c = x - x.mean(axis=0)
    _, _, vt = np.linalg.svd(c, full_matrices=False)
    s = c @ vt[0]
    lo, hi = np.percentile(s, [2, 98])
    k = max(1, min(_END_FRAMES, s.shape[0] // 10))
    ends = np.concatenate([s[:k], s[-k:]])
    if np.mean(ends) > 0.5 * (lo + hi):  # the trial starts and ends at rest: rest is low
        s, lo, hi = -s, -hi, -lo
    span = hi - lo
    return ((s - lo) / span if span > 0 else np.zeros_like(s)), float(span)


def _threshold(side: np.ndarray, peak: float) -> float:
    """Rest level + ``_EDGE`` of the excursion. The rest level is the median of the frames in
    the lowest ``_REST_BAND`` of the excursion (robust to jitter, unlike the minimum)."""
    low = side.min()
    rest = float(np.median(side[side <= low + _REST_BAND * (peak - low)]))
    return rest + _EDGE * (peak - rest)


def segment_repetitions(
    points, *, n_reps: int = N_REPS, dt: float = DT, name: str = "trial"
) -> Segmentation:
    """Split a continuous recording of ``n_reps`` reaches into repetitions (see module doc)."""
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise DatasetError(f"{name}: end-point must be (frames, 3), got {pts.shape}")
    n = pts.shape[0]
    if n < 2 * n_reps:
        raise DatasetError(f"{name}: {n} frames are too few for {n_reps} repetitions")
    s, span = _reach_signal(pts)
    peaks, props = find_peaks(s, prominence=_PROMINENCE, distance=max(1, round(_MIN_PEAK_GAP / dt)))
    n_found = len(peaks)
    if span < _MIN_EXCURSION or n_found < n_reps:
        why = (
            f"the hand moves only {100 * span:.1f} cm"
            if span < _MIN_EXCURSION
            else f"found {n_found} of {n_reps} repetitions"
        )
        warnings.warn(
            f"{name}: {why}; split the trial into {n_reps} equal parts instead",
            TRSPWarning,
            stacklevel=2,
        )
        n_found = n_found if span >= _MIN_EXCURSION else 0
        edges = np.linspace(0, n, n_reps + 1).round().astype(int)
        return Segmentation(tuple(zip(edges[:-1].tolist(), edges[1:].tolist())), "equal", n_found)
    if n_found > n_reps:
        warnings.warn(
            f"{name}: found {n_found} candidate repetitions; kept the {n_reps} most prominent",
            TRSPWarning,
            stacklevel=2,
        )
        keep = np.sort(np.argsort(props["prominences"])[::-1][:n_reps])
        peaks = peaks[keep]
    bounds = []
    for k, pk in enumerate(peaks):
        left = int(peaks[k - 1]) if k > 0 else 0
        right = int(peaks[k + 1]) if k + 1 < len(peaks) else n - 1
        before, after = s[left : pk + 1], s[pk : right + 1]
        thr_l = _threshold(before, s[pk])
        thr_r = _threshold(after, s[pk])
        below = np.nonzero(before <= thr_l)[0]
        start = left + int(below[-1]) if below.size else left
        below = np.nonzero(after <= thr_r)[0]
        stop = int(pk) + int(below[0]) + 1 if below.size else right + 1
        bounds.append((start, stop))
    return Segmentation(tuple(bounds), "peaks", n_found)


def repetitions(
    trial: Trial, *, reference: str = "spine_base", n_reps: int = N_REPS
) -> list[np.ndarray]:
    """The end-point of each repetition of ``trial`` (a list of (frames_k, 3) arrays)."""
    pts = endpoint(trial, reference=reference)
    seg = segment_repetitions(pts, n_reps=n_reps, dt=trial.dt, name=str(trial.path or trial.name))
    return [pts[a:b] for a, b in seg.bounds]


def central_trajectory(
    trials: Trial | Sequence[Trial],
    *,
    n: int = N_POINTS,
    reference: str = "spine_base",
    n_reps: int = N_REPS,
    name: str | None = None,
) -> Trajectory:
    """The point-wise mean of the repetitions of ``trials`` after resampling each to ``n``
    points (paper §4.2.1); several trials (a patient's repeats) are pooled."""
    if isinstance(trials, Trial):
        trials = [trials]
    trials = list(trials)
    if not trials:
        raise DatasetError("central_trajectory: no trials given")
    reps = []
    durations = []
    for t in trials:
        for r in repetitions(t, reference=reference, n_reps=n_reps):
            if r.shape[0] < 2:
                continue
            reps.append(resample(r, n).points)
            durations.append((r.shape[0] - 1) * t.dt)
    if not reps:
        raise DatasetError(f"{trials[0].name}: no usable repetitions")
    mean = np.mean(reps, axis=0)
    first = trials[0]
    if name is None:
        comp = f"_{first.compensation}" if first.compensation else ""
        name = f"{first.subject}_{first.movement}{comp}_{first.side}_central"
    return Trajectory(mean, float(np.mean(durations)) / (n - 1), name)


_ANY = object()


def centrals(
    dataset: Dataset,
    *,
    group: str | None = None,
    movement: str | None = None,
    side: str | None = None,
    compensation=_ANY,
    n: int = N_POINTS,
    reference: str = "spine_base",
) -> dict[tuple[str, str, str, str | None], Trajectory]:
    """Central trajectories keyed by ``(subject, movement, side, compensation)``, repeats
    pooled, for every trial matching the filters (``compensation=None``: normal movements)."""
    kwargs = {} if compensation is _ANY else {"compensation": compensation}
    found = dataset.find(group=group, movement=movement, side=side, **kwargs)
    groups: dict[tuple, list[Trial]] = {}
    for t in found:
        groups.setdefault((t.subject, t.movement, t.side, t.compensation), []).append(t)
    return {
        k: central_trajectory(v, n=n, reference=reference)
        for k, v in sorted(
            groups.items(), key=lambda kv: (kv[0][0], kv[0][1], kv[0][2], kv[0][3] or "")
        )
    }


@dataclass(frozen=True)
class Bounds:
    """Per-axis coordinate bounds ``lo``, ``hi`` (metres), margin included."""

    lo: np.ndarray
    hi: np.ndarray

    def __post_init__(self):
        lo = np.array(self.lo, dtype=np.float64).reshape(3)
        hi = np.array(self.hi, dtype=np.float64).reshape(3)
        if not (hi > lo).all():
            raise DatasetError(f"bounds: need hi > lo on every axis, got lo={lo}, hi={hi}")
        lo.setflags(write=False)
        hi.setflags(write=False)
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    def normalise(self, points) -> np.ndarray:
        """Map points into [0, 1] per axis (points inside the bounds)."""
        return (np.asarray(points, dtype=np.float64) - self.lo) / (self.hi - self.lo)

    def denormalise(self, unit) -> np.ndarray:
        return self.lo + np.asarray(unit, dtype=np.float64) * (self.hi - self.lo)

    def as_dict(self) -> dict:
        return {"lo": self.lo.tolist(), "hi": self.hi.tolist()}


def coordinate_bounds(
    trajectories: Iterable[Trajectory | np.ndarray], *, margin: float = 0.1, min_span: float = 0.01
) -> Bounds:
    """Per-axis min/max over ``trajectories``, each side widened by ``margin`` × the range
    (a range under ``min_span`` metres is first widened to it, around its centre)."""
    if not (np.isfinite(margin) and margin >= 0):
        raise OptionError(f"margin must be ≥ 0, got {margin!r}")
    arrays = [t.points if isinstance(t, Trajectory) else np.asarray(t, float) for t in trajectories]
    if not arrays:
        raise DatasetError("coordinate_bounds: no trajectories given")
    allp = np.concatenate([a.reshape(-1, 3) for a in arrays])
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    mid, span = 0.5 * (lo + hi), np.maximum(hi - lo, min_span)
    lo, hi = mid - 0.5 * span, mid + 0.5 * span
    return Bounds(lo - margin * span, hi + margin * span)


def dataset_bounds(
    dataset: Dataset, *, n: int = N_POINTS, reference: str = "spine_base", margin: float = 0.1
) -> Bounds:
    """Bounds over the central trajectories of every task in ``dataset`` (what the learner
    sees as inputs and targets), widened by ``margin``."""
    return coordinate_bounds(centrals(dataset, n=n, reference=reference).values(), margin=margin)
