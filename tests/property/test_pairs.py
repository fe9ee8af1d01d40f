"""The walk on pairs of integers against the step-by-step engine: the same answer.

:func:`~solver.engine.pairs.walk_pairs` walks an irrational slope of any degree with a
rational height on pairs ``(x + y*s)/G``, ``(x + y/s)/G``, deciding signs and floors by
a fixed-point approximation of ``s`` and ``1/s`` with the field's exact comparison on a
near tie.  On about 1,200 random specs (slopes of degree 2 to 6: ``2**(1/3)``,
``tan(pi/7)``, ``1+3**(1/4)``, ``2**(1/5)``, ``2**(1/3)+sqrt(3)``, roots of random cubics
the parser reads, each scaled or inverted in its field) it must be
:func:`~solver.engine.run.step_by_step` field by field (outcome, bounces, exit point,
crossings, itinerary, budget), undecided answers included, for rational heights and
heights ``a + b/s``; so must the default ``run``, which starts with it.  With a 2-bit
approximation almost every comparison is a near tie, which exercises the exact fallback
on the same specs.
"""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from gmpy2 import mpq
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome
from solver.engine import pairs as pairs_module
from solver.engine.pairs import PRECISION, pair_walkable, slope_constants, walk_pairs
from solver.engine.run import step_by_step
from solver.numbers.exact import as_number, from_sympy
from solver.numbers.parse import parse_algebraic
from tests.budget import examples
from tests.chains import chains
from tests.property.test_scaled import assert_decides_as_reference, fields, long_chains

HEADINGS = st.sampled_from(["up", "down"])
NAMED = ["2**(1/3)", "tan(pi/7)", "1+3**(1/4)", "root(2, 5)", "cbrt(2)+sqrt(3)", "sqrt(2)",
         "tan(pi/8)"]


@st.composite
def cubic_roots(draw):
    """The text of a root of a random cubic, as the parser reads it: ``p + q*cbrt(r)``
    (a root of ``(x - p)**3 = q**3 * r``) or Cardano's ``cbrt(a + sqrt(b)) + cbrt(a -
    sqrt(b))`` with ``a*a - b = c**3`` (a root of ``x**3 - 3*c*x - 2*a``)."""
    if draw(st.booleans()):
        p = draw(st.fractions(0, 3, max_denominator=3))
        q = draw(st.integers(1, 3))
        r = draw(st.integers(2, 12))
        assume(round(r ** (1 / 3)) ** 3 != r)
        return f"{p}+{q}*cbrt({r})"
    a = draw(st.integers(2, 7))
    c = draw(st.integers(1, 3))
    b = a * a - c**3
    assume(b > 0 and math.isqrt(b) ** 2 != b)
    return f"cbrt({a}+sqrt({b}))+cbrt({a}-sqrt({b}))"


@st.composite
def slopes(draw):
    """An irrational slope: a named one or a random cubic root, scaled or inverted in its
    own field (so that it is not the field's generator)."""
    text = draw(st.one_of(st.sampled_from(NAMED), cubic_roots()))
    theta, field = from_sympy(parse_algebraic(text, field="slope"))
    assume(field is not None and field.degree >= 2)
    scale = draw(st.sampled_from([1, 3, 10, mpq(1, 7)]))
    s = theta * scale
    if draw(st.booleans()):
        s = s.inverse()
    return s, field


def heights(field):
    return st.fractions(0, 1, max_denominator=30).filter(lambda y: 0 < y < 1).map(
        lambda y: as_number(mpq(y.numerator, y.denominator), field))


def assert_walks_as_reference(chain, start, budget):
    got = walk_pairs(chain, start.y0, start.slope, start.heading, budget=budget, limit=None)
    want = step_by_step(chain, start, budget=budget)
    assert fields(got) == fields(want)
    return got


@settings(max_examples=examples(600, fast=15), deadline=None)
@given(st.one_of(chains(), chains(coarse=True)), slopes(), st.data(), HEADINGS,
       st.sampled_from([1, 50, 5000]))
def test_pairs_walk_is_the_reference(chain, slope, data, heading, budget):
    s, field = slope
    start = EntranceStart(data.draw(heights(field)), s, heading)
    assert pair_walkable(start.y0, start.slope)
    assert_walks_as_reference(chain, start, budget)
    assert_decides_as_reference(chain, start, budget)


