"""Temporary paths in a file's text: what no committed result may hold (a folder that is gone
once the command ends says nothing about where the result came from)."""

import re
import tempfile
from pathlib import Path

#: A temporary folder: the system's (``/tmp``, ``/var/tmp``, macOS's ``/var/folders``, a
#: Windows ``Temp``), pytest's, or one ``tempfile.mkdtemp`` named (``tmpab12_cd3``).
TEMPORARY = re.compile(
    r"(?<![\w.])(/tmp/|/var/tmp/|/private/var/folders/|/var/folders/|[A-Za-z]:\\[^\s\"']*\\Temp\\"
    r"|pytest-of-|/tmp[a-z0-9_]{6,}\b|\btmp[a-z0-9_]{8}\b|anmrehab-trsp-[a-z0-9_]{6,})"
)
#: Files read as text when scanning a folder.
TEXT_SUFFIXES = {".md", ".html", ".json", ".csv", ".yaml", ".yml", ".txt", ".urdf", ".xml"}


def temporary_paths(text: str, *also: str) -> list[str]:
    """Every temporary path in ``text`` (and every occurrence of the strings ``also``, e.g.
    the folder a test wrote into), with a little of its context."""
    found = [text[max(0, m.start() - 30) : m.end() + 30] for m in TEMPORARY.finditer(text)]
    for s in also:
        at = text.find(s)
        if s and at >= 0:
            found.append(text[max(0, at - 30) : at + len(s) + 30])
    tmp = tempfile.gettempdir()
    if tmp not in ("/tmp", "") and tmp in text:
        found.append(tmp)
    return found


def scan(root: Path, *also: str) -> dict[str, list[str]]:
    """``{relative path: temporary paths}`` of every text file under ``root`` that holds one."""
    out = {}
    for p in sorted(root.rglob("*")):
        if p.is_file() and p.suffix in TEXT_SUFFIXES and "runs" not in p.relative_to(root).parts:
            hits = temporary_paths(p.read_text(encoding="utf-8", errors="replace"), *also)
            if hits:
                out[p.relative_to(root).as_posix()] = hits
    return out
