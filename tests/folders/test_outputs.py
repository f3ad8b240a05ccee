"""Who writes what (``anmrehab.folders.OUTPUTS``): the names are narrow enough to tell a
user's file from a command's, and wide enough for everything a command writes."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from anmrehab.folders import OUTPUTS

RESULTS = Path(__file__).parents[2] / "results"
#: The committed results, each written by one command with every figure on.
COMMITTED = {
    "world": "anmrehab reproduce world",
    "toronto": "anmrehab reproduce toronto",
    "compare/world": "anmrehab compare",
    "compare/toronto": "anmrehab compare",
    "plan_P04_Fwr_Bck_L": "anmrehab plan",
}


@pytest.mark.parametrize("folder", list(COMMITTED))
def test_every_committed_result_is_its_commands_by_name(folder):
    output = OUTPUTS[COMMITTED[folder]]
    names = [n for n in os.listdir(RESULTS / folder) if not n.startswith(".")]
    assert names
    assert [n for n in names if not output.owns(n)] == []


@pytest.mark.parametrize(
    ("command", "users"),
    [
        ("anmrehab world", ["notes.csv", "data.csv", "photo.png", "README.md"]),
        ("anmrehab plan", ["photo.png", "notes.md", "README.md", "data.csv"]),
        ("anmrehab reproduce world", ["notes.md", "data.csv", "photo.png", "index.html"]),
        ("anmrehab compare", ["notes.md", "data.csv", "photo.png"]),
        ("anmrehab trsp match", ["notes.md", "data.csv", "photo.png"]),
        ("anmrehab learn", ["notes.md", "data.csv", "photo.png", "input.csv"]),
    ],
)
def test_a_users_ordinary_files_are_not_a_commands_names(command, users):
    assert [n for n in users if OUTPUTS[command].owns(n)] == []
