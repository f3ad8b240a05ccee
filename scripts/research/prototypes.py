"""Prototypes of candidate ANM changes, screened in docs/learner-screen.md.

Research code, not the product: each candidate is written here as a subclass of
:class:`anmrehab.anm.ANM` (and a numba decoder beside the product's), so that it can be screened
with ``scripts/compare_learners.py --plugin scripts/research/prototypes.py`` before it is
written into ``anmrehab.anm`` with its reference, kernel and parity test. With every option at
its default, ``xanm`` is the product's ANM exactly (``python scripts/research/prototypes.py``
checks that, and checks the decoder against the product's).

The learner ``xanm`` takes every :class:`~anmrehab.anm.ANMParams` field and these options:

Mutation (where in the cycle: step III of a cytoskeletal cycle):

- ``counts``: how many neurons each mutated copy changes, one entry per copy 1..S−1 (the last
  entry repeats), separated by ``/``: ``p`` = each neuron with ``p_neuron_mutation`` (today),
  an integer k = exactly k distinct neurons: those whose decide uniforms are the k smallest
  (a uniform draw without replacement that needs no extra random numbers). E.g. ``1/1/2/p``.
- ``adapt``: a factor a > 1 switches on a one-fifth success rule on the rate of the ``p``
  copies: after a cytoskeletal cycle whose elite improved, rate ← min(1, rate · a), otherwise
  rate ← max(``adapt_min``, rate · a^(−1/4)). 0: off.
- ``shift``: s > 0 adds a fifth class, *timing*: each chosen neuron's spike train is moved by
  ±1..s steps (the move is its offset, kept with its genome, capped at ± ``shift_max``); spikes
  moved out of the window are lost. Copy j mutates class (j + cycle) mod 5. ``shift_n`` > 0:
  a timing copy moves exactly that many neurons (else as its ``counts`` entry says).

- ``rebind``: ``any`` (today: a readin enzyme that is rebound listens to any other input line)
  or ``near``: to the next level up or down of the same axis (equal odds; the only neighbour
  at the ends), which moves the time the neuron is first excited by a little.

Decoding (``decode="time"`` only):

- ``lag``: −1 = knots spread over the whole window (today); L ≥ 0: knot i at step
  i · S / (K − 1) with S = (N_in − 1) · Δ_in + L, so output sample j is read L · j / (N_in − 1)
  steps after input point j was presented; midpoints beyond S fall into the last cell.
  (L = Δ_in + tail_steps − 1 is today's decoding.)
- ``cells``: ``nearest`` (today: a value counts in the cell of its nearest knot) or ``hat``:
  a value at knot position x counts in cells ⌊x⌋ and ⌊x⌋ + 1 with weights 1 − frac(x) and
  frac(x), and a control is its cell's weighted mean; or ``cover``: an interval holds its
  value over the Δt + 1 steps [first spike, second spike + 1), and a control is the mean of
  the values over its nearest-knot region (the first and last regions open-ended), weighted
  by how long each holds there (sample and hold).
- ``trains``: ``merged`` (today: intervals of the group's merged spikes) or ``neuron``: the
  intervals of each enabled neuron's own train.

Transfer (what a warm start does first, before its first cycle):

- ``fresh``: that many non-elite subnets replaced by random subnets;
- ``warm_rate``: the rate of the ``p`` copies for ``warm_cycles`` cycles after the switch.

Instrumentation: ``XANM.log`` (a list, when set) receives one record per evaluated candidate
(level, class, output change, fitness, the elite's), which ``measure.py`` turns into tables.
"""

from __future__ import annotations

import copy
import math
from dataclasses import asdict, dataclass, field, fields

import numpy as np
from numba import njit

