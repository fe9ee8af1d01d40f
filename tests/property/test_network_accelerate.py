"""The network engine's jumps (solver/networks/accelerate.py) against its plain stepping.

The same random networks as the reference test (T, cross, ring, variable width, grid
unions, with holes and without), at the drawn slope and at small slopes, where the robot
repeats a few events many times: the accelerated answer must equal the stepping
engine's in every field (outcome, bounces, point, opening, crossings, itinerary,
period, signs), and the jumps must do the work (far fewer exact steps than events).
At quadratic slopes, with a budget: every start the stepping engine decides, the
accelerated one decides the same way.
"""

from __future__ import annotations

import random

import pytest
import sympy
from gmpy2 import mpq

from solver.engine import FreeStart, Outcome
from solver.networks import OpeningStart, run_network
from solver.networks.constructors import from_chain, ring, t_junction
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.networks_random import draw

BATCHES = 4
PER_BATCH = examples(2000, fast=120) // BATCHES


def _fields(d):
    return (d.outcome, d.bounces, d.at, d.opening, d.crossings, d.itinerary, d.period,
            d.signs, d.budget, d.trace)


def _small(rng: random.Random) -> mpq:
    """A slope whose ratio |vx|/|vy| is small or large: long runs of one pattern."""
    q = mpq(rng.randint(1, 3), rng.randint(200, 5000))
    return q if rng.random() < 0.5 else 1 / q


def _with_slope(start, slope):
    if isinstance(start, OpeningStart):
        return OpeningStart(start.opening, start.offset, slope, start.heading)
    (vx, vy) = start.velocity
    return FreeStart(start.point, (mpq(slope.numerator * (1 if vx > 0 else -1)),
                                   mpq(slope.denominator * (1 if vy > 0 else -1))))


@pytest.mark.parametrize("batch", range(BATCHES))
def test_jumps_give_the_stepping_answer(batch):
    rng = random.Random(5000 + batch)
    events = steps = trapped = jumped = 0
    for n in range(PER_BATCH):
        kind, net, start = draw(rng)
        if n % 3:
            start = _with_slope(start, _small(rng))
        trace_cap = 20 if n % 7 == 0 else None
        want = run_network(net, start, accelerate=False, trace_cap=trace_cap)
        got = run_network(net, start, trace_cap=trace_cap)
        assert _fields(got) == _fields(want), (n, kind, net.as_json(), start)
        events += want.steps
        steps += got.steps
        trapped += got.outcome is Outcome.TRAPPED
        jumped += got.steps < want.steps
    assert trapped > 0
    assert jumped >= PER_BATCH // 25
    assert steps < events // 3


def test_budget_at_quadratic_slopes():
    """A quadratic slope, small or not, from an opening and free: what the stepping
    engine decides within the budget, the jumps decide identically (and they decide
    more: the budget counts their exact steps)."""
    rng = random.Random(77)
    fields = [from_sympy(sympy.sympify(t)) for t in ("sqrt(2)", "sqrt(3)/3", "1+sqrt(5)")]
    decided = more = 0
    for n in range(examples(1000)):
        kind, net, start = draw(rng)
        slope, field = rng.choice(fields)
        if n % 2:
            slope = slope / rng.randint(20, 200)
        if isinstance(start, OpeningStart):
            start = OpeningStart(start.opening, as_number(start.offset, field), slope,
                                 start.heading)
        else:
            vx, vy = start.velocity
            start = FreeStart(start.point, (slope * (1 if vx > 0 else -1),
                                            as_number(1 if vy > 0 else -1, field)))
        want = run_network(net, start, budget=300, accelerate=False)
        got = run_network(net, start, budget=300)
        if want.outcome is not Outcome.UNDECIDED:
            decided += 1
            assert _fields(got) == _fields(want), (n, kind, net.as_json(), start)
        elif got.outcome is not Outcome.UNDECIDED:
            more += 1
            if got.bounces <= 30_000:   # checked by stepping far enough, where it is cheap
                again = run_network(net, start, budget=10 * got.bounces + 10_000,
                                    accelerate=False)
                assert _fields(again)[:8] == _fields(got)[:8], (n, kind, net.as_json(), start)
    assert decided > examples(1000) // 2
    assert more > 0


