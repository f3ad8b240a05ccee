"""The project's own files, read back: each one's fields, types and bounds, checked by pydantic
before anything is taken from it.

======================  ===========================================================
file                    model
======================  ===========================================================
``run.json``            :class:`RunJson` (a learning run, ``anmrehab learn``)
``manifest.json``       :class:`Manifest` (a reproduction or comparison folder)
``runs/**/*.json``      :class:`RunRecord` (one finished run of a reproduction)
``SYNTHETIC.json``      :class:`SyntheticMarker` (the synthetic TRSP stand-in)
``.anmrehab.json``      :class:`OwnershipRecord` (which entries of a folder are whose)
checkpoint ``meta``     :class:`anmrehab.anm.checkpoint.CheckpointMeta` (beside the format)
======================  ===========================================================

A file is read whole (it is small; each has a byte limit), parsed by pydantic's JSON reader
(so nesting deeper than it allows, numbers of thousands of digits and invalid UTF-8 are
refused like any malformed file) and checked strictly. :func:`read_json` turns any failure
into one line: the file, what it is not, the first problem, and what to do.
"""

from __future__ import annotations

import typing
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from anmrehab.data.reading import check_input_file
from anmrehab.errors import OptionError
from anmrehab.schema.base import Above, Count, Real, Text, message, show
from anmrehab.schema.limits import LIMITS

__all__ = [
    "Manifest",
    "ManifestHead",
    "OwnershipRecord",
    "RunJson",
    "RunRecord",
    "StageRecord",
    "SyntheticMarker",
    "parse_json",
    "read_json",
]

#: A path as a record stores it.
PathText = Text[4096]
Seed = Count[0, LIMITS["--seed"].hi]
Cycles = Count[0, LIMITS["--cycles"].hi]
Budget = Count[1, LIMITS["--cycles"].hi]
Seconds = Real[0, None]
Step = Above[0, 3600]


class _Record(BaseModel):
    """A record this project wrote: strict types; fields a later version adds are kept."""

    model_config = ConfigDict(strict=True, extra="allow", allow_inf_nan=False)


class RunJson(_Record):
    """``run.json`` of a learning run (:mod:`anmrehab.learning`)."""

    anmrehab_version: Text[100]
    status: Literal["running", "done", "interrupted"]
    task: Literal["arm", "cartesian"]
    title: Text[4096]
    input: PathText
    target: PathText
    target_dt: Step = 0.3
    seed: Seed | None
    init: PathText | None = None
    cycles: Budget
    cycles_done: Cycles
    start_cycle: Count[0, 10**12]
    params: dict[str, Any]
    params_digest: Text[64] = ""
    best_constant_dtw: Real[0, None]
    carry_over_dtw: Real[0, None] | None = None
    output_range: Text[1000] | None = None
    wall_time_s: Seconds

    @model_validator(mode="after")
    def _done_within(self):
        if self.cycles_done > self.cycles:
            raise ValueError(f"cycles_done {self.cycles_done} is more than cycles {self.cycles}")
        return self


class Invocation(_Record):
    started: Text[64]
    executor: Text[1000] = ""


class Manifest(_Record):
    """``manifest.json`` of a reproduction's folder (:mod:`anmrehab.experiments.framework`)."""

    format: Literal[1]
    command: Text[200]
    settings: dict[str, Any]
    settings_digest: Text[128]
    started: Text[64]
    invocations: list[Invocation] = Field(max_length=100_000)
    status: Literal["running", "done"] = "running"


class StageRecord(BaseModel):
    """One stage of a finished run (:func:`anmrehab.experiments.framework.chain.execute`)."""

    model_config = ConfigDict(strict=True, extra="allow", allow_inf_nan=True)

    label: Text[1000] | None = None
    input: Text[1000]
    target: Text[1000]
    carry_over: float | None = None
    best_constant: float
    first: float
    final: float
    output: list[tuple[float, float, float]] = Field(max_length=10**7)


class RunRecord(_Record):
    """One finished run's record under ``runs/``."""

    format: Count[0, 1000]
    name: Text[1000]
    spec: dict[str, Any]
    spec_digest: Text[128]
    version: Text[100]
    stages: list[StageRecord] = Field(min_length=1, max_length=10_000)
    elapsed_s: Seconds = 0.0


class SyntheticMarker(BaseModel):
    """``SYNTHETIC.json`` beside a synthetic TRSP tree (:mod:`anmrehab.data.trsp.synth`).

    Every field may be missing (the marker alone makes the data synthetic); those present
    are checked."""

    model_config = ConfigDict(strict=True, extra="allow", allow_inf_nan=False)

    synthetic: bool = True
    statement: Text[10_000] = ""
    generator: Text[200] = ""
    generator_version: Text[100] = ""
    seed: Seed | None = None
    profile: Literal["tiny", "full"] | None = None
    n_styles: Count[1, 1000] | None = None
    styles: dict[Text[100], Count[0, 1000]] = Field(default_factory=dict, max_length=10_000)
    note: Text[10_000] = ""


class Owner(_Record):
    """One command's part of an ownership record."""

    entries: list[Text[255]] = Field(max_length=100_000)
    anmrehab_version: Text[100] | None = None


class OwnershipRecord(_Record):
    """``.anmrehab.json``: per command, the top-level entries of the folder it wrote
    (:mod:`anmrehab.folders.ownership`)."""

    format: Count[1, 1000]
    owners: dict[Text[200], Owner] = Field(max_length=1000)


class ManifestHead(BaseModel):
    """What a folder check reads of a ``manifest.json``: the command that wrote it."""

    model_config = ConfigDict(strict=True, extra="allow")

    command: Text[200] | None = None


def _annotations(model) -> dict:
    hints = typing.get_type_hints(model, include_extras=True)
    return {name: hints[name] for name in model.model_fields}


def parse_json(data: bytes | str, model: type[BaseModel], label: str = ""):
    """``data`` as an instance of ``model``; else ``ValueError`` naming the first problem."""
    try:
        return model.model_validate_json(data)
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        if err["type"] == "json_invalid":
            raise ValueError(f"not valid JSON ({err.get('ctx', {}).get('error', '')})") from None
        if err["type"] == "model_type":
            raise ValueError(
                f"a JSON object is needed, and it holds {show(err.get('input'))}"
            ) from None
        raise ValueError(message(exc, label, _annotations(model))) from None


def read_json(path, model: type[BaseModel], *, what: str, fix: str, max_bytes: int = 16 << 20):
    """The file ``path`` checked as ``model``; else :class:`OptionError`
    ``PATH: <problem>; it is not <what>; <fix>``."""
    p = Path(path)
    try:
        check_input_file(p, max_bytes=max_bytes, raise_with=fix)
        data = p.read_bytes()
    except ValueError as exc:
        raise OptionError(f"{p}: {exc}") from None
    except OSError as exc:
        raise OptionError(f"{p}: cannot be read ({exc.strerror or exc}); {fix}") from None
    try:
        return parse_json(data, model)
    except ValueError as exc:
        raise OptionError(f"{p}: {exc}: it is not {what}; {fix}") from None
