"""The circular-joint engine against the bounce-by-bounce ball reference (docs/joints.md).

Outcome and bounce count must agree exactly on random mixed chains (square junctions and
circular joints of several radii, every exit kind, rational and quadratic slopes).  The
engine must never answer ``undecided``; the reference may (it keeps only one quadratic
extension exact), and those cases are counted, not compared.
"""

from __future__ import annotations

import random
from fractions import Fraction

import sympy
from flint import arb
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome
from solver.geometry import Chain
from solver.joints import JointChain, run_joints
from solver.numbers.exact import from_sympy
from tests.budget import examples
from tests.joints_random import random_spec
from tests.joints_reference import simulate


def _fr(q: mpq) -> Fraction:
    return Fraction(int(q.numerator), int(q.denominator))


def _sqrt_slope(m: int, s: Fraction):
    def ball(prec: int) -> arb:
        return arb(m).sqrt() * s.numerator / s.denominator
    return ball


def _compare(n: int, seed: int, *, quadratic: bool = False) -> dict[str, int]:
    rng = random.Random(seed)
    counts = {"specs": 0, "agree": 0, "engine_undecided": 0, "reference_undecided": 0}
    while counts["specs"] < n:
        spec = random_spec(rng)
        if spec is None:
            continue
        jc, y0, slope, heading = spec
        counts["specs"] += 1
        if quadratic:
            m = rng.choice([2, 3, 5, 7])
            value, _field = from_sympy(sympy.sqrt(m) * sympy.Rational(slope.numerator,
                                                                      slope.denominator))
            eng_slope = value
            ref_slope = _sqrt_slope(m, slope)
        else:
            eng_slope, ref_slope = mpq(slope.numerator, slope.denominator), slope
        y0q = mpq(y0.numerator, y0.denominator)
        d = run_joints(jc, EntranceStart(y0q if not quadratic else y0q + 0 * eng_slope,
                                         eng_slope, heading))
        ref = simulate(jc.chain, [None if r is None else _fr(r) for r in jc.radii], y0,
                       ref_slope, heading)
        if d.outcome == Outcome.UNDECIDED:
            counts["engine_undecided"] += 1
            continue
        if ref[0] == "undecided":
            counts["reference_undecided"] += 1
            continue
        assert (d.outcome.value, d.bounces) == ref, (jc, y0, slope, heading)
        counts["agree"] += 1
    return counts


def test_agrees_on_2000_random_mixed_chains():
    """2,000 random mixed chains under ``make test`` (200 under ``make test-fast``): every
    one the reference decides agrees, the engine decides all, and the reference leaves
    at most 2% undecided (docs/joints.md has the counts)."""
    counts = _compare(examples(2000), 2026)
    print(counts)
    assert counts["engine_undecided"] == 0, counts
    assert counts["agree"] >= 0.98 * counts["specs"], counts


def test_agrees_with_quadratic_slopes():
    counts = _compare(examples(200), 5, quadratic=True)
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
