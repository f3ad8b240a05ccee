"""What a plan is made from: the patient's movement where it starts, the matched healthy
participant's normal movement where it ends, the shoulder tracks, the body frame and the
learner's bounds, however they were read (:mod:`.trsp`, :mod:`.recordings`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anmrehab.data.trajectory import Trajectory
from anmrehab.data.trsp import Bounds
from anmrehab.plan.source.frame import BodyFrame
from anmrehab.rehab.clustering import ClusterResult
from anmrehab.rehab.matching import MatchResult

__all__ = ["PlanSource"]


@dataclass
class PlanSource:
    """Everything a plan is made from, checked."""

    patient: str
    movement: str
    side: str
    healthy: str  # the matched healthy participant
    distance: float  # patient ↔ matched participant's compensatory movement
    metric: str
    passed_over: list[str]  # nearer participants without the normal movement on this arm
    ranking: list[tuple[str, float]]  # (healthy, distance), nearest first, NaN left out
    patient_movement: Trajectory  # where the plan starts
    healthy_compensatory: Trajectory
    healthy_normal: Trajectory  # where it ends
    patient_shoulder: np.ndarray  # (N, 3) central shoulder track, same frame as the hand
    healthy_shoulder: np.ndarray
    frame: BodyFrame  # the patient's
    bounds: Bounds
    bounds_scope: str
    synthetic: bool
    synthetic_info: dict | None = None
    root: str = ""
    kind: str = "trsp"  # where the recordings came from: "trsp" or "recordings"
    match: MatchResult | None = None  # the whole patients × healthy matrix (Table 20)
    clusters: ClusterResult | None = None  # the healthy group's clustering (Fig. 12)
    warnings: tuple[str, ...] = ()  # what the loader trimmed or skipped in this task's trials

    @property
    def task(self) -> str:
        return f"{self.movement}_{self.side}"
