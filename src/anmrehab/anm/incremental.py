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
    BLOCK,
    C_KIND,
    ENZ_LINE,
    ENZ_SITE,
    N_ENZ,
    ONE,
    READOUT,
    W_ALL,
    W_DYN,
    W_FEED,
    ZERO,
    advance,
    enzymes,
    next_matter,
    reset,
    simulate_neuron,
    site_entry,
    site_tables,
    workspace,
)
from anmrehab.anm.cytoskeleton_bits import held_after as _held

__all__ = [
    "changed_sites",
    "record_elite",
    "resimulate_offspring",
    "tables_for",
]

#: The rows of a mutation's report (:func:`anmrehab.anm.mutation.mutate_offspring`) and of
#: :func:`changed_sites`: the words of the sites whose type, MAP edges, readout enzyme or
#: readin enzyme changed.
C_TYPE, C_MAP, C_READOUT, C_READIN = range(4)


@njit(cache=True, nogil=True, inline="always")
def _bit(s):
    return ONE << np.uint64(s)


# ----------------------------------------------------------------------------- the elite
def tables_for(m: int, ns: int):
    """Room for the static tables of ``m`` recorded neurons of ``ns`` sites (the elite's):
    their types, same-type neighbours, MAP receivers, readin enzymes (site, line), and per
    neuron (readout word, enzyme count, sites ever accepted, sites ever holding energy)
    (:func:`anmrehab.anm.cytoskeleton_bits.setup_neuron`)."""
    return (
        np.zeros((m, ns), np.int8),
        np.zeros((m, ns), np.uint64),
        np.zeros((m, ns, 4), np.int8),
        np.zeros((m, 2, ns), np.int64),
        np.zeros((m, 4), np.uint64),
    )


@njit(cache=True, nogil=True)
def summarise(rec, summary):
    """``summary[b]`` = (OR of the accepted sites, OR of the sites holding energy) over the
    steps of block b (:data:`BLOCK` steps each) of the record ``rec`` (1 + B, T)."""
    summary[:, :] = ZERO
    for t in range(rec.shape[1]):
        b = t // BLOCK
        summary[b, 0] |= rec[ACCEPTED, t]
        summary[b, 1] |= _held(rec, t)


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
    tables,
):
    """Simulate the elite's neurons ``n`` with ``which[n]`` (genome arrays (M, G, G)) from
    rest: their trains into ``raster[n]``, their states after every step into ``rec[n]``
    (1 + B, T) and ``summary[n]``, their static tables into ``tables`` (:func:`tables_for`)."""
    ws = workspace(ctype.shape[1] * ctype.shape[2], delays)
    kind, vn, nb4, ints, _, reg, _, _, _, _ = ws
    t_kind, t_vn, t_nb4, t_enz, t_reg = tables
    count = 0
    for n in range(which.shape[0]):
        if not which[n]:
            continue
        simulate_neuron(
            ctype[n],
            map_h[n],
            map_v[n],
            readin[n],
            readout[n],
            input_lines,
            delta_in,
            delays,
            energies,
            thresholds,
            refractory_site,
            refractory_neuron,
            raster[n],
            rec[n],
            ws,
        )
        summarise(rec[n], summary[n])
        t_kind[n] = kind
        t_vn[n] = vn
        t_nb4[n] = nb4
        t_enz[n, 0] = ints[ENZ_SITE]
        t_enz[n, 1] = ints[ENZ_LINE]
        t_reg[n, 0] = reg[READOUT]
        t_reg[n, 1] = reg[N_ENZ]
        t_reg[n, 2] = ZERO
        t_reg[n, 3] = ZERO
        for b in range(summary.shape[1]):
            t_reg[n, 2] |= summary[n, b, 0]
            t_reg[n, 3] |= summary[n, b, 1]
        count += 1
    return count


# ----------------------------------------------------------------------------- a change
@njit(cache=True, nogil=True)
def changed_sites(
    p_ctype, p_map_h, p_map_v, p_readin, p_readout, ctype, map_h, map_v, readin, readout, out
):
    """The words (``out[C_TYPE]``, ``out[C_MAP]``, ``out[C_READOUT]``, ``out[C_READIN]``) of
    the sites where two neurons' genomes differ: the type, an end of a MAP edge, the readout
    enzyme, the readin enzyme. (The mutation kernel reports the same as it mutates.)"""
    g = ctype.shape[0]
    out[:] = ZERO
    for r in range(g):
        for c in range(g):
            s = r * g + c
            if ctype[r, c] != p_ctype[r, c]:
                out[C_TYPE] |= _bit(s)
            if readout[r, c] != p_readout[r, c]:
                out[C_READOUT] |= _bit(s)
            if readin[r, c] != p_readin[r, c]:
                out[C_READIN] |= _bit(s)
            if map_h[r, c] != p_map_h[r, c]:
                out[C_MAP] |= _bit(s) | _bit(r * g + (c + 1) % g)
            if map_v[r, c] != p_map_v[r, c]:
                out[C_MAP] |= _bit(s) | _bit(((r + 1) % g) * g + c)


