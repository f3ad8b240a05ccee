"""One reproduction from plan to report: :func:`run_plan`.

Open (or check and resume) the run folder, execute every run not yet recorded, turn the
records into tables and figures, and finish the manifest; with ``report`` also write the
report and finish the manifest again, so that its wall time covers the report too. The report
gets a ``finish`` hook that finishes the manifest once its tables and figures are written and
returns it, so that the wall time its pages print is the manifest's. Every
entry point (``reproduce_world``, ``reproduce_toronto``, ``compare``) is this call with its
experiment's plan, table builders and report.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

from anmrehab.anm.memory import memory_estimate
from anmrehab.arm.movements import N_POINTS
from anmrehab.experiments.framework.folder import begin, finish, open_folder
from anmrehab.experiments.framework.plan import RunPlan
from anmrehab.experiments.framework.store import run_specs
from anmrehab.folders import note_written, release
from anmrehab.resources import check_memory

__all__ = ["Outcome", "check_plan_fits", "reproduce_plan", "run_plan"]


def check_plan_fits(plan: RunPlan, executor) -> None:
    """Refuse a plan whose largest run, once per local worker, would not fit in memory (on a
    Dask cluster the workers' own memory limits apply)."""
    if not getattr(executor, "local", True) or not plan.specs:
        return
    largest = max(
        (
            memory_estimate(s.params, n, n)
            for s in plan.specs
            for n in [max((len(p) for _, p in s.trajectories), default=N_POINTS)]
        ),
        key=lambda parts: sum(parts.values()),
    )
    workers = int(getattr(executor, "workers", 1))
    check_memory(
        largest,
        what=f"each run of `{plan.command}`",
        fix="use fewer --workers, a smaller scale, or other parameters",
        processes=workers,
    )


@dataclass
class Outcome:
    """What a reproduction returns; unpacks as ``plan, records, results, manifest``."""

    plan: RunPlan
    records: dict
    results: list
    manifest: dict
    executed: int = 0  # runs executed by this call (the others were recorded already)
    written: list[Path] = field(default_factory=list)  # the report's files, if written

    def __iter__(self):
        return iter((self.plan, self.records, self.results, self.manifest))


def run_plan(
    plan: RunPlan,
    executor,
    tabulate: Callable[[RunPlan, dict], list],
    *,
    progress: Callable[[int, int, int, int], None] | None = None,
    report: Callable[[Path, list, dict], list[Path]] | None = None,
    force: bool = False,
) -> Outcome:
    """Run ``plan`` through ``executor`` and tabulate it (see the module docstring).

    ``tabulate(plan, records)`` returns the sections (``ExperimentResult`` s);
    ``report(out, sections, manifest, finish=hook)`` writes them and returns the files written;
    ``hook()`` finishes the manifest and returns it (if the report calls it, its wall time is
    final: the pages print the wall time the manifest keeps).
    ``progress(runs_done, runs_total, budget_done, budget_total)`` is called at the start and
    after each finished run. Before any run: the memory the largest run needs, times the
    local workers, must fit (:func:`check_plan_fits`), and the folder must be this command's
    to write (``force``: even if it holds other files; see :func:`anmrehab.folders.check_output`).
    """
    t0 = time.perf_counter()
    check_plan_fits(plan, executor)
    manifest = open_folder(
        plan, executor=getattr(executor, "description", ""), force=force, write=False
    )
    store = plan.store
    recorded = store.load_all(plan.specs)  # every record checked before anything is written
    begin(plan, manifest)
    records = run_specs(
        plan.specs, executor, store, progress, priority=plan.priority, recorded=recorded
    )
    if store.unreadable:
        shown = ", ".join(str(p) for p in store.unreadable[:2])
        warnings.warn(
            f"{len(store.unreadable)} finished-run record(s) were unreadable (cut short?) and "
            f"were run again: {shown}{', …' if len(store.unreadable) > 2 else ''}",
            stacklevel=2,
        )
    sections = tabulate(plan, records)
    executed = store.saved
    manifest = finish(
        plan, manifest, records, wall_time_s=time.perf_counter() - t0, executed=executed
    )
    written: list[Path] = []
    if report is not None:
        finished = []

        def hook() -> dict:
            finished.append(
                finish(
                    plan,
                    manifest,
                    records,
                    wall_time_s=time.perf_counter() - t0,
                    executed=executed,
                )
            )
            return finished[-1]

        written = report(plan.out, sections, manifest, finish=hook)
        manifest = finished[-1] if finished else hook()
    note_written(plan.out, plan.command)
    release(plan.out)
    return Outcome(plan, records, sections, manifest, executed, written)


def reproduce_plan(
    plan: RunPlan,
    executor,
    results: Callable,
    write_report: Callable,
    *,
    progress=None,
    report: bool = False,
    figures: bool = True,
    force: bool = False,
) -> Outcome:
    """Check the folder, run, tabulate (and with ``report`` write the report through
    ``write_report(out, sections, manifest, figures=…, finish=…)``): ``(plan, records, results,
    manifest)``, with ``.executed`` and ``.written`` besides. The reproductions' entry point."""
    writer = partial(write_report, figures=figures) if report else None
    return run_plan(plan, executor, results, progress=progress, report=writer, force=force)
