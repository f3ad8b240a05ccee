"""One synthetic trial, in memory: the camera-space skeleton, the frame labels and the true
repetition boundaries."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anmrehab.data.trsp.constants import COMPENSATIONS, DT, MOVEMENTS, SIDES
from anmrehab.data.trsp.names import TaskName
from anmrehab.data.trsp.synth.body import skeleton
from anmrehab.data.trsp.synth.cohort import check_profile, plan
from anmrehab.data.trsp.synth.params import PARAMS, SynthParams
from anmrehab.data.trsp.synth.people import camera, check_seed, person, stream, subject_key, uniform
from anmrehab.data.trsp.synth.sensor import kinect_noise, to_camera
from anmrehab.data.trsp.synth.timeline import timeline

__all__ = ["SynthTrial", "generate", "synth_trial"]


@dataclass(frozen=True)
class SynthTrial:
    """One generated trial; ``boundaries`` are the true repetitions as half-open frame ranges
    ``[start, stop)`` from movement onset to the end of the return."""

    subject: str
    task: TaskName
    positions: np.ndarray  # (frames, 25, 3), camera space, metres
    labels: np.ndarray  # (frames,)
    boundaries: tuple[tuple[int, int], ...]
    dt: float = DT


def synth_trial(
    seed: int, subject: str, task: TaskName, *, profile: str = "full", params: SynthParams = PARAMS
) -> SynthTrial:
    """Generate one trial. Depends only on (seed, subject, task, profile)."""
    seed = check_seed(seed)
    check_profile(profile)
    who = person(seed, subject, params)
    cam = camera(seed, params)
    key = (
        3,
        *subject_key(subject),
        MOVEMENTS.index(task.movement),
        SIDES.index(task.side),
        0 if task.compensation is None else 1 + COMPENSATIONS.index(task.compensation),
        task.repeat or 0,
    )
    rng = stream(seed, *key)
    affected = who.affected == task.side
    scale = params.tiny_time_scale if profile == "tiny" else 1.0
    tl = timeline(rng, who, affected=affected, scale=scale, p=params)
    J, labels = skeleton(who, task, tl, rng, params, affected=affected)
    P = to_camera(J, who, cam)
    sigma = uniform(rng, params.jitter) * (params.patient_jitter if who.severity > 0 else 1.0)
    P = P + kinect_noise(rng, P.shape, min(sigma, params.jitter[1]), params)
    P.setflags(write=False)
    labels.setflags(write=False)
    return SynthTrial(subject, task, P, labels, tl.boundaries)


def generate(seed: int, profile: str = "full", *, params: SynthParams = PARAMS):
    """All trials of a profile, in :func:`plan` order (in memory; nothing is written)."""
    return [synth_trial(seed, s, t, profile=profile, params=params) for s, t in plan(profile)]