from anmrehab.anm import ANM, ANMParams
from anmrehab.anm.decoder import Decoder, same_output
from anmrehab.anm.decoding import affine_map, control_weights
from anmrehab.anm.genome import random_genome
from anmrehab.anm.mutation import N_CLASSES, UNIFORMS_PER_NEURON, mutate_population
from anmrehab.anm.params import EARLIER
from anmrehab.anm.state import CYTOSKELETAL
from anmrehab.baselines.anm_learner import STALL_CYCLES, cycle_cost, params_for
from anmrehab.baselines.base import (
    LEARNER,
    REGISTRY,
    Evaluator,
    History,
    Timer,
    check_run_args,
    finish,
    register,
)
from anmrehab.errors import OptionError

__all__ = ["XANM", "Proto", "XANMLearner", "XDecoder"]

TIMING = 4  # the fifth class


@dataclass(frozen=True)
class Proto:
    """The prototype options (module docstring)."""

    counts: str = "p"
    adapt: float = 0.0
    adapt_min: float = 0.0
    shift: int = 0
    shift_max: int = 8
    lag: int = -1
    cells: str = "nearest"
    trains: str = "merged"
    rebind: str = "any"
    shift_n: int = 0
    fresh: int = 0
    warm_rate: float = -1.0
    warm_cycles: int = 0

    def __post_init__(self):
        for c in str(self.counts).split("/"):
            if c != "p" and not (c.isdigit() and int(c) >= 1):
                raise OptionError(f"xanm: counts entries are 'p' or an integer ≥ 1, got {c!r}")
        if self.cells not in ("nearest", "hat", "cover"):
            raise OptionError(f"xanm: cells is 'nearest', 'hat' or 'cover', got {self.cells!r}")
        if self.rebind not in ("any", "near"):
            raise OptionError(f"xanm: rebind is 'any' or 'near', got {self.rebind!r}")
        if self.trains not in ("merged", "neuron"):
            raise OptionError(f"xanm: trains is 'merged' or 'neuron', got {self.trains!r}")

    def count_list(self, n_copies: int) -> list[int]:
        """Per copy 1..n_copies: −1 for 'p', else the exact number of neurons."""
        raw = str(self.counts).split("/")
        out = [(-1 if c == "p" else int(c)) for c in raw]
        return (out + [out[-1]] * n_copies)[:n_copies]

    @property
    def default_mutation(self) -> bool:
        return self.counts == "p" and not self.adapt and not self.shift and self.rebind == "any"

    @property
    def default_decoding(self) -> bool:
        return self.lag < 0 and self.cells == "nearest" and self.trains == "merged"


# ----------------------------------------------------------------------------- decoding
@njit(cache=True, nogil=True)
def _decode_x(
    raster, mask, per_group, consts, span, hat, per_neuron, silent_rest, weights, out, cover
):
    """Time-aligned decoding with the prototype options; ``consts`` = (delta_max, scale,
    gain, offset), ``per_group`` rows = (coef_a, coef_b, rest)."""
    n_neurons, n_steps = raster.shape
    n_groups = out.shape[0]
    per = n_neurons // n_groups
    n_out = out.shape[1]
    k = weights.shape[0]
    delta_max, scale, gain, offset = consts[0], consts[1], consts[2], consts[3]
    sums = np.empty(k)
    counts = np.empty(k)
    controls = np.empty(k)
    merged = np.empty(n_steps, np.int64)
    for g in range(n_groups):
        a = per_group[0, g]
        b = per_group[1, g]
        for c in range(k):
            sums[c] = 0.0
            counts[c] = 0.0
        n_int = 0
        n_trains = per if per_neuron else 1
        for q in range(n_trains):
            merged[:] = 0
            if per_neuron:
                n = g * per + q
                if not mask[n]:
                    continue
                for t in range(n_steps):
                    merged[t] += raster[n, t]
            else:
                for n in range(g * per, (g + 1) * per):
                    if mask[n]:
                        for t in range(n_steps):
                            merged[t] += raster[n, t]
            prev = -1
            for t in range(n_steps):
                cnt = merged[t]
                for _ in range(cnt):
                    if prev >= 0:
                        x = (t - prev) / delta_max
                        if x > 1.0:
                            x = 1.0
                        v = a * (scale / (1.0 + np.exp(-gain * (x - 0.5) * 2.0)) + offset) + b
                        mid2 = t + prev
                        if cover:
                            # the interval holds its value over [prev, t + 1) (Δt + 1 steps);
                            # cell c is the nearest-knot region of knot c, clipped to [0, span]
                            w_cell = span / (k - 1)
                            lo_t, hi_t = float(prev), float(t + 1)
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
                        elif hat:
                            pos = mid2 * (k - 1) / (2.0 * span)
                            if pos >= k - 1:
                                sums[k - 1] += v
                                counts[k - 1] += 1.0
                            else:
                                i0 = int(pos)
                                f = pos - i0
                                sums[i0] += v * (1.0 - f)
                                counts[i0] += 1.0 - f
                                sums[i0 + 1] += v * f
                                counts[i0 + 1] += f
                        else:
                            # nearest knot of mid2 / (2 span), ties to the later knot
                            c = (2 * mid2 * (k - 1) + 2 * span) // (4 * span)
                            if c > k - 1:
                                c = k - 1
                            sums[c] += v
                            counts[c] += 1.0
                        n_int += 1
                    prev = t
        if n_int == 0:
            if silent_rest:
                v = per_group[2, g]
            else:
                v = a * (scale / (1.0 + np.exp(-gain * 0.5 * 2.0)) + offset) + b
            for j in range(n_out):
                out[g, j] = v
            continue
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
            out[g, j] = s


