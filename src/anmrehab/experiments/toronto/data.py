"""What the Toronto experiments learn: per movement and arm, the learner's bounds, the
clustering of the healthy participants' normal movements (Fig. 12), every healthy
participant's LnFwr compensatory and normal central trajectories, and the patients matched to
the healthy LnFwr movements (Table 20, Fig. 13).

The data comes from a TRSP folder, or (:func:`load_or_synthesize` without a path) from the
synthetic stand-in written to a temporary folder; :func:`banner` is the line that says so.
"""

from __future__ import annotations

import hashlib
import tempfile
import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from anmrehab.data.trsp import MOVEMENTS, SIDES, Dataset, TRSPWarning, centrals, load_dataset
from anmrehab.data.trsp.synth import write_synthetic
from anmrehab.errors import DatasetError, OptionError
from anmrehab.plan.request.settings import BOUNDS_SCOPES
from anmrehab.plan.source.trsp import learner_bounds
from anmrehab.rehab.clustering import ClusterResult, cluster_movement
from anmrehab.rehab.matching import MatchResult, match_patients

__all__ = [
    "COMPENSATION",
    "TaskData",
    "TorontoData",
    "banner",
    "load_or_synthesize",
    "prepare",
]

COMPENSATION = "LnFwr"


def load_or_synthesize(
    path=None, *, synth_seed: int = 0, profile: str = "full"
) -> tuple[Dataset, dict]:
    """The dataset at ``path``, or (``path`` None) the synthetic stand-in of ``synth_seed``,
    written to a temporary folder, loaded, and removed. Returns the dataset and a provenance
    dict (``synthetic``, ``source``, ``synthetic_info``)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        if path is not None:
            ds = load_dataset(path)
            source = _source(ds)
        else:
            with tempfile.TemporaryDirectory(prefix="anmrehab-trsp-") as tmp:
                write_synthetic(Path(tmp), seed=synth_seed, profile=profile)
                ds = load_dataset(tmp)
            source = (
                f"synthetic stand-in (anmrehab trsp synth --seed {synth_seed} --profile "
                f"{profile}), generated in a temporary folder"
            )
    info = {
        "synthetic": bool(ds.synthetic),
        "source": source,
        "synthetic_info": ds.synthetic_info if ds.synthetic else None,
    }
    return ds, info


def _source(ds: Dataset) -> str:
    """Where a dataset read from a folder came from: the folder, or (the synthetic stand-in)
    how it was made, which says more than a folder that may be temporary."""
    if not ds.synthetic:
        return str(ds.root)
    si = ds.synthetic_info or {}
    how = " ".join(f"--{k} {si[k]}" for k in ("seed", "profile") if k in si)
    return f"synthetic stand-in (anmrehab trsp synth {how}), read from a folder".replace("  ", " ")


def banner(info: dict) -> str | None:
    """The one line that says the data is synthetic (None for real data)."""
    if not info.get("synthetic"):
        return None
    si = info.get("synthetic_info") or {}
    bits = ", ".join(f"{k} {si[k]}" for k in ("seed", "profile", "generator_version") if k in si)
    return (
        f"SYNTHETIC DATA: a synthetic stand-in for the TRSP recordings ({bits}); these "
        f"results say nothing about real people"
    )


@dataclass
class TaskData:
    """One movement and arm: bounds, clusters and the trajectories the runs learn."""

    movement: str
    side: str
    bounds: np.ndarray  # (2, 3) the learner's, scope ``bounds_scope``
    dataset_bounds: np.ndarray  # (2, 3) the whole dataset's (the bounds comparison)
    clusters: ClusterResult
    normal: dict[str, np.ndarray]  # healthy subject -> (30, 3) central normal movement
    compensatory: dict[str, np.ndarray]  # healthy subject -> (30, 3) central LnFwr movement
    excluded: list[str] = field(default_factory=list)  # clustered, but no LnFwr trial
    match: MatchResult | None = None  # patients × healthy LnFwr (None: no patients)

    @property
    def task(self) -> str:
        return f"{self.movement}_{self.side}"

    def members(self) -> dict[int, tuple[str, list[str]]]:
        """cluster -> (representative, other members that can learn)."""
        tab = self.clusters.table()
        out = {}
        for c, rep in sorted(self.clusters.representatives.items()):
            mem = [
                s
                for s in tab.loc[tab["cluster"] == c, "subject"]
                if s != rep and s in self.compensatory
            ]
            out[int(c)] = (rep, mem)
        return out


@dataclass
class TorontoData:
    tasks: dict[str, TaskData]
    info: dict  # provenance (load_or_synthesize)
    bounds_scope: str

    def digest(self) -> str:
        """A hash of every trajectory and bound the runs use: a resumed reproduction refuses
        a folder made from other data."""
        h = hashlib.sha256()
        for name in sorted(self.tasks):
            td = self.tasks[name]
            h.update(name.encode())
            h.update(np.round(td.bounds, 12).tobytes())
            for d in (td.normal, td.compensatory):
                for s in sorted(d):
                    h.update(s.encode())
                    h.update(np.round(d[s], 12).tobytes())
        return h.hexdigest()[:16]


def _central_points(dataset, mv: str, side: str, compensation) -> dict[str, np.ndarray]:
    cs = centrals(dataset, group="healthy", movement=mv, side=side, compensation=compensation)
    return {k[0]: v.points for k, v in cs.items()}


def prepare(
    dataset: Dataset,
    info: dict,
    *,
    bounds_scope: str = "movement_side",
    movements: Iterable[str] = MOVEMENTS,
    sides: Iterable[str] = SIDES,
) -> TorontoData:
    """Cluster each movement and arm and gather the trajectories (see the module doc)."""
    if bounds_scope not in BOUNDS_SCOPES:
        raise OptionError(f"bounds scope {bounds_scope!r}: choose {', '.join(BOUNDS_SCOPES)}")
    tasks = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        whole = learner_bounds(dataset, "Fwr_Bck", "L", scope="dataset")
        for mv in movements:
            for side in sides:
                clusters = cluster_movement(dataset, mv, side)
                normal = _central_points(dataset, mv, side, None)
                comp = _central_points(dataset, mv, side, COMPENSATION)
                comp = {s: p for s, p in comp.items() if s in normal}
                missing = [s for s in clusters.subjects if s not in comp]
                reps_missing = [r for r in clusters.representatives.values() if r not in comp]
                if reps_missing:
                    raise DatasetError(
                        f"{mv}_{side}: representative(s) {', '.join(reps_missing)} have no "
                        f"{COMPENSATION} trial (Rch_{mv}_{COMPENSATION}_{side}); adaptive "
                        f"learning needs each representative's compensatory movement"
                    )
                b = learner_bounds(dataset, mv, side, scope=bounds_scope)
                try:
                    match = match_patients(dataset, mv, side, compensation=COMPENSATION)
                except DatasetError:  # no patients (or no healthy): nothing to match
                    match = None
                tasks[f"{mv}_{side}"] = TaskData(
                    mv,
                    side,
                    np.stack([b.lo, b.hi]),
                    np.stack([whole.lo, whole.hi]),
                    clusters,
                    normal,
                    comp,
                    missing,
                    match,
                )
    return TorontoData(tasks, info, bounds_scope)
