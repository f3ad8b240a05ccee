"""One cytoskeletal neuron, the readable reference: the rules of docs/model.md §2 in plain
NumPy/Python, one step after the other. It is the specification the numba kernel of
:mod:`anmrehab.anm.cytoskeleton` is held to (a test compares their spike trains on random
genomes and inputs); it is far too slow to learn with.
"""

from __future__ import annotations

import numpy as np

__all__ = ["simulate_neuron_reference"]


def _map_neighbours(map_h: np.ndarray, map_v: np.ndarray, r: int, c: int):
    """Sites linked to (r, c) by a MAP, with wrap-around (one entry per edge)."""
    g = map_h.shape[0]
    out = []
    if map_h[r, c]:
        out.append((r, (c + 1) % g))
    if map_h[r, (c - 1) % g]:
        out.append((r, (c - 1) % g))
    if map_v[r, c]:
        out.append(((r + 1) % g, c))
    if map_v[(r - 1) % g, c]:
        out.append(((r - 1) % g, c))
    return out


def simulate_neuron_reference(
    ctype: np.ndarray,
    map_h: np.ndarray,
    map_v: np.ndarray,
    readin: np.ndarray,
    readout: np.ndarray,
    input_lines: np.ndarray,
    *,
    delta_in: int,
    n_steps: int,
    delays=(3, 2, 1),
    energies=(3, 2, 1),
    thresholds=(3, 2, 1),
    refractory_site: int = 8,
    refractory_neuron: int = 4,
) -> np.ndarray:
    """Simulate one neuron for one presentation; return its firing times (int array).

    ``ctype``, ``map_h``, ``map_v``, ``readin`` and ``readout`` are (G, G) arrays of one
    neuron's genome; ``input_lines`` is (N, 3): the line active on each axis for input point k,
    which is presented at step ``k * delta_in``.
    """
    g = ctype.shape[0]
    n_points = input_lines.shape[0]
    refractory_until = np.full((g, g), -1, dtype=np.int64)  # last step a site is refractory
    energy = np.zeros((g, g), dtype=np.int64)
    arriving = np.zeros((g, g), dtype=np.int64)  # MAP energy that lands at the next step
    scheduled: dict[int, set] = {}  # step -> same-type activations that land then
    last_fire = -(10**9)
    spikes = []
    for t in range(n_steps):
        # 1. energy decays by 1, then the energy sent through MAPs at t - 1 arrives
        energy = np.maximum(energy - 1, 0) + arriving
        arriving = np.zeros((g, g), dtype=np.int64)
        # 2. gather every activation of this step
        activations = set(scheduled.pop(t, set()))
        k_point, rem = divmod(t, delta_in)
        if rem == 0 and k_point < n_points:
            active = set(int(x) for x in input_lines[k_point])
            for r in range(g):
                for c in range(g):
                    if ctype[r, c] != 0 and readin[r, c] >= 0 and int(readin[r, c]) in active:
                        activations.add((r, c))
        for r in range(g):
            for c in range(g):
                k = ctype[r, c]
                if k != 0 and energy[r, c] >= thresholds[k - 1]:
                    activations.add((r, c))
        # 3. process them; every effect lands at t + 1 or later
        fired = False
        for r, c in sorted(activations):
            if t <= refractory_until[r, c]:
                continue  # refractory: ignored, and the energy stays
            refractory_until[r, c] = t + refractory_site
            energy[r, c] = 0
            k = int(ctype[r, c])
            if readout[r, c]:
                fired = True
            for nr in ((r - 1) % g, (r + 1) % g):  # same-type propagation along the column
                if ctype[nr, c] == k:
                    scheduled.setdefault(t + delays[k - 1], set()).add((nr, c))
            for nr, nc in _map_neighbours(map_h, map_v, r, c):  # energy through MAPs
                kk = ctype[nr, nc]
                if kk != 0 and kk != k:
                    arriving[nr, nc] += energies[k - 1]
        if fired and t - last_fire > refractory_neuron:
            spikes.append(t)
            last_fire = t
    return np.asarray(spikes, dtype=np.int64)
