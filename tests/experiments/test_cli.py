"""`anmrehab reproduce world` at smoke scale, in the test suite."""

import json

import pytest

from anmrehab.cli import main


def run(args, capsys):
    main(["reproduce", "world", *args])
    return capsys.readouterr()


def test_smoke_writes_every_file(tmp_path, capsys):
    out = tmp_path / "w"
    res = run(["--scale", "smoke", "--seeds", "1", "--workers", "1", "--out", str(out)], capsys)
    assert "runs" in res.out and "report.md" in res.out
    for i in range(3, 12):
        for suffix in (".csv", "_seeds.csv", ".md"):
            assert (out / f"table{i}{suffix}").is_file()
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert {"table3_curves.png", "table8_curves.png", "table8_bars.png"} <= set(pngs)
    html = (out / "report.html").read_text()
    for png in pngs:
        assert f'src="{png}"' in html
    md = (out / "report.md").read_text()
    assert "Table 8" in md and "(paper)" in md and "best-constant" in md
    man = json.loads((out / "manifest.json").read_text())
    st = man["settings"]
    assert st["seeds"] == [0] and st["scale"]["name"] == "smoke"
    assert st["params"]["neurons_per_subnet"] == 8 and st["anmrehab_version"]
    assert man["machine"]["cores"] >= 1 and man["wall_time_s"] > 0 and man["status"] == "done"
    rec = json.loads(next((out / "runs" / "perpetual").glob("*.json")).read_text())
    assert {"seed", "params", "params_digest"} <= set(rec["spec"]) and rec["version"]


def test_rerun_skips_done_and_refuses_other_settings(tmp_path, capsys):
    out = str(tmp_path / "w")
    args = ["--scale", "smoke", "--seeds", "1", "--workers", "1", "--no-plot", "--out", out]
    first = run(args, capsys)
    assert "0 already done" in first.out
    tables = (tmp_path / "w" / "table8.csv").read_text()
    again = run(args, capsys)
    assert "(0 run now" in again.out
    assert (tmp_path / "w" / "table8.csv").read_text() == tables
    with pytest.raises(SystemExit) as exc:
        run(["--scale", "smoke", "--seeds", "2", "--workers", "1", "--out", out], capsys)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "other settings" in err and "seeds" in err
    assert err.count("\n") == 1


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--scale", "huge"], "unknown scale"),
        (["--scale", "smoke", "--scheduler", "localhost:8786"], "tcp://HOST:PORT"),
        (["--scale", "smoke", "--workers", "0"], "--workers"),
        (
            ["--scale", "smoke", "--workers", "2", "--scheduler", "tcp://127.0.0.1:8786"],
            "exclude each other",
        ),
        (["--scale", "smoke", "--seeds", "0"], "--seeds"),
    ],
)
def test_bad_options_are_one_line(tmp_path, capsys, args, message):
    with pytest.raises(SystemExit) as exc:
        run([*args, "--out", str(tmp_path / "x")], capsys)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and message in err and err.count("\n") == 1
    assert err.startswith("anmrehab: error: ")
    assert not (tmp_path / "x").exists()


def test_out_is_a_file(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(SystemExit):
        run(["--scale", "smoke", "--workers", "1", "--out", str(f)], capsys)
    assert "is a file" in capsys.readouterr().err


def test_a_folder_from_another_anmrehab_version_is_refused(tmp_path, capsys, monkeypatch):
    out = str(tmp_path / "w")
    args = ["--scale", "smoke", "--seeds", "1", "--workers", "1", "--no-plot", "--out", out]
    run(args, capsys)
    import anmrehab.experiments.framework.chain as chain_mod
    import anmrehab.experiments.framework.plan as plan_mod
    import anmrehab.experiments.framework.store as store_mod

    for mod in (chain_mod, plan_mod, store_mod):
        monkeypatch.setattr(mod, "__version__", "99.0.0")
    with pytest.raises(SystemExit) as exc:
        run(args, capsys)
    err = capsys.readouterr().err
    assert exc.value.code == 2 and err.count("\n") == 1
    assert "other settings" in err and ("version" in err or "99.0.0" in err)
