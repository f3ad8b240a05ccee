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

from pydantic import Field, InstanceOf

from anmrehab.anm import ANMParams
from anmrehab.baselines import learner_names, learner_record
from anmrehab.baselines.base import LEARNER, REGISTRY
from anmrehab.errors import OptionError
from anmrehab.plan.request.limits import Limits, default_limits
from anmrehab.plan.request.schema import settings
from anmrehab.rehab.progressive import StopRule
from anmrehab.schema.base import Above, Count, Text, option
from anmrehab.schema.limits import LIMITS
from anmrehab.tasks import CARTESIAN_RANGE

__all__ = ["BOUNDS_SCOPES", "WARM_STARTS", "PlanRequest", "RecordingsSource", "TRSPSource"]

WARM_STARTS = ("healthy", "none")
#: Which trajectories fix the learner's normalisation bounds (:mod:`.source.trsp`).
BOUNDS_SCOPES = ("movement_side", "dataset")
Side = Literal["L", "R"]


@settings
class TRSPSource:
    """A patient, a movement and an arm of a TRSP tree (``root``; None: the synthetic
    stand-in)."""

    patient: Text[100] = option(doc="A patient of the TRSP tree (P01 …).", title="--patient")
    movement: Literal["Fwr_Bck", "Sd2Sd_Bck"] = option(doc="The movement.", title="--movement")
    side: Side = option(doc="The patient's moving arm.", title="--side")
    root: Text[4096] | None = option(
        None, "The TRSP tree; None: the synthetic stand-in.", title="--trsp"
    )
    kind: Literal["trsp"] = option("trsp", "Where the recordings come from.")


#: The command line's bounds (anmrehab.schema.limits), as the fields' types.
Stages = Count[1, LIMITS["--stages"].hi]
Evals = Count[1, LIMITS["--evals"].hi]
Seed = Count[0, LIMITS["--seed"].hi]
#: The healthy recordings of a plan from files: one to 1,000 of them.
Healthy = Annotated[tuple[Text[8192], ...], Field(min_length=1, max_length=1000)]


@settings
class RecordingsSource:
    """A patient's recording and the healthy recordings to match it against, as files: the
    trajectory CSV format (``t,x,y,z``) or C3D (``marker``, the hand marker's label);
    ``units`` of the coordinates; ``side``, the patient's moving arm."""

    patient: Text[4096] = option(doc="The patient's recording.", title="--patient-file")
    healthy: Healthy = option(
        doc="NAME=COMPENSATORY,NORMAL recordings of a healthy participant.", title="--healthy"
    )
    side: Side = option(doc="The patient's moving arm.", title="--side")
    marker: Text[200] | None = option(None, "The hand marker of a C3D file.", title="--marker")
    units: Literal["m", "cm", "mm"] = option("m", "Units of the coordinates.", title="--units")
    kind: Literal["recordings"] = option("recordings", "Where the recordings come from.")


@settings
class PlanRequest:
    """Every setting of one plan; the defaults are the paper's and ours (docs/plan.md)."""

    source: InstanceOf[TRSPSource] | InstanceOf[RecordingsSource] = option(
        doc="Where the recordings come from."
    )
    k: Stages = option(
        2,
        "K intermediate trajectories between the patient's and the healthy movement; the "
        "paper uses 2.",
        title="--stages",
    )
    scale: Text[100] = option("quick", "The scale of the learning (its cycles).", title="--scale")
    params: InstanceOf[ANMParams] = option(
        doc="The ANM's parameters (the scale's).",
        factory=lambda: ANMParams(neurons_per_subnet=33),
    )
    stop: InstanceOf[StopRule] | None = option(doc="When a stage stops learning.", factory=StopRule)
    warm_cycles: Count[1, 10**6] = option(800, "Cycles of the warm start.")
    stage_input: Literal["previous_output", "compensatory", "previous_target"] = option(
        "previous_output", "What each stage learns from.", title="--stage-input"
    )
    warm_start: Literal["healthy", "none"] = option(
        "healthy", "What the first stage starts from.", title="--warm-start"
    )
    learner: Text[100] = option("anm", "Who learns the stages (a learner).", title="--learner")
    stage_evals: Evals | None = option(
        None, "Fitness evaluations per stage; None: the stop rule's.", title="--evals"
    )
    seed: Seed = option(0, "Seed of the learning.", title="--seed")
    limits: InstanceOf[Limits] = option(doc="The safety limits.", factory=default_limits)
    ik_tol: Above[0, 0.01] = option(1e-5, "Inverse kinematics' tolerance, m.")
    sample_period: Above[0, 0.1] = option(0.02, "Seconds between exported samples.")
    replay: bool = option(True, "Replay each stage on the MuJoCo arm.")
    metric: Literal["euclidean", "dtw"] = option("euclidean", "How patients are matched.")
    bounds_scope: Literal["movement_side", "dataset"] = option(
        "movement_side", "Which trajectories fix the learner's bounds."
    )

    def __post_init__(self):
        name = self.learner
        if name in learner_names(LEARNER):
            return
        if name in REGISTRY:
            raise OptionError(
                f"--learner {name!r} is a bound (an oracle that reads the target), not a "
                f"learner; learners: {', '.join(learner_names(LEARNER))}"
            )
        learner_record(name)  # the registry's message, with the closest name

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
            # every stage's range: this, resolved once over the plan's movements
            "output_range": CARTESIAN_RANGE,
        }