class XDecoder:
    """The prototype decoding bound to one task (``decode="time"``, linear interpolation)."""

    def __init__(self, params: ANMParams, proto: Proto, sigmoid, bounds, rest, n_out, n_in):
        if params.decode != "time" or params.control_interp != "linear":
            raise OptionError("xanm: the decoding options need decode='time', linear")
        bounds = np.asarray(bounds, dtype=np.float64)
        self.n_groups, self.n_out = bounds.shape[0], int(n_out)
        coef = [affine_map(sigmoid, params, lo, hi) for lo, hi in bounds]
        self._per_group = np.ascontiguousarray(
            np.stack([[c[0] for c in coef], [c[1] for c in coef], np.asarray(rest, float)])
        )
        self._consts = np.array(
            [params.delta_max, sigmoid.scale, sigmoid.gain, sigmoid.offset], np.float64
        )
        t_steps = params.window(int(n_in))
        if proto.lag < 0:
            self.span = max(t_steps - 1, 1)
        else:
            self.span = max((int(n_in) - 1) * params.delta_in + proto.lag, 1)
        self.hat = proto.cells == "hat"
        self.cover = proto.cells == "cover"
        self.per_neuron = proto.trains == "neuron"
        self.silent_rest = params.silent == "rest"
        self.weights = np.ascontiguousarray(control_weights(params, self.n_out))

    def __call__(self, raster, mask, out=None, offsets=None):
        # (the product's timing offsets are always 0 here: xanm keeps its own, x_offset)
        if out is None:
            out = np.empty((self.n_groups, self.n_out))
        _decode_x(
            raster,
            mask,
            self._per_group,
            self._consts,
            self.span,
            self.hat,
            self.per_neuron,
            self.silent_rest,
            self.weights,
            out,
            self.cover,
        )
        return out


@njit(cache=True, nogil=True)
def _shift_rows(raster, offsets, out):
    """out[n] = raster[n] moved by offsets[n] steps (spikes moved out of the window lost)."""
    n_neurons, n_steps = raster.shape
    for n in range(n_neurons):
        d = offsets[n]
        for t in range(n_steps):
            out[n, t] = 0
        for t in range(n_steps):
            if raster[n, t]:
                u = t + d
                if 0 <= u < n_steps:
                    out[n, u] = raster[n, t]


