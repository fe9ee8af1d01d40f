"""The schema's number patterns against the whitelist parser: a pattern never rejects a
text that the parser accepts for its field, and it rejects what a regex can see is wrong."""

from __future__ import annotations

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from service.models import (
    ALGEBRAIC_PATTERN,
    ANGLE_PATTERN,
    HEIGHT_PATTERN,
    LENGTH_PATTERN,
    NONZERO_PATTERN,
    RATIONAL_PATTERN,
    SLOPE_PATTERN,
)
from solver.errors import InvalidNumber
from solver.numbers.parse import parse_algebraic, parse_angle, parse_rational
from tests.budget import examples

TOKENS = ["0", "1", "2", "3", "7", "10", "01", "00", "0.5", ".5", "1.", "1e3", "2E-1", "1j",
          "+", "-", "*", "/", "**", "(", ")", ",", " ", "\t", "pi", "sqrt", "cbrt", "root",
          "tan", "sin", "cos", "atan", "e", "x", "_", ".", "\n", "\xa0"]
texts = st.lists(st.sampled_from(TOKENS), min_size=1, max_size=9).map("".join)


def _accepts(parse, text: str) -> bool:
    try:
        value = parse(text, field="f")
    except InvalidNumber:
        return False
    return value is not None


def _height(text: str, field: str):
    value = parse_rational(text, field=field)
    return value if 0 < value < 1 else None


def _length(text: str, field: str):
    value = parse_rational(text, field=field)
    return value if value > 0 else None


def _slope(text: str, field: str):
    value = parse_algebraic(text, field=field)
    return value if value > 0 else None


def _nonzero(text: str, field: str):
    value = parse_algebraic(text, field=field)
    return value if value != 0 else None


@pytest.mark.parametrize(("parse", "pattern"), [
    (parse_rational, RATIONAL_PATTERN), (parse_algebraic, ALGEBRAIC_PATTERN),
    (parse_angle, ANGLE_PATTERN), (_height, HEIGHT_PATTERN), (_length, LENGTH_PATTERN),
    (_slope, SLOPE_PATTERN), (_nonzero, NONZERO_PATTERN)])
@settings(max_examples=examples(3000, fast=100), deadline=None)
@given(text=texts)
def test_a_pattern_never_rejects_what_the_parser_accepts(parse, pattern, text):
    if _accepts(parse, text):
        assert re.search(pattern, text), text


@pytest.mark.parametrize(("pattern", "good", "bad"), [
    (RATIONAL_PATTERN, ["1/3", " -0.25\n", "2**-3", "(1/3+1/4)", "1e-3", "00", "1.e5"],
     ["1 2", "1+", "*2", "pi", "sqrt(2)", "1;2", "x", "1j", ""]),
    (HEIGHT_PATTERN, ["1/3", "0.5", "1/3+1/4", "5e-1"], ["1", "0", "3.", "0.0", " 2 "]),
    (ALGEBRAIC_PATTERN, ["sqrt(2)", "1+sqrt(3)/2", "2**(1/3)", "tan(pi/8)", "root(5, 4)"],
     ["exp(1)", "x", "__import__('os')", "1;2", "a=1", "1j"]),
    (LENGTH_PATTERN, ["5", "1/2", "--1"], ["0", "-3", " 0.0 ", "0e5"]),
    (SLOPE_PATTERN, ["sqrt(2)", "3/2", "-(-1)"], ["0", "-1", "00.0", " - 2"]),
    (NONZERO_PATTERN, ["-1", "sqrt(2)"], ["0", "+0", ".0"]),
    (ANGLE_PATTERN, ["pi/4", "3*pi/8", "atan(2)", "atan(sqrt(2))"], ["log(2)", "x", "1j"]),
])
def test_patterns_accept_and_reject(pattern, good, bad):
    for text in good:
        assert re.search(pattern, text), text
    for text in bad:
        assert not re.search(pattern, text), text


def test_the_range_text_refuses_what_a_pattern_can_see_is_not_0_lt_a_lt_b():
    from service.models_atlas import SLOPE_TEXT_PATTERN

    for text in ["1:2", "1/2 : 3", " 1:4", "(1):4"]:
        assert re.search(SLOPE_TEXT_PATTERN, text), text
    for text in ["0:0", "1:1", "-1:2", "1:0", "0.0:1", "2:-3", "1", ":"]:
        assert not re.search(SLOPE_TEXT_PATTERN, text), text
