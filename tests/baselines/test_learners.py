"""Every registered learner passes the same API test (evosax style), on a tiny Cartesian and a
tiny arm task; plus budgets, determinism, the global RNG, warm starts and the bounds."""

from __future__ import annotations

import numpy as np
import pytest

from anmrehab.anm import ANMParams
from anmrehab.baselines import (
    REGISTRY,
    BudgetExceeded,
    Evaluator,
    History,
    learner_names,
    make_learner,
)
from anmrehab.baselines.cmaes import _GlobalState, isolated_global_rng
from anmrehab.errors import OptionError
from anmrehab.experiments.world import movements as world
from anmrehab.metrics import best_constant_dtw, dtw3
from anmrehab.tasks import ArmTask, CartesianTask

#: A reduced ANM so the tests take seconds: 4 subnets of 8 neurons (9 for 3 groups).
SMALL = ANMParams(n_subnets=4, neurons_per_subnet=8, n_high_level=4, block=4)
BUDGET = 48  # 12 ANM cycles of 4 evaluations


def learner(name: str):
    if name in ("anm", "random", "ga"):
        return make_learner(name, params=SMALL)
    return make_learner(name)


def arm_task(target: str = "shrug+up-lift", source: str = "shrug+up-lift") -> ArmTask:
    pts = np.array(world.points(target))[::5]
    return ArmTask(np.array(world.points(source))[::5], pts, name=f"arm:{target}")


def cart_task(phase: float = 0.0) -> CartesianTask:
    s = np.linspace(0, 1, 12)
    inp = np.stack([s, np.sin(3 * s), 0.5 * s**2], axis=1)
    tgt = np.stack([s, np.sin(3 * s + phase), 0.5 * s**2 + 0.1 * phase], axis=1)
    return CartesianTask(inp, tgt, np.array([[-0.2, -1.2, -0.2], [1.2, 1.2, 1.0]]), name="cart")


TASKS = {"arm": arm_task, "cartesian": cart_task}


@pytest.mark.parametrize("kind", list(TASKS))
@pytest.mark.parametrize("name", learner_names())
def test_api(name, kind):
    task = TASKS[kind]()
    lrn = learner(name)
    assert lrn.name == name and lrn.kind in ("learner", "bound")
    h = lrn.run(task, BUDGET, np.random.default_rng(0))
    assert isinstance(h, History) and h.learner == name and h.budget == BUDGET
    assert 1 <= h.n_evals <= BUDGET
    assert np.all(np.diff(h.best) <= 0), "best-so-far never rises"
    assert h.final == h.best[-1] and np.isfinite(h.final) and h.final >= 0
    assert h.wall_s >= 0 and h.carry_over is None
    assert h.output.shape == (task.n_out, 3)
    # the reported fitness is the output's DTW, recomputed from scratch
    assert dtw3(h.output, task.target) == pytest.approx(h.final, abs=1e-9)
    if h.sequences is not None:
        assert h.sequences.shape == (task.n_groups, task.n_out)
        assert task.fitness(h.sequences) == pytest.approx(h.final, abs=1e-9)
        lo, hi = np.asarray(task.output_bounds).T
        assert np.all(h.sequences >= lo[:, None] - 1e-9)
        assert np.all(h.sequences <= hi[:, None] + 1e-9)
    else:
        assert lrn.kind == "bound"
    np.testing.assert_array_equal(
        h.best_at([0, 1, h.n_evals, 10**6])[1:], [h.best[0], h.final, h.final]
    )


@pytest.mark.parametrize("name", learner_names("learner"))
def test_budget_exact(name):
    """Baselines use every evaluation; the ANM only whole cycles (floor to 4 here), and with
    skip_repeats it stops less than one cycle's worth short."""
    task = cart_task()
    for budget in (1, 5, 37):
        h = learner(name).run(task, budget, np.random.default_rng(1))
        expect = budget // 4 * 4 if name == "anm" else budget
        if expect == 0:
            assert h.n_evals == 0 and np.isnan(h.final)
            continue
        if name == "anm":
            assert budget - 4 < h.n_evals <= budget, budget
            every = make_learner("anm", params=SMALL.replace(skip_repeats=False))
            assert every.run(task, budget, np.random.default_rng(1)).n_evals == expect
        else:
            assert h.n_evals == expect, (name, budget)


