"""Learning curves of finished runs as figure data: the median and inter-quartile band of
several seeds' histories, and the first stage of a run as one panel."""

from __future__ import annotations

import numpy as np

from anmrehab.experiments.framework.history import stage_history
from anmrehab.experiments.framework.records import record_of
from anmrehab.report.figures import Band, Panel

__all__ = ["band", "first_stage_panel"]


def band(
    histories: list[np.ndarray],
    label: str,
    *,
    start: int = 1,
    color: str | None = None,
    style: str = "-",
) -> Band:
    """A median/IQR :class:`Band` of equal-length histories (cycle ``start`` first)."""
    h = np.vstack(histories)
    q25, med, q75 = np.quantile(h, [0.25, 0.5, 0.75], axis=0)
    x = np.arange(start, start + h.shape[1])
    return Band(label, x, med, q25, q75, color=color, style=style)


def first_stage_panel(
    records: dict, experiment: str, key: str, seeds, title: str, label: str
) -> Panel | None:
    """The learning curve of the first stage of ``experiment/key`` (median and IQR over
    ``seeds``), with its target's best-constant DTW; None if no seed has finished."""
    hs, bc = [], None
    for s in seeds:
        rec = record_of(records, experiment, key, s)
        if rec is not None:
            hs.append(stage_history(rec["stages"][0]))
            bc = rec["stages"][0]["best_constant"]
    if not hs:
        return None
    return Panel(title, [band(hs, label)], hlines=[(bc, "best-constant DTW")])
