"""The numba decoder: the learner's fast version of :func:`anmrehab.anm.decoding.decode_reference`
(the rules and the three decodings are stated there), and a compiled comparison of outputs.

A test keeps :class:`Decoder` equal to the reference on random rasters, for every decoding.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from anmrehab.anm.decoding import DECODINGS, affine_map, control_weights, value_range
from anmrehab.anm.params import ANMParams

__all__ = ["Decoder", "decode_subnet", "same_output"]


@njit(cache=True, nogil=True)
def _nearest_knot_nb(num, den, k):
    c = (2 * num * (k - 1) + den) // (2 * den)
    if c < 0:
        return 0
    if c > k - 1:
        return k - 1
    return c


@njit(cache=True, nogil=True)
def _decode_packed(raster, mask, consts, per_group, flags, weights, out):
    """:func:`_decode_kernel` with its constants packed into three arrays (one numba call
    with seven arguments is measurably cheaper than one with seventeen, and the decoder is
    called for every candidate): ``consts`` = (delta_max, scale, gain, offset), ``per_group``
    rows = (coef_a, coef_b, rest, v_lo, v_hi), ``flags`` = (silent_rest, mode, clip)."""
    _decode_kernel(
        raster,
        mask,
        out.shape[0],
        consts[0],
        consts[1],
        consts[2],
        consts[3],
        per_group[0],
        per_group[1],
        flags[0] != 0,
        per_group[2],
        flags[1],
        weights,
        flags[2] != 0,
        per_group[3],
        per_group[4],
        out,
    )


@njit(cache=True, nogil=True)
def same_output(a, b) -> bool:
    """Whether two (G, n_out) output arrays are equal element by element (as
    ``numpy.array_equal``: NaN equals nothing), without NumPy's per-call overhead."""
    if a.shape != b.shape:
        return False
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            if a[i, j] != b[i, j]:
                return False
    return True


@njit(cache=True, nogil=True)
def _decode_kernel(
    raster,
    mask,
    n_groups,
    delta_max,
    scale,
    gain,
    offset,
    coef_a,
    coef_b,
    silent_rest,
    rest,
    mode,
    weights,
    clip,
    v_lo,
    v_hi,
    out,
):
    n_neurons, n_steps = raster.shape
    per = n_neurons // n_groups
    n_out = out.shape[1]
    k = weights.shape[0]
    vals = np.empty(n_neurons * n_steps + 1)
    mids = np.empty(n_neurons * n_steps + 1, np.int64)  # twice the interval midpoints
    by_index = np.empty(n_out)
    sums = np.empty(k)
    counts = np.empty(k)
    controls = np.empty(k)
    merged = np.empty(n_steps, np.int64)
    for g in range(n_groups):
        a = coef_a[g]
        b = coef_b[g]
        n_spk = 0
        prev = -1
        m = 0
        # the group's enabled neurons' spikes, merged: how many fire at each step
        merged[:] = 0
        for n in range(g * per, (g + 1) * per):
            if mask[n]:
                row = raster[n]
                for t in range(n_steps):
                    merged[t] += row[t]
        for t in range(n_steps):
            cnt = merged[t]
            if cnt == 0:
                continue
            for _ in range(cnt):
                if n_spk > 0:
                    x = (t - prev) / delta_max
                    if x > 1.0:
                        x = 1.0
                    vals[m] = a * (scale / (1.0 + np.exp(-gain * (x - 0.5) * 2.0)) + offset) + b
                    mids[m] = t + prev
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
            continue
        # the m values spread over the n_out samples by index
        for j in range(n_out):
            if m == 1:
                by_index[j] = vals[0]
                continue
            pos = j * (m - 1) / (n_out - 1) if n_out > 1 else 0.0
            i0 = int(pos)
            if i0 >= m - 1:
                by_index[j] = vals[m - 1]
            else:
                f = pos - i0
                by_index[j] = vals[i0] * (1.0 - f) + vals[i0 + 1] * f
        if mode == 0:
            for j in range(n_out):
                out[g, j] = by_index[j]
            continue
        for c in range(k):
            sums[c] = 0.0
            counts[c] = 0.0
        if mode == 1:
            den = n_out - 1 if n_out > 1 else 1
            for j in range(n_out):
                c = _nearest_knot_nb(j, den, k)
                sums[c] += by_index[j]
                counts[c] += 1.0
        else:
            den = 2 * (n_steps - 1) if n_steps > 1 else 2
            for i in range(m):
                c = _nearest_knot_nb(mids[i], den, k)
                sums[c] += vals[i]
                counts[c] += 1.0
        # cell means; empty cells: linear between non-empty neighbours, held at the ends
        last = -1
        for c in range(k):
            if counts[c] > 0:
                controls[c] = sums[c] / counts[c]
                if last < 0:
                    for e in range(c):
                        controls[e] = controls[c]
                elif c - last > 1:
                    for e in range(last + 1, c):
                        f = (e - last) / (c - last)
                        controls[e] = controls[last] * (1.0 - f) + controls[c] * f
                last = c
        for e in range(last + 1, k):
            controls[e] = controls[last]
        for j in range(n_out):
            s = 0.0
            for c in range(k):
                s += controls[c] * weights[c, j]
            if clip:
                if s < v_lo[g]:
                    s = v_lo[g]
                elif s > v_hi[g]:
                    s = v_hi[g]
            out[g, j] = s


class Decoder:
    """Numba decoding bound to one task's equation and bounds (built once per task)."""

    def __init__(
        self, params: ANMParams, sigmoid, bounds: np.ndarray, rest: np.ndarray, n_out: int
    ):
        bounds = np.asarray(bounds, dtype=np.float64)
        self.n_groups = bounds.shape[0]
        self.n_out = int(n_out)
        self.sigmoid = sigmoid
        coef = [affine_map(sigmoid, params, lo, hi) for lo, hi in bounds]
        self.coef_a = np.array([c[0] for c in coef])
        self.coef_b = np.array([c[1] for c in coef])
        ranges = np.array([value_range(sigmoid, a, b) for a, b in coef])
        self.v_lo = np.ascontiguousarray(ranges[:, 0])
        self.v_hi = np.ascontiguousarray(ranges[:, 1])
        self.rest = np.asarray(rest, dtype=np.float64)
        self.silent_rest = params.silent == "rest"
        self.delta_max = float(params.delta_max)
        self.mode = DECODINGS[params.decode]
        self.weights = np.ascontiguousarray(control_weights(params, self.n_out))
        self.clip = params.control_interp == "smooth"
        self._consts = np.array(
            [self.delta_max, sigmoid.scale, sigmoid.gain, sigmoid.offset], dtype=np.float64
        )
        self._per_group = np.ascontiguousarray(
            np.stack([self.coef_a, self.coef_b, self.rest, self.v_lo, self.v_hi])
        )
        self._flags = np.array([int(self.silent_rest), self.mode, int(self.clip)], np.int64)

    def __call__(self, raster: np.ndarray, mask: np.ndarray, out: np.ndarray | None = None):
        if out is None:
            out = np.empty((self.n_groups, self.n_out))
        _decode_packed(raster, mask, self._consts, self._per_group, self._flags, self.weights, out)
        return out


def decode_subnet(raster, mask, n_out, params, sigmoid, bounds, rest):
    """Fast decoding of one subnet; same result as :func:`decode_reference`."""
    return Decoder(params, sigmoid, bounds, rest, n_out)(raster, mask)
