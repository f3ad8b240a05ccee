"""The one validation schema: every value a user gives and every file the project reads back.

Each value is declared once, with its type, its bounds and its meaning, and checked by
pydantic (strict: nothing is rounded or coerced); a refusal is one line saying what is wrong
and what to do. ``docs/parameters.md`` is generated from these declarations
(``python scripts/write_parameters_doc.py``).

- :mod:`~anmrehab.schema.base`: the validated frozen dataclass (``ANMParams`` and every
  learner's options are such dataclasses: bounds beside each field), the bound types and the
  one-line messages. A ground helper: it imports the standard library, numpy and pydantic.
- :mod:`~anmrehab.schema.values`: a value given as text (``--set NAME=VALUE``) read by its
  field's type.
- :mod:`~anmrehab.schema.limits`: the bounds of the command line's counts, sizes and seeds
  (plain numbers: the options modules import click only).
- :mod:`~anmrehab.schema.files`: the project's files read back (``run.json``,
  ``manifest.json``, a run record, ``SYNTHETIC.json``).
- :mod:`~anmrehab.schema.env`: the environment variables the project reads or passes to numba
  and matplotlib.
- :mod:`~anmrehab.schema.doc`: ``docs/parameters.md``.

This ``__init__`` imports nothing, so that the options modules can read
:mod:`~anmrehab.schema.limits` without pydantic.
"""
