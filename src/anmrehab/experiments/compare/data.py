"""The Toronto pairs of the comparison: each healthy participant's lean-forward (LnFwr)
compensatory → normal central trajectories, left arm, from a TRSP folder or the synthetic
stand-in (seed 0, the scale's profile), with the whole dataset's bounds."""

from __future__ import annotations

import tempfile

import numpy as np

from anmrehab.data.trsp import centrals, dataset_bounds, load_dataset
from anmrehab.data.trsp.synth import write_synthetic
from anmrehab.errors import DatasetError

__all__ = ["toronto_pairs"]


def _load(data: str | None, profile: str):
    with tempfile.TemporaryDirectory() as tmp:
        if data is None:
            path = write_synthetic(tmp, seed=0, profile=profile)
            info = {"source": "synthetic stand-in", "seed": 0, "profile": profile}
        else:
            path = data
            info = {"source": str(data)}
        ds = load_dataset(path)
        info["synthetic"] = bool(ds.synthetic)
        if data is not None and ds.synthetic:  # say how it was made, not a (temporary) folder
            si = ds.synthetic_info or {}
            info.update({k: si[k] for k in ("seed", "profile") if k in si})
            info["source"] = "synthetic stand-in, read from a folder"
        normal = centrals(ds, group="healthy", side="L", compensation=None)
        comp = centrals(ds, group="healthy", side="L", compensation="LnFwr")
        bounds = dataset_bounds(ds)
    return path, info, normal, comp, bounds


def toronto_pairs(scale, data: str | None) -> tuple[list[dict], np.ndarray, dict]:
    """``(pairs, bounds (2, 3), provenance)`` for ``scale.toronto_pairs`` (names, a count or
    None for all); :class:`DatasetError` if none of them is in the data."""
    path, info, normal, comp, bounds = _load(data, scale.trsp_profile)
    pairs = []
    for (subj, mov, side, _), traj in sorted(comp.items()):
        key = (subj, mov, side, None)
        if key in normal:
            pairs.append(
                {
                    "name": f"{subj}_{mov}_{side}",
                    "input": np.array(traj.points),
                    "target": np.array(normal[key].points),
                }
            )
    if not pairs:
        raise DatasetError(
            f"{path}: no healthy participant has both a normal and a lean-forward (LnFwr) "
            f"left-arm movement; the Toronto comparison needs such pairs"
        )
    wanted = scale.toronto_pairs
    if isinstance(wanted, int):
        pairs = pairs[:wanted]
    elif wanted is not None:
        have = {x["name"] for x in pairs}
        info["missing_pairs"] = [n for n in wanted if n not in have]
        pairs = sorted(
            (x for x in pairs if x["name"] in wanted), key=lambda x: wanted.index(x["name"])
        )
        if not pairs:
            raise DatasetError(
                f"{path}: none of the pairs {', '.join(wanted)} (the paper's Tables 22–23) "
                f"has both movements; available: {', '.join(sorted(have)[:8])} …"
            )
    b = np.stack([bounds.lo, bounds.hi])
    return pairs, b, info
