"""The decision by induction (solver/engine/induction) against the step-by-step engine.

Every field must be the reference's: outcome, bounces, ``at``, crossings and the itinerary
(expanded, or for a long one its length and legs at sampled indices).  Where the
induction declines (a start on an endpoint of an induced label: corner hits and exact
touches on the way), the draw is counted, and the explicit cases check that it decides
what it should.
"""

from __future__ import annotations

import random

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome, run
from solver.engine.induction.decide import decide
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.chains import SURDS, chains, surd_expr

CHAIN_A = ([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)], ["right", "right", "left", "right"])
DECLINED = {"draws": 0, "declined": 0}


def same_itinerary(got, ref, *, sample=300):
    """Equal legs: all of them when short, else the lengths, both ends and sampled indices."""
    assert len(got) == len(ref)
    n = len(ref)
    if n <= 20_000:
        assert tuple(got) == tuple(ref)
        return
    rng = random.Random(n)
    for i in [*range(50), *range(n - 50, n), *(rng.randrange(n) for _ in range(sample))]:
        assert got[i] == ref[i], i


def assert_decides_like(chain, start, ref):
    got = decide(chain, start)
    DECLINED["draws"] += 1
    if got is None:
        DECLINED["declined"] += 1
        return None
    assert got.outcome == ref.outcome
    assert type(got.bounces) is int
    assert got.bounces == ref.bounces
    assert got.at == ref.at
    assert type(got.crossings) is int
    assert got.crossings == ref.crossings
    assert got.period is None
    assert got.budget is None
    same_itinerary(got.itinerary, ref.itinerary)
    return got


@st.composite
def repeating_slopes(draw):
    """1/q, p/q or q/p (rational), or a surd a + b sqrt(d) over 1, 10 or 100, or its inverse."""
    if draw(st.integers(0, 3)) == 3:
        a, b, d = draw(st.sampled_from(SURDS))
        expr = surd_expr(a, b, d) / draw(st.sampled_from([1, 10, 100]))
        return 1 / expr if draw(st.booleans()) else expr
    r = sympy.Rational(draw(st.integers(1, 3)), draw(st.integers(1, 300)))
    return r if draw(st.booleans()) else 1 / r


@settings(max_examples=examples(400, fast=20), deadline=None)
@given(chains(), repeating_slopes(), st.fractions(0, 1, max_denominator=40),
       st.sampled_from(["up", "down"]))
def test_entrance_starts_agree(chain, slope_expr, y0, heading):
    if not 0 < y0 < 1:
        return
    slope, field = from_sympy(slope_expr)
    start = EntranceStart(as_number(mpq(y0), field), slope, heading)
    ref = run(chain, start, budget=400_000, accelerate=False)
    if ref.outcome is Outcome.UNDECIDED:
        return
    assert ref.outcome is not Outcome.TRAPPED
    got = assert_decides_like(chain, start, ref)
    if ref.outcome is Outcome.CORNER:
        # a corner is met only at an endpoint of a piece: the induction leaves it alone
        assert got is None


@settings(max_examples=examples(150, fast=10), deadline=None)
@given(st.integers(2, 40), st.sampled_from([(2,), (mpq(3, 2), 3), (mpq(5, 2), mpq(3, 2)),
                                            (3, 4)]),
       st.sampled_from(["1/97", "1/300", "sqrt(2)/100", "(1+sqrt(2))/10", "2**(1/3)/10"]),
       st.integers(1, 39), st.sampled_from(["up", "down"]))
def test_staircases_agree(k, pattern, slope_text, y40, heading):
    """Long chains: the window grows while the robot leaves it."""
    lengths = [mpq(pattern[j % len(pattern)]) for j in range(k)]
    chain = Chain.build(lengths, ["left" if j % 2 == 0 else "right" for j in range(k - 1)],
                        "end")
    slope, field = from_sympy(sympy.sympify(slope_text))
    start = EntranceStart(as_number(mpq(y40, 40), field), slope, heading)
    ref = run(chain, start, budget=400_000, accelerate=False)
    if ref.outcome is not Outcome.UNDECIDED:
        assert_decides_like(chain, start, ref)


@pytest.mark.parametrize("e", range(1, 13))
def test_chain_a_at_one_over_ten_to_the_e(e):
    """Chain A at 1/10^e, up to 10^12 (3 * 10^12 crossings): the accelerated engine is the
    reference there (tests/property/test_accelerate.py holds it to the step-by-step one)."""
    chain = Chain.build(*CHAIN_A, "end")
    start = EntranceStart(mpq(63, 1000), mpq(1, 10**e), "up")
    ref = run(chain, start) if e > 4 else run(chain, start, accelerate=False)
    stats: dict[str, int] = {}
    got = decide(chain, start, stats=stats)
    assert got is not None
    assert (got.outcome, got.bounces, got.at, got.crossings) == \
        (ref.outcome, ref.bounces, ref.at, ref.crossings)
    same_itinerary(got.itinerary, ref.itinerary)
    assert stats["batches"] <= 100      # measured: 60 to 85 over e = 1..12


def test_the_induction_decides_most_draws():
    """The comparisons above are worth something only if the induction answers."""
    chain = Chain.build(*CHAIN_A, "end")
    declined = 0
    for n in range(1, 40):
        start = EntranceStart(mpq(n, 40), mpq(1, 997), "up")
        declined += decide(chain, start) is None
    assert declined <= 2


def test_a_window_cap_declines_a_run_that_leaves_it():
    """``max_window``: a robot that travels past it is left to the other engines."""
    lengths = [mpq(2)] * 40
    chain = Chain.build(lengths, ["left" if j % 2 == 0 else "right" for j in range(39)], "end")
    start = EntranceStart(mpq(1, 3), mpq(1, 97), "up")
    ref = run(chain, start, accelerate=False)
    assert ref.outcome is Outcome.EXIT              # it crosses all 40 segments
    assert decide(chain, start, window=4, max_window=16) is None
    assert assert_decides_like(chain, start, ref) is not None
    stats: dict[str, int] = {}
    assert decide(chain, start, window=4, stats=stats) is not None
    assert stats["window"] == 40
