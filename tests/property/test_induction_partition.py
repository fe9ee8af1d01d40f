"""The partition read off the induced map (solver/engine/induction/partition.py) against
:func:`solver.partition.partition` (symbolic replays of the accelerated engine).

Both must give the same intervals (ends, outcome, bounces), the same points (height,
outcome, bounces, ``at``: the whole decision), the same measure, and per interval the
same *set* of itineraries (compared exactly by :func:`same_legs`, and written out where
short).  Where the induction declines the draw is counted, and a test checks that it
declines rarely; where the reference leaves a piece ``undecided`` (an irrational slope past
the budget) the draw is skipped and counted too.
"""

from __future__ import annotations

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import Outcome
from solver.engine.induction.partition import induced_partition
from solver.errors import InvalidInput
from solver.geometry import Chain
from solver.numbers.exact import from_sympy
from solver.partition import partition
from tests.budget import examples
from tests.chains import chains
from tests.partitions import assert_same_partition

CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")
QUADRATIC = ["sqrt(2)/7", "(1+sqrt(5))/13", "sqrt(3)/10", "(1+sqrt(2))/10", "sqrt(5)/3",
             "(sqrt(5)-1)/2", "2*sqrt(7)"]
COUNTS = {"draws": 0, "declined": 0, "undecided": 0}


def compare(chain, slope, heading, **kw):
    """Both partitions; the induction's is checked against the reference's (or counted)."""
    ref = partition(chain, slope, heading, induction=False)
    COUNTS["draws"] += 1
    if any(iv.outcome is Outcome.UNDECIDED for iv in ref.intervals) or \
            any(p.decision.outcome is Outcome.UNDECIDED for p in ref.points):
        COUNTS["undecided"] += 1
        return ref, None
    got = induced_partition(chain, slope, heading, **kw)
    if got is None:
        COUNTS["declined"] += 1
        return ref, None
    assert_same_partition(got, ref)
    return ref, got


@st.composite
def slopes(draw):
    """``p/q`` or ``q/p`` with ``q`` up to 300, or a quadratic slope or its inverse."""
    if draw(st.integers(0, 2)) == 2:
        expr = sympy.sympify(draw(st.sampled_from(QUADRATIC)))
        expr = 1 / expr if draw(st.booleans()) else expr
    else:
        r = sympy.Rational(draw(st.integers(1, 3)), draw(st.integers(1, 300)))
        expr = r if draw(st.booleans()) else 1 / r
    return from_sympy(expr)[0]


@settings(max_examples=examples(300, fast=30), deadline=None)
@given(chains(), slopes(), st.sampled_from(["up", "down"]))
def test_random_chains_agree(chain, slope, heading):
    compare(chain, slope, heading)


@settings(max_examples=examples(100, fast=10), deadline=None)
@given(chains(coarse=True), slopes(), st.sampled_from(["up", "down"]))
def test_coarse_chains_agree(chain, slope, heading):
    """Integer lengths: many exact touches, so many points between pieces."""
    compare(chain, slope, heading)


@settings(max_examples=examples(30, fast=4), deadline=None)
@given(st.integers(2, 24), st.sampled_from([(2,), (mpq(3, 2), 3), (3, 4)]),
       st.sampled_from(["1/97", "1/300", "sqrt(2)/100", "(1+sqrt(5))/130"]),
       st.sampled_from(["up", "down"]), st.sampled_from([1, 2, 16]))
def test_staircases_agree_as_windows_grow(k, pattern, slope_text, heading, window):
    lengths = [mpq(pattern[j % len(pattern)]) for j in range(k)]
    chain = Chain.build(lengths, ["left" if j % 2 == 0 else "right" for j in range(k - 1)],
                        "end")
    slope = from_sympy(sympy.sympify(slope_text))[0]
    compare(chain, slope, heading, window=window)


@pytest.mark.parametrize("slope_text", ["1/1000", "1/10**4", "sqrt(2)/7", "(1+sqrt(5))/13",
                                        "sqrt(2)/1000"])
@pytest.mark.parametrize("heading", ["up", "down"])
def test_chain_a(slope_text, heading):
    slope = from_sympy(sympy.sympify(slope_text))[0]
    _, got = compare(CHAIN_A, slope, heading)
    assert got is not None


