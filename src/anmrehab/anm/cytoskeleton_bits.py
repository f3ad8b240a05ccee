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
    "BLOCK",
    "STEP_ON",
    "advance",
    "energy_planes",
    "fits",
    "next_matter",
    "restore",
    "setup_neuron",
    "simulate_neuron",
    "simulate_population_bits",
    "workspace",
]

ONE = np.uint64(1)
ZERO = np.uint64(0)
#: Rows of a record (1 + B, T): the sites accepted at each step, then the energy bit-planes.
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
@njit(cache=True, nogil=True, inline="always")
def _bit(s):
    return ONE << np.uint64(s)


# ----------------------------------------------------------------------------- a neuron's tables
# A neuron's workspace ``ws`` (:func:`workspace`) holds its static tables and its state:
#   kind (ns,) int8            the site's type (0 empty, 1 C1, 2 C2, 3 C3)
#   vn (ns,) uint64            the word of the site's vertical neighbours of its own type
#   nb4 (ns, 4) int8           the sites its MAPs pass energy to (right, left, down, up; −1)
#   ints (5, ns) int64         rows ENERGY, INFLIGHT (energy arriving next step), REFRACTORY
#                              (the last step the site is refractory), ENZ_SITE, ENZ_LINE
#                              (the readin enzymes, row-major)
#   pend (dmax + 1,) uint64    a ring of the same-type activations pending for the next steps
#   reg (4,) uint64            [sites holding energy, sites with energy in flight, readout
#                              word, number of readin enzymes]
#   counts (4,) int64          what a following run reports: counts[0] whether a step it
#                              wrote into its train differs from the parent's (see advance)
#   none (0, 0) uint64         an empty record
#   watch (4,) uint64          what a following run watches (see next_matter)
#   lines (2 ns,) int64        the input lines it watches
ENERGY, INFLIGHT, REFRACTORY, ENZ_SITE, ENZ_LINE = range(5)
CHARGED, ARRIVING, READOUT, N_ENZ = range(4)


@njit(cache=True, nogil=True)
def workspace(ns, delays):
    """A workspace (see above) for neurons of ``ns`` ≤ 64 sites, reused from neuron to neuron."""
    dmax = 1
    for i in range(3):
        if delays[i] > dmax:
            dmax = delays[i]
    kind = np.zeros(ns, np.int8)
    vn = np.zeros(ns, np.uint64)
    nb4 = np.full((ns, 4), -1, np.int8)
    ints = np.zeros((5, ns), np.int64)
    pend = np.zeros(dmax + 1, np.uint64)
    reg = np.zeros(4, np.uint64)
    counts = np.zeros(4, np.int64)
    none = np.zeros((0, 0), np.uint64)
    watch = np.zeros(4, np.uint64)
    lines = np.zeros(2 * ns, np.int64)
    return kind, vn, nb4, ints, pend, reg, counts, none, watch, lines


@njit(cache=True, nogil=True, inline="always")
def site_entry(ctype, map_h, map_v, r, c):
    """Site (r, c)'s table entries from a genome: ``(vn, right, left, down, up)``: the word of
    its vertical neighbours of its own type (where its activation propagates) and the sites
    its MAPs pass energy to (−1 for none), in the event-driven kernel's order. (No integer
    division: one costs more than the rest of a site.)"""
    g = ctype.shape[0]
    rm = r - 1 if r > 0 else g - 1
    rp = r + 1 if r < g - 1 else 0
    cm = c - 1 if c > 0 else g - 1
    cp = c + 1 if c < g - 1 else 0
    k = ctype[r, c]
    m = ZERO
    if k != 0:
        if ctype[rm, c] == k:
            m |= _bit(rm * g + c)
        if ctype[rp, c] == k:
            m |= _bit(rp * g + c)
    right = _receiver(k, map_h[r, c], ctype[r, cp], r * g + cp)
    left = _receiver(k, map_h[r, cm], ctype[r, cm], r * g + cm)
    down = _receiver(k, map_v[r, c], ctype[rp, c], rp * g + c)
    up = _receiver(k, map_v[rm, c], ctype[rm, c], rm * g + c)
    return m, right, left, down, up


@njit(cache=True, nogil=True, inline="always")
def _receiver(k, linked, kk, nb):
    """A MAP passes energy from a site of type ``k`` to a non-empty site of another type."""
    return nb if linked and k != 0 and kk != 0 and kk != k else -1


@njit(cache=True, nogil=True, inline="always")
def site_tables(ctype, map_h, map_v, kind, vn, nb4, r, c):
    """Set site (r, c)'s entries of the tables ``kind``, ``vn`` and ``nb4`` (:func:`site_entry`)."""
    s = r * ctype.shape[0] + c
    m, right, left, down, up = site_entry(ctype, map_h, map_v, r, c)
    kind[s] = ctype[r, c]
    vn[s] = m
    nb4[s, 0] = right
    nb4[s, 1] = left
    nb4[s, 2] = down
    nb4[s, 3] = up


