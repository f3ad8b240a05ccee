"""Output decoding: a subnet's spike trains → G output sequences (paper §3.4, Eq. 1 and Eq. 2).

The paper says only that "the time difference (Δt) between two adjacent firings" of a group of
neurons sets the degree of actuation through a sigmoid (Eq. 1 for the arm's motor angles, Eq. 2
for the Toronto coordinates). How the m interval values of a presentation become the N samples
of an output sequence is not given; ``ANMParams.decode`` chooses one of three readings
(``docs/anm.md``, "Decoding"; the evidence for the default is in ``docs/deviations.md``).

Common to all three, per group g of ``M / G`` consecutive neurons: the spikes of the group's
enabled neurons are merged and sorted; each interval Δt between adjacent spikes gives
``t = min(Δt / Δ_max, 1)`` and the value ``a · sigmoid(t) + b`` (with ``output_range="task"``
the sigmoid's [t = 0, t = 1] span is mapped onto the group's bounds; with ``"paper"``, a = 1 and
b = 0). A group with fewer than two spikes is *silent* and outputs a constant (``silent``).

- ``decode="index"``: the m values are spread evenly over the N outputs *by index* and linearly
  interpolated. Output time has no relation to when the spikes happened.
- ``decode="controls"``: the index-resampled N values are averaged into ``n_controls`` = K
  cells around K evenly spaced knots (knot i at output position i / (K − 1); a sample belongs to
  its nearest knot), and the K cell means are interpolated back to N samples.
- ``decode="time"``: time-aligned. Each interval's value is placed at the window step of the
  interval's midpoint; knot i sits at step i · (T − 1) / (K − 1) of the T-step window, and the
  values whose midpoints are nearest knot i are averaged into control i. **Empty cells** (no
  interval midpoint near the knot) take the linear interpolation of the nearest non-empty cells
  on either side, and the value of the nearest non-empty cell beyond the first or last one.
  Output sample j is at window position j / (N − 1), so output time follows input time.

For ``controls`` and ``time`` the K controls become N samples by ``control_interp``:
``"linear"`` (the same piecewise-linear family as the GA's and CMA-ES's control points,
:mod:`anmrehab.baselines.controls`) or ``"smooth"`` (a natural cubic spline through the knots,
clipped to the group's output range).

:func:`decode_reference` is the readable specification; :class:`Decoder` is the numba kernel the
learner uses, and a test keeps the two equal on random rasters.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from anmrehab.anm.params import ANMParams

__all__ = [
    "DECODINGS",
    "Decoder",
    "decode_reference",
    "decode_subnet",
    "interpolation_matrix",
    "same_output",
    "spike_times",
    "spline_matrix",
]

#: Decodings and their kernel codes.
DECODINGS = {"index": 0, "controls": 1, "time": 2}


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


def _value_range(sig, a: float, b: float) -> tuple[float, float]:
    """The values a group can output: a · sigmoid([0, 1]) + b."""
    v0, v1 = a * float(sig(0.0)) + b, a * float(sig(1.0)) + b
    return min(v0, v1), max(v0, v1)


# ------------------------------------------------------------------ control points → samples
def interpolation_matrix(n_controls: int, n_out: int) -> np.ndarray:
    """(K, n_out) weights of linear interpolation between K evenly spaced knots.

    ``samples = controls @ W``: knot k at position k / (K − 1), sample j at j / (n_out − 1).
    """
    k, n = int(n_controls), int(n_out)
    if k < 2 or n < 1:
        raise ValueError(f"need ≥ 2 knots and ≥ 1 sample, got {k} and {n}")
    pos = np.linspace(0.0, k - 1, n) if n > 1 else np.zeros(1)
    w = np.zeros((k, n))
    i0 = np.minimum(np.floor(pos).astype(np.int64), k - 2)
    frac = pos - i0
    cols = np.arange(n)
    w[i0, cols] = 1.0 - frac
    w[i0 + 1, cols] = frac
    return w


def _natural_spline(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The natural cubic spline through (i / (K − 1), y_i), evaluated at positions ``x``."""
    k = y.size
    h = 1.0 / (k - 1)
    # second derivatives: M_0 = M_{K-1} = 0, M_{i-1} + 4 M_i + M_{i+1} = 6 (Δ²y)_i / h²
    m = np.zeros(k)
    if k > 2:
        a = 4.0 * np.eye(k - 2) + np.eye(k - 2, k=1) + np.eye(k - 2, k=-1)
        rhs = 6.0 * (y[:-2] - 2.0 * y[1:-1] + y[2:]) / h**2
        m[1:-1] = np.linalg.solve(a, rhs)
    i = np.clip(np.floor(x / h).astype(np.int64), 0, k - 2)
    xl, xr = i * h, (i + 1) * h
    return (
        m[i] * (xr - x) ** 3 / (6 * h)
        + m[i + 1] * (x - xl) ** 3 / (6 * h)
        + (y[i] - m[i] * h**2 / 6) * (xr - x) / h
        + (y[i + 1] - m[i + 1] * h**2 / 6) * (x - xl) / h
    )


