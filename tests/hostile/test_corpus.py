"""The hostile-input corpus: every case is refused with exit status 2, one stderr line that
names the problem, no traceback, and no file changed, added or removed (``check_refused``).

Classes: output paths (every command × paths that cannot be its folder), input files (every
malformed, oversized or non-regular trajectory, as ``learn`` and ``dtw`` read them), options
and parameters (out of range, unknown, too large for memory), folders holding other results
(another command's, half a run, edited records), TRSP data (broken trials, over the frame
limit), Dask endpoints that are not schedulers, and usage errors.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from anmrehab import cluster
from tests.helpers import assert_family
from tests.hostile.conftest import check_refused

# ----------------------------------------------------------------------------- output paths
#: Each command with --out, with its other options valid (and cheap).
OUT_COMMANDS = {
    "learn": ["learn", "--input", "{W}", "--target", "{W2}", "--task", "cartesian",
              "--cycles", "2"],
    "reproduce-world": ["reproduce", "world", "--scale", "smoke", "--seeds", "1",
                        "--workers", "1"],
    "reproduce-toronto": ["reproduce", "toronto", "--scale", "smoke", "--seeds", "1",
                          "--workers", "1", "--trsp", "{trsp}"],
    "compare": ["compare", "--scale", "smoke", "--seeds", "1", "--workers", "1"],
    "plan": ["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L", "--scale",
             "smoke", "--trsp", "{trsp}"],
    "world": ["world", "--no-plot"],
    "trsp-synth": ["trsp", "synth", "--profile", "tiny"],
    "trsp-cluster": ["trsp", "cluster", "{trsp}"],
    "trsp-match": ["trsp", "match", "{trsp}", "--movement", "Fwr_Bck", "--side", "L"],
}  # fmt: skip

#: Paths that cannot be a command's output folder, and what the refusal says.
OUT_PATHS = {
    "file-in-the-path": ("{file}/sub", ("out-file", "f.txt")),
    "a-file": ("{file}", ("out-file", "f.txt")),
    "a-device-in-the-path": ("/dev/null/sub", ("out-file", "/dev/null")),
    "proc": ("/proc/anmrehab-hostile", ("out-cannot-create", "/proc")),
    "300-char-name": ("{TMP}/" + "a" * 300, ("out-long-name", "aaaa")),
    "link-loop": ("{loop}", ("out-link", "l1")),
    "below-a-link-loop": ("{loop}/sub", ("out-link-loop", "l1")),
    "dangling-link": ("{dangling}", ("out-link", "dangling")),
    "foreign-files": ("{foreign}", ("out-foreign", "notes.txt")),
    "another-commands-folder": (None, ("out-other-command", "")),
}


def _cases_out():
    for cmd, argv in OUT_COMMANDS.items():
        for kind, (path, expect) in OUT_PATHS.items():
            if path is None:  # another command's results: a learn run, or for learn a compare
                path = "{compare_dir}" if cmd == "learn" else "{run}"
            yield pytest.param([*argv, "--out", path], expect, id=f"{cmd}:{kind}")


# ----------------------------------------------------------------------------- input files
#: Trajectory files that must be refused, and what the refusal says.
INPUTS = {
    "missing": ("{TMP}/missing.csv", ("no-file", "missing.csv")),
    "dev-zero": ("/dev/zero", ("not-regular", "a device")),
    "fifo": ("{fifo}", ("not-regular", "a pipe")),
    "empty": ("{empty}", ("empty", "empty.csv")),
    "only-comments": ("{blank}", ("empty", "blank.csv")),
    "numbers-first": ("{numbers_first}", ("header", "add a header")),
    "no-xyz": ("{no_xyz}", ("header", "'a,b,c'")),
    "duplicate-column": ("{dup_column}", ("header", "'x,x,z'")),
    "short-row": ("{short_row}", ("columns", "line 3")),
    "text-cell": ("{text_cell}", ("not-a-number", "'five'")),
    "underscore-1_0": ("{underscore}", ("not-a-number", "'1_0'")),
    "fullwidth-digit": ("{fullwidth}", ("not-a-number", "line 2")),
    "arabic-digits": ("{arabic_digits}", ("not-a-number", "line 2")),
    "hex": ("{hex}", ("not-a-number", "'0x10'")),
    "nan": ("{nan}", ("not-finite", "line 3")),
    "inf": ("{inf}", ("not-finite", "line 3")),
    "1e999": ("{overflow}", ("not-finite", "line 3")),
    "one-point": ("{one_point}", ("too-few", "1 point")),
    "duplicate-time": ("{dup_time}", ("time-order", "time 0.6")),
    "time-goes-back": ("{back_time}", ("time-order", "time 0.3")),
    "not-utf8": ("{latin1}", ("not-utf8", "latin1.csv")),
    "over-the-byte-limit": ("{big_file}", ("too-big", "big_file.csv")),
    "near-float-max": ("{huge}", ("too-large", "1.7e+308")),
}
_MAX_ROWS = {"over-the-row-limit": ("{twenty_rows}", ("row-limit", "limit of 10 "))}


def _cases_inputs():
    learn = ["learn", "--task", "cartesian", "--cycles", "2", "--out", "{OUT}"]
    for kind, (path, expect) in {**INPUTS, **_MAX_ROWS}.items():
        extra = ["--max-rows", "10"] if kind in _MAX_ROWS else []
        yield pytest.param(["dtw", path, "{W}", *extra], expect, id=f"dtw-a:{kind}")
        yield pytest.param(
            [*learn, "--input", "{W}", "--target", path, *extra], expect, id=f"learn-target:{kind}"
        )
    for kind in ("missing", "dev-zero", "fifo", "underscore-1_0", "nan", "near-float-max"):
        path, expect = INPUTS[kind]
        yield pytest.param(["dtw", "{W}", path], expect, id=f"dtw-b:{kind}")
        yield pytest.param(
            [*learn, "--input", path, "--target", "{W}"], expect, id=f"learn-input:{kind}"
        )
    folder = ("not-regular", "folder.csv")
    yield pytest.param(["dtw", "{dir_csv}", "{W}"], folder, id="dtw-a:folder")
    yield pytest.param(
        [*learn, "--input", "{W}", "--target", "{dir_csv}"], folder, id="learn:folder"
    )
    yield pytest.param(
        ["dtw", "{huge_one_axis}", "{W}"], "too large for DTW", id="dtw:overflowing-sum"
    )
    yield pytest.param(
        ["learn", "--task", "arm", "--cycles", "2", "--out", "{OUT}", "--input", "{W}",
         "--target", "{huge}"],
        "too large for DTW", id="learn-arm:near-float-max-target",
    )  # fmt: skip


# ----------------------------------------------------------------------------- options
_L = ["learn", "--input", "{W}", "--target", "{W2}", "--task", "cartesian", "--out", "{OUT}"]
_RW = ["reproduce", "world", "--out", "{OUT}"]
_P = ["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L", "--scale", "smoke",
      "--trsp", "{trsp}", "--out", "{OUT}"]  # fmt: skip
OPTIONS = {
    "learn:no-out": (["learn", "--input", "{W}", "--target", "{W2}"], "missing --out"),
    "learn:nothing": (["learn"], "missing --input, --target, --out"),
    "learn:cycles-0": ([*_L, "--cycles", "0"], "--cycles"),
    "learn:seed-negative": ([*_L, "--seed", "-1"], "--seed"),
    "learn:task-unknown": ([*_L, "--task", "elbow"], "--task"),
    "learn:set-without-value": ([*_L, "--set", "n_subnets"], "write NAME=VALUE"),
    "learn:set-unknown": ([*_L, "--set", "n_subnet=4"], "did you mean 'n_subnets'"),
    "learn:set-bad-type": ([*_L, "--set", "n_subnets=four"], "must be a whole number"),
    "learn:set-out-of-range": ([*_L, "--set", "n_subnets=0"], "n_subnets"),
    "learn:neurons-1e8": ([*_L, "--set", "neurons_per_subnet=100000000"], "in [1, 4096]"),
    "learn:tail-steps-1e9": ([*_L, "--set", "tail_steps=1000000000"], "in [0, 10^5]"),
    "learn:memory-at-the-bounds": (
        [
            *_L,
            "--set",
            "tail_steps=100000",
            "--set",
            "n_subnets=1024",
            "--set",
            "neurons_per_subnet=4095",
        ],
        "GiB of memory",
    ),
    "learn:grid-out-of-range": ([*_L, "--set", "grid=100000"], "grid must be in"),
    "learn:high-level-1e9": ([*_L, "--set", "n_high_level=1000000000"], "in [1, 1024]"),
    "learn:max-rows-1": ([*_L, "--max-rows", "1"], "--max-rows"),
    "learn:init-missing": ([*_L, "--init", "{TMP}/none.npz"], "no such file"),
    "learn:init-dev-zero": ([*_L, "--init", "/dev/zero"], "not a regular file"),
    "learn:init-fifo": ([*_L, "--init", "{fifo}"], "not a regular file"),
    "learn:init-not-a-checkpoint": ([*_L, "--init", "{not_ckpt}"], "not an anmrehab checkpoint"),
    "learn:init-other-task": (
        [
            "learn",
            "--input",
            "{W}",
            "--target",
            "{W2}",
            "--task",
            "arm",
            "--out",
            "{OUT}",
            "--init",
            "{run}/checkpoint.npz",
        ],
        "this checkpoint is for another task",
    ),
    "learn:resume-nowhere": (["learn", "--resume", "{TMP}/nowhere"], "no such folder"),
    "learn:resume-a-file": (["learn", "--resume", "{file}"], "file"),
    "learn:resume-not-a-run": (["learn", "--resume", "{foreign}"], "no run.json"),
    "learn:resume-other-command": (["learn", "--resume", "{compare_dir}"], "anmrehab compare"),
    "learn:resume-cut-run-json": (["learn", "--resume", "{bad_run}"], "not valid JSON"),
    "learn:resume-run-json-is-a-device": (["learn", "--resume", "{zero_run}"], "run.json"),
    "learn:resume-fewer-cycles": (["learn", "--resume", "{run}", "--cycles", "1"], "fewer"),
    "learn:out-holds-a-run": ([*_L[:-1], "{run}"], "--resume"),
    "learn:half-a-run": ([*_L[:-1], "{half_run}"], "no run.json"),
    "reproduce:scale-unknown": ([*_RW, "--scale", "huge"], "unknown scale"),
    "reproduce:scale-typo": ([*_RW, "--scale", "smok"], "did you mean 'smoke'"),
    "reproduce:seeds-0": ([*_RW, "--seeds", "0"], "--seeds"),
    "reproduce:workers-0": ([*_RW, "--workers", "0"], "--workers"),
    "reproduce:workers-and-scheduler": (
        [*_RW, "--scale", "smoke", "--workers", "2", "--scheduler", "tcp://127.0.0.1:8786"],
        "exclude each other",
    ),
    "reproduce:scheduler-no-scheme": (
        [*_RW, "--scale", "smoke", "--scheduler", "localhost:8786"],
        "tcp://HOST:PORT",
    ),
    "reproduce:scheduler-port-0": (
        [*_RW, "--scale", "smoke", "--scheduler", "tcp://127.0.0.1:0"],
        "tcp://HOST:PORT",
    ),
    "reproduce:scheduler-http-url": (
        [*_RW, "--scale", "smoke", "--scheduler", "http://127.0.0.1:8787/status"],
        "tcp://HOST:PORT",
    ),
    "toronto:bounds-unknown": (
        ["reproduce", "toronto", "--bounds", "global", "--out", "{OUT}"],
        "--bounds",
    ),
    "toronto:trsp-missing": (
        ["reproduce", "toronto", "--scale", "smoke", "--trsp", "{TMP}/nowhere", "--out", "{OUT}"],
        "nowhere",
    ),
    "compare:suite-unknown": (
        ["compare", "--suite", "wrld", "--scale", "smoke", "--out", "{OUT}"],
        "did you mean 'world'",
    ),
    "compare:data-for-world": (
        ["compare", "--scale", "smoke", "--data", "{trsp}", "--workers", "1", "--out", "{OUT}"],
        "--data is for --suite toronto",
    ),
    "plan:stages-0": ([*_P, "--stages", "0"], "--stages"),
    "plan:patient-unknown": ([*_P[:2], "P99", *_P[3:]], "P99"),
    "plan:patient-healthy": ([*_P[:2], "H01", *_P[3:]], "a healthy participant"),
    "plan:movement-unknown": ([*_P[:4], "Jump", *_P[5:]], "--movement"),
    "plan:side-unknown": ([*_P[:6], "X", *_P[7:]], "--side"),
    "plan:learner-unknown": ([*_P, "--learner", "cmaess"], "cmaes"),
    "plan:learner-bound": ([*_P, "--learner", "ik"], "not a learner"),
    "plan:evals-0": ([*_P, "--evals", "0"], "--evals"),
    "plan:rom-syntax": ([*_P, "--rom", "elbow"], "NAME=LO:HI"),
    "plan:rom-reversed": ([*_P, "--rom", "elbow=120:10"], "above upper"),
    "plan:workspace-axis": ([*_P, "--workspace", "w=0:1"], "x, y or z"),
    "plan:limits-missing": ([*_P, "--limits", "{TMP}/limits.toml"], "limits.toml"),
    "plan:limits-dev-zero": ([*_P, "--limits", "/dev/zero"], "not a regular file"),
    "plan:limits-fifo": ([*_P, "--limits", "{fifo}"], "a pipe"),
    "plan:limits-not-utf8": ([*_P, "--limits", "{latin1_toml}"], "utf-8"),
    "plan:limits-bad-toml": ([*_P, "--limits", "{bad_toml}"], "not valid TOML"),
    "plan:limits-unknown-key": ([*_P, "--limits", "{odd_toml}"], "max_sped"),
    "plan:scale-unknown": ([*_P, "--scale", "huge"], "unknown scale"),
    "dtw:radius-without-fast": (["dtw", "{W}", "{W2}", "--radius", "2"], "only with --fast"),
    "dtw:radius-0": (["dtw", "{W}", "{W2}", "--fast", "--radius", "0"], "--radius"),
    "dtw:one-file": (["dtw", "{W}"], "Missing argument"),
    "trsp-synth:seed-negative": (["trsp", "synth", "--seed", "-1", "--out", "{OUT}"], "--seed"),
    "trsp-synth:profile-unknown": (
        ["trsp", "synth", "--profile", "huge", "--out", "{OUT}"],
        "--profile",
    ),
    "trsp-cluster:k-0": (["trsp", "cluster", "{trsp}", "--k", "0", "--out", "{OUT}"], "--k"),
    "trsp-match:movement-unknown": (
        ["trsp", "match", "{trsp}", "--movement", "Fwr_Bk", "--out", "{OUT}"],
        "--movement",
    ),
    "trsp-info:missing": (["trsp", "info", "{TMP}/nowhere"], "nowhere"),
    "trsp-info:a-file": (["trsp", "info", "{file}"], "f.txt"),
    "usage:unknown-command": (["lern"], "did you mean 'learn'"),
    "usage:unknown-subcommand": (["reproduce", "wrld"], "did you mean 'world'"),
    "usage:unknown-trsp-command": (["trsp", "mtch"], "did you mean 'match'"),
    "usage:unknown-option": (["--bogus"], "no such option"),
    "usage:unknown-command-option": (["dtw", "{W}", "{W2}", "--exact"], "no such option"),
}

# ----------------------------------------------------------------------------- folders
FOLDERS = {
    "reproduce:other-seeds": (["reproduce", "world", "--scale", "smoke", "--seeds", "2",
                               "--workers", "1", "--out", "{repro}"], "other settings"),
    "reproduce:other-scale": (["reproduce", "world", "--scale", "quick", "--seeds", "1",
                               "--workers", "1", "--out", "{repro}"], "other settings"),
    "reproduce:edited-record": (["reproduce", "world", "--scale", "smoke", "--seeds", "1",
                                 "--workers", "1", "--out", "{repro_edited}"],
                                "does not describe the run"),
    "reproduce-toronto:world-folder": (["reproduce", "toronto", "--scale", "smoke",
                                        "--trsp", "{trsp}", "--out", "{repro}"],
                                       "`anmrehab reproduce world`"),
    "compare:world-folder": (["compare", "--scale", "smoke", "--out", "{repro}"],
                             "`anmrehab reproduce world`"),
    "reproduce:compare-folder": (["reproduce", "world", "--scale", "smoke", "--out",
                                  "{compare_dir}"], "`anmrehab compare`"),
    "reproduce:runs-without-manifest": (["reproduce", "world", "--scale", "smoke",
                                         "--workers", "1", "--out", "{runs_only}"],
                                        "runs"),
    "reproduce:cut-manifest": (["reproduce", "world", "--scale", "smoke", "--workers", "1",
                                "--out", "{bad_manifest}"], "manifest"),
    "plan:world-repro-folder": ([*_P[:-1], "{repro}"], "`anmrehab reproduce world`"),
    "world:learn-run": (["world", "--out", "{run}"], "`anmrehab learn`"),
    "trsp-synth:into-a-trsp-tree": (["trsp", "synth", "--profile", "tiny", "--out", "{trsp}"],
                                    "--force"),
}  # fmt: skip


def _cases_options():
    for kind, (argv, expect) in {**OPTIONS, **FOLDERS}.items():
        yield pytest.param(argv, expect, id=kind)


def _fill(argv, box, tmp_path, extra=None):
    names = {k: str(v) for k, v in box.items()}
    names.update({"TMP": str(tmp_path), "OUT": str(tmp_path / "out"), **(extra or {})})
    return [a.format(**names) for a in argv]


@pytest.mark.parametrize(("argv", "expect"), [*_cases_out(), *_cases_inputs(), *_cases_options()])
def test_refused(argv, expect, box, request, tmp_path, capsys):
    """``expect`` is a phrase of the message, or (family, datum): a message of that family
    (:data:`tests.helpers.FAMILIES`, where its wording is checked once) naming the datum."""
    extra = {}
    if any("{repro" in a for a in argv):
        extra["repro"] = str(request.getfixturevalue("repro"))
        extra["repro_edited"] = str(request.getfixturevalue("repro_edited"))
    roots = [box["root"], tmp_path, *(Path(p) for p in extra.values())]
    if isinstance(expect, tuple):
        family, datum = expect
        line = check_refused(_fill(argv, box, tmp_path, extra), capsys, roots, datum or None)
        assert_family(line, family)
    else:
        check_refused(_fill(argv, box, tmp_path, extra), capsys, roots, expect)


# ----------------------------------------------------------------------------- TRSP data
def _broken_trsp(box, tmp_path, name: str):
    """A copy of the tiny TRSP tree with patient P04's Fwr_Bck_L trial broken as ``name``."""
    root = tmp_path / "trsp"
    shutil.copytree(box["trsp"], root, symlinks=True)
    trial = next(root.glob("data_new/P04*/Rch_Fwr_Bck_L"))
    pos, lab = trial / "Joint_Positions.csv", trial / "Labels.csv"
    if name == "positions-fifo":
        pos.unlink()
        os.mkfifo(pos)
    elif name == "positions-dev-zero":
        pos.unlink()
        pos.symlink_to("/dev/zero")
    elif name == "positions-underscore":
        lines = pos.read_text().splitlines()
        lines[3] = "1_0," + lines[3].split(",", 1)[1]
        pos.write_text("\n".join(lines) + "\n")
    elif name == "positions-text":
        lines = pos.read_text().splitlines()
        lines[3] = "x,y,z"
        pos.write_text("\n".join(lines) + "\n")
    elif name == "labels-bad-code":
        lab.write_text("9\n" + lab.read_text())
    elif name == "positions-empty":
        pos.write_text("")
    return root


