"""One cytoskeletal neuron: a 2-D cellular automaton on a wrap-around grid (docs/model.md §2).

Two implementations of the same rules:

- :func:`anmrehab.anm.cytoskeleton_reference.simulate_neuron_reference`, readable
  NumPy/Python, the specification;
- :func:`simulate_population` (here), a numba kernel that simulates many neurons (all
  subnets, all neurons, or only those a mutation touched) for one presentation of the input.

A test holds the two to identical spike trains on random genomes and inputs.

Rules, for a site ``s`` of type k ∈ {1 C1, 2 C2, 3 C3} activated at step t:

- ignored if ``s`` is refractory (it was activated in the last ``refractory_site`` steps);
  an ignored activation leaves the site's energy as it is;
- otherwise ``s`` becomes refractory, its energy is cleared, and:
  - if ``s`` holds a readout enzyme the neuron fires at t, unless it fired in the last
    ``refractory_neuron`` steps;
  - each vertical neighbour (r ± 1, wrapping) of the same type k is activated at t + d_k;
  - each neighbour linked by a MAP and of a different non-empty type receives energy E_k at t + 1.

Within a step: energy decays by 1 (never below 0), then the energy arriving through MAPs is
added; then all of the step's activations are gathered (scheduled same-type activations, readin
enzymes on the active input lines, sites whose energy reached their type's threshold) and
processed. Every effect of an activation lands at t + 1 or later.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

__all__ = ["rule_args", "simulate_population", "simulate_population_parallel"]


def rule_args(params) -> tuple:
    """The rule constants of :class:`ANMParams` in the order the numba kernels take them:
    ``(delta_in, delays, energies, thresholds, refractory_site, refractory_neuron)``."""
    return (
        params.delta_in,
        np.asarray(params.delays, np.int64),
        np.asarray(params.energies, np.int64),
        np.asarray(params.thresholds, np.int64),
        params.refractory_site,
        params.refractory_neuron,
    )


# ----------------------------------------------------------------------------- numba kernel
@njit(cache=True, nogil=True)
def _simulate_one(
    ctype,
    map_h,
    map_v,
    readin,
    readout,
    input_lines,
    delta_in,
    n_steps,
    delays,
    energies,
    thresholds,
    refractory_site,
    refractory_neuron,
    out,
    work,
    flags,
    pend_flag,
    pend_list,
):
    """Event-driven simulation of one neuron; writes 1 into ``out[t]`` for each firing.

    ``work``, ``flags``, ``pend_flag`` and ``pend_list`` are scratch arrays from
    :func:`_workspace`, reused from neuron to neuron (they are reset here), so that simulating
    a neuron allocates nothing."""
    g = ctype.shape[0]
    ns = g * g
    n_points = input_lines.shape[0]
    n_slots = pend_flag.shape[0]

    kind = work[0]
    enz_site = work[1]
    enz_line = work[2]
    refractory_until = work[3]
    energy = work[4]
    charged = work[5]
    incoming = work[6]
    inc_list = work[7]
    n_pend = work[8]
    acts = work[9]
    ro = flags[0]
    is_charged = flags[1]
    inc_flag = flags[2]
    for i in range(ns):
        refractory_until[i] = -1
        energy[i] = 0
        incoming[i] = 0
        is_charged[i] = False
        inc_flag[i] = False
    for q in range(n_slots):
        n_pend[q] = 0
        for i in range(ns):
            pend_flag[q, i] = False
    n_enz = 0
    for r in range(g):
        for c in range(g):
            s = r * g + c
            kind[s] = ctype[r, c]
            ro[s] = readout[r, c]
            if ctype[r, c] != 0 and readin[r, c] >= 0:
                enz_site[n_enz] = s
                enz_line[n_enz] = readin[r, c]
                n_enz += 1

    n_charged = 0
    n_inc = 0
    last_fire = -(10**9)
    last_input_step = (n_points - 1) * delta_in

    for t in range(n_steps):
        # 1. decay, then arrivals
        j = 0
        for i in range(n_charged):
            s = charged[i]
            e = energy[s] - 1
            if e > 0:
                energy[s] = e
                charged[j] = s
                j += 1
            else:
                energy[s] = 0
                is_charged[s] = False
        n_charged = j
        for i in range(n_inc):
            s = inc_list[i]
            energy[s] += incoming[s]
            incoming[s] = 0
            inc_flag[s] = False
            if not is_charged[s]:
                is_charged[s] = True
                charged[n_charged] = s
                n_charged += 1
        n_inc = 0
        # 2. gather
        n_acts = 0
        slot = t % n_slots
        for i in range(n_pend[slot]):
            s = pend_list[slot, i]
            pend_flag[slot, s] = False
            acts[n_acts] = s
            n_acts += 1
        n_pend[slot] = 0
        if t % delta_in == 0 and t // delta_in < n_points:
            k = t // delta_in
            l0 = input_lines[k, 0]
            l1 = input_lines[k, 1]
            l2 = input_lines[k, 2]
            for e in range(n_enz):
                ln = enz_line[e]
                if ln == l0 or ln == l1 or ln == l2:
                    acts[n_acts] = enz_site[e]
                    n_acts += 1
        for i in range(n_charged):
            s = charged[i]
            if energy[s] >= thresholds[kind[s] - 1]:
                acts[n_acts] = s
                n_acts += 1
        # 3. process
        fired = False
        for i in range(n_acts):
            s = acts[i]
            if t <= refractory_until[s]:
                continue
            refractory_until[s] = t + refractory_site
            energy[s] = 0
            k = kind[s]
            if ro[s]:
                fired = True
            r = s // g
            c = s - r * g
            sl = (t + delays[k - 1]) % n_slots
            up = ((r - 1) % g) * g + c
            dn = ((r + 1) % g) * g + c
            if kind[up] == k and not pend_flag[sl, up]:
                pend_flag[sl, up] = True
                pend_list[sl, n_pend[sl]] = up
                n_pend[sl] += 1
            if kind[dn] == k and not pend_flag[sl, dn]:
                pend_flag[sl, dn] = True
                pend_list[sl, n_pend[sl]] = dn
                n_pend[sl] += 1
            en = energies[k - 1]
            cl = (c - 1) % g
            ru = (r - 1) % g
            for q in range(4):
                if q == 0:
                    linked = map_h[r, c]
                    nb = r * g + (c + 1) % g
                elif q == 1:
                    linked = map_h[r, cl]
                    nb = r * g + cl
                elif q == 2:
                    linked = map_v[r, c]
                    nb = dn
                else:
                    linked = map_v[ru, c]
                    nb = up
                if linked:
                    kk = kind[nb]
                    if kk != 0 and kk != k:
                        incoming[nb] += en
                        if not inc_flag[nb]:
                            inc_flag[nb] = True
                            inc_list[n_inc] = nb
                            n_inc += 1
        if fired and t - last_fire > refractory_neuron:
            out[t] = 1
            last_fire = t
        # nothing left to happen: stop early
        if t >= last_input_step and n_charged == 0 and n_inc == 0:
            quiet = True
            for q in range(n_slots):
                if n_pend[q] > 0:
                    quiet = False
            if quiet:
                break


@njit(cache=True, nogil=True)
def _workspace(g, delays):
    """Scratch arrays for :func:`_simulate_one` on a ``g`` × ``g`` grid: ten int64 rows of
    3·g² + 8 (lists and per-site values), three bool rows (per-site flags), and the pending
    activations' flags and lists, one row per delay slot."""
    ns = g * g
    dmax = 1
    for i in range(3):
        if delays[i] > dmax:
            dmax = delays[i]
    work = np.empty((10, 3 * ns + 8), np.int64)
    flags = np.zeros((3, ns), np.bool_)
    pend_flag = np.zeros((dmax + 1, ns), np.bool_)
    pend_list = np.empty((dmax + 1, ns), np.int64)
    return work, flags, pend_flag, pend_list


