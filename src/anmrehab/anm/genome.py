"""Genomes of cytoskeletal neurons, stored as arrays over (subnet, neuron, row, column).

One neuron's genome (docs/model.md §2):

- ``ctype[r, c]`` in {0 empty, 1 C1, 2 C2, 3 C3};
- ``map_h[r, c]``: a MAP between (r, c) and (r, c+1 mod G);
- ``map_v[r, c]``: a MAP between (r, c) and (r+1 mod G, c);
- ``readin[r, c]``: −1 for none, else the input line the readin enzyme listens to;
- ``readout[r, c]``: a readout enzyme.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from anmrehab.anm.params import ANMParams

__all__ = ["Genome", "random_genome", "random_neuron"]

FIELDS = ("ctype", "map_h", "map_v", "readin", "readout")


@dataclass
class Genome:
    """Genome arrays of a population, shape (S, M, G, G) each (or (M, G, G) for one subnet)."""

    ctype: np.ndarray
    map_h: np.ndarray
    map_v: np.ndarray
    readin: np.ndarray
    readout: np.ndarray

    def arrays(self) -> tuple[np.ndarray, ...]:
        return tuple(getattr(self, f) for f in FIELDS)

    def copy(self) -> Genome:
        return Genome(*(a.copy() for a in self.arrays()))

    def __getitem__(self, idx) -> Genome:
        return Genome(*(a[idx] for a in self.arrays()))

    def __setitem__(self, idx, other: Genome) -> None:
        for f in FIELDS:
            getattr(self, f)[idx] = getattr(other, f)

    def equal(self, other: Genome) -> bool:
        return all(np.array_equal(a, b) for a, b in zip(self.arrays(), other.arrays()))

    @staticmethod
    def empty(shape: tuple[int, ...], grid: int) -> Genome:
        full = (*shape, grid, grid)
        return Genome(
            ctype=np.zeros(full, np.int8),
            map_h=np.zeros(full, np.bool_),
            map_v=np.zeros(full, np.bool_),
            readin=np.full(full, -1, np.int16),
            readout=np.zeros(full, np.bool_),
        )


def random_neuron(params: ANMParams, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """One random neuron (docs/model.md §3)."""
    g = params.grid
    need = max(params.n_readin, params.n_readout)
    while True:
        ctype = rng.integers(1, 4, size=(g, g)).astype(np.int8)
        ctype[rng.random((g, g)) < params.p_empty] = 0
        nonempty = np.flatnonzero(ctype.ravel())
        if nonempty.size >= need:
            break
    map_h = rng.random((g, g)) < params.p_map
    map_v = rng.random((g, g)) < params.p_map
    readin = np.full(g * g, -1, np.int16)
    sites = rng.choice(nonempty, size=params.n_readin, replace=False)
    readin[sites] = rng.integers(0, params.n_lines, size=params.n_readin)
    readout = np.zeros(g * g, np.bool_)
    readout[rng.choice(nonempty, size=params.n_readout, replace=False)] = True
    return ctype, map_h, map_v, readin.reshape(g, g), readout.reshape(g, g)


def random_genome(
    params: ANMParams,
    rng: np.random.Generator,
    n_subnets: int | None = None,
) -> Genome:
    """A random population: ``n_subnets`` (default ``params.n_subnets``) × neurons per subnet."""
    s = params.n_subnets if n_subnets is None else n_subnets
    m = params.neurons_per_subnet
    gen = Genome.empty((s, m), params.grid)
    for i in range(s):
        for j in range(m):
            for f, a in zip(FIELDS, random_neuron(params, rng)):
                getattr(gen, f)[i, j] = a
    return gen