@njit(cache=True, nogil=True)
def _readin_near(ctype, readin, chosen, uniforms, levels, touched):
    """Class 2 (readin) for the chosen neurons with the kernel's draws, except that a rebind
    goes to the neighbouring level of the same axis: u1 picks the enzyme, u2 < 0.5 moves it
    (u3 picks the site), otherwise u3 < 0.5 takes the level below, else the one above."""
    n_sub, n_neu = chosen.shape
    g = ctype.shape[2]
    ns = g * g
    for s in range(n_sub):
        for n in range(n_neu):
            if not chosen[s, n]:
                continue
            touched[s, n] = True
            ct = ctype[s, n].reshape(ns)
            ri = readin[s, n].reshape(ns)
            u1, u2, u3 = uniforms[s, n, 1], uniforms[s, n, 2], uniforms[s, n, 3]
            n_enz = 0
            for q in range(ns):
                if ri[q] >= 0:
                    n_enz += 1
            if n_enz == 0:
                continue
            e = min(int(u1 * n_enz), n_enz - 1)
            src = -1
            for q in range(ns):
                if ri[q] >= 0:
                    if e == 0:
                        src = q
                        break
                    e -= 1
            if u2 < 0.5:
                n_c = 0
                for q in range(ns):
                    if ct[q] != 0 and ri[q] < 0:
                        n_c += 1
                if n_c == 0:
                    continue
                k = min(int(u3 * n_c), n_c - 1)
                for q in range(ns):
                    if ct[q] != 0 and ri[q] < 0:
                        if k == 0:
                            ri[q] = ri[src]
                            ri[src] = -1
                            break
                        k -= 1
            elif levels > 1:
                line = ri[src]
                axis, lev = line // levels, line % levels
                if lev == 0:
                    lev = 1
                elif lev == levels - 1:
                    lev = levels - 2
                elif u3 < 0.5:
                    lev -= 1
                else:
                    lev += 1
                ri[src] = axis * levels + lev