@njit(cache=True, nogil=True)
def _simulate_neuron(
    ctype,
    map_h,
    map_v,
    readin,
    readout,
    s,
    n,
    input_lines,
    delta_in,
    delays,
    energies,
    thresholds,
    refractory_site,
    refractory_neuron,
    raster,
    work,
    flags,
    pend_flag,
    pend_list,
):
    """Simulate neuron ``n`` of subnet ``s`` into a cleared ``raster[s, n]``."""
    raster[s, n, :] = 0
    _simulate_one(
        ctype[s, n],
        map_h[s, n],
        map_v[s, n],
        readin[s, n],
        readout[s, n],
        input_lines,
        delta_in,
        raster.shape[2],
        delays,
        energies,
        thresholds,
        refractory_site,
        refractory_neuron,
        raster[s, n],
        work,
        flags,
        pend_flag,
        pend_list,
    )


@njit(cache=True, nogil=True)
def simulate_population(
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
    """Simulate every neuron ``(s, n)`` with ``which[s, n]`` true; overwrite ``raster[s, n]``.

    Genome arrays are (S, M, G, G); ``raster`` is (S, M, T) uint8 with T the window length.
    Returns the number of neurons simulated.
    """
    n_sub, n_neu = which.shape
    work, flags, pend_flag, pend_list = _workspace(ctype.shape[2], delays)
    count = 0
    for s in range(n_sub):
        for n in range(n_neu):
            if which[s, n]:
                _simulate_neuron(
                    ctype,
                    map_h,
                    map_v,
                    readin,
                    readout,
                    s,
                    n,
                    input_lines,
                    delta_in,
                    delays,
                    energies,
                    thresholds,
                    refractory_site,
                    refractory_neuron,
                    raster,
                    work,
                    flags,
                    pend_flag,
                    pend_list,
                )
                count += 1
    return count


@njit(cache=True, nogil=True, parallel=True)
def simulate_population_parallel(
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
    """As :func:`simulate_population`, with neurons spread over threads (same results)."""
    n_sub, n_neu = which.shape
    for i in prange(n_sub * n_neu):
        s = i // n_neu
        n = i - s * n_neu
        if which[s, n]:
            work, flags, pend_flag, pend_list = _workspace(ctype.shape[2], delays)
            _simulate_neuron(
                ctype,
                map_h,
                map_v,
                readin,
                readout,
                s,
                n,
                input_lines,
                delta_in,
                delays,
                energies,
                thresholds,
                refractory_site,
                refractory_neuron,
                raster,
                work,
                flags,
                pend_flag,
                pend_list,
            )
    return int(which.sum())
