"""The scaled-integer walks against the step-by-step engine: the same answer.

``run(..., accelerate=False)`` takes :func:`~solver.engine.scaled.walk_scaled` for a
rational entrance start; :func:`~solver.engine.run.step_by_step` is the ``mpq`` walk it
transcribes.  Thousands of random rational specs (fine and corner-rich chains, long
chains, large lengths and denominators, slopes near 0 and large) must agree field by
field, and so must the default (accelerated) ``run``, which starts with the scaled walk.
For a quadratic slope the default ``run`` starts with
:func:`~solver.engine.scaled.walk_quadratic` (pairs of integers), for another irrational
one with the step-by-step walk: the same answers, undecided ones and budgets included.
"""

from __future__ import annotations

import math
from fractions import Fraction

from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome, run
from solver.engine.accelerate import run_accelerated
from solver.engine.run import DEFAULT_BUDGET, IRRATIONAL_FIRST, SCALED_FIRST, step_by_step
from solver.engine.scaled import Handoff, walk_scaled
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.chains import SURDS, chains, surd_expr

HEADINGS = st.sampled_from(["up", "down"])


def fields(d):
    return (d.outcome, type(d.bounces), d.bounces, d.at, type(d.crossings), d.crossings,
            tuple(d.itinerary), d.period, d.budget, d.trace)


def assert_decides_as_reference(chain, start, budget):
    """run()'s irrational answer is the step-by-step engine's.  The budgets count different
    steps (docs/model.md, "The budget": the accelerated engine counts its exact steps, each
    at least one crossing), so where only run() decides, the reference is run again just
    past run()'s crossing count; an undecided run() leaves the reference undecided."""
    got = run(chain, start, budget=budget)
    want = step_by_step(chain, start, budget=budget)
    if got.outcome is Outcome.UNDECIDED:
        assert want.outcome is Outcome.UNDECIDED
        return
    if want.outcome is Outcome.UNDECIDED:
        want = step_by_step(chain, start, budget=got.crossings + 1)
    assert fields(got) == fields(want)


def assert_same(chain, start):
    want = step_by_step(chain, start)
    got = run(chain, start, accelerate=False)
    assert fields(got) == fields(want)
    assert all(type(c) is type(mpq(0)) for c in got.at)
    assert fields(run(chain, start)) == fields(want)
    return got


@st.composite
def rationals(draw, lo, hi, den):
    q = draw(st.fractions(lo, hi, max_denominator=den))
    return mpq(q.numerator, q.denominator)


@settings(max_examples=examples(1200, fast=25), deadline=None)
@given(chains(), rationals(Fraction(1, 9), 9, 9), st.fractions(0, 1, max_denominator=30),
       HEADINGS)
def test_random_rational_specs(chain, slope, y0, heading):
    if not 0 < y0 < 1:
        return
    assert_same(chain, EntranceStart(mpq(y0.numerator, y0.denominator), slope, heading))


@settings(max_examples=examples(1000, fast=40), deadline=None)
@given(chains(coarse=True), st.sampled_from([mpq(1), mpq(2), mpq(1, 2), mpq(3, 2), mpq(2, 3),
                                             mpq(1, 3), mpq(3)]),
       st.sampled_from([mpq(1, 2), mpq(1, 3), mpq(2, 3), mpq(1, 4), mpq(3, 4)]), HEADINGS)
def test_corner_rich_specs(chain, slope, y0, heading):
    assert_same(chain, EntranceStart(y0, slope, heading))


@st.composite
def long_chains(draw):
    """Staircases and random walks of up to 40 segments, lengths up to 10**6 with odd
    denominators: runs longer than SCALED_FIRST, where the accelerated engine takes over."""
    k = draw(st.integers(2, 40))
    big = draw(st.booleans())
    den = draw(st.sampled_from([1, 3, 7]))
    lengths = [mpq(draw(st.integers(2 * den, (10**6 if big else 30) * den)), den)
               for _ in range(k)]
    zigzag = draw(st.booleans())
    turns = [("left" if j % 2 == 0 else "right") if zigzag else
             draw(st.sampled_from(["left", "right"])) for j in range(k - 1)]
    try:
        return Chain.build(lengths, turns, draw(st.sampled_from(["end", "left", "right"])))
    except SelfIntersection:
        return Chain.build(lengths, ["left" if j % 2 == 0 else "right" for j in range(k - 1)],
                           "end")


@settings(max_examples=examples(400, fast=20), deadline=None)
@given(long_chains(), st.one_of(rationals(Fraction(1, 60), Fraction(1, 2), 60),
                                rationals(2, 60, 5), rationals(Fraction(1, 2), 2, 13)),
       rationals(Fraction(1, 1000), Fraction(999, 1000), 1000), HEADINGS)
def test_long_and_large_specs(chain, slope, y0, heading):
    if not 0 < y0 < 1:
        return
    assert_same(chain, EntranceStart(y0, slope, heading))


def test_long_runs_hand_over_to_the_accelerated_engine():
    """A run longer than SCALED_FIRST crossings: the walk stops there, acceleration answers."""
    chain = Chain.build([mpq(400), mpq(300), mpq(500)], ["right", "left"], "end")
    start = EntranceStart(mpq(1, 3), mpq(1, 2500), "up")
    d = assert_same(chain, start)
    assert d.crossings > SCALED_FIRST