# ----------------------------------------------------------------------------- the learner
class XANM(ANM):
    """The ANM with the prototype options (module docstring)."""

    def __init__(self, task, params=None, *, proto: Proto | None = None, **kw):
        self.proto = proto if proto is not None else Proto()
        self.log: list | None = None
        self._last_classes = None
        self._buf = self._ebuf = np.empty((0, 0), np.uint8)
        super().__init__(task, params, **kw)
        st = self.state
        if not hasattr(st, "x_rate"):
            st.x_rate = float(self.params.p_neuron_mutation)
            st.x_warm_left = 0
        if self.proto.shift and not hasattr(st, "x_offset"):
            s, m = st.raster.shape[:2]
            st.x_offset = np.zeros((s, m), np.int64)
            st.x_elite_offset = np.zeros(m, np.int64)

    # ------------------------------------------------------------------ decoding
    def _make_decoder(self, task):
        if self.proto.default_decoding:
            return super()._make_decoder(task)
        return XDecoder(
            self.params,
            self.proto,
            task.sigmoid,
            np.asarray(task.output_bounds, float),
            np.asarray(task.rest, float),
            int(task.n_out),
            int(np.asarray(task.input_points).shape[0]),
        )

    def _eff(self, s: int):
        """Subnet s's spike trains as decoded (moved by their timing offsets)."""
        st = self.state
        if not self.proto.shift:
            return st.raster[s]
        if self._buf.shape != st.raster.shape[1:]:
            self._buf = np.empty(st.raster.shape[1:], np.uint8)
        _shift_rows(st.raster[s], st.x_offset[s], self._buf)
        return self._buf

    def _elite_eff(self):
        st = self.state
        if not self.proto.shift or not hasattr(st, "x_elite_offset"):
            return st.elite_raster
        if self._ebuf.shape != st.elite_raster.shape:
            self._ebuf = np.empty(st.elite_raster.shape, np.uint8)
        _shift_rows(st.elite_raster, st.x_elite_offset, self._ebuf)
        return self._ebuf

    def _fitness(self, raster, mask, offsets=None):
        if raster is self.state.elite_raster:
            raster = self._elite_eff()
        return float(self.task.fitness(self._decoder(raster, mask)))

    def best_sequences(self):
        return self.sequences(self._elite_eff(), self.state.mask)

    # ------------------------------------------------------------------ evaluation
    def _scores_x(self, candidates, level):
        """Fitness of each candidate (a callable giving (raster, mask)), as ANM._scores."""
        st = self.state
        known = self.params.skip_repeats and math.isfinite(st.elite_fitness)
        logging = self.log is not None and math.isfinite(st.elite_fitness)
        elite = None
        if known or logging:
            elite = self._decoder(self._elite_eff(), st.mask).copy()
        if logging:
            span = np.diff(np.asarray(self.task.output_bounds, float), axis=1)[:, 0]
        fits = []
        for i, get in enumerate(candidates):
            raster, mask = get()
            seqs = self._decoder(raster, mask)
            same = elite is not None and same_output(seqs, elite)
            if known and same:
                f = st.elite_fitness
            else:
                f = float(self.task.fitness(seqs))
            fits.append(f)
            if logging and i > 0:  # candidate 0 is the unmutated copy
                d = (seqs - elite) / span[:, None]
                cls = -1 if self._last_classes is None else int(self._last_classes[i])
                self.log.append(
                    (
                        st.cycle,
                        level,
                        cls,
                        float(np.sqrt(np.mean(d**2))),
                        bool(same),
                        f,
                        st.elite_fitness,
                    )
                )
        return np.array(fits)

    # ------------------------------------------------------------------ one cycle
    def _cytoskeletal_cycle(self) -> None:
        st, p, x = self.state, self.params, self.proto
        n_sub, m = st.raster.shape[:2]
        shift = bool(x.shift)
        fits = self._scores_x(
            [(lambda s=s: (self._eff(s), st.mask)) for s in range(n_sub)], CYTOSKELETAL
        )
        b = int(np.argmin(fits))
        improved = bool(fits[b] < st.elite_fitness)
        if improved:
            st.elite = st.genome[b].copy()
            st.elite_raster = st.raster[b].copy()
            st.elite_fitness = float(fits[b])
            if shift:
                st.x_elite_offset = st.x_offset[b].copy()
        st.genome[:] = st.elite
        st.raster[:] = st.elite_raster[None]
        if shift:
            st.x_offset[:] = st.x_elite_offset[None]
        n_cls = N_CLASSES + 1 if shift else N_CLASSES
        classes = np.array([-1] + [(j + st.cycle) % n_cls for j in range(1, n_sub)], np.int64)
        self._last_classes = classes
        uniforms = st.rng.random((n_sub, m, UNIFORMS_PER_NEURON))
        touched = np.zeros((n_sub, m), np.bool_)
        g = st.genome
        rate = float(p.p_neuron_mutation)
        if x.adapt:
            rate = st.x_rate
        if st.x_warm_left > 0:
            rate = float(x.warm_rate)
            st.x_warm_left -= 1
        if x.default_mutation and st.x_warm_left == 0 and rate == p.p_neuron_mutation:
            mutate_population(
                g.ctype, g.map_h, g.map_v, g.readin, g.readout, classes, uniforms,
                p.p_neuron_mutation, p.n_lines, touched,
            )  # fmt: skip
        else:
            counts = x.count_list(n_sub - 1)
            decide = uniforms[:, :, 0].copy()
            chosen = np.zeros((n_sub, m), np.bool_)
            for s in range(1, n_sub):
                c = counts[s - 1]
                if c < 0:
                    chosen[s] = uniforms[s, :, 0] < rate
                else:  # the c neurons with the smallest decide uniforms: no extra draws
                    chosen[s, np.argsort(uniforms[s, :, 0], kind="stable")[: min(c, m)]] = True
            uniforms[:, :, 0] = np.where(chosen, 0.0, 1.0)
            cyto = np.where(classes == TIMING, -1, classes)
            if x.rebind == "near":
                near = chosen & (cyto == 2)[:, None]
                _readin_near(g.ctype, g.readin, near, uniforms, p.levels, touched)
                cyto = np.where(cyto == 2, -1, cyto)
            mutate_population(
                g.ctype, g.map_h, g.map_v, g.readin, g.readout, cyto, uniforms, 0.5,
                p.n_lines, touched,
            )  # fmt: skip
            if shift:
                for s in np.flatnonzero(classes == TIMING):
                    which = chosen[s]
                    if x.shift_n > 0:  # exactly shift_n neurons: the smallest decide uniforms
                        which = np.zeros(m, np.bool_)
                        which[np.argsort(decide[s], kind="stable")[: x.shift_n]] = True
                    for n in np.flatnonzero(which):
                        u1, u2 = uniforms[s, n, 1], uniforms[s, n, 2]
                        step = 1 + min(int(u2 * x.shift), x.shift - 1)
                        off = st.x_offset[s, n] + (step if u1 < 0.5 else -step)
                        st.x_offset[s, n] = min(max(off, -x.shift_max), x.shift_max)
        if x.adapt:
            if improved:
                st.x_rate = min(1.0, st.x_rate * x.adapt)
            else:
                floor = x.adapt_min if x.adapt_min > 0 else 1.0 / m
                st.x_rate = max(floor, st.x_rate * x.adapt ** (-0.25))
        if not self.use_cache:
            touched[:] = True
        self._simulate(touched)

    def _reference_cycle(self) -> None:
        from anmrehab.anm.mutation import mutate_masks

        st, p = self.state, self.params
        elite = self._elite_eff()
        self._last_classes = None
        fits = self._scores_x([(lambda mk=mk: (elite, mk)) for mk in st.masks], "reference")
        b = int(np.argmin(fits))
        if fits[b] < st.elite_fitness:
            st.mask = st.masks[b].copy()
            st.elite_fitness = float(fits[b])
        mutate_masks(st.masks, st.mask, p.p_mask_flip, st.rng)


