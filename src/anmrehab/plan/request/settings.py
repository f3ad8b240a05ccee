"""``PlanRequest``: every setting of a plan, built once (by the command line), validated once,
passed down whole and recorded whole in ``plan.json`` (docs/plan.md).

Where the recordings come from is a source spec: :class:`TRSPSource` (a patient, a movement
and an arm of a Toronto Rehab Stroke Pose tree, or of its synthetic stand-in) or
:class:`RecordingsSource` (a patient recording and a set of healthy recordings as trajectory
CSVs or C3D files, :mod:`anmrehab.plan.source.recordings`).
"""

from __future__ import annotations

import dataclasses
from typing import Annotated, Literal

from pydantic import Field, InstanceOf, field_validator

from anmrehab.anm import ANMParams
from anmrehab.baselines import learner_names, learner_record
from anmrehab.baselines.base import LEARNER, REGISTRY
from anmrehab.plan.request.limits import Limits, default_limits
from anmrehab.plan.request.schema import settings
from anmrehab.rehab.progressive import StopRule

__all__ = ["BOUNDS_SCOPES", "WARM_STARTS", "PlanRequest", "RecordingsSource", "TRSPSource"]

WARM_STARTS = ("healthy", "none")
#: Which trajectories fix the learner's normalisation bounds (:mod:`.source.trsp`).
BOUNDS_SCOPES = ("movement_side", "dataset")
Side = Literal["L", "R"]


@settings
class TRSPSource:
    """A patient, a movement and an arm of a TRSP tree (``root``; None: the synthetic
    stand-in)."""

    patient: str = Field(title="--patient")
    movement: Literal["Fwr_Bck", "Sd2Sd_Bck"] = Field(title="--movement")
    side: Side = Field(title="--side")
    root: str | None = Field(default=None, title="--trsp")
    kind: Literal["trsp"] = "trsp"


@settings
class RecordingsSource:
    """A patient's recording and the healthy recordings to match it against, as files: the
    trajectory CSV format (``t,x,y,z``) or C3D (``marker``, the hand marker's label);
    ``units`` of the coordinates; ``side``, the patient's moving arm."""

    patient: str = Field(title="--patient-file")
    healthy: tuple[str, ...] = Field(min_length=1, title="--healthy")
    side: Side = Field(title="--side")
    marker: str | None = Field(default=None, title="--marker")
    units: Literal["m", "cm", "mm"] = Field(default="m", title="--units")
    kind: Literal["recordings"] = "recordings"


@settings
class PlanRequest:
    """Every setting of one plan; the defaults are the paper's and ours (docs/plan.md)."""

    source: InstanceOf[TRSPSource] | InstanceOf[RecordingsSource]
    k: Annotated[int, Field(ge=1)] = Field(
        default=2,
        title="--stages",
        description="K ≥ 1 intermediate trajectories between the patient's and the healthy "
        "movement; the paper uses 2",
    )
    scale: str = Field(default="quick", title="--scale")
    params: InstanceOf[ANMParams] = dataclasses.field(
        default_factory=lambda: ANMParams(neurons_per_subnet=33)
    )
    stop: InstanceOf[StopRule] | None = dataclasses.field(default_factory=StopRule)
    warm_cycles: Annotated[int, Field(ge=1)] = 800
    stage_input: Literal["previous_output", "compensatory", "previous_target"] = Field(
        default="previous_output", title="--stage-input"
    )
    warm_start: Literal["healthy", "none"] = Field(default="healthy", title="--warm-start")
    learner: str = Field(default="anm", title="--learner")
    stage_evals: Annotated[int, Field(ge=1)] | None = Field(default=None, title="--evals")
    seed: Annotated[int, Field(ge=0)] = Field(default=0, title="--seed")
    limits: InstanceOf[Limits] = dataclasses.field(default_factory=default_limits)
    ik_tol: Annotated[float, Field(gt=0, le=0.01)] = 1e-5
    sample_period: Annotated[float, Field(gt=0, le=0.1)] = 0.02
    replay: bool = True
    metric: Literal["euclidean", "dtw"] = "euclidean"
    bounds_scope: Literal["movement_side", "dataset"] = "movement_side"

    @field_validator("learner")
    @classmethod
    def _a_learner(cls, name: str) -> str:
        if name in learner_names(LEARNER):
            return name
        if name in REGISTRY:
            raise ValueError(
                f"{name!r} is a bound (an oracle that reads the target), not a learner; "
                f"learners: {', '.join(learner_names(LEARNER))}"
            )
        try:
            learner_record(name)
        except Exception as exc:  # the registry's message, with the closest name
            raise ValueError(str(exc)) from None
        return name

    @property
    def record(self):
        """The learner's registry record."""
        return learner_record(self.learner)

    def to_dict(self) -> dict:
        """Every setting, JSON-ready."""
        src = dataclasses.asdict(self.source)
        return {
            "source": {k: list(v) if isinstance(v, tuple) else v for k, v in src.items()},
            "stages_k": self.k,
            "scale": self.scale,
            "learner": self.learner,
            "stage_evals": self.stage_evals,
            "stage_input": self.stage_input,
            "warm_start": self.warm_start,
            "warm_cycles": self.warm_cycles,
            "stop_rule": None if self.stop is None else self.stop.to_dict(),
            "seed": self.seed,
            "params": self.params.to_dict(),
            "params_digest": self.params.digest(),
            "ik_tol_m": self.ik_tol,
            "sample_period_s": self.sample_period,
            "replay": self.replay,
            "metric": self.metric,
            "bounds_scope": self.bounds_scope,
        }
