"""Executors: serial, local processes and Dask give identical results."""

import socket
import sys
import time

import pytest

from anmrehab.errors import ClusterError, MissingExtraError, OptionError
from anmrehab.experiments.world import reproduce
from anmrehab.parallel import (
    DaskExecutor,
    ProcessExecutor,
    SerialExecutor,
    make_executor,
    parse_scheduler,
)
from anmrehab.report.tables import to_csv


def _square(x):
    return x * x


def _tables(executor, folder):
    p = reproduce.plan("smoke", 2, folder)
    records = p.run(executor)
    return {
        t.id: (to_csv(t.summary), to_csv(t.per_seed))
        for sec in reproduce.results(p, records)
        for t in sec.tables
    }


def test_make_executor():
    assert isinstance(make_executor(1), SerialExecutor)
    with make_executor(2) as ex:
        assert isinstance(ex, ProcessExecutor) and ex.workers == 2
        assert sorted(r for _, r in ex.map_unordered(_square, range(5))) == [0, 1, 4, 9, 16]
    with pytest.raises(OptionError, match="exclude"):
        make_executor(2, "tcp://127.0.0.1:8786")
    with pytest.raises(OptionError):
        make_executor(0)


@pytest.mark.parametrize(
    "bad", ["localhost:8786", "tcp://host", "http://h:1", "tcp://h:99999", "tcp://a b:1"]
)
def test_bad_scheduler_address(bad):
    with pytest.raises(OptionError, match="tcp://HOST:PORT"):
        parse_scheduler(bad)


def test_scheduler_address_normalised():
    assert parse_scheduler(" tcp://127.0.0.1:8786/ ") == "tcp://127.0.0.1:8786"


def test_unreachable_scheduler_fails_fast():
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    t0 = time.monotonic()
    with pytest.raises(ClusterError, match="nothing listens there"):
        DaskExecutor(f"tcp://127.0.0.1:{port}", connect_timeout=2)
    assert time.monotonic() - t0 < 10


def test_missing_dask_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(MissingExtraError, match=r'pip install "anmrehab\[dask\]"'):
        DaskExecutor("tcp://127.0.0.1:8786")


def test_serial_processes_and_dask_give_identical_tables(tmp_path):
    distributed = pytest.importorskip("distributed")
    serial = _tables(SerialExecutor(), tmp_path / "serial")
    with ProcessExecutor(2) as ex:
        assert _tables(ex, tmp_path / "processes") == serial
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        with DaskExecutor(cluster.scheduler_address) as ex:
            assert ex.workers == 2
            assert _tables(ex, tmp_path / "dask") == serial
