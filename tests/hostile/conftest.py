"""What the hostile-input corpus shares: the data it attacks with, and the one check.

:func:`check_refused` runs ``anmrehab ARGV`` in this process and asserts what every hostile
case must give: exit status 2, one line on stderr (``anmrehab: error: …`` naming the problem),
no traceback, and every file that existed before byte-identical afterwards, with no new file.
The session's data (:func:`box`) is made once: trajectories good and bad, a tiny synthetic
TRSP tree, a finished learning run, a finished smoke reproduction, folders of other commands,
links that loop, a pipe.
"""

from __future__ import annotations

import hashlib
import http.server
import json
import os
import shutil
import socket
import stat
import threading
from pathlib import Path

import numpy as np
import pytest

from anmrehab.anm import ANMParams
from anmrehab.cli import main
from anmrehab.learning import learn_run
from tests.helpers import run_cli

__all__ = ["TINY", "box", "check_refused", "endpoints", "repro", "repro_edited", "run_cli"]

#: The reduced ANM of the corpus's learning runs.
TINY = dict(n_subnets=2, neurons_per_subnet=6, n_high_level=2, block=2)


def snapshot(*roots: Path) -> dict[str, tuple]:
    """Every entry under ``roots`` (links not followed): its kind and its bytes' digest."""
    out = {}
    for root in roots:
        for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
            for name in dirnames + filenames:
                p = Path(dirpath) / name
                st = os.lstat(p)
                if stat.S_ISLNK(st.st_mode):
                    out[str(p)] = ("link", os.readlink(p))
                elif stat.S_ISREG(st.st_mode):
                    out[str(p)] = ("file", hashlib.blake2b(p.read_bytes()).hexdigest())
                else:
                    out[str(p)] = ("dir" if stat.S_ISDIR(st.st_mode) else "other",)
    return out


def check_refused(argv, capsys, roots, expect: str | None = None) -> str:
    """Assert the contract of a hostile case (module docstring); return the stderr line."""
    before = snapshot(*roots)
    code, out, err = run_cli(argv, capsys)
    lines = err.splitlines()
    assert code == 2, f"exit {code}; stderr: {err!r}; stdout: {out[-300:]!r}"
    assert len(lines) == 1, f"expected one stderr line, got {len(lines)}: {err!r}"
    assert lines[0].startswith("anmrehab: error: "), err
    assert "Traceback" not in err and "Error:" not in lines[0].split("error: ", 1)[1][:40]
    if expect is not None:
        assert expect.lower() in lines[0].lower(), f"{expect!r} not in {lines[0]!r}"
    after = snapshot(*roots)
    changed = sorted(k for k in before if before[k] != after.get(k))
    added = sorted(set(after) - set(before))
    assert not changed, f"files changed or removed: {changed[:5]}"
    assert not added, f"files added: {added[:5]}"
    return lines[0]


