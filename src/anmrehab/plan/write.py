"""The files of a rehabilitation plan (:mod:`anmrehab.plan.make`), for a team and a robot.

In ``out``, for stage j (1-based) with target ``name`` (``path1`` … ``pathK``, ``normal``):

- ``stage<j>_<name>_target.csv``, ``stage<j>_<name>_learned.csv``: ``t,x,y,z`` in the data's
  frame (Kinect camera axes, metres, relative to the trial's SpineBase), at the learned timing;

and, only for a stage that passed the limit checks (nothing a robot could play is written for
a refused stage):

- ``stage<j>_<name>_angles.csv`` and ``.json``: the joint angles of every learned point (deg,
  all 7 joints; the wrist and fingers at rest), when the retimed stage passes it (``t``) and
  when it was learned to (``t_learned``), the fingertip target in the arm's frame, where the
  fingertip gets to, the inverse-kinematics residual and whether the point is reachable;
- ``stage<j>_<name>_trajectory.json`` and ``.yaml``: the retimed stage sampled every
  ``sample_period`` as a ROS 2 ``trajectory_msgs/JointTrajectory``
  (:mod:`~anmrehab.plan.export.ros`);
- ``stage<j>_<name>.gif`` (the arm moving, replayed in MuJoCo) and ``stage<j>_<name>_joints.png``;

and ``arm.urdf`` (the arm), ``stages.csv`` (one row per stage), ``plan.json`` (everything: the
limits used, the check of every stage, provenance), ``plan.md`` (the summary), ``plan.html``
with ``plotly.min.js`` beside it (:mod:`~anmrehab.plan.views.media`), and the figures
``stages_3d.png``, ``stages_filmstrip.png``, ``match_heatmap.png``, ``dendrogram.png``. From
synthetic data every CSV starts with a ``# SYNTHETIC DATA: …`` line (read with
``pandas.read_csv(path, comment="#")``), the JSON and YAML say so, ``plan.md`` starts with it in
bold, and the figures' titles and ``plan.html`` carry it.

This module writes the folder: every exporter of the table (:mod:`.export.table`), the views
(:mod:`.views`), and ``plan.json`` last (:mod:`.export.summary`), with the time each part
took.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from anmrehab.atomic import atomic_write_json, atomic_write_text
from anmrehab.folders import replace_folder
from anmrehab.plan.export.summary import plan_summary
from anmrehab.plan.export.table import EXPORTERS
from anmrehab.plan.model import Plan
from anmrehab.plan.views.markdown import plan_markdown
from anmrehab.plan.views.media import write_media
from anmrehab.provenance import collect

__all__ = ["EXIT_REFUSED", "write_plan"]

#: Exit status of ``anmrehab plan`` when at least one stage was refused (the rest written).
EXIT_REFUSED = 3


def write_plan(
    plan: Plan,
    out,
    *,
    banner: str | None = None,
    command: str = "",
    figure: bool = True,
    media: bool = True,
) -> list[Path]:
    """Write every file of ``plan`` to folder ``out``; return the paths written.

    The plan is written into a fresh folder that then takes ``out``'s place
    (:func:`anmrehab.folders.replace_folder`), so no file of an earlier plan survives; files
    a plan does not write are kept. ``figure=False`` skips the static PNGs, ``media=False``
    the animations, the renders and ``plan.html``. The time each part took goes into
    ``plan.timings``.
    """
    link = index_link(Path(out))
    return replace_folder(
        out,
        lambda fresh: _write_plan(plan, fresh, banner, command, figure, media, link),
        "anmrehab plan",
    )


def index_link(out: Path) -> str | None:
    """The relative link from a plan folder to ``results/index.html`` when the plan sits under
    a folder named ``results`` (the repository's results index), else None."""
    out = out.resolve()
    for parent in out.parents:
        if parent.name == "results":
            return os.path.relpath(parent / "index.html", out)
    return None


def _write_plan(plan: Plan, out: Path, banner, command: str, figure: bool, media: bool, link):
    t0 = time.perf_counter()
    written: list[Path] = []
    rows = plan.facts
    if plan.provenance is None:  # version, commit, date, command, machine, seed (every view)
        plan.provenance = collect(command or "anmrehab plan", seeds=(plan.seed,))
    for j, ps in enumerate(plan.stages, start=1):
        for ex in EXPORTERS:
            if ex.stage is not None:
                written += ex.stage(plan, j, ps, out, banner)
    for ex in EXPORTERS:
        if ex.whole is not None:
            written += ex.whole(plan, out, banner)
    plan.timings["export_s"] = time.perf_counter() - t0
    names = [p.name for p in written]
    planned = ["plan.json", "plan.md"]
    media_files, media_timings = write_media(
        plan,
        out,
        rows,
        banner=banner,
        command=command,
        figures=figure,
        animations=media,
        files=names + planned,
        index_link=link,
    )
    plan.timings.update(media_timings)
    written += media_files
    names = [p.name for p in written] + planned
    written.append(
        atomic_write_json(out / "plan.json", plan_summary(plan, banner=banner, command=command))
    )
    written.append(
        atomic_write_text(out / "plan.md", plan_markdown(plan, rows, names, banner, command))
    )
    return written
