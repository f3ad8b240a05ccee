"""``anmrehab learn``: one ANM learning run written to a folder (options; the body is
:mod:`anmrehab.cli.run.learn`)."""

from __future__ import annotations

import click

from anmrehab.cli.app import command
from anmrehab.cli.options import force_option, max_rows_option, yes_option
from anmrehab.schema.limits import bounds

NEEDED = "Required, unless --resume."


@command("learn", run="anmrehab.cli.run.learn:learn")
@click.option(
    "--input",
    "input_path",
    metavar="IN.csv",
    help=f"Input trajectory CSV (x,y,z with optional t). {NEEDED}",
)
@click.option(
    "--target",
    "target_path",
    metavar="T.csv",
    help=f"Target trajectory CSV. {NEEDED}",
)
@click.option(
    "--task",
    "kind",
    type=click.Choice(["arm", "cartesian"]),
    default="arm",
    show_default=True,
    help="arm: outputs are motor angles (Eq. 1) through the arm's "
    "kinematics; cartesian: outputs are x, y, z (Eq. 2).",
)
@click.option(
    "--output-range",
    "output_range",
    metavar="RANGE",
    default=None,
    help="Cartesian task only: where the outputs may lie. around+in (the default: a box "
    "around input and target, 10 %% margin, that also normalises the input), bounds (the "
    "input's box), box:LX,LY,LZ,HX,HY,HZ (metres), around:MARGIN, or residual:R (the input "
    "plus a residual within ±R m). See docs/model.md §5.",
)
@click.option("--cycles", type=click.IntRange(**bounds("--cycles")), default=600, show_default=True)
@click.option(
    "--seed",
    type=click.IntRange(**bounds("--seed")),
    default=0,
    show_default=True,
    help="Seed of the learner's random stream (not with --init, which continues the checkpoint's).",
)
@click.option(
    "--out",
    metavar="DIR",
    help=f"Run folder to write (created if missing; it must be empty or new). {NEEDED}",
)
@click.option(
    "--init",
    "init",
    metavar="CKPT",
    help="Start from this checkpoint.npz on the new task (transfer learning; a checkpoint "
    "of a task of the same kind, arm or cartesian).",
)
@click.option(
    "--resume",
    "resume",
    metavar="DIR",
    help="Continue the interrupted run in this folder, as it was started; only --cycles "
    "(to extend it), --max-rows, --no-plot and --yes go with it.",
)
@click.option(
    "--set",
    "sets",
    multiple=True,
    metavar="NAME=VALUE",
    help="Override an ANM parameter (see docs/parameters.md); repeatable. Not with --init "
    "or --resume, which keep their parameters.",
)
@max_rows_option("learning takes time that grows with the square of the length")
@click.option("--no-plot", is_flag=True, help="Skip learning.png.")
@force_option
@yes_option
def learn_command():
    """Learn a target trajectory with the ANM system and write a run folder.

    Needs --input, --target and --out (or --resume DIR). Writes to --out: run.json (seed,
    parameters, version, headline figures), history.csv (best DTW per cycle), learned.csv
    (the learned trajectory, t,x,y,z), for the arm task angles.csv (the four motor angles
    per point, degrees), checkpoint.npz (the learner's whole state) and learning.png.
    Ctrl-C stops at the end of the running cycle and leaves a resumable folder.
    """
