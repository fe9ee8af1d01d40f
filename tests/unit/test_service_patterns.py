"""The schema's number patterns against the whitelist parser: a pattern never rejects a
text that the parser accepts for its field, and it rejects what a regex can see is wrong."""

from __future__ import annotations

import ast
import re
from unittest import mock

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
from service.patterns import EXACT_DEPTH, pattern
from solver.errors import InvalidNumber
from solver.numbers import parse as parse_mod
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
@settings(max_examples=examples(3000), deadline=None)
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


# -- the grammar's patterns and the parser agree on the syntax, both ways -----------------

# (no token of 60 digits: a literal with a point whose two sides hold more than 60 digits
# together is the one lexical rule the patterns leave to the description)
SYNTAX_TOKENS = ["0", "1", "7", "00", "07", "0.5", ".5", "1.", "1e3", "2E-1", "1e61", "1e060",
                 "1" * 61, "1j", "+", "-", "*", "/", "**", "(", ")", "(", ")", ",", " ", "\t",
                 "pi", "sqrt", "cbrt", "root", "tan", "atan", "e", "x", ".", "\n", "="]
syntax_texts = st.lists(st.sampled_from(SYNTAX_TOKENS), min_size=1, max_size=14).map("".join)
NEED = {"rational": parse_mod._NEED_RATIONAL, "algebraic": parse_mod._NEED_ALGEBRAIC,
        "angle": parse_mod._NEED_ANGLE}
GRAMMAR = {"rational": pattern(algebraic=False), "algebraic": pattern(algebraic=True),
           "angle": pattern(algebraic=True, angle=True)}


def _syntax_ok(kind: str, text: str) -> bool:
    """Whether the parser's syntax stage takes ``text`` for ``kind`` (lexing, Python's
    parser, the whitelist of nodes, names and calls), leaving out the caps on parts and tree
    depth, which no pattern states; a rational has no name and no call."""
    stripped = text.strip()
    if not stripped:
        return False
    try:
        with mock.patch.multiple(parse_mod, MAX_NODES=10**6, MAX_DEPTH=10**6):
            walker = parse_mod._Walker(stripped, "f", NEED[kind])
    except InvalidNumber:
        return False
    if kind == "rational":
        return not any(isinstance(n, ast.Name | ast.Call) for n in ast.walk(walker.body))
    return True


def _parens(text: str) -> int:
    depth = deepest = 0
    for char in text:
        depth += {"(": 1, ")": -1}.get(char, 0)
        deepest = max(deepest, depth)
    return deepest


@pytest.mark.parametrize("kind", sorted(GRAMMAR))
@settings(max_examples=examples(1500), deadline=None)
@given(text=syntax_texts)
def test_a_grammar_pattern_is_the_parsers_syntax(kind, text):
    """Exact to EXACT_DEPTH nested parentheses; deeper, the pattern takes at least what the
    parser takes."""
    matches, parses = bool(re.search(GRAMMAR[kind], text)), _syntax_ok(kind, text)
    if _parens(text) <= EXACT_DEPTH:
        assert matches == parses, text
    else:
        assert matches or not parses, text


@pytest.mark.slow  # drawing from a pattern of thousands of characters takes ~0.2 s a text
@pytest.mark.parametrize("kind", sorted(GRAMMAR))
@settings(max_examples=examples(40), deadline=None)
@given(data=st.data())
def test_what_the_pattern_generates_the_parser_reads(kind, data):
    """The other way round: texts drawn from the pattern itself (as a schema generator
    draws them) pass the parser's syntax stage."""
    text = data.draw(st.from_regex(GRAMMAR[kind]).filter(lambda t: len(t) <= 256))
    assert _syntax_ok(kind, text), text


def test_parentheses_past_the_exact_depth_are_read_loosely():
    deep = "(" * 8 + "1" + ")" * 8
    assert parse_rational(deep, field="f") == 1
    assert re.search(RATIONAL_PATTERN, deep)
    assert re.search(RATIONAL_PATTERN, "(" * EXACT_DEPTH + "(1))" + ")" * EXACT_DEPTH)
    assert not re.search(RATIONAL_PATTERN, "(" * (EXACT_DEPTH - 1) + "(1))" + ")" * EXACT_DEPTH)


def test_a_call_has_no_trailing_comma():
    assert not re.search(ALGEBRAIC_PATTERN, "sqrt(2,)")
    with pytest.raises(InvalidNumber, match="trailing comma"):
        parse_algebraic("sqrt(2,)", field="f")
