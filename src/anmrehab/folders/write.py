"""Writing an output folder: whole (built aside, then put in place) or file by file (a
resumable run), always recording what was written and never touching anything else.

:func:`replace_folder` writes a folder whole. ``write(fresh)`` fills a fresh hidden folder;
then one of two things happens:

- **swap**: when everything in the folder is the command's own (or it does not exist yet),
  the fresh folder takes the folder's place in one rename (the old one is removed after), so
  a reader sees the old folder or the new one, never a mixture;
- **in place**: when the folder holds foreign entries (``--force``), or is the current or
  home folder or above them, or its parent cannot be written, the fresh folder is made inside
  it and each new entry is renamed over the command's old one; foreign entries are never
  moved, and a foreign entry with a name the command writes stops the write before anything
  is moved. A failure while moving puts back what was moved.

Either way a failure while writing (a full disk, an interrupt) leaves the folder as it was
and removes the fresh folder. :func:`note_written` records the own entries of a folder that a
resumable command writes file by file (each file atomically, :mod:`anmrehab.atomic`).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

from anmrehab.atomic import current_umask
from anmrehab.errors import OptionError
from anmrehab.folders import lock
from anmrehab.folders.outputs import OUTPUTS, RECORD
from anmrehab.folders.ownership import contents, listdir, write_record
from anmrehab.folders.paths import absolute, is_link, special

__all__ = ["note_written", "replace_folder"]


def note_written(out, command: str) -> Path:
    """Record, in folder ``out``, every entry there that is ``command``'s own (its names, or
    listed for it before); return the record's path."""
    folder = Path(out)
    own = contents(folder, OUTPUTS[command]).own
    return write_record(folder, command, [n for n in own if not n.startswith(".")])


def _carry(src: Path, dst: Path) -> None:
    """Put a copy of own entry ``src`` at ``dst`` (hard links where the disk allows)."""
    if src.is_dir() and not src.is_symlink():
        shutil.copytree(src, dst, symlinks=True, copy_function=_link_or_copy)
    else:
        _link_or_copy(src, dst)


def _link_or_copy(src, dst) -> None:
    try:
        os.link(src, dst, follow_symlinks=False)
    except OSError:
        shutil.copy2(src, dst, follow_symlinks=False)


def replace_folder(
    out,
    write: Callable[[Path], list[Path]],
    command: str,
    *,
    drop_stale: bool = True,
    option: str = "--out",
) -> list[Path]:
    """Write folder ``out`` whole (module docstring): ``write(fresh)`` fills a fresh folder
    and returns the paths it wrote; returns them as paths under ``out``. ``drop_stale``: the
    command's own entries that this write did not write again are removed (a plan: no file of
    an earlier plan survives); otherwise they are kept. The folder's lock is let go at the
    end."""
    output = OUTPUTS[command]
    target = absolute(option, out)
    if is_link(target):
        target = Path(os.path.realpath(target))
    try:
        c = contents(target, output)
        swap = not c.foreign and special(target) is None
        fresh = None
        if swap:
            try:
                target.parent.mkdir(parents=True, exist_ok=True)
                fresh = Path(tempfile.mkdtemp(prefix=".anmrehab-new-", dir=target.parent))
            except OSError:
                swap = False
        if fresh is None:
            target.mkdir(parents=True, exist_ok=True)
            fresh = Path(tempfile.mkdtemp(prefix=".anmrehab-new-", dir=target))
        try:
            written = write(fresh)
            if swap:
                _swap(target, fresh, command, c.own, drop_stale)
            else:
                _in_place(target, fresh, command, output, drop_stale, option, out)
        finally:
            if fresh.exists():
                shutil.rmtree(fresh, ignore_errors=True)
    finally:
        lock.release(target)
    shown = Path(out)
    return [shown / Path(p).relative_to(fresh) for p in written]


def _swap(target: Path, fresh: Path, command: str, own, drop_stale: bool) -> None:
    new = set(listdir(fresh))
    if not drop_stale:
        for name in own:
            if name not in new and not name.startswith("."):
                _carry(target / name, fresh / name)
    write_record(fresh, command, [n for n in listdir(fresh) if n != RECORD], replace=True)
    os.chmod(fresh, 0o777 & ~current_umask())  # mkdtemp makes 0700 folders
    if not target.exists():
        os.replace(fresh, target)
        return
    old = Path(tempfile.mkdtemp(prefix=".anmrehab-old-", dir=target.parent))
    os.rmdir(old)
    os.replace(target, old)
    try:
        os.replace(fresh, target)
    except BaseException:
        os.replace(old, target)
        raise
    shutil.rmtree(old, ignore_errors=True)


def _in_place(target: Path, fresh: Path, command: str, output, drop_stale, option, out) -> None:
    new = listdir(fresh)
    c = contents(target, output)
    clash = [n for n in new if n in c.foreign]
    if clash:
        raise OptionError(
            f"{option} {out}: {', '.join(clash[:3])} appeared there while `{command}` ran and "
            f"{'is' if len(clash) == 1 else 'are'} not its own; nothing was replaced: move "
            f"{'it' if len(clash) == 1 else 'them'} away and run again"
        )
    own = [n for n in c.own if not n.startswith(".")]
    away = [n for n in own if n in new or drop_stale]
    trash = Path(tempfile.mkdtemp(prefix=".anmrehab-old-", dir=target))
    moved_out: list[str] = []
    moved_in: list[str] = []
    try:
        for name in away:
            os.replace(target / name, trash / name)
            moved_out.append(name)
        for name in new:
            os.replace(fresh / name, target / name)
            moved_in.append(name)
        write_record(target, command, new, replace=drop_stale)
    except BaseException:
        for name in reversed(moved_in):
            os.replace(target / name, fresh / name)
        for name in reversed(moved_out):
            os.replace(trash / name, target / name)
        shutil.rmtree(trash, ignore_errors=True)
        raise
    shutil.rmtree(trash, ignore_errors=True)
