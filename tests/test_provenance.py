"""Provenance: the commit and whether the source differs from it, read with git; a record
that round-trips through JSON."""

import json
import shutil
import subprocess

import pytest

from anmrehab import __version__, provenance
from anmrehab.provenance import Provenance, collect, git_state

needs_git = pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")


def _git(root, *args):
    subprocess.run(["git", "-C", str(root), *args], check=True, capture_output=True)


@needs_git
def test_the_commit_and_a_dirty_source_are_read_from_the_checkout(tmp_path, monkeypatch):
    pkg = tmp_path / "src" / "anmrehab"
    pkg.mkdir(parents=True)
    (pkg / "x.py").write_text("x = 1\n")
    (tmp_path / "results.md").write_text("old\n")
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "-c", "user.name=t", "-c", "user.email=t@t", "add", ".")
    _git(tmp_path, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "c")
    head = subprocess.run(["git", "-C", str(tmp_path), "rev-parse", "HEAD"], check=True,
                          capture_output=True, text=True).stdout.strip()  # fmt: skip
    monkeypatch.setattr(provenance, "PACKAGE", pkg)
    assert git_state() == (head, False)
    (tmp_path / "results.md").write_text("new\n")  # results do not make the source dirty
    assert git_state() == (head, False)
    (pkg / "x.py").write_text("x = 2\n")
    assert git_state() == (head, True)


def test_outside_a_checkout_the_commit_is_unknown(tmp_path, monkeypatch):
    monkeypatch.setattr(provenance, "PACKAGE", tmp_path)
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path.parent))
    assert git_state() == (None, None)
    p = collect("anmrehab x", [0, 1], date="2026-01-01T00:00:00+00:00")
    assert p.commit is None and p.commit_text.startswith("unknown")


def test_collect_records_everything_and_round_trips():
    p = collect("anmrehab reproduce world --scale smoke", range(3))
    assert p.version == __version__ and p.seeds == (0, 1, 2) and p.date.endswith("+00:00")
    assert p.machine["cores"] >= 1 and p.machine["python"]
    back = Provenance.from_dict(json.loads(json.dumps(p.to_dict())))
    assert back == p
    labels = [k for k, _ in p.items()]
    assert labels == ["anmrehab", "commit", "date", "command", "machine", "seeds"]
    assert Provenance.from_dict({}).seeds_text == "none"
