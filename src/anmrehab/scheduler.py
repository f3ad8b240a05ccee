"""A Dask scheduler's address: checked, probed before Dask connects, and its workers' versions.

:func:`parse_scheduler` checks the form of ``--scheduler tcp://HOST:PORT``. :func:`probe` opens
the socket and reads the greeting every Dask server sends first (a length, then a msgpack
message naming its pickle protocol), within a time limit and a size limit, so that an
endpoint that is not a Dask scheduler (nothing listening, a silent listener, an HTTP server,
a server with a banner of its own, which Dask would read as a message length) is told apart
in seconds. :func:`check_versions` refuses workers without anmrehab or with another version.
Used by :class:`anmrehab.cluster.DaskExecutor`.
"""

from __future__ import annotations

import re
import socket
import struct
import time

from anmrehab import __version__
from anmrehab.errors import ClusterError, OptionError

__all__ = [
    "CONNECT_TIMEOUT_S",
    "GREETING_KEY",
    "MAX_GREETING",
    "check_versions",
    "parse_scheduler",
    "probe",
]

#: Seconds to connect to a scheduler and read its greeting.
CONNECT_TIMEOUT_S = 5.0
#: The largest greeting a Dask server sends, in bytes (it is a few hundred).
MAX_GREETING = 1 << 20
#: What every Dask greeting (a msgpack dict) holds.
GREETING_KEY = b"pickle-protocol"

_ADDRESS = re.compile(
    r"^(?P<proto>tcp|tls)://(?P<host>\[[0-9a-fA-F:]+\]|[A-Za-z0-9_.\-]+)"
    r":(?P<port>\d{1,5})/?$"
)
_START = "start one with `dask scheduler` and workers with `dask worker ADDRESS`"


def parse_scheduler(address: str) -> str:
    """Check a Dask scheduler address (``tcp://HOST:PORT`` or ``tls://HOST:PORT``).

    Returns it normalised (no trailing slash); raises :class:`OptionError` saying what a valid
    address looks like.
    """
    m = _ADDRESS.match(str(address).strip())
    if m is None or not 0 < int(m["port"]) < 65536:
        raise OptionError(
            f"--scheduler {address!r}: not a Dask scheduler address; give tcp://HOST:PORT "
            f"(e.g. tcp://127.0.0.1:8786, what `dask scheduler` prints)"
        )
    return f"{m['proto']}://{m['host']}:{int(m['port'])}"


def _recv(sock: socket.socket, n: int, deadline: float) -> bytes | None:
    """Exactly ``n`` bytes before ``deadline`` (None: timed out or closed first)."""
    buf = bytearray()
    while len(buf) < n:
        left = deadline - time.monotonic()
        if left <= 0:
            return None
        sock.settimeout(left)
        try:
            chunk = sock.recv(min(n - len(buf), 65536))
        except (TimeoutError, OSError):
            return None
        if not chunk:
            return None
        buf += chunk
    return bytes(buf)


def probe(address: str, timeout: float | None = None) -> None:
    """Connect to ``address`` and read a Dask greeting, all within ``timeout`` seconds
    (default :data:`CONNECT_TIMEOUT_S`).

    Raises :class:`ClusterError` naming what is there instead: nothing, a silent or
    non-Dask server, or an unreachable host.
    """
    timeout = CONNECT_TIMEOUT_S if timeout is None else timeout
    m = _ADDRESS.match(parse_scheduler(address))
    host, port = m["host"].strip("[]"), int(m["port"])
    where = f"--scheduler {address}"
    deadline = time.monotonic() + timeout
    try:
        sock = socket.create_connection((host, port), timeout=timeout)
    except socket.gaierror:
        raise ClusterError(f"{where}: no host called {host!r}; check the address") from None
    except ConnectionRefusedError:
        raise ClusterError(f"{where}: nothing listens there; {_START}") from None
    except TimeoutError:
        raise ClusterError(
            f"{where}: no answer within {timeout:g} s (a firewall, or the wrong host); "
            f"check the address"
        ) from None
    except OSError as exc:
        raise ClusterError(f"{where}: cannot connect ({exc.strerror or exc})") from None
    with sock:
        if m["proto"] == "tls":
            return
        head = _recv(sock, 8, deadline)
        if head is None:
            raise ClusterError(
                f"{where}: something listens there but sent no Dask greeting within "
                f"{timeout:g} s; it is not a Dask scheduler (an HTTP server, or another "
                f"service?): give the address `dask scheduler` prints"
            )
        (size,) = struct.unpack("<Q", head)
        body = _recv(sock, size, deadline) if 8 <= size <= MAX_GREETING else None
        if body is None or GREETING_KEY not in body:
            shown = head.decode("ascii", "replace").strip()
            raise ClusterError(
                f"{where}: the server there is not a Dask scheduler (it greets with "
                f"{shown!r}); give the address `dask scheduler` prints"
            )


def check_versions(found: dict, version: str = __version__) -> None:
    """Refuse workers that cannot import anmrehab or have another version.

    ``found`` maps each worker's address to what ``pkgutil.resolve_name("anmrehab:
    __version__")`` gave there: a version string, or the exception it raised.
    """
    missing = sorted(w for w, v in found.items() if isinstance(v, BaseException))
    other = sorted((w, v) for w, v in found.items() if isinstance(v, str) and v != version)
    if missing:
        shown = ", ".join(missing[:2]) + (", …" if len(missing) > 2 else "")
        raise ClusterError(
            f"{len(missing)} Dask worker(s) cannot import anmrehab ({shown}); install "
            f"anmrehab {version} in the workers' Python environment (pip install "
            f'"anmrehab[dask]=={version}") and start them again'
        )
    if other:
        shown = ", ".join(f"{w} has {v}" for w, v in other[:2]) + (", …" if len(other) > 2 else "")
        raise ClusterError(
            f"{len(other)} Dask worker(s) run another anmrehab version ({shown}; this is "
            f"{version}): results would mix versions; install anmrehab {version} on every "
            f"worker"
        )
