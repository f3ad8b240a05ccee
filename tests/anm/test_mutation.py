"""The four mutation classes and mask mutation."""

import numpy as np
import pytest

from anmrehab.anm import ANMParams
from anmrehab.anm.genome import random_genome
from anmrehab.anm.mutation import UNIFORMS_PER_NEURON, mutate_masks, mutate_population

P = ANMParams()


def _mutate(cls, seed=0, n=64):
    rng = np.random.default_rng(seed)
    before = random_genome(P, rng, n_subnets=1)
    # one subnet of n neurons: tile the random subnet to get many trials at once
    reps = -(-n // P.neurons_per_subnet)
    for f in ("ctype", "map_h", "map_v", "readin", "readout"):
        a = getattr(before, f)
        setattr(before, f, np.ascontiguousarray(np.concatenate([a] * reps, axis=1)[:, :n]))
    after = before.copy()
    u = rng.random((1, n, UNIFORMS_PER_NEURON))
    u[..., 0] = 0.0  # mutate every neuron
    touched = np.zeros((1, n), np.bool_)
    mutate_population(*after.arrays(), np.array([cls], np.int64), u, 1.0, P.n_lines, touched)
    assert touched.all()
    return before, after


def test_class_0_toggles_exactly_one_map_edge():
    b, a = _mutate(0)
    diff = (b.map_h != a.map_h).sum(axis=(2, 3)) + (b.map_v != a.map_v).sum(axis=(2, 3))
    assert (diff == 1).all()
    for f in ("ctype", "readin", "readout"):
        assert np.array_equal(getattr(b, f), getattr(a, f))


def test_class_1_changes_one_site_type_and_never_empties_an_enzyme_site():
    b, a = _mutate(1, n=256)
    changed = (b.ctype != a.ctype).sum(axis=(2, 3))
    assert (changed == 1).all()
    enzyme = (a.readin >= 0) | a.readout
    assert not ((a.ctype == 0) & enzyme).any()
    assert ((a.ctype == 0) & (b.ctype != 0)).any()  # plain sites may be emptied
    assert np.array_equal(b.map_h, a.map_h) and np.array_equal(b.readin, a.readin)


def test_class_2_moves_or_rebinds_one_readin_enzyme():
    b, a = _mutate(2, n=256)
    assert ((a.readin >= 0).sum(axis=(2, 3)) == P.n_readin).all()  # none lost or gained
    moved = ((b.readin >= 0) != (a.readin >= 0)).sum(axis=(2, 3))
    rebound = ((b.readin >= 0) & (a.readin >= 0) & (b.readin != a.readin)).sum(axis=(2, 3))
    per_neuron = np.where(moved > 0, moved == 2, rebound == 1)
    assert per_neuron.all()
    assert (moved > 0).any() and (rebound > 0).any()  # both moves happen
    assert not ((a.readin >= 0) & (a.ctype == 0)).any()  # enzymes only on non-empty sites


def test_class_3_moves_one_readout_enzyme():
    b, a = _mutate(3)
    assert (a.readout.sum(axis=(2, 3)) == P.n_readout).all()
    assert ((b.readout != a.readout).sum(axis=(2, 3)) == 2).all()
    assert not (a.readout & (a.ctype == 0)).any()


def test_unmutated_subnets_and_neurons_stay():
    rng = np.random.default_rng(1)
    g = random_genome(P, rng, n_subnets=3)
    orig = g.copy()
    u = rng.random((3, P.neurons_per_subnet, UNIFORMS_PER_NEURON))
    touched = np.zeros((3, P.neurons_per_subnet), np.bool_)
    mutate_population(*g.arrays(), np.array([-1, 0, 2], np.int64), u, 0.2, P.n_lines, touched)
    assert g[0].equal(orig[0]) and not touched[0].any()
    untouched = ~touched[1]
    assert np.array_equal(g.map_h[1][untouched], orig.map_h[1][untouched])
    assert 0 < touched[1].sum() < P.neurons_per_subnet


@pytest.mark.parametrize("p_flip", [0.0, 1 / 32, 0.5])
def test_mask_mutation_keeps_one_copy_and_flips_at_least_one_bit(p_flip):
    rng = np.random.default_rng(2)
    best = rng.random(32) < 0.5
    masks = np.zeros((8, 32), np.bool_)
    mutate_masks(masks, best, p_flip, rng)
    assert np.array_equal(masks[0], best)
    assert ((masks[1:] != best).sum(axis=1) >= 1).all()
