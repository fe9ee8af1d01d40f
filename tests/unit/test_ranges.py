"""``A:B[:N]`` ranges: exact ends through the whitelist parser, the field named, one click type."""

from __future__ import annotations

import click
import pytest
from gmpy2 import mpq

from cli.params import RangeType
from solver.errors import InvalidInput, InvalidNumber
from solver.numbers.ranges import Range, parse_range


@pytest.mark.parametrize(("text", "options", "expected"), [
    ("1/2:3", {}, Range(mpq(1, 2), mpq(3))),
    (" 0.25 : 2 ", {}, Range(mpq(1, 4), mpq(2))),
    ("1:3:5", {"count": True}, Range(mpq(1), mpq(3), 5)),
    ("4", {"single": True, "integer": True}, Range(mpq(4), mpq(4))),
    ("2:1", {}, Range(mpq(2), mpq(1))),  # order is the caller's to check
])
def test_good_ranges(text, options, expected):
    assert parse_range(text, field="f", **options) == expected


@pytest.mark.parametrize(("text", "options"), [
    ("1", {}),
    ("1:2:3", {}),
    ("1:2", {"count": True}),
    ("1:2:3/2", {"count": True}),
    ("1:", {}),
    ("1/2:3", {"integer": True}),
    ("1:2:3:4", {"count": True}),
    (None, {}),
])
def test_bad_shapes_name_the_field(text, options):
    with pytest.raises(InvalidInput) as info:
        parse_range(text, field="slope_range", **options)
    assert info.value.field == "slope_range"


@pytest.mark.parametrize("text", ["__import__('os'):1", "1:sqrt(2)", "1:2**10000", "x:1"])
def test_ends_are_parsed_never_evaluated(text):
    with pytest.raises(InvalidNumber) as info:
        parse_range(text, field="lengths")
    assert info.value.field == "lengths"


def test_grid_is_exact_and_inclusive():
    assert Range(mpq(1), mpq(2), 5).grid() == [mpq(1), mpq(5, 4), mpq(3, 2), mpq(7, 4), mpq(2)]
    assert Range(mpq(3), mpq(9), 1).grid() == [mpq(3)]
    with pytest.raises(ValueError, match="count"):
        Range(mpq(1), mpq(2)).grid()


def test_the_click_type_names_the_option():
    option = click.Option(["--slope-range"], type=RangeType())
    assert RangeType().convert("1:2", option, None) == Range(mpq(1), mpq(2))
    with pytest.raises(InvalidInput) as info:
        RangeType(count=True).convert("1:2", option, None)
    assert info.value.field == "slope_range"
    assert RangeType(count=True).name == "A:B:N"
