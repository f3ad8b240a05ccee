"""The ``anmrehab`` command line: the only package that prints for people or reads argv.

Each command has an options module here (``world``, ``learn``, ``reproduce``, ``compare``,
``plan``, ``trsp``, ``dtw``: its options and help, importing only click) and a body in
:mod:`anmrehab.cli.run` (the work, with the library imported), loaded only when the command
runs (:mod:`anmrehab.cli.app`). Every command answers bad input (a wrong path, a malformed CSV,
an out-of-range option) with one line on stderr, ``anmrehab: error: ...``, and exit status 2,
never a traceback.
"""

from anmrehab.cli.app import cli, fail, main

__all__ = ["cli", "fail", "main"]
