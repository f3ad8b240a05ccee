"""What tests share that is not a fixture: the one in-process runner of the command line, and
the families of its messages.

:func:`run_cli` runs ``anmrehab ARGV`` in this process (the ``cli`` fixture of
``tests/conftest.py`` binds it to ``capsys``). :data:`FAMILIES` holds, per family of
messages, what a message of that family says; :func:`assert_family` checks a line against
it, so that a wording is pinned once per family rather than once per case.
"""

from __future__ import annotations

import re

from anmrehab.cli import main

__all__ = ["FAMILIES", "assert_family", "run_cli"]


def run_cli(argv, capsys) -> tuple[int, str, str]:
    """``anmrehab ARGV`` in this process: (exit status, stdout, stderr)."""
    try:
        main([str(a) for a in argv])
        code = 0
    except SystemExit as exc:
        code = 0 if exc.code is None else exc.code if isinstance(exc.code, int) else 1
    out = capsys.readouterr()
    return code, out.out, out.err


#: What a message of each family says (a regular expression, searched in the line).
FAMILIES = {
    # the schema's values (anmrehab.schema.base)
    "range": r"must be (in [\[(]-?[\d.^ e-]+, [\d.^ e-]+[\])]|[≥≤<>] )",
    "whole": r"must be a whole number",
    "number": r"must be a (finite )?number",
    "bool": r"must be true or false",
    "choice": r"must be one of '",
    "list": r"needs \d+ values|must be a list",
    "text": r"must be text",
    "missing": r"is missing",
    "object": r"a JSON object is needed|must be a JSON object",
    "json": r"not valid JSON",
    "unknown": r"unknown field",
    "near-miss": r"did you mean '[^']+'\?",
    # click's options
    "click-range": r"is not in the range",
    "click-int": r"is not a valid integer",
    "click-choice": r"is not one of|Invalid value for",
    "usage": r"No such (option|command)|Missing (argument|option)",
    # the learner and its runs
    "ignored": r"cannot be used with --(init|resume)",
    "hours": r"would take about .* here \(.* measured on .*\); .* or add --yes to go ahead",
    "endless": r"a random population would take endless draws; give p_empty ≤",
    "sites": r"more enzymes than the",
    "memory": r"GiB of memory",
    "rule": r"cycles_done \d+ is more than cycles \d+",
    "fires": r"fires on this input with these parameters",
    "margin": r"rom_margin .* is wider than the range of motion of",
    "nests": r"not valid (JSON|TOML|YAML): it nests too deeply",
    "digits": r"not valid (JSON|TOML|YAML): Exceeds the limit \(4300 digits\)",
    "list-or-type": r"must be a list|input should be a valid list",
    "format": r"format must be 1|format must be one of|input should be 1",
    # files
    "no-file": r"no such (file|folder|checkpoint file)",
    "not-regular": r"is a (device|pipe|socket|folder)|not a regular file",
    "not-a-number": r"is not a number: ",
    "not-finite": r"NaN and inf are not allowed",
    "permission": r"cannot be read \(Permission denied\)|is not readable",
    "disk-full": r"(?i)no space left on|the disk is full",
    "empty": r"is empty",
    "header": r"no valid header|add a header",
    "columns": r"has \d+ column\(s\)",
    "too-few": r"at least 2",
    "time-order": r"does not increase \(it (equals|is below)",
    "not-utf8": r"UTF-8",
    "too-big": r"MiB, and the most a file of|MiB, and the limit is",
    "too-large": r"too large",
    "row-limit": r"more than the limit of",
    # output folders (anmrehab.folders)
    "out-file": r"is a file, not a folder",
    "out-cannot-create": r"cannot create it",
    "out-long-name": r"255 bytes",
    "out-link": r"symbolic link",
    "out-link-loop": r"loop of symbolic links",
    "out-foreign": r"did not write \(",
    "out-other-command": r"holds the results of `anmrehab",
}


def assert_family(line: str, family: str) -> None:
    """``line`` is a message of ``family`` (:data:`FAMILIES`)."""
    assert re.search(FAMILIES[family], line), f"not a {family!r} message: {line!r}"
