"""The comparison's runs, every learner on the same tasks at equal fitness evaluations.

- **world**: each Artificial World movement from the seed's random movement (the Table 3
  design), every learner and bound from scratch;
- **transfer**: the 4-DOF movement, then every other movement from its end state (the Table 8
  design); the source shares the random stream of the learner's world run of the 4-DOF
  movement, so it is that run's beginning, bit for bit;
- **progressive** against **direct** (the Tables 22–23 design): K = 2 intermediate
  trajectories between an input and a target, learned in sequence with the previous stage's
  output as input, at the same total evaluations as one direct stage.

Every spec is a :class:`~anmrehab.experiments.framework.spec.RunSpec` with the ``"learner"``
engine; each stage has its own random stream.
"""

from __future__ import annotations

import json

from anmrehab.baselines import REGISTRY
from anmrehab.experiments.compare.context import K_INTERMEDIATE, SOURCE, Comparison
from anmrehab.experiments.compare.learners import BOUNDS, LEARNERS, learner_options
from anmrehab.experiments.framework.plan import RunPlan
from anmrehab.experiments.framework.spec import PREVIOUS, RunSpec, Stage, as_points
from anmrehab.experiments.world import movements as world
from anmrehab.rehab.progressive import interpolate_stages, split_budget, stage_names

__all__ = ["progressive_specs", "toronto_bound_specs", "weight", "world_pairs", "world_specs"]


def _spec(p: RunPlan, experiment, key, seed, learner, stages, **kw) -> RunSpec:
    opts = json.dumps(learner_options(learner, p.params), sort_keys=True)
    return RunSpec(
        experiment,
        key,
        seed,
        tuple(stages),
        p.params,
        engine="learner",
        learner=learner,
        options=opts,
        **kw,
    )


def _combos(p: RunPlan) -> list[str]:
    return [c for c in world.combos() if p.scale.combos is None or c in p.scale.combos]


def world_specs(p: RunPlan) -> list[RunSpec]:
    """Every learner and bound on every movement; every learner's transfer run."""
    sc, b = p.scale, p.context.per_cycle
    combos = _combos(p)
    out = []
    for name in (*LEARNERS, *BOUNDS):
        for c in combos:
            for s in p.seeds:
                st = Stage(
                    world.RANDOM,
                    c,
                    sc.world_cycles * b,
                    label=c,
                    stream=f"compare/world/{name}/{c}",
                )
                out.append(_spec(p, "world", f"{name}/{c}", s, name, [st]))
        if name in LEARNERS and SOURCE in combos:
            stages = [
                Stage(
                    world.RANDOM,
                    SOURCE,
                    sc.source_cycles * b,
                    label=SOURCE,
                    stream=f"compare/world/{name}/{SOURCE}",
                )
            ]
            stages += [
                Stage(
                    world.RANDOM,
                    c,
                    sc.target_cycles * b,
                    after=0,
                    label=c,
                    stream=f"compare/transfer/{name}/{c}",
                )
                for c in combos
                if c != SOURCE
            ]
            for s in p.seeds:
                out.append(_spec(p, "transfer", f"{name}/from-{SOURCE}", s, name, stages))
    return out


def world_pairs(p: RunPlan) -> list[dict]:
    """The progressive pairs of the world suite: the 4-DOF movement towards each single."""
    combos = _combos(p)
    singles = [c for c in combos if world.dof(c) == 1]
    return [
        {"name": f"{SOURCE}>{c}", "input": world.points(SOURCE), "target": world.points(c)}
        for c in singles
        if SOURCE in combos
    ]


def progressive_specs(p: RunPlan, task: str, bounds) -> list[RunSpec]:
    """Direct and progressive runs of every learner on every pair of ``p.context.pairs``."""
    ctx: Comparison = p.context
    total, b = p.scale.progressive_cycles, ctx.per_cycle
    per_stage = split_budget(total, K_INTERMEDIATE + 1)
    names = stage_names(K_INTERMEDIATE)
    kw = {"task": task, "bounds": None if bounds is None else as_points(bounds)}
    out = []
    for name in LEARNERS:
        for pair in ctx.pairs:
            targets = interpolate_stages(pair["input"], pair["target"], K_INTERMEDIATE)
            own = {"input": pair["input"], "target": pair["target"]}
            own.update({f"stage{j}": tgt for j, tgt in enumerate(targets)})
            traj = tuple((n, as_points(v)) for n, v in own.items())
            base = f"compare/progressive/{name}/{pair['name']}"
            direct = Stage("input", "target", total * b, label="direct", stream=f"{base}/direct")
            stages = [
                Stage(
                    "input" if j == 0 else PREVIOUS,
                    f"stage{j}",
                    cyc * b,
                    after=None if j == 0 else j - 1,
                    label=names[j],
                    stream=f"{base}/stage{j}",
                )
                for j, cyc in enumerate(per_stage)
            ]
            for s in p.seeds:
                key = f"{name}/{pair['name']}"
                out.append(_spec(p, "direct", key, s, name, [direct], trajectories=traj, **kw))
                out.append(_spec(p, "progressive", key, s, name, stages, trajectories=traj, **kw))
    return out


def toronto_bound_specs(p: RunPlan, bounds) -> list[RunSpec]:
    """The bounds (inverse kinematics excepted) on every Toronto pair, as direct runs."""
    total, b = p.scale.progressive_cycles, p.context.per_cycle
    kw = {"task": "cartesian", "bounds": as_points(bounds)}
    out = []
    for name in BOUNDS:
        for pair in p.context.pairs:
            traj = (("input", as_points(pair["input"])), ("target", as_points(pair["target"])))
            stream = f"compare/progressive/{name}/{pair['name']}/direct"
            st = Stage("input", "target", total * b, label="direct", stream=stream)
            key = f"{name}/{pair['name']}"
            out += [
                _spec(p, "direct", key, s, name, [st], trajectories=traj, **kw) for s in p.seeds
            ]
    return out


def weight(spec: RunSpec) -> float:
    """Rough relative cost of a run, to start the longest first (random search simulates a
    whole fresh subnet per evaluation; a bound makes one)."""
    rec = REGISTRY[spec.learner]
    return spec.budget * rec.cost_per_eval + rec.fixed_cost
