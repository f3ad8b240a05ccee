"""The one output-folder check, made before any work, and the check of a folder to resume."""

from __future__ import annotations

import errno
from pathlib import Path

from anmrehab.errors import OptionError
from anmrehab.folders import lock
from anmrehab.folders.outputs import OUTPUTS
from anmrehab.folders.ownership import contents, owner_of
from anmrehab.folders.paths import (
    absolute,
    check_names,
    folder_error,
    is_link,
    make,
    probe,
    special,
)

__all__ = ["check_output", "check_resume", "make_output"]

_FORCE = "--force never replaces a file a command did not write"


def _shown(names) -> str:
    names = list(names)
    return ", ".join(names[:3]) + (", …" if len(names) > 3 else "")


def _refusal(output, c) -> str | None:
    """Why a folder with contents ``c`` is not ``output``'s to write without ``--force``."""
    if not c.foreign:
        return None
    other = c.other_owner(output.command)
    if other is not None:
        return f"holds the results of `{other}`"
    visible = [n for n in c.foreign if not n.startswith(".")]
    if output.marker and not c.owners and visible and all(output.owns(n) for n in visible):
        if len(visible) == len(c.foreign):
            return (
                f"holds files ({_shown(visible)}) but no {output.marker}: they were not "
                f"written by a finished `{output.command}`"
            )
    return f"holds files `{output.command}` did not write ({_shown(c.foreign)})"


def check_output(
    out, command: str, *, force: bool = False, option: str = "--out", inputs=()
) -> Path:
    """Check, before any work, that ``command`` may write folder ``out``, and take the
    folder's lock (:mod:`anmrehab.folders.lock`); return ``Path(out)``.

    Refused, with one line saying what to do: an empty name; a path that cannot be a folder
    or cannot be made or written (a folder made for the check is removed again); without
    ``force``, the current or home folder or one above them, a folder holding one of
    ``inputs``, and a folder with any entry the command did not write (hidden ones
    included); even with ``force``, a foreign file that has a name the command writes; and a
    folder another run is writing now.
    """
    output = OUTPUTS[command]
    path = absolute(option, out)
    check_names(option, out)
    why = None if force else special(path, inputs)
    if why is not None:
        raise OptionError(
            f"{option} {out}: {why}; give a folder of its own for the results (e.g. "
            f"{option} results), or add --force to write there anyway (only "
            f"`{command}`'s own files are replaced, never others)"
        )
    made = make(option, out, Path(out))
    try:
        probe(option, out, Path(out))
        c = contents(path, output)
        if force:
            clash = c.clashes(output)
            if clash:
                one = len(clash) == 1
                raise OptionError(
                    f"{option} {out}: {_shown(clash)} {'is' if one else 'are'} not "
                    f"`{command}`'s own but {'has a name' if one else 'have names'} it "
                    f"writes; {_FORCE}: move {'it' if one else 'them'} away, or give another "
                    f"folder"
                )
        else:
            why = _refusal(output, c)
            if why is not None:
                raise OptionError(
                    f"{option} {out}: {why}; give an empty or new folder, or add --force to "
                    f"write there anyway (only `{command}`'s own files are replaced, never "
                    f"others)"
                )
        lock.acquire(path, option=option, shown=out)
    finally:
        for folder in made:
            try:
                folder.rmdir()
            except OSError:
                break
    return Path(out)


def make_output(out, *, option: str = "--out") -> Path:
    """Create folder ``out`` (and its parents) to write into now; return it. Raises
    :class:`OptionError` saying why it cannot be (see :func:`folder_error`)."""
    absolute(option, out)
    check_names(option, out)
    make(option, out, Path(out))
    return Path(out)


def check_resume(folder, command: str, *, option: str = "--resume") -> Path:
    """Check that ``folder`` is a folder ``command`` wrote (its marker is there) and that it
    can be written, and take its lock; return it. Raises :class:`OptionError` saying what to
    do."""
    output = OUTPUTS[command]
    absolute(option, folder)
    path = Path(folder)
    if not path.exists() and not is_link(path):
        raise OptionError(
            f"{option} {folder}: no such folder; give the --out folder of an earlier "
            f"`{output.command}`"
        )
    if not path.is_dir():
        raise folder_error(option, folder, OSError(errno.ENOTDIR, "Not a directory"))
    if output.marker and not (path / output.marker).is_file():
        owner = owner_of(path, besides=command)
        what = f"it holds the results of `{owner}`" if owner else f"it has no {output.marker}"
        raise OptionError(
            f"{option} {folder}: not a folder of `{output.command}` ({what}); give the --out "
            f"folder of an earlier `{output.command}`"
        )
    probe(option, folder, path)
    lock.acquire(path, option=option, shown=folder)
    return path