@pytest.mark.parametrize("q", [10, 10**3, 10**6])
def test_small_slopes_cost_no_more_as_q_grows(q):
    """On a T, a ring and a staircase network, at 1/q: the exact steps do not grow with
    ``q`` (the same jumps, of more repetitions), while the events grow like ``q``."""
    stair = from_chain(_staircase())
    cases = [(t_junction(5, 4), OpeningStart("west", mpq(1, 3), mpq(1, q))),
             (ring(6, 5, ports=[("p", "west", 1, 1), ("q", "east", 2, 1)]),
              OpeningStart("p", mpq(1, 3), mpq(1, q))),
             (stair, OpeningStart("entrance", mpq(1, 3), mpq(1, q)))]
    for net, start in cases:
        got = run_network(net, start)
        if q <= 10**3:
            assert _fields(got) == _fields(run_network(net, start, accelerate=False))
        assert got.steps <= 1_500, (net.as_json(), got.steps)


def _staircase():
    from solver.geometry import Chain

    rng = random.Random(3)
    lengths = [mpq(rng.randint(2, 20)) for _ in range(30)]
    return Chain.build(lengths, ["left" if i % 2 == 0 else "right" for i in range(29)], "end")


def test_irrational_free_starts_with_an_opening_are_decided():
    """docs/networks.md: an irrational free start reaches an opening or a corner (the flow
    is minimal), or is a sealed trap; with the jumps the default budget never runs out."""
    rng = random.Random(2024)
    fields = [from_sympy(sympy.sympify(t)) for t in ("sqrt(2)", "sqrt(3)/3", "1+sqrt(5)")]
    n = 0
    while n < examples(200, fast=6):
        kind, net, start = draw(rng)
        if isinstance(start, OpeningStart):
            continue
        slope, field = rng.choice(fields)
        if n % 2:
            slope = slope / rng.randint(20, 2000)
        vx, vy = start.velocity
        start = FreeStart(start.point, (slope * (1 if vx > 0 else -1),
                                        as_number(1 if vy > 0 else -1, field)))
        got = run_network(net, start)
        assert got.outcome is not Outcome.UNDECIDED, (n, kind, net.as_json(), start)
        assert got.outcome is not Outcome.TRAPPED or got.proof is not None
        n += 1


ALGEBRAIC = ("sqrt(2)", "1+sqrt(2)", "2**(1/3)")
KINDS_SEED = {"ring": 1, "grid": 2}


@pytest.mark.parametrize("kind", ["ring", "grid", None])
def test_known_patterns_and_tails_at_small_irrational_slopes(kind):
    """At ``s/q`` for an algebraic ``s`` and ``q`` up to a few hundred, from an opening:
    the robot crosses the same arms many times in the same few patterns, so the filed
    patterns (entered in their middle, after a turn), the guesses after a jump and the
    tails all fire; with a budget the stepping engine never meets, every field equals its
    answer (rings with holes, grids, all kinds)."""
    rng = random.Random(9100 + KINDS_SEED.get(kind, 0))
    fields = [from_sympy(sympy.sympify(t)) for t in ALGEBRAIC]
    n = events = steps = 0
    while n < examples(30, fast=4):
        _, net, start = draw(rng, kind)
        if not isinstance(start, OpeningStart):
            continue
        slope, field = rng.choice(fields)
        start = OpeningStart(start.opening, as_number(start.offset, field),
                             slope / rng.randint(20, 300), start.heading)
        want = run_network(net, start, budget=400_000, accelerate=False)
        if want.outcome is Outcome.UNDECIDED:
            continue
        got = run_network(net, start, budget=400_000)
        assert _fields(got) == _fields(want), (n, net.as_json(), start)
        events += want.steps
        steps += got.steps
        n += 1
    assert steps < events // 3, (steps, events)

def test_the_ring_at_sqrt2_over_q_pays_per_crossing_not_per_repetition():
    """The bench's ring from ``p`` at ``sqrt(2)/10^9`` crosses its arms 24 times (24
    jumps); before filed patterns and tails it paid 659 exact steps (three repetitions
    of each crossing's pattern before each probe), now 122."""
    root2, field = from_sympy(sympy.sqrt(2))
    net = ring(6, 5, ports=[("p", "west", 1, 1), ("q", "east", 2, 1)])
    got = run_network(net, OpeningStart("p", as_number(mpq(1, 3), field), root2 / 10**9))
    assert got.outcome is Outcome.RETURNED
    assert got.steps <= 140, got.steps
