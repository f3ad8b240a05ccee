"""One writer per output folder: a lock that a second run on the same ``--out`` meets at once.

The lock is an advisory ``flock`` on a small file named after the folder's real path, in a
folder of locks shared by every user of the machine (``anmrehab-locks`` in the temporary
folder, sticky and writable by all, like ``/tmp`` itself), so the output folder holds no lock
file of its own and two users writing one folder still exclude each other. The lock files are
never removed (removing one would let two runs hold "the" lock at once); each is empty.

A process takes a folder's lock once and keeps it until :func:`release` or until it exits
(the kernel drops it then, ``kill -9`` included); taking it again in the same process is a
no-op, so the command line can take it before any work and the library writer again.
"""

from __future__ import annotations

import errno
import fcntl
import hashlib
import os
import tempfile
from pathlib import Path

from anmrehab.errors import OptionError

__all__ = ["LOCKS", "acquire", "held", "lock_folder", "release"]

#: The folder of locks (module docstring); ``ANMREHAB_LOCK_DIR`` moves it (e.g. onto a disk
#: that every machine writing the same network folder shares).
LOCKS = "anmrehab-locks"

_held: dict[str, int] = {}


def lock_folder() -> Path:
    """Where the lock files are (made on first use, sticky and writable by everyone)."""
    custom = os.environ.get("ANMREHAB_LOCK_DIR")
    path = Path(custom) if custom else Path(tempfile.gettempdir()) / LOCKS
    if not path.is_dir():
        try:
            path.mkdir(parents=True, exist_ok=True)
            if not custom:
                os.chmod(path, 0o1777)
        except OSError:
            pass
    return path


def _key(folder: Path) -> str:
    return os.path.realpath(os.path.abspath(folder))


def held(folder: Path) -> bool:
    """Whether this process holds ``folder``'s lock."""
    return _key(folder) in _held


def acquire(folder: Path, *, option: str = "--out", shown=None) -> None:
    """Take ``folder``'s lock, or raise :class:`OptionError` if another run holds it. Where
    no lock can be made (the folder of locks is not writable), the run goes on unlocked."""
    key = _key(folder)
    if key in _held:
        return
    name = hashlib.blake2b(key.encode("utf-8", "surrogateescape"), digest_size=16).hexdigest()
    path = lock_folder() / f"{name}.lock"
    try:
        fd = os.open(path, os.O_RDONLY | os.O_CREAT | os.O_CLOEXEC, 0o444)
    except OSError:
        try:
            fd = os.open(path, os.O_RDONLY | os.O_CLOEXEC)
        except OSError:
            return  # no place for locks: not worth refusing the run for
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        os.close(fd)
        if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
            raise OptionError(
                f"{option} {shown if shown is not None else folder}: another anmrehab run is "
                f"writing this folder now; wait for it to finish, or give another folder"
            ) from None
        return  # the file system takes no locks (some network disks)
    _held[key] = fd


def release(folder: Path) -> None:
    """Let go of ``folder``'s lock (nothing if this process does not hold it)."""
    fd = _held.pop(_key(folder), None)
    if fd is not None:
        try:
            fcntl.flock(fd, fcntl.LOCK_UN)  # for forked workers that share the descriptor too
        finally:
            os.close(fd)