# ----------------------------------------------------------------------------- registry
ANM_FIELDS = {f.name for f in fields(ANMParams)}
#: The options the first screens were cached with (``XANMLearner.key_options``).
FIRST_OPTIONS = (
    "counts adapt adapt_min shift shift_max lag cells trains rebind fresh warm_rate warm_cycles"
).split()
PROTO_FIELDS = {f.name for f in fields(Proto)}


def split_options(opts: dict) -> tuple[ANMParams, Proto]:
    bad = set(opts) - ANM_FIELDS - PROTO_FIELDS
    if bad:
        raise OptionError(f"xanm: unknown option(s) {sorted(bad)}")
    a = {k: v for k, v in opts.items() if k in ANM_FIELDS}
    x = {k: (str(v) if k in ("counts", "cells", "trains", "rebind") else v) for k, v in opts.items()
         if k in PROTO_FIELDS}  # fmt: skip
    return ANMParams(**{**EARLIER, **a}), Proto(**x)


if "xanm" in REGISTRY:  # imported twice (the plugin loader and a direct import)
    del REGISTRY["xanm"]


@register("xanm", label="ANM (prototype)", options=("params",))
@dataclass(frozen=True, init=False)
class XANMLearner:
    """The prototype ANM behind the learners' API (as :class:`ANMLearner`)."""

    params: ANMParams = field(default_factory=lambda: ANMParams(**EARLIER))
    proto: Proto = field(default_factory=Proto)
    log: list | None = field(default=None, compare=False)

    kind = LEARNER
    stream_name = "anm"  # the same random streams as the ANM in scripts/compare_learners.py

    def __init__(self, params=None, proto=None, log=None, **opts):
        if opts:
            a, x = split_options(opts)
            params, proto = (params or a), (proto or x)
        object.__setattr__(self, "params", params if params is not None else ANMParams(**EARLIER))
        object.__setattr__(self, "proto", proto if proto is not None else Proto())
        object.__setattr__(self, "log", log)

    @classmethod
    def from_options(cls, **opts) -> XANMLearner:
        """The learner of ``compare_learners.py``'s ``xanm:opt=value,...``."""
        return cls(**opts)

    def key_options(self) -> dict:
        """The run-cache key: every ANM parameter, the first prototype options, and any
        option added later only when it is not at its default (so that adding an option does
        not change the keys of runs already cached)."""
        mine = asdict(self.proto)
        blank = asdict(Proto())
        keep = {k: v for k, v in mine.items() if k in FIRST_OPTIONS or v != blank[k]}
        return {**self.params.key_dict(), **{f"x_{k}": v for k, v in keep.items()}}

    def run(self, task, budget, rng, *, start: History | None = None) -> History:
        check_run_args(self, task, budget, rng, start)
        ev = Evaluator(task, budget)
        p = params_for(self.params, task)
        x = self.proto
        with Timer() as timer:
            if start is None:
                anm = XANM(ev, p, proto=x, rng=rng)
            else:
                state = copy.deepcopy(start.state)
                state.rng = rng
                anm = ev.carry(lambda: XANM(ev, p, proto=x, state=state, transfer=True))
                self._warm(anm, ev)
            anm.log = self.log
            cycle0 = anm.state.cycle
            idle = 0
            while ev.remaining >= cycle_cost(anm) and idle < STALL_CYCLES:
                used = ev.used
                anm.step()
                idle = idle + 1 if ev.used == used else 0
            seqs = anm.best_sequences()
            output = anm.best_output()
        info = {"cycles": anm.state.cycle - cycle0, "params_digest": p.digest()}
        return finish(self, ev, timer, output, seqs, state=anm.state, info=info)

    def _warm(self, anm: XANM, ev) -> None:
        """The transfer options, applied before the first cycle on the new task."""
        x, st = self.proto, anm.state
        if x.warm_cycles > 0 and x.warm_rate >= 0:
            st.x_warm_left = int(x.warm_cycles)
        if x.fresh > 0:
            n = min(int(x.fresh), st.raster.shape[0] - 1)
            fresh = random_genome(anm.params, st.rng, n_subnets=n)
            idx = np.arange(st.raster.shape[0] - n, st.raster.shape[0])
            st.genome[idx] = fresh
            which = np.zeros(st.raster.shape[:2], np.bool_)
            which[idx] = True
            if hasattr(st, "x_offset"):
                st.x_offset[idx] = 0
            anm._simulate(which)