@njit(cache=True, nogil=True, inline="always")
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


@njit(cache=True, nogil=True, inline="always")
def _feeders(tables, n, c_type, g):
    """The sites whose MAPs pass energy to a site of ``c_type`` (in the parent's tables;
    they are among the sites next to it)."""
    t_nb4 = tables[2]
    feed = ZERO
    x = neighbourhood(c_type, g)
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        for q in range(4):
            nb = t_nb4[n, s, q]
            if nb >= 0 and (c_type >> np.uint64(nb)) & ONE:
                feed |= _bit(s)
    return feed


@njit(cache=True, nogil=True, inline="always")
def _enzyme_lines(c, p_ctype, p_readin, ctype, readin, lines):
    """The input lines of the readin enzymes that differ between the two genomes at the
    sites of ``c`` (an enzyme sits on a non-empty site): both the parent's and the copy's."""
    g = ctype.shape[0]
    n = 0
    x = c
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        r = s // g
        cc = s - r * g
        before = p_readin[r, cc] if p_ctype[r, cc] != 0 else -1
        after = readin[r, cc] if ctype[r, cc] != 0 else -1
        if before == after:
            continue
        if before >= 0:
            lines[n] = before
            n += 1
        if after >= 0:
            lines[n] = after
            n += 1
    return n