TRSP = {
    "positions-fifo": "no Joint_Positions.csv",
    "positions-dev-zero": "no Joint_Positions.csv",
    "positions-underscore": "not a number: '1_0'",
    "positions-text": "not a number",
    "labels-bad-code": "not a valid code",
    "positions-empty": "is empty",
}


@pytest.mark.parametrize("command", ["plan", "trsp-match"])
@pytest.mark.parametrize("name", list(TRSP))
def test_broken_trsp_is_refused(name, command, box, tmp_path, capsys):
    data = _broken_trsp(box, tmp_path, name)
    argv = (
        [*_P[:10], str(data), "--out", str(tmp_path / "out")]
        if command == "plan"
        else ["trsp", "match", str(data), "--movement", "Fwr_Bck", "--side", "L", "--out",
              str(tmp_path / "out")]
    )  # fmt: skip
    check_refused(_fill(argv, box, tmp_path), capsys, [box["root"], tmp_path], TRSP[name])


def test_trsp_over_the_frame_limit(box, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ANMREHAB_MAX_FRAMES", "5")
    argv = ["trsp", "match", "{trsp}", "--movement", "Fwr_Bck", "--side", "L", "--out", "{OUT}"]
    check_refused(_fill(argv, box, tmp_path), capsys, [box["root"], tmp_path], "ANMREHAB_MAX")


# ----------------------------------------------------------------------------- Dask endpoints
@pytest.mark.parametrize(
    ("endpoint", "expect"),
    [
        ("closed", "nothing listens there"),
        ("silent", "sent no Dask greeting"),
        ("http", "sent no Dask greeting"),
        ("banner", "greets with 'SSH-2.0-'"),
    ],
)
def test_not_a_scheduler(endpoint, expect, endpoints, box, tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT_S", 1.0)
    argv = ["reproduce", "world", "--scale", "smoke", "--seeds", "1", "--scheduler",
            f"tcp://127.0.0.1:{endpoints[endpoint]}", "--out", "{OUT}"]  # fmt: skip
    check_refused(_fill(argv, box, tmp_path), capsys, [box["root"], tmp_path], expect)


def test_an_unknown_host(box, tmp_path, capsys):
    pytest.importorskip("distributed")
    argv = ["compare", "--scale", "smoke", "--scheduler", "tcp://no-such-host.invalid:8786",
            "--out", "{OUT}"]  # fmt: skip
    check_refused(_fill(argv, box, tmp_path), capsys, [box["root"], tmp_path], "no host")
