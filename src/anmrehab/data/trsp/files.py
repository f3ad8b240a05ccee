"""Reading one TRSP trial folder: ``Joint_Positions.csv`` and ``Labels.csv``.

Files are parsed with numpy's C reader; only on trouble is a file rescanned line by line, so
that the error names the file and the line. Recoverable oddities (a row count that is not a
multiple of 25, a label count different from the frame count) are trimmed with a warning.
A coordinate beyond :data:`MAX_COORDINATE` metres (a Kinect sees a few metres) is refused, so
that no overflow reaches the preprocessing; a folder or file that cannot be read (its
permissions) is one named error.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from anmrehab.data.reading import BYTES_PER_ROW, check_input_file, max_frames, parse_number
from anmrehab.data.trsp.constants import DT, LABELS, N_JOINTS, TRSPWarning
from anmrehab.data.trsp.dataset import LABELS_FILE, POSITIONS_FILE, Trial
from anmrehab.data.trsp.names import TaskName
from anmrehab.errors import DatasetError
from anmrehab.schema.base import show

__all__ = ["MAX_COORDINATE", "read_joint_positions", "read_labels", "read_trial"]

#: The largest coordinate, in metres, a joint position may have.
MAX_COORDINATE = 1000.0


def _find_file(folder: Path, name: str) -> Path | None:
    try:
        exact = folder / name
        if exact.is_file():
            return exact
        for p in folder.iterdir():
            if p.is_file() and p.name.lower() == name.lower():
                return p
    except OSError as exc:
        raise DatasetError(
            f"{folder}: cannot be read ({exc.strerror}); check its permissions"
        ) from None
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
                    vals.append(parse_number(cell))
                except ValueError as exc:
                    bad = (
                        f"is {show(cell.strip())} (NaN and inf are not allowed)"
                        if str(exc) == "not finite"
                        else f"is not a number: {show(cell.strip())}"
                    )
                    raise DatasetError(
                        f"{path}, line {lineno}: column {j + 1} {bad}; {what}"
                    ) from None
            rows.append(vals)
    return np.array(rows, dtype=np.float64).reshape(-1, ncol)


def _read_numbers(path: Path, ncol: int, what: str, max_rows: int) -> np.ndarray:
    """Fast C parsing; on any trouble fall back to the slow scan for a precise message. A
    file that is not a regular file, or holds more than ``max_rows`` rows, is refused."""
    try:
        st = check_input_file(
            path,
            max_bytes=max_rows * BYTES_PER_ROW,
            raise_with=_RAISE,
            limit=f"{max_rows:,} rows",
        )
    except ValueError as exc:
        raise DatasetError(f"{path}: {exc}") from None
    if st.st_size == 0:
        raise DatasetError(f"{path}: is empty; {what}")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # numpy warns on files with no data rows
            arr = np.loadtxt(
                path, delimiter=",", dtype=np.float64, ndmin=2, comments=None, encoding="utf-8-sig"
            )
    except (ValueError, UnicodeDecodeError):
        arr = None
    except OSError as exc:
        raise DatasetError(
            f"{path}: cannot be read ({exc.strerror}); check its permissions"
        ) from None
    if arr is None or arr.shape[1] != ncol or not np.isfinite(arr).all():
        try:
            arr = _scan_numbers(path, ncol, what)
        except UnicodeDecodeError as exc:
            raise DatasetError(f"{path}: not a UTF-8 text file ({exc.reason}); {what}") from None
        except OSError as exc:
            raise DatasetError(f"{path}: cannot be read ({exc.strerror})") from None
    if arr.shape[0] == 0:
        raise DatasetError(f"{path}: holds no data rows; {what}")
    if arr.shape[0] > max_rows:
        raise DatasetError(
            f"{path}: has {arr.shape[0]:,} rows, more than the limit of {max_rows:,} "
            f"({max_rows // N_JOINTS if ncol == 3 else max_rows:,} frames); {_RAISE}"
        )
    return arr


_RAISE = "raise the limit with the variable ANMREHAB_MAX_FRAMES=N (frames per trial)"


def read_joint_positions(path, *, warn=None) -> np.ndarray:
    """Read ``Joint_Positions.csv`` into (frames, 25, 3); a partial last frame is dropped."""
    path = Path(path)
    what = f"expected 3 numbers (x,y,z) per line, {N_JOINTS} lines per frame, no header"
    rows = _read_numbers(path, 3, what, max_frames() * N_JOINTS)
    far = np.abs(rows) > MAX_COORDINATE
    if far.any():
        k, j = np.argwhere(far)[0]
        raise DatasetError(
            f"{path}, line {_physical_line(path, int(k))}: column {j + 1} is {rows[k, j]:g}, "
            f"beyond the ±{MAX_COORDINATE:g} m a joint position can be; {what}"
        )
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
    vals = _read_numbers(path, 1, what, max_frames())[:, 0]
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