@njit(cache=True, nogil=True, inline="always")
def _processing_changed(tables, n, change, ctype, map_h, map_v):
    """The sites whose processing reads something changed: a changed type, or a changed
    same-type neighbourhood or MAP receiver (compared with the parent's tables)."""
    _, t_vn, t_nb4, _, _ = tables
    g = ctype.shape[0]
    c_type = change[C_TYPE]
    w = c_type
    x = (neighbourhood(c_type, g) | change[C_MAP]) & ~c_type
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        m, right, left, down, up = site_entry(ctype, map_h, map_v, s // g, s % g)
        if (
            m != t_vn[n, s]
            or right != t_nb4[n, s, 0]
            or left != t_nb4[n, s, 1]
            or down != t_nb4[n, s, 2]
            or up != t_nb4[n, s, 3]
        ):
            w |= _bit(s)
    return w


@njit(cache=True, nogil=True, inline="always")
def _copy_tables(tables, n, w_proc, change, ctype, map_h, map_v, readin, ws):
    """The mutated neuron's tables in ``ws``: its parent's (``tables[·][n]``), with the
    entries of the sites ``w_proc`` computed again, the readout word and (if a readin enzyme
    or a type changed) the enzymes."""
    kind, vn, nb4, ints, _, reg, _, _, _, _ = ws
    t_kind, t_vn, t_nb4, t_enz, t_reg = tables
    ns = kind.shape[0]
    for s in range(ns):
        kind[s] = t_kind[n, s]
        vn[s] = t_vn[n, s]
        for q in range(4):
            nb4[s, q] = t_nb4[n, s, q]
    g = ctype.shape[0]
    x = w_proc
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        site_tables(ctype, map_h, map_v, kind, vn, nb4, s // g, s % g)
    reg[READOUT] = t_reg[n, 0] ^ change[C_READOUT]
    if (change[C_READIN] | change[C_TYPE]) != ZERO:
        reg[N_ENZ] = np.uint64(enzymes(ctype, readin, ints))
    else:
        n_enz = int(t_reg[n, 1])
        for e in range(n_enz):
            ints[ENZ_SITE, e] = t_enz[n, 0, e]
            ints[ENZ_LINE, e] = t_enz[n, 1, e]
        reg[N_ENZ] = t_reg[n, 1]


@njit(cache=True, nogil=True, inline="always")
def refire(rec, summary, ro, refractory_neuron, out):
    """The firings of a neuron that accepts the recorded sites step for step, with the
    readout word ``ro``: a step fires if it accepts a readout site and the neuron last fired
    more than ``refractory_neuron`` steps before (quiet blocks skipped; ``out`` holds the
    parent's train, which has no firing there either)."""
    n_steps = out.shape[0]
    last_fire = -(10**9)
    t = 0
    while t < n_steps:
        if t % BLOCK == 0 and (summary[t // BLOCK, 0] & ro) == ZERO:
            for u in range(t, min(t + BLOCK, n_steps)):
                out[u] = 0
            t += BLOCK
            continue
        if (rec[ACCEPTED, t] & ro) != ZERO and t - last_fire > refractory_neuron:
            out[t] = 1
            last_fire = t
        else:
            out[t] = 0
        t += 1


# ----------------------------------------------------------------------------- re-simulation
@njit(cache=True, nogil=True, inline="always")
def resimulate_neuron(
    p_ctype,
    p_readin,
    p_rec,
    p_summary,
    p_out,
    tables,
    n,
    change,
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
    ready,
    ws,
):
    """The spike train of a mutated copy of the elite's neuron ``n`` into ``out`` (which
    holds the parent's train already if ``ready``), from that neuron's record ``p_rec``,
    summary ``p_summary``, train ``p_out`` and tables; ``change`` holds the words of the
    changed sites. Returns the steps simulated, and says in ``ws[6][0]`` how ``out`` then
    compares with ``p_out``: 0 the same, 1 different, 2 not known (compare them)."""
    report = ws[6]
    report[0] = 0
    if not ready:
        for t in range(out.shape[0]):
            out[t] = p_out[t]
    c_type = change[C_TYPE]
    c_ro = change[C_READOUT]
    if (c_type | change[C_MAP] | c_ro | change[C_READIN]) == ZERO:
        return 0
    lines = ws[9]
    w_dyn = _processing_changed(tables, n, change, ctype, map_h, map_v)
    n_lines = _enzyme_lines(c_type | change[C_READIN], p_ctype, p_readin, ctype, readin, lines)
    if w_dyn == ZERO and n_lines == 0:
        # the same dynamics step for step: only which accepted sites fire can differ
        if (c_ro & tables[4][n, 2]) != ZERO:  # a changed readout site is ever accepted
            refire(p_rec, p_summary, tables[4][n, 0] ^ c_ro, refractory_neuron, out)
            report[0] = 2
        return 0
    watch = ws[8]
    watch[W_DYN] = w_dyn
    watch[W_ALL] = w_dyn | c_ro
    watch[W_FEED] = _feeders(tables, n, c_type, ctype.shape[0]) if c_type != ZERO else ZERO
    watch[C_KIND] = c_type
    ever_acc, ever_held = tables[4][n, 2], tables[4][n, 3]
    if (
        n_lines == 0
        and (ever_acc & (watch[W_ALL] | watch[W_FEED])) == ZERO
        and (ever_held & c_type) == ZERO
    ):
        return 0  # the changed sites are never involved in this presentation
    t = next_matter(0, p_rec, p_summary, watch, lines, n_lines, input_lines, delta_in)
    if t >= out.shape[0]:
        return 0
    reset(ws)
    _copy_tables(tables, n, w_dyn, change, ctype, map_h, map_v, readin, ws)
    return advance(
        t,
        ws,
        input_lines,
        delta_in,
        delays,
        energies,
        thresholds,
        refractory_site,
        refractory_neuron,
        out,
        ws[7],
        p_rec,
        p_out,
        p_summary,
        watch,
        lines,
        n_lines,
    )


@njit(cache=True, nogil=True)
def resimulate_offspring(
    ctype,
    map_h,
    map_v,
    readin,
    readout,
    which,
    changed,
    stale,
    e_ctype,
    e_readin,
    e_rec,
    e_summary,
    e_raster,
    tables,
    input_lines,
    delta_in,
    delays,
    energies,
    thresholds,
    refractory_site,
    refractory_neuron,
    base_raster,
    ready,
    raster,
    differs,
):
    """A cycle's spike cache: every neuron ``(s, n)`` with ``which[s, n]``, a mutated copy
    of the elite's neuron n whose changed sites are ``changed[s, n]`` (the mutation's
    report), into ``raster[s, n]``: the same trains as simulating each from rest. The other
    rows of ``raster`` become (where ``stale``) or are already the cache's copy of the
    elite's trains, ``base_raster`` (M, T), which is the record's ``e_raster`` if ``ready``.
    ``e_ctype``, ``e_readin`` are the elite's genome arrays (M, G, G); ``e_rec``,
    ``e_summary``, ``e_raster``, ``tables`` its record (:func:`record_elite`).
    ``differs[s, n]`` is set to whether the train differs from ``base_raster[n]`` (with
    ``ready``, from what the re-simulation reports: the train is the record's but at the
    steps it wrote). Returns the steps simulated."""
    n_sub, n_neu = which.shape
    ws = workspace(ctype.shape[2] * ctype.shape[3], delays)
    report = ws[6]
    n_steps = raster.shape[2]
    total = 0
    for n in range(n_neu):  # neuron by neuron: its copies share the elite neuron's record
        for s in range(n_sub):
            differs[s, n] = False
            row = raster[s, n]
            if not which[s, n]:
                if stale[s, n]:
                    for t in range(n_steps):
                        row[t] = base_raster[n, t]
                continue
            steps = resimulate_neuron(
                e_ctype[n],
                e_readin[n],
                e_rec[n],
                e_summary[n],
                e_raster[n],
                tables,
                n,
                changed[s, n],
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
                row,
                ready and not stale[s, n],
                ws,
            )
            total += steps
            if ready and report[0] != 2:  # the record's train but where it was rewritten
                differs[s, n] = report[0] == 1
            elif steps > 0 or changed[s, n, C_READOUT] != ZERO or not ready:
                for t in range(n_steps):
                    if row[t] != base_raster[n, t]:
                        differs[s, n] = True
                        break
    return total
