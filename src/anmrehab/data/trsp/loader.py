"""Read a TRSP folder tree into :class:`Trial` records (SPEC §5).

Layout: ``data_new/<SUBJECT>/<TASK>/{Joint_Positions.csv, Labels.csv}``. :func:`load_dataset`
accepts the folder that holds ``data_new``, ``data_new`` itself, or any folder of subject
folders. Subject and task folders are found by parsing their names (:mod:`.names`), never from
a fixed list; a folder whose name does not parse is skipped with a :class:`TRSPWarning`.

Recoverable oddities (a row count that is not a multiple of 25, a label count different from
the frame count) are trimmed with a warning. Malformed content raises :class:`DatasetError`
naming the file and the line.
"""

from __future__ import annotations

import json
import os
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from anmrehab.data.trsp.constants import (
    DT,
    JOINT_INDEX,
    LABELS,
    MOVEMENTS,
    N_JOINTS,
    SIDES,
    TRSPWarning,
)
from anmrehab.data.trsp.names import (
    SUBJECT_GRAMMAR,
    TASK_GRAMMAR,
    TaskName,
    normalise_compensation,
    normalise_movement,
    normalise_side,
    normalise_subject,
    parse_subject,
    parse_task,
)
from anmrehab.errors import DatasetError

__all__ = [
    "DEMOGRAPHICS_FILE",
    "LABELS_FILE",
    "POSITIONS_FILE",
    "SYNTHETIC_MARKER",
    "Dataset",
    "Trial",
    "expected_tasks",
    "load_dataset",
    "locate",
    "read_joint_positions",
    "read_labels",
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


# --------------------------------------------------------------------------- locating


def _summary(folder: Path, limit: int = 6) -> str:
    try:
        entries = sorted(p.name + ("/" if p.is_dir() else "") for p in folder.iterdir())
    except OSError as exc:
        return f"an unreadable folder ({exc.strerror})"
    if not entries:
        return "an empty folder"
    shown = ", ".join(entries[:limit])
    more = f" and {len(entries) - limit} more" if len(entries) > limit else ""
    return f"{len(entries)} entr{'y' if len(entries) == 1 else 'ies'}: {shown}{more}"


def _has_subject_folders(folder: Path) -> bool:
    try:
        return any(p.is_dir() and parse_subject(p.name) is not None for p in folder.iterdir())
    except OSError:
        return False


def locate(path) -> tuple[Path, Path]:
    """Return ``(subjects_folder, container)`` for a path given by the user.

    ``subjects_folder`` holds the subject folders; ``container`` is where ``SYNTHETIC.json``
    and ``demographics.csv`` live (the folder holding ``data_new``).
    """
    p = Path(os.path.abspath(path))  # normalise "." and ".." so that the parent is right
    expected = (
        f"expected the folder that holds {DATA_FOLDER}/, the {DATA_FOLDER} folder itself, "
        f"or a folder of subject folders named {SUBJECT_GRAMMAR}"
    )
    if not p.exists():
        raise DatasetError(f"{p}: no such folder; {expected}")
    if not p.is_dir():
        raise DatasetError(f"{p}: is a file, not a folder; {expected}")
    inner = p / DATA_FOLDER
    if inner.is_dir():
        subjects, container = inner, p
    elif p.name.lower() == DATA_FOLDER or _has_subject_folders(p):
        subjects, container = p, p.parent
    else:
        raise DatasetError(f"{p}: not a TRSP folder; {expected}; found {_summary(p)}")
    if not _has_subject_folders(subjects):
        raise DatasetError(
            f"{subjects}: holds no subject folders; {expected}; found {_summary(subjects)}"
        )
    return subjects, container


# --------------------------------------------------------------------------- reading files


def _find_file(folder: Path, name: str) -> Path | None:
    exact = folder / name
    if exact.is_file():
        return exact
    for p in folder.iterdir():
        if p.is_file() and p.name.lower() == name.lower():
            return p
    return None


def _scan_numbers(path: Path, ncol: int, what: str) -> np.ndarray:
    """Slow line-by-line reading that finds the first bad line; raises DatasetError."""
    rows = []
    with open(path, encoding="utf-8-sig", newline="") as fh:
        for lineno, line in enumerate(fh, start=1):
            if not line.strip():
                continue
            cells = line.rstrip("\r\n").split(",")
            if len(cells) != ncol:
                raise DatasetError(f"{path}, line {lineno}: has {len(cells)} column(s); {what}")
            vals = []
            for j, cell in enumerate(cells):
                try:
                    v = float(cell)
                except ValueError:
                    raise DatasetError(
                        f"{path}, line {lineno}: column {j + 1} is not a number: "
                        f"{cell.strip()!r}; {what}"
                    ) from None
                if not np.isfinite(v):
                    raise DatasetError(
                        f"{path}, line {lineno}: column {j + 1} is {cell.strip()} "
                        f"(NaN and inf are not allowed); {what}"
                    )
                vals.append(v)
            rows.append(vals)
    return np.array(rows, dtype=np.float64).reshape(-1, ncol)


def _read_numbers(path: Path, ncol: int, what: str) -> np.ndarray:
    """Fast C parsing; on any trouble fall back to the slow scan for a precise message."""
    try:
        if path.stat().st_size == 0:
            raise DatasetError(f"{path}: is empty; {what}")
    except OSError as exc:
        raise DatasetError(f"{path}: cannot be read ({exc.strerror})") from None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # numpy warns on files with no data rows
            arr = np.loadtxt(
                path, delimiter=",", dtype=np.float64, ndmin=2, comments=None, encoding="utf-8-sig"
            )
    except (ValueError, UnicodeDecodeError):
        arr = None
    if arr is None or arr.shape[1] != ncol or not np.isfinite(arr).all():
        try:
            arr = _scan_numbers(path, ncol, what)
        except UnicodeDecodeError as exc:
            raise DatasetError(f"{path}: not a UTF-8 text file ({exc.reason}); {what}") from None
    if arr.shape[0] == 0:
        raise DatasetError(f"{path}: holds no data rows; {what}")
    return arr


def read_joint_positions(path, *, warn=None) -> np.ndarray:
    """Read ``Joint_Positions.csv`` into (frames, 25, 3); a partial last frame is dropped."""
    path = Path(path)
    what = f"expected 3 numbers (x,y,z) per line, {N_JOINTS} lines per frame, no header"
    rows = _read_numbers(path, 3, what)
    extra = rows.shape[0] % N_JOINTS
    if extra:
        _emit(
            warn,
            f"{path}: {rows.shape[0]} rows is not a multiple of {N_JOINTS} joints; "
            f"dropped the last {extra} row(s) (a partial frame)",
        )
        rows = rows[: rows.shape[0] - extra]
    if rows.shape[0] == 0:
        raise DatasetError(f"{path}: holds less than one frame ({N_JOINTS} rows); {what}")
    return rows.reshape(-1, N_JOINTS, 3)


def read_labels(path) -> np.ndarray:
    """Read ``Labels.csv``: one integer code per line (1 none, 2 ShElev, 3 TrRot, 4 LnFwr)."""
    path = Path(path)
    codes = ", ".join(f"{k} {v}" for k, v in LABELS.items())
    what = f"expected one integer label per line ({codes})"
    vals = _read_numbers(path, 1, what)[:, 0]
    bad = (vals != np.round(vals)) | ~np.isin(np.round(vals), list(LABELS))
    if bad.any():
        k = int(np.argmax(bad))
        lineno = _physical_line(path, k)
        raise DatasetError(f"{path}, line {lineno}: label {vals[k]:g} is not a valid code; {what}")
    return vals.astype(np.int64)


def _physical_line(path: Path, k: int) -> int:
    """1-based line number of the k-th non-blank line."""
    seen = -1
    with open(path, encoding="utf-8-sig") as fh:
        for lineno, line in enumerate(fh, start=1):
            if line.strip():
                seen += 1
                if seen == k:
                    return lineno
    return k + 1


def _emit(warn, message: str) -> None:
    if warn is None:
        warnings.warn(message, TRSPWarning, stacklevel=3)
    else:
        warn(message)


def read_trial(folder, subject: str, task: TaskName, *, warn=None) -> Trial:
    """Read one trial folder; ``subject`` is a canonical code, ``task`` a parsed name."""
    folder = Path(folder)
    found = {}
    for name in (POSITIONS_FILE, LABELS_FILE):
        f = _find_file(folder, name)
        if f is None:
            raise DatasetError(
                f"{folder}: no {name}; a trial folder holds {POSITIONS_FILE} and {LABELS_FILE}"
            )
        found[name] = f
    positions = read_joint_positions(found[POSITIONS_FILE], warn=warn)
    labels = read_labels(found[LABELS_FILE])
    nf, nl = positions.shape[0], labels.shape[0]
    if nf != nl:
        n = min(nf, nl)
        _emit(
            warn,
            f"{folder}: {nl} labels for {nf} frames; trimmed both to the first {n} frames",
        )
        positions, labels = positions[:n], labels[:n]
    group = "healthy" if subject.startswith("H") else "patient"
    return Trial(
        subject=subject,
        group=group,
        movement=task.movement,
        compensation=task.compensation,
        side=task.side,
        repeat=task.repeat,
        positions=positions,
        labels=labels,
        dt=DT,
        path=folder,
    )


# --------------------------------------------------------------------------- the whole tree


def _children(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith("."))


def load_dataset(path, *, strict: bool = True) -> Dataset:
    """Load every parseable trial under ``path`` (see :func:`locate` for accepted shapes).

    Warnings (skipped names, trimmed files) are issued as :class:`TRSPWarning` and also kept
    in :attr:`Dataset.warnings`. With ``strict=False`` a trial folder that cannot be read
    (missing file, malformed content) is skipped with a warning instead of raising.
    """
    subjects_dir, container = locate(path)
    collected: list[str] = []

    def warn(message: str) -> None:
        collected.append(message)
        warnings.warn(message, TRSPWarning, stacklevel=3)

    trials = []
    seen_subjects: dict[str, str] = {}
    for sdir in _children(subjects_dir):
        parsed = parse_subject(sdir.name)
        if parsed is None:
            warn(f"{sdir}: skipped; {sdir.name!r} is not a subject name ({SUBJECT_GRAMMAR})")
            continue
        code = parsed.code
        if code in seen_subjects:
            warn(
                f"{sdir}: skipped; {sdir.name!r} and {seen_subjects[code]!r} both name "
                f"subject {code}, kept {seen_subjects[code]!r}"
            )
            continue
        seen_subjects[code] = sdir.name
        seen_tasks: dict[TaskName, str] = {}
        for tdir in _children(sdir):
            task = parse_task(tdir.name)
            if task is None:
                warn(f"{tdir}: skipped; {tdir.name!r} is not a task name ({TASK_GRAMMAR})")
                continue
            if task in seen_tasks:
                warn(
                    f"{tdir}: skipped; {tdir.name!r} and {seen_tasks[task]!r} are the same "
                    f"task {task.folder}, kept {seen_tasks[task]!r}"
                )
                continue
            seen_tasks[task] = tdir.name
            try:
                trials.append(read_trial(tdir, code, task, warn=warn))
            except DatasetError as exc:
                if strict:
                    raise
                warn(f"skipped trial: {exc}")
    if not trials:
        raise DatasetError(
            f"{subjects_dir}: no readable trial folders; each subject folder should hold task "
            f"folders named {TASK_GRAMMAR}"
        )
    marker = _find_marker(subjects_dir, container)
    info = None
    if marker is not None:
        try:
            info = json.loads(marker.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            warn(f"{marker}: unreadable ({exc}); the data is still treated as synthetic")
            info = {}
    demo = container / DEMOGRAPHICS_FILE
    return Dataset(
        trials=tuple(trials),
        root=subjects_dir,
        warnings=tuple(collected),
        synthetic=marker is not None,
        synthetic_info=info,
        demographics_path=demo if demo.is_file() else None,
    )


def _find_marker(subjects_dir: Path, container: Path) -> Path | None:
    for folder in (container, subjects_dir):
        m = folder / SYNTHETIC_MARKER
        if m.is_file():
            return m
    return None
