"""Finished runs on disk, and running the rest: :class:`RunStore` and :func:`run_specs`.

:class:`RunStore` keeps one JSON record per finished run, ``<root>/<experiment>/<key>.s<seed>
.json``, written atomically, so an interrupted reproduction resumes where it stopped. A record
made from another spec (other parameters, stages or version) is refused, never mixed in.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from pathlib import Path

from anmrehab import __version__
from anmrehab.atomic import atomic_write_json
from anmrehab.errors import OptionError
from anmrehab.experiments.framework.chain import RECORD_FORMAT, execute
from anmrehab.experiments.framework.spec import RunSpec
from anmrehab.schema.files import RunRecord, parse_json

__all__ = ["RunStore", "run_specs"]


def _plain(obj):
    """``obj`` as JSON reads it back (tuples as lists)."""
    return json.loads(json.dumps(obj))


class RunStore:
    """Finished runs under ``root`` (``root/<experiment>/<key>.s<seed>.json``)."""

    def __init__(self, root: str | Path):
        self.root = Path(root)
        #: Records written by :meth:`save` through this store (the runs executed now).
        self.saved = 0
        #: Record files found unreadable (truncated, say) by :meth:`load`; run again.
        self.unreadable: list[Path] = []

    def path(self, spec: RunSpec) -> Path:
        return self.root / spec.experiment / f"{spec.key}.s{int(spec.seed)}.json"

    def load(self, spec: RunSpec) -> dict | None:
        """The stored record of ``spec``, or None if it has not finished.

        A record that exists but belongs to another spec (other parameters, stages or
        version) raises :class:`OptionError`: results made with other settings are never mixed.
        """
        p = self.path(spec)
        if not p.is_file():
            return None
        try:
            parse_json(p.read_bytes(), RunRecord)
            rec = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, ValueError, RecursionError):
            self.unreadable.append(p)
            return None  # unreadable (cut short or damaged, say): run it again
        if (
            rec.get("format") != RECORD_FORMAT
            or rec.get("spec_digest") != spec.digest()
            or rec.get("version") != __version__
        ):
            raise OptionError(
                f"{p}: this finished run was made with other settings or another anmrehab "
                f"version ({rec.get('version')}); use a new --out folder or delete the old one"
            )
        if rec.get("name") != spec.name or rec.get("spec") != _plain(spec.to_dict(compact=True)):
            raise OptionError(
                f"{p}: this record does not describe the run it is filed as ({spec.name}: its "
                f"spec or name was edited, or it was copied from another run); delete it to "
                f"run that run again"
            )
        return rec

    def save(self, spec: RunSpec, record: dict) -> Path:
        path = atomic_write_json(self.path(spec), record, indent=None)
        self.saved += 1
        return path

    def load_all(self, specs: Iterable[RunSpec]) -> dict[str, dict]:
        """``{spec.name: record}`` of the specs that have finished (see :meth:`load`: a
        record made from another spec, or edited, raises :class:`OptionError`)."""
        out = {}
        for spec in specs:
            rec = self.load(spec)
            if rec is not None:
                out[spec.name] = rec
        return out

    def recorded(self, specs: Iterable[RunSpec]) -> int:
        """How many of ``specs`` have a record file."""
        return sum(self.path(s).is_file() for s in specs)


def run_specs(
    specs: Iterable[RunSpec],
    executor,
    store: RunStore | None = None,
    progress: Callable[[int, int, int, int], None] | None = None,
    *,
    priority: Callable[[RunSpec], float] | None = None,
    recorded: dict[str, dict] | None = None,
) -> dict[str, dict]:
    """Execute every spec not already in ``store``; return ``{spec.name: record}``.

    Runs go to ``executor`` (see :mod:`anmrehab.parallel`) in order of ``priority(spec)``
    (default: the longest first, ``-spec.budget``). Each finished run is written to ``store``
    at once, so an interruption loses only the runs in flight. ``progress(runs_done,
    runs_total, budget_done, budget_total)`` is called once at the start and after each run;
    the budget counts the specs' budgets (cycles or evaluations), the recorded runs' included.
    ``recorded`` are the records :meth:`RunStore.load_all` already read (None: read them).
    """
    specs = list(specs)
    names = [s.name for s in specs]
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise OptionError(f"duplicate run names: {dup[:3]}")
    if recorded is None:
        recorded = store.load_all(specs) if store is not None else {}
    records = {s.name: recorded[s.name] for s in specs if s.name in recorded}
    todo = [s for s in specs if s.name not in records]
    total = sum(s.budget for s in specs)
    done = sum(s.budget for s in specs if s.name in records)
    if progress is not None:
        progress(len(records), len(specs), done, total)
    todo.sort(key=lambda s: (-s.budget if priority is None else priority(s), s.name))
    for spec, rec in executor.map_unordered(execute, todo):
        if store is not None:
            store.save(spec, rec)
        records[spec.name] = rec
        done += spec.budget
        if progress is not None:
            progress(len(records), len(specs), done, total)
    return {n: records[n] for n in names}
