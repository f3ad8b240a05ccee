"""What every reader of input files shares: file kinds, size limits and the number grammar.

- **Regular files only.** A device (``/dev/zero``), a pipe or a socket is refused before it is
  opened: reading one could block or never end.
- **Size limits**, each with a default and a way to raise it:

  ============================ ========= =====================================================
  limit                        default   raise it with
  ============================ ========= =====================================================
  rows of a trajectory CSV     20,000    ``--max-rows N`` (``learn``, ``dtw``) or the
                                         environment variable ``ANMREHAB_MAX_ROWS``
  frames of one TRSP trial     20,000    ``ANMREHAB_MAX_FRAMES`` (11 min at 30 Hz)
  ============================ ========= =====================================================

  A file larger than its row limit allows (:data:`BYTES_PER_ROW` a row) is refused before
  it is read. Learning and DTW take time and memory that grow with the square of the
  length, so a longer trajectory is better resampled than read whole.
- **Numbers** are decimal: ``12``, ``-0.5``, ``.5``, ``1e-3``, with ASCII digits. Python's
  ``float`` would also take ``1_0`` (as 10) or other scripts' digits (``١٠``);
  :func:`parse_number` does not. NaN and infinity are refused with their own message.
"""

from __future__ import annotations

import math
import os
import re
import stat
from pathlib import Path

from anmrehab.schema.env import VARIABLES
from anmrehab.schema.env import value as env_value

__all__ = [
    "BYTES_PER_ROW",
    "MAX_FRAMES",
    "MAX_ROWS",
    "check_input_file",
    "max_frames",
    "max_rows",
    "parse_number",
]

#: Default largest number of data rows of a trajectory CSV.
MAX_ROWS = VARIABLES["ANMREHAB_MAX_ROWS"].default
#: Default largest number of frames of one TRSP trial (25 rows each).
MAX_FRAMES = VARIABLES["ANMREHAB_MAX_FRAMES"].default
#: Bytes a row may take on average before a file counts as too large to read.
BYTES_PER_ROW = 256

_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)
_NOT_FINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.ASCII | re.IGNORECASE)


def max_rows() -> int:
    """The row limit of trajectory CSVs: ``ANMREHAB_MAX_ROWS``, else :data:`MAX_ROWS`."""
    return int(env_value("ANMREHAB_MAX_ROWS"))


def max_frames() -> int:
    """The frame limit of TRSP trials: ``ANMREHAB_MAX_FRAMES``, else :data:`MAX_FRAMES`."""
    return int(env_value("ANMREHAB_MAX_FRAMES"))


def parse_number(cell: str) -> float:
    """``cell`` as a float, in the strict grammar of the module docstring.

    Raises ``ValueError`` with ``"not a number"`` or ``"not finite"`` as its message.
    """
    text = cell.strip()
    if _NUMBER.fullmatch(text):
        value = float(text)
        if math.isfinite(value):
            return value
        raise ValueError("not finite")  # e.g. 1e999
    if _NOT_FINITE.fullmatch(text):
        raise ValueError("not finite")
    raise ValueError("not a number")


def check_input_file(path, *, max_bytes: int, raise_with: str, limit: str = "") -> os.stat_result:
    """Check that ``path`` is a regular file of at most ``max_bytes``; return its ``stat``.

    Raises ``ValueError`` with a message (without the path) saying what is wrong and what to
    do; ``limit`` names the limit the size stands for (e.g. ``"20,000 rows"``) and
    ``raise_with`` says how to raise it. Callers turn it into their own error.
    """
    p = Path(path)
    try:
        st = p.stat()
    except FileNotFoundError:
        raise ValueError("no such file; check the path") from None
    except OSError as exc:
        raise ValueError(f"cannot be read ({exc.strerror or exc})") from None
    except ValueError as exc:  # a NUL byte in the path, say
        raise ValueError(f"is not a usable path ({exc})") from None
    if stat.S_ISDIR(st.st_mode):
        raise ValueError("is a folder, not a file")
    if not stat.S_ISREG(st.st_mode):
        kind = (
            "a device"
            if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)
            else "a pipe"
            if stat.S_ISFIFO(st.st_mode)
            else "a socket"
            if stat.S_ISSOCK(st.st_mode)
            else "not a regular file"
        )
        raise ValueError(f"is {kind}, not a regular file; give a file on disk")
    if st.st_size > max_bytes:
        cap = f"{max_bytes / 2**20:,.1f} MiB"
        if limit:  # a file of rows: shorter data, or a higher row limit
            of = f"the most a file of {limit} (the limit) takes is {cap}"
            todo = f"resample it shorter, or {raise_with}" if raise_with else "resample it shorter"
        else:
            of, todo = f"the limit is {cap}", raise_with or "give a smaller file"
        raise ValueError(f"is {st.st_size / 2**20:,.1f} MiB, and {of}; {todo}")
    return st
