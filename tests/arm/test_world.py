"""The Artificial World: the 15 combinations, their profiles, random movements, the CLI."""

import numpy as np
import pytest

from anmrehab.arm import movements as mv
from anmrehab.arm.joints import MOTOR_RANGES
from anmrehab.arm.kinematics import forward, workspace_bounds
from anmrehab.cli import main
from anmrehab.data.trajectory import read_csv
from anmrehab.errors import OptionError

PRESETS = {"shrug": 25.0, "swing": 45.0, "side-lift": 80.0, "up-lift": 90.0}


def test_fifteen_combinations_in_canonical_order():
    combos = mv.combinations()
    assert len(combos) == 15
    assert [len(c) for c in combos] == [1] * 4 + [2] * 6 + [3] * 4 + [4]
    assert len(set(combos)) == 15
    for c in combos:
        assert list(c) == sorted(c, key=mv.MOVEMENTS.index)
    assert mv.MOVEMENTS == ("shrug", "swing", "side-lift", "up-lift")


def test_names_join_movements_with_plus():
    names = list(mv.world_dataset())
    assert names[:4] == ["shrug", "swing", "side-lift", "up-lift"]
    assert "shrug+swing" in names and names[-1] == "shrug+swing+side-lift+up-lift"
    assert len(set(names)) == 15


def test_each_trajectory_has_50_points_every_300_ms():
    for name, traj in mv.world_dataset().items():
        assert traj.name == name
        assert traj.points.shape == (50, 3) and traj.dt == 0.3
        np.testing.assert_allclose(traj.times[-1], 14.7)
        lo, hi = workspace_bounds()
        assert (traj.points >= lo).all() and (traj.points <= hi).all()


@pytest.mark.parametrize("combo", mv.combinations(), ids=mv.combination_name)
def test_presets_are_reached_at_the_peak_and_the_rest_stays_still(combo):
    a = mv.angle_profiles(combo)
    assert a.shape == (50, 4)
    for i, m in enumerate(mv.MOVEMENTS):
        if m in combo:
            assert a[:, i].max() == pytest.approx(PRESETS[m], abs=1e-12)
            assert int(np.argmax(a[:, i])) == 24  # the peak, t = 7.2 s
            assert a[0, i] == 0.0 and a[-1, i] == 0.0  # out and back, from rest to rest
            assert (a[:, i] >= 0).all()
        else:
            np.testing.assert_array_equal(a[:, i], 0.0)
    assert forward(a).n_clipped == 0


def test_profile_is_minimum_jerk_out_and_back():
    t = mv.DT * np.arange(50)
    a = mv.angle_profiles("up-lift")[:, 3]
    onset, duration = mv.TIMING
    tau = 1 - np.abs(2 * (t - onset) / duration - 1)
    inside = (t >= onset) & (t <= onset + duration)
    expected = np.where(inside, 90 * (10 * tau**3 - 15 * tau**4 + 6 * tau**5), 0.0)
    np.testing.assert_allclose(a, expected, atol=1e-12)
    # symmetric about the peak
    np.testing.assert_allclose(a[24 - 20 : 24], a[24 + 20 : 24 : -1], atol=1e-12)


def test_amplitudes_and_timings_override_the_presets():
    a = mv.angle_profiles(
        "shrug+up-lift", amplitudes={"shrug": 10.0}, timings={"up-lift": (0.0, 6.0)}
    )
    assert a[:, 0].max() == pytest.approx(10.0)
    assert int(np.argmax(a[:, 3])) == 10 and a[21:, 3].max() == 0.0
    with pytest.raises(OptionError, match="working range"):
        mv.angle_profiles("shrug", amplitudes={"shrug": 60.0})
    with pytest.raises(OptionError, match="window"):
        mv.angle_profiles("shrug", timings={"shrug": (10.0, 6.0)})
    with pytest.raises(OptionError, match="does not move"):
        mv.angle_profiles("shrug", amplitudes={"swing": 10.0})


def test_parse_combo_is_canonical_and_suggests_the_closest_name():
    assert mv.parse_combo("swing+shrug") == ("shrug", "swing")
    assert mv.parse_combo(["up-lift", "shrug"]) == ("shrug", "up-lift")
    assert mv.world_trajectory(("swing", "shrug")).name == "shrug+swing"
    with pytest.raises(OptionError, match="did you mean 'shrug\\+swing'"):
        mv.parse_combo("shrug+swign")
    with pytest.raises(OptionError, match="did you mean 'side-lift'"):
        mv.parse_combo("sidelift")
    with pytest.raises(OptionError):
        mv.parse_combo("")


def test_random_movement_is_deterministic_for_a_seed_and_differs_across_seeds():
    n1, a1, t1 = mv.random_movement(np.random.default_rng(7))
    n2, a2, t2 = mv.random_movement(np.random.default_rng(7))
    assert n1 == n2 and t1 == t2
    np.testing.assert_array_equal(a1, a2)
    draws = [mv.random_movement(np.random.default_rng(s)) for s in range(12)]
    assert len({d[0] for d in draws}) > 3  # different combinations
    assert len({d[1].tobytes() for d in draws}) == 12  # all different profiles


def test_random_movements_stay_inside_the_working_ranges():
    rng = np.random.default_rng(3)
    for _ in range(200):
        name, angles, traj = mv.random_movement(rng)
        assert angles.shape == (50, 4) and traj.points.shape == (50, 3) and traj.name == name
        assert (angles >= 0).all() and (angles <= MOTOR_RANGES[:, 1]).all()
        assert forward(angles).n_clipped == 0
        moving = mv.parse_combo(name)
        for i, m in enumerate(mv.MOVEMENTS):
            assert (angles[:, i].max() > 0) == (m in moving)
        np.testing.assert_array_equal(traj.points, forward(angles).points)


def test_random_movement_needs_a_generator():
    with pytest.raises(OptionError, match="default_rng"):
        mv.random_movement(42)


def test_cli_writes_15_csvs_and_the_figures(tmp_path, capsys):
    out = tmp_path / "world"
    main(["world", "--out", str(out)])
    csvs = sorted(out.glob("*.csv"))
    assert len(csvs) == 15
    assert {p.stem for p in csvs} == set(mv.world_dataset())
    back = read_csv(out / "shrug+swing.csv")
    np.testing.assert_allclose(back.points, mv.world_trajectory("shrug+swing").points, atol=0)
    assert back.dt == pytest.approx(0.3) and len(back) == 50
    for png in ("world_paths.png", "world_angles.png"):
        data = (out / png).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    printed = capsys.readouterr().out
    assert "shrug+swing+side-lift+up-lift" in printed and "wrote 15 CSV" in printed


def test_cli_servo_mode(tmp_path, capsys):
    main(["world", "--out", str(tmp_path), "--servo", "--no-plot"])
    assert len(list(tmp_path.glob("*.csv"))) == 15 and not list(tmp_path.glob("*.png"))
    back = read_csv(tmp_path / "up-lift.csv")
    kin = mv.world_trajectory("up-lift").points
    assert 0 < np.abs(back.points - kin).max() < 1.5e-3
    assert "servo dev (mm)" in capsys.readouterr().out


def test_cli_rejects_a_file_as_the_output_folder(tmp_path, capsys):
    f = tmp_path / "taken"
    f.write_text("x")
    with pytest.raises(SystemExit) as exc:
        main(["world", "--out", str(f)])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("anmrehab: error: --out") and "folder" in err[0]


def test_cli_needs_out(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["world"])
    assert exc.value.code == 2
    assert "--out" in capsys.readouterr().err
