"""Named errors. Every error says what is wrong and what to do about it.

The command line catches :class:`AnmRehabError` and prints its message on one line of stderr,
with exit status 2 and no traceback.
"""

from __future__ import annotations

import errno


class AnmRehabError(Exception):
    """Base class of every error this package raises on purpose."""


class TrajectoryError(AnmRehabError, ValueError):
    """A trajectory (in memory or in a file) is malformed.

    ``path`` is the file, if any; ``line`` is the 1-based line number in the file (the header is
    line 1), if the problem has one.
    """

    def __init__(self, message: str, *, path: str | None = None, line: int | None = None):
        self.path = path
        self.line = line
        where = ""
        if path is not None:
            where = f"{path}"
            if line is not None:
                where += f", line {line}"
            where += ": "
        super().__init__(where + message)


class ShapeError(AnmRehabError, ValueError):
    """An array has the wrong shape or dimension."""


class OptionError(AnmRehabError, ValueError):
    """An option or parameter is out of range or unknown."""


class CheckpointError(AnmRehabError):
    """A checkpoint cannot be used: wrong format version, other parameters, truncated or corrupt."""


class DatasetError(AnmRehabError):
    """A dataset folder is missing, malformed, or lacks what was asked for."""


class MissingExtraError(AnmRehabError, ImportError):
    """An optional dependency is not installed; the message names the extra to install."""


class FigureError(AnmRehabError):
    """A figure could not be drawn; the message names the figure and the cause."""


class WriteError(AnmRehabError, OSError):
    """A file cannot be written: the disk is full, the file system read-only, no permission.
    Nothing half-written is left (see :mod:`anmrehab.atomic`)."""


#: What to do about a write that failed, by ``errno``.
WRITE_FIXES = {
    errno.ENOSPC: "the disk is full: free some space, or write to another --out folder",
    errno.EDQUOT: "the disk quota is used up: free some space, or write elsewhere",
    errno.EROFS: "the file system is read-only: write to another --out folder",
    errno.EACCES: "no permission to write there: write to another --out folder",
    errno.EPERM: "no permission to write there: write to another --out folder",
}


def write_error(path, exc: OSError) -> WriteError:
    """The :class:`WriteError` of ``exc``, raised while writing ``path``."""
    fix = WRITE_FIXES.get(exc.errno or 0, "check the folder and the disk")
    err = WriteError(f"{path}: cannot be written ({exc.strerror or exc}); {fix}")
    err.errno = exc.errno
    return err


class ClusterError(AnmRehabError):
    """A cluster (Dask scheduler or workers) failed or is not what was asked for.

    ``resumable`` is True when the finished runs are kept and the same command, run again,
    resumes where it stopped."""

    def __init__(self, message: str, *, resumable: bool = False):
        self.resumable = resumable
        super().__init__(message)