@pytest.mark.parametrize("name", learner_names("bound"))
def test_bounds_make_one_evaluation(name):
    h = learner(name).run(arm_task(), 100, np.random.default_rng(0))
    assert h.n_evals == 1


@pytest.mark.parametrize("name", learner_names())
def test_deterministic_per_seed(name):
    task = arm_task()
    a = learner(name).run(task, 40, np.random.default_rng(7))
    b = learner(name).run(task, 40, np.random.default_rng(7))
    np.testing.assert_array_equal(a.best, b.best)
    np.testing.assert_array_equal(a.output, b.output)
    if learner(name).kind == "learner":
        c = learner(name).run(task, 40, np.random.default_rng(8))
        assert not np.array_equal(a.best, c.best) or not np.array_equal(a.output, c.output)


@pytest.mark.parametrize("name", learner_names())
def test_global_rng_untouched(name):
    np.random.seed(12345)  # noqa: NPY002
    before = np.random.get_state()  # noqa: NPY002
    learner(name).run(cart_task(), 30, np.random.default_rng(3))
    after = np.random.get_state()  # noqa: NPY002
    assert before[0] == after[0] and np.array_equal(before[1], after[1])
    assert before[2:] == after[2:]


def test_pycma_would_touch_the_global_rng_without_our_guard():
    """Why the guard exists: pycma's ``seed`` option reseeds NumPy's global RNG."""
    cma = pytest.importorskip("cma")
    np.random.seed(1)  # noqa: NPY002
    before = np.random.get_state()[1].copy()  # noqa: NPY002
    cma.CMAEvolutionStrategy(np.zeros(3), 0.5, {"seed": 5, "verbose": -9}).ask()
    assert not np.array_equal(np.random.get_state()[1], before)  # noqa: NPY002
    # ... and the guard keeps it: the global state after equals the state before
    np.random.seed(1)  # noqa: NPY002
    holder = _GlobalState(5)
    with isolated_global_rng(holder):
        cma.CMAEvolutionStrategy(np.zeros(3), 0.5, {"seed": 5, "verbose": -9}).ask()
    assert np.array_equal(np.random.get_state()[1], before)  # noqa: NPY002


@pytest.mark.parametrize("name", learner_names())
def test_warm_start(name):
    """A learner's end state starts a new task; the carry-over is the carried solution's DTW
    on the new task (same input here, so the carried output is unchanged) and is free."""
    src, dst = arm_task("shrug+up-lift"), arm_task("up-lift", source="shrug+up-lift")
    lrn = learner(name)
    h1 = lrn.run(src, 32, np.random.default_rng(0))
    h2 = lrn.run(dst, 32, np.random.default_rng(1), start=h1)
    if lrn.kind == "bound":
        assert h2.carry_over is None
        cold = lrn.run(dst, 32, np.random.default_rng(1))
        assert h2.final == cold.final
        return
    assert h2.carry_over == pytest.approx(dst.fitness(h1.sequences), abs=1e-9)
    assert h2.best[0] <= h2.carry_over
    # the ANM skips repeated outputs and stops short of a whole cycle (4 evaluations here)
    if name == "anm":
        assert 32 - 4 < h2.n_evals <= 32
    else:
        assert h2.n_evals == 32
    # the carried state is not changed by the warm start
    h2b = lrn.run(dst, 32, np.random.default_rng(1), start=h1)
    np.testing.assert_array_equal(h2.best, h2b.best)


