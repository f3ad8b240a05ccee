"""No command ever loses a user's file: the one folder rule (``anmrehab.folders``), for every
command, as root and as another user.

For each command that writes a folder: ``--out`` the current folder (``.``), an empty name,
``..``, the home folder, a folder with a hidden file of the user's, and a folder holding the
command's inputs are refused (exit 2, one line, nothing changed); with ``--force`` the
command runs and every file of the user's is left byte-identical; and a second run on a
folder another run is writing is refused in one line.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import pytest

from anmrehab.folders import OUTPUTS, RECORD
from tests.hostile.conftest import TINY, check_refused, run_cli, snapshot
from tests.hostile.test_corpus import OUT_COMMANDS
from tests.hostile.test_nonroot import _as_user, _needs, _python, _user

#: The command each OUT_COMMANDS entry is, as folders.OUTPUTS names it.
COMMAND = {
    "learn": "anmrehab learn",
    "reproduce-world": "anmrehab reproduce world",
    "reproduce-toronto": "anmrehab reproduce toronto",
    "compare": "anmrehab compare",
    "plan": "anmrehab plan",
    "world": "anmrehab world",
    "trsp-synth": "anmrehab trsp synth",
    "trsp-cluster": "anmrehab trsp cluster",
    "trsp-match": "anmrehab trsp match",
}
#: Where each command's input is, if it reads one (a folder there holds it).
INPUT_FOLDER = {
    "learn": "{root}",
    "reproduce-toronto": "{trsp}",
    "plan": "{trsp}",
    "trsp-cluster": "{trsp}",
    "trsp-match": "{trsp}",
}
#: ``--out`` values no command may fill without --force, and what the refusal says.
CASES = {
    "dot": (".", "is the current folder"),
    "empty": ("", "empty folder name"),
    "dotdot": ("..", "holds the current folder"),
    "home": ("{home}", "is your home folder"),
    "hidden-file": ("{hidden}", "did not write (.env)"),
    "inputs": (None, "holds this command's input"),
}
#: A tiny learner for the commands that learn, so --force runs take seconds.
_FAST = {
    "learn": [a for k, v in TINY.items() for a in ("--set", f"{k}={v}")],
    # no range-of-motion margin: with the default 5° the synthetic P04's first stage is
    # refused (exit 3, docs/plan.md)
    "plan": ["--rom-margin", "0"],
}


def _user_files(folder: Path) -> None:
    """A folder as a user keeps it: a git repository, secrets, notes."""
    (folder / ".git").mkdir(parents=True)
    (folder / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    (folder / ".env").write_text("TOKEN=secret\n")
    (folder / "notes.txt").write_text("my notes\n")


@pytest.fixture
def work(tmp_path, monkeypatch):
    """A current folder and a home folder full of the user's files."""
    home = tmp_path / "home"
    cwd = tmp_path / "work"
    _user_files(home)
    _user_files(cwd)
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.chdir(cwd)
    return {"home": home, "work": cwd, "hidden": tmp_path / "hidden"}


def _argv(cmd: str, out: str, box, extra=()) -> list[str]:
    names = {k: str(v) for k, v in box.items()}
    return [a.format(**names) for a in OUT_COMMANDS[cmd]] + ["--out", out, *extra]


def _cases():
    for cmd in OUT_COMMANDS:
        for kind, (_out, expect) in CASES.items():
            if kind == "inputs" and cmd not in INPUT_FOLDER:
                continue
            yield pytest.param(cmd, kind, expect, id=f"{cmd}:{kind}")


@pytest.mark.parametrize(("cmd", "kind", "expect"), list(_cases()))
def test_refused_without_force(cmd, kind, expect, box, work, capsys):
    hidden = work["hidden"]
    hidden.mkdir()
    (hidden / ".env").write_text("TOKEN=secret\n")
    out = CASES[kind][0]
    if kind == "inputs":
        out = INPUT_FOLDER[cmd].format(root=box["root"], trsp=box["trsp"])
    out = out.format(home=work["home"], hidden=hidden)
    roots = [box["root"], work["home"].parent]
    check_refused(_argv(cmd, out, box), capsys, roots, expect)


def _own(cmd: str, name: str) -> bool:
    return name == RECORD or OUTPUTS[COMMAND[cmd]].owns(name)


@pytest.mark.parametrize("cmd", list(OUT_COMMANDS))
def test_force_writes_beside_the_users_files_and_keeps_them(cmd, box, work, capsys):
    before = snapshot(work["work"])
    argv = _argv(cmd, ".", box, ["--force", *_FAST.get(cmd, [])])
    if cmd != "world" and "--no-plot" not in argv and cmd != "trsp-synth":
        argv.append("--no-plot")
    runs = 2 if cmd in ("world", "trsp-match") else 1  # a second run replaces only its own
    for _ in range(runs):
        code, _out, err = run_cli(argv, capsys)
        assert code == 0, err
    after = snapshot(work["work"])
    for path, fingerprint in before.items():
        assert after.get(path) == fingerprint, f"{path} changed or went"
    new = {Path(p).relative_to(work["work"]).parts[0] for p in set(after) - set(before)}
    assert new and all(_own(cmd, n) for n in new), sorted(n for n in new if not _own(cmd, n))
    assert Path.cwd() == work["work"]
    record = json.loads((work["work"] / RECORD).read_text())
    assert COMMAND[cmd] in record["owners"]


