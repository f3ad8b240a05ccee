"""The parameters dataclass, and docs/parameters.md generated from it."""

from pathlib import Path

import pytest

from anmrehab.anm.params import ANMParams
from anmrehab.errors import OptionError
from anmrehab.schema.doc import params_markdown

DOC = Path(__file__).parents[2] / "docs" / "parameters.md"


def test_parameters_doc_is_in_step_with_the_code():
    assert DOC.read_text(encoding="utf-8") == params_markdown(), (
        "docs/parameters.md is stale: run `python scripts/write_parameters_doc.py`"
    )


def test_round_trip_and_digest():
    p = ANMParams(delta_max=8, delays=(1, 2, 3))
    q = ANMParams.from_dict(p.to_dict())
    assert p == q and p.digest() == q.digest()
    assert p.digest() != ANMParams().digest()
    assert p.diff(ANMParams()) == {"delta_max": (8, 24), "delays": ([1, 2, 3], [3, 2, 1])}


@pytest.mark.parametrize(
    "bad",
    [
        {"p_map": 1.5},
        {"n_subnets": 1},
        {"delays": (1, 2)},
        {"output_range": "x"},
        {"grid": 0},
        {"grid": 1000},
        {"n_readin": 100},
        {"delays": (0, 0, 5)},
        {"thresholds": (0, 0, 0)},
        {"energies": (-1, -1, -1)},
        {"refractory_site": -1},
        {"refractory_neuron": -3},
        {"tail_steps": -5},
        {"levels": 5000},
    ],
)
def test_bad_values_are_refused(bad):
    with pytest.raises(OptionError):
        ANMParams(**bad)


def test_unknown_field_refused():
    with pytest.raises(OptionError, match="unknown"):
        ANMParams.from_dict({"nope": 1})