def test_anm_history_matches_its_cycles():
    """Best-so-far per evaluation agrees with the ANM's own per-cycle history; a warm start
    carries the cycle counter on."""
    every = make_learner("anm", params=SMALL.replace(skip_repeats=False))
    h = every.run(arm_task(), BUDGET, np.random.default_rng(0))
    per_cycle = np.asarray(h.state.history_fitness)
    np.testing.assert_array_equal(h.best[3::4], per_cycle)
    h2 = every.run(arm_task("up-lift"), 16, np.random.default_rng(0), start=h)
    assert h2.state.cycle == BUDGET // 4 + 4 and h.state.cycle == BUDGET // 4
    # skipping repeats: the same cycles for fewer evaluations, so more cycles in the budget
    hs = learner("anm").run(arm_task(), BUDGET, np.random.default_rng(0))
    cycles = np.asarray(hs.state.history_fitness)
    assert hs.state.cycle > h.state.cycle
    np.testing.assert_array_equal(cycles[: per_cycle.size], per_cycle)
    assert hs.final == cycles[-1] and set(cycles) <= set(hs.best)


def test_warm_start_only_from_own_state():
    h = learner("ga").run(cart_task(), 8, np.random.default_rng(0))
    with pytest.raises(OptionError, match="cannot warm-start"):
        learner("cmaes").run(cart_task(), 8, np.random.default_rng(0), start=h)


def test_warm_start_across_inputs_resimulates():
    """The ANM and random search re-simulate their neurons when the input changes."""
    src = arm_task("shrug+up-lift")
    dst = arm_task("up-lift", source="up-lift")
    for name in ("anm", "random"):
        h1 = learner(name).run(src, 16, np.random.default_rng(0))
        h2 = learner(name).run(dst, 16, np.random.default_rng(0), start=h1)
        assert np.isfinite(h2.carry_over) and h2.final <= h2.carry_over


@pytest.mark.parametrize("kind", list(TASKS))
def test_target_bound_is_zero_and_constant_is_best_constant(kind):
    task = TASKS[kind]()
    rng = np.random.default_rng(0)
    assert learner("target").run(task, 1, rng).final == 0.0
    assert learner("constant").run(task, 1, rng).final == pytest.approx(
        best_constant_dtw(task.target), rel=1e-12
    )
    ident = learner("identity").run(task, 1, rng)
    assert ident.final == pytest.approx(dtw3(task.input_points, task.target), abs=1e-12)


def test_ik_reaches_reachable_targets():
    task = ArmTask(np.array(world.points(world.ALL4)), np.array(world.points(world.ALL4)))
    h = learner("ik").run(task, 1, np.random.default_rng(0))
    assert h.info["unreachable"] == []
    assert h.info["max_residual_m"] < 1e-6
    assert h.final < 1e-5


def test_ik_reports_unreachable_points():
    tgt = np.array(world.points("shrug"))[::5].copy()
    tgt[3] += [1.5, 0.0, 0.0]  # 1.5 m beyond the reach of an arm of 0.92 m
    h = learner("ik").run(ArmTask(tgt, tgt), 1, np.random.default_rng(0))
    assert h.info["unreachable"] == [3]
    assert h.info["max_residual_m"] > 0.5
    assert h.final > 0.5


def test_ik_on_cartesian_clips_into_the_output_box():
    task = cart_task()
    tgt = task.target.copy()
    tgt[0, 1] = 5.0
    t2 = CartesianTask(task.input, tgt, task.bounds)
    h = learner("ik").run(t2, 1, np.random.default_rng(0))
    assert h.info["unreachable"] == [0]
    assert h.sequences[1, 0] == pytest.approx(task.bounds[1, 1])


def test_evaluator_counts_and_refuses_over_budget():
    ev = Evaluator(cart_task(), 2)
    seqs = cart_task().target.T.copy()
    ev.fitness(seqs)
    ev.fitness(seqs)
    with pytest.raises(BudgetExceeded):
        ev.fitness(seqs)
    assert ev.used == 2 and ev.remaining == 0


def test_unknown_learner_suggests():
    with pytest.raises(OptionError, match="did you mean 'cmaes'"):
        make_learner("cmaess")


def test_registry_lists_learners_then_bounds():
    kinds = [REGISTRY[n].kind for n in learner_names()]
    assert kinds == sorted(kinds, key=lambda k: k != "learner")
    assert set(learner_names("learner")) == {"anm", "random", "ga", "cmaes"}
