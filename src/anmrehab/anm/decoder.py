"""The numba decoder: the learner's fast version of :func:`anmrehab.anm.decoding.decode_reference`
(the rules and the three decodings are stated there), and a compiled comparison of outputs.

A test keeps :class:`Decoder` equal to the reference on random rasters, for every decoding.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from anmrehab.anm.decoding import DECODINGS, affine_map, control_weights, value_range
from anmrehab.anm.params import ANMParams

__all__ = ["Decoder", "decode_candidates", "decode_into", "decode_subnet", "same_output"]


@njit(cache=True, nogil=True)
def _nearest_knot_nb(num, den, k):
    c = (2 * num * (k - 1) + den) // (2 * den)
    if c < 0:
        return 0
    if c > k - 1:
        return k - 1
    return c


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


# ----------------------------------------------------------------------------- one group
# A group's decoding in the steps of decode_reference: its intervals' values (and where they
# sit), spread by index, the cells of the controls (by index or by time), the empty cells
# filled, the controls turned into samples. A new decoding is one more step function and one
# more mode below (with its reference in decoding.py and a parity test).


@njit(cache=True, nogil=True)
def group_values(raster, mask, offsets, lo, hi, a, b, consts, vals, mids, lefts, merged):
    """The values of the intervals between the merged spikes of neurons ``lo..hi − 1``
    (those enabled by ``mask``, each train moved by its ``offsets[n]`` steps, spikes moved out
    of the window lost) into ``vals``, twice their midpoints into ``mids`` and their first
    spikes into ``lefts``; returns ``(number of values, number of spikes)``."""
    n_steps = raster.shape[1]
    delta_max, scale, gain, offset = consts[0], consts[1], consts[2], consts[3]
    merged[:] = 0
    for n in range(lo, hi):  # how many of the enabled neurons fire at each step
        if mask[n]:
            row = raster[n]
            d = offsets[n]
            if d == 0:
                for t in range(n_steps):
                    merged[t] += row[t]
            else:
                for t in range(max(0, -d), min(n_steps, n_steps - d)):
                    merged[t + d] += row[t]
    n_spk = 0
    prev = -1
    m = 0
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
                lefts[m] = prev
                m += 1
            prev = t
            n_spk += 1
    return m, n_spk


@njit(cache=True, nogil=True)
def spread_by_index(vals, m, by_index):
    """The m values spread evenly over the samples by index, linearly interpolated."""
    n_out = by_index.shape[0]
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


@njit(cache=True, nogil=True)
def cells_by_index(by_index, sums, counts):
    """``decode="controls"``: each sample into the cell of its nearest knot."""
    n_out = by_index.shape[0]
    k = sums.shape[0]
    den = n_out - 1 if n_out > 1 else 1
    for j in range(n_out):
        c = _nearest_knot_nb(j, den, k)
        sums[c] += by_index[j]
        counts[c] += 1.0


@njit(cache=True, nogil=True)
def cells_by_time(vals, mids, m, n_steps, sums, counts):
    """``decode="time"``: each interval's value into the cell of the knot nearest its
    midpoint in the window."""
    k = sums.shape[0]
    den = 2 * (n_steps - 1) if n_steps > 1 else 2
    for i in range(m):
        c = _nearest_knot_nb(mids[i], den, k)
        sums[c] += vals[i]
        counts[c] += 1.0


@njit(cache=True, nogil=True)
def cells_cover(vals, mids, lefts, m, n_steps, sums, counts):
    """``decode="time"``, ``decode_cells="cover"``: sample and hold. Interval i holds its
    value over the steps [left, right + 1) (right = ``mids[i] − lefts[i]``); cell c is the
    region of the window nearest knot c, [(c − ½) w, (c + ½) w) with w = (T − 1) / (K − 1),
    the first and last open-ended; each cell adds the value times the overlap."""
    k = sums.shape[0]
    span = n_steps - 1 if n_steps > 1 else 1
    w_cell = span / (k - 1)
    for i in range(m):
        lo_t = float(lefts[i])
        hi_t = float(mids[i] - lefts[i] + 1)
        v = vals[i]
        c0 = int(max(lo_t / w_cell - 0.5, 0.0))
        for c in range(c0, k):
            a0 = (c - 0.5) * w_cell
            a1 = (c + 0.5) * w_cell
            if c == 0:
                a0 = -1e300
            if c == k - 1:
                a1 = 1e300
            if a0 >= hi_t:
                break
            ov = min(hi_t, a1) - max(lo_t, a0)
            if ov > 0:
                sums[c] += v * ov
                counts[c] += ov


@njit(cache=True, nogil=True)
def fill_controls(sums, counts, controls):
    """Cell means; empty cells linear between non-empty neighbours, held at the ends."""
    k = sums.shape[0]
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


@njit(cache=True, nogil=True)
def controls_to_samples(controls, weights, clip, lo, hi, out_row):
    """The K controls → the samples (``weights``, K × n_out), clipped for ``"smooth"``."""
    k = controls.shape[0]
    for j in range(out_row.shape[0]):
        s = 0.0
        for c in range(k):
            s += controls[c] * weights[c, j]
        if clip:
            if s < lo:
                s = lo
            elif s > hi:
                s = hi
        out_row[j] = s


def scratch(n_neurons: int, n_steps: int, n_out: int, n_controls: int):
    """Work arrays for decoding a subnet of ``n_neurons`` neurons over ``n_steps`` steps."""
    return (
        np.empty(n_neurons * n_steps + 1),  # values of the intervals
        np.empty(n_neurons * n_steps + 1, np.int64),  # twice their midpoints
        np.empty(n_neurons * n_steps + 1, np.int64),  # their first spikes
        np.empty(n_steps, np.int64),  # merged spike counts
        np.empty(n_out),  # values spread by index
        np.empty((3, n_controls)),  # cell sums, cell counts, controls
    )


@njit(cache=True, nogil=True)
def decode_group(raster, mask, offsets, g, consts, per_group, flags, weights, work, out_row):
    """Group ``g`` of a subnet's raster (M, T) under ``mask``, each train moved by its
    ``offsets`` (M,), into ``out_row`` (n_out,).

    ``consts`` = (delta_max, scale, gain, offset), ``per_group`` rows = (coef_a, coef_b, rest,
    v_lo, v_hi), ``flags`` = (silent_rest, mode, clip, cover), ``work`` from :func:`scratch`."""
    vals, mids, lefts, merged, by_index, cells = work
    n_groups = per_group.shape[1]
    per = raster.shape[0] // n_groups
    n_out = out_row.shape[0]
    a = per_group[0, g]
    b = per_group[1, g]
    m, n_spk = group_values(
        raster, mask, offsets, g * per, (g + 1) * per, a, b, consts, vals, mids, lefts, merged
    )
    if n_spk < 2:  # a silent group
        if flags[0] != 0:
            v = per_group[2, g]
        else:
            v = a * (consts[1] / (1.0 + np.exp(-consts[2] * 0.5 * 2.0)) + consts[3]) + b
        for j in range(n_out):
            out_row[j] = v
        return
    mode = flags[1]
    if mode != 2:
        spread_by_index(vals, m, by_index)
    if mode == 0:  # "index"
        for j in range(n_out):
            out_row[j] = by_index[j]
        return
    sums, counts, controls = cells[0], cells[1], cells[2]
    sums[:] = 0.0
    counts[:] = 0.0
    if mode == 1:  # "controls"
        cells_by_index(by_index, sums, counts)
    elif flags[3] != 0:  # "time", sample and hold
        cells_cover(vals, mids, lefts, m, raster.shape[1], sums, counts)
    else:  # "time", nearest knot
        cells_by_time(vals, mids, m, raster.shape[1], sums, counts)
    fill_controls(sums, counts, controls)
    controls_to_samples(controls, weights, flags[2] != 0, per_group[3, g], per_group[4, g], out_row)


@njit(cache=True, nogil=True)
def decode_into(raster, mask, offsets, consts, per_group, flags, weights, work, out):
    """Every group of one subnet into ``out`` (G, n_out)."""
    for g in range(out.shape[0]):
        decode_group(raster, mask, offsets, g, consts, per_group, flags, weights, work, out[g])


@njit(cache=True, nogil=True)
def _group_unchanged(raster, mask, offsets, differs, base_raster, base_mask, base_offsets, lo, hi):
    """Whether neurons ``lo..hi − 1`` decode as in the base: the same mask bits, and the
    same spike trains and timing offsets where enabled (``differs[n]`` false says a train is
    the base's automaton's; an empty ``differs`` says nothing, and the trains are compared).
    A timing mutation changes an offset and not the automaton, so offsets are always compared."""
    known = differs.shape[0] > 0
    for n in range(lo, hi):
        if mask[n] != base_mask[n]:
            return False
        if mask[n]:
            if offsets[n] != base_offsets[n]:
                return False
            if known:
                if differs[n]:
                    return False
                continue
            a = raster[n]
            b = base_raster[n]
            for t in range(a.shape[0]):
                if a[t] != b[t]:
                    return False
    return True


@njit(cache=True, nogil=True)
def decode_candidates(
    rasters,
    masks,
    offsets,
    differs,
    base_raster,
    base_mask,
    base_offsets,
    base_out,
    consts,
    per_group,
    flags,
    weights,
    work,
    outs,
    same,
):
    """Decode candidates i = 0 .. len(outs) − 1: candidate i is ``rasters[i]`` under
    ``masks[i]`` with timing ``offsets[i]`` (a single raster, mask or offsets row is shared by
    all; the base's are ``base_offsets``); ``differs[i, n]`` says whether
    its neuron n's train may differ from the base's (``differs`` of shape (0, 0): unknown,
    compare the trains; (1, M): shared by all). A group whose mask bits and enabled spike
    trains are the base's (the elite's, whose output is ``base_out``) takes the base's
    output as it is; the others are decoded. ``same[i]``: the whole output equals the
    base's, value for value (as :func:`same_output`)."""
    n_groups = base_out.shape[0]
    per = base_raster.shape[0] // n_groups
    none = differs[0:0, 0] if differs.shape[0] == 0 else differs[0]
    for i in range(outs.shape[0]):
        raster = rasters[i] if rasters.shape[0] > 1 else rasters[0]
        mask = masks[i] if masks.shape[0] > 1 else masks[0]
        offs = offsets[i] if offsets.shape[0] > 1 else offsets[0]
        if differs.shape[0] == 0:
            diff = none
        else:
            diff = differs[i] if differs.shape[0] > 1 else differs[0]
        equal = True
        for g in range(n_groups):
            row = outs[i, g]
            lo, hi = g * per, (g + 1) * per
            if _group_unchanged(
                raster, mask, offs, diff, base_raster, base_mask, base_offsets, lo, hi
            ):
                row[:] = base_out[g]
            else:
                decode_group(raster, mask, offs, g, consts, per_group, flags, weights, work, row)
            if equal:
                for j in range(row.shape[0]):
                    if row[j] != base_out[g, j]:
                        equal = False
                        break
        same[i] = equal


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
        self.cover = params.decode == "time" and params.decode_cells == "cover"
        self._flags = np.array(
            [int(self.silent_rest), self.mode, int(self.clip), int(self.cover)], np.int64
        )
        self._k = params.n_controls
        self._work = None
        self._no_offsets = np.zeros(0, np.int64)

    def _scratch(self, raster: np.ndarray):
        per, steps = raster.shape[-2] // self.n_groups, raster.shape[-1]
        w = self._work
        if w is None or w[0].shape[0] != per * steps + 1 or w[3].shape[0] != steps:
            w = self._work = scratch(per, steps, self.n_out, self._k)
        return w

    def _zeros(self, m: int) -> np.ndarray:
        z = self._no_offsets
        if z.shape[0] != m:
            z = self._no_offsets = np.zeros(m, np.int64)
        return z

    def __call__(
        self,
        raster: np.ndarray,
        mask: np.ndarray,
        out: np.ndarray | None = None,
        offsets: np.ndarray | None = None,
    ):
        """The (G, n_out) output of one subnet's raster (M, T) under ``mask``, each train
        moved by its timing ``offsets`` (M,) (none: unmoved)."""
        if out is None:
            out = np.empty((self.n_groups, self.n_out))
        if offsets is None:
            offsets = self._zeros(raster.shape[0])
        decode_into(
            raster,
            mask,
            offsets,
            self._consts,
            self._per_group,
            self._flags,
            self.weights,
            self._scratch(raster),
            out,
        )
        return out

    def candidates(
        self,
        rasters,
        masks,
        differs,
        base_raster,
        base_mask,
        base_out,
        outs,
        same,
        offsets=None,
        base_offsets=None,
    ) -> None:
        """Decode candidates into ``outs`` (C, G, n_out), reusing the base's groups where
        they are unchanged; ``same`` (C,) says which equal the base's output
        (:func:`decode_candidates`). ``offsets`` (C, M) or (1, M) and ``base_offsets`` (M,):
        the timing offsets (none: unmoved)."""
        m = base_raster.shape[0]
        if base_offsets is None:
            base_offsets = self._zeros(m)
        if offsets is None:
            offsets = base_offsets[None]
        decode_candidates(
            rasters,
            masks,
            offsets,
            differs,
            base_raster,
            base_mask,
            base_offsets,
            base_out,
            self._consts,
            self._per_group,
            self._flags,
            self.weights,
            self._scratch(base_raster),
            outs,
            same,
        )


def decode_subnet(raster, mask, n_out, params, sigmoid, bounds, rest, offsets=None):
    """Fast decoding of one subnet; same result as :func:`decode_reference`."""
    return Decoder(params, sigmoid, bounds, rest, n_out)(raster, mask, offsets=offsets)