@settings(max_examples=examples(150), deadline=None)
@given(long_chains(), rationals(Fraction(1, 60), Fraction(1, 2), 60),
       rationals(Fraction(1, 1000), Fraction(999, 1000), 1000), HEADINGS,
       st.sampled_from([1, 2, 7, 64, 300]))
def test_accelerated_engine_resumes_the_walk(chain, slope, y0, heading, limit):
    """The accelerated engine resumed where the scaled walk stopped (at any crossing):
    the step-by-step engine's answer, field by field."""
    if not 0 < y0 < 1:
        return
    start = EntranceStart(y0, slope, heading)
    handoff = walk_scaled(chain, y0, slope, heading, limit=limit, guard=None, handoff=True)
    want = step_by_step(chain, start)
    if not isinstance(handoff, Handoff):
        assert want.crossings < limit  # decided before the limit: the walk's own answer
        return
    got = run_accelerated(chain, start, budget=DEFAULT_BUDGET, trace_cap=None, resume=handoff)
    assert fields(got) == fields(want)


@settings(max_examples=examples(150), deadline=None)
@given(long_chains(), rationals(Fraction(1, 60), Fraction(1, 2), 60),
       rationals(Fraction(1, 1000), Fraction(999, 1000), 1000), HEADINGS,
       st.sampled_from([1, 2, 7, 64]), st.sampled_from([1, 5, 300]))
def test_the_walk_resumes_from_its_handoff(chain, slope, y0, heading, limit, more):
    """The scaled walk resumed from its own hand-over (as the accelerated engine gives a
    stretch back, :class:`solver.engine.accelerate.rescale._Rescale`) goes on as the whole walk."""
    if not 0 < y0 < 1:
        return
    whole = walk_scaled(chain, y0, slope, heading, limit=None, guard=None)
    first = walk_scaled(chain, y0, slope, heading, limit=limit, guard=None, handoff=True)
    if not isinstance(first, Handoff):
        return
    legs = list(first.itinerary)

    def walk_on(resume, limit):
        done = walk_scaled(chain, y0, slope, heading, limit=limit, guard=None,
                           handoff=True, resume=resume)
        assert done.itinerary[0] == legs[-1]     # each piece starts with the last leg
        legs.extend(done.itinerary[1:])
        return done

    rest = walk_on(first, limit + more)
    if isinstance(rest, Handoff):
        assert rest.crossings == limit + more
        rest = walk_on(rest, None)
    assert (rest.outcome, rest.bounces, rest.at, rest.crossings) == \
        (whole.outcome, whole.bounces, whole.at, whole.crossings)
    assert tuple(legs) == whole.itinerary


def test_jumps_that_do_not_pay_give_the_walk_back():
    """A run handed over early (a long run predicted) whose jumps pay little: the scaled
    walk takes stretches back (_Rescale), and the answer is the step-by-step engine's."""
    chain = Chain.build([mpq(46), mpq(18), mpq(80, 11), mpq(37, 7), mpq(50, 7)],
                        ["right", "right", "left", "right"], "end")
    start = EntranceStart(mpq(31, 99), mpq(7, 4099), "up")
    handoff = walk_scaled(chain, start.y0, start.slope, "up", limit=16, guard=None,
                          handoff=True)
    stats: dict[str, int] = {}
    got = run_accelerated(chain, start, budget=DEFAULT_BUDGET, trace_cap=None,
                          resume=handoff, stats=stats)
    assert stats.get("rescaled", 0) >= 1
    assert fields(got) == fields(step_by_step(chain, start))
    assert fields(run(chain, start)) == fields(got)


@settings(max_examples=examples(300, fast=15), deadline=None)
@given(long_chains(), st.sampled_from(SURDS), st.sampled_from([1, 10, 100]),
       st.sampled_from([mpq(1, 3), mpq(1, 2), mpq(5, 7)]), HEADINGS,
       st.sampled_from([1, 40, IRRATIONAL_FIRST, IRRATIONAL_FIRST + 1, 2000]))
def test_irrational_first_crossings(chain, surd, scale, y0, heading, budget):
    """An irrational start's first crossings step by step, then acceleration: the same
    answer as the step-by-step engine, undecided ones (and their budget) included."""
    slope, field = from_sympy(surd_expr(*surd) / scale)
    start = EntranceStart(as_number(y0, field), slope, heading)
    assert_decides_as_reference(chain, start, budget)


@settings(max_examples=examples(600, fast=30), deadline=None)
@given(st.one_of(chains(), chains(coarse=True)), st.sampled_from(SURDS),
       st.sampled_from([1, 3, 10]), st.booleans(),
       st.fractions(0, 1, max_denominator=12), st.booleans(), HEADINGS)
def test_quadratic_walk(chain, surd, scale, invert, y0, surd_height, heading):
    """Quadratic slopes (and their inverses, scaled), rational heights and heights in the
    field (as the partition's samples): the walk on pairs of integers is the step-by-step
    engine on the field's numbers, field by field."""
    if not 0 < y0 < 1:
        return
    expr = surd_expr(*surd) / scale
    slope, field = from_sympy(1 / expr if invert else expr)
    height = as_number(mpq(y0.numerator, y0.denominator), field)
    if surd_height:     # halfway to the slope's fractional part: irrational, in (0, 1)
        height = (height + slope - math.floor(slope)) / 2
    start = EntranceStart(height, slope, heading)
    assert_decides_as_reference(chain, start, 5000)