def _csv(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _points(n: int, scale: float = 0.2) -> str:
    t = np.linspace(0.0, 1.0, n)
    rows = "\n".join(f"{scale * np.sin(3 * v):.6f},{0.1 * v:.6f},{0.05 * v:.6f}" for v in t)
    return "x,y,z\n" + rows + "\n"


@pytest.fixture(scope="session")
def box(tmp_path_factory, tiny_trsp) -> dict[str, Path]:
    """The corpus's data, made once (see the module docstring); cases must leave it as is."""
    root = tmp_path_factory.mktemp("hostile")
    d: dict[str, Path] = {"root": root}
    # trajectories
    d["W"] = _csv(root / "good.csv", _points(12))
    d["W2"] = _csv(root / "good2.csv", _points(10, 0.1))
    bad = {
        "empty": "",
        "blank": "\n\n# only a comment\n",
        "numbers_first": "1,2,3\n4,5,6\n",
        "no_xyz": "a,b,c\n1,2,3\n4,5,6\n",
        "dup_column": "x,x,z\n1,2,3\n4,5,6\n",
        "short_row": "x,y,z\n1,2,3\n4,5\n",
        "text_cell": "x,y,z\n1,2,3\n4,five,6\n",
        "underscore": "x,y,z\n1_0,2,3\n4,5,6\n",
        "fullwidth": "x,y,z\n１,2,3\n4,5,6\n",
        "arabic_digits": "x,y,z\n١٢,2,3\n4,5,6\n",
        "hex": "x,y,z\n0x10,2,3\n4,5,6\n",
        "nan": "x,y,z\n1,2,3\nnan,5,6\n",
        "inf": "x,y,z\n1,2,3\n4,-inf,6\n",
        "overflow": "x,y,z\n1,2,3\n4,1e999,6\n",
        "one_point": "x,y,z\n1,2,3\n",
        "dup_time": "t,x,y,z\n0,1,2,3\n0.6,1,2,3\n0.6,1,2,3\n",
        "back_time": "t,x,y,z\n0,1,2,3\n0.6,1,2,3\n0.3,1,2,3\n",
        "huge": "x,y,z\n1.7e308,0,0\n-1.7e308,1,1\n0,0,0\n",
        "huge_one_axis": "x,y,z\n1e308,0,0\n0,0,0\n1e308,1,1\n",
        "twenty_rows": _points(20),
    }
    for name, text in bad.items():
        d[name] = _csv(root / f"{name}.csv", text)
    d["latin1"] = root / "latin1.csv"
    d["latin1"].write_bytes("x,y,z\n1,2,3\n4,5,6 é\n".encode("latin-1"))
    d["big_file"] = root / "big_file.csv"
    d["big_file"].write_text("x,y,z\n" + "# padding to make the file large\n" * 200_000 + "1,2,3\n")
    d["fifo"] = root / "pipe.csv"
    os.mkfifo(d["fifo"])
    d["dir_csv"] = root / "folder.csv"
    d["dir_csv"].mkdir()
    # paths that cannot be folders
    d["file"] = _csv(root / "f.txt", "an ordinary file\n")
    (root / "l1").symlink_to(root / "l2")
    (root / "l2").symlink_to(root / "l1")
    d["loop"] = root / "l1"
    d["dangling"] = root / "dangling"
    d["dangling"].symlink_to(root / "nowhere-at-all")
    # folders holding someone's files
    d["foreign"] = root / "notes"
    d["foreign"].mkdir()
    _csv(d["foreign"] / "notes.txt", "my own notes\n")
    d["half_run"] = root / "half_run"
    d["half_run"].mkdir()
    _csv(d["half_run"] / "history.csv", "cycle,best_dtw,level\n")
    _csv(d["half_run"] / "learned.csv", "t,x,y,z\n")
    d["compare_dir"] = root / "compare_dir"
    d["compare_dir"].mkdir()
    (d["compare_dir"] / "manifest.json").write_text(json.dumps({"command": "anmrehab compare"}))
    d["runs_only"] = root / "runs_only"
    (d["runs_only"] / "runs").mkdir(parents=True)
    d["bad_manifest"] = root / "bad_manifest"
    d["bad_manifest"].mkdir()
    (d["bad_manifest"] / "manifest.json").write_text('{"command": "anmrehab reproduce world", ')
    # a tiny TRSP tree, and broken copies of one trial
    d["trsp"] = tiny_trsp
    # a finished learning run (cartesian) and a checkpoint that is not one
    d["run"] = root / "run"
    learn_run(
        d["W"], d["W2"], kind="cartesian", cycles=2, seed=0, out=d["run"],
        params=ANMParams(**TINY), plot=False,
    )  # fmt: skip
    d["not_ckpt"] = _csv(root / "not_a_checkpoint.npz", "not a zip file\n")
    d["bad_run"] = root / "bad_run"
    d["bad_run"].mkdir()
    _csv(d["bad_run"] / "run.json", "{ cut short")
    d["zero_run"] = root / "zero_run"
    d["zero_run"].mkdir()
    (d["zero_run"] / "run.json").symlink_to("/dev/zero")
    # limits files
    d["latin1_toml"] = root / "latin1.toml"
    d["latin1_toml"].write_bytes("max_speed = 20 # é\n".encode("latin-1"))
    d["bad_toml"] = _csv(root / "bad.toml", "max_speed = = 3\n")
    d["odd_toml"] = _csv(root / "odd.toml", "max_sped = 3\n")
    return d


@pytest.fixture(scope="session")
def repro(box, tmp_path_factory) -> Path:
    """A finished ``reproduce world --scale smoke --seeds 1`` folder."""
    out = tmp_path_factory.mktemp("repro") / "world"
    main_args = ["reproduce", "world", "--scale", "smoke", "--seeds", "1", "--workers", "1"]
    try:
        main([*main_args, "--no-plot", "--out", str(out)])
    except SystemExit as exc:  # pragma: no cover - a broken fixture
        assert not exc.code, exc
    return out


@pytest.fixture(scope="session")
def repro_edited(repro, tmp_path_factory) -> Path:
    """A copy of :func:`repro` with one record's seed edited."""
    out = tmp_path_factory.mktemp("edited") / "world"
    shutil.copytree(repro, out)
    rec_path = sorted((out / "runs" / "adaptive").glob("*.json"))[0]
    rec = json.loads(rec_path.read_text())
    rec["spec"]["seed"] = 5
    rec_path.write_text(json.dumps(rec))
    return out


class _Servers:
    """Local endpoints that are not Dask schedulers: a silent listener, an HTTP server (the
    standard library's), one that greets with a banner of its own; and a closed port."""

    def __init__(self):
        self.socks = []
        self.ports = {}
        self.http = http.server.ThreadingHTTPServer(
            ("127.0.0.1", 0), http.server.SimpleHTTPRequestHandler
        )
        self.ports["http"] = self.http.server_address[1]
        threading.Thread(target=self.http.serve_forever, daemon=True).start()
        for kind in ("silent", "banner"):
            s = socket.socket()
            s.bind(("127.0.0.1", 0))
            s.listen(8)
            self.socks.append(s)
            self.ports[kind] = s.getsockname()[1]
            threading.Thread(target=self._serve, args=(s, kind), daemon=True).start()
        free = socket.socket()
        free.bind(("127.0.0.1", 0))
        self.ports["closed"] = free.getsockname()[1]
        free.close()
        self.conns = []

    def _serve(self, s, kind):
        while True:
            try:
                c, _ = s.accept()
            except OSError:
                return
            self.conns.append(c)
            if kind == "banner":
                c.sendall(b"SSH-2.0-OpenSSH_9.2p1 Debian-2\r\n")

    def close(self):
        self.http.shutdown()
        for s in self.socks + self.conns:
            s.close()


@pytest.fixture(scope="session")
def endpoints():
    """``{"silent"|"http"|"banner"|"closed": port}`` on 127.0.0.1."""
    servers = _Servers()
    yield servers.ports
    servers.close()
