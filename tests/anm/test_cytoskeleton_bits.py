"""The word-set automaton kernel against the event-driven kernel and the readable reference,
on thousands of random neurons under many rule settings, and its recorded states."""

import numpy as np
import pytest

from anmrehab.anm import ANMParams
from anmrehab.anm.cytoskeleton import rule_args, simulate_population
from anmrehab.anm.cytoskeleton_bits import (
    BLOCK,
    W_ALL,
    W_DYN,
    advance,
    energy_bound,
    energy_planes,
    fits,
    reset,
    setup_neuron,
    simulate_neuron,
    simulate_population_bits,
    workspace,
)
from anmrehab.anm.cytoskeleton_reference import simulate_neuron_reference
from anmrehab.anm.encoding import encode_input
from anmrehab.anm.genome import Genome, random_genome
from anmrehab.anm.incremental import summarise

#: Rule settings the kernels are compared under (other grid sizes, refractory periods,
#: delays, energies and thresholds, sparse and dense MAPs, many empty sites).
SETTINGS = {
    "defaults": ANMParams(),
    "grid5-variant": ANMParams(
        grid=5,
        delays=(2, 3, 1),
        energies=(2, 2, 1),
        thresholds=(2, 2, 1),
        refractory_site=3,
        refractory_neuron=1,
        delta_in=2,
        p_map=0.5,
        tail_steps=8,
    ),
    "grid2": ANMParams(grid=2, n_readin=2, n_readout=1, p_map=0.9),
    "grid7-unit-delays": ANMParams(grid=7, delays=(1, 1, 1), p_map=0.4),
    "no-refractory": ANMParams(refractory_site=0, refractory_neuron=0, p_map=0.7),
    "long-refractory": ANMParams(refractory_site=20, refractory_neuron=9, p_map=0.5),
    "delays-thresholds": ANMParams(
        delays=(1, 4, 2), energies=(1, 3, 2), thresholds=(2, 3, 1), delta_in=3
    ),
    "zero-energy-dense": ANMParams(energies=(0, 2, 0), p_map=0.6, p_empty=0.3),
    "strong-energy": ANMParams(energies=(5, 4, 3), thresholds=(6, 1, 2), p_map=0.8),
}


def _inputs(rng, params, n=None):
    n = int(rng.integers(5, 60)) if n is None else n
    pts = np.cumsum(rng.normal(size=(n, 3)), axis=0)
    return encode_input(pts, np.stack([pts.min(0) - 0.5, pts.max(0) + 0.5]), params.levels)


def _both(genome, lines, params):
    s, m = genome.ctype.shape[:2]
    shape = (s, m, params.window(lines.shape[0]))
    a, b = np.zeros(shape, np.uint8), np.full(shape, 7, np.uint8)
    which = np.ones((s, m), np.bool_)
    simulate_population(*genome.arrays(), which, lines, *rule_args(params), a)
    simulate_population_bits(*genome.arrays(), which, lines, *rule_args(params), b)
    return a, b


@pytest.mark.parametrize("name", sorted(SETTINGS))
def test_word_kernel_matches_the_event_driven_kernel(name):
    params = SETTINGS[name]
    assert fits(params)
    rng = np.random.default_rng(sorted(SETTINGS).index(name))
    n_neurons = n_firing = 0
    for _ in range(6):
        genome = random_genome(params, rng, n_subnets=8)
        a, b = _both(genome, _inputs(rng, params), params)
        assert np.array_equal(a, b)
        n_neurons += a.shape[0] * a.shape[1]
        n_firing += int(a.any(axis=2).sum())
    assert n_neurons >= 1500
    assert 0 < n_firing < n_neurons  # firing and silent neurons alike


@pytest.mark.parametrize("name", ["defaults", "grid5-variant", "no-refractory", "grid2"])
def test_word_kernel_matches_the_reference(name):
    params = SETTINGS[name]
    rng = np.random.default_rng(7)
    genome = random_genome(params, rng, n_subnets=2)
    lines = _inputs(rng, params, n=20)
    _, b = _both(genome, lines, params)
    for s in range(2):
        for n in range(genome.ctype.shape[1]):
            ref = simulate_neuron_reference(
                *(a[s, n] for a in genome.arrays()),
                lines,
                delta_in=params.delta_in,
                n_steps=params.window(lines.shape[0]),
                delays=params.delays,
                energies=params.energies,
                thresholds=params.thresholds,
                refractory_site=params.refractory_site,
                refractory_neuron=params.refractory_neuron,
            )
            assert np.array_equal(ref, np.flatnonzero(b[s, n])), (s, n)


def test_empty_and_unwired_grids_never_fire():
    params = ANMParams()
    lines = np.array([[0, 8, 16]] * 10, np.int64)
    empty = Genome.empty((1, 3), params.grid)
    empty.readout[0, 1, 0, 0] = True  # a readout on an empty site
    empty.readin[0, 2, 0, 0] = 0  # a readin enzyme on an empty site
    a, b = _both(empty, lines, params)
    assert not a.any() and not b.any()


def test_the_energy_bound_holds_under_strong_rules():
    # energies up to the bound are recorded in energy_planes(params) bit-planes: a planes
    # word beyond them would mean a lost bit
    for name in ("strong-energy", "no-refractory", "long-refractory", "defaults"):
        params = SETTINGS[name]
        rng = np.random.default_rng(3)
        genome = random_genome(params, rng, n_subnets=1)
        lines = _inputs(rng, params, n=40)
        steps = params.window(lines.shape[0])
        b = energy_planes(params)
        assert 2**b > energy_bound(params)
        ws = workspace(params.grid**2, np.asarray(params.delays))
        for n in range(genome.ctype.shape[1]):
            out = np.zeros(steps, np.uint8)
            rec = np.zeros((1 + b + 2, steps), np.uint64)  # two spare planes must stay empty
            simulate_neuron(
                *(x[0, n] for x in genome.arrays()), lines, *rule_args(params), out, rec, ws
            )
            assert not rec[1 + b :].any(), (name, n)


@pytest.mark.parametrize("name", ["defaults", "no-refractory", "delays-thresholds", "grid2"])
def test_a_recorded_state_restores_the_rest_of_the_train(name):
    # from the state recorded before any step t, a copy that follows the record and watches
    # every site (so it never counts as back in the recorded state) runs on as from rest
    params = SETTINGS[name]
    rules = rule_args(params)
    rng = np.random.default_rng(11)
    genome = random_genome(params, rng, n_subnets=1)
    lines = _inputs(rng, params, n=25)
    steps = params.window(lines.shape[0])
    ws = workspace(params.grid**2, np.asarray(params.delays))
    checked = 0
    for n in range(8):
        arrays = [x[0, n] for x in genome.arrays()]
        full = np.zeros(steps, np.uint8)
        rec = np.zeros((1 + energy_planes(params), steps), np.uint64)
        simulate_neuron(*arrays, lines, *rules, full, rec, ws)
        summary = np.zeros(((steps + BLOCK - 1) // BLOCK, 2), np.uint64)
        summarise(rec, summary)
        for t in range(0, steps, 5):
            reset(ws)
            setup_neuron(*arrays, ws)
            out = full.copy()
            out[t:] = 0
            watch = ws[8]
            watch[:] = 0
            watch[W_DYN] = watch[W_ALL] = ~np.uint64(0)
            advance(t, ws, lines, *rules, out, ws[7], rec, full, summary, watch, ws[9], 0)
            assert np.array_equal(out, full), (n, t)
            checked += 1
    assert checked > 100
