"""``anmrehab plan``: a progressive rehabilitation plan for one patient (options; the body is
:mod:`anmrehab.cli.run.plan`)."""

from __future__ import annotations

import click

from anmrehab.cli.app import command
from anmrehab.cli.options import force_option, out_option
from anmrehab.cli.trsp import MOVEMENT, SIDE

#: What stages 2.. may take as input (:mod:`anmrehab.rehab.progressive`).
STAGE_INPUTS = ["previous_output", "compensatory", "previous_target"]


@command("plan", run="anmrehab.cli.run.plan:plan")
@click.option("--patient", default=None, metavar="P01..P09", help="The TRSP patient to plan for.")
@click.option("--movement", default=None, metavar="Fwr_Bck|Sd2Sd_Bck", callback=MOVEMENT)
@click.option("--side", required=True, metavar="L|R", callback=SIDE, help="The moving arm.")
@click.option(
    "--patient-file",
    default=None,
    metavar="FILE",
    help="The patient's own recording instead of a TRSP patient: a trajectory CSV (t,x,y,z) "
    "or a C3D file (with --marker).",
)
@click.option(
    "--healthy",
    multiple=True,
    metavar="FILE",
    help="A healthy recording to match the patient against (repeat for each; with "
    "--patient-file). A C3D file may hold a normal and a compensatory trial: see docs/plan.md.",
)
@click.option(
    "--marker",
    default=None,
    metavar="LABEL",
    help="The hand marker's label in C3D recordings (e.g. RFIN).",
)
@click.option(
    "--units",
    type=click.Choice(["m", "cm", "mm"]),
    default=None,
    help="Units of the recordings' coordinates [default: m for CSV, the file's for C3D].",
)
@click.option(
    "--stages",
    "k",
    type=int,
    default=2,
    show_default=True,
    help="K intermediate trajectories between the patient's movement and the healthy one; "
    "the plan learns K + 1 stages (the paper: 2).",
)
@click.option(
    "--scale",
    default="quick",
    show_default=True,
    metavar="smoke|quick|paper",
    help="Cycle counts and the 'until no improvement' rule (those of reproduce toronto).",
)
@click.option(
    "--trsp",
    default=None,
    metavar="PATH",
    help="TRSP dataset folder; without it the synthetic stand-in is generated (labelled "
    "SYNTHETIC DATA everywhere).",
)
@click.option(
    "--stage-input",
    type=click.Choice(STAGE_INPUTS),
    default="previous_output",
    show_default=True,
    help="What stages 2.. take as input: the previous stage's learned output (the paper's), "
    "the patient's movement, or the previous stage's target.",
)
@click.option(
    "--warm-start",
    type=click.Choice(["healthy", "none"]),
    default="healthy",
    show_default=True,
    help="healthy: first learn the matched participant's compensatory → normal movement "
    "(paper §4.2.2); none: stage 1 from scratch.",
)
@click.option(
    "--learner",
    default="anm",
    show_default=True,
    metavar="NAME",
    help="Who learns the stages: any learner of the baselines registry (anm, random, ga, "
    "cmaes; docs/baselines.md).",
)
@click.option(
    "--evals",
    "stage_evals",
    type=click.IntRange(min=1),
    default=None,
    metavar="N",
    help="Fitness evaluations per stage [default: until no improvement for a learner counted "
    "in cycles (the ANM), else the warm start's budget, the scale's adaptive cycles × 8].",
)
@click.option(
    "--limits",
    "limits_file",
    default=None,
    metavar="FILE",
    help="Safety limits (TOML, YAML or JSON): ranges of motion, peak joint speed and "
    "acceleration, fingertip workspace (docs/plan.md). Unset keys keep the defaults.",
)
@click.option(
    "--rom",
    multiple=True,
    metavar="JOINT=LO:HI",
    help="The patient's range of motion of one joint, deg (repeat for more joints).",
)
@click.option(
    "--max-speed",
    default=None,
    metavar="SPEED",
    help="Peak joint speed for every joint, °/s or with a unit ('0.5 rad/s') [default 30].",
)
@click.option(
    "--max-acceleration",
    default=None,
    metavar="ACC",
    help="Peak joint acceleration for every joint, °/s² [default 60].",
)
@click.option(
    "--max-jerk",
    default=None,
    metavar="JERK",
    help="Peak joint jerk for every joint, °/s³ [default 400].",
)
@click.option(
    "--rom-margin",
    default=None,
    metavar="DEG",
    help="Degrees every joint keeps from the patient's range of motion [default 5].",
)
@click.option(
    "--tolerance",
    default=None,
    metavar="CM",
    help="The mean path error a stage may have before it is marked for review, cm or with a "
    "unit ('15 mm') [default 2].",
)
@click.option(
    "--workspace",
    multiple=True,
    metavar="AXIS=LO:HI",
    help="The fingertip's workspace along x, y or z of the arm frame, m.",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True)
@out_option(
    "Folder for the plan's files (written whole: files of an earlier plan there are replaced)."
)
@click.option("--no-plot", is_flag=True, help="Skip the figures, animations and plan.html.")
@force_option
def plan_command():
    """A progressive rehabilitation plan for one patient, checked and retimed for our arm.

    The patient is a TRSP patient (--patient, --movement, --side, --trsp) or a clinic's own
    recordings (--patient-file, --healthy, --side; CSV or C3D). Matches the patient to the
    nearest healthy LnFwr compensatory movement (Table 20), learns K + 1 stages from the
    patient's movement to that participant's normal movement, keeps each stage's joint angles
    inside the patient's range of motion (with a margin), times them smoothly under the speed,
    acceleration and jerk limits, replays them on the MuJoCo arm, and writes per stage the
    trajectories, the angles (CSV, JSON), a ROS 2 JointTrajectory (JSON, YAML) and an animation;
    plus arm.urdf, plan.md, plan.json and plan.html.

    Exit status: 0 when every stage passed the limit checks; 3 when at least one stage was
    refused (the rest of the plan is written, and plan.md says which, where and by how much);
    2 on bad input (nothing written). A stage over the accuracy tolerance is exported and
    marked for review.
    """