def spline_matrix(n_controls: int, n_out: int) -> np.ndarray:
    """(K, n_out) weights of the natural cubic spline through K evenly spaced knots."""
    k, n = int(n_controls), int(n_out)
    x = np.linspace(0.0, 1.0, n) if n > 1 else np.zeros(1)
    return np.stack([_natural_spline(np.eye(k)[i], x) for i in range(k)])


def _weights(params: ANMParams, n_out: int) -> np.ndarray:
    k = params.n_controls
    if params.control_interp == "smooth":
        return spline_matrix(k, n_out)
    return interpolation_matrix(k, n_out)


# ------------------------------------------------------------------ the readable reference
def _nearest_knot(num: int, den: int, k: int) -> int:
    """Index of the knot nearest position ``num / den`` in [0, 1] among K evenly spaced knots
    (a tie goes to the later knot). Integer arithmetic, so that no rounding decides a tie."""
    return min(max((2 * num * (k - 1) + den) // (2 * den), 0), k - 1)


def _fill_empty(sums: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Cell means; empty cells linearly interpolated between non-empty ones, held at the ends."""
    full = np.flatnonzero(counts > 0)
    means = sums[full] / counts[full]
    return np.interp(np.arange(sums.size), full, means)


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
    n_neurons, n_steps = raster.shape
    n_groups = bounds.shape[0]
    per = n_neurons // n_groups
    k = params.n_controls
    out = np.empty((n_groups, n_out))
    sample_pos = np.linspace(0.0, 1.0, n_out) if n_out > 1 else np.zeros(1)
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
        spikes = np.array(merged, dtype=np.float64)
        t = np.minimum(np.diff(spikes) / params.delta_max, 1.0)
        vals = a * sigmoid(t) + b
        m = vals.size
        by_index = np.interp(np.linspace(0.0, m - 1, n_out), np.arange(m), vals)
        if params.decode == "index":
            out[g] = by_index
            continue
        sums, counts = np.zeros(k), np.zeros(k)
        if params.decode == "controls":
            for j in range(n_out):
                c = _nearest_knot(j, max(n_out - 1, 1), k)
                sums[c] += by_index[j]
                counts[c] += 1
        else:  # "time": each interval at its midpoint's step in the window
            twice_midpoints = np.array(merged[:-1]) + np.array(merged[1:])
            for v, mid2 in zip(vals, twice_midpoints):
                # the midpoint mid2 / 2 at window position mid2 / (2 (T - 1))
                c = _nearest_knot(int(mid2), 2 * max(n_steps - 1, 1), k)
                sums[c] += v
                counts[c] += 1
        controls = _fill_empty(sums, counts)
        knots = np.linspace(0.0, 1.0, k)
        if params.control_interp == "linear":
            out[g] = np.interp(sample_pos, knots, controls)
        else:
            lo, hi = _value_range(sigmoid, a, b)
            out[g] = np.clip(_natural_spline(controls, sample_pos), lo, hi)
    return out


# ------------------------------------------------------------------ the numba kernel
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
        coef = [_affine(sigmoid, params, lo, hi) for lo, hi in bounds]
        self.coef_a = np.array([c[0] for c in coef])
        self.coef_b = np.array([c[1] for c in coef])
        ranges = np.array([_value_range(sigmoid, a, b) for a, b in coef])
        self.v_lo = np.ascontiguousarray(ranges[:, 0])
        self.v_hi = np.ascontiguousarray(ranges[:, 1])
        self.rest = np.asarray(rest, dtype=np.float64)
        self.silent_rest = params.silent == "rest"
        self.delta_max = float(params.delta_max)
        self.mode = DECODINGS[params.decode]
        self.weights = np.ascontiguousarray(_weights(params, self.n_out))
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
