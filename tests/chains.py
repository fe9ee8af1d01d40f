"""The shared catalogue of chains and hypothesis strategies used across the test suite."""

from __future__ import annotations

from fractions import Fraction

import sympy
from gmpy2 import mpq
from hypothesis import assume
from hypothesis import strategies as st

from solver.errors import SelfIntersection
from solver.geometry import Chain
from tests.reference import Surd

# (lengths, turns, exit, y0, slope, heading, outcome, bounces, at) -- SPEC.md worked cases
WORKED = [
    (["5"], [], "right", "1/2", "1", "up", "exit", 6, ("9/2", "0")),
    (["5"], [], "right", "1/2", "2", "up", "corner", 2, ("5", "1")),
    (["5"], [], "right", "1/2", "5/2", "up", "returned", 5, ("0", "1/2")),
    (["5"], [], "right", "1/3", "3", "up", "corner", 1, ("5", "0")),
    (["11/2"], [], "right", "1/2", "1", "up", "corner", 5, ("11/2", "0")),
]

# surd slopes a + b*sqrt(d) used by the property tests
SURDS = [(0, 1, 2), (-1, 1, 2), (1, Fraction(1, 2), 3), (0, 1, 5), (2, -1, 3), (0, 2, 7)]


def surd_expr(a, b, d):
    return sympy.Rational(a) + sympy.Rational(b) * sympy.sqrt(d)


@st.composite
def chains(draw, *, max_k=5, coarse=False):
    """Valid chains: random lengths and turns; self-touching draws are rejected."""
    k = draw(st.integers(1, max_k))
    if coarse:
        lengths = [Fraction(draw(st.integers(1, 6))) for _ in range(k)]
    else:
        lengths = [draw(st.fractions(1, 9, max_denominator=6)) for _ in range(k)]
    turns = [draw(st.sampled_from(["left", "right"])) for _ in range(k - 1)]
    exit_ = draw(st.sampled_from(["end", "left", "right"]))
    if exit_ == "end" and not coarse and draw(st.booleans()):
        lengths[-1] = draw(st.fractions(Fraction(1, 4), 3, max_denominator=5))
    try:
        return Chain.build([mpq(x) for x in lengths], turns, exit_)
    except SelfIntersection:
        assume(False)
        raise


@st.composite
def slopes(draw, *, coarse=False):
    """A rational slope, or a surd (returned as (sympy expr, Surd or Fraction))."""
    if coarse:
        q = Fraction(draw(st.sampled_from([1, 2, 3, 1, 1])), draw(st.sampled_from([1, 2, 3])))
        return sympy.Rational(q.numerator, q.denominator), q
    if draw(st.integers(0, 3)) == 0:
        a, b, d = draw(st.sampled_from(SURDS))
        return surd_expr(a, b, d), Surd(Fraction(a), Fraction(b), d)
    q = draw(st.fractions(Fraction(1, 9), 9, max_denominator=9))
    assume(q > 0)
    return sympy.Rational(q.numerator, q.denominator), q
