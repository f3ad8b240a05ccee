"""The Trajectory type and its CSV reader/writer."""

import warnings

import numpy as np
import pytest

from anmrehab.data.trajectory import Trajectory, read_csv, resample, write_csv
from anmrehab.errors import ShapeError, TrajectoryError


def test_round_trip_with_and_without_time(tmp_path):
    rng = np.random.default_rng(0)
    tr = Trajectory(rng.normal(size=(7, 3)), dt=0.3, name="walk")
    for with_time in (True, False):
        path = write_csv(tr, tmp_path / f"w{with_time}.csv", with_time=with_time)
        back = read_csv(path, name="walk")
        assert np.array_equal(back.points, tr.points)  # repr() floats round-trip exactly
        assert back.dt == pytest.approx(0.3)
    assert read_csv(tmp_path / "wTrue.csv").name == "wTrue"


def test_column_order_is_free_and_dt_comes_from_t(tmp_path):
    (tmp_path / "a.csv").write_text("z,t,y,x\n3,0,2,1\n6,0.5,5,4\n9,1.0,8,7\n")
    tr = read_csv(tmp_path / "a.csv")
    assert tr.points.tolist() == [[1, 2, 3], [4, 5, 6], [7, 8, 9]]
    assert tr.dt == pytest.approx(0.5)


def test_non_uniform_time_is_resampled_with_a_warning(tmp_path):
    (tmp_path / "a.csv").write_text("t,x,y,z\n0,0,0,0\n0.1,1,0,0\n1.0,10,0,0\n")
    with pytest.warns(UserWarning, match="not uniform"):
        tr = read_csv(tmp_path / "a.csv")
    assert tr.dt == pytest.approx(0.5)
    assert tr.points[:, 0].tolist() == pytest.approx([0, 5, 10])


def test_points_are_read_only_and_validated():
    tr = Trajectory(np.zeros((3, 3)))
    with pytest.raises(ValueError):
        tr.points[0, 0] = 1.0
    with pytest.raises(ShapeError, match=r"\(N, 3\)"):
        Trajectory(np.zeros((3, 2)))
    with pytest.raises(TrajectoryError, match="row 1"):
        Trajectory([[0, 0, 0], [np.nan, 0, 0]])
    with pytest.raises(TrajectoryError, match="at least 2"):
        Trajectory(np.zeros((1, 3)))
    with pytest.raises(TrajectoryError, match="dt"):
        Trajectory(np.zeros((3, 3)), dt=0)


def test_resample_keeps_ends_and_duration():
    tr = Trajectory(np.array([[0, 0, 0], [1, 2, 3.0]]), dt=1.0)
    r = resample(tr, 5)
    assert r.n == 5 and r.duration == pytest.approx(1.0)
    assert r.points[:, 2].tolist() == pytest.approx([0, 0.75, 1.5, 2.25, 3])
    assert tr.resample(2) == Trajectory(tr.points, 1.0)
    with pytest.raises(TrajectoryError):
        resample(tr, 1)


@pytest.mark.parametrize(
    "text,line,match",
    [
        ("", None, "empty"),
        ("1,2,3\n4,5,6\n", 1, "no valid header.*add a header"),
        ("a,b,c\n1,2,3\n", 1, "no valid header"),
        ("x,y,z\n1,2,3\n4,5\n", 3, "2 column"),
        ("x,y,z\n1,2,3\n4,five,6\n", 3, "not a number: 'five'"),
        ("x,y,z\n1,2,3\n4,nan,6\n", 3, "NaN and inf"),
        ("x,y,z\n1,2,3\ninf,5,6\n", 3, "NaN and inf"),
        ("x,y,z\n1,2,3\n", None, "at least 2"),
        ("t,x,y,z\n0,1,2,3\n0.5,1,2,3\n0.5,1,2,3\n", 4, "does not increase"),
        ("t,x,y,z\n0,1,2,3\n-1,1,2,3\n", 3, "does not increase"),
    ],
)
def test_malformed_csv_names_file_and_line(tmp_path, text, line, match):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(TrajectoryError, match=match) as err:
            read_csv(path)
    assert err.value.path == str(path)
    assert err.value.line == line
    assert str(path) in str(err.value)
    if line is not None:
        assert f"line {line}" in str(err.value)


def test_missing_file_and_folder(tmp_path):
    with pytest.raises(TrajectoryError, match="no such file"):
        read_csv(tmp_path / "nope.csv")
    with pytest.raises(TrajectoryError, match="folder"):
        read_csv(tmp_path)


def test_write_is_atomic(tmp_path, monkeypatch):
    path = tmp_path / "a.csv"
    path.write_text("x,y,z\n0,0,0\n1,1,1\n")
    import anmrehab.atomic as atomic

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(atomic.os, "replace", boom)
    with pytest.raises(OSError):
        write_csv(Trajectory(np.ones((4, 3))), path)
    assert path.read_text() == "x,y,z\n0,0,0\n1,1,1\n"  # the old file is intact
    assert [p.name for p in tmp_path.iterdir()] == ["a.csv"]  # no temporary left behind


def test_written_files_get_normal_permissions(tmp_path):
    import os
    import stat

    path = write_csv(Trajectory(np.ones((3, 3))), tmp_path / "p.csv")
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~mask


def test_comment_lines_are_skipped_and_line_numbers_kept(tmp_path):
    path = tmp_path / "c.csv"
    path.write_text("# SYNTHETIC DATA\n# made by a test\nx,y,z\n0,0,0\n# a note\n1,2,3\n")
    assert read_csv(path).points.tolist() == [[0, 0, 0], [1, 2, 3]]
    path.write_text("# note\nx,y,z\n0,0,0\n1,oops,3\n")
    with pytest.raises(TrajectoryError) as err:
        read_csv(path)
    assert err.value.line == 4