HOLD = textwrap.dedent(
    """
    import sys, time
    from anmrehab.folders import check_output
    for command in sys.argv[2:]:
        check_output(sys.argv[1], command, force=True)
    print("held", flush=True)
    time.sleep(120)
    """
)


@pytest.fixture(scope="module")
def held(tmp_path_factory):
    """A folder whose lock another process holds, for every command."""
    out = tmp_path_factory.mktemp("held") / "out"
    proc = subprocess.Popen(
        [sys.executable, "-c", HOLD, str(out), *COMMAND.values()],
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout.readline().strip() == "held"
        yield out
    finally:
        proc.kill()
        proc.wait()


@pytest.mark.parametrize("cmd", list(OUT_COMMANDS))
def test_a_second_run_on_the_same_folder_is_refused(cmd, box, held, capsys):
    roots = [box["root"], held.parent]
    check_refused(_argv(cmd, str(held), box), capsys, roots, "another anmrehab run is writing")


# ------------------------------------------------------------------------ as another user
DRIVER = textwrap.dedent(
    """
    import contextlib, io, json, sys
    from anmrehab.cli import main
    results = []
    for argv in json.loads(sys.argv[1]):
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                main(argv)
                code = 0
            except SystemExit as exc:
                code = 0 if exc.code is None else exc.code
        results.append([code, err.getvalue()])
    print(json.dumps(results))
    """
)


@pytest.fixture(scope="module")
def users_place(box):
    """A current folder and home of the user nobody's, with its files, and the inputs."""
    if _user() is None:
        _needs("root and setpriv are needed to run as the user nobody")
    if _python() is None:
        _needs("no Python that the user nobody may run")
    root = Path(tempfile.mkdtemp(prefix="anmrehab-nobody-"))  # pytest's tmp is root's only
    root.chmod(0o755)
    (root / "inputs").mkdir()
    shutil.copy(box["W"], root / "inputs" / "good.csv")
    shutil.copy(box["W2"], root / "inputs" / "good2.csv")
    shutil.copytree(box["trsp"], root / "trsp")
    for name in ("home", "work", "hidden"):
        (root / name).mkdir()
    _user_files(root / "home")
    _user_files(root / "work")
    (root / "hidden" / ".env").write_text("TOKEN=secret\n")
    uid = _user()
    for p in [root, *root.rglob("*")]:
        os.chown(p, uid, uid, follow_symlinks=False)
    yield root
    shutil.rmtree(root, ignore_errors=True)


def test_as_another_user_every_case_is_refused_and_force_keeps_the_files(users_place):
    root = users_place
    inputs = root / "inputs"
    names = {"root": str(inputs), "W": str(inputs / "good.csv"), "W2": str(inputs / "good2.csv"),
             "trsp": str(root / "trsp")}  # fmt: skip
    cases, expects = [], []
    for cmd in OUT_COMMANDS:
        for kind, (out, expect) in CASES.items():
            if kind == "inputs":
                if cmd not in INPUT_FOLDER:
                    continue
                out = INPUT_FOLDER[cmd]
            out = out.format(home=root / "home", hidden=root / "hidden", **names)
            cases.append([a.format(**names) for a in OUT_COMMANDS[cmd]] + ["--out", out])
            expects.append((f"{cmd}:{kind}", expect))
    cases.append(["world", "--no-plot", "--out", ".", "--force"])
    expects.append(("world:force", None))
    before = snapshot(root)
    env_home = {"HOME": str(root / "home")}
    res = _as_user(
        [_python(), "-c", DRIVER, json.dumps(cases)], cwd=root / "work", timeout=600,
        env_extra=env_home,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr[-2000:]
    results = json.loads(res.stdout.splitlines()[-1])
    for (case, expect), (code, err) in zip(expects, results):
        lines = err.splitlines()
        if expect is None:
            assert code == 0, (case, err)
            continue
        assert code == 2 and len(lines) == 1, (case, err)
        assert expect.lower() in lines[0].lower() and "Traceback" not in err, (case, err)
    after = snapshot(root)
    for path, fingerprint in before.items():
        assert after.get(path) == fingerprint, f"{path} changed or went"
    new = {Path(p).relative_to(root).parts for p in set(after) - set(before)}
    new = {p for p in new if p[:2] not in (("home", ".cache"), ("home", ".config"))}  # caches
    assert new and all(parts[0] == "work" for parts in new), sorted(new)[:5]