def test_the_induction_decides_most_draws():
    """The comparisons above are worth something only if the induction answers: over a
    fixed set of chains and slopes it declines none."""
    before = dict(COUNTS)
    for lengths, turns in [([3, 5, 2], ["left", "right"]), ([mpq(7, 2), 4], ["left"]),
                           ([2, 2, 2, 2], ["left", "left", "right"])]:
        chain = Chain.build([mpq(x) for x in lengths], turns, "end")
        for slope in (mpq(1, 7), mpq(5, 3), mpq(1, 97), from_sympy(sympy.sqrt(2) / 7)[0]):
            for heading in ("up", "down"):
                compare(chain, slope, heading)
    assert COUNTS["declined"] == before["declined"]
    assert COUNTS["draws"] - before["draws"] == 24


def test_a_straight_pipe_by_hand():
    """One segment of length 5, open at the end, slope 2/5: the robot crosses 5 / (2/5) =
    12.5 units across, so from ``y0`` it reaches the end at the unfolded height
    ``y0 + 12.5`` heading up: 12 bounces below ``y0 = 1/2``, 13 above, and the corner
    ``(5, 1)`` at ``1/2``.  Heading down, ``y0 - 12.5``: 13 below, 12 above."""
    chain = Chain.build([mpq(5)], [], "end")
    for heading, (below, above), corner in (("up", (12, 13), (5, 1)),
                                            ("down", (13, 12), (5, 0))):
        got = induced_partition(chain, mpq(2, 5), heading)
        assert got is not None
        assert [(iv.lo, iv.hi, iv.outcome, iv.bounces, iv.itineraries)
                for iv in got.intervals] == \
            [(0, mpq(1, 2), Outcome.EXIT, (below, below), (((1, "forward"),),)),
             (mpq(1, 2), 1, Outcome.EXIT, (above, above), (((1, "forward"),),))]
        (point,) = got.points
        assert point.y0 == mpq(1, 2)
        assert (point.decision.outcome, point.decision.bounces, point.decision.at) == \
            (Outcome.CORNER, 12, corner)
        assert got.measure == {"exit": 1}
        assert got.pieces == 2


def test_windows_double_while_heights_leave_them():
    """A 40-segment staircase at 1/97: the robot crosses every segment, so from a window
    of 4 the induction doubles to 8, 16, 32 and 40; the answer is the reference's."""
    chain = Chain.build([mpq(2)] * 40, ["left" if j % 2 == 0 else "right" for j in range(39)],
                        "end")
    stats: dict[str, int] = {}
    _, got = compare(chain, mpq(1, 97), "up", window=4, stats=stats)
    assert got is not None
    assert (stats["windows"], stats["window"]) == (5, 40)
    assert stats["points"] == len(got.fine[1])


def test_declines_at_the_window_cap_and_the_batch_limit():
    chain = Chain.build([mpq(2)] * 40, ["left" if j % 2 == 0 else "right" for j in range(39)],
                        "end")
    stats: dict[str, int] = {}
    assert induced_partition(chain, mpq(1, 97), window=4, max_window=16, stats=stats) is None
    assert (stats["declined"], stats["window"]) == ("window", 16)
    stats.clear()
    assert induced_partition(CHAIN_A, mpq(1, 1000), limit=1, stats=stats) is None
    assert stats["declined"] == "limit"
    assert induced_partition(CHAIN_A, mpq(1, 1000)) is not None


def test_declines_a_word_too_long_to_write(monkeypatch):
    """Past :data:`~solver.engine.induction.decide.ITEMS` itinerary items a word is not
    written: the whole partition is declined (chain A's words at 1/1000 need more than 5)."""
    import solver.engine.induction.decide as decide_module

    monkeypatch.setattr(decide_module, "ITEMS", 5)
    stats: dict[str, int] = {}
    assert induced_partition(CHAIN_A, mpq(1, 1000), stats=stats) is None
    assert stats["declined"] == "items"


def test_a_bad_heading_is_refused_by_name():
    with pytest.raises(InvalidInput) as e:
        induced_partition(CHAIN_A, mpq(1, 10), "sideways")
    assert e.value.field == "heading"