@njit(cache=True, nogil=True, inline="always")
def enzymes(ctype, readin, ints):
    """The readin enzymes (on non-empty sites), row-major, into ``ints``; their number."""
    g = ctype.shape[0]
    n_enz = 0
    for r in range(g):
        for c in range(g):
            if ctype[r, c] != 0 and readin[r, c] >= 0:
                ints[ENZ_SITE, n_enz] = r * g + c
                ints[ENZ_LINE, n_enz] = readin[r, c]
                n_enz += 1
    return n_enz


@njit(cache=True, nogil=True, inline="always")
def setup_neuron(ctype, map_h, map_v, readin, readout, ws):
    """Fill the static tables of ``ws`` from one neuron's genome (G, G arrays)."""
    kind, vn, nb4, ints, _, reg, _, _, _, _ = ws
    g = ctype.shape[0]
    ro = ZERO
    for r in range(g):
        for c in range(g):
            if readout[r, c]:
                ro |= _bit(r * g + c)
            site_tables(ctype, map_h, map_v, kind, vn, nb4, r, c)
    reg[READOUT] = ro
    reg[N_ENZ] = np.uint64(enzymes(ctype, readin, ints))


@njit(cache=True, nogil=True, inline="always")
def input_word(k, input_lines, ints, n_enz):
    """The readin enzymes that input point ``k`` activates, as a word."""
    l0 = input_lines[k, 0]
    l1 = input_lines[k, 1]
    l2 = input_lines[k, 2]
    w = ZERO
    for e in range(n_enz):
        ln = ints[ENZ_LINE, e]
        if ln == l0 or ln == l1 or ln == l2:
            w |= _bit(ints[ENZ_SITE, e])
    return w


# ----------------------------------------------------------------------------- state
@njit(cache=True, nogil=True, inline="always")
def reset(ws):
    """A neuron at rest: no energy, nothing refractory, pending or in flight. (Energies and
    energy in flight are zero outside the words ``reg[CHARGED]`` and ``reg[ARRIVING]``.)"""
    _, _, _, ints, pend, reg, _, _, _, _ = ws
    _clear(ints, reg)
    for i in range(ints.shape[1]):
        ints[REFRACTORY, i] = -1
    pend[:] = ZERO


@njit(cache=True, nogil=True, inline="always")
def _clear(ints, reg):
    """Zero the energies and the energy in flight (only their words' sites hold any)."""
    x = reg[CHARGED]
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        ints[ENERGY, s] = 0
    x = reg[ARRIVING]
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        ints[INFLIGHT, s] = 0
    reg[CHARGED] = ZERO
    reg[ARRIVING] = ZERO


@njit(cache=True, nogil=True, inline="always")
def same_energy(charged, energy, rec, t):
    """Whether the energies (``energy`` on the sites of the word ``charged``) equal those
    recorded after step ``t`` in ``rec``."""
    n_planes = rec.shape[0] - 1
    held = ZERO
    for b in range(n_planes):
        held |= rec[1 + b, t]
    if held != charged:
        return False
    x = charged
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        v = 0
        for b in range(n_planes):
            if (rec[1 + b, t] >> np.uint64(s)) & ONE:
                v |= 1 << b
        if v != energy[s]:
            return False
    return True


@njit(cache=True, nogil=True, inline="always")
def restore(t, ws, rec, out, delays, energies, refractory_site, refractory_neuron):
    """Put the neuron of ``ws`` (its tables set up) into the state before step ``t`` that
    the record ``rec`` and the firings ``out`` describe; return its last firing step (as far
    as it still matters). Energies come from the record after step t − 1; refractory sites,
    pending same-type activations and energy in flight from the accepted sites of the steps
    before, through this neuron's tables (which must agree with the recorded neuron's on
    those sites). A refractory step left from an earlier state is harmless if that state was
    this neuron's at an earlier step and in the record's state then (as when
    :mod:`anmrehab.anm.incremental` moves on from a step where they met): otherwise
    :func:`reset` first."""
    kind, vn, nb4, ints, pend, reg, _, _, _, _ = ws
    energy = ints[ENERGY]
    inc = ints[INFLIGHT]
    ru = ints[REFRACTORY]
    n_slots = pend.shape[0]
    _clear(ints, reg)
    for q in range(n_slots):
        pend[q] = ZERO
    if t == 0:
        return -(10**9)
    n_planes = rec.shape[0] - 1
    charged = ZERO
    for b in range(n_planes):
        x = rec[1 + b, t - 1]
        charged |= x
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            energy[s] |= 1 << b
    for u in range(max(0, t - refractory_site), t):
        x = rec[ACCEPTED, u]
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            ru[s] = u + refractory_site
    for u in range(max(0, t - (n_slots - 1)), t):
        x = rec[ACCEPTED, u]
        while x:
            s = trailing_zeros(x)
            x &= x - ONE
            later = u + delays[kind[s] - 1]
            if later >= t:
                pend[later % n_slots] |= vn[s]
    incm = ZERO
    x = rec[ACCEPTED, t - 1]
    while x:
        s = trailing_zeros(x)
        x &= x - ONE
        en = energies[kind[s] - 1]
        for q in range(4):
            nb = nb4[s, q]
            if nb >= 0:
                inc[nb] += en
                incm |= _bit(nb)
    reg[CHARGED] = charged
    reg[ARRIVING] = incm
    for u in range(t - 1, max(0, t - refractory_neuron) - 1, -1):
        if out[u]:
            return u
    return -(10**9)


