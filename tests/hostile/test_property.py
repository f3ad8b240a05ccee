"""Random values of every type at every field of the schema, through the command line.

Each property runs ``anmrehab`` in this process on cheap commands and asserts what every
value must give: exit status 0 or 2; on 2, one stderr line (``anmrehab: error: …``) and
nothing written; never a traceback. The values are JSON of every kind (numbers huge, tiny,
NaN, infinite; text of any script; booleans, null, lists, objects, nesting) and raw text.
The examples are few (each is a command) and derandomised in CI (``tests/conftest.py``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import os
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from anmrehab.anm import ANMParams
from anmrehab.baselines import REGISTRY, make_learner
from anmrehab.cli import main
from anmrehab.errors import OptionError
from anmrehab.folders.outputs import RECORD
from anmrehab.schema.base import field_types, is_validated
from anmrehab.schema.env import VARIABLES
from anmrehab.schema.limits import LIMITS
from tests.hostile.conftest import TINY, snapshot

FEW = settings(
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)

_SCALARS = (
    st.none()
    | st.booleans()
    | st.integers()
    | st.integers(min_value=-(10**30), max_value=10**30)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12)
)
#: JSON of every kind, nested.
JSON = st.recursive(
    _SCALARS,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=3)
    ),
    max_leaves=8,
)
#: A value as a user types it: JSON text, or any text at all.
TEXT = (
    JSON.map(lambda v: json.dumps(v, allow_nan=True))
    | st.text(max_size=30)
    | st.sampled_from(
        ["", " ", "nan", "1e400", "-0", "0x10", "1_0", "１２", "9" * 400, "[" * 300, "true", "none"]
    )
)


def _run(argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            main([str(a) for a in argv])
            code = 0
        except SystemExit as exc:
            code = 0 if exc.code is None else exc.code
    return code, out.getvalue(), err.getvalue()


def _check(argv, roots) -> tuple[int, str]:
    """Run ``argv``; assert the contract (module docstring); return (status, stderr)."""
    before = snapshot(*roots)
    code, _, err = _run(argv)
    assert "Traceback" not in err, err
    assert code in (0, 2), f"exit {code}: {err[-500:]!r}"
    if code == 2:
        lines = err.splitlines()
        assert len(lines) == 1 and lines[0].startswith("anmrehab: error: "), err
        after = snapshot(*roots)
        assert after == before, "a refused command changed files"
    return code, err


@pytest.fixture(scope="module")
def data(tmp_path_factory, box):
    """Two short trajectories and a finished tiny cartesian run to resume."""
    root = tmp_path_factory.mktemp("property")
    return {"root": root, "W": box["W"], "W2": box["W2"], "run": box["run"], "trsp": box["trsp"]}


_TINY_SETS = [f"{k}={v}" for k, v in TINY.items()]
_ANM_FIELDS = [f.name for f in dataclasses.fields(ANMParams)]


@FEW
@given(name=st.sampled_from(_ANM_FIELDS), value=TEXT)
def test_any_value_of_any_parameter(data, name, value):
    with tempfile.TemporaryDirectory(dir=data["root"]) as tmp:
        sets = [x for s in _TINY_SETS if not s.startswith(name + "=") for x in ("--set", s)]
        argv = ["learn", "--input", data["W"], "--target", data["W2"], "--task", "cartesian",
                "--cycles", "1", "--no-plot", *sets, "--set", f"{name}={value}",
                "--out", Path(tmp) / "out"]  # fmt: skip
        _check(argv, [Path(tmp)])


#: Each bounded option with a command where it is the only thing that can go wrong, the rest
#: refused after it (an --out that is a file) so that no valid value starts real work.
_OPTIONS = {
    "--cycles": ["learn", "--input", "{W}", "--target", "{W2}", "--out", "{FILE}"],
    "--seed": ["learn", "--input", "{W}", "--target", "{W2}", "--out", "{FILE}"],
    "--seeds": ["reproduce", "world", "--scale", "smoke", "--out", "{FILE}"],
    "--workers": ["compare", "--scale", "smoke", "--out", "{FILE}"],
    "--max-rows": ["dtw", "{W}", "{W2}"],
    "--radius": ["dtw", "{W}", "{W2}"],
    "--k": ["trsp", "cluster", "{trsp}", "--out", "{FILE}"],
    "--stages": ["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L",
                 "--trsp", "{trsp}", "--out", "{FILE}"],
    "--evals": ["plan", "--patient", "P04", "--movement", "Fwr_Bck", "--side", "L",
                "--trsp", "{trsp}", "--out", "{FILE}"],
}  # fmt: skip


def test_every_bounded_option_is_in_the_property():
    assert set(_OPTIONS) == set(LIMITS)


@FEW
@given(option=st.sampled_from(sorted(_OPTIONS)), value=TEXT)
def test_any_value_of_any_option(data, option, value):
    with tempfile.TemporaryDirectory(dir=data["root"]) as tmp:
        file = Path(tmp) / "a-file"
        file.write_text("mine\n")
        names = {k: str(v) for k, v in data.items()} | {"FILE": str(file)}
        argv = [a.format(**names) for a in _OPTIONS[option]]
        extra = ["--fast"] if option == "--radius" else []
        code, _ = _check([*argv, *extra, f"{option}={value}"], [Path(tmp)])
        if option not in ("--max-rows", "--radius"):
            assert code == 2  # the --out file refuses it, when the option did not


@FEW
@given(name=st.sampled_from(sorted(VARIABLES)), value=TEXT.filter(lambda t: "\x00" not in t))
def test_any_value_of_any_environment_variable(data, name, value):
    old = os.environ.get(name)
    os.environ[name] = value
    try:
        code, err = _check(["dtw", data["W"], data["W2"]], [data["root"]])
    finally:
        if old is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = old
    if code == 2:  # a row limit below the files' 12 rows, and so a refusal
        assert name == "ANMREHAB_MAX_ROWS" and "more than the limit" in err, err
        return
    warnings = [ln for ln in err.splitlines() if ln.startswith("anmrehab: warning:")]
    assert len(warnings) <= 1 and all(name in w for w in warnings), err
    assert len(err.splitlines()) == len(warnings), err


def _run_json(run: Path) -> dict:
    return json.loads((run / "run.json").read_text())


@FEW
@given(value=JSON, key=st.sampled_from(["cycles", "cycles_done", "task", "params", "input",
                                        "seed", "start_cycle", "wall_time_s", "status",
                                        "target_dt", "best_constant_dtw", "title"]))  # fmt: skip
def test_any_value_in_a_run_record(data, key, value):
    with tempfile.TemporaryDirectory(dir=data["root"]) as tmp:
        run = Path(tmp) / "run"
        shutil.copytree(data["run"], run)
        meta = _run_json(run)
        meta[key] = value
        (run / "run.json").write_text(json.dumps(meta, allow_nan=True))
        _check(["learn", "--resume", run, "--cycles", "3", "--no-plot"], [Path(tmp)])


@pytest.fixture(scope="module")
def tree(data):
    """A copy of the tiny TRSP tree whose marker the property rewrites."""
    out = data["root"] / "trsp"
    shutil.copytree(data["trsp"], out, symlinks=True)
    return out


@settings(FEW, max_examples=12)
@given(value=JSON)
def test_any_synthetic_marker(tree, value):
    (tree / "SYNTHETIC.json").write_text(json.dumps(value, allow_nan=True))
    code, _ = _check(["trsp", "info", tree], [tree])
    assert code == 0  # the marker alone makes the data synthetic; a bad one is a warning


@FEW
@given(value=JSON, key=st.sampled_from(["format", "command", "settings", "invocations",
                                        "started", "settings_digest"]))  # fmt: skip
def test_any_value_in_a_manifest(data, repro, key, value):
    with tempfile.TemporaryDirectory(dir=data["root"]) as tmp:
        folder = Path(tmp) / "world"
        folder.mkdir()
        man = json.loads((repro / "manifest.json").read_text())
        man[key] = value
        (folder / "manifest.json").write_text(json.dumps(man, allow_nan=True))
        shutil.copy(repro / RECORD, folder / RECORD)  # the folder is reproduce world's
        argv = ["reproduce", "world", "--scale", "quick", "--seeds", "1", "--out", folder]
        code, _ = _check(argv, [Path(tmp)])
        assert code == 2  # another scale's folder, or a damaged manifest: refused either way


_LEARNER_FIELDS = [
    (name, f)
    for name, rec in REGISTRY.items()
    if is_validated(rec.factory)
    for f in field_types(rec.factory)
]


@FEW
@given(pair=st.sampled_from(_LEARNER_FIELDS), value=JSON)
def test_any_value_of_any_learner_option(pair, value):
    name, field = pair
    try:
        make_learner(name, **{field: value})
    except OptionError as exc:
        assert "\n" not in str(exc) and str(exc)
