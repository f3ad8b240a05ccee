"""A plan's inputs from a TRSP tree, gathered and checked (paper §4.2.2, Table 20;
docs/plan.md).

:func:`prepare_trsp` checks a request (patient, movement, arm) against a dataset and returns a
:class:`PlanSource`: the match to the nearest healthy participant's LnFwr compensatory
movement (a nearer one without the normal movement on that arm is passed over), the patient's
movement where the plan starts, the matched participant's normal movement where it ends, both
shoulder tracks, the patient's body frame, and the learner's normalisation bounds
(:func:`learner_bounds`).
"""

from __future__ import annotations

import warnings

from anmrehab.data.trsp import (
    Bounds,
    Dataset,
    TRSPWarning,
    central_trajectory,
    centrals,
    coordinate_bounds,
    dataset_bounds,
    normalise_movement,
    normalise_side,
    normalise_subject,
)
from anmrehab.errors import DatasetError, OptionError
from anmrehab.plan.request.settings import BOUNDS_SCOPES, TRSPSource
from anmrehab.plan.source.frame import body_frame, joint_central
from anmrehab.plan.source.model import PlanSource
from anmrehab.rehab.clustering import cluster_movement
from anmrehab.rehab.matching import match_patients

__all__ = ["COMPENSATION", "learner_bounds", "prepare_trsp"]

COMPENSATION = "LnFwr"  # paper §4.2: "all use the lean-forward (LnFwr) compensation action"


def learner_bounds(
    dataset: Dataset, movement: str, side: str, *, scope: str = "movement_side"
) -> Bounds:
    """The fixed bounds the learner normalises inputs and outputs with [default].

    ``"movement_side"``: the bounds (10 % margin) of every central trajectory of this movement
    and arm in the dataset: every participant, normal and compensatory, healthy and patient.
    Every task that transfers to another (a cluster's members, a progressive stage, a plan)
    stays within one movement and arm, so the encoding is the same across them.
    ``"dataset"``: the bounds of the whole dataset (:func:`~anmrehab.data.trsp.dataset_bounds`),
    both arms included; an axis then spans about twice what one arm uses, and a movement gets
    fewer of the decoder's output levels (docs/reproduction.md measures the difference).
    """
    if scope not in BOUNDS_SCOPES:
        raise OptionError(f"bounds scope {scope!r} is unknown; choose {', '.join(BOUNDS_SCOPES)}")
    if scope == "dataset":
        return dataset_bounds(dataset)
    cents = centrals(dataset, movement=normalise_movement(movement), side=normalise_side(side))
    if not cents:
        raise DatasetError(f"no {movement}_{side} trials to take the learner's bounds from")
    return coordinate_bounds(cents.values())


def _quiet_central(trials, name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        return central_trajectory(trials, name=name)


def _quiet_joint(trials, joint):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        return joint_central(trials, joint)


def prepare_trsp(
    dataset: Dataset,
    spec: TRSPSource,
    *,
    metric: str = "euclidean",
    bounds_scope: str = "movement_side",
) -> PlanSource:
    """Check the request ``spec`` against ``dataset`` and gather the plan's inputs.

    Raises :class:`DatasetError` naming what is missing and what is available: an unknown
    patient, a movement or arm the patient lacks, no healthy compensatory trials to match
    against, or no matched participant with the normal movement.
    """
    patient = spec.patient
    movement, side = normalise_movement(spec.movement), normalise_side(spec.side)
    patients = dataset.subjects("patient")
    try:
        code = normalise_subject(patient)
    except OptionError:
        raise DatasetError(
            f"--patient {patient!r} is not a subject code; patients in the "
            f"dataset: {', '.join(patients) or 'none'}"
        ) from None
    if code not in patients:
        what = (
            "a healthy participant, not a patient"
            if code in dataset.subjects("healthy")
            else "not in the dataset"
        )
        raise DatasetError(
            f"--patient {code} is {what}; patients in the dataset: {', '.join(patients) or 'none'}"
        )
    own = dataset.find(subject=code, movement=movement, side=side, compensation=None)
    if not own:
        have = sorted(
            {f"{t.movement} {t.side}" for t in dataset.find(subject=code, compensation=None)}
        )
        raise DatasetError(
            f"{code} has no {movement} trial with the {side} arm; {code} has: "
            f"{', '.join(have) or 'no trials'}"
        )
    comp_trials = dataset.find(
        group="healthy", movement=movement, side=side, compensation=COMPENSATION
    )
    if not comp_trials:
        have = sorted(
            {
                f"{t.movement}_{t.compensation}_{t.side}"
                for t in dataset.find(group="healthy")
                if t.compensation
            }
        )
        raise DatasetError(
            f"no healthy participant has a {COMPENSATION} compensatory trial of {movement} with "
            f"the {side} arm (Rch_{movement}_{COMPENSATION}_{side}) to match {code} against; "
            f"healthy compensatory tasks in the dataset: {', '.join(have) or 'none'}"
        )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TRSPWarning)
        match = match_patients(dataset, movement, side, metric=metric, compensation=COMPENSATION)
    row = match.distances.loc[code].dropna().sort_values(kind="stable")
    ranking = [(str(h), float(d)) for h, d in row.items()]
    passed, chosen = [], None
    for h, d in ranking:
        if dataset.find(subject=h, movement=movement, side=side, compensation=None):
            chosen = (h, d)
            break
        passed.append(h)
    if chosen is None:
        raise DatasetError(
            f"none of the healthy participants with a {COMPENSATION} {movement}_{side} trial "
            f"({', '.join(h for h, _ in ranking)}) has the normal {movement}_{side} movement "
            f"to aim for"
        )
    healthy, dist = chosen
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", TRSPWarning)
            clusters = cluster_movement(dataset, movement, side, metric=metric)
    except DatasetError:
        clusters = None  # fewer than 3 healthy participants: no dendrogram
    h_norm = dataset.find(subject=healthy, movement=movement, side=side, compensation=None)
    h_comp = dataset.find(subject=healthy, movement=movement, side=side, compensation=COMPENSATION)
    sname = f"Shoulder{'Left' if side == 'L' else 'Right'}"
    return PlanSource(
        patient=code,
        movement=movement,
        side=side,
        healthy=healthy,
        distance=dist,
        metric=metric,
        passed_over=passed,
        ranking=ranking,
        patient_movement=_quiet_central(own, f"{code}_{movement}_{side}_central"),
        healthy_compensatory=_quiet_central(
            h_comp, f"{healthy}_{movement}_{COMPENSATION}_{side}_central"
        ),
        healthy_normal=_quiet_central(h_norm, f"{healthy}_{movement}_{side}_central"),
        patient_shoulder=_quiet_joint(own, sname),
        healthy_shoulder=_quiet_joint(h_norm, sname),
        frame=body_frame(own, side),
        bounds=learner_bounds(dataset, movement, side, scope=bounds_scope),
        bounds_scope=bounds_scope,
        synthetic=bool(dataset.synthetic),
        synthetic_info=dataset.synthetic_info if dataset.synthetic else None,
        root=str(dataset.root or ""),
        match=match,
        clusters=clusters,
        warnings=tuple(dataset.warnings_for(movement, side)),
    )
