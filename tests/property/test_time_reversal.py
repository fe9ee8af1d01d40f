"""Time reversal: replaying the reversed final direction leads back to the start."""

from __future__ import annotations

from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, FreeStart, Outcome, run
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.chains import chains, slopes


@settings(max_examples=examples(600, fast=12), deadline=None)
@given(chains(), slopes(), st.fractions(0, 1, max_denominator=12), st.sampled_from(["up", "down"]))
def test_reversed_trajectory_returns_to_the_start(chain, slope, y0, heading):
    if not 0 < y0 < 1:
        return
    s, field = from_sympy(slope[0])
    y0n = as_number(mpq(y0), field)
    start = EntranceStart(y0n, s, heading)
    d = run(chain, start, trace_cap=10**6)
    if d.outcome not in (Outcome.EXIT, Outcome.RETURNED):
        return
    points = [(0 * y0n, y0n), *d.trace, d.at]
    (ax, ay), (bx, by) = points[-2], points[-1]
    # start halfway along the last straight piece, moving backward
    mid = ((ax + bx) / 2, (ay + by) / 2)
    back = run(chain, FreeStart(mid, (ax - bx, ay - by)))
    assert back.outcome is Outcome.RETURNED
    assert back.at == (0, y0n)
    assert back.bounces == d.bounces