@settings(max_examples=examples(250, fast=6), deadline=None)
@given(st.one_of(chains(), chains(coarse=True)), slopes(),
       st.fractions(-3, 3, max_denominator=7).filter(bool),
       st.sampled_from([mpq(0), mpq(1, 3), mpq(1, 2), mpq(1)]), HEADINGS)
def test_heights_a_plus_b_over_s(chain, slope, b, c, heading):
    """A height ``a + b/s`` in (0, 1) (the kind of the partition's cut points), here
    ``(frac(b/s) + c) / 2``, walks on pairs too; an irrational height ``a + b*s`` of a
    field of degree >= 3 is no pair, and run() answers it by the other walks."""
    s, field = slope
    b = mpq(b.numerator, b.denominator)

    def height(x):
        return (x - math.floor(x) + c) / 2

    y0 = height(s.inverse() * b)
    start = EntranceStart(y0, s, heading)
    assert pair_walkable(y0, s)
    assert_walks_as_reference(chain, start, 2000)
    assert_decides_as_reference(chain, start, 2000)
    if field.degree >= 3:
        other = height(s * b)
        assert not pair_walkable(other, s)
        assert_decides_as_reference(chain, EntranceStart(other, s, heading), 2000)


@settings(max_examples=examples(150, fast=8), deadline=None)
@given(long_chains(), slopes(), st.fractions(Fraction(1, 1000), Fraction(999, 1000),
                                             max_denominator=1000), HEADINGS)
def test_pairs_walk_on_long_chains(chain, slope, y0, heading):
    """Up to 40 segments, lengths up to 10**6: runs longer than run()'s hand-over."""
    s, field = slope
    assume(0 < y0 < 1)
    start = EntranceStart(as_number(mpq(y0.numerator, y0.denominator), field), s, heading)
    assert_walks_as_reference(chain, start, 3000)
    assert_decides_as_reference(chain, start, 3000)


@settings(max_examples=examples(200, fast=5), deadline=None)
@given(st.one_of(chains(), chains(coarse=True)), slopes(), st.data(), HEADINGS)
def test_near_ties_fall_back_to_the_field(chain, slope, data, heading):
    """With 2 bits of approximation nearly every sign and floor is a near tie: the
    field's exact comparison decides them, with the same answers."""
    s, field = slope
    start = EntranceStart(data.draw(heights(field)), s, heading)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(pairs_module, "PRECISION", 2)
        mp.setattr(pairs_module, "_CONSTANTS", {})
        assert_walks_as_reference(chain, start, 2000)


@pytest.mark.parametrize("text", NAMED)
def test_slope_constants_are_certified_floors(text):
    """``floor(s * 2**P) / 2**P < s < (floor + 1) / 2**P``, and the same for ``1/s``,
    checked by the field's exact order."""
    s, _field = from_sympy(parse_algebraic(text, field="slope"))
    t, big_s, big_t = slope_constants(s)
    assert t * s == 1
    for k, big in ((s, big_s), (t, big_t)):
        assert mpq(big, 1 << PRECISION) < k < mpq(big + 1, 1 << PRECISION)
    assert slope_constants(s)[1] == big_s


def test_a_near_tie_is_decided_exactly():
    """``x + y*s`` within ``1/y`` of 0 (continued-fraction-like: ``x = -floor(y*s)``) for
    ``y`` far above ``2**PRECISION``: the fixed point cannot decide, the field does."""
    s, _field = from_sympy(parse_algebraic("2**(1/3)", field="slope"))
    _t, big_s, _big_t = slope_constants(s)
    for y in (10**30, -(10**30) - 7, 3 ** 70):
        x = -math.floor(s * y)
        exact = (s * y + x).sign()
        assert pairs_module._sign(x, y, big_s, s) == exact
        assert pairs_module._floor(x, y, 1, big_s, s) == math.floor(s * y + x)
        assert pairs_module._floor(x, y, 7, big_s, s) == math.floor((s * y + x) / 7)


def test_walk_pairs_reaches_the_budget_like_the_reference():
    """A run cut by the budget: undecided, with the same crossings and itinerary."""
    from solver.geometry import Chain

    chain = Chain.build([mpq(400), mpq(300), mpq(500)], ["right", "left"], "end")
    s, field = from_sympy(parse_algebraic("2**(1/3)/1000", field="slope"))
    start = EntranceStart(as_number(mpq(1, 3), field), s, "up")
    d = assert_walks_as_reference(chain, start, 100)
    assert d.outcome is Outcome.UNDECIDED
    assert d.budget == {"crossings": 100}
