"""The Artificial World reproduction (Tables 3–11): plan the runs, run them, tabulate.

:func:`plan` lists every run of every experiment for a scale and seeds; :func:`open_folder`
checks the run folder's ``manifest.json`` (a folder made with other settings is refused);
:func:`run` executes what is not yet recorded through an executor; :func:`results` turns the
records into tables and figures; :func:`finish` completes the manifest. ``anmrehab reproduce
world`` is these five calls plus a progress bar and :func:`anmrehab.report.markdown.write_report`.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import platform
import time
from dataclasses import dataclass, field
from pathlib import Path

from anmrehab import __version__
from anmrehab.anm import ANMParams
from anmrehab.atomic import atomic_write_json
from anmrehab.errors import OptionError
from anmrehab.experiments import adaptive, cross_task, perpetual, transfer
from anmrehab.experiments.runs import RECORD_FORMAT, RunSpec, RunStore, run_plan
from anmrehab.experiments.scales import Scale, get_scale

__all__ = ["EXPERIMENTS", "Plan", "finish", "machine", "open_folder", "plan", "results", "run"]

#: The experiment modules, in report order.
EXPERIMENTS = (perpetual, adaptive, transfer, cross_task)
MANIFEST = "manifest.json"
RUNS = "runs"


@dataclass
class Plan:
    out: Path
    scale: Scale
    seeds: list[int]
    params: ANMParams
    specs: list[RunSpec] = field(default_factory=list)

    def settings(self) -> dict:
        """What a run folder's results depend on; resuming requires all of it to match."""
        return {
            "anmrehab_version": __version__,
            "record_format": RECORD_FORMAT,
            "dataset": "world",
            "scale": self.scale.to_dict(),
            "seeds": list(self.seeds),
            "params": self.params.to_dict(),
            "params_digest": self.params.digest(),
        }

    def settings_digest(self) -> str:
        blob = json.dumps(self.settings(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    @property
    def store(self) -> RunStore:
        return RunStore(self.out / RUNS)

    @property
    def cycles(self) -> int:
        return sum(s.cycles for s in self.specs)


def plan(scale: str | Scale, seeds: int, out: str | Path) -> Plan:
    """Every run of Tables 3–11 at ``scale`` for seeds ``0 .. seeds − 1``."""
    sc = get_scale(scale) if isinstance(scale, str) else scale
    if isinstance(seeds, bool) or int(seeds) < 1:
        raise OptionError(f"--seeds must be an integer ≥ 1, got {seeds!r}")
    seed_list = list(range(int(seeds)))
    p = Plan(Path(out), sc, seed_list, sc.params())
    for mod in EXPERIMENTS:
        p.specs += mod.specs(sc, seed_list)
    return p


def machine() -> dict:
    """The machine the results came from."""
    cpu = platform.processor() or ""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    import numba
    import numpy

    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        cores = os.cpu_count()
    return {
        "platform": platform.platform(),
        "cpu": cpu,
        "cores": cores,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "numba": numba.__version__,
    }


def _diff(old: dict, new: dict, prefix: str = "") -> list[str]:
    out = []
    for k in sorted(set(old) | set(new)):
        a, b = old.get(k), new.get(k)
        if isinstance(a, dict) and isinstance(b, dict):
            out += _diff(a, b, f"{prefix}{k}.")
        elif a != b:
            out.append(f"{prefix}{k}: {a!r} there, {b!r} now")
    return out


def open_folder(p: Plan, *, executor: str = "") -> dict:
    """Check (or start) the run folder's manifest; return the manifest to update.

    Raises :class:`OptionError` if the folder holds results made with other settings (another
    scale, other seeds or parameters, another anmrehab version) or runs without a manifest.
    """
    out = p.out
    if out.exists() and not out.is_dir():
        raise OptionError(f"--out {out}: is a file; give a folder (it is created if missing)")
    path = out / MANIFEST
    now = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    if path.is_file():
        try:
            old = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise OptionError(
                f"{path}: unreadable manifest ({exc}); use a new --out folder"
            ) from None
        if old.get("settings") != p.settings():
            diffs = _diff(old.get("settings", {}), p.settings())
            raise OptionError(
                f"--out {out}: holds results made with other settings ({'; '.join(diffs[:3])}"
                f"{'; …' if len(diffs) > 3 else ''}); refusing to mix them: use another "
                f"--out folder or the same options"
            )
        manifest = old
    elif (out / RUNS).exists():
        raise OptionError(
            f"--out {out}: has a runs/ folder but no {MANIFEST}; refusing to "
            f"mix unknown results: use another --out folder"
        )
    else:
        manifest = {
            "format": 1,
            "command": "anmrehab reproduce world",
            "settings": p.settings(),
            "settings_digest": p.settings_digest(),
            "started": now,
            "invocations": [],
        }
    manifest["status"] = "running"
    manifest["runs_total"] = len(p.specs)
    manifest["cycles_total"] = p.cycles
    manifest["machine"] = machine()
    manifest["invocations"].append({"started": now, "executor": executor})
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_json(path, manifest)
    return manifest


def run(p: Plan, executor, progress=None) -> dict[str, dict]:
    """Execute every run of ``p`` not yet recorded in its folder; return all records.

    ``progress(done, total, cycles_done, cycles_total)`` is called at the start and after each
    finished run.
    """
    return run_plan(p.specs, executor, p.store, progress, total=p.cycles)


def results(p: Plan, records: dict) -> list:
    """The tables and figures of every experiment (``ExperimentResult`` per experiment)."""
    return [mod.tables(records, p.scale, p.seeds) for mod in EXPERIMENTS]


def finish(p: Plan, manifest: dict, records: dict, *, wall_time_s: float, executed: int) -> dict:
    """Complete the manifest: status, this invocation's wall time, the runs' compute time."""
    now = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    inv = manifest["invocations"][-1]
    inv.update({"finished": now, "wall_time_s": round(wall_time_s, 2), "runs_executed": executed})
    manifest["status"] = "done"
    manifest["finished"] = now
    manifest["wall_time_s"] = round(
        sum(i.get("wall_time_s", 0.0) for i in manifest["invocations"]), 2
    )
    manifest["run_time_s"] = round(sum(r.get("elapsed_s", 0.0) for r in records.values()), 2)
    atomic_write_json(p.out / MANIFEST, manifest)
    return manifest


def reproduce_world(scale: str, seeds: int, out: str | Path, executor, progress=None):
    """Plan, check the folder, run, tabulate: ``(plan, records, results, manifest)``."""
    t0 = time.perf_counter()
    p = plan(scale, seeds, out)
    manifest = open_folder(p, executor=getattr(executor, "description", ""))
    before = sum(p.store.path(s).is_file() for s in p.specs)
    records = run(p, executor, progress)
    res = results(p, records)
    manifest = finish(
        p, manifest, records, wall_time_s=time.perf_counter() - t0, executed=len(p.specs) - before
    )
    return p, records, res, manifest
