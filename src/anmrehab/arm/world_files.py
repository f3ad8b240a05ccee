"""The Artificial World dataset written to a folder, as ``anmrehab world`` makes it: the 15
movement combinations as CSV (50 fingertip points every 0.3 s), ``world_paths.png`` (the
fingertip paths with the arm at rest) and ``world_angles.png`` (the preset angle profiles)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from anmrehab.arm import movements
from anmrehab.arm.plot import plot_angles, plot_world
from anmrehab.arm.servo import servo_world_dataset
from anmrehab.data.trajectory import Trajectory, write_csv
from anmrehab.folders import check_output, folder_error, replace_folder

__all__ = ["COMMAND", "WorldFiles", "write_world_dataset"]

COMMAND = "anmrehab world"


@dataclass
class WorldFiles:
    """The movements written (name → fingertip trajectory), the largest deviation of each
    servo-mode path from the kinematics (m; None without servo mode), and the files."""

    dataset: dict[str, Trajectory]
    deviation: dict[str, float] | None = None
    written: list[Path] = field(default_factory=list)


def write_world_dataset(
    out, *, servo: bool = False, plot: bool = True, force: bool = False
) -> WorldFiles:
    """Write every movement as ``<name>.csv`` (and, with ``plot``, the two figures) to
    ``out``. With ``servo`` the fingertip is recorded through MuJoCo's position actuators
    instead of the kinematics. A folder holding other files is refused unless ``force``
    (:func:`anmrehab.folders.check_output`); the folder is written whole
    (:func:`anmrehab.folders.replace_folder`): no file of an earlier run survives, and a
    failure leaves it as it was."""
    check_output(out, COMMAND, force=force)
    deviation = None
    if servo:
        results = servo_world_dataset()
        dataset = {name: r.trajectory(name) for name, r in results.items()}
        deviation = {name: float(r.deviation.max()) for name, r in results.items()}
    else:
        dataset = movements.world_dataset()

    def write(folder: Path) -> list[Path]:
        written = [write_csv(traj, folder / f"{name}.csv") for name, traj in dataset.items()]
        if plot:
            mode = "servo mode" if servo else "kinematics"
            title = f"Artificial World: fingertip paths of the 15 movement combinations ({mode})"
            written.append(plot_world(dataset, folder / "world_paths.png", title=title))
            written.append(
                plot_angles(
                    movements.angle_profiles(movements.MOVEMENTS),
                    movements.DT,
                    folder / "world_angles.png",
                )
            )
        return written

    try:
        written = replace_folder(out, write, COMMAND)
    except OSError as exc:
        raise folder_error("--out", out, exc) from None
    return WorldFiles(dataset, deviation, written)
