"""The cellular automaton: the numba kernel against the reference, and the rules by hand."""

import numpy as np
import pytest

from anmrehab.anm import ANMParams
from anmrehab.anm.cytoskeleton import (
    rule_args,
    simulate_population,
    simulate_population_parallel,
)
from anmrehab.anm.cytoskeleton_reference import simulate_neuron_reference
from anmrehab.anm.encoding import encode_input
from anmrehab.anm.genome import Genome, random_genome


def _run_fast(genome, lines, p, parallel=False):
    s, m = genome.ctype.shape[:2]
    raster = np.zeros((s, m, p.window(lines.shape[0])), np.uint8)
    fn = simulate_population_parallel if parallel else simulate_population
    fn(*genome.arrays(), np.ones((s, m), np.bool_), lines, *rule_args(p), raster)
    return raster


def _run_ref(genome, s, n, lines, p):
    return simulate_neuron_reference(
        *(a[s, n] for a in genome.arrays()),
        lines,
        delta_in=p.delta_in,
        n_steps=p.window(lines.shape[0]),
        delays=p.delays,
        energies=p.energies,
        thresholds=p.thresholds,
        refractory_site=p.refractory_site,
        refractory_neuron=p.refractory_neuron,
    )


@pytest.mark.parametrize(
    "params",
    [
        ANMParams(),
        ANMParams(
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
    ],
    ids=["defaults", "variant"],
)
def test_kernel_matches_reference_on_random_genomes(params):
    rng = np.random.default_rng(1234)
    n_genomes = 0
    n_firing = 0
    for trial in range(4):
        genome = random_genome(params, rng, n_subnets=1)
        n = int(rng.integers(5, 40))
        pts = np.cumsum(rng.normal(size=(n, 3)), axis=0)
        lines = encode_input(pts, np.stack([pts.min(0) - 0.5, pts.max(0) + 0.5]), params.levels)
        fast = _run_fast(genome, lines, params, parallel=trial % 2 == 1)
        for j in range(genome.ctype.shape[1]):
            ref = _run_ref(genome, 0, j, lines, params)
            assert np.array_equal(ref, np.flatnonzero(fast[0, j])), (trial, j)
            n_genomes += 1
            n_firing += ref.size > 0
    assert n_genomes >= 100
    assert 0 < n_firing < n_genomes  # the comparison covers firing and silent neurons


# --------------------------------------------------------------------------- hand-made grids
G = 8
P = ANMParams(delta_in=4, tail_steps=40)


def blank():
    return Genome.empty((1, 1), G)


def fire_times(g, lines, params=P):
    raster = _run_fast(g, lines, params)
    ref = _run_ref(g, 0, 0, lines, params)
    fast = np.flatnonzero(raster[0, 0])
    assert np.array_equal(ref, fast)
    return fast.tolist()


def one_point(line=0):
    # one input point whose three lines are (line, 8, 16); only `line` is bound below
    return np.array([[line, 8, 16]], np.int64)


@pytest.mark.parametrize("kind,delay", [(1, 3), (2, 2), (3, 1)])
def test_same_type_propagation_delay(kind, delay):
    g = blank()
    g.ctype[0, 0, :4, 0] = kind  # a fibre down column 0, rows 0..3
    g.readin[0, 0, 0, 0] = 0
    g.readout[0, 0, 3, 0] = True
    assert fire_times(g, one_point()) == [3 * delay]


def test_propagation_stops_at_other_type_and_wraps_around():
    g = blank()
    g.ctype[0, 0, :, 0] = 3
    g.ctype[0, 0, 2, 0] = 1  # a C1 site breaks the C3 fibre going down
    g.readin[0, 0, 0, 0] = 0
    g.readout[0, 0, 4, 0] = True
    # going down is blocked at row 2; going up wraps 0 -> 7 -> 6 -> 5 -> 4
    assert fire_times(g, one_point()) == [4]


@pytest.mark.parametrize(
    "src,dst,fires",
    [
        (1, 3, True),
        (1, 2, True),
        (2, 3, True),
        (2, 1, False),
        (3, 1, False),
        (3, 2, False),
    ],
)
def test_map_energy_and_thresholds(src, dst, fires):
    g = blank()
    g.ctype[0, 0, 0, 0] = src
    g.ctype[0, 0, 0, 1] = dst
    g.map_h[0, 0, 0, 0] = True  # MAP between (0,0) and (0,1)
    g.readin[0, 0, 0, 0] = 0
    g.readout[0, 0, 0, 1] = True
    assert fire_times(g, one_point()) == ([1] if fires else [])


def test_no_energy_without_map_or_between_same_types():
    g = blank()
    g.ctype[0, 0, 0, 0] = 1
    g.ctype[0, 0, 0, 1] = 3
    g.readin[0, 0, 0, 0] = 0
    g.readout[0, 0, 0, 1] = True
    assert fire_times(g, one_point()) == []  # no MAP
    g.ctype[0, 0, 0, 1] = 1
    g.map_h[0, 0, 0, 0] = True
    assert fire_times(g, one_point()) == []  # a MAP between two C1 sites passes no energy


def test_two_coincident_c2_inputs_drive_c1():
    g = blank()
    g.ctype[0, 0, 0, 0] = 2
    g.ctype[0, 0, 0, 1] = 1
    g.ctype[0, 0, 0, 2] = 2
    g.map_h[0, 0, 0, 0] = True  # (0,0)-(0,1)
    g.map_h[0, 0, 0, 1] = True  # (0,1)-(0,2)
    g.readin[0, 0, 0, 0] = 0
    g.readin[0, 0, 0, 2] = 0
    g.readout[0, 0, 0, 1] = True
    assert fire_times(g, one_point()) == [1]


@pytest.mark.parametrize("gap,fires", [(1, True), (3, False)])
def test_energy_decays_by_one_per_step(gap, fires):
    # two C2 inputs `gap` steps apart: 2 + (2 - gap·1) reaches C1's threshold 3 only if gap ≤ 1
    p = ANMParams(delta_in=1, tail_steps=20)
    g = blank()
    g.ctype[0, 0, 0, 0] = 2
    g.ctype[0, 0, 0, 1] = 1
    g.ctype[0, 0, 0, 2] = 2
    g.map_h[0, 0, 0, 0] = True
    g.map_h[0, 0, 0, 1] = True
    g.readin[0, 0, 0, 0] = 0
    g.readin[0, 0, 0, 2] = 1
    g.readout[0, 0, 0, 1] = True
    lines = np.array([[0, 8, 16]] + [[2, 8, 16]] * (gap - 1) + [[1, 8, 16]], np.int64)
    assert fire_times(g, lines, p) == ([gap + 1] if fires else [])


def test_map_wraps_around_the_edge():
    g = blank()
    g.ctype[0, 0, 0, 7] = 1
    g.ctype[0, 0, 0, 0] = 3
    g.map_h[0, 0, 0, 7] = True  # links (0,7) and (0,0) across the edge
    g.readin[0, 0, 0, 7] = 0
    g.readout[0, 0, 0, 0] = True
    assert fire_times(g, one_point()) == [1]
    g.map_h[0, 0, 0, 7] = False
    g.map_v[0, 0, 7, 0] = True  # vertical wrap: (7,0)-(0,0)
    g.ctype[0, 0, 0, 7] = 0
    g.readin[0, 0, 0, 7] = -1
    g.ctype[0, 0, 7, 0] = 1
    g.readin[0, 0, 7, 0] = 0
    assert fire_times(g, one_point()) == [1]


def test_site_refractory_period():
    # the same line is active every 4 steps; a site ignores activations for 8 steps after one
    g = blank()
    g.ctype[0, 0, 0, 0] = 3
    g.readin[0, 0, 0, 0] = 0
    g.readout[0, 0, 0, 0] = True
    lines = np.array([[0, 8, 16]] * 7, np.int64)  # steps 0, 4, 8, ..., 24
    assert fire_times(g, lines) == [0, 12, 24]


@pytest.mark.parametrize("second,expected", [(3, [0]), (5, [0, 5])])
def test_neuron_refractory_period(second, expected):
    # a second readout reached `second` steps after the first fires only if second > 4
    g = blank()
    g.ctype[0, 0, : second + 1, 0] = 3
    g.readin[0, 0, 0, 0] = 0
    g.readout[0, 0, 0, 0] = True
    g.readout[0, 0, second, 0] = True
    assert fire_times(g, one_point()) == expected


def test_empty_sites_and_unbound_lines_do_nothing():
    g = blank()
    g.ctype[0, 0, 0, 0] = 3
    g.readin[0, 0, 0, 0] = 5  # listens to line 5, which is never active
    g.readout[0, 0, 0, 0] = True
    assert fire_times(g, one_point()) == []
