"""The number grammar and the limits every reader shares (``anmrehab.data.reading``)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from anmrehab.data.reading import check_input_file, max_rows, parse_number
from anmrehab.schema import env


@pytest.mark.parametrize(
    ("text", "value"),
    [("12", 12.0), ("-0.5", -0.5), (".5", 0.5), ("5.", 5.0), ("+1e-3", 1e-3), (" 2 ", 2.0),
     ("1E5", 1e5)],
)  # fmt: skip
def test_plain_decimals_are_numbers(text, value):
    assert parse_number(text) == value


@pytest.mark.parametrize(
    ("text", "why"),
    [("1_0", "not a number"), ("１", "not a number"), ("١٢", "not a number"),
     ("0x10", "not a number"), ("1,5", "not a number"), ("", "not a number"),
     ("nan", "not finite"), ("-Infinity", "not finite"), ("1e999", "not finite")],
)  # fmt: skip
def test_what_float_would_take_is_refused(text, why):
    with pytest.raises(ValueError, match=why):
        parse_number(text)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_every_finite_float_reads_back_from_its_repr(x):
    assert parse_number(repr(x)) == x and math.isfinite(parse_number(repr(x)))


def test_files_that_are_not_regular_are_refused(tmp_path):
    with pytest.raises(ValueError, match="a device"):
        check_input_file("/dev/zero", max_bytes=100, raise_with="")
    with pytest.raises(ValueError, match="a folder"):
        check_input_file(tmp_path, max_bytes=100, raise_with="")
    big = tmp_path / "big.csv"
    big.write_text("x" * 1000)
    with pytest.raises(ValueError, match="raise it so"):
        check_input_file(big, max_bytes=100, raise_with="raise it so", limit="10 rows")
    assert check_input_file(big, max_bytes=1000, raise_with="").st_size == 1000


def test_the_row_limit_variable(monkeypatch):
    monkeypatch.setenv("ANMREHAB_MAX_ROWS", "50,000")
    assert max_rows() == 50_000
    monkeypatch.setenv("ANMREHAB_MAX_ROWS", "0")
    monkeypatch.setattr(env, "_REPORTED", set())
    with pytest.warns(env.EnvironmentValueWarning, match=r"ANMREHAB_MAX_ROWS='0' must be in"):
        assert max_rows() == 20_000  # the documented fallback
