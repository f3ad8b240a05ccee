"""The one output-folder check (``anmrehab.folders``): what may be written where, and a folder
written whole."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest

from anmrehab.errors import OptionError
from anmrehab.folders import OUTPUTS, check_output, check_resume, owner_of, replace_folder


def test_a_new_folder_is_checked_and_not_left_behind(tmp_path):
    out = tmp_path / "a" / "b" / "c"
    assert check_output(out, "anmrehab learn") == out
    assert not (tmp_path / "a").exists()  # made for the probe, removed again


def test_an_empty_or_own_folder_passes_and_others_are_refused(tmp_path):
    own = tmp_path / "own"
    own.mkdir()
    (own / "run.json").write_text("{}")
    (own / "history.csv").write_text("")
    (own / ".history.csv.x.tmp").write_text("")  # an atomic write cut short: nobody's
    check_output(own, "anmrehab learn")
    with pytest.raises(OptionError, match="holds the results of `anmrehab learn`"):
        check_output(own, "anmrehab plan")
    (own / "notes.txt").write_text("")
    with pytest.raises(OptionError, match=r"did not write \(notes.txt\).*--force"):
        check_output(own, "anmrehab learn")
    check_output(own, "anmrehab learn", force=True)


def test_the_manifest_names_its_command(tmp_path):
    (tmp_path / "manifest.json").write_text('{"command": "anmrehab compare"}')
    assert owner_of(tmp_path) == "anmrehab compare"
    check_output(tmp_path, "anmrehab compare")
    with pytest.raises(OptionError, match="`anmrehab compare`"):
        check_output(tmp_path, "anmrehab reproduce world")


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


def _plan_writer(names):
    def write(folder):
        out = []
        for n in names:
            (folder / n).write_text(n)
            out.append(folder / n)
        return out

    return write


def test_replace_folder_drops_stale_files_and_keeps_others(tmp_path):
    out = tmp_path / "P"
    replace_folder(
        out, _plan_writer(["plan.json", "stage1_a.csv", "stage2_b.csv"]), "anmrehab plan"
    )
    (out / "notes.txt").write_text("mine")
    written = replace_folder(out, _plan_writer(["plan.json", "stage1_a.csv"]), "anmrehab plan")
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "plan.json", "stage1_a.csv"]
    assert written == [out / "plan.json", out / "stage1_a.csv"]
    assert (out / "notes.txt").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["P"]  # no temporary folder left


def test_replace_folder_in_place_when_the_parent_is_read_only(tmp_path, monkeypatch):
    out = tmp_path / "P"
    out.mkdir()
    (out / "plan.json").write_text("old")
    (out / "stage3_c.csv").write_text("old")
    (out / "notes.txt").write_text("mine")
    real = tempfile.mkdtemp

    def no_sibling(prefix="", dir=None, **kw):  # what a read-only parent does (even to root)
        if Path(dir) == tmp_path:
            raise PermissionError(13, "Permission denied", str(dir))
        return real(prefix=prefix, dir=dir, **kw)

    monkeypatch.setattr(tempfile, "mkdtemp", no_sibling)
    replace_folder(out, _plan_writer(["plan.json"]), "anmrehab plan")
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt", "plan.json"]
    assert (out / "plan.json").read_text() == "plan.json"


def test_a_failed_write_leaves_the_old_folder(tmp_path):
    out = tmp_path / "P"
    replace_folder(out, _plan_writer(["plan.json"]), "anmrehab plan")

    def broken(folder):
        (folder / "plan.json").write_text("new")
        raise RuntimeError("the plan failed half-way")

    with pytest.raises(RuntimeError):
        replace_folder(out, broken, "anmrehab plan")
    assert (out / "plan.json").read_text() == "plan.json"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["P"]