# ----------------------------------------------------------------------------- self-check
def _self_check() -> None:
    """xanm with default options is the product's ANM; XDecoder with today's options is the
    product's Decoder."""
    from anmrehab.baselines import make_learner
    from anmrehab.tasks import CartesianTask

    rng = np.random.default_rng(5)
    t = np.linspace(0, 1, 30)
    inp = np.stack([0.2 * t, 0.1 * np.sin(3 * t), 0.05 * t], 1)
    tgt = inp[::-1] + 0.02
    task = CartesianTask(inp, tgt, np.array([[-0.3] * 3, [0.4] * 3]))
    for seed in range(3):
        a = make_learner("anm", params=ANMParams(**EARLIER)).run(
            task, 800, np.random.default_rng(seed)
        )
        b = XANMLearner().run(task, 800, np.random.default_rng(seed))
        assert np.array_equal(a.best, b.best), "xanm with defaults differs from the ANM"
    p = params_for(ANMParams(), task)
    lagged = Proto(lag=p.delta_in + p.tail_steps - 1)
    xd = XDecoder(p, lagged, task.sigmoid, task.output_bounds, task.rest, 30, 30)
    ref = Decoder(p, task.sigmoid, task.output_bounds, task.rest, 30)
    for _ in range(300):
        raster = (rng.random((33, p.window(30))) < rng.uniform(0.0, 0.2)).astype(np.uint8)
        mask = rng.random(33) < 0.8
        assert np.allclose(xd(raster, mask), ref(raster, mask), atol=1e-12), "decoders differ"
    print("prototypes: xanm with default options = the ANM; lag=Δin+tail−1 = today's decoding")


if __name__ == "__main__":
    _self_check()
