"""The Toronto Rehab Stroke Pose (TRSP) dataset: names, loader, synthetic stand-in, preprocessing.

See docs/trsp.md and docs/model.md §13.
"""

from anmrehab.data.trsp.constants import (
    AFFECTED_SIDE,
    COMPENSATIONS,
    DT,
    JOINTS,
    LABELS,
    MOVEMENTS,
    SIDES,
    TRSPWarning,
)
from anmrehab.data.trsp.loader import Dataset, Trial, expected_tasks, load_dataset, locate
from anmrehab.data.trsp.names import (
    SubjectName,
    TaskName,
    normalise_compensation,
    normalise_movement,
    normalise_side,
    normalise_subject,
    parse_subject,
    parse_task,
)
from anmrehab.data.trsp.preprocess import (
    N_POINTS,
    Bounds,
    Segmentation,
    central_trajectory,
    centrals,
    coordinate_bounds,
    dataset_bounds,
    endpoint,
    repetitions,
    segment_repetitions,
)

__all__ = [
    "AFFECTED_SIDE",
    "COMPENSATIONS",
    "DT",
    "JOINTS",
    "LABELS",
    "MOVEMENTS",
    "N_POINTS",
    "SIDES",
    "Bounds",
    "Dataset",
    "Segmentation",
    "SubjectName",
    "TRSPWarning",
    "TaskName",
    "Trial",
    "central_trajectory",
    "centrals",
    "coordinate_bounds",
    "dataset_bounds",
    "endpoint",
    "expected_tasks",
    "load_dataset",
    "locate",
    "normalise_compensation",
    "normalise_movement",
    "normalise_side",
    "normalise_subject",
    "parse_subject",
    "parse_task",
    "repetitions",
    "segment_repetitions",
]
