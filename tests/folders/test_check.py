"""The one output-folder check (``anmrehab.folders.check_output``): what may be written where."""

from __future__ import annotations

import os

import pytest

from anmrehab.errors import OptionError
from anmrehab.folders import OUTPUTS, check_output, check_resume, owner_of, release
from anmrehab.folders.ownership import write_record


@pytest.fixture(autouse=True)
def _let_go(tmp_path):
    yield
    for p in [tmp_path, *tmp_path.rglob("*")]:
        release(p)


def test_a_new_folder_is_checked_and_not_left_behind(tmp_path):
    out = tmp_path / "a" / "b" / "c"
    assert check_output(out, "anmrehab learn") == out
    assert not (tmp_path / "a").exists()  # made for the probe, removed again


def test_an_empty_name_is_refused_even_with_force():
    for force in (False, True):
        with pytest.raises(OptionError, match="empty folder name"):
            check_output("", "anmrehab plan", force=force)


@pytest.mark.parametrize("where", [".", "..", "{cwd}", "{home}", "{above_home}", "/"])
def test_the_current_and_home_folders_and_those_above_need_force(tmp_path, monkeypatch, where):
    home = tmp_path / "home" / "me"
    cwd = home / "work"
    cwd.mkdir(parents=True)
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(cwd)
    out = where.format(cwd=cwd, home=home, above_home=home.parent)
    with pytest.raises(OptionError, match=r"(current|home) folder.*--force") as exc:
        check_output(out, "anmrehab plan")
    assert str(exc.value).count("\n") == 0


def test_a_folder_holding_an_input_needs_force(tmp_path):
    data = tmp_path / "data"
    data.mkdir()
    (data / "in.csv").write_text("x,y,z\n")
    write_record(data, "anmrehab learn", [])  # even a folder that is otherwise the command's
    with pytest.raises(OptionError, match=r"holds this command's input .*in\.csv"):
        check_output(data, "anmrehab learn", inputs=[data / "in.csv"])
    with pytest.raises(OptionError, match="input"):
        check_output(tmp_path, "anmrehab learn", inputs=[data / "in.csv"])  # deeper inside
    check_output(tmp_path / "other", "anmrehab learn", inputs=[data / "in.csv"])


def test_an_own_folder_passes_and_others_are_refused(tmp_path):
    own = tmp_path / "own"
    own.mkdir()
    (own / "run.json").write_text("{}")
    (own / "history.csv").write_text("")
    (own / ".history.csv.x.tmp").write_text("")  # an atomic write cut short: ours
    check_output(own, "anmrehab learn")
    with pytest.raises(OptionError, match="holds the results of `anmrehab learn`"):
        check_output(own, "anmrehab plan")
    (own / "notes.txt").write_text("")
    with pytest.raises(OptionError, match=r"did not write \(notes.txt\).*--force"):
        check_output(own, "anmrehab learn")
    check_output(own, "anmrehab learn", force=True)


@pytest.mark.parametrize("hidden", [".git", ".env", ".DS_Store"])
def test_hidden_files_are_a_users_too(tmp_path, hidden):
    (tmp_path / "plan.json").write_text("{}")
    (tmp_path / hidden).mkdir() if hidden == ".git" else (tmp_path / hidden).write_text("x")
    with pytest.raises(OptionError, match=rf"did not write \({hidden}\)"):
        check_output(tmp_path, "anmrehab plan")
    check_output(tmp_path, "anmrehab plan", force=True)


def test_force_never_replaces_a_foreign_file_with_a_name_the_command_writes(tmp_path):
    (tmp_path / "shrug.csv").write_text("my own shrug\n")
    (tmp_path / "notes.csv").write_text("my notes\n")
    with pytest.raises(OptionError, match="did not write"):
        check_output(tmp_path, "anmrehab world")
    with pytest.raises(OptionError, match=r"shrug\.csv is not `anmrehab world`'s own.*move it"):
        check_output(tmp_path, "anmrehab world", force=True)
    (tmp_path / "shrug.csv").unlink()
    check_output(tmp_path, "anmrehab world", force=True)  # notes.csv is not a world name


def test_a_record_makes_a_folder_a_commands_own(tmp_path):
    (tmp_path / "shrug.csv").write_text("written by world\n")
    write_record(tmp_path, "anmrehab world", ["shrug.csv"])
    check_output(tmp_path, "anmrehab world")
    assert owner_of(tmp_path) == "anmrehab world"
    with pytest.raises(OptionError, match="holds the results of `anmrehab world`"):
        check_output(tmp_path, "anmrehab trsp match")


def test_the_manifest_names_its_command(tmp_path):
    (tmp_path / "manifest.json").write_text('{"command": "anmrehab compare"}')
    assert owner_of(tmp_path) == "anmrehab compare"
    check_output(tmp_path, "anmrehab compare")
    with pytest.raises(OptionError, match="`anmrehab compare`"):
        check_output(tmp_path, "anmrehab reproduce world")


def test_a_commands_names_without_its_marker_are_a_half_run(tmp_path):
    (tmp_path / "history.csv").write_text("cycle,best_dtw,level\n")
    with pytest.raises(OptionError, match=r"no run\.json: .*not written by a finished"):
        check_output(tmp_path, "anmrehab learn")


def test_every_output_has_its_marker_among_its_names():
    for output in OUTPUTS.values():
        assert output.marker is None or output.owns(output.marker), output.command


def test_resume_needs_the_marker(tmp_path):
    with pytest.raises(OptionError, match="no such folder"):
        check_resume(tmp_path / "nowhere", "anmrehab learn")
    with pytest.raises(OptionError, match=r"no run\.json"):
        check_resume(tmp_path, "anmrehab learn")
    (tmp_path / "run.json").write_text("{}")
    assert check_resume(tmp_path, "anmrehab learn") == tmp_path


def test_the_check_leaves_the_folder_as_it_was(tmp_path):
    (tmp_path / "a.txt").write_text("x")
    before = sorted(os.listdir(tmp_path))
    with pytest.raises(OptionError):
        check_output(tmp_path, "anmrehab plan")
    check_output(tmp_path, "anmrehab plan", force=True)
    assert sorted(os.listdir(tmp_path)) == before
