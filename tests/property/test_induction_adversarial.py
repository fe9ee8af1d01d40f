"""Adversarial draws for the decision by induction and the hand-over (review, session 10).

Against the step-by-step engine, field by field: coarse integer chains (exact wall hits
abound) and chains of up to 40 segments, every exit, both headings; slopes p/q with small
p, q and their inverses, the shared surds over 1..100 and their inverses, cubics and
quartics (rank-3 coordinates), near-rationals ``p/q +- sqrt(d)/10^e`` (near-ties in the
crossing map) and small slopes (long motions); heights with denominators up to 40 and, at
quadratic slopes, heights ``a + b * s``.  :func:`decide` may decline (None) but must not
raise, also on windows from 1 segment and with a few batches allowed; :func:`run` and the
accelerated engine with the hand-over forced after 1..5 exact steps must be the reference;
the coordinates' comparisons and floors on near-ties must be the field's.

The counts (1000, 300, 500, 300, 300) keep the file near a minute of ``make test`` (4 s fast); the
review ran it at 3000, 1500, 1500, 600 and 1500, twice, without a failure.
"""

from __future__ import annotations

import math

import sympy
from gmpy2 import mpq
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome, run
from solver.engine.accelerate import run_accelerated
from solver.engine.induction.coordinates import Frame
from solver.engine.induction.decide import BATCHES, decide
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.chains import SURDS, chains, surd_expr
from tests.property.test_handover import early
from tests.property.test_induction import same_itinerary

BUDGET = 200_000
HIGHER = [sympy.cbrt(2), 1 + sympy.cbrt(3), sympy.root(2, 4), sympy.root(5, 4) - 1]


@st.composite
def adversarial_slopes(draw):
    """p/q with small p, q (or q/p), a shared surd over 1..100 (or its inverse), or a cubic
    or quartic over 1..100 (rank 3 coordinates), or a near-rational ``p/q +- sqrt(d)/10^e``
    (near-ties in the crossing map's lengths, e up to 30)."""
    kind = draw(st.integers(0, 6))
    if kind == 6:
        near = sympy.sqrt(draw(st.sampled_from([2, 3, 5]))) / sympy.Integer(10) ** draw(
            st.sampled_from([5, 10, 20, 30]))
        base = sympy.Rational(draw(st.integers(1, 3)), draw(st.integers(1, 3)))
        return base + near if draw(st.booleans()) else base - near
    if kind == 5:
        expr = draw(st.sampled_from(HIGHER)) / draw(st.integers(1, 100))
        return 1 / expr if draw(st.booleans()) else expr
    if draw(st.booleans()):
        a, b, d = draw(st.sampled_from(SURDS))
        expr = surd_expr(a, b, d) / draw(st.integers(1, 100))
        assume(expr > 0)
        return 1 / expr if draw(st.booleans()) else expr
    r = sympy.Rational(draw(st.integers(1, 5)), draw(st.integers(1, 12)))
    return r if draw(st.booleans()) else 1 / r


@st.composite
def starts(draw):
    """An entrance start: a height over 1..40 or, at a quadratic slope, ``a + b * s``."""
    slope, field = from_sympy(draw(adversarial_slopes()))
    heading = draw(st.sampled_from(["up", "down"]))
    if field is not None and field.degree == 2 and draw(st.booleans()):
        a = draw(st.fractions(-3, 3, max_denominator=40))
        b = draw(st.fractions(-3, 3, max_denominator=40))
        y0 = as_number(mpq(a), field) + slope * mpq(b)
        assume(y0 > 0 and y0 < 1)
    else:
        y = draw(st.fractions(0, 1, max_denominator=40))
        assume(0 < y < 1)
        y0 = as_number(mpq(y), field)
    return EntranceStart(y0, slope, heading)


def same_decision(got, ref):
    assert (got.outcome, got.bounces, got.at, got.crossings) == \
        (ref.outcome, ref.bounces, ref.at, ref.crossings)
    assert type(got.bounces) is int
    assert type(got.crossings) is int
    same_itinerary(got.itinerary, ref.itinerary)


@settings(max_examples=examples(300, fast=8), deadline=None)
@given(st.one_of(chains(coarse=True), chains()), starts())
def test_decide_is_none_or_the_reference(chain, start):
    ref = run(chain, start, budget=BUDGET, accelerate=False)
    got = decide(chain, start)          # must not raise on a valid spec
    if got is None or ref.outcome is Outcome.UNDECIDED:
        return
    same_decision(got, ref)


@settings(max_examples=examples(150, fast=10), deadline=None)
@given(st.one_of(chains(coarse=True), chains()), starts(), st.integers(1, 5))
def test_run_with_an_early_hand_over_is_the_reference(chain, start, handover):
    ref = run(chain, start, budget=BUDGET, accelerate=False)
    with early(handover):
        got = run(chain, start, budget=BUDGET)
    if ref.outcome is Outcome.UNDECIDED or got.outcome is Outcome.UNDECIDED:
        return
    same_decision(got, ref)


@st.composite
def long_starts(draw):
    """Small slopes (1..3 over 50..3000, a shared surd over 50..1000), sometimes inverted:
    long motions at one scale, where the hand-over matters."""
    if draw(st.booleans()):
        a, b, d = draw(st.sampled_from(SURDS))
        expr = surd_expr(a, b, d) / draw(st.integers(50, 1000))
        assume(expr > 0)
    else:
        expr = sympy.Rational(draw(st.integers(1, 3)), draw(st.integers(50, 3000)))
    if draw(st.integers(0, 4)) == 0:
        expr = 1 / expr
    slope, field = from_sympy(expr)
    y = draw(st.fractions(0, 1, max_denominator=40))
    assume(0 < y < 1)
    y0 = as_number(mpq(y), field)
    if field is not None and field.degree == 2 and draw(st.booleans()):
        y1 = y0 + slope * mpq(draw(st.integers(-5, 5)))
        y0 = y1 if 0 < y1 < 1 else y0
    return EntranceStart(y0, slope, draw(st.sampled_from(["up", "down"])))


