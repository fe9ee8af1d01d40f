"""Random chains: the guarantee's sets and maximum agree with the partition at sampled slopes."""

from __future__ import annotations

import pytest
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.atlas import atlas, guarantee
from solver.partition import partition
from tests.chains import chains
from tests.property.test_atlas_random import ranges


def _exit_everywhere(chain, s, heading):
    p = partition(chain, s, heading)
    return ({i.outcome.value for i in p.intervals} == {"exit"}
            and {q.decision.outcome.value for q in p.points} <= {"exit", "corner"})


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(chains(max_k=4, coarse=True), ranges(), st.sampled_from(["up", "down"]), st.randoms())
def test_guarantee_agrees_with_partition(chain, rng_range, heading, rnd):
    a, b = rng_range
    at = atlas(chain, heading, slopes=(a, b), budget=150, comparisons=100_000)
    g = guarantee(chain, heading, slopes=(a, b), atlas_=at)
    for iv in g.sets["exit"]:
        for s in {iv.lo, iv.hi, (iv.lo + iv.hi) / 2}:
            assert _exit_everywhere(chain, s, heading)
    if at.complete:
        assert g.max_exit_measure is not None
        for _ in range(3):
            s = a + (b - a) * mpq(rnd.randint(0, 100), 100)
            p = partition(chain, s, heading)
            assert p.measure.get("exit", 0) <= g.max_exit_measure
            inside = any(iv.lo <= s <= iv.hi and (iv.lo < s or iv.lo_closed)
                         and (s < iv.hi or iv.hi_closed) for iv in g.sets["exit"])
            assert inside == _exit_everywhere(chain, s, heading)
        if g.max_attained:
            s = g.argmax[0].lo if g.argmax[0].lo_closed else (g.argmax[0].lo + g.argmax[0].hi) / 2
            assert partition(chain, s, heading).measure.get("exit", 0) == g.max_exit_measure
