"""Finished runs' records read back: a run's record by experiment, key and seed, and one of
its stages by label."""

from __future__ import annotations

from anmrehab.experiments.framework.spec import run_name

__all__ = ["record_of", "stage_by_label"]


def record_of(records: dict, experiment: str, key: str, seed: int) -> dict | None:
    """The record of run ``experiment/key`` at ``seed`` (None if it has not finished)."""
    return records.get(run_name(experiment, key, seed))


def stage_by_label(record: dict, label: str) -> dict:
    """The stage of ``record`` called ``label`` (:class:`KeyError` if there is none)."""
    for st in record["stages"]:
        if st["label"] == label:
            return st
    raise KeyError(label)
