"""A folder written whole (``anmrehab.folders.replace_folder``): no stale file of an earlier
run survives, nothing foreign is touched, and a failure leaves the folder as it was."""

from __future__ import annotations

import os

import pytest

from anmrehab.errors import OptionError
from anmrehab.folders import OUTPUTS, RECORD, check_output, contents, note_written, replace_folder
from anmrehab.folders.lock import held


def _writer(names, *, fail_after=None):
    def write(folder):
        out = []
        for k, n in enumerate(names):
            if fail_after is not None and k == fail_after:
                raise OSError(28, "No space left on device")
            (folder / n).write_text(n)
            out.append(folder / n)
        return out

    return write


def _visible(folder):
    return sorted(n for n in os.listdir(folder) if not n.startswith("."))


def test_stale_files_go_and_foreign_files_stay(tmp_path):
    out = tmp_path / "P"
    replace_folder(out, _writer(["plan.json", "stage1_a.csv", "stage2_b.csv"]), "anmrehab plan")
    (out / "notes.txt").write_text("mine")
    (out / ".git").mkdir()
    (out / ".git" / "HEAD").write_text("ref")
    written = replace_folder(out, _writer(["plan.json", "stage1_a.csv"]), "anmrehab plan")
    assert _visible(out) == ["notes.txt", "plan.json", "stage1_a.csv"]
    assert written == [out / "plan.json", out / "stage1_a.csv"]
    assert (out / "notes.txt").read_text() == "mine"
    assert (out / ".git" / "HEAD").read_text() == "ref"
    assert sorted(os.listdir(tmp_path)) == ["P"]  # no staging folder left beside it
    assert sorted(os.listdir(out)) == [".anmrehab.json", ".git", *_visible(out)]


def test_the_record_lists_what_was_written(tmp_path):
    replace_folder(tmp_path / "P", _writer(["plan.json", "plan.md"]), "anmrehab plan")
    c = contents(tmp_path / "P", OUTPUTS["anmrehab plan"])
    assert set(c.own) == {RECORD, "plan.json", "plan.md"} and not c.foreign


def test_kept_stale_files_survive_when_asked(tmp_path):
    out = tmp_path / "M"
    replace_folder(out, _writer(["match_a.csv"]), "anmrehab trsp match", drop_stale=False)
    replace_folder(out, _writer(["match_b.csv"]), "anmrehab trsp match", drop_stale=False)
    assert _visible(out) == ["match_a.csv", "match_b.csv"]


@pytest.mark.parametrize("foreign", [False, True])
def test_a_failure_while_writing_leaves_the_folder_as_it_was(tmp_path, foreign):
    out = tmp_path / "P"
    replace_folder(out, _writer(["plan.json", "plan.md"]), "anmrehab plan")
    if foreign:
        (out / "notes.txt").write_text("mine")
    before = {n: (out / n).read_bytes() for n in os.listdir(out) if (out / n).is_file()}
    with pytest.raises(OSError, match="No space"):
        replace_folder(out, _writer(["plan.json", "x.csv"], fail_after=1), "anmrehab plan")
    after = {n: (out / n).read_bytes() for n in os.listdir(out) if (out / n).is_file()}
    assert after == before
    assert sorted(os.listdir(tmp_path)) == ["P"]
    assert not [n for n in os.listdir(out) if n.startswith(".anmrehab-")]


def test_the_current_folder_is_written_in_place_and_keeps_everything_else(tmp_path, monkeypatch):
    (tmp_path / ".git").mkdir()
    (tmp_path / ".env").write_text("SECRET=1")
    (tmp_path / "notes.txt").write_text("mine")
    monkeypatch.chdir(tmp_path)
    check_output(".", "anmrehab plan", force=True)
    replace_folder(".", _writer(["plan.json", "plan.md"]), "anmrehab plan")
    replace_folder(".", _writer(["plan.json"]), "anmrehab plan")
    assert sorted(os.listdir(tmp_path)) == [
        ".anmrehab.json",
        ".env",
        ".git",
        "notes.txt",
        "plan.json",
    ]
    assert (tmp_path / ".env").read_text() == "SECRET=1"
    assert os.getcwd() == str(tmp_path)


def test_a_foreign_file_that_appears_meanwhile_stops_the_write(tmp_path):
    out = tmp_path / "P"
    out.mkdir()
    (out / "notes.txt").write_text("mine")

    def write(folder):
        (out / "plan.md").write_text("a user's, made while the plan was learning")
        (folder / "plan.md").write_text("ours")
        return [folder / "plan.md"]

    with pytest.raises(OptionError, match=r"plan\.md appeared there.*nothing was replaced"):
        replace_folder(out, write, "anmrehab plan")
    assert (out / "plan.md").read_text().startswith("a user's")


def test_the_lock_is_let_go_after_the_write(tmp_path):
    check_output(tmp_path / "P", "anmrehab plan")
    assert held(tmp_path / "P")
    replace_folder(tmp_path / "P", _writer(["plan.json"]), "anmrehab plan")
    assert not held(tmp_path / "P")


def test_a_resumable_command_records_its_own_files(tmp_path):
    (tmp_path / "run.json").write_text("{}")
    (tmp_path / "history.csv").write_text("")
    (tmp_path / "mine.txt").write_text("")
    note_written(tmp_path, "anmrehab learn")
    c = contents(tmp_path, OUTPUTS["anmrehab learn"])
    assert set(c.foreign) == {"mine.txt"}
    assert {"run.json", "history.csv"} <= set(c.own)
