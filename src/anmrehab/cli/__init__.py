"""The ``anmrehab`` command line: the only package that prints for people or reads argv.

One module per command (or command group); each registers itself on the ``cli`` group of
:mod:`anmrehab.cli.app`. Every command answers bad input (a wrong path, a malformed CSV, an
out-of-range option) with one line on stderr, ``anmrehab: error: ...``, and exit status 2,
never a traceback.
"""

from anmrehab.cli import compare, dtw, learn, plan, reproduce, trsp, world  # noqa: F401
from anmrehab.cli.app import cli, fail, main

__all__ = ["cli", "fail", "main"]
