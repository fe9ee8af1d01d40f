"""The schema's number patterns against the whitelist parser: every text a pattern matches
passes the parser's syntax stage with its caps (pattern-accepts => parser-accepts), and the
pattern takes every text of the documented subset (service.patterns) that the parser takes."""

from __future__ import annotations

import ast
import re

import pytest
from hypothesis import HealthCheck, given, settings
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
from service.models_atlas import SLOPE_TEXT_PATTERN
from service.patterns import MAX_UNITS, pattern
from solver.errors import InvalidNumber
from solver.numbers import parse as parse_mod
from tests.budget import examples

NEED = {"rational": parse_mod._NEED_RATIONAL, "algebraic": parse_mod._NEED_ALGEBRAIC,
        "angle": parse_mod._NEED_ANGLE}
PATTERNS = {"rational": [RATIONAL_PATTERN, HEIGHT_PATTERN, LENGTH_PATTERN],
            "algebraic": [ALGEBRAIC_PATTERN, SLOPE_PATTERN, NONZERO_PATTERN],
            "angle": [ANGLE_PATTERN]}
# without the guards of a value (a lone zero, pi alone): the syntax alone
BARE = {"rational": pattern(algebraic=False), "algebraic": pattern(algebraic=True),
        "angle": pattern(algebraic=True, angle=True)}
CASES = [(kind, pattern) for kind, patterns in PATTERNS.items() for pattern in patterns]


def syntax_ok(kind: str, text: str) -> bool:
    """Whether the parser's syntax stage takes ``text`` for ``kind``: the lexer, Python's
    parser, the whitelist of nodes, names and calls, and the caps on parts and depth of the
    tree, with nothing patched; a rational has no name and no call."""
    stripped = text.strip()
    if not stripped or len(text) > parse_mod.MAX_TEXT_LENGTH:
        return False
    try:
        walker = parse_mod._Walker(stripped, "f", NEED[kind])
        for node in ast.walk(walker.body):  # the literals' digit and exponent caps
            if isinstance(node, ast.Constant):
                walker._literal(node)
    except InvalidNumber:
        return False
    if kind == "rational":
        return not any(isinstance(n, ast.Name | ast.Call) for n in ast.walk(walker.body))
    return True


# -- pattern-accepts => parser-accepts -------------------------------------------------------

TOKENS = ["0", "1", "7", "00", "07", "0.5", ".5", "1.", "1e3", "2E-1", "1e61", "9" * 61, "1j",
          "+", "-", "*", "/", "**", "(", ")", "(", ")", ",", " ", "\t", "pi", "sqrt", "cbrt",
          "root", "tan", "atan", "e", "x", ".", "\n", "=", "64", "65", "12", "13"]
token_texts = st.lists(st.sampled_from(TOKENS), min_size=1, max_size=16).map("".join)


@pytest.mark.parametrize(("kind", "pattern"), CASES)
@settings(max_examples=examples(2000), deadline=None)
@given(text=token_texts)
def test_what_a_pattern_takes_the_parser_reads(kind, pattern, text):
    if re.search(pattern, text):
        assert syntax_ok(kind, text), text


@pytest.mark.slow  # a draw from a pattern with a look-ahead takes about half a second
@pytest.mark.parametrize("kind", sorted(PATTERNS))
@settings(max_examples=examples(20), deadline=None, suppress_health_check=list(HealthCheck))
@given(data=st.data())
def test_what_a_pattern_generates_the_parser_reads(kind, data):
    """Texts drawn from the pattern itself, as a schema's generator draws them."""
    text = data.draw(st.from_regex(BARE[kind]))
    assert syntax_ok(kind, text), text


def test_the_units_bound_the_parts_and_the_depth():
    # MAX_UNITS operators is the most the guard lets through, and the parser takes it
    deepest = "+".join(["1"] * (MAX_UNITS + 1))
    assert re.search(RATIONAL_PATTERN, "(1+1+1)+1+1+1+1")
    assert not re.search(RATIONAL_PATTERN, "+".join(["1"] * (MAX_UNITS + 2)))
    assert syntax_ok("rational", deepest)


# -- the documented subset: parser-accepts => pattern-accepts --------------------------------

literals = st.one_of(st.sampled_from(["0", "1", "7", "19", "0.5", ".25", "3.", "1e-3", "2E5",
                                      "1.5e-2", "9" * 60]),
                     st.integers(1, 10**12).map(str))


def _operand(atom: st.SearchStrategy[str], algebraic: bool) -> st.SearchStrategy[str]:
    power = st.sampled_from(["", "**2", "**-3", " ** 64"] +
                            (["**(1/3)", "**(-2/5)"] if algebraic else []))
    return st.tuples(st.sampled_from(["", "-", "+"]), atom, power).map("".join)


