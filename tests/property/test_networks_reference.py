"""The network engine against the brute-force polygon billiard, on random networks.

T-junctions, crosses, rings (with a hole, with and without ports), variable-width chains
and random unions of rectangles (a third with holes), each with an opening start or a free
start: outcome, bounces, final point, opening and the first 200 bounce points must
agree exactly.  3,000 networks in
``make test``, 300 in ``make test-fast`` (tests/budget.py), in batches by seed; and 300
opening starts at quadratic slopes, against the reference in surds (``make test`` only).
"""

from __future__ import annotations

import random
from fractions import Fraction

import pytest
import sympy
from gmpy2 import mpq

from solver.engine import FreeStart, Outcome
from solver.networks import OpeningStart, run_network
from solver.numbers.exact import from_sympy
from tests.budget import examples
from tests.networks_random import KINDS, draw, has_hole, reference_start
from tests.networks_reference import Table, simulate
from tests.reference import Surd

BATCHES = 10
PER_BATCH = examples(3000) // BATCHES


def _answer(net, start):
    got = run_network(net, start, trace_cap=200)
    return got.outcome.value, got.bounces, got.at, got.opening, got.trace


def _reference(net, start):
    table = Table(net.rectangles, [(o.name, o.a, o.b) for o in net.openings])
    point, velocity = reference_start(net, start)
    want = simulate(table, point, velocity, free=isinstance(start, FreeStart))
    outcome = want.outcome
    if outcome == "exit" and not isinstance(start, FreeStart) and want.opening == start.opening:
        outcome = "returned"
    at = tuple(mpq(c.numerator, c.denominator) for c in want.at)
    trace = tuple(tuple(mpq(c.numerator, c.denominator) for c in p) for p in want.trace)
    return outcome, want.bounces, at, want.opening, trace


@pytest.mark.parametrize("batch", range(BATCHES))
def test_engine_agrees_with_the_reference(batch):
    rng = random.Random(1000 + batch)
    seen = set()
    for n in range(PER_BATCH):
        kind, net, start = draw(rng)
        seen.add(kind)
        got, want = _answer(net, start), _reference(net, start)
        assert got[:4] == want[:4], (n, kind, net.as_json(), start)
        # the bounce points: all of them (up to 200); a trapped orbit's until one stops
        common = min(len(got[4]), len(want[4]))
        assert got[4][:common] == want[4][:common], (n, kind, net.as_json(), start)
        assert common == min(200, got[1]) or got[0] == "trapped"
    assert seen == set(KINDS)


def test_every_outcome_and_holes_are_drawn():
    """The draws reach every outcome; every ring and about a third of the grid unions
    have a hole, and so do some other grids' draws."""
    rng = random.Random(7)
    outcomes, grids, holed = set(), 0, 0
    for _ in range(examples(400)):
        kind, net, start = draw(rng)
        outcomes.add(run_network(net, start).outcome.value)
        if kind == "ring":
            assert has_hole(net)
        if kind == "grid":
            grids += 1
            holed += has_hole(net)
    assert outcomes == {"exit", "returned", "corner", "trapped"}
    assert grids > holed > grids // 5


QUADRATIC = ("sqrt(2)", "1+sqrt(2)", "sqrt(3)/3", "sqrt(5)/2", "2-sqrt(3)")


def _pair(x):
    """An exact number as ``(a, b)`` of ``a + b sqrt(d)`` (a rational has ``b = 0``)."""
    if isinstance(x, Surd):
        return mpq(x.a.numerator, x.a.denominator), mpq(x.b.numerator, x.b.denominator)
    if hasattr(x, "field"):
        return mpq(x.a), mpq(x.b)
    return mpq(x), mpq(0)


@pytest.mark.slow
def test_quadratic_slopes_agree_with_the_reference():
    """Opening starts at a quadratic slope: the reference runs in surds ``a + b sqrt(d)``.

    Slow (about 5 s of CPU): left to ``make test``; in ``make test-fast`` the 55 chains of
    decide.jsonl with an irrational slope cover algebraic slopes (tests/unit/test_networks.py).
    """
    rng = random.Random(99)
    decided = 0
    for n in range(examples(300)):
        text = rng.choice(QUADRATIC)
        slope, field = from_sympy(sympy.sympify(text))
        while True:
            kind, net, start = draw(rng)
            if isinstance(start, OpeningStart):
                break
        start = OpeningStart(start.opening, start.offset, slope, start.heading)
        got = run_network(net, start, budget=20_000)
        if got.outcome is Outcome.UNDECIDED:
            continue
        decided += 1
        o = net.opening(start.opening)
        (nx, ny), (tx, ty), r = o.inward, o.tangent, o.right_end
        point = tuple(Fraction(int(c.numerator), int(c.denominator))
                      for c in (r[0] + start.offset * tx, r[1] + start.offset * ty))
        s = Surd(Fraction(int(slope.a.numerator), int(slope.a.denominator)),
                 Fraction(int(slope.b.numerator), int(slope.b.denominator)), int(field.d))
        h = 1 if start.heading == "up" else -1
        velocity = (s * nx + h * tx, s * ny + h * ty)
        table = Table(net.rectangles, [(o.name, o.a, o.b) for o in net.openings])
        want = simulate(table, point, velocity)
        outcome = "returned" if want.opening == start.opening else want.outcome
        assert got.outcome.value == outcome, (n, kind, net.as_json(), start)
        assert (got.bounces, got.opening) == (want.bounces, want.opening)
        assert tuple(map(_pair, got.at)) == tuple(map(_pair, want.at))
    assert decided >= examples(300) * 9 // 10


def test_time_reversal_from_the_opening_reached():
    """Reversibility, without the reference: shot back from where it left, at the reversed
    velocity, the robot comes back to its start point through its start opening, with as
    many bounces (the reason no opening start is ever trapped)."""
    rng = random.Random(2024)
    checked = 0
    for _ in range(examples(1000)):
        _kind, net, start = draw(rng)
        if not isinstance(start, OpeningStart):
            continue
        got = run_network(net, start)
        if got.outcome not in (Outcome.EXIT, Outcome.RETURNED):
            continue
        back = run_network(net, _reversed(net, got, start))
        o = net.opening(start.opening)
        rx, ry = o.right_end
        tx, ty = o.tangent
        assert back.opening == start.opening
        assert back.bounces == got.bounces
        assert back.at == (rx + start.offset * tx, ry + start.offset * ty)
        checked += 1
    assert checked >= examples(1000) // 3


def _reversed(net, d, start):
    """The opening start at ``d``'s final point with the velocity reversed.

    ``|vx| / |vy|`` never changes, so the slope relative to the opening reached is the
    start's slope when both openings lie the same way, and its inverse otherwise.
    """
    o = net.opening(d.opening)
    (tx, ty), (rx, ry) = o.tangent, o.right_end
    vx, vy = -d.signs[0], -d.signs[1]          # signs of the reversed velocity
    offset = (d.at[0] - rx) * tx + (d.at[1] - ry) * ty
    same_way = o.vertical == net.opening(start.opening).vertical
    slope = start.slope if same_way else 1 / start.slope
    return OpeningStart(d.opening, offset, slope, "up" if vx * tx + vy * ty > 0 else "down")
