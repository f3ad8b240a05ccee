"""Mutation of the cytoskeletal level, the readable reference (docs/model.md §6).

The same moves as the numba kernel :func:`anmrehab.anm.mutation.mutate_population`, written to
be read: it takes the same pre-drawn uniforms and gives the same genomes (a test holds the two
to that). Sites are counted in row-major order, and a uniform ``u`` picks item
``min(int(u · n), n − 1)`` of ``n`` (:func:`pick`).

Each neuron of a mutated copy draws 5 uniforms ``[decide, u1, u2, u3, spare]``; it is mutated
if ``decide < p_neuron``, in its copy's class:

0. **MAP**: toggle one edge; ``u2`` picks the site, ``u1 < 0.5`` its horizontal edge (to the
   right), otherwise its vertical edge (downwards).
1. **Component type**: ``u1`` picks a site, ``u2`` a different type among those allowed, in
   ascending order; a site that holds an enzyme is never emptied.
2. **Readin enzyme**: ``u1`` picks an enzyme. With ``u2 < 0.5`` it moves (``u3`` picks a
   non-empty site without a readin enzyme); otherwise it is rebound to another input line
   (``u3`` picks among the other lines).
3. **Readout enzyme**: ``u1`` picks an enzyme, ``u2`` a non-empty site without one to move it
   to.

4. **Timing** (with ``shift_steps`` = s > 0; copy j then mutates class (j + cycle) mod 5): the
   neuron's timing offset (its spike train moved that many steps as it is decoded) moves by
   ``1 + pick(u2, s)`` steps, later if ``u1 < 0.5``, earlier otherwise, and stays within
   ± ``shift_max`` (:func:`shift_offsets_reference`). Its genome is not changed.

A move that has nothing to act on (no enzyme, no free site, a single input line) does nothing.

**Masks** (the reference level, docs/model.md §6): every high-level neuron gets a copy of the
best mask; rows 1.. then flip each bit with ``p_flip``, and a row in which no bit would flip
flips one bit drawn for it (:func:`mutate_masks_reference`, twin of
:func:`anmrehab.anm.mutation.mutate_masks`, from the same draws).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "mutate_masks_reference",
    "mutate_neuron_reference",
    "mutate_population_reference",
    "pick",
    "shift_offsets_reference",
]

MAP, COMPONENT_TYPE, READIN, READOUT = range(4)


def pick(u: float, n: int) -> int:
    """The item of ``n`` that the uniform ``u`` in [0, 1) picks."""
    return min(int(u * n), n - 1)


def _toggle_map(map_h, map_v, u1, u2) -> None:
    g = map_h.shape[0]
    r, c = divmod(pick(u2, g * g), g)
    edges = map_h if u1 < 0.5 else map_v
    edges[r, c] = not edges[r, c]


def _change_type(ctype, readin, readout, u1, u2) -> None:
    g = ctype.shape[0]
    r, c = divmod(pick(u1, g * g), g)
    holds_enzyme = readin[r, c] >= 0 or readout[r, c]
    allowed = [k for k in (0, 1, 2, 3) if k != ctype[r, c] and not (k == 0 and holds_enzyme)]
    ctype[r, c] = allowed[pick(u2, len(allowed))]


def _site(flat: int, g: int) -> tuple[int, int]:
    return divmod(int(flat), g)


def _change_readin(ctype, readin, u1, u2, u3, n_lines: int) -> None:
    g = ctype.shape[0]
    enzymes = np.flatnonzero(readin >= 0)  # row-major
    if enzymes.size == 0:
        return
    src = _site(enzymes[pick(u1, enzymes.size)], g)
    if u2 < 0.5:  # move it to a non-empty site without a readin enzyme
        free = np.flatnonzero((ctype != 0) & (readin < 0))
        if free.size == 0:
            return
        dst = _site(free[pick(u3, free.size)], g)
        readin[dst], readin[src] = readin[src], -1
    elif n_lines > 1:  # rebind it to another input line
        others = [line for line in range(n_lines) if line != readin[src]]
        readin[src] = others[pick(u3, len(others))]


def _move_readout(ctype, readout, u1, u2) -> None:
    g = ctype.shape[0]
    enzymes = np.flatnonzero(readout)
    if enzymes.size == 0:
        return
    src = _site(enzymes[pick(u1, enzymes.size)], g)
    free = np.flatnonzero((ctype != 0) & ~readout)
    if free.size == 0:
        return
    dst = _site(free[pick(u2, free.size)], g)
    readout[dst], readout[src] = True, False


def mutate_neuron_reference(ctype, map_h, map_v, readin, readout, cls, u1, u2, u3, n_lines):
    """Mutate one neuron's (G, G) genome arrays in place, in class ``cls``."""
    if cls == MAP:
        _toggle_map(map_h, map_v, u1, u2)
    elif cls == COMPONENT_TYPE:
        _change_type(ctype, readin, readout, u1, u2)
    elif cls == READIN:
        _change_readin(ctype, readin, u1, u2, u3, n_lines)
    else:
        _move_readout(ctype, readout, u1, u2)


def mutate_population_reference(
    ctype, map_h, map_v, readin, readout, classes, uniforms, p_neuron, n_lines, touched
) -> None:
    """Mutate subnet s in class ``classes[s]`` (−1, or the timing class 4: leave its genome
    alone) and mark ``touched``.

    The arguments are those of :func:`anmrehab.anm.mutation.mutate_population`: the genome
    arrays (S, M, G, G), ``uniforms`` (S, M, 5) and ``touched`` (S, M) bool, all in place.
    """
    n_sub, n_neu = touched.shape
    for s in range(n_sub):
        if classes[s] < 0 or classes[s] == 4:
            continue
        for n in range(n_neu):
            decide, u1, u2, u3 = uniforms[s, n, :4]
            if decide >= p_neuron:
                continue
            touched[s, n] = True
            genome = (ctype[s, n], map_h[s, n], map_v[s, n], readin[s, n], readout[s, n])
            mutate_neuron_reference(*genome, int(classes[s]), u1, u2, u3, n_lines)


def mutate_masks_reference(masks, best, p_flip, rng) -> None:
    """Copy ``best`` into every row of ``masks``; flip bits in rows 1.. (at least one each)."""
    h, m = masks.shape
    masks[:] = best[None, :]
    flips = rng.random((h, m)) < p_flip  # the draws of anmrehab.anm.mutation.mask_draws
    forced = rng.integers(0, m, size=h)
    for i in range(1, h):
        if not flips[i].any():
            flips[i, forced[i]] = True
        masks[i] ^= flips[i]


def shift_offsets_reference(
    elite_offsets: np.ndarray,
    classes: np.ndarray,
    uniforms: np.ndarray,
    p_neuron: float,
    steps: int,
    most: int,
) -> np.ndarray:
    """Every copy's (S, M) timing offsets: the elite's, moved in the copies of the timing
    class (class 4) for each neuron with ``decide < p_neuron``."""
    n_sub = classes.shape[0]
    offsets = np.tile(np.asarray(elite_offsets, np.int64), (n_sub, 1))
    for s in range(n_sub):
        if classes[s] != 4:
            continue
        for n in range(offsets.shape[1]):
            decide, u1, u2 = uniforms[s, n, 0], uniforms[s, n, 1], uniforms[s, n, 2]
            if decide >= p_neuron:
                continue
            step = 1 + pick(u2, steps)
            moved = offsets[s, n] + (step if u1 < 0.5 else -step)
            offsets[s, n] = min(max(moved, -most), most)
    return offsets
