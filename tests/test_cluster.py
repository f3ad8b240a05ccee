"""The Dask executor's checks that need no cluster (``anmrehab.cluster``)."""

from __future__ import annotations

import socket
import threading

import pytest

from anmrehab.cluster import GREETING_KEY, check_versions, probe
from anmrehab.errors import ClusterError


def test_workers_must_import_the_same_version():
    check_versions({"tcp://a:1": "1.0", "tcp://b:1": "1.0"}, "1.0")
    with pytest.raises(ClusterError, match=r"1 Dask worker\(s\) cannot import anmrehab"):
        check_versions({"tcp://a:1": "1.0", "tcp://b:1": ModuleNotFoundError("anmrehab")}, "1.0")
    with pytest.raises(ClusterError, match=r"tcp://b:1 has 0\.9; this is 1\.0"):
        check_versions({"tcp://a:1": "1.0", "tcp://b:1": "0.9"}, "1.0")


def _server(greeting: bytes):
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    s.listen(1)

    def serve():
        c, _ = s.accept()
        c.sendall(greeting)
        c.recv(1)
        c.close()

    threading.Thread(target=serve, daemon=True).start()
    return s, f"tcp://127.0.0.1:{s.getsockname()[1]}"


def test_a_dask_greeting_passes_and_a_length_from_a_banner_does_not():
    body = b"\x81\xafpickle-protocol\x05"  # what a msgpack handshake holds
    assert GREETING_KEY in body
    s, address = _server(len(body).to_bytes(8, "little") + body)
    with s:
        probe(address, timeout=2)
    huge = (2**62).to_bytes(8, "little")  # a banner read as a length: 4 EiB
    s, address = _server(huge)
    with s, pytest.raises(ClusterError, match="not a Dask scheduler"):
        probe(address, timeout=2)
