"""The mutation classes of the cytoskeletal level, and mask mutation (docs/model.md §6).

Classes (copy j of the elite mutates class ``(j + cycle) mod 4``, or ``mod 5`` with the timing
class on):

0. MAP: toggle one edge (horizontal or vertical, equal odds).
1. Component type: set one site to a different type; a site holding an enzyme is never emptied.
2. Readin: move one enzyme to another non-empty site without one, or rebind it to another
   input line (equal odds).
3. Readout: move one enzyme to another non-empty site without one.
4. Timing (``ANMParams.shift_steps`` > 0): move one neuron's spike train by ±1..s steps as it
   is decoded (:func:`shift_offsets`); the genome and the automaton are untouched.

Randomness comes in as pre-drawn uniforms (a fixed number per neuron and cycle), so the kernel
is deterministic and the generator's consumption does not depend on what was mutated.
:mod:`anmrehab.anm.mutation_reference` is its readable twin (which uniform decides what), and
a test holds the two to the same genomes from the same uniforms.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "N_CLASSES",
    "TIMING",
    "UNIFORMS_PER_NEURON",
    "apply_mask_flips",
    "breed",
    "mask_draws",
    "mutate_masks",
    "mutate_offspring",
    "mutate_population",
    "n_classes",
    "shift_offsets",
]

N_CLASSES = 4  # the genome's classes
TIMING = 4  # the fifth class, with ``shift_steps`` > 0
CLASS_NAMES = ("MAP", "component type", "readin enzyme", "readout enzyme", "timing")
UNIFORMS_PER_NEURON = 5  # [decide, a, b, c, spare]


@njit(cache=True, nogil=True, inline="always")
def _pick(u, n):
    i = int(u * n)
    return n - 1 if i >= n else i


#: What a mutation changed (:func:`_mutate_neuron`'s first result).
NOTHING, MAP_H, MAP_V, TYPE, READIN, READOUT = -1, 0, 1, 2, 3, 4


@njit(cache=True, nogil=True, inline="always")
def _mutate_neuron(ctype, map_h, map_v, readin, readout, cls, u1, u2, u3, n_lines):
    """Mutate one neuron in class ``cls``; return what changed, ``(what, site, site)``:
    a MAP edge's site (``MAP_H``: to its right, ``MAP_V``: below it), a site's type, or a
    readin or readout enzyme (the site it left and the site it reached; −1 for none)."""
    g = ctype.shape[0]
    ns = g * g
    if cls == 0:  # MAP: toggle one edge
        s = _pick(u2, ns)
        r, c = s // g, s % g
        if u1 < 0.5:
            map_h[r, c] = not map_h[r, c]
            return MAP_H, s, -1
        map_v[r, c] = not map_v[r, c]
        return MAP_V, s, -1
    elif cls == 1:  # component type: a different type; enzyme sites are never emptied
        s = _pick(u1, ns)
        r, c = s // g, s % g
        cur = ctype[r, c]
        has_enzyme = readin[r, c] >= 0 or readout[r, c]
        lo = 1 if has_enzyme else 0
        n_opt = 3 - lo  # the types in [lo, 3] other than cur
        k = _pick(u2, n_opt) + lo
        if k >= cur:
            k += 1
        ctype[r, c] = k
        return TYPE, s, -1
    elif cls == 2:  # readin: move or rebind one enzyme
        ct, ri = ctype.reshape(ns), readin.reshape(ns)  # flat views of the grid
        n_enz = 0
        for s in range(ns):
            if ri[s] >= 0:
                n_enz += 1
        if n_enz == 0:
            return NOTHING, -1, -1
        e = _pick(u1, n_enz)
        src = -1
        for s in range(ns):
            if ri[s] >= 0:
                if e == 0:
                    src = s
                    break
                e -= 1
        if u2 < 0.5:  # move to another non-empty site without a readin enzyme
            n_c = 0
            for s in range(ns):
                if ct[s] != 0 and ri[s] < 0:
                    n_c += 1
            if n_c == 0:
                return NOTHING, -1, -1
            k = _pick(u3, n_c)
            for s in range(ns):
                if ct[s] != 0 and ri[s] < 0:
                    if k == 0:
                        ri[s] = ri[src]
                        ri[src] = -1
                        return READIN, src, s
                    k -= 1
        elif n_lines > 1:  # rebind to another input line
            cur = ri[src]
            nl = _pick(u3, n_lines - 1)
            if nl >= cur:
                nl += 1
            ri[src] = nl
            return READIN, src, -1
        return NOTHING, -1, -1
    else:  # readout: move one enzyme
        ct, ro = ctype.reshape(ns), readout.reshape(ns)  # flat views of the grid
        n_enz = 0
        for s in range(ns):
            if ro[s]:
                n_enz += 1
        if n_enz == 0:
            return NOTHING, -1, -1
        e = _pick(u1, n_enz)
        src = -1
        for s in range(ns):
            if ro[s]:
                if e == 0:
                    src = s
                    break
                e -= 1
        n_c = 0
        for s in range(ns):
            if ct[s] != 0 and not ro[s]:
                n_c += 1
        if n_c == 0:
            return NOTHING, -1, -1
        k = _pick(u2, n_c)
        for s in range(ns):
            if ct[s] != 0 and not ro[s]:
                if k == 0:
                    ro[s] = True
                    ro[src] = False
                    return READOUT, src, s
                k -= 1
        return NOTHING, -1, -1


@njit(cache=True, nogil=True, inline="always")
def _site_word(s, g):
    return np.uint64(1) << np.uint64(s) if 0 <= s < 64 and g * g <= 64 else np.uint64(0)


@njit(cache=True, nogil=True)
def mutate_offspring(
    ctype, map_h, map_v, readin, readout, classes, uniforms, p_neuron, n_lines, touched, changed
):
    """Mutate subnet s in class ``classes[s]`` (−1, or the timing class: leave its genome
    alone); mark ``touched``.

    ``uniforms`` is (S, M, UNIFORMS_PER_NEURON); each neuron is mutated with ``p_neuron``.
    ``changed`` (S, M, 4) uint64, unless it has no rows, receives for grids of at most 64
    sites the words of the sites whose type, MAP edges (both ends), readout or readin enzyme
    the mutation changed (:func:`anmrehab.anm.incremental.changed_sites` finds the same from
    the two genomes; a test holds them equal).
    """
    n_sub, n_neu = touched.shape
    report = changed.shape[0] > 0
    g = ctype.shape[2]
    for s in range(n_sub):
        cls = classes[s]
        if cls < 0 or cls >= N_CLASSES:
            continue
        for n in range(n_neu):
            u = uniforms[s, n]
            if u[0] >= p_neuron:
                continue
            touched[s, n] = True
            what, a, b = _mutate_neuron(
                ctype[s, n],
                map_h[s, n],
                map_v[s, n],
                readin[s, n],
                readout[s, n],
                cls,
                u[1],
                u[2],
                u[3],
                n_lines,
            )
            if not report:
                continue
            w = changed[s, n]
            for i in range(4):
                w[i] = 0
            if what == MAP_H or what == MAP_V:
                r, c = a // g, a % g
                other = r * g + (c + 1) % g if what == MAP_H else ((r + 1) % g) * g + c
                w[1] = _site_word(a, g) | _site_word(other, g)
            elif what == TYPE:
                w[0] = _site_word(a, g)
            elif what == READOUT:
                w[2] = _site_word(a, g) | _site_word(b, g)
            elif what == READIN:
                w[3] = _site_word(a, g) | _site_word(b, g)


@njit(cache=True, nogil=True)
def mutate_population(
    ctype, map_h, map_v, readin, readout, classes, uniforms, p_neuron, n_lines, touched
):
    """:func:`mutate_offspring` without the report of the changed sites."""
    mutate_offspring(
        ctype,
        map_h,
        map_v,
        readin,
        readout,
        classes,
        uniforms,
        p_neuron,
        n_lines,
        touched,
        np.zeros((0, 0, 4), np.uint64),
    )


@njit(cache=True, nogil=True)
def _copy_rows(dst, src, stale):
    """``dst[s, n] = src[n]`` where ``stale[s, n]``, on flat rows of sites (numba's copy
    of a small sub-array is slower than this loop)."""
    n_sub, n_neu = stale.shape
    ns = dst.shape[2] * dst.shape[3]
    d = dst.reshape(n_sub * n_neu, ns)
    e = src.reshape(n_neu, ns)
    for s in range(n_sub):
        for n in range(n_neu):
            if stale[s, n]:
                row = s * n_neu + n
                for i in range(ns):
                    d[row, i] = e[n, i]


@njit(cache=True, nogil=True)
def breed(
    ctype,
    map_h,
    map_v,
    readin,
    readout,
    e_ctype,
    e_map_h,
    e_map_v,
    e_readin,
    e_readout,
    stale,
    classes,
    uniforms,
    p_neuron,
    n_lines,
    touched,
    changed,
):
    """A cycle's copies: every subnet a copy of the elite (arrays ``e_*``, (M, G, G)),
    then mutated as by :func:`mutate_offspring`. Only the neurons with ``stale[s, n]`` are
    copied: the others must equal the elite's already (the same result as copying all)."""
    _copy_rows(ctype, e_ctype, stale)
    _copy_rows(map_h, e_map_h, stale)
    _copy_rows(map_v, e_map_v, stale)
    _copy_rows(readin, e_readin, stale)
    _copy_rows(readout, e_readout, stale)
    mutate_offspring(
        ctype,
        map_h,
        map_v,
        readin,
        readout,
        classes,
        uniforms,
        p_neuron,
        n_lines,
        touched,
        changed,
    )


