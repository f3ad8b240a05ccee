"""A reproduction's plan: its settings, its runs and where they go.

A :class:`RunPlan` holds what a run folder's results depend on (:meth:`RunPlan.settings`:
the anmrehab version, the record format, the scale, the seeds, the ANM parameters and what
the experiment adds), the :class:`RunSpec` s to execute, and the experiment's own context
(the Toronto data, the comparison's pairs) that its table builders read.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from anmrehab import __version__
from anmrehab.anm import ANMParams
from anmrehab.errors import OptionError
from anmrehab.experiments.framework.chain import RECORD_FORMAT
from anmrehab.experiments.framework.scale import Scale
from anmrehab.experiments.framework.spec import RunSpec
from anmrehab.experiments.framework.store import RunStore, run_specs

__all__ = ["RUNS", "RunPlan", "seed_list"]

#: The folder of finished run records inside a run folder.
RUNS = "runs"


def seed_list(seeds) -> list[int]:
    """Seeds ``0 .. seeds − 1``; :class:`OptionError` unless ``seeds`` is an integer ≥ 1."""
    if isinstance(seeds, bool) or int(seeds) < 1:
        raise OptionError(f"--seeds must be an integer ≥ 1, got {seeds!r}")
    return list(range(int(seeds)))


@dataclass
class RunPlan:
    """Every run of one reproduction, and the settings its folder records.

    ``options`` are the command's options that say what it runs (``{"scale": "quick", "seeds":
    3}``): with ``command`` they make :attr:`command_line`, the command a manifest records.
    ``identity`` are the settings that say what is reproduced (e.g. ``{"dataset": "world"}``)
    and ``extra`` those the experiment adds after the parameters; ``units`` names what the
    specs' budgets count (``"cycles"`` or ``"evals"``); ``manifest_extra`` goes into the
    manifest beside the settings (e.g. where the data came from); ``context`` is the
    experiment's own (its table builders read it); ``priority`` orders the runs (default: the
    longest first).
    """

    command: str
    out: Path
    scale: Scale
    seeds: list[int]
    params: ANMParams
    specs: list[RunSpec] = field(default_factory=list)
    identity: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)
    units: str = "cycles"
    manifest_extra: dict = field(default_factory=dict)
    context: Any = None
    priority: Callable[[RunSpec], float] | None = None
    options: dict = field(default_factory=dict)

    def __post_init__(self):
        self.out = Path(self.out)

    @property
    def command_line(self) -> str:
        """The command that makes this folder: ``anmrehab reproduce world --scale quick
        --seeds 3 --out DIR`` (DIR: the folder itself, wherever it is)."""
        opts = " ".join(f"--{k} {v}" for k, v in self.options.items() if v is not None)
        return " ".join(x for x in (self.command, opts, "--out DIR") if x)

    def settings(self) -> dict:
        """What the folder's results depend on; resuming requires all of it to match."""
        out = {"anmrehab_version": __version__, "record_format": RECORD_FORMAT}
        out.update(self.identity)
        out.update(
            {
                "scale": self.scale.to_dict(),
                "seeds": list(self.seeds),
                "params": self.params.to_dict(),
                "params_digest": self.params.digest(),
            }
        )
        out.update(self.extra)
        return json.loads(json.dumps(out))  # tuples as lists, as a manifest reads back

    def settings_digest(self) -> str:
        blob = json.dumps(self.settings(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    @property
    def store(self) -> RunStore:
        return RunStore(self.out / RUNS)

    def run(self, executor, progress=None) -> dict[str, dict]:
        """Execute every run not yet recorded in the folder, by :attr:`priority`; return all
        records (no manifest, no tables: :func:`~anmrehab.experiments.framework.run.run_plan`
        does a whole reproduction)."""
        return run_specs(self.specs, executor, self.store, progress, priority=self.priority)

    @property
    def total(self) -> int:
        """The specs' budgets added up, in :attr:`units` (a stop rule's stage at its cap)."""
        return sum(s.budget for s in self.specs)
