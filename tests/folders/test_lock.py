"""One writer per folder: a second run on the same --out is refused at once, in one line."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from anmrehab.errors import OptionError
from anmrehab.folders import check_output, release
from anmrehab.folders.lock import acquire, held, lock_folder

HOLD = textwrap.dedent(
    """
    import sys, time
    from anmrehab.folders import check_output
    check_output(sys.argv[1], "anmrehab plan")
    print("held", flush=True)
    time.sleep(60)
    """
)


@pytest.fixture
def holder(tmp_path):
    """Another process that holds ``tmp_path / 'out'``'s lock."""
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-c", HOLD, str(out)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout.readline().strip() == "held"
        yield out, proc
    finally:
        proc.kill()
        proc.wait()


def test_a_second_run_on_the_same_folder_is_refused(holder):
    out, _ = holder
    with pytest.raises(OptionError, match="another anmrehab run is writing this folder now"):
        check_output(out, "anmrehab plan")
    assert not held(out)


def test_the_lock_goes_with_its_process_even_after_kill_9(holder):
    out, proc = holder
    with pytest.raises(OptionError):
        check_output(out, "anmrehab plan")
    proc.kill()  # SIGKILL: no clean-up of its own
    proc.wait()
    check_output(out, "anmrehab plan")
    assert held(out)
    release(out)


def test_taking_the_lock_twice_in_one_process_is_fine_and_release_lets_go(tmp_path):
    acquire(tmp_path)
    acquire(tmp_path)
    assert held(tmp_path)
    release(tmp_path)
    assert not held(tmp_path)
    release(tmp_path)  # nothing held: nothing to do


def test_the_lock_folder_is_shared_and_holds_no_file_in_the_output(tmp_path):
    check_output(tmp_path / "x", "anmrehab plan")
    assert not (tmp_path / "x").exists()
    assert lock_folder().is_dir()
    release(tmp_path / "x")