# ----------------------------------------------------------------------------- following
#: Steps per block of a record's summary (the OR of a block's words, to skip quiet blocks).
BLOCK = 16
#: A copy back in its parent's state steps on to the next step where it can differ if that is
#: at most this many steps away, and is restored from the parent's record there if not.
STEP_ON = 16
#: The words of a following run's ``watch``: the sites whose processing differs from the
#: parent's, those whose acceptance can matter (``W_DYN`` and the changed readouts), those
#: whose MAPs feed a changed-type site, and the changed-type sites.
W_DYN, W_ALL, W_FEED, C_KIND = range(4)


@njit(cache=True, nogil=True, inline="always")
def held_after(rec, t):
    """The sites holding energy after step ``t`` of a record."""
    held = ZERO
    for p in range(1, rec.shape[0]):
        held |= rec[p, t]
    return held


@njit(cache=True, nogil=True, inline="always")
def _reaches(rec, t, c_kind, w_feed):
    """Whether a changed-type site holds energy at the gathering of step ``t`` ≥ 1: it held
    some after step t − 1, or a site feeding it through a MAP was accepted at t − 1."""
    if c_kind == ZERO:
        return False
    return (held_after(rec, t - 1) & c_kind) != ZERO or (rec[ACCEPTED, t - 1] & w_feed) != ZERO


