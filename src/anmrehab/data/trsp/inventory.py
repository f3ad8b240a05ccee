"""What a TRSP folder holds, as ``anmrehab trsp info`` shows it: subjects × tasks with their
frame counts, the gaps, the unreadable subject folders and every warning.

:func:`inventory` reads the folder (collecting the loader's warnings) and returns an
:class:`Inventory`; the command line only lays it out. :func:`dataset_banner` and
:func:`provenance` say where results made from a dataset came from.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

from anmrehab import __version__
from anmrehab.data.trsp.constants import AFFECTED_SIDE, COMPENSATIONS, MOVEMENTS, SIDES
from anmrehab.data.trsp.loader import Dataset, load_dataset, locate
from anmrehab.data.trsp.names import parse_subject

__all__ = ["MISSING", "Inventory", "dataset_banner", "inventory", "provenance"]

#: A cell of a task that should be there and is not.
MISSING = None
_SHORT = {"Fwr_Bck": "Fwr", "Sd2Sd_Bck": "Sd2Sd"}


def dataset_banner(dataset: Dataset) -> str | None:
    """One plain line saying the data is synthetic, or None for real data."""
    if not dataset.synthetic:
        return None
    info = dataset.synthetic_info or {}
    bits = [f"{k} {info[k]}" for k in ("seed", "profile", "generator_version") if k in info]
    made = f" ({', '.join(bits)})" if bits else ""
    return (
        f"SYNTHETIC DATA: {dataset.root} is a synthetic stand-in made by "
        f"'anmrehab trsp synth'{made}, not the real TRSP recordings; results from it say "
        f"nothing about real people"
    )


def provenance(dataset: Dataset, **extra) -> dict:
    """Where a result made from ``dataset`` came from (for a JSON file beside it)."""
    return {
        "source": str(dataset.root),
        "synthetic": bool(dataset.synthetic),
        "synthetic_info": dataset.synthetic_info if dataset.synthetic else None,
        "anmrehab_version": __version__,
        **extra,
    }


@dataclass
class Inventory:
    """A TRSP folder's contents. A task cell is the frame counts of its trials (``"a+b"`` for
    repeated sessions), :data:`MISSING` for an expected task that is absent, or ``""``."""

    dataset: Dataset
    banner: str | None
    #: Column labels of the task cells: ``"Fwr L"``, ``"Fwr R"``, ``"Sd2Sd L"``, ``"Sd2Sd R"``.
    columns: list[str]
    #: Per subject: subject, group, affected side ('' for the healthy), then the normal tasks.
    normal: list[list]
    #: Per subject that has (or should have) them: subject, then the LnFwr tasks.
    compensations: list[list]
    #: Other compensations (TrRot, ShElev): ``(subject, [(task label, frames), …])``.
    others: list[tuple[str, list[tuple[str, int]]]] = field(default_factory=list)
    repeated: bool = False  # some trial was recorded in two sessions
    n_frames: int = 0
    unusable: list[str] = field(default_factory=list)  # subject folders with no readable trial
    gaps: dict[str, list[str]] = field(default_factory=dict)  # subject -> missing tasks
    warnings: list[str] = field(default_factory=list)


def _cell(trials, movement, side, compensation, expected):
    found = [
        t for t in trials if (t.movement, t.side, t.compensation) == (movement, side, compensation)
    ]
    if found:
        found.sort(key=lambda t: t.repeat or 0)
        return "+".join(str(t.n_frames) for t in found)
    return MISSING if expected else ""


def inventory(path, *, strict: bool = False) -> Inventory:
    """Read the TRSP folder at ``path`` (see :func:`~anmrehab.data.trsp.load_dataset`; with
    ``strict`` the first unreadable trial is an error) and take stock of it."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = load_dataset(path, strict=strict)
    tasks = [(m, s) for m in MOVEMENTS for s in SIDES]
    inv = Inventory(
        ds, dataset_banner(ds), [f"{_SHORT[m]} {s}" for m, s in tasks], normal=[], compensations=[]
    )
    for subj in ds.subjects():
        trials = ds.find(subject=subj)
        group = trials[0].group
        inv.repeated = inv.repeated or any(t.repeat for t in trials)
        affected = AFFECTED_SIDE.get(subj, "?") if group == "patient" else ""
        inv.normal.append(
            [subj, group, affected, *(_cell(trials, m, s, None, True) for m, s in tasks)]
        )
        if group == "healthy" or any(t.compensation for t in trials):
            inv.compensations.append(
                [subj, *(_cell(trials, m, s, "LnFwr", group == "healthy") for m, s in tasks)]
            )
        others = [t for t in trials if t.compensation not in (None, "LnFwr")]
        others.sort(key=lambda t: (COMPENSATIONS.index(t.compensation), t.movement, t.side))
        if others:
            inv.others.append((subj, [(t.task.label, t.n_frames) for t in others]))
    inv.n_frames = sum(t.n_frames for t in ds.trials)
    subjects_dir, _ = locate(path)
    on_disk = {
        p.code
        for d in subjects_dir.iterdir()
        if d.is_dir() and (p := parse_subject(d.name)) is not None
    }
    inv.unusable = sorted(on_disk - set(ds.subjects()))
    inv.gaps = {s: g for s, g in ds.missing().items() if g}
    inv.warnings = list(ds.warnings) + [
        str(w.message) for w in caught if str(w.message) not in ds.warnings
    ]
    return inv
