"""Input encoding and output decoding (docs/model.md §4–§5; the paper's Eq. 1 and Eq. 2).

**Streaming input.** Each axis of the input trajectory is normalised to [0, 1] with fixed
bounds and quantised into ``levels`` levels, which gives ``3 · levels`` input lines
(line = axis · levels + level). Point k is presented at step ``k · Δ_in``: its three lines are
active at that step.

**Decoding.** The neurons of a subnet are split into G equal groups of consecutive bundles.
Within a group, the spikes of the enabled neurons are merged and sorted; each inter-spike
interval Δt is normalised to ``t = min(Δt / Δ_max, 1)`` and mapped through the group's sigmoid
(Eq. 1 or Eq. 2); the m values are then resampled *by index* to N samples. A group with fewer
than two spikes outputs a constant: the equation at t = 1 (``silent="top"``) or the rest value
(``silent="rest"``).

With ``output_range="task"`` (our default) the sigmoid's [t = 0, t = 1] span is mapped onto the
task's bounds; with ``"paper"`` the printed constants are used as they are.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from anmrehab.anm.params import ANMParams
from anmrehab.errors import ShapeError

__all__ = ["decode_reference", "decode_subnet", "encode_input", "spike_times"]


def encode_input(points: np.ndarray, bounds: np.ndarray, levels: int) -> np.ndarray:
    """(N, 3) points → (N, 3) int64 input line ids (axis · levels + level)."""
    pts = np.asarray(points, dtype=np.float64)
    b = np.asarray(bounds, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ShapeError(f"input trajectory must be (N, 3), got {pts.shape}")
    if b.shape != (2, 3) or not np.all(b[1] > b[0]):
        raise ShapeError(f"input bounds must be (2, 3) with hi > lo, got {b.tolist()}")
    u = np.clip((pts - b[0]) / (b[1] - b[0]), 0.0, 1.0)
    level = np.minimum((u * levels).astype(np.int64), levels - 1)
    return level + levels * np.arange(3, dtype=np.int64)[None, :]


def spike_times(raster_row: np.ndarray) -> np.ndarray:
    """Firing times of one neuron from its raster row."""
    return np.flatnonzero(raster_row)


def _affine(sig, params: ANMParams, lo: float, hi: float):
    """Coefficients (a, b) with value = a · sigmoid(t) + b."""
    if params.output_range == "paper":
        return 1.0, 0.0
    s0, s1 = float(sig(0.0)), float(sig(1.0))
    a = (hi - lo) / (s1 - s0)
    return a, lo - a * s0


def decode_reference(
    raster: np.ndarray,
    mask: np.ndarray,
    n_out: int,
    params: ANMParams,
    sigmoid,
    bounds: np.ndarray,
    rest: np.ndarray,
) -> np.ndarray:
    """Readable decoding of one subnet: raster (M, T), mask (M,) → (G, n_out) sequences."""
    n_neurons = raster.shape[0]
    n_groups = bounds.shape[0]
    per = n_neurons // n_groups
    out = np.empty((n_groups, n_out))
    for g in range(n_groups):
        a, b = _affine(sigmoid, params, bounds[g, 0], bounds[g, 1])
        merged = []
        for n in range(g * per, (g + 1) * per):
            if mask[n]:
                merged.extend(spike_times(raster[n]).tolist())
        merged.sort()
        if len(merged) < 2:
            value = rest[g] if params.silent == "rest" else a * float(sigmoid(1.0)) + b
            out[g] = value
            continue
        t = np.minimum(np.diff(merged) / params.delta_max, 1.0)
        vals = a * sigmoid(t) + b
        # resample the m values to n_out samples by index
        m = vals.size
        out[g] = np.interp(np.linspace(0.0, m - 1, n_out), np.arange(m), vals)
    return out


@njit(cache=True, nogil=True)
def _decode_kernel(
    raster, mask, n_groups, delta_max, scale, gain, offset, coef_a, coef_b, silent_rest, rest, out
):
    n_neurons, n_steps = raster.shape
    per = n_neurons // n_groups
    n_out = out.shape[1]
    vals = np.empty(n_neurons * n_steps + 1)
    for g in range(n_groups):
        a = coef_a[g]
        b = coef_b[g]
        n_spk = 0
        prev = -1
        m = 0
        for t in range(n_steps):
            cnt = 0
            for n in range(g * per, (g + 1) * per):
                if mask[n]:
                    cnt += raster[n, t]
            for _ in range(cnt):
                if n_spk > 0:
                    x = (t - prev) / delta_max
                    if x > 1.0:
                        x = 1.0
                    vals[m] = a * (scale / (1.0 + np.exp(-gain * (x - 0.5) * 2.0)) + offset) + b
                    m += 1
                prev = t
                n_spk += 1
        if n_spk < 2:
            if silent_rest:
                v = rest[g]
            else:
                v = a * (scale / (1.0 + np.exp(-gain * 0.5 * 2.0)) + offset) + b
            for j in range(n_out):
                out[g, j] = v
        elif m == 1:
            for j in range(n_out):
                out[g, j] = vals[0]
        else:
            for j in range(n_out):
                pos = j * (m - 1) / (n_out - 1) if n_out > 1 else 0.0
                i0 = int(pos)
                if i0 >= m - 1:
                    out[g, j] = vals[m - 1]
                else:
                    f = pos - i0
                    out[g, j] = vals[i0] * (1.0 - f) + vals[i0 + 1] * f


class Decoder:
    """Numba decoding bound to one task's equation and bounds (built once per task)."""

    def __init__(
        self, params: ANMParams, sigmoid, bounds: np.ndarray, rest: np.ndarray, n_out: int
    ):
        bounds = np.asarray(bounds, dtype=np.float64)
        self.n_groups = bounds.shape[0]
        self.n_out = int(n_out)
        self.sigmoid = sigmoid
        coef = [_affine(sigmoid, params, lo, hi) for lo, hi in bounds]
        self.coef_a = np.array([c[0] for c in coef])
        self.coef_b = np.array([c[1] for c in coef])
        self.rest = np.asarray(rest, dtype=np.float64)
        self.silent_rest = params.silent == "rest"
        self.delta_max = float(params.delta_max)

    def __call__(self, raster: np.ndarray, mask: np.ndarray, out: np.ndarray | None = None):
        if out is None:
            out = np.empty((self.n_groups, self.n_out))
        _decode_kernel(
            raster,
            mask,
            self.n_groups,
            self.delta_max,
            self.sigmoid.scale,
            self.sigmoid.gain,
            self.sigmoid.offset,
            self.coef_a,
            self.coef_b,
            self.silent_rest,
            self.rest,
            out,
        )
        return out


def decode_subnet(raster, mask, n_out, params, sigmoid, bounds, rest):
    """Fast decoding of one subnet; same result as :func:`decode_reference`."""
    return Decoder(params, sigmoid, bounds, rest, n_out)(raster, mask)