@settings(max_examples=examples(150, fast=10), deadline=None)
@given(st.one_of(chains(coarse=True), chains()), st.one_of(starts(), long_starts()),
       st.integers(1, 5))
def test_the_accelerated_engine_with_an_early_hand_over_is_the_reference(chain, start,
                                                                         handover):
    """Straight into the accelerated engine (no scaled walk first), so that short runs
    ask the induction too."""
    ref = run(chain, start, budget=BUDGET, accelerate=False)
    with early(handover):
        got = run_accelerated(chain, start, budget=BUDGET, trace_cap=None)
    if ref.outcome is Outcome.UNDECIDED or got.outcome is Outcome.UNDECIDED:
        return
    same_decision(got, ref)


@st.composite
def near_ties(draw):
    """Numbers ``a + b s`` of ``Q(s)`` for a shared surd ``s`` with huge coefficients,
    and others that differ from them by ``+-1/10^30`` or ``+-1/10^80`` (or by nothing: rational
    differences, which the shadow decides exactly) or by ``+-t^n`` for ``t`` the fractional
    part of ``s`` and ``n`` up to 150: tiny with huge coefficients, which go to the exact
    fallback."""
    a, b, d = draw(st.sampled_from(SURDS))
    scale = sympy.Rational(10) ** draw(st.sampled_from([0, -20, 20]))
    s, _ = from_sympy(surd_expr(a, b, d) * scale)
    big = st.integers(-(10**40), 10**40)
    out = []
    for _ in range(draw(st.integers(2, 5))):
        x = s * mpq(draw(big), draw(st.integers(1, 10**6))) + mpq(draw(big), 7)
        tie = mpq(draw(st.sampled_from([-1, 0, 1])), 10 ** draw(st.sampled_from([30, 80])))
        if draw(st.booleans()):     # tiny with huge coefficients: the shadow cannot tell
            tie = (s - math.floor(s)) ** draw(st.sampled_from([5, 60, 150])) * draw(
                st.sampled_from([-1, 1]))
        out += [x, x + tie]
    return out


@settings(max_examples=examples(150, fast=8), deadline=None)
@given(near_ties(), st.data())
def test_coordinates_near_ties_are_the_field(values, data):
    frame = Frame(values)
    ins = [frame.enter(v) for v in values]
    for _ in range(10):
        i = data.draw(st.integers(0, len(values) - 1))
        j = data.draw(st.integers(0, len(values) - 1))
        m = data.draw(st.integers(-3, 3))
        x, y = values[i], values[j]
        a, b = ins[i], ins[j]
        assert (a < b, a <= b, a > b, a >= b, a == b) == (x < y, x <= y, x > y, x >= y, x == y)
        assert frame.leave(a - b * m) == x - y * m
        assert (a - b > 0) == (x - y > 0)
        if y > 0:
            assert a // b == math.floor(x / y)


def test_a_tie_below_the_shadow_goes_to_the_field():
    """The draws above reach the exact fallback: ``x`` and ``x + (sqrt 2 - 1)^150``."""
    s, _ = from_sympy(sympy.sqrt(2))
    x = s * mpq(10**40 + 1, 3) + mpq(-(10**40), 7)
    y = x + (s - 1) ** 150
    frame = Frame([x, y])
    a, b = frame.enter(x), frame.enter(y)
    assert a < b
    assert frame.fallbacks > 0


@st.composite
def long_chains(draw):
    """Up to 40 segments, integer or sixth lengths, random turns (self-touching draws
    rejected) or a staircase, any exit."""
    k = draw(st.integers(2, 40))
    coarse = draw(st.booleans())
    lengths = [mpq(draw(st.integers(1, 6))) if coarse
               else mpq(draw(st.fractions(1, 9, max_denominator=6))) for _ in range(k)]
    if draw(st.booleans()):
        first = draw(st.sampled_from(["left", "right"]))
        other = "right" if first == "left" else "left"
        turns = [first if j % 2 == 0 else other for j in range(k - 1)]
    else:
        turns = [draw(st.sampled_from(["left", "right"])) for _ in range(k - 1)]
    try:
        return Chain.build(lengths, turns, draw(st.sampled_from(["end", "left", "right"])))
    except SelfIntersection:
        assume(False)
        raise


@settings(max_examples=examples(150, fast=10), deadline=None)
@given(st.one_of(long_chains(), chains(coarse=True)), starts(), st.integers(1, 4),
       st.sampled_from([None, 2, 5, 8]), st.sampled_from([1, 3, 10, BATCHES]))
def test_small_windows_are_the_reference(chain, start, window, cap, limit):
    """Windows from 1 segment on (doubled while the robot leaves them), capped or not,
    and few batches allowed: the window chains (crossing_map.window_chain) are the chain's
    own where it matters, and a limit that runs out declines (None) rather than raising."""
    ref = run(chain, start, budget=BUDGET, accelerate=False)
    got = decide(chain, start, window=window, max_window=cap, limit=limit)
    if got is None or ref.outcome is Outcome.UNDECIDED:
        return
    same_decision(got, ref)
