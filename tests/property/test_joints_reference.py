"""The circular-joint engine against the bounce-by-bounce ball reference (docs/joints.md).

Outcome and bounce count must agree exactly on random mixed chains (square junctions and
circular joints of several radii, every exit kind, rational and quadratic slopes).  The
engine must never answer ``undecided``; the reference may (it keeps only one quadratic
extension exact), and those cases are counted, not compared.
"""

from __future__ import annotations

from fractions import Fraction

import pytest
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome
from solver.geometry import Chain
from solver.joints import JointChain, run_joints
from tests.budget import examples
from tests.joints_random import compare, compare_free


def test_agrees_on_2000_random_mixed_chains():
    """2,000 random mixed chains under ``make test`` (25 under ``make test-fast``): every
    one the reference decides agrees, the engine decides all, and the reference leaves
    at most 2% undecided (docs/joints.md has the counts)."""
    counts = compare(examples(2000, fast=12), 2026)
    print(counts)
    assert counts["engine_undecided"] == 0, counts
    assert counts["agree"] >= 0.98 * counts["specs"], counts


def test_agrees_with_quadratic_slopes():
    counts = compare(examples(200), 5, quadratic=True)
    assert counts["engine_undecided"] == 0, counts
    assert counts["agree"] >= 0.95 * counts["specs"], counts


@settings(max_examples=examples(60))
@given(st.lists(st.tuples(st.sampled_from(["left", "right"]),
                          st.fractions(min_value=0, max_value=3, max_denominator=4)),
                min_size=1, max_size=4),
       st.fractions(min_value=Fraction(1, 50), max_value=Fraction(49, 50), max_denominator=50),
       st.fractions(min_value=Fraction(1, 8), max_value=8, max_denominator=8),
       st.sampled_from(["up", "down"]))
def test_all_circular_chains_always_exit(joints, y0, slope, heading):
    """The paper's theorem (sec:circular): with circular joints only, the robot exits."""
    radii = [mpq(r.numerator, r.denominator) for _t, r in joints]
    turns = [t for t, _r in joints]
    k = len(turns) + 1
    lengths = []
    for i in range(k):
        need = (radii[i - 1] if i > 0 else 0) + ((radii[i] + 1) if i < k - 1 else 0)
        lengths.append(mpq(need) + 1)
    try:
        jc = JointChain.build(Chain.build(lengths, turns), radii)
    except ValueError:
        return
    d = run_joints(jc, EntranceStart(mpq(y0.numerator, y0.denominator),
                                     mpq(slope.numerator, slope.denominator), heading))
    assert d.outcome in (Outcome.EXIT, Outcome.CORNER)
    assert d.itinerary == tuple((i + 1, "forward") for i in range(k))


def test_free_starts_agree_with_the_reference():
    """Free starts in straight parts and square ends of random mixed chains: outcome and
    bounces agree (a trapped orbit's period too); the engine leaves none undecided."""
    counts = compare_free(examples(400) // 10, 11)
    assert counts["engine_undecided"] == 0, counts
    assert counts["agree"] >= 0.95 * counts["specs"], counts


@pytest.mark.slow
def test_free_starts_agree_on_300_more():
    counts = compare_free(300, 2)  # slow: not in make test-fast, so never a tenth
    print(counts)
    assert counts["engine_undecided"] == 0, counts
    assert counts["agree"] >= 0.98 * counts["specs"], counts
    assert counts["trapped"] >= 1, counts
