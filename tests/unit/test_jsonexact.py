"""solver.jsonexact: a JSON number is an integer exactly when its text has a zero fraction."""

from __future__ import annotations

from decimal import Decimal

import pytest
from hypothesis import given
from hypothesis import strategies as st

from solver.jsonexact import MAX_INTEGER_DIGITS, exact_number, json_integer, loads, shown


@pytest.mark.parametrize(("text", "value"), [
    ("1.0", 1), ("-2.50e1", -25), ("3154122.0", 3154122), ("1e400", 10**400), ("0.0", 0),
    ("-0.0", 0), ("0.5", Decimal("0.5")), ("4.0000000000000001", Decimal("4.0000000000000001")),
    (f"1e{MAX_INTEGER_DIGITS}", Decimal(f"1e{MAX_INTEGER_DIGITS}")),
])
def test_a_number_is_read_from_its_text(text, value):
    got = loads(text)
    assert got == value
    assert type(got) is type(value)


def test_integers_and_strings_are_left_as_they_are():
    assert loads('{"a": [7, "1.0", true, null]}') == {"a": [7, "1.0", True, None]}


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_a_float_and_its_json_text_agree(x):
    """Python's road (a float handed to parse_query) and JSON's (its text, read exactly)
    find the same integer, or the same shown value."""
    read = exact_number(repr(x))
    assert json_integer(x) == json_integer(read)
    if json_integer(x) is None:
        assert isinstance(read, Decimal)
        assert shown(x) == shown(read)


def test_a_bool_is_no_integer():
    assert json_integer(True) is None
    assert json_integer(Decimal("NaN")) is None