@njit(cache=True, nogil=True, inline="always")
def next_matter(u, rec, summary, watch, lines, n_lines, input_lines, delta_in):
    """The first step ≥ ``u`` at which a copy following the record ``rec`` can differ from
    it, or ``rec.shape[1]`` (the window's length) if none: the record accepts a site of
    ``watch[W_ALL]``; a changed-type site (``watch[C_KIND]``) holds energy from the step
    before or receives some (a site of ``watch[W_FEED]`` was accepted the step before); or
    an input point presents one of ``lines[:n_lines]``. ``summary`` (blocks of
    :data:`BLOCK` steps: the OR of the accepted sites, of the sites holding energy) lets
    quiet blocks be skipped whole."""
    n_steps = rec.shape[1]
    w_all = watch[W_ALL]
    w_feed = watch[W_FEED]
    c_kind = watch[C_KIND]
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
    w_acc = w_all | w_feed
    t = u
    while t < best:
        if t % BLOCK == 0 and (summary[t // BLOCK, 0] & w_acc) == ZERO:
            # a whole block without a watched acceptance; it can be skipped if no
            # changed-type site holds energy in it, and none receives some at its first step
            if (summary[t // BLOCK, 1] & c_kind) == ZERO and not (
                t > 0 and _reaches(rec, t, c_kind, w_feed)
            ):
                t += BLOCK
                continue
        if rec[ACCEPTED, t] & w_all:
            return t
        if t > 0 and _reaches(rec, t, c_kind, w_feed):
            return t
        t += 1
    return best


# ----------------------------------------------------------------------------- stepping
@njit(cache=True, nogil=True)
def advance(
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
    rec,
    parent,
    parent_out,
    summary,
    watch,
    lines,
    n_lines,
):
    """Run one neuron (its tables set up in ``ws``) from step ``t`` on (docs/model.md §2,
    one step after the other), writing its firings into ``out``; returns the steps run. The
    whole step is written out here, in one loop: numba makes a call in a loop that passes
    arrays cost more than a quiet step, and an integer division more than the rest of one.

    - *Free* (``parent`` of shape (0, 0)): from rest at ``t`` = 0 to the end of the window,
      or until nothing can happen any more; quiet stretches are jumped over. With a record
      ``rec`` (1 + B, T), column u holds after step u the accepted sites and the B energy
      bit-planes (``rec`` of shape (0, 0) records nothing).
    - *Following* a parent's record ``parent`` (1 + B, T), ``summary`` and train
      ``parent_out`` (used by :mod:`anmrehab.anm.incremental`): ``out`` holds the parent's
      train, and ``t`` is the first step at which this neuron (a mutated copy) can differ.
      It is put into the parent's state before ``t`` (:func:`restore`) and stepped, writing
      ``out`` at every step, until it is back in the parent's whole state: the same
      energies, the same accepted sites over the last ``max(refractory_site, dmax)`` steps,
      none of them in ``watch[W_DYN]`` (where the two neurons' propagation or MAPs differ)
      over the last ``dmax`` steps (so the same pending and in-flight activations), and the
      same firings over the last ``refractory_neuron`` steps. Then it does what the parent
      does until the next step where it can differ (:func:`next_matter`): it steps on to
      there if that is near (:data:`STEP_ON`), or is restored there from the record.
    """
    kind, vn, nb4, ints, pend, reg, counts, _, _, _ = ws
    energy = ints[ENERGY]
    inc = ints[INFLIGHT]
    ru = ints[REFRACTORY]
    ro = reg[READOUT]
    n_enz = int(reg[N_ENZ])
    n_steps = out.shape[0]
    n_points = input_lines.shape[0]
    n_slots = pend.shape[0]
    recording = rec.shape[1] > 0
    following = parent.shape[1] > 0
    n_planes = rec.shape[0] - 1
    dmax = n_slots - 1
    w_dyn = watch[W_DYN]
    settle = max(refractory_site, dmax)
    far = 1 << 30
    ran = 0
    last_fire = -(10**9)
    charged = reg[CHARGED]
    incm = reg[ARRIVING]
    # a following run's counters (locals, not the workspace: they change every step): the
    # steps since the accepted sites last differed from the parent's, since a site of
    # w_dyn was last accepted, since the firing last differed; the first step at which
    # the copy may be back in the parent's state; whether any step's firing differed
    same_acc = far
    no_dyn = far
    same_out = far
    settled_from = t
    wrote_diff = False
    jumped = True  # (re)start: the state before step t is to be set up
    while t < n_steps:
        if jumped:
            if following:
                reg[CHARGED] = charged
                reg[ARRIVING] = incm
                last_fire = restore(
                    t, ws, parent, out, delays, energies, refractory_site, refractory_neuron
                )
                charged = reg[CHARGED]
                incm = reg[ARRIVING]
                same_acc = far  # before t the copy is in the parent's state
                no_dyn = far
                same_out = far
                settled_from = t
            slot = t % n_slots
            point = (t + delta_in - 1) // delta_in  # the next input point to present
            jumped = False
        ran += 1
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
            gathered |= input_word(point, input_lines, ints, n_enz)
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
            rec[ACCEPTED, t] = acc
            x = charged
            while x:
                s = trailing_zeros(x)
                x &= x - ONE
                e = energy[s]
                for b in range(n_planes):
                    if (e >> b) & 1:
                        rec[1 + b, t] |= _bit(s)
        if following:
            o = 1 if fire else 0
            out[t] = o
            same_acc = same_acc + 1 if acc == parent[ACCEPTED, t] else 0
            no_dyn = no_dyn + 1 if (acc & w_dyn) == ZERO else 0
            if o == parent_out[t]:
                same_out += 1
            else:
                same_out = 0
                wrote_diff = True
            if (
                t >= settled_from
                and same_acc >= settle
                and no_dyn >= dmax
                and same_out >= refractory_neuron
                and same_energy(charged, energy, parent, t)
            ):
                # back in the parent's state: on to the next step where it can differ
                nxt = next_matter(
                    t + 1, parent, summary, watch, lines, n_lines, input_lines, delta_in
                )
                if nxt >= n_steps:
                    break
                if nxt - t > STEP_ON:
                    t = nxt
                    jumped = True
                    continue
                settled_from = nxt
        else:
            if fire:
                out[t] = 1
            if charged == ZERO and incm == ZERO and _no_pending(pend):
                # nothing holds energy, is pending or in flight: the next thing that can
                # happen is the next input point that activates a readin enzyme, and the
                # steps in between do nothing, so go straight there (or stop)
                while point < n_points and input_word(point, input_lines, ints, n_enz) == ZERO:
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
    reg[CHARGED] = charged
    reg[ARRIVING] = incm
    counts[0] = 1 if wrote_diff else 0
    return ran


@njit(cache=True, nogil=True, inline="always")
def _no_pending(pend):
    for q in range(pend.shape[0]):
        if pend[q] != ZERO:
            return False
    return True


# ----------------------------------------------------------------------------- from rest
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
    recording its states into ``rec`` (1 + B, T) unless it has shape (0, 0)."""
    reset(ws)
    out[:] = 0
    if rec.shape[1] > 0:
        rec[:, :] = ZERO
    setup_neuron(ctype, map_h, map_v, readin, readout, ws)
    none = ws[7]
    advance(
        0,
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
        none,
        ws[8],
        ws[9],
        0,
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
    none = ws[7]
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
