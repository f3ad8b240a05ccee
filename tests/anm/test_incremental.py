"""Re-simulating mutated neurons from the elite's recorded states gives the trains of
simulating them from rest: on thousands of mutated copies under many rule settings, and
cycle by cycle in whole runs (also after a checkpoint is loaded)."""

import numpy as np
import pytest

from anmrehab.anm import ANM, ANMParams
from anmrehab.anm.cytoskeleton import rule_args, simulate_population
from anmrehab.anm.cytoskeleton_bits import energy_planes
from anmrehab.anm.genome import Genome, random_genome
from anmrehab.anm.incremental import (
    BLOCK,
    changed_sites,
    record_elite,
    resimulate_offspring,
    tables_for,
)
from anmrehab.anm.mutation import mutate_offspring

from .conftest import ToyTask, reach
from .test_cytoskeleton_bits import SETTINGS, _inputs


def _recorded_elite(params, rng, lines):
    m, steps = params.neurons_per_subnet, params.window(lines.shape[0])
    elite = random_genome(params, rng, n_subnets=1)[0]
    rec = np.zeros((m, 1 + energy_planes(params), steps), np.uint64)
    summary = np.zeros((m, -(-steps // BLOCK), 2), np.uint64)
    trains = np.zeros((m, steps), np.uint8)
    tables = tables_for(m, params.grid**2)
    record_elite(
        *elite.arrays(),
        np.ones(m, np.bool_),
        lines,
        *rule_args(params),
        trains,
        rec,
        summary,
        tables,
    )
    return elite, rec, summary, trains, tables


def _offspring(params, rng, elite, s=8, classes=None):
    m = params.neurons_per_subnet
    genome = Genome.empty((s, m), params.grid)
    genome[:] = elite
    touched = np.zeros((s, m), np.bool_)
    changed = np.zeros((s, m, 4), np.uint64)
    if classes is None:
        classes = np.array([-1] + [int(rng.integers(0, 4)) for _ in range(s - 1)], np.int64)
    u = rng.random((s, m, 5))
    mutate_offspring(*genome.arrays(), classes, u, 0.6, params.n_lines, touched, changed)
    return genome, touched, changed


@pytest.mark.parametrize("name", sorted(SETTINGS))
def test_offspring_trains_equal_simulating_them_from_rest(name):
    params = SETTINGS[name]
    rng = np.random.default_rng(100 + sorted(SETTINGS).index(name))
    rules = rule_args(params)
    n_copies = n_changed = 0
    for _ in range(4):
        lines = _inputs(rng, params)
        elite, rec, summary, trains, tables = _recorded_elite(params, rng, lines)
        for _ in range(3):
            genome, touched, changed = _offspring(params, rng, elite)
            full = np.zeros((8, *trains.shape), np.uint8)
            simulate_population(*genome.arrays(), touched, lines, *rules, full)
            fast = np.repeat(trains[None], 8, axis=0)
            stale = np.zeros(touched.shape, np.bool_)
            differs = np.ones(touched.shape, np.bool_)
            resimulate_offspring(
                *genome.arrays(), touched, changed, stale, elite.ctype, elite.readin,
                rec, summary, trains, tables, lines, *rules, trains, True, fast, differs,
            )  # fmt: skip
            assert np.array_equal(fast[touched], full[touched])
            assert np.array_equal(differs, (fast != trains[None]).any(axis=2))
            n_copies += int(touched.sum())
            n_changed += int(differs.sum())
    assert n_copies >= 1500
    assert 0 < n_changed < n_copies


def test_stale_rows_are_refreshed_and_others_left_alone():
    params = ANMParams()
    rng = np.random.default_rng(5)
    lines = _inputs(rng, params, n=30)
    elite, rec, summary, trains, tables = _recorded_elite(params, rng, lines)
    genome, touched, changed = _offspring(params, rng, elite)
    raster = rng.integers(0, 2, (8, *trains.shape)).astype(np.uint8)  # stale junk
    stale = rng.random(touched.shape) < 0.5
    before = raster.copy()
    differs = np.zeros(touched.shape, np.bool_)
    resimulate_offspring(
        *genome.arrays(), touched, changed, stale, elite.ctype, elite.readin,
        rec, summary, trains, tables, lines, *rule_args(params), trains, True, raster, differs,
    )  # fmt: skip
    left = ~touched & ~stale
    assert np.array_equal(raster[left], before[left])
    assert np.array_equal(
        raster[~touched & stale], np.broadcast_to(trains, raster.shape)[~touched & stale]
    )


@pytest.mark.parametrize("ready", [True, False])
def test_differs_says_exactly_which_trains_differ_from_the_base(ready):
    """``differs`` comes from what each re-simulation reports it rewrote when the record's
    trains are the base's (``ready``), and from comparing the trains when not; both must
    say exactly which rows differ from the base, stale rows and changed readouts included."""
    params = ANMParams()
    rng = np.random.default_rng(11)
    n_diff = n_same = 0
    for _ in range(6):
        lines = _inputs(rng, params, n=40)
        elite, rec, summary, trains, tables = _recorded_elite(params, rng, lines)
        base = trains.copy()
        if not ready:  # the cache's copy of the elite's trains is not the record's
            base[rng.random(base.shape[0]) < 0.3, 0] ^= 1
        for _ in range(3):
            genome, touched, changed = _offspring(params, rng, elite)
            stale = rng.random(touched.shape) < 0.4
            raster = np.repeat(base[None], 8, axis=0)
            raster[stale] = rng.integers(0, 2, (int(stale.sum()), base.shape[1]))
            differs = rng.random(touched.shape) < 0.5  # junk: every entry must be set
            resimulate_offspring(
                *genome.arrays(), touched, changed, stale, elite.ctype, elite.readin,
                rec, summary, trains, tables, lines, *rule_args(params), base, ready,
                raster, differs,
            )  # fmt: skip
            truth = (raster != base[None]).any(axis=2)
            assert np.array_equal(differs[touched], truth[touched])
            assert not differs[~touched].any()
            n_diff += int(truth[touched].sum())
            n_same += int((~truth[touched]).sum())
    assert n_diff > 20 and n_same > 20


@pytest.mark.parametrize("name", ["defaults", "grid2", "grid5-variant"])
def test_the_mutation_reports_exactly_the_sites_it_changed(name):
    params = SETTINGS[name]
    rng = np.random.default_rng(9)
    for _ in range(5):
        elite = random_genome(params, rng, n_subnets=1)[0]
        genome, touched, changed = _offspring(params, rng, elite, classes=np.arange(-1, 7) % 4)
        diff = np.zeros(4, np.uint64)
        for s, n in np.argwhere(touched):
            changed_sites(
                *(a[n] for a in elite.arrays()), *(a[s, n] for a in genome.arrays()), diff
            )
            assert np.array_equal(diff, changed[s, n]), (s, n)


class _FromRest(ANM):
    """The ANM with every cycle checked: after each cytoskeletal cycle, each subnet's spike
    cache equals simulating its genome from rest, and the elite's record equals recording
    the elite afresh."""

    def _cytoskeletal_cycle(self):
        super()._cytoskeletal_cycle()
        st = self.state
        full = np.zeros_like(st.raster)
        simulate_population(
            *st.genome.arrays(), np.ones(st.raster.shape[:2], np.bool_), st.input_lines,
            *rule_args(self.params), full,
        )  # fmt: skip
        assert np.array_equal(full, st.raster), st.cycle
        a = self._auto
        m = st.raster.shape[1]
        rec, summary = np.zeros_like(a.record), np.zeros_like(a.summary)
        trains, tables = np.zeros_like(a.record_raster), tables_for(m, self.params.grid**2)
        record_elite(
            *st.elite.arrays(), np.ones(m, np.bool_), st.input_lines, *rule_args(self.params),
            trains, rec, summary, tables,
        )  # fmt: skip
        assert np.array_equal(rec, a.record) and np.array_equal(summary, a.summary)
        assert all(np.array_equal(x, y) for x, y in zip(tables, a.tables))
        self.checked = getattr(self, "checked", 0) + 1


@pytest.mark.parametrize(
    "params",
    [
        ANMParams(n_subnets=4, neurons_per_subnet=6, n_high_level=4, block=4),
        ANMParams(n_subnets=6, neurons_per_subnet=9, refractory_site=0, refractory_neuron=0),
        ANMParams(neurons_per_subnet=12, grid=5, n_readin=4, n_readout=2, p_map=0.5),
    ],
    ids=["small", "no-refractory", "grid5"],
)
def test_every_cycle_equals_a_full_resimulation(params):
    task = ToyTask(reach(n=20))
    checked = _FromRest(task, params, seed=4)
    checked.run(60)
    assert checked.checked >= 25
    plain = ANM(task, params, seed=4, use_cache=False)
    plain.run(60)
    assert checked.state.history_fitness == plain.state.history_fitness


def test_the_record_is_rebuilt_after_a_checkpoint_load(tmp_path):
    params = ANMParams(n_subnets=4, neurons_per_subnet=6, n_high_level=4, block=4)
    task = ToyTask(reach(n=20))
    straight = ANM(task, params, seed=6)
    straight.run(50)
    first = ANM(task, params, seed=6)
    first.run(25)
    first.save(tmp_path / "c.npz")
    resumed = _FromRest.load(tmp_path / "c.npz", task, params)
    resumed.run(25)  # every cytoskeletal cycle checked against a full re-simulation
    assert resumed.checked > 0
    assert resumed.state.history_fitness == straight.state.history_fitness
    assert resumed.state.genome.equal(straight.state.genome)
    assert np.array_equal(resumed.state.raster, straight.state.raster)
