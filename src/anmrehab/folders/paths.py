"""Can a path be an output folder: its names, the file system, and the folders that are
never a command's to fill without being asked (the current folder, the home folder and the
folders above them). Every problem is one :class:`OptionError` line."""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from pathlib import Path

from anmrehab.errors import OptionError

__all__ = [
    "NAME_MAX",
    "absolute",
    "check_names",
    "folder_error",
    "is_link",
    "make",
    "probe",
    "special",
]

#: The longest file name most file systems take, in bytes (a fallback for ``pathconf``).
NAME_MAX = 255

_WHY = {
    errno.EACCES: "no permission to write there",
    errno.EPERM: "no permission to write there",
    errno.EROFS: "it is on a read-only file system",
    errno.ENOSPC: "no space left on the device",
    errno.EDQUOT: "the disk quota is used up",
    errno.ENAMETOOLONG: f"a name in it is too long (at most {NAME_MAX} bytes a name)",
    errno.ELOOP: "it goes through a loop of symbolic links",
}


def folder_error(option: str, out, exc: OSError) -> OptionError:
    """The one-line error for an ``OSError`` met while making or writing folder ``out``."""
    path = Path(out)
    code = exc.errno
    if code == errno.ENOTDIR or (code == errno.EEXIST and not is_link(path)):
        blocker = _file_in_the_way(path) or path
        why = f"{blocker} is a file, not a folder; give a folder path (it is created if missing)"
    elif code in (errno.EEXIST, errno.ELOOP) and is_link(path):
        why = (
            "it is a symbolic link that leads nowhere (a loop or a missing target); remove "
            "the link or give another folder"
        )
    elif code in _WHY:
        where = Path(exc.filename or path)
        if not os.path.lexists(where):  # it could not be made: say where it was refused
            where = next((p for p in where.parents if os.path.lexists(p)), where)
            why = f"cannot create it in {where}: {_WHY[code]}; choose a folder you can write to"
        else:
            why = f"cannot write in {where}: {_WHY[code]}; choose a folder you can write to"
    elif code == errno.ENOENT:
        why = (
            f"cannot create it ({exc.filename or path} cannot be made: this location takes "
            f"no new folders); choose a folder on a normal disk"
        )
    else:
        why = f"cannot create or write it ({exc.strerror or exc}); choose another folder"
    return OptionError(f"{option} {out}: {why}")


def is_link(path: Path) -> bool:
    try:
        return stat.S_ISLNK(os.lstat(path).st_mode)
    except OSError:
        return False


def _file_in_the_way(path: Path) -> Path | None:
    """The first part of ``path`` that exists and is not a folder."""
    for part in reversed([path, *path.parents]):
        try:
            if part.exists() and not part.is_dir():
                return part
        except OSError:
            return None
    return None


def absolute(option: str, out) -> Path:
    """``out`` as an absolute path (``..`` folded, links kept); an empty name is refused."""
    raw = os.fspath(out)
    if not raw.strip():
        raise OptionError(
            f"{option} {raw!r}: an empty folder name; give the folder to write, e.g. "
            f"{option} results"
        )
    return Path(os.path.abspath(raw))


def check_names(option: str, out) -> None:
    for part in Path(out).parts:
        if len(os.fsencode(part)) > NAME_MAX:
            raise OptionError(
                f"{option} {str(out)[:40]}…: the name {part[:20]}… is {len(os.fsencode(part))} "
                f"bytes long; file systems take at most {NAME_MAX} bytes a name: give a "
                f"shorter path"
            )


def _inside(child: str, parent: str) -> bool:
    """Whether real path ``child`` is ``parent`` or below it."""
    return child == parent or child.startswith(parent.rstrip(os.sep) + os.sep)


def _home() -> str | None:
    home = os.environ.get("HOME")
    if not home or not os.path.isdir(home):
        return None
    return os.path.realpath(home)


def special(path: Path, inputs=()) -> str | None:
    """Why ``path`` is no folder to fill without ``--force`` (None: it may be): the current
    folder, the home folder, a folder above either, or one holding the command's inputs."""
    real = os.path.realpath(path)
    cwd = os.path.realpath(os.getcwd())
    if real == cwd:
        return "it is the current folder"
    if _inside(cwd, real):
        return "it holds the current folder"
    home = _home()
    if home is not None and real == home:
        return "it is your home folder"
    if home is not None and _inside(home, real):
        return "it holds your home folder"
    for item in inputs:
        if item is None:
            continue
        where = os.path.realpath(os.path.abspath(os.fspath(item)))
        if _inside(where, real):
            return f"it holds this command's input {item}"
    return None


def probe(option: str, out, folder: Path) -> None:
    """Create and remove a file in ``folder``; an ``OptionError`` if that cannot be done."""
    try:
        fd, name = tempfile.mkstemp(prefix=".anmrehab-probe-", dir=folder)
        os.close(fd)
        os.unlink(name)
    except OSError as exc:
        where = OSError(exc.errno, exc.strerror, str(folder))  # the folder, not the probe
        raise folder_error(option, out, where) from None


def make(option: str, out, path: Path) -> list[Path]:
    """Create folder ``path`` (and its parents); return the folders it created."""
    missing = []
    for part in [path, *path.parents]:
        if os.path.lexists(part):
            break
        missing.append(part)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise folder_error(option, out, exc) from None
    return missing  # deepest first
