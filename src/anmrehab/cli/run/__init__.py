"""The bodies of the commands: what each command does once its options are parsed.

Each module here is imported only when its command runs (see :mod:`anmrehab.cli.app`), so
that the library it needs (NumPy, numba, MuJoCo, …) is not imported for ``--help`` or a usage
error.
"""