def n_classes(shift_steps: int) -> int:
    """How many classes the copies cycle through: 4, or 5 with the timing class."""
    return N_CLASSES + 1 if shift_steps > 0 else N_CLASSES


@njit(cache=True, nogil=True)
def shift_offsets(offsets, elite_offsets, classes, uniforms, p_neuron, steps, most):
    """The timing class: every subnet's offsets (S, M) a copy of the elite's (M,), then in
    each copy s of class :data:`TIMING` each neuron n with ``uniforms[s, n, 0] < p_neuron``
    moves by 1 + ⌊u2 · steps⌋ steps (u2 = ``uniforms[s, n, 2]``, at most ``steps``), later if
    u1 = ``uniforms[s, n, 1]`` < 0.5, earlier otherwise; offsets stay within ± ``most``.
    The same uniforms as the genome's classes, which a timing copy does not use."""
    n_sub, n_neu = offsets.shape
    for s in range(n_sub):
        for n in range(n_neu):
            offsets[s, n] = elite_offsets[n]
        if classes[s] != TIMING:
            continue
        for n in range(n_neu):
            u = uniforms[s, n]
            if u[0] >= p_neuron:
                continue
            step = int(u[2] * steps)
            if step > steps - 1:
                step = steps - 1
            step += 1
            off = offsets[s, n] + (step if u[1] < 0.5 else -step)
            if off > most:
                off = most
            elif off < -most:
                off = -most
            offsets[s, n] = off


