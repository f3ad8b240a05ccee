"""Atomic file writes: nothing is ever half-written.

Each writer writes a temporary file in the destination folder, flushes it, then renames it over
the destination (``os.replace`` is atomic on POSIX and Windows).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from anmrehab.errors import OptionError

__all__ = [
    "atomic_write_bytes",
    "atomic_write_json",
    "atomic_write_text",
    "output_folder",
    "unwritable",
]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically, with the permissions a plain ``open`` would give."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600 files
        os.replace(tmp, p)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return p


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    return atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path: str | os.PathLike, obj, *, indent: int = 2) -> Path:
    return atomic_write_text(path, json.dumps(obj, indent=indent, sort_keys=False) + "\n")


def output_folder(out: str | os.PathLike) -> Path:
    """The folder ``out`` to write results into, created if missing; :class:`OptionError` if
    it is a file or cannot be created."""
    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise OptionError(
            f"--out {out}: is a file, not a folder; give a folder path (it is created if missing)"
        )
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OptionError(f"--out {out}: cannot create it ({exc.strerror or exc})") from None
    return folder


def unwritable(out, exc: OSError) -> OptionError:
    """The error to raise when writing into ``out`` failed with ``exc``."""
    return OptionError(
        f"--out {out}: cannot write {exc.filename or 'there'} ({exc.strerror or exc})"
    )
