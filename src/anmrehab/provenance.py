"""Where a result came from: the anmrehab version, the commit (and whether the source differed
from it), the date, the command, the machine and the seeds.

:func:`collect` gathers it once, when a command starts; :class:`Provenance` is what every
manifest records (``"provenance"``) and every page shows in its footer
(``report/templates/_provenance.html``). The commit is read with ``git`` from the package's
own source tree; an installed package outside a checkout has none (``commit`` None). "Dirty"
means the code (``src/``, ``scripts/``, ``pyproject.toml``) differs from that commit: what was
run is not exactly what the commit holds. Files elsewhere in the checkout (results, notes) do
not count.
"""

from __future__ import annotations

import datetime as _dt
import platform
import subprocess
from dataclasses import asdict, dataclass
from pathlib import Path

import numba
import numpy

from anmrehab import __version__
from anmrehab.resources import available_cores

__all__ = ["Provenance", "collect", "git_state", "machine", "machine_line", "now"]

#: The package's own folder (``src/anmrehab``); its checkout, if any, is found from here.
PACKAGE = Path(__file__).resolve().parent


def now() -> str:
    """The time now, UTC, to the second (ISO 8601)."""
    return _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")


def machine() -> dict:
    """The machine a result came from: platform, CPU, cores, Python, numpy, numba."""
    cpu = platform.processor() or ""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {
        "platform": platform.platform(),
        "cpu": cpu,
        "cores": available_cores(),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "numba": numba.__version__,
    }


def machine_line(m: dict) -> str:
    """A machine (:func:`machine`) as one phrase: ``CPU, 2 cores, platform, Python 3.11.2,
    numpy 1.26, numba 0.60``."""
    return (
        f"{m.get('cpu') or '?'}, {m.get('cores', '?')} cores, {m.get('platform', '?')}, "
        f"Python {m.get('python', '?')}, numpy {m.get('numpy', '?')}, numba {m.get('numba', '?')}"
    )


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(
            ["git", "-C", str(PACKAGE), *args],
            capture_output=True,
            text=True,
            timeout=10,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout if done.returncode == 0 else None


def git_state() -> tuple[str | None, bool | None]:
    """``(commit, dirty)`` of the checkout the package runs from; ``(None, None)`` outside one.

    ``dirty``: the code (``src/``, ``scripts/``, ``pyproject.toml``) has changes the commit
    does not hold (see the module docstring)."""
    top = _git("rev-parse", "--show-toplevel")
    commit = _git("rev-parse", "HEAD")
    if top is None or commit is None:
        return None, None
    root = Path(top.strip())
    code = (root / "src", root / "scripts", root / "pyproject.toml")
    paths = [str(p) for p in code if p.exists()]
    status = _git("status", "--porcelain", "--untracked-files=no", "--", *paths)
    return commit.strip(), None if status is None else bool(status.strip())


@dataclass(frozen=True)
class Provenance:
    """Where a result came from (the module docstring). ``date`` is ISO 8601, UTC;
    ``machine`` is a :func:`machine` mapping; ``seeds`` may be empty (a page with none)."""

    version: str
    commit: str | None
    dirty: bool | None
    date: str
    command: str
    machine: dict
    seeds: tuple[int, ...] = ()

    def to_dict(self) -> dict:
        out = asdict(self)
        out["seeds"] = list(self.seeds)
        return out

    @classmethod
    def from_dict(cls, data: dict) -> Provenance:
        """From :meth:`to_dict`'s mapping (missing entries are unknown)."""
        return cls(
            version=str(data.get("version", "?")),
            commit=data.get("commit"),
            dirty=data.get("dirty"),
            date=str(data.get("date", "?")),
            command=str(data.get("command", "?")),
            machine=dict(data.get("machine") or {}),
            seeds=tuple(int(s) for s in data.get("seeds") or ()),
        )

    @property
    def commit_text(self) -> str:
        """``1a2b3c4d5e6f``, ``1a2b3c4d5e6f (with changes to the source)`` or ``unknown``."""
        if not self.commit:
            return "unknown (not run from a git checkout)"
        return self.commit[:12] + (" (with changes to the source)" if self.dirty else "")

    @property
    def seeds_text(self) -> str:
        return ", ".join(map(str, self.seeds)) if self.seeds else "none"

    def items(self) -> list[tuple[str, str]]:
        """``(label, text)`` pairs, in the order a page shows them."""
        return [
            ("anmrehab", self.version),
            ("commit", self.commit_text),
            ("date", self.date),
            ("command", self.command),
            ("machine", machine_line(self.machine)),
            ("seeds", self.seeds_text),
        ]


def collect(command: str, seeds=(), *, date: str | None = None) -> Provenance:
    """The provenance of a command that starts now (``seeds``: the seeds it runs)."""
    commit, dirty = git_state()
    return Provenance(
        version=__version__,
        commit=commit,
        dirty=dirty,
        date=date or now(),
        command=command,
        machine=machine(),
        seeds=tuple(int(s) for s in seeds),
    )
