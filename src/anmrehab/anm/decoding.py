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

With ``decode_cells="cover"`` (``decode="time"`` only; docs/model.md §5) the cells are filled by
*sample and hold* instead: an interval between spikes at steps l < r holds its value over the
r − l + 1 steps [l, r + 1), and control i is the mean of the values held in knot i's region
(the steps nearer knot i than any other, [(i − ½) w, (i + ½) w) with w = (T − 1) / (K − 1); the
first region open to the left, the last to the right), each weighted by how long it holds
there. A long interval then counts in every cell it spans, and the first cell is rarely
empty; the last is empty whenever the group's last spike comes before its region (as it
mostly does: neurons fall silent in the tail), and then holds its neighbour's value.

**Timing offsets** (``shift_steps`` > 0, the timing mutation of docs/model.md §6): each neuron
n has an offset d_n; its spike at step t is decoded at step t + d_n (spikes moved out of the
window are lost). The automaton's trains are not changed: the offset is applied as they are
decoded.

For ``controls`` and ``time`` the K controls become N samples by ``control_interp``:
``"linear"`` (the same piecewise-linear family as the GA's and CMA-ES's control points,
:mod:`anmrehab.baselines.controls`) or ``"smooth"`` (a natural cubic spline through the knots,
clipped to the group's output range).

:func:`decode_reference` (here) is the readable specification;
:class:`anmrehab.anm.decoder.Decoder` is the numba kernel the learner uses, and a test keeps the
two equal on random rasters.
"""

from __future__ import annotations

import numpy as np

from anmrehab.anm.params import ANMParams

__all__ = [
    "DECODINGS",
    "affine_map",
    "control_weights",
    "decode_reference",
    "interpolation_matrix",
    "spike_times",
    "spline_matrix",
    "value_range",
]

#: Decodings and their kernel codes.
DECODINGS = {"index": 0, "controls": 1, "time": 2}


def spike_times(raster_row: np.ndarray) -> np.ndarray:
    """Firing times of one neuron from its raster row."""
    return np.flatnonzero(raster_row)


def affine_map(sig, params: ANMParams, lo: float, hi: float):
    """Coefficients (a, b) with value = a · sigmoid(t) + b."""
    if params.output_range == "paper":
        return 1.0, 0.0
    s0, s1 = float(sig(0.0)), float(sig(1.0))
    a = (hi - lo) / (s1 - s0)
    return a, lo - a * s0


def value_range(sig, a: float, b: float) -> tuple[float, float]:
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


def control_weights(params: ANMParams, n_out: int) -> np.ndarray:
    """The (K, n_out) matrix that turns K control points into n_out samples (``control_interp``)."""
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
    offsets: np.ndarray | None = None,
) -> np.ndarray:
    """Readable decoding of one subnet: raster (M, T), mask (M,), timing ``offsets`` (M,)
    (none: unmoved) → (G, n_out) sequences."""
    n_neurons, n_steps = raster.shape
    if offsets is None:
        offsets = np.zeros(n_neurons, np.int64)
    n_groups = bounds.shape[0]
    per = n_neurons // n_groups
    k = params.n_controls
    out = np.empty((n_groups, n_out))
    sample_pos = np.linspace(0.0, 1.0, n_out) if n_out > 1 else np.zeros(1)
    for g in range(n_groups):
        a, b = affine_map(sigmoid, params, bounds[g, 0], bounds[g, 1])
        merged = []
        for n in range(g * per, (g + 1) * per):
            if mask[n]:
                moved = spike_times(raster[n]) + int(offsets[n])
                merged.extend(moved[(moved >= 0) & (moved < n_steps)].tolist())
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
        elif params.decode_cells == "cover":  # "time", sample and hold
            w = max(n_steps - 1, 1) / (k - 1)
            edges = (np.arange(k + 1) - 0.5) * w  # knot i's region: [edges[i], edges[i + 1])
            edges[0], edges[-1] = -np.inf, np.inf
            for v, left, right in zip(vals, merged[:-1], merged[1:]):
                held = np.minimum(right + 1, edges[1:]) - np.maximum(left, edges[:-1])
                held = np.maximum(held, 0.0)
                sums += v * held
                counts += held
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
            lo, hi = value_range(sigmoid, a, b)
            out[g] = np.clip(_natural_spline(controls, sample_pos), lo, hi)
    return out


# ------------------------------------------------------------------ the numba kernel
