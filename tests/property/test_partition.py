"""The partition covers (0, 1) exactly once, and agrees with the engine everywhere we look."""

from __future__ import annotations

import itertools

from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome, run
from solver.numbers.exact import as_number, from_sympy
from solver.partition import partition
from tests.budget import examples
from tests.chains import chains, slopes


def check_partition(chain, slope_expr, heading):
    s, field = from_sympy(slope_expr)
    p = partition(chain, s, heading, budget=2000)
    zero, one = as_number(0, field), as_number(1, field)
    ivs = p.intervals
    # coverage: intervals are contiguous from 0 to 1, with exactly one point between each two
    assert ivs[0].lo == zero
    assert ivs[-1].hi == one
    assert [pt.y0 for pt in p.points] == [iv.hi for iv in ivs[:-1]]
    assert all(a.hi == b.lo for a, b in itertools.pairwise(ivs))
    assert sum(p.measure.values(), zero) == one
    for iv, nxt, pt in zip(ivs, ivs[1:], p.points):
        # a point is kept only where it differs from a neighbour: a corner or an outcome change
        assert pt.decision.outcome is Outcome.CORNER or not (
            iv.outcome is nxt.outcome is pt.decision.outcome)
    for iv in ivs:
        for j in (1, 3, 5):
            y0 = iv.lo + (iv.hi - iv.lo) * mpq(j, 6)
            d = run(chain, EntranceStart(y0, s, heading), budget=2000)
            assert d.outcome is iv.outcome
            assert iv.bounces[0] <= d.bounces <= iv.bounces[1]
    for pt in p.points:
        assert run(chain, EntranceStart(pt.y0, s, heading), budget=2000).outcome \
            is pt.decision.outcome
    return p


@settings(max_examples=examples(250), deadline=None)
@given(chains(max_k=4), slopes(), st.sampled_from(["up", "down"]))
def test_partition_agrees_with_engine(chain, slope, heading):
    check_partition(chain, slope[0], heading)


@settings(max_examples=examples(250), deadline=None)
@given(chains(max_k=4, coarse=True), slopes(coarse=True), st.sampled_from(["up", "down"]))
def test_partition_agrees_with_engine_corner_rich(chain, slope, heading):
    check_partition(chain, slope[0], heading)