def mask_draws(h: int, m: int, p_flip: float, rng: np.random.Generator):
    """The random numbers one mask mutation draws: each bit of the ``h`` × ``m`` masks flips
    with ``p_flip``, and one bit per row (``forced``) flips if none of the row's would."""
    flips = rng.random((h, m)) < p_flip
    forced = rng.integers(0, m, size=h)
    return flips, forced


@njit(cache=True, nogil=True)
def apply_mask_flips(masks, best, flips, forced):
    """Copy ``best`` into every row of ``masks`` and flip rows 1.. by ``flips`` (at least
    ``forced`` in a row with no flip); the kernel of :func:`mutate_masks`."""
    h, m = masks.shape
    for i in range(h):
        for j in range(m):
            masks[i, j] = best[j]
    for i in range(1, h):
        some = False
        for j in range(m):
            some |= flips[i, j]
        if not some:
            flips[i, forced[i]] = True
        for j in range(m):
            masks[i, j] ^= flips[i, j]


def mutate_masks(
    masks: np.ndarray, best: np.ndarray, p_flip: float, rng: np.random.Generator
) -> None:
    """Copy ``best`` into every row of ``masks``; flip bits in rows 1.. (at least one each).

    Row 0 stays an unmutated copy of the best mask, so the best is never lost. The draws are
    :func:`mask_draws`'; :func:`anmrehab.anm.mutation_reference.mutate_masks_reference` is
    the readable twin.
    """
    h, m = masks.shape
    flips, forced = mask_draws(h, m, p_flip, rng)
    apply_mask_flips(masks, best, flips, forced)
