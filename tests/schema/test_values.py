"""The schema: validated dataclasses, values given as text (``--set``), and their messages."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from anmrehab.anm.params import ANMParams
from anmrehab.baselines import make_learner
from anmrehab.errors import OptionError
from anmrehab.schema.base import Count, Real, allowed, check_value, validated
from anmrehab.schema.values import apply_sets, parse_text


def test_set_reads_each_field_by_its_type():
    base = ANMParams()
    assert apply_sets(("reference_block=none",), base).reference_block is None
    unset = base.replace(reference_block=None)
    assert apply_sets(("reference_block=8",), unset).reference_block == 8
    p = apply_sets(("skip_repeats=0", "decode=index", "p_neuron_mutation=0.4"), base)
    assert (p.skip_repeats, p.decode, p.p_neuron_mutation) == (False, "index", 0.4)
    p = apply_sets(("delays=1,2,3", "energies=[4, 5, 6]", "skip_repeats=True", "p_map=.5"), base)
    assert (p.delays, p.energies, p.skip_repeats, p.p_map) == ((1, 2, 3), (4, 5, 6), True, 0.5)
    assert apply_sets(('decode="controls"',), base).decode == "controls"
    assert apply_sets(("p_empty=0",), base).p_empty == 0.0  # a whole number is that number


@pytest.mark.parametrize(
    ("pair", "expect"),
    [
        ("skip_repeats=maybe", "skip_repeats must be true or false, got 'maybe'"),
        ("skip_repeats=2", "skip_repeats must be true or false, got 2"),
        ("skip_repeats=ture", "must be true or false"),
        ("delays=[1.9,2.9,3.9]", "delays[0] must be a whole number, got 1.9"),
        ("delays=[NaN,1,1]", "delays[0] must be a whole number"),
        ("delays=null", "delays[0] must be a whole number, got null"),
        ("delays={}", "must be a whole number"),
        ("delays=[[1],2,3]", "delays[0] must be a whole number, got [1]"),
        ("delays=[1,2]", "delays needs 3 values, got [1, 2]"),
        ("delays=[1,2,3,4]", "delays needs 3 values"),
        ("delays=" + "[" * 3000 + "]" * 3000, "at most 1,000"),
        ("p_map=1e400", "must be a finite number"),
        ("p_map=NaN", "must be a finite number"),
        ("p_map=-inf", "p_map must be"),
        ("n_subnets=99999999999999999999", "must be in [2, 1024], got 99999999999999999999"),
        ("n_subnets=" + "9" * 5000, "5,000 characters long"),
        ("n_subnets=4.0", "must be a whole number, got 4.0"),
        ("n_subnets=1e3", "must be a whole number"),
        ("n_subnets=0x10", "must be a whole number"),
        ("n_subnets=１２", "must be a whole number"),
        ("n_subnets=true", "must be a whole number"),
        ("decode=tme", "did you mean 'time'?"),
        ("decode=", "must be one of"),
        ("grid=100000", "grid must be in [2, 32]"),
        ("p_empty=1", "p_empty must be in [0, 1)"),
        ("p_empty=0.99", "give p_empty ≤ 0.95"),
        ("n_readin=100", "more enzymes than the 8×8 grid's 64 sites"),
        ("n_subnets", "write NAME=VALUE"),
        ("n_subnet=4", "did you mean 'n_subnets'"),
        ("=4", "no parameter"),
        ("reference_block=-1", "must be in [0, 10^6]"),
        ("tail_steps=1000000000", "must be in [0, 10^5]"),
    ],
)
def test_set_refuses_in_one_line(pair, expect):
    with pytest.raises(OptionError) as exc:
        apply_sets((pair,), ANMParams())
    msg = str(exc.value)
    assert expect in msg and "\n" not in msg and msg.startswith("--set ")


def test_parameters_are_checked_whenever_made():
    with pytest.raises(OptionError, match=r"ANMParams.grid must be in \[2, 32\], got 100"):
        ANMParams(grid=100)
    with pytest.raises(OptionError, match="whole number"):
        dataclasses.replace(ANMParams(), n_subnets=2.5)
    assert ANMParams(n_subnets=np.int64(4)).n_subnets == 4  # a NumPy scalar is its value
    assert ANMParams(delays=[1, 2, 3]).delays == (1, 2, 3)
    with pytest.raises(OptionError, match="stored parameters must be a JSON object"):
        ANMParams.from_dict([1, 2])


def test_learners_options_are_checked():
    with pytest.raises(OptionError, match=r"ga.p_gene must be in \[0, 1\], got 2"):
        make_learner("ga", p_gene=2)
    with pytest.raises(OptionError, match=r"ga.steps\[1\] must be in \(0, 10\]"):
        make_learner("ga", steps=(0.1, -1))
    with pytest.raises(OptionError, match=r"cmaes\.popsize must be in"):
        make_learner("cmaes", popsize=1)
    with pytest.raises(OptionError, match="must be of type ANMParams"):
        make_learner("random", params={"grid": 4})
    with pytest.raises(OptionError, match="has no option 'p_gen'; did you mean 'p_gene'"):
        make_learner("ga", p_gen=0.1)


@validated(label="demo")
class _Demo:
    count: Count[1, 10] = 3
    share: Real[0, 1] = 0.5


def test_a_new_validated_class_is_one_declaration():
    assert _Demo(count=4).count == 4
    with pytest.raises(OptionError, match=r"demo.count must be in \[1, 10\], got 11"):
        _Demo(count=11)
    with pytest.raises(OptionError, match=r"demo\.share must be a finite number"):
        _Demo(share=float("nan"))
    with pytest.raises(dataclasses.FrozenInstanceError):
        _Demo().count = 5  # type: ignore[misc]
    assert allowed(Count[1, 10]) == "a whole number in [1, 10]"
    assert check_value(Count[1, 10], 5, "n") == 5
    with pytest.raises(ValueError, match="is 1,001 characters long"):
        parse_text("1" * 1001, Count[1, 10])
