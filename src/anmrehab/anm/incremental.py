"""Re-simulating a mutated neuron only where it can differ from its parent.

In a cytoskeletal cycle every subnet is a copy of the elite, and a mutation changes a neuron
at one or two sites. Until the first step at which a changed site (or a site next to one) is
involved, the copy does exactly what the elite's neuron did; and once its whole state is the
elite's again, it goes on doing what the elite's neuron did until a changed site is involved
once more. So the copy is simulated only over those stretches, from the elite neuron's
recorded state (:func:`anmrehab.anm.cytoskeleton_bits.advance` records it), and its spike
train is the elite's elsewhere. Most mutated neurons need no simulation at all (their
changed sites are never active in the presentation), and most of the others a few steps.

**When a change can matter.** From the two genomes, the changed sites (where the type, a
readin or readout enzyme, or a MAP edge at the site differ) give three words:

- ``w_dyn``: the sites whose processing reads a changed value: a changed type's site and its
  four neighbours (propagation and MAP energy look at the neighbours' types), and both ends
  of a changed MAP edge;
- ``w_all`` = ``w_dyn`` plus the sites whose readout enzyme changed (their activation fires
  the neuron or not);
- the sites of a changed type, whose threshold applies while they hold energy.

Step u can differ, given the same state before it, only if the parent accepted a site of
``w_all`` at u, held energy at a changed-type site after u − 1, or u presents an input point
on a line that a readin enzyme at a changed site (in either genome) listens to
(:func:`next_matter`). Nothing else in a step reads the genome.

**When the copy is back in the parent's state** (for good, until the next such step): the
same energies after a step, the same accepted sites over the last ``refractory_site`` steps
(the refractory sites), the same accepted sites, none in ``w_dyn``, over the last
``max(delays)`` steps (so the pending same-type activations and the energy in flight are the
same, computed from the same sites' unchanged neighbourhoods), and the same firings over the
last ``refractory_neuron`` steps (the neuron's own refractory period).

A test compares this, cycle by cycle, with simulating every mutated neuron from rest.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numba.cpython.unsafe.numbers import trailing_zeros

from anmrehab.anm.cytoskeleton_bits import (
    ACCEPTED,
    ONE,
    ZERO,
    advance,
    record_neurons,
    restore,
    setup_neuron,
    workspace,
)

__all__ = ["BLOCK", "next_matter", "record_elite", "resimulate_offspring", "summarise"]

#: Steps per block of a record's summary (the OR of a block's words, to skip quiet blocks).
BLOCK = 16


@njit(cache=True, nogil=True)
def _bit(s):
    return ONE << np.uint64(s)


@njit(cache=True, nogil=True)
def summarise(rec, summary):
    """``summary[b]`` = (OR of the accepted sites, OR of the sites holding energy) over the
    steps of block b (:data:`BLOCK` steps each) of the record ``rec`` (T, 1 + B)."""
    summary[:, :] = ZERO
    n_planes = rec.shape[1] - 1
    for t in range(rec.shape[0]):
        b = t // BLOCK
        summary[b, 0] |= rec[t, ACCEPTED]
        held = ZERO
        for p in range(n_planes):
            held |= rec[t, 1 + p]
        summary[b, 1] |= held


@njit(cache=True, nogil=True)
def changed_sites(
    p_ctype, p_map_h, p_map_v, p_readin, p_readout, ctype, map_h, map_v, readin, readout
):
    """The words ``(types, map_ends, readouts, readins)`` of the sites where two neurons'
    genomes differ: the type, an end of a MAP edge, the readout enzyme, the readin enzyme."""
    g = ctype.shape[0]
    c_type = ZERO
    c_map = ZERO
    c_ro = ZERO
    c_ri = ZERO
    for r in range(g):
        for c in range(g):
            s = r * g + c
            if ctype[r, c] != p_ctype[r, c]:
                c_type |= _bit(s)
            if readout[r, c] != p_readout[r, c]:
                c_ro |= _bit(s)
            if readin[r, c] != p_readin[r, c]:
                c_ri |= _bit(s)
            if map_h[r, c] != p_map_h[r, c]:
                c_map |= _bit(s) | _bit(r * g + (c + 1) % g)
            if map_v[r, c] != p_map_v[r, c]:
                c_map |= _bit(s) | _bit(((r + 1) % g) * g + c)
    return c_type, c_map, c_ro, c_ri


@njit(cache=True, nogil=True)
def neighbourhood(word, g):
    """The sites of ``word`` and their four neighbours (wrapping around)."""
    out = ZERO
    x = word
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        r = s // g
        c = s - r * g
        out |= _bit(s)
        out |= _bit(((r - 1) % g) * g + c) | _bit(((r + 1) % g) * g + c)
        out |= _bit(r * g + (c - 1) % g) | _bit(r * g + (c + 1) % g)
    return out


@njit(cache=True, nogil=True)
def _held(rec, t, n_planes):
    """The sites holding energy after step ``t`` of a record."""
    held = ZERO
    for p in range(n_planes):
        held |= rec[t, 1 + p]
    return held


@njit(cache=True, nogil=True)
def next_matter(u, rec, summary, w_all, c_type, lines, n_lines, input_lines, delta_in):
    """The first step ≥ ``u`` at which the change can matter (see the module docstring),
    or ``len(rec)`` if none: the parent accepts a site of ``w_all``, a site of ``c_type``
    holds energy from the step before, or an input point presents one of ``lines[:n_lines]``.
    """
    n_steps = rec.shape[0]
    n_planes = rec.shape[1] - 1
    best = n_steps
    if n_lines > 0:  # the next input point on a watched line
        k = (u + delta_in - 1) // delta_in
        while k < input_lines.shape[0] and k * delta_in < n_steps:
            hit = False
            for j in range(n_lines):
                ln = lines[j]
                if ln == input_lines[k, 0] or ln == input_lines[k, 1] or ln == input_lines[k, 2]:
                    hit = True
            if hit:
                best = k * delta_in
                break
            k += 1
    t = u
    while t < best:
        if t % BLOCK == 0 and (summary[t // BLOCK, 0] & w_all) == ZERO:
            # a whole block without a watched acceptance; it can be skipped if no
            # changed-type site holds energy in it or at the step before it
            held = summary[t // BLOCK, 1]
            if t > 0:
                held |= _held(rec, t - 1, n_planes)
            if (held & c_type) == ZERO:
                t += BLOCK
                continue
        if rec[t, ACCEPTED] & w_all:
            return t
        if t > 0 and c_type != ZERO and _held(rec, t - 1, n_planes) & c_type:
            return t
        t += 1
    return best


@njit(cache=True, nogil=True)
def _watched_lines(c, p_ctype, p_readin, ctype, readin, lines):
    """The input lines of the readin enzymes at the sites of ``c``, in either genome."""
    g = ctype.shape[0]
    n = 0
    x = c
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        r = s // g
        cc = s - r * g
        if p_ctype[r, cc] != 0 and p_readin[r, cc] >= 0:
            lines[n] = p_readin[r, cc]
            n += 1
        if ctype[r, cc] != 0 and readin[r, cc] >= 0:
            lines[n] = readin[r, cc]
            n += 1
    return n


@njit(cache=True, nogil=True)
def resimulate_neuron(
    p_ctype,
    p_map_h,
    p_map_v,
    p_readin,
    p_readout,
    p_rec,
    p_summary,
    p_out,
    ctype,
    map_h,
    map_v,
    readin,
    readout,
    input_lines,
    delta_in,
    delays,
    energies,
    thresholds,
    refractory_site,
    refractory_neuron,
    out,
    ws,
    lines,
    counts,
):
    """The spike train of a mutated copy of a parent neuron into ``out``, from the parent's
    record ``p_rec``, its summary and its spike train ``p_out``; returns the steps simulated."""
    out[:] = p_out
    c_type, c_map, c_ro, c_ri = changed_sites(
        p_ctype, p_map_h, p_map_v, p_readin, p_readout, ctype, map_h, map_v, readin, readout
    )
    if (c_type | c_map | c_ro | c_ri) == ZERO:
        return 0
    g = ctype.shape[0]
    w_dyn = neighbourhood(c_type, g) | c_map
    w_all = w_dyn | c_ro
    n_lines = _watched_lines(c_type | c_ri, p_ctype, p_readin, ctype, readin, lines)
    n_steps = out.shape[0]
    t = next_matter(0, p_rec, p_summary, w_all, c_type, lines, n_lines, input_lines, delta_in)
    if t >= n_steps:
        return 0
    ints, nb4, vn, _, _ = ws
    ro, n_enz = setup_neuron(
        ctype, map_h, map_v, readin, readout, ints[0], vn, nb4, ints[4], ints[5]
    )
    simulated = 0
    far = 1 << 30
    while t < n_steps:
        last_fire = restore(t, ws, p_rec, out, delays, energies, refractory_site, refractory_neuron)
        counts[0] = far
        counts[1] = far
        counts[2] = far
        met = advance(
            t,
            last_fire,
            ro,
            n_enz,
            ws,
            input_lines,
            delta_in,
            delays,
            energies,
            thresholds,
            refractory_site,
            refractory_neuron,
            out,
            np.zeros((0, 0), np.uint64),
            p_rec,
            p_out,
            w_dyn,
            counts,
        )
        if met < 0:
            return simulated + n_steps - t
        simulated += met + 1 - t
        t = next_matter(
            met + 1, p_rec, p_summary, w_all, c_type, lines, n_lines, input_lines, delta_in
        )
    return simulated


@njit(cache=True, nogil=True)
def resimulate_offspring(
    ctype,
    map_h,
    map_v,
    readin,
    readout,
    which,
    e_ctype,
    e_map_h,
    e_map_v,
    e_readin,
    e_readout,
    e_rec,
    e_summary,
    e_raster,
    input_lines,
    delta_in,
    delays,
    energies,
    thresholds,
    refractory_site,
    refractory_neuron,
    raster,
):
    """Every neuron ``(s, n)`` with ``which[s, n]``, a mutated copy of the elite's neuron n
    (genome arrays ``e_*`` (M, G, G), record ``e_rec`` (M, T, 1 + B), summary ``e_summary``
    and spike trains ``e_raster`` (M, T)), into ``raster[s, n]``; the same trains as
    simulating each from rest. Returns the steps simulated."""
    n_sub, n_neu = which.shape
    ws = workspace(ctype.shape[2] * ctype.shape[3], delays)
    lines = np.empty(2 * ctype.shape[2] * ctype.shape[3], np.int64)
    counts = np.zeros(3, np.int64)
    total = 0
    for s in range(n_sub):
        for n in range(n_neu):
            if which[s, n]:
                total += resimulate_neuron(
                    e_ctype[n],
                    e_map_h[n],
                    e_map_v[n],
                    e_readin[n],
                    e_readout[n],
                    e_rec[n],
                    e_summary[n],
                    e_raster[n],
                    ctype[s, n],
                    map_h[s, n],
                    map_v[s, n],
                    readin[s, n],
                    readout[s, n],
                    input_lines,
                    delta_in,
                    delays,
                    energies,
                    thresholds,
                    refractory_site,
                    refractory_neuron,
                    raster[s, n],
                    ws,
                    lines,
                    counts,
                )
    return total


@njit(cache=True, nogil=True)
def record_elite(
    ctype,
    map_h,
    map_v,
    readin,
    readout,
    which,
    input_lines,
    delta_in,
    delays,
    energies,
    thresholds,
    refractory_site,
    refractory_neuron,
    raster,
    rec,
    summary,
):
    """Simulate and record the elite's neurons ``n`` with ``which[n]`` (genome arrays
    (M, G, G)): their trains into ``raster[n]``, their states into ``rec[n]`` and
    ``summary[n]``."""
    count = record_neurons(
        ctype,
        map_h,
        map_v,
        readin,
        readout,
        which,
        input_lines,
        delta_in,
        delays,
        energies,
        thresholds,
        refractory_site,
        refractory_neuron,
        raster,
        rec,
    )
    for n in range(which.shape[0]):
        if which[n]:
            summarise(rec[n], summary[n])
    return count
