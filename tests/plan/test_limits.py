"""Safety limits: defaults with sources, files in three formats, and clear errors."""

import json

import numpy as np
import pytest

from anmrehab.arm import joints
from anmrehab.plan.request.limits import (
    DEFAULT_SOURCES,
    default_limits,
    load_limits,
    resolve_limits,
)
from anmrehab.plan.request.units import LimitsError, parse_quantity


def test_defaults_lie_inside_the_arm_and_say_where_they_come_from():
    lim = default_limits()
    assert np.all(lim.rom_deg[:, 0] >= joints.LIMITS_DEG[:, 0])
    assert np.all(lim.rom_deg[:, 1] <= joints.LIMITS_DEG[:, 1])
    assert np.all(lim.rom_deg[:, 0] <= joints.REST_DEG)
    assert np.all(joints.REST_DEG <= lim.rom_deg[:, 1])
    assert np.all(lim.max_speed == 30.0) and np.all(lim.max_acceleration == 60.0)
    # conservative: a paretic shoulder is not lifted above shoulder height by default
    for name in ("side-lift", "up-lift"):
        assert lim.rom_deg[joints.JOINT_NAMES.index(name), 1] == 90.0
    d = lim.to_dict()
    assert set(DEFAULT_SOURCES) <= {k for k in d["sources"]}
    assert all(v.startswith("default: ") and len(v) > 40 for v in d["sources"].values())
    json.dumps(d)


@pytest.mark.parametrize("suffix", [".toml", ".yaml", ".json"])
def test_a_file_in_each_format_sets_what_it_names_and_keeps_the_rest(tmp_path, suffix):
    body = {
        ".toml": 'max_speed = "0.5 rad/s"\n[joints.elbow]\nrange = [10, 120]\nmax_speed = 20\n'
                 '[workspace]\nz = ["-80 cm", "10 cm"]\n',
        ".yaml": "max_speed: 0.5 rad/s\njoints:\n  elbow: {range: [10, 120], max_speed: 20}\n"
                 "workspace: {z: [-80 cm, 10 cm]}\n",
        ".json": json.dumps({"max_speed": "0.5 rad/s", "joints": {"elbow": {"range": [10, 120],
                             "max_speed": 20}}, "workspace": {"z": ["-80 cm", "10 cm"]}}),
    }[suffix]  # fmt: skip
    path = tmp_path / f"limits{suffix}"
    path.write_text(body)
    lim = resolve_limits((load_limits(path), str(path)))
    e = joints.JOINT_NAMES.index("elbow")
    assert lim.rom_deg[e].tolist() == [10.0, 120.0]
    assert lim.max_speed[e] == 20.0
    assert lim.max_speed[0] == pytest.approx(np.degrees(0.5))
    assert lim.workspace[:, 2].tolist() == pytest.approx([-0.8, 0.1])
    base = default_limits()
    assert lim.workspace[:, 0].tolist() == base.workspace[:, 0].tolist()
    assert np.array_equal(lim.max_acceleration, base.max_acceleration)
    assert lim.sources["range_of_motion.elbow"] == str(path)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("max_sped = 30\n", "unknown key 'max_sped'; did you mean 'max_speed'?"),
        ("[joints.elbw]\nrange = [0, 90]\n", "unknown joint 'elbw'; did you mean 'elbow'?"),
        ("[joints.elbow]\nrnge = [0, 90]\n", "unknown key 'rnge'; did you mean 'range'?"),
        ('max_speed = "30 deg"\n', "'30 deg' is an angle, not a joint speed"),
        ('max_acceleration = "3 m"\n', "is a length, not a joint acceleration"),
        ('max_speed = "30 furlongs/s"\n', "is in fur / s, not a joint speed"),
        ('max_speed = "30 zorkmids"\n', "is not a number with a unit"),
        ('max_speed = "30 Hz"\n', "not a joint speed"),
        ("max_speed = -5\n", "max_speed: must be > 0, got -5"),
        ("max_jerk = 0\n", "max_jerk: must be > 0, got 0"),
        ('max_jerk = "400 deg/s^2"\n', "is a joint acceleration, not a joint jerk"),
        ("[joints.wrist]\nmax_acceleration = 0\n", "must be > 0"),
        ("rom_margin = 30\n", "rom_margin 30° is wider than the range of motion of shrug"),
        ("rom_margin = -1\n", "rom_margin: must be ≥ 0"),
        ('tolerance = "2 deg"\n', "is an angle, not a length"),
        ("[joints.elbow]\nrange = [0, 170]\n", "outside the arm's joint limits 0° to 145°"),
        ("[joints.shrug]\nrange = [30, 10]\n", "lower 30 is above upper 10"),
        ("[workspace]\nw = [0, 1]\n", "unknown key 'w'"),
        ("max_speed = [\n", "not valid TOML"),
    ],
)
def test_bad_files_say_what_is_wrong(tmp_path, body, message):
    path = tmp_path / "limits.toml"
    path.write_text(body)
    with pytest.raises(LimitsError) as info:
        resolve_limits((load_limits(path), "limits.toml"))
    assert message in str(info.value) and "limits.toml" in str(info.value)
    assert "\n" not in str(info.value)


def test_unit_parsing():
    assert parse_quantity("1 rad", "angle") == pytest.approx(57.29577951308232)
    assert parse_quantity("12 cm", "length") == pytest.approx(0.12)
    assert parse_quantity("60 deg/s^2", "acceleration") == 60.0
    assert parse_quantity("400 °/s³", "jerk") == 400.0
    assert parse_quantity(30, "speed") == 30.0
    with pytest.raises(ValueError, match="not a number"):
        parse_quantity(True, "speed")


def test_overrides_and_a_range_outside_the_arm():
    lim = default_limits().with_values({"joints": {"side_lift": {"range": [0, 60]}},
                                        "max_speed": 15, "tolerance": "15 mm"})  # fmt: skip
    assert lim.rom_deg[joints.JOINT_NAMES.index("side-lift")].tolist() == [0.0, 60.0]
    assert np.all(lim.max_speed == 15) and lim.tolerance_cm == pytest.approx(1.5)
    assert lim.sources["max_speed"] == "command line"
    assert np.allclose(lim.inner_rom_deg[2], [5.0, 55.0])
    with pytest.raises(LimitsError, match="outside the arm's joint limits"):
        default_limits().with_values({"joints": {"elbow": {"range": [-20, 90]}}})
    with pytest.raises(LimitsError, match="unknown joint"):
        default_limits().with_values({"joints": {"knee": {"range": [0, 90]}}})
