"""Read a TRSP folder tree into :class:`Trial` records (docs/trsp.md).

Layout: ``data_new/<SUBJECT>/<TASK>/{Joint_Positions.csv, Labels.csv}``. :func:`load_dataset`
accepts the folder that holds ``data_new``, ``data_new`` itself, or any folder of subject
folders. Subject and task folders are found by parsing their names (:mod:`.names`), never from
a fixed list; a folder whose name does not parse is skipped with a :class:`TRSPWarning`.

One trial folder is read by :mod:`.files`; malformed content raises :class:`DatasetError`
naming the file and the line. (:class:`Trial`, :class:`Dataset` and the file names are in
:mod:`.dataset`; they are importable from here too.)
"""

from __future__ import annotations

import json
import os
import warnings
from pathlib import Path

from anmrehab.data.trsp.constants import TRSPWarning
from anmrehab.data.trsp.dataset import (
    DATA_FOLDER,
    DEMOGRAPHICS_FILE,
    LABELS_FILE,
    POSITIONS_FILE,
    SYNTHETIC_MARKER,
    Dataset,
    Trial,
    expected_tasks,
)
from anmrehab.data.trsp.files import read_joint_positions, read_labels, read_trial
from anmrehab.data.trsp.names import (
    SUBJECT_GRAMMAR,
    TASK_GRAMMAR,
    TaskName,
    parse_subject,
    parse_task,
)
from anmrehab.errors import DatasetError
from anmrehab.schema.files import SyntheticMarker, parse_json

__all__ = [
    "DATA_FOLDER",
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
    "read_trial",
]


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
    try:
        return _locate(p, expected)
    except PermissionError as exc:
        raise DatasetError(
            f"{exc.filename or p}: cannot be read ({exc.strerror}); check its permissions"
        ) from None


def _locate(p: Path, expected: str) -> tuple[Path, Path]:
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


def _children(folder: Path) -> list[Path]:
    try:
        return sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith("."))
    except OSError as exc:
        raise DatasetError(
            f"{folder}: cannot be read ({exc.strerror}); check its permissions"
        ) from None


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
            if marker.stat().st_size > MAX_MARKER_BYTES:
                raise ValueError(f"larger than {MAX_MARKER_BYTES // 1024} KiB")
            data = marker.read_bytes()
            parse_json(data, SyntheticMarker)
            info = json.loads(data)
        except (OSError, ValueError, RecursionError) as exc:
            why = exc.strerror if isinstance(exc, OSError) else exc
            warn(f"{marker}: unreadable ({why}); the data is still treated as synthetic")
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


#: The largest SYNTHETIC.json read (the generator's is about 1 KiB).
MAX_MARKER_BYTES = 1 << 20


def _find_marker(subjects_dir: Path, container: Path) -> Path | None:
    for folder in (container, subjects_dir):
        m = folder / SYNTHETIC_MARKER
        if m.is_file():
            return m
    return None
