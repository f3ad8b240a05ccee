"""The joint table: conventions, working ranges, and what the rest of the package reads."""

import ast
from pathlib import Path

import numpy as np
import pytest

import anmrehab.arm
from anmrehab.arm import joints, kinematics
from anmrehab.arm.movements import AMPLITUDES
from anmrehab.errors import OptionError


def test_seven_joints_with_motors_1_to_4_first():
    assert joints.JOINT_NAMES == (
        "shrug",
        "swing",
        "side-lift",
        "up-lift",
        "elbow",
        "wrist",
        "fingers",
    )
    assert joints.MOTOR_NAMES == joints.JOINT_NAMES[:4]
    assert [j.muscle for j in joints.JOINTS[:4]] == [
        "trapezius",
        "pectoralis major",
        "middle deltoid",
        "anterior deltoid",
    ]


def test_adult_proportions():
    lengths = {j.link: float(np.linalg.norm(j.offset)) for j in joints.JOINTS if any(j.offset)}
    # a link's length is the offset of the next link's first hinge
    assert lengths["upper_arm"] == pytest.approx(0.18)  # the girdle, sternum to shoulder
    assert lengths["forearm"] == pytest.approx(0.30)  # the upper arm
    assert lengths["hand"] == pytest.approx(0.26)  # the forearm
    hand_to_tip = lengths["fingers"] + np.linalg.norm(joints.TIP_OFFSET)
    assert hand_to_tip == pytest.approx(0.18)


def test_motors_rest_at_zero_and_the_elbow_is_slightly_bent():
    np.testing.assert_array_equal(joints.MOTOR_REST, 0.0)
    assert 10.0 <= joints.REST_DEG[joints.joint_index("elbow")] <= 25.0
    np.testing.assert_array_equal(joints.REST_DEG[5:], 0.0)


def test_motor_ranges_hold_the_presets_with_margin():
    r = joints.MOTOR_RANGES
    assert r.shape == (4, 2) and r.dtype == np.float64 and not r.flags.writeable
    for i, name in enumerate(joints.MOTOR_NAMES):
        lo, hi = r[i]
        assert lo < 0.0 < AMPLITUDES[name] <= hi - 10.0, name  # at least 10° of margin
    # anatomically plausible: no motor beyond what a shoulder does
    assert r[0, 1] <= 45 and r[1, 1] <= 130 and r[2, 1] <= 180 and r[3, 1] <= 180


def test_arrays_are_read_only_views_of_the_table():
    for arr in (joints.OFFSETS, joints.AXES, joints.REST_DEG, joints.LIMITS_DEG, joints.TIP_OFFSET):
        assert not arr.flags.writeable
    np.testing.assert_array_equal(joints.LIMITS_DEG[:, 0], [j.lower for j in joints.JOINTS])
    np.testing.assert_allclose(np.linalg.norm(joints.AXES, axis=1), 1.0)


def test_joint_index_suggests_the_closest_name():
    assert joints.joint_index("elbow") == 4
    with pytest.raises(OptionError, match="'side-lift'"):
        joints.joint_index("sidelift")


def test_workspace_bounds_reach_the_shoulder_to_fingertip_distance():
    lo, hi = kinematics.workspace_bounds()
    assert lo.shape == hi.shape == (3,) and (lo < hi).all()
    assert lo is kinematics.workspace_bounds()[0]
    # straight forward the arm reaches the shoulder-to-fingertip distance
    assert hi[0] == pytest.approx(
        np.linalg.norm(kinematics.fingertip_reference(joints.REST_DEG) - [0, -0.18, 0]), abs=1e-9
    )


def test_arm_imports_none_of_the_learner():
    pkg = Path(anmrehab.arm.__file__).parent
    forbidden = (
        "anmrehab.anm",
        "anmrehab.tasks",
        "anmrehab.rehab",
        "anmrehab.experiments",
        "anmrehab.learning",
        "anmrehab.cli",
    )
    for f in pkg.glob("*.py"):
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module:
                assert not node.module.startswith(forbidden), f"{f.name} imports {node.module}"
            if isinstance(node, ast.Import):
                for a in node.names:
                    assert not a.name.startswith(forbidden), f"{f.name} imports {a.name}"


def test_docs_hold_the_generated_joint_table():
    doc = Path(__file__).resolve().parents[2] / "docs" / "arm.md"
    text = doc.read_text(encoding="utf-8")
    start = text.index("<!-- joint-table:start -->\n") + len("<!-- joint-table:start -->\n")
    end = text.index("<!-- joint-table:end -->")
    assert text[start:end] == joints.joint_table_markdown(), (
        "docs/arm.md is out of step with the joint table: paste joint_table_markdown() in"
    )
