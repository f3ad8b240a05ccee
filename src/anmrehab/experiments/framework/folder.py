"""The run folder: ``manifest.json`` beside ``runs/``, opened, checked, resumed and finished.

:func:`open_folder` starts a folder's manifest, or checks that the one already there was made
with the same settings (a folder made with other settings, another anmrehab version or from
other data is refused with the difference named; so is a ``runs/`` folder without a manifest).
:func:`finish` completes it: status, this invocation's wall time, the runs' compute time.
Each invocation records where it came from (``provenance``: the anmrehab version, the commit
and whether the source differed from it, the date, the command, the machine, the seeds;
:mod:`anmrehab.provenance`); the manifest's own ``provenance`` is the latest invocation's, the
one whose report the folder holds.
"""

from __future__ import annotations

import json

from anmrehab.atomic import atomic_write_json
from anmrehab.errors import OptionError
from anmrehab.experiments.framework.plan import RUNS, RunPlan
from anmrehab.folders import check_output, make_output, note_written
from anmrehab.provenance import collect, machine
from anmrehab.provenance import now as _now

__all__ = ["MANIFEST", "begin", "finish", "open_folder"]

MANIFEST = "manifest.json"


def _diff(old: dict, new: dict, prefix: str = "") -> list[str]:
    out = []
    for k in sorted(set(old) | set(new)):
        a, b = old.get(k), new.get(k)
        if isinstance(a, dict) and isinstance(b, dict):
            out += _diff(a, b, f"{prefix}{k}.")
        elif a != b:
            out.append(f"{prefix}{k}: {a!r} there, {b!r} now")
    return out


def open_folder(p: RunPlan, *, executor: str = "", force: bool = False, write: bool = True) -> dict:
    """Check (or start) the run folder's manifest; return the manifest to update. With
    ``write=False`` nothing is written yet (:func:`begin` writes it).

    The folder is checked first (:func:`anmrehab.folders.check_output`: it can be made and
    written, and holds nothing another command wrote, unless ``force``). Raises
    :class:`OptionError` if it holds results made with other settings (another scale, other
    seeds, parameters or data, another anmrehab version) or runs without a manifest.
    """
    out = p.out
    check_output(out, p.command, force=force)
    path = out / MANIFEST
    now = _now()
    settings = p.settings()
    if path.is_file():
        try:
            old = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise OptionError(
                f"{path}: unreadable manifest ({exc}); use a new --out folder"
            ) from None
        if old.get("settings") != settings:
            diffs = _diff(old.get("settings", {}), settings)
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
            "command": p.command,
            "settings": settings,
            "settings_digest": p.settings_digest(),
            "started": now,
            "invocations": [],
        }
    manifest["status"] = "running"
    manifest["runs_total"] = len(p.specs)
    manifest[f"{p.units}_total"] = p.total
    manifest["machine"] = machine()
    manifest.update(p.manifest_extra)
    prov = collect(p.command_line, p.seeds, date=now).to_dict()
    manifest["provenance"] = prov
    manifest["invocations"].append(
        {"started": now, "executor": executor, "commit": prov["commit"], "dirty": prov["dirty"]}
    )
    if write:
        begin(p, manifest)
    return manifest


def begin(p: RunPlan, manifest: dict) -> None:
    """Write the manifest of a reproduction that starts now (the folder is made if missing)."""
    make_output(p.out)
    atomic_write_json(p.out / MANIFEST, manifest)
    note_written(p.out, p.command)


def finish(p: RunPlan, manifest: dict, records: dict, *, wall_time_s: float, executed: int) -> dict:
    """Complete the manifest: status, this invocation's wall time, the runs' compute time."""
    now = _now()
    inv = manifest["invocations"][-1]
    inv.update({"finished": now, "wall_time_s": round(wall_time_s, 2), "runs_executed": executed})
    manifest["status"] = "done"
    manifest["finished"] = now
    manifest["wall_time_s"] = round(
        sum(i.get("wall_time_s", 0.0) for i in manifest["invocations"]), 2
    )
    manifest["run_time_s"] = round(sum(r.get("elapsed_s", 0.0) for r in records.values()), 2)
    atomic_write_json(p.out / MANIFEST, manifest)
    note_written(p.out, p.command)
    return manifest