def _expression(depth: int, algebraic: bool) -> st.SearchStrategy[str]:
    atom = literals if not algebraic else st.one_of(literals, st.just("pi"))
    if depth < 2:
        inner = _expression(depth + 1, algebraic)
        groups = [inner.map(lambda t: f"({t})")]
        if algebraic:
            flat = _expression(2, True)
            groups += [st.tuples(st.sampled_from(["sqrt", "cbrt", "tan", "sin", "cos"]),
                                 inner).map(lambda p: f"{p[0]}({p[1]})"),
                       st.tuples(flat, st.integers(1, 12)).map(lambda p: f"root({p[0]}, {p[1]})")]
        atom = st.one_of(atom, *groups)
    operand = _operand(atom, algebraic)
    most = (6, 4, 2)[depth]
    return st.lists(st.tuples(st.sampled_from(["+", "-", "*", "/", " + "]), operand),
                    max_size=most - 1).flatmap(
        lambda rest: operand.map(lambda first: first + "".join(o + t for o, t in rest)))


def _units(text: str) -> int:
    return len(re.findall(r"[-+*/,]|[A-Za-z]+", text))


@pytest.mark.parametrize("kind", sorted(PATTERNS))
@settings(max_examples=examples(600), deadline=None, suppress_health_check=list(HealthCheck))
@given(data=st.data())
def test_the_pattern_takes_the_documented_subset(kind, data):
    text = data.draw(_expression(0, kind != "rational"))
    if kind == "angle" and data.draw(st.booleans()):
        text = f"atan({text})"
    if _units(text) <= MAX_UNITS and syntax_ok(kind, text):
        assert re.search(BARE[kind], text), text


@pytest.mark.parametrize(("pattern", "good", "bad"), [
    (RATIONAL_PATTERN, ["1/3", " -0.25\n", "2**-3", "(1/3+1/4)", "1e-3", "1.e5", "((1))"],
     ["1 2", "1+", "*2", "pi", "sqrt(2)", "1;2", "x", "1j", "", "(1", "1)", "(((1)))", "07"]),
    (HEIGHT_PATTERN, ["1/3", "0.5", "1/3+1/4", "5e-1"], ["1", "0", "3.", "0.0", " 2 "]),
    (ALGEBRAIC_PATTERN, ["sqrt(2)", "1+sqrt(3)/2", "2**(1/3)", "tan(pi/8)", "root(5, 4)",
                         "(1+sqrt(5))/2", "sqrt(8)/3", "-3*sqrt(2)/5 + 7/2"],
     ["exp(1)", "x", "__import__('os')", "1;2", "a=1", "1j", "sqrt(2,)", "root(5)",
      "root(5, 13)", "2**65", "sqrt(2"]),
    (LENGTH_PATTERN, ["5", "1/2", "-(-1)"], ["0", "-3", " 0.0 ", "0e5"]),
    (SLOPE_PATTERN, ["sqrt(2)", "3/2", "-(-1)"], ["0", "-1", "00.0", " - 2"]),
    (NONZERO_PATTERN, ["-1", "sqrt(2)"], ["0", "+0", ".0"]),
    (ANGLE_PATTERN, ["pi/4", "3*pi/8", "atan(2)", "atan(sqrt(2))", "atan((1+sqrt(5))/2)"],
     ["log(2)", "x", "1j", "pi", "1+atan(2)"]),
    (SLOPE_TEXT_PATTERN, ["1:2", "1/2 : 3", "(1):4"], ["0:0", "1:1", "-1:2", "1:0", "1", ":"]),
])
def test_patterns_accept_and_reject(pattern, good, bad):
    for text in good:
        assert re.search(pattern, text), text
    for text in bad:
        assert not re.search(pattern, text), text


def test_the_examples_of_the_documentation_parse_and_match():
    for kind, text in [("algebraic", "(1+sqrt(5))/2"), ("angle", "atan((1+sqrt(5))/2)"),
                       ("algebraic", "2**(1/3)"), ("rational", "1/3+1/4")]:
        assert syntax_ok(kind, text), text
        assert re.search(PATTERNS[kind][0], text), text


def test_the_parser_reads_the_deepest_text_the_guard_allows():
    text = "sqrt(2+pi/pi)+sqrt(2+pi/pi)+1-2*3/4"
    assert _units(text) == MAX_UNITS
    assert re.search(ALGEBRAIC_PATTERN, text)
    assert syntax_ok("algebraic", text)
    with pytest.raises(InvalidNumber):  # and the cap is real: one more is refused somewhere
        parse_mod._Walker("+".join(["1"] * 40), "f", NEED["rational"])
