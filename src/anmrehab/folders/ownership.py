"""Whose a folder is, and which of its entries are a command's own.

Every command records what it wrote in the folder's record (:data:`RECORD`, a small hidden
JSON file): per command, the top-level entries it wrote. A folder is a command's when its
record names the command, or, for folders written before the record existed, when the
command's marker file is there (``manifest.json`` names its command inside).

In a command's folder, an entry is the command's own if the record lists it for the command,
or if it is one of the command's names (:meth:`Output.owns`) and no other command's record
lists it. Hidden entries are nobody's but anmrehab's own temporary ones
(:func:`~anmrehab.folders.outputs.is_ours_hidden`). Everything else is *foreign*: a user's
file, hidden ones (``.git``, ``.env``) included, and no command may replace, move or remove it.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

from anmrehab import __version__
from anmrehab.atomic import atomic_write_json
from anmrehab.folders.outputs import OUTPUTS, RECORD, Output, is_ours_hidden

__all__ = ["Contents", "contents", "owner_of", "owners_of", "write_record"]

#: The record is small; a larger file is not one of ours.
MAX_RECORD_BYTES = 4_000_000
FORMAT = 1


def _read_record(folder: Path) -> dict[str, set[str]] | None:
    """The record's entries by command (None: no record, or not one anmrehab wrote)."""
    path = folder / RECORD
    try:
        if not path.is_file() or path.stat().st_size > MAX_RECORD_BYTES:
            return None
        data = json.loads(path.read_text(encoding="utf-8"))
        owners = data["owners"]
        return {
            str(cmd): {e for e in info["entries"] if isinstance(e, str)}
            for cmd, info in owners.items()
        }
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def _manifest_command(folder: Path) -> str | None:
    man = folder / "manifest.json"
    if not man.is_file():
        return None
    try:
        command = json.loads(man.read_text()).get("command")
    except (OSError, ValueError, AttributeError):
        command = None
    return str(command) if command else "an unknown anmrehab command (manifest.json)"


def owners_of(folder: Path) -> dict[str, set[str]]:
    """The commands that wrote in ``folder``, each with the entries its record lists (an
    older folder without a record: the command of its marker, with no listed entries)."""
    record = _read_record(folder)
    if record:
        return record
    command = _manifest_command(folder)
    if command is not None:
        return {command: set()}
    for o in OUTPUTS.values():
        if o.marker and o.marker != "manifest.json" and (folder / o.marker).is_file():
            return {o.command: set()}
    return {}


def owner_of(folder: Path, *, besides: str | None = None) -> str | None:
    """One command that wrote in ``folder`` (other than ``besides``); None: none."""
    return next((c for c in owners_of(folder) if c != besides), None)


@dataclass(frozen=True)
class Contents:
    """A folder's entries as one command sees them: the commands that wrote there, the
    command's own entries, and the foreign ones (visible and hidden)."""

    owners: tuple[str, ...]
    own: tuple[str, ...]
    foreign: tuple[str, ...]

    def clashes(self, output: Output) -> list[str]:
        """Foreign entries with a name the command writes: not even ``--force`` replaces them."""
        return [n for n in self.foreign if output.owns(n)]

    def other_owner(self, command: str) -> str | None:
        return next((c for c in self.owners if c != command), None)


def listdir(folder: Path) -> list[str]:
    """The folder's entries, sorted (none if it does not exist)."""
    try:
        return sorted(os.listdir(folder))
    except FileNotFoundError:
        return []


def contents(folder: Path, output: Output) -> Contents:
    """Sort ``folder``'s entries into ``output``'s own and foreign (module docstring)."""
    names = listdir(folder)
    owners = owners_of(folder) if names else {}
    listed = owners.get(output.command, set())
    others = set().union(*(v for k, v in owners.items() if k != output.command))
    mine = output.command in owners
    own, foreign = [], []
    for name in names:
        if name.startswith("."):
            (own if is_ours_hidden(name) else foreign).append(name)
        elif name in listed or (mine and output.owns(name) and name not in others):
            own.append(name)
        else:
            foreign.append(name)
    return Contents(tuple(owners), tuple(own), tuple(foreign))


def write_record(folder: Path, command: str, entries, *, replace: bool = False) -> Path:
    """Record in ``folder`` that ``command`` wrote ``entries`` (top-level names). The entries
    recorded before are kept while they exist, unless ``replace``; other commands' records
    are kept as they are."""
    owners = _read_record(folder) or {}
    names = set(entries)
    if not replace:
        names |= {e for e in owners.get(command, ()) if os.path.lexists(folder / e)}
    owners[command] = names
    old = _read_info(folder)
    record = {
        "format": FORMAT,
        "note": "written by anmrehab: per command, the entries of this folder it wrote and "
        "may replace; every other entry is left alone",
        "owners": {
            cmd: {
                "entries": sorted(n for n in listed if not n.startswith(".")),
                "anmrehab_version": __version__
                if cmd == command
                else old.get(cmd, {}).get("anmrehab_version"),
            }
            for cmd, listed in sorted(owners.items())
        },
    }
    return atomic_write_json(folder / RECORD, record)


def _read_info(folder: Path) -> dict:
    try:
        return dict(json.loads((folder / RECORD).read_text(encoding="utf-8"))["owners"])
    except (OSError, ValueError, KeyError, TypeError):
        return {}
