"""The four mutation classes and mask mutation."""

import numpy as np
import pytest

from anmrehab.anm import ANMParams
from anmrehab.anm.genome import random_genome
from anmrehab.anm.mutation import (
    N_CLASSES,
    UNIFORMS_PER_NEURON,
    mutate_masks,
    mutate_population,
)
from anmrehab.anm.mutation_reference import (
    mutate_masks_reference,
    mutate_neuron_reference,
    mutate_population_reference,
    pick,
)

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


@pytest.mark.parametrize("shape", [(8, 32), (3, 5), (2, 1), (16, 64)])
def test_mask_mutation_kernel_matches_its_reference(shape):
    for seed in range(40):
        rng = np.random.default_rng(seed)
        best = rng.random(shape[1]) < 0.5
        p_flip = (0.0, 1 / 32, 0.3)[seed % 3]
        fast, slow = np.zeros(shape, np.bool_), np.ones(shape, np.bool_)
        r1, r2 = np.random.default_rng(100 + seed), np.random.default_rng(100 + seed)
        for _ in range(3):  # each from the last
            mutate_masks(fast, best, p_flip, r1)
            mutate_masks_reference(slow, best, p_flip, r2)
            assert np.array_equal(fast, slow)
            best = fast[-1].copy()
        assert r1.bit_generator.state == r2.bit_generator.state  # the same draws


# ----------------------------------------------------------------------------- the twin
def _parity_cycles(params, seed, cycles, n_lines):
    """Mutate one population with the kernel and a copy with the reference, cycle after
    cycle (each starting from the last), with the same classes and uniforms."""
    rng = np.random.default_rng(seed)
    kernel = random_genome(params, rng)
    kernel.readin[kernel.readin >= n_lines] = 0  # every enzyme on one of the n_lines
    twin = kernel.copy()
    s, m = kernel.ctype.shape[:2]
    for cycle in range(cycles):
        classes = np.array([-1] + [(j + cycle) % N_CLASSES for j in range(1, s)], np.int64)
        u = rng.random((s, m, UNIFORMS_PER_NEURON))
        t_kernel, t_twin = np.zeros((s, m), np.bool_), np.zeros((s, m), np.bool_)
        p = params.p_neuron_mutation
        mutate_population(*kernel.arrays(), classes, u, p, n_lines, t_kernel)
        mutate_population_reference(*twin.arrays(), classes, u, p, n_lines, t_twin)
        assert np.array_equal(t_kernel, t_twin), cycle
        assert kernel.equal(twin), cycle
    return kernel


@pytest.mark.parametrize(
    ("params", "n_lines"),
    [
        (ANMParams(n_subnets=8, neurons_per_subnet=6, p_neuron_mutation=0.9), 24),
        (
            ANMParams(
                n_subnets=5,
                neurons_per_subnet=4,
                grid=3,
                n_readin=2,
                n_readout=2,
                p_empty=0.5,
                p_neuron_mutation=1.0,
            ),
            1,
        ),
        (
            ANMParams(
                n_subnets=4,
                neurons_per_subnet=4,
                grid=2,
                n_readin=1,
                n_readout=1,
                p_empty=0.3,
                p_neuron_mutation=1.0,
                levels=1,
            ),
            3,
        ),
    ],
    ids=["default-sized", "one-input-line", "crowded-2x2"],
)
def test_reference_twin_gives_the_kernels_genomes(params, n_lines):
    """Same uniforms in, same genomes out, over many cycles of every class (the crowded
    grids reach the moves that find no free site, the single line the rebind that cannot)."""
    for seed in range(3):
        end = _parity_cycles(params, seed, cycles=40, n_lines=n_lines)
        assert not ((end.ctype == 0) & ((end.readin >= 0) | end.readout)).any()


def test_twin_picks_by_row_major_order_and_the_uniform():
    """By hand: a 2 × 2 neuron, readout enzymes at sites 0 and 3 (row-major), sites 1 and 2
    free. Class 3 with u1 = 0.6 picks enzyme int(0.6 · 2) = 1 (site 3), u2 = 0.2 picks free
    site int(0.2 · 2) = 0 (site 1): the enzyme moves from (1, 1) to (0, 1)."""
    ctype = np.array([[1, 2], [3, 1]], np.int8)
    readout = np.array([[True, False], [False, True]])
    readin = np.full((2, 2), -1, np.int16)
    maps = np.zeros((2, 2), np.bool_), np.zeros((2, 2), np.bool_)
    mutate_neuron_reference(ctype, *maps, readin, readout, 3, 0.6, 0.2, 0.0, 24)
    assert readout.tolist() == [[True, True], [False, False]]
    assert pick(0.999999, 3) == 2 and pick(0.0, 3) == 0 and pick(1.0, 3) == 2
