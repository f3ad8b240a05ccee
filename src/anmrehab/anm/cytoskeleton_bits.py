"""The cellular automaton with a neuron's sets of sites as one 64-bit word (grids up to 8 × 8).

The same rules as :mod:`anmrehab.anm.cytoskeleton_reference` (docs/model.md §2), and the same
spike trains, bit for bit (tests hold this kernel to the reference and to the event-driven
kernel of :mod:`anmrehab.anm.cytoskeleton` on thousands of random neurons). What differs is
the method:

- the sites activated, pending, charged or receiving energy in a step are **sets held as one
  64-bit word** (site ``s = r · G + c`` is bit ``s``), so that gathering a step's activations
  is a few word operations, and a site's same-type neighbours are one precomputed word;
- only the members of a set are visited (a neuron's activity is sparse: well under one site a
  step on average);
- **quiet stretches are jumped over**: when nothing holds energy, nothing is pending and
  nothing is in flight, the next thing that can happen is the next input point that one of
  the neuron's readin enzymes listens to, so the simulation goes straight there;
- it can **record** a neuron's state after every step (the sites it accepted, and its
  energies as bit-planes: plane ``b`` holds bit ``b`` of every site's energy), which
  :mod:`anmrehab.anm.incremental` uses to re-simulate a mutated copy only where it can differ.

It serves grids with at most 64 sites; :func:`fits` says whether a parameter set does
(larger grids use the event-driven kernel).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numba.cpython.unsafe.numbers import trailing_zeros

__all__ = [
    "energy_planes",
    "fits",
    "record_neurons",
    "simulate_population_bits",
]

ONE = np.uint64(1)
ZERO = np.uint64(0)
#: Columns of a record row: the accepted sites, then the energy bit-planes.
ACCEPTED = 0


def energy_bound(params) -> int:
    """The largest energy a site can hold: a site below its threshold (at most
    ``max(thresholds) − 1``), or one that was just cleared, receives at most one delivery per
    MAP edge (4) while it is refractory or within one step, each of at most ``max(energies)``,
    since a neighbour is accepted at most once every ``refractory_site + 1`` steps."""
    return max(params.thresholds) - 1 + 4 * max(params.energies)


def energy_planes(params) -> int:
    """Bit-planes a recorded energy needs (4 with the default rules)."""
    return max(1, int(energy_bound(params)).bit_length())


def fits(params) -> bool:
    """Whether a neuron of these parameters fits in one 64-bit word."""
    return params.grid * params.grid <= 64


# ----------------------------------------------------------------------------- a neuron
@njit(cache=True, nogil=True)
def _bit(s):
    return ONE << np.uint64(s)


@njit(cache=True, nogil=True, inline="always")
def site_tables(map_h, map_v, kind, vn, nb4, r, c):
    """Set ``vn`` and ``nb4`` of site (r, c) from the MAPs and the sites' types ``kind``:
    ``vn[s]``, the word of its vertical neighbours of its own type (where its activation
    propagates); ``nb4[s, q]``, the sites its MAPs pass energy to (right, left, down, up;
    −1 for none), in the event-driven kernel's order. (No integer division: one costs more
    than the rest of a site.)"""
    g = map_h.shape[0]
    rm = r - 1 if r > 0 else g - 1
    rp = r + 1 if r < g - 1 else 0
    cm = c - 1 if c > 0 else g - 1
    cp = c + 1 if c < g - 1 else 0
    s = r * g + c
    up = rm * g + c
    dn = rp * g + c
    k = kind[s]
    m = ZERO
    if k != 0:
        if kind[up] == k:
            m |= _bit(up)
        if kind[dn] == k:
            m |= _bit(dn)
    vn[s] = m
    for q in range(4):
        if q == 0:
            linked = map_h[r, c]
            nb = r * g + cp
        elif q == 1:
            linked = map_h[r, cm]
            nb = r * g + cm
        elif q == 2:
            linked = map_v[r, c]
            nb = dn
        else:
            linked = map_v[rm, c]
            nb = up
        kk = kind[nb]
        nb4[s, q] = nb if linked and k != 0 and kk != 0 and kk != k else -1


@njit(cache=True, nogil=True)
def enzymes(ctype, readin, enz_site, enz_line):
    """The readin enzymes (on non-empty sites) as ``(enz_site, enz_line)`` in row-major
    order; returns their number."""
    g = ctype.shape[0]
    n_enz = 0
    for r in range(g):
        for c in range(g):
            if ctype[r, c] != 0 and readin[r, c] >= 0:
                enz_site[n_enz] = r * g + c
                enz_line[n_enz] = readin[r, c]
                n_enz += 1
    return n_enz


@njit(cache=True, nogil=True)
def setup_neuron(ctype, map_h, map_v, readin, readout, kind, vn, nb4, enz_site, enz_line):
    """Fill one neuron's static tables from its genome (``kind[s]``, the site's type, and
    those of :func:`site_tables` and :func:`enzymes`); return ``(readout word, n_enz)``."""
    g = ctype.shape[0]
    ro = ZERO
    for r in range(g):
        for c in range(g):
            s = r * g + c
            kind[s] = ctype[r, c]
            if readout[r, c]:
                ro |= _bit(s)
    for r in range(g):
        for c in range(g):
            site_tables(map_h, map_v, kind, vn, nb4, r, c)
    return ro, enzymes(ctype, readin, enz_site, enz_line)


@njit(cache=True, nogil=True)
def input_word(k, input_lines, enz_site, enz_line, n_enz):
    """The readin enzymes that input point ``k`` activates, as a word."""
    l0 = input_lines[k, 0]
    l1 = input_lines[k, 1]
    l2 = input_lines[k, 2]
    w = ZERO
    for e in range(n_enz):
        ln = enz_line[e]
        if ln == l0 or ln == l1 or ln == l2:
            w |= _bit(enz_site[e])
    return w


@njit(cache=True, nogil=True)
def workspace(ns, delays):
    """Scratch state for one neuron of ``ns`` sites, reused from neuron to neuron: ``ints``
    rows (kind, energy, energy in flight, last refractory step, readin sites, readin lines),
    ``nb4`` (the MAP receivers), ``vn`` (the same-type neighbours), ``pend`` (a ring of
    pending same-type activations, one word a step) and ``reg`` (the words of the sites
    holding energy and of those with energy in flight)."""
    dmax = 1
    for i in range(3):
        if delays[i] > dmax:
            dmax = delays[i]
    ints = np.zeros((6, ns), np.int64)
    nb4 = np.empty((ns, 4), np.int64)
    vn = np.zeros(ns, np.uint64)
    pend = np.zeros(dmax + 1, np.uint64)
    reg = np.zeros(2, np.uint64)
    return ints, nb4, vn, pend, reg


@njit(cache=True, nogil=True)
def reset(ws):
    """A neuron at rest: no energy, nothing refractory, pending or in flight."""
    ints, _, _, pend, reg = ws
    for i in range(ints.shape[1]):
        ints[1, i] = 0
        ints[2, i] = 0
        ints[3, i] = -1
    pend[:] = ZERO
    reg[0] = ZERO
    reg[1] = ZERO


@njit(cache=True, nogil=True)
def same_energy(charged, energy, rec, t):
    """Whether the energies (``energy`` on the sites of the word ``charged``) equal those
    recorded after step ``t`` in ``rec``."""
    n_planes = rec.shape[1] - 1
    held = ZERO
    for b in range(n_planes):
        held |= rec[t, 1 + b]
    if held != charged:
        return False
    x = charged
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        v = 0
        for b in range(n_planes):
            if (rec[t, 1 + b] >> np.uint64(s)) & ONE:
                v |= 1 << b
        if v != energy[s]:
            return False
    return True


@njit(cache=True, nogil=True)
def advance(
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
    rec,
    parent,
    parent_out,
    w_dyn,
    counts,
):
    """Run one neuron from its state before step ``t`` (docs/model.md §2, one step after
    the other), writing its firings into ``out``.

    - *Free* (``parent`` of shape (0, 0)): to the end of the window, or until nothing can
      happen any more; quiet stretches are jumped over. With a record ``rec`` (T, 1 + B),
      row u holds after step u the accepted sites and the B energy bit-planes (``rec`` of
      shape (0, 0) records nothing). Returns −1.
    - *Following* a parent's record (``parent``, ``parent_out``; used by
      :mod:`anmrehab.anm.incremental`): ``out[u]`` is written at every step, and after each
      step the state is compared with the parent's; ``counts`` holds how many steps in a row
      (up to this one) accepted the same sites as the parent, accepted none of the sites of
      ``w_dyn`` (where the two genomes' propagation or MAPs differ) and fired as the parent
      did. It returns the first step after which the neuron is in the parent's whole state
      (energies, refractory sites, pending and in-flight activations, the neuron's own
      refractory period), or −1 if the window ends first.
    """
    ints, nb4, vn, pend, reg = ws
    kind = ints[0]
    energy = ints[1]
    inc = ints[2]
    ru = ints[3]
    enz_site = ints[4]
    enz_line = ints[5]
    n_steps = out.shape[0]
    n_points = input_lines.shape[0]
    n_slots = pend.shape[0]
    recording = rec.shape[0] > 0
    following = parent.shape[0] > 0
    n_planes = rec.shape[1] - 1
    dmax = n_slots - 1
    slot = t % n_slots
    point = (t + delta_in - 1) // delta_in  # the next input point to present
    charged = reg[0]
    incm = reg[1]
    while t < n_steps:
        # 1. decay, then the energy sent through MAPs at t − 1 arrives
        x = charged
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            e = energy[s] - 1
            if e > 0:
                energy[s] = e
            else:
                energy[s] = 0
                charged &= ~_bit(s)
        x = incm
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            energy[s] += inc[s]
            inc[s] = 0
            if energy[s] > 0:
                charged |= _bit(s)
        incm = ZERO
        # 2. gather: pending same-type activations, readin enzymes on the active lines,
        # charged sites at their type's threshold
        gathered = pend[slot]
        pend[slot] = ZERO
        if point < n_points and t == point * delta_in:
            gathered |= input_word(point, input_lines, enz_site, enz_line, n_enz)
            point += 1
        x = charged
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            if energy[s] >= thresholds[kind[s] - 1]:
                gathered |= _bit(s)
        # 3. process; every effect lands at t + 1 or later
        acc = ZERO
        x = gathered
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            if t <= ru[s]:
                continue  # refractory: ignored, and the energy stays
            ru[s] = t + refractory_site
            energy[s] = 0
            acc |= _bit(s)
            k = kind[s]
            later = slot + delays[k - 1]  # below 2 · n_slots: every delay is below n_slots
            if later >= n_slots:
                later -= n_slots
            pend[later] |= vn[s]
            en = energies[k - 1]
            for q in range(4):
                nb = nb4[s, q]
                if nb >= 0:
                    inc[nb] += en
                    incm |= _bit(nb)
        charged &= ~acc
        fire = (acc & ro) != ZERO and t - last_fire > refractory_neuron
        if fire:
            last_fire = t
        if recording:
            rec[t, ACCEPTED] = acc
            x = charged
            while x:
                s = trailing_zeros(x)
                x &= x - ONE
                e = energy[s]
                for b in range(n_planes):
                    if (e >> b) & 1:
                        rec[t, 1 + b] |= _bit(s)
        if following:
            out[t] = 1 if fire else 0
            counts[0] = counts[0] + 1 if acc == parent[t, ACCEPTED] else 0
            counts[1] = counts[1] + 1 if (acc & w_dyn) == ZERO else 0
            counts[2] = counts[2] + 1 if out[t] == parent_out[t] else 0
            if (
                counts[0] >= refractory_site
                and counts[0] >= dmax
                and counts[1] >= dmax
                and counts[2] >= refractory_neuron
                and same_energy(charged, energy, parent, t)
            ):
                reg[0] = charged
                reg[1] = incm
                return t
        else:
            if fire:
                out[t] = 1
            if charged == ZERO and incm == ZERO and _no_pending(pend):
                # nothing holds energy, is pending or in flight: the next thing that can
                # happen is the next input point that activates a readin enzyme, and the
                # steps in between do nothing, so go straight there (or stop)
                while (
                    point < n_points
                    and input_word(point, input_lines, enz_site, enz_line, n_enz) == ZERO
                ):
                    point += 1
                if point >= n_points:
                    break
                nxt = point * delta_in
                slot = (slot + nxt - t) % n_slots
                t = nxt
                continue
        t += 1
        slot += 1
        if slot == n_slots:
            slot = 0
    reg[0] = charged
    reg[1] = incm
    return -1


@njit(cache=True, nogil=True)
def _no_pending(pend):
    for q in range(pend.shape[0]):
        if pend[q] != ZERO:
            return False
    return True


@njit(cache=True, nogil=True)
def restore(t, ws, rec, out, delays, energies, refractory_site, refractory_neuron):
    """Put the neuron of ``ws`` (its tables set up) into the state before step ``t`` that
    the record ``rec`` and the firings ``out`` describe; return its last firing step (as far
    as it still matters). Energies come from the record after step t − 1; refractory sites,
    pending same-type activations and energy in flight from the accepted sites of the
    steps before (through this neuron's tables, which must agree with the recorded neuron's
    on those sites)."""
    reset(ws)
    ints, nb4, vn, pend, reg = ws
    kind = ints[0]
    energy = ints[1]
    inc = ints[2]
    ru = ints[3]
    n_slots = pend.shape[0]
    last_fire = -(10**9)
    if t == 0:
        return last_fire
    n_planes = rec.shape[1] - 1
    charged = ZERO
    for b in range(n_planes):
        x = rec[t - 1, 1 + b]
        charged |= x
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            energy[s] |= 1 << b
    for u in range(max(0, t - refractory_site), t):
        x = rec[u, ACCEPTED]
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            ru[s] = u + refractory_site
    for u in range(max(0, t - (n_slots - 1)), t):
        x = rec[u, ACCEPTED]
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            later = u + delays[kind[s] - 1]
            if later >= t:
                pend[later % n_slots] |= vn[s]
    incm = ZERO
    x = rec[t - 1, ACCEPTED]
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        en = energies[kind[s] - 1]
        for q in range(4):
            nb = nb4[s, q]
            if nb >= 0:
                inc[nb] += en
                incm |= _bit(nb)
    reg[0] = charged
    reg[1] = incm
    for u in range(t - 1, max(0, t - refractory_neuron) - 1, -1):
        if out[u]:
            return u
    return last_fire


@njit(cache=True, nogil=True)
def simulate_neuron(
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
    rec,
    ws,
):
    """Simulate one neuron from rest over ``len(out)`` steps into ``out`` (cleared here),
    recording its states into ``rec`` (T, 1 + B) unless it has shape (0, 0)."""
    ints, nb4, vn, _, _ = ws
    reset(ws)
    out[:] = 0
    if rec.shape[0] > 0:
        rec[:, :] = ZERO
    ro, n_enz = setup_neuron(
        ctype, map_h, map_v, readin, readout, ints[0], vn, nb4, ints[4], ints[5]
    )
    none = np.zeros((0, 0), np.uint64)
    counts = np.zeros(3, np.int64)
    advance(
        0,
        -(10**9),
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
        rec,
        none,
        out,
        ZERO,
        counts,
    )


@njit(cache=True, nogil=True)
def simulate_population_bits(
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
):
    """As :func:`anmrehab.anm.cytoskeleton.simulate_population` (the same arguments and the
    same spike trains), for grids of at most 64 sites. Returns the number of neurons simulated."""
    n_sub, n_neu = which.shape
    ws = workspace(ctype.shape[2] * ctype.shape[3], delays)
    none = np.zeros((0, 0), np.uint64)
    count = 0
    for s in range(n_sub):
        for n in range(n_neu):
            if which[s, n]:
                simulate_neuron(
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
                    none,
                    ws,
                )
                count += 1
    return count


@njit(cache=True, nogil=True)
def record_neurons(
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
):
    """Simulate one subnet's neurons ``n`` with ``which[n]`` (genome arrays (M, G, G)) into
    ``raster[n]`` and record their states into ``rec[n]`` (M, T, 1 + B)."""
    ws = workspace(ctype.shape[1] * ctype.shape[2], delays)
    count = 0
    for n in range(which.shape[0]):
        if which[n]:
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
            count += 1
    return count
