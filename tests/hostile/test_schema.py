"""Hostile values and damaged files against the one schema: every value a user gives (ANM
parameters, options, environment variables) and every file the project reads back
(``run.json``, ``manifest.json``, a run record, ``SYNTHETIC.json``, a checkpoint).

Refusals follow ``check_refused`` (exit 2, one line, nothing written); each case names the
**family** its message belongs to (:data:`tests.helpers.FAMILIES`), so that the wording is
checked once per family, not once per case; a case of the issue names its own phrase besides.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import shutil
from pathlib import Path

import pytest

from anmrehab.anm import ANMParams
from anmrehab.schema.base import bounds_of, choices_of, field_types, optional, unwrap
from anmrehab.schema.limits import LIMITS
from tests.helpers import assert_family, run_cli
from tests.hostile.conftest import TINY, check_refused

_P = ["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L", "--scale", "smoke",
      "--trsp", "{trsp}", "--no-plot", "--out", "{OUT}"]  # fmt: skip
_L = ["learn", "--input", "{W}", "--target", "{W2}", "--task", "cartesian", "--cycles", "2",
      "--no-plot", "--out", "{OUT}"]  # fmt: skip


def _fill(argv, names: dict) -> list[str]:
    """``argv`` with each ``{NAME}`` of ``names`` filled in (other braces kept)."""
    return [re.sub(r"\{(\w+)\}", lambda m: names.get(m[1], m[0]), str(a)) for a in argv]


def _names(box, tmp_path, **extra) -> dict:
    return {k: str(v) for k, v in box.items()} | {
        "TMP": str(tmp_path),
        "OUT": str(tmp_path / "out"),
        **{k: str(v) for k, v in extra.items()},
    }


# ----------------------------------------------------------------------------- every field
def _bad_values(name: str, annotation) -> list[tuple[str, str, str]]:
    """(id, text, family) of values the field must refuse: past each bound, of a wrong type."""
    inner, _ = optional(annotation)
    base, _ = unwrap(inner)
    out = []
    if base is int:
        lo, hi, _ = bounds_of(inner)
        out += [("below", str(lo - 1), "range"), ("above", str(hi + 1), "range")]
        out += [("fraction", "1.5", "whole"), ("text", "many", "whole")]
    elif base is float:
        lo, hi, ends = bounds_of(inner)
        out += [("below", repr(lo - 0.5), "range"), ("above", repr(hi + 0.5), "range")]
        if ends[1] == ")":
            out.append(("at-the-open-end", repr(float(hi)), "range"))
        out += [("nan", "NaN", "number"), ("inf", "1e400", "number"), ("text", "half", "number")]
    elif base is bool:
        out += [("maybe", "maybe", "bool"), ("two", "2", "bool"), ("typo", "ture", "bool")]
    elif choices_of(inner):
        out += [("unknown", "nope", "choice"), ("number", "3", "choice")]
    elif typing_tuple(base):
        out += [("short", "[1]", "list"), ("fraction", "[1.9,2.9,3.9]", "whole")]
        out += [("nan", "[NaN,1,1]", "whole"), ("nested", "[[1],2,3]", "whole")]
        out += [("object", "{}", "whole"), ("past-the-bound", "[1,1,100000]", "range")]
    return [(f"{name}:{i}", f"{name}={v}", fam) for i, v, fam in out]


def typing_tuple(base) -> bool:
    return getattr(base, "__origin__", None) is tuple


def _set_cases():
    for name, annotation in field_types(ANMParams).items():
        for case_id, pair, family in _bad_values(name, annotation):
            yield pytest.param(pair, family, id=case_id)


@pytest.mark.parametrize(("pair", "family"), list(_set_cases()))
def test_every_parameter_refuses_what_it_cannot_hold(pair, family, box, tmp_path, capsys):
    argv = _fill([*_L, "--set", pair], _names(box, tmp_path))
    line = check_refused(argv, capsys, [box["root"], tmp_path])
    assert_family(line, family)


def _option_cases():
    commands = {
        "--cycles": _L,
        "--seed": _L,
        "--seeds": ["reproduce", "world", "--scale", "smoke", "--out", "{OUT}"],
        "--workers": ["compare", "--scale", "smoke", "--out", "{OUT}"],
        "--max-rows": ["dtw", "{W}", "{W2}"],
        "--radius": ["dtw", "{W}", "{W2}", "--fast"],
        "--k": ["trsp", "cluster", "{trsp}", "--out", "{OUT}"],
        "--stages": _P,
        "--evals": _P,
    }
    for option, lim in LIMITS.items():
        for kind, value, family in (
            ("below", lim.lo - 1, "click-range"),
            ("above", lim.hi + 1, "click-range"),
            ("20-digits", 10**20, "click-range"),
            ("fraction", "2.5", "click-int"),
            ("text", "lots", "click-int"),
        ):
            yield pytest.param([*commands[option], option, value], family, id=f"{option}:{kind}")


@pytest.mark.parametrize(("argv", "family"), list(_option_cases()))
def test_every_bounded_option_refuses_what_it_cannot_hold(argv, family, box, tmp_path, capsys):
    line = check_refused(_fill(argv, _names(box, tmp_path)), capsys, [box["root"], tmp_path])
    assert_family(line, family)


# ----------------------------------------------------------------------------- the issue
ISSUE = {
    # values checked by hand
    "set:tuple-nan": ([*_L, "--set", "delays=[NaN,1,1]"], "whole", "delays[0]"),
    "set:tuple-strings": ([*_L, "--set", 'delays=["a","b","c"]'], "whole", "got 'a'"),
    "set:tuple-null": ([*_L, "--set", "delays=null"], "whole", "got null"),
    "set:tuple-object": ([*_L, "--set", "delays={}"], "whole", "got {}"),
    "set:tuple-nesting": ([*_L, "--set", "delays=[[[1]],2,3]"], "whole", "got [[1]]"),
    "set:1e400": ([*_L, "--set", "p_map=1e400"], "number", "finite"),
    "set:beyond-int64": ([*_L, "--set", "n_subnets=99999999999999999999"], "range", "1024"),
    "set:skip-repeats-maybe": ([*_L, "--set", "skip_repeats=maybe"], "bool", "'maybe'"),
    "set:skip-repeats-2": ([*_L, "--set", "skip_repeats=2"], "bool", "got 2"),
    "set:skip-repeats-ture": ([*_L, "--set", "skip_repeats=ture"], "bool", "'ture'"),
    "set:delays-rounded": ([*_L, "--set", "delays=[1.9,2.9,3.9]"], "whole", "got 1.9"),
    "set:with-init": ([*_L, "--init", "{run}/checkpoint.npz", "--set", "n_subnets=4"],
                      "ignored", "--set"),
    "set:with-resume": (["learn", "--resume", "{run}", "--set", "n_subnets=4"], "ignored",
                        "--set"),
    # hangs
    "hang:p-empty-0.99": ([*_L, "--set", "p_empty=0.99"], "endless", "0.99"),
    "hang:seeds-1e8": (["reproduce", "world", "--seeds", "100000000", "--out", "{OUT}"],
                       "click-range", "--seeds"),
    "hang:cycles-2^63": ([*_L, "--cycles", str(2**63 - 1)], "click-range", "--cycles"),
    "hang:cycles-1e9": ([*_L, "--cycles", str(10**9)], "hours", "learning 1,000,000,000 cycles"),
    "hang:reproduce-paper-1000-seeds": (
        ["reproduce", "world", "--scale", "paper", "--seeds", "1000", "--workers", "1",
         "--out", "{OUT}"], "hours", "the 34,000 runs left"),
    # the plan's values
    "plan:max-speed-1e-300": ([*_P, "--max-speed", "1e-300"], "range", "max_speed"),
    "plan:max-speed-1e300": ([*_P, "--max-speed", "1e300"], "range", "deg/s"),
    "plan:stages-20-digits": ([*_P, "--stages", "99999999999999999999"], "click-range",
                              "--stages"),
    "plan:evals-20-digits": ([*_P, "--evals", "99999999999999999999"], "click-range", "--evals"),
    "plan:seed-23-digits": ([*_P, "--seed", "9" * 23], "click-range", "--seed"),
    "plan:rom-elbow-10-10": ([*_P, "--rom", "elbow=10:10"], "margin", "elbow"),
    "plan:rom-past-a-turn": ([*_P, "--rom", "elbow=10:1000"], "range", "elbow.range[1]"),
    "plan:tolerance-a-km": ([*_P, "--tolerance", "1e5"], "range", "tolerance"),
    "plan:limits-deep-json": ([*_P, "--limits", "{deep_json}"], "nests", "deep.json"),
    "plan:limits-deep-toml": ([*_P, "--limits", "{deep_toml}"], "nests", "deep.toml"),
    "plan:limits-deep-yaml": ([*_P, "--limits", "{deep_yaml}"], "nests", "deep.yaml"),
    "plan:limits-5000-digits-toml": ([*_P, "--limits", "{big_toml}"], "digits", "big.toml"),
    "plan:limits-5000-digits-json": ([*_P, "--limits", "{big_json}"], "digits", "big.json"),
    "hang:never-fires": ([*_L, "--seed", "1", "--set", "energies=0,0,0", "--set", "n_readin=1",
                          "--set", "n_readout=1", "--set", "n_subnets=2", "--set",
                          "neurons_per_subnet=6", "--set", "n_high_level=2"], "fires",
                         "no neuron of the 2×6 initial population fires"),
}  # fmt: skip


@pytest.mark.parametrize(("argv", "family", "phrase"), list(ISSUE.values()), ids=list(ISSUE))
def test_the_issues_values(argv, family, phrase, box, tmp_path, capsys):
    files = {
        "deep_json": '{"joints": ' + "[" * 100_000 + "]" * 100_000 + "}",
        "deep_toml": "x = " + "[" * 100_000 + "]" * 100_000 + "\n",
        "deep_yaml": "a: " + "[" * 10_000 + "]" * 10_000 + "\n",
        "big_toml": "max_speed = " + "9" * 5000 + "\n",
        "big_json": '{"max_speed": ' + "9" * 5000 + "}",
    }
    names = {}
    for key, text in files.items():
        if "{" + key + "}" in argv:
            path = tmp_path / key.replace("_", ".")
            path.write_text(text)
            names[key] = path
    line = check_refused(
        _fill(argv, _names(box, tmp_path, **names)), capsys, [box["root"], tmp_path]
    )
    assert_family(line, family)
    assert phrase in line, line


# ----------------------------------------------------------------------------- files read back
def _run_copy(box, tmp_path, edit) -> Path:
    run = tmp_path / "run"
    shutil.copytree(box["run"], run)
    meta = json.loads((run / "run.json").read_text())
    text = edit(meta)
    if isinstance(text, bytes):
        (run / "run.json").write_bytes(text)
    else:
        (run / "run.json").write_text(text if isinstance(text, str) else json.dumps(meta))
    return run


def _set(key, value):
    def edit(meta):
        meta[key] = value

    return edit


def _drop(key):
    def edit(meta):
        meta.pop(key)

    return edit


RUN_JSON = {
    "a-list": (lambda m: "[1, 2, 3]", "object"),
    "a-number": (lambda m: "3", "object"),
    "a-string": (lambda m: '"run"', "object"),
    "another-record": (lambda m: json.dumps({"command": "anmrehab compare"}), "missing"),
    "no-cycles": (_drop("cycles"), "missing"),
    "cycles-text": (_set("cycles", "two"), "whole"),
    "cycles-zero": (_set("cycles", 0), "range"),
    "cycles-done-huge": (_set("cycles_done", 10**30), "range"),
    "cycles-done-over": (_set("cycles_done", 10**6), "rule"),
    "task-unknown": (_set("task", "elbow"), "choice"),
    "status-unknown": (_set("status", "paused"), "choice"),
    "input-a-number": (_set("input", 5), "text"),
    "seed-negative": (_set("seed", -1), "range"),
    "seed-fraction": (_set("seed", 1.5), "whole"),
    "target-dt-zero": (_set("target_dt", 0), "range"),
    "wall-time-nan": (lambda m: json.dumps(m | {"wall_time_s": float("nan")}), "number"),
    "params-a-list": (_set("params", [1, 2]), "object"),
    "params-grid-fraction": (lambda m: (m["params"].__setitem__("grid", 1.5), json.dumps(m))[1],
                             "whole"),
    "params-unknown": (lambda m: (m["params"].__setitem__("gird", 8), json.dumps(m))[1],
                       "unknown"),
    "deep": (lambda m: '{"a": ' + "[" * 10000 + "]" * 10000 + "}", "json"),
    "5000-digits": (lambda m: json.dumps(m).replace('"cycles": 2', '"cycles": ' + "9" * 5000),
                    "json"),
    "not-utf8": (lambda m: json.dumps(m).encode().replace(b"cartesian", b"cart\xffesian"), "json"),
}  # fmt: skip


@pytest.mark.parametrize(("edit", "family"), list(RUN_JSON.values()), ids=list(RUN_JSON))
def test_a_damaged_run_json_is_refused(edit, family, box, tmp_path, capsys):
    run = _run_copy(box, tmp_path, edit)
    line = check_refused(["learn", "--resume", str(run)], capsys, [tmp_path, box["root"]])
    assert_family(line, family)
    assert "run.json" in line


def _manifest_copy(repro: Path, tmp_path: Path, edit) -> Path:
    folder = tmp_path / "world"
    shutil.copytree(repro, folder)
    man = json.loads((folder / "manifest.json").read_text())
    text = edit(man)
    (folder / "manifest.json").write_text(text if isinstance(text, str) else json.dumps(man))
    return folder


MANIFEST = {
    "a-list": (lambda m: "[]", "object"),
    "a-number": (lambda m: "7", "object"),
    "no-settings": (_drop("settings"), "missing"),
    "settings-a-number": (_set("settings", 5), "object"),
    "invocations-not-a-list": (_set("invocations", {"a": 1}), "list-or-type"),
    "invocations-of-numbers": (_set("invocations", [1, 2]), "object"),
    "format-2": (_set("format", 2), "format"),
    "cut-short": (lambda m: json.dumps(m)[:40], "json"),
    "deep": (lambda m: "[" * 10000 + "]" * 10000, "json"),
}


@pytest.mark.parametrize(("edit", "family"), list(MANIFEST.values()), ids=list(MANIFEST))
def test_a_damaged_manifest_is_refused_before_anything_is_written(
    edit, family, repro, tmp_path, capsys
):
    folder = _manifest_copy(repro, tmp_path, edit)
    argv = ["reproduce", "world", "--scale", "smoke", "--seeds", "1", "--workers", "1",
            "--no-plot", "--out", str(folder)]  # fmt: skip
    line = check_refused(argv, capsys, [tmp_path])
    assert_family(line, family)
    assert "manifest.json" in line


RECORDS = {
    "a-number": "3",
    "a-list": "[]",
    "cut-short": '{"format": 1, "name": ',
    "no-stages": None,
    "stages-of-text": None,
}


@pytest.mark.parametrize("kind", list(RECORDS))
def test_a_damaged_run_record_is_run_again(kind, repro, tmp_path, capsys):
    folder = tmp_path / "world"
    shutil.copytree(repro, folder)
    rec_path = sorted((folder / "runs" / "adaptive").glob("*.json"))[0]
    if RECORDS[kind] is not None:
        rec_path.write_text(RECORDS[kind])
    else:
        rec = json.loads(rec_path.read_text())
        if kind == "no-stages":
            rec.pop("stages")
        else:
            rec["stages"] = ["a", "b"]
        rec_path.write_text(json.dumps(rec))
    argv = ["reproduce", "world", "--scale", "smoke", "--seeds", "1", "--workers", "1",
            "--no-plot", "--out", str(folder)]  # fmt: skip
    code, out, err = run_cli(argv, capsys)
    assert code == 0, err
    assert "1 run now" in out and "Traceback" not in err
    assert "record(s) were unreadable" in err and len(err.splitlines()) == 1
    assert json.loads(rec_path.read_text())["stages"]


@pytest.mark.parametrize("marker", ["3", "[]", '"synthetic"', "{", '{"seed": -1}', "[" * 5000])
def test_a_damaged_synthetic_marker_is_a_warning(marker, box, tmp_path, capsys):
    tree = tmp_path / "trsp"
    shutil.copytree(box["trsp"], tree, symlinks=True)
    (tree / "SYNTHETIC.json").write_text(marker)
    code, out, err = run_cli(["trsp", "info", str(tree)], capsys)
    assert code == 0, err
    assert "SYNTHETIC.json: unreadable" in out and "still treated as synthetic" in out
    assert "Traceback" not in out + err


def test_a_checkpoint_that_is_a_pipe_is_named_so(box, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(box["run"], run)
    (run / "checkpoint.npz").unlink()
    os.mkfifo(run / "checkpoint.npz")
    line = check_refused(["learn", "--resume", str(run)], capsys, [tmp_path])
    assert "is a pipe, not a checkpoint file" in line


# ----------------------------------------------------------------------------- the issue, more
def test_a_trsp_frame_of_1e308_is_refused(box, tmp_path, capsys):
    root = tmp_path / "trsp"
    shutil.copytree(box["trsp"], root, symlinks=True)
    pos = next(root.glob("data_new/P04*/Rch_Fwr_Bck_L")) / "Joint_Positions.csv"
    lines = pos.read_text().splitlines()
    lines[7] = "1e308,0,0"
    pos.write_text("\n".join(lines) + "\n")
    argv = ["trsp", "match", str(root), "--movement", "Fwr_Bck", "--side", "L", "--out",
            str(tmp_path / "out")]  # fmt: skip
    line = check_refused(argv, capsys, [tmp_path])
    assert "line 8: column 1 is 1e+308, beyond the ±1000 m" in line


@pytest.mark.parametrize("length", [131_073, 1_000_000])
def test_a_csv_cell_of_any_length(length, box, tmp_path, capsys):
    f = tmp_path / "long.csv"
    f.write_text("x,y,z\n1,2,3\n" + "1" * length + ",1,1\n4,5,6\n")
    line = check_refused(["dtw", str(f), box["W"]], capsys, [tmp_path])
    assert "line 3: column 'x' is" in line and len(line) < 400


def test_a_csv_cell_of_any_length_that_is_text(box, tmp_path, capsys):
    f = tmp_path / "long.csv"
    f.write_text("x,y,z\n1,2,3\n" + "a" * 200_000 + ",1,1\n4,5,6\n")
    line = check_refused(["dtw", str(f), box["W"]], capsys, [tmp_path])
    assert "is not a number: 'aaaa" in line and len(line) < 400


@pytest.mark.parametrize("cell", ['"1"', "1\x00", '"', "1;2"])
def test_csv_cells_no_parser_chokes_on(cell, box, tmp_path, capsys):
    f = tmp_path / "odd.csv"
    f.write_text(f"x,y,z\n1,2,3\n{cell},1,1\n4,5,6\n")
    code, _, err = run_cli(["dtw", str(f), box["W"]], capsys)
    assert code in (0, 2) and "Traceback" not in err and len(err.splitlines()) <= 1


def test_a_refusal_is_not_preceded_by_the_synthetic_banner(repro, tmp_path, capsys):
    # no --trsp: the synthetic stand-in is generated (a banner), then the folder is refused
    argv = ["reproduce", "toronto", "--scale", "smoke", "--out", str(repro)]
    line = check_refused(argv, capsys, [repro])
    assert "`anmrehab reproduce world`" in line


def test_a_row_limit_variable_that_does_not_fit_warns_and_falls_back(box, capsys, monkeypatch):
    monkeypatch.setenv("ANMREHAB_MAX_ROWS", "lots")
    code, out, err = run_cli(["dtw", box["W"], box["W2"]], capsys)
    assert code == 0 and out.startswith("DTW (exact): ")
    assert (
        err == "anmrehab: warning: ANMREHAB_MAX_ROWS='lots' is not a number; using 20,000 instead\n"
    )


ENVIRONMENT = {
    "NUMBA_NUM_THREADS": ["0", "abc", "-1", "1.5", "99999", ""],
    "MPLBACKEND": ["xyz", "module", "Agg ", "\u2603"],
    "ANMREHAB_MAX_FRAMES": ["0", "x", "1e99"],
    "ANMREHAB_PROGRESS_INTERVAL": ["soon", "-1", "nan", "1e400"],
}


@pytest.mark.parametrize(("name", "value"), [(n, v) for n, vs in ENVIRONMENT.items() for v in vs])
def test_an_environment_value_that_does_not_fit_is_one_warning(
    name, value, box, capsys, monkeypatch
):
    monkeypatch.setenv(name, value)
    code, out, err = run_cli(["dtw", box["W"], box["W2"]], capsys)
    assert code == 0 and out.startswith("DTW (exact): "), err
    lines = err.splitlines()
    assert len(lines) <= 1 and "Traceback" not in err
    if lines:
        assert lines[0].startswith(f"anmrehab: warning: {name}=") and "instead" in lines[0]


@pytest.mark.parametrize("value", ["0", "abc"])
def test_numba_threads_that_do_not_fit_in_a_new_process(value, box):
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_NUM_THREADS": value, "MPLBACKEND": "nonsense"}
    res = subprocess.run(
        [sys.executable, "-m", "anmrehab.cli", "dtw", str(box["W"]), str(box["W2"])],
        capture_output=True, text=True, env=env, timeout=120,
    )  # fmt: skip
    assert res.returncode == 0 and res.stdout.startswith("DTW (exact): "), res.stderr
    lines = res.stderr.splitlines()
    assert len(lines) == 2 and all(ln.startswith("anmrehab: warning: ") for ln in lines), lines


def test_learn_counts_cycles_per_second_rightly(box, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("ANMREHAB_PROGRESS_INTERVAL", "0")
    sets = [x for k, v in TINY.items() for x in ("--set", f"{k}={v}")]
    argv = ["learn", "--input", box["W"], "--target", box["W2"], "--task", "cartesian",
            "--cycles", "600", "--no-plot", *sets, "--out", tmp_path / "o"]  # fmt: skip
    code, _, err = run_cli(argv, capsys)
    assert code == 0, err
    rates = [int(m) for m in re.findall(r", (\d+) cycles/s", err)]
    assert len(rates) > 2 and min(rates[1:]) > 10, err  # not 0 or 1 after each checkpoint


def test_an_unusual_parameter_value_completes(box, tmp_path, capsys):
    argv = _fill([*_L, "--set", "p_empty=0.9", "--set", "delays=3,2,1", "--set",
                  "reference_block=none"], _names(box, tmp_path))  # fmt: skip
    sets = [x for k, v in TINY.items() for x in ("--set", f"{k}={v}")]
    code, _, err = run_cli([*argv, *sets], capsys)
    assert code == 0, err
    rec = json.loads((tmp_path / "out" / "run.json").read_text())
    assert rec["params"]["p_empty"] == 0.9 and rec["params"]["reference_block"] is None
    assert dataclasses.replace(ANMParams(), p_empty=0.9).p_empty == 0.9


def test_an_oversized_run_json_says_what_to_do(box, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(box["run"], run)
    with open(run / "run.json", "r+b") as fh:
        fh.truncate(17 << 20)  # sparse: 17 MiB of nothing
    line = check_refused(["learn", "--resume", str(run)], capsys, [tmp_path])
    assert "is 17.0 MiB, and the limit is 16.0 MiB; the run cannot be continued" in line
    assert "resample" not in line and "or )" not in line
