"""What the plan's tests share. The suite learns its ANM plan once (:func:`learned`, smoke
scale, seed 0); the tests that need other limits or files replay only the robot's side of it
(:func:`plan_with`), and :func:`smoke_plan` writes it whole (figures, animations, plan.html)
once for the file and browser tests."""

import dataclasses
import warnings

import pytest

from anmrehab.anm import make_rng
from anmrehab.cli import main
from anmrehab.data.trsp import load_dataset
from anmrehab.data.trsp.synth import write_synthetic
from anmrehab.experiments.scales import SCALES
from anmrehab.experiments.toronto.data import banner
from anmrehab.plan.learn import budgets, learn_stages
from anmrehab.plan.model import Plan
from anmrehab.plan.request.limits import default_limits
from anmrehab.plan.request.settings import PlanRequest, TRSPSource
from anmrehab.plan.robot.chain import robot_stages
from anmrehab.plan.source.trsp import prepare_trsp
from anmrehab.plan.write import write_plan

COMMAND = "anmrehab plan --patient P04 --movement Fwr_Bck --side L --scale smoke --seed 0"


def run_cli(argv, capsys):
    """``anmrehab ARGV``: (exit status, stdout, stderr)."""
    try:
        main(argv)
        code = 0
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="session")
def tiny_trsp(tmp_path_factory):
    """The tiny synthetic TRSP stand-in (seed 0)."""
    root = tmp_path_factory.mktemp("trsp")
    write_synthetic(root, seed=0, profile="tiny")
    return root


@pytest.fixture(scope="session")
def learned(tiny_trsp):
    """P04's Fwr_Bck L plan learned by the ANM at smoke scale, seed 0, K = 2: its source,
    request, learned stages and warm start; the one ANM learning of the suite's plans."""
    sc = SCALES.get_scale("toronto", "smoke")
    spec = TRSPSource(patient="P04", movement="Fwr_Bck", side="L", root=str(tiny_trsp))
    # no range-of-motion margin: this synthetic plan's first stage needs the shrug at its
    # limit, and any margin refuses it (test_plan checks that refusal)
    limits = default_limits().with_values({"rom_margin": 0}, "test")
    request = PlanRequest(source=spec, k=2, scale="smoke", params=sc.params(), stop=sc.stop,
                          warm_cycles=sc.adaptive_cycles, seed=0, limits=limits)  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ds = load_dataset(tiny_trsp)
    source = prepare_trsp(ds, spec)
    stages, warm = learn_stages(source, request, make_rng(0))
    return source, request, stages, warm, ds


def plan_with(learned, **changes) -> Plan:
    """The learned plan with the robot's side made again under ``changes`` to the request
    (limits, replay): what the plan would be with those settings, without learning again."""
    source, request, stages, warm, _ = learned
    req = dataclasses.replace(request, **changes)
    robot, robot_s, replay_s = robot_stages(source, stages, req)
    timings = {"learn_s": 0.0, "robot_s": robot_s, "replay_s": replay_s}
    return Plan(req, source, warm, robot, budgets(req)[1], 0.0, timings=timings)


@pytest.fixture(scope="session")
def smoke_plan(learned, tmp_path_factory):
    """The learned plan written whole (figures, animations, plan.html) once: its folder and
    the plan."""
    out = tmp_path_factory.mktemp("plan") / "P04"
    plan = plan_with(learned)
    flag = banner({"synthetic": True, "synthetic_info": learned[4].synthetic_info})
    write_plan(plan, out, banner=flag, command=f"{COMMAND} --out {out}")
    return out, plan
