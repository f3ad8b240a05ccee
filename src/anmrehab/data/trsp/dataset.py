"""A TRSP dataset in memory: :class:`Trial` records and the :class:`Dataset` that finds them,
and the names of the files of the real layout (docs/trsp.md)."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from anmrehab.data.trsp.constants import DT, JOINT_INDEX, MOVEMENTS, N_JOINTS, SIDES
from anmrehab.data.trsp.names import (
    TaskName,
    normalise_compensation,
    normalise_movement,
    normalise_side,
    normalise_subject,
)
from anmrehab.errors import DatasetError

__all__ = [
    "DATA_FOLDER",
    "DEMOGRAPHICS_FILE",
    "LABELS_FILE",
    "POSITIONS_FILE",
    "SYNTHETIC_MARKER",
    "Dataset",
    "Trial",
    "expected_tasks",
]

POSITIONS_FILE = "Joint_Positions.csv"
LABELS_FILE = "Labels.csv"
#: A file of this name beside ``data_new/`` marks the tree as synthetic (see :mod:`.synth`).
SYNTHETIC_MARKER = "SYNTHETIC.json"
DEMOGRAPHICS_FILE = "demographics.csv"
DATA_FOLDER = "data_new"

_ANY = object()


@dataclass(frozen=True, eq=False)
class Trial:
    """One trial folder: 5 repetitions of one movement, recorded continuously.

    ``positions`` is (frames, 25, 3) in Kinect camera space (metres, joint order
    :data:`~anmrehab.data.trsp.constants.JOINTS`); ``labels`` holds one code per frame
    (:data:`~anmrehab.data.trsp.constants.LABELS`). Both arrays are read-only.
    """

    subject: str
    group: str
    movement: str
    compensation: str | None
    side: str
    repeat: int | None
    positions: np.ndarray
    labels: np.ndarray
    dt: float = DT
    path: Path | None = None

    def __post_init__(self):
        pos = np.array(self.positions, dtype=np.float64)
        lab = np.array(self.labels, dtype=np.int64)
        if pos.ndim != 3 or pos.shape[1:] != (N_JOINTS, 3):
            raise DatasetError(
                f"{self.name}: positions must be (frames, {N_JOINTS}, 3), got {pos.shape}"
            )
        if lab.shape != (pos.shape[0],):
            raise DatasetError(
                f"{self.name}: {lab.shape} labels for {pos.shape[0]} frames; need one per frame"
            )
        pos.setflags(write=False)
        lab.setflags(write=False)
        object.__setattr__(self, "positions", pos)
        object.__setattr__(self, "labels", lab)

    @property
    def task(self) -> TaskName:
        return TaskName(self.movement, self.side, self.compensation, self.repeat)

    @property
    def name(self) -> str:
        """``H05_Fwr_Bck_LnFwr_L``, ``P03_Fwr_Bck_L_1``."""
        return f"{self.subject}_{self.task.label}"

    @property
    def n_frames(self) -> int:
        return int(self.positions.shape[0])

    @property
    def duration(self) -> float:
        return self.dt * (self.n_frames - 1)

    def joint(self, name: str) -> np.ndarray:
        """The (frames, 3) track of one joint, by Kinect name (``HandLeft``)."""
        try:
            return self.positions[:, JOINT_INDEX[name], :]
        except KeyError:
            raise DatasetError(
                f"unknown joint {name!r}; the Kinect v2 joints are {', '.join(JOINT_INDEX)}"
            ) from None

    def __repr__(self) -> str:
        return f"Trial({self.name}, {self.group}, {self.n_frames} frames)"


@dataclass(frozen=True, eq=False)
class Dataset:
    """The trials found under ``root`` (the folder of subject folders), with what was odd."""

    trials: tuple[Trial, ...]
    root: Path | None = None
    warnings: tuple[str, ...] = ()
    synthetic: bool = False
    synthetic_info: dict | None = None
    demographics_path: Path | None = None
    _index: dict = field(default_factory=dict, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "trials", tuple(self.trials))
        object.__setattr__(self, "warnings", tuple(self.warnings))
        index = {}
        for t in self.trials:
            key = (t.subject, t.movement, t.side, t.compensation, t.repeat)
            if key in index:
                raise DatasetError(f"two trials for {t.name}; each task may appear once")
            index[key] = t
        object.__setattr__(self, "_index", index)

    def __len__(self) -> int:
        return len(self.trials)

    def __iter__(self) -> Iterator[Trial]:
        return iter(self.trials)

    def subjects(self, group: str | None = None) -> list[str]:
        """Subject codes in order (H01…, P01…); ``group`` is ``healthy``, ``patient`` or None."""
        if group not in (None, "healthy", "patient"):
            raise DatasetError(f"unknown group {group!r}; choose healthy or patient")
        subs = {t.subject for t in self.trials if group is None or t.group == group}
        return sorted(subs)

    def find(
        self,
        subject: str | None = None,
        movement: str | None = None,
        side: str | None = None,
        compensation=_ANY,
        repeat=_ANY,
        group: str | None = None,
    ) -> list[Trial]:
        """Trials matching every given field (``compensation=None`` means normal movements)."""
        if group not in (None, "healthy", "patient"):
            raise DatasetError(f"unknown group {group!r}; choose healthy or patient")
        subject = None if subject is None else normalise_subject(subject)
        movement = None if movement is None else normalise_movement(movement)
        side = None if side is None else normalise_side(side)
        if compensation is not _ANY:
            compensation = normalise_compensation(compensation)
        out = []
        for t in self.trials:
            if subject is not None and t.subject != subject:
                continue
            if group is not None and t.group != group:
                continue
            if movement is not None and t.movement != movement:
                continue
            if side is not None and t.side != side:
                continue
            if compensation is not _ANY and t.compensation != compensation:
                continue
            if repeat is not _ANY and t.repeat != repeat:
                continue
            out.append(t)
        return out

    def get(
        self,
        subject: str,
        movement: str,
        side: str,
        compensation: str | None = None,
        repeat: int | None = None,
    ) -> Trial:
        """The one trial with exactly these fields, or DatasetError listing what is available."""
        code = normalise_subject(subject)
        key = (
            code,
            normalise_movement(movement),
            normalise_side(side),
            normalise_compensation(compensation),
            repeat,
        )
        trial = self._index.get(key)
        if trial is not None:
            return trial
        wanted = TaskName(key[1], key[2], key[3], key[4]).folder
        if code not in self.subjects():
            have = ", ".join(self.subjects()) or "none"
            raise DatasetError(f"no subject {code} in {self._where()}; subjects found: {have}")
        have = ", ".join(t.task.folder for t in self.find(subject=code)) or "none"
        raise DatasetError(
            f"{code} has no task {wanted} in {self._where()}; tasks found for {code}: {have}"
        )

    def tasks(self, subject: str) -> list[str]:
        """The canonical task folder names present for ``subject``."""
        return [t.task.folder for t in self.find(subject=subject)]

    def missing(self) -> dict[str, list[str]]:
        """Per subject, the expected tasks (:func:`expected_tasks`) that are absent.

        A patient's task counts as present when its plain folder or any repeat exists.
        """
        out = {}
        for s in self.subjects():
            group = "healthy" if s.startswith("H") else "patient"
            have = {(t.movement, t.side, t.compensation) for t in self.find(subject=s)}
            gaps = [
                TaskName(m, side, c).folder
                for (m, side, c) in expected_tasks(group)
                if (m, side, c) not in have
            ]
            out[s] = gaps
        return out

    def warnings_for(self, movement: str, side: str) -> list[str]:
        """The loader's warnings (trimmed frames or labels, skipped folders) about trials of
        ``movement`` with ``side``: those naming one of their folders or, for a skipped
        folder, its task."""
        movement, side = normalise_movement(movement), normalise_side(side)
        paths = [str(t.path) for t in self.find(movement=movement, side=side) if t.path]
        return [
            w
            for w in self.warnings
            if any(p in w for p in paths)
            or ("skipped" in w and f"_{movement}" in w and f"_{side}" in w)
        ]

    def demographics(self):
        """``demographics.csv`` beside ``data_new`` as a DataFrame, or None when absent."""
        if self.demographics_path is None:
            return None

        return pd.read_csv(self.demographics_path, comment="#")

    def _where(self) -> str:
        return str(self.root) if self.root is not None else "the dataset"


def expected_tasks(group: str) -> list[tuple[str, str, str | None]]:
    """The tasks every subject of ``group`` should have: both movements on both arms, and
    for healthy participants the LnFwr compensation of each (paper §4.2)."""
    normal = [(m, s, None) for m in MOVEMENTS for s in SIDES]
    if group == "healthy":
        return normal + [(m, s, "LnFwr") for m in MOVEMENTS for s in SIDES]
    return normal
