"""Decisions read off pieces of heights (:mod:`solver.engine.pieces`) are ``run``'s.

Random chains, rational slopes and headings, each decided at many heights (so that
pieces are learnt and then read): every answer equals ``run``'s field by field, types
included, whether it was walked or read off a piece; and pieces are read (else the test
would compare ``run`` with itself).
"""

from __future__ import annotations

from fractions import Fraction

from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, pieces, run
from solver.geometry import Chain
from tests.budget import FAST, examples
from tests.chains import chains

HEADINGS = st.sampled_from(["up", "down"])


def fields(d):
    return (d.outcome, type(d.bounces), d.bounces, d.at, [type(c) for c in d.at or ()],
            type(d.crossings), d.crossings, type(d.itinerary), tuple(d.itinerary), d.period,
            d.budget, d.trace)


@st.composite
def heights(draw):
    """Heights in (0, 1): fine ones, and clusters close together (within one piece)."""
    den = draw(st.sampled_from([30, 997, 99992]))
    base = [Fraction(draw(st.integers(1, den - 1)), den) for _ in range(draw(st.integers(2, 8)))]
    near = [b + Fraction(draw(st.integers(-50, 50)), 10**6) for b in base
            for _ in range(draw(st.integers(0, 4)))]
    return [mpq(h.numerator, h.denominator) for h in base + near if 0 < h < 1]


@settings(max_examples=examples(600, fast=25), deadline=None)
@given(chains(), st.fractions(Fraction(1, 9), 9, max_denominator=9), HEADINGS, heights())
def test_pieces_answer_as_run(chain, slope, heading, ys):
    pieces.forget()
    s = mpq(slope.numerator, slope.denominator)
    for y0 in ys + ys:
        start = EntranceStart(y0, s, heading)
        assert fields(pieces.decide(chain, start)) == fields(run(chain, start))


def test_the_bench_heights_are_read_off_pieces():
    """The 5-segment chain of bench/service.py at many heights: most are read off pieces,
    each the engine's answer."""
    pieces.forget()
    chain = Chain.build([mpq(35, 11), mpq(23, 5), mpq(73, 10), mpq(59, 9), mpq(7, 5)],
                        ["right", "left", "right", "right"], "end")
    hits = pieces.COUNTS["hits"]
    for j in range(1, 2000, 7):
        start = EntranceStart(mpq(j, 2001), mpq(3, 7), "up")
        assert fields(pieces.decide(chain, start)) == fields(run(chain, start))
    assert pieces.COUNTS["hits"] - hits > 150


def test_long_runs_and_other_keys_are_walked():
    """A run past the scaled walk's first crossings is never learnt (the accelerated engine
    writes its itinerary otherwise); a key seen once learns nothing."""
    pieces.forget()
    chain = Chain.build([mpq(400), mpq(300), mpq(500)], ["right", "left"], "end")
    learnt = pieces.COUNTS["learnt"]
    for j in range(1, 40, 6 if FAST else 1):      # 7 heights under make test-fast, 39
        start = EntranceStart(mpq(j, 41), mpq(1, 2500), "up")
        assert fields(pieces.decide(chain, start)) == fields(run(chain, start))
    assert pieces.COUNTS["learnt"] == learnt


def test_walks_on_big_integers_are_not_learnt():
    """A chain whose unit has more than BITS bits: walked every time (learning would cost
    the event loop's clock more than the walk)."""
    pieces.forget()
    big = 10**60 + 1
    chain = Chain.build([mpq(5 * big + 1, big), mpq(3)], ["left"], "end")
    learnt = pieces.COUNTS["learnt"]
    for j in range(1, 30):
        start = EntranceStart(mpq(j, 31), mpq(3, 7), "up")
        assert fields(pieces.decide(chain, start)) == fields(run(chain, start))
    assert pieces.COUNTS["learnt"] == learnt
