"""same_legs: itineraries in run form compared without expanding what they share."""

from __future__ import annotations

import random

from solver.engine.itinerary import ItineraryBuilder, same_legs
from tests.budget import examples

WAYS = ("forward", "backward")


def _spec(rng: random.Random) -> list[tuple]:
    out: list[tuple] = []
    for _ in range(rng.randint(1, 6)):
        if rng.random() < 0.4:
            out.append(("v", (rng.randint(1, 3), rng.choice(WAYS))))
        else:
            block = [(rng.randint(1, 3), rng.choice(WAYS)) for _ in range(rng.randint(1, 3))]
            out.append(("r", block, rng.randint(1, 40), rng.choice([0, 0, 2])))
    return out


def _build(spec: list[tuple], rng: random.Random | None):
    """The itinerary of ``spec``; with ``rng``, built otherwise (runs split in two, or
    visited leg by leg): the same legs in another run form."""
    b = ItineraryBuilder()
    for item in spec:
        if item[0] == "v":
            b.visit(item[1])
            continue
        _, block, m, shift = item
        if rng is not None and m > 1 and rng.random() < 0.6:
            m1 = rng.randint(1, m - 1)
            b.repeat(block, m1, shift)
            b.repeat([(g + m1 * shift, w) for g, w in block], m - m1, shift)
        elif rng is not None and rng.random() < 0.3:
            for j in range(m):
                for g, w in block:
                    b.visit((g + j * shift, w))
        else:
            b.repeat(block, m, shift)
    return b.build()


def test_same_legs_is_equality_of_the_plain_lists():
    rng = random.Random(12)
    equal = 0
    for _ in range(examples(4000)):
        spec = _spec(rng)
        a, b = _build(spec, None), _build(spec, rng)
        assert tuple(a) == tuple(b)
        assert same_legs(a, b)
        assert same_legs(b, a)
        assert same_legs(a, tuple(a))
        assert same_legs(tuple(b), a)
        other = [list(x) for x in spec]
        j = rng.randrange(len(other))
        if other[j][0] == "r":
            other[j][2] = max(1, other[j][2] + rng.choice([-1, 1]))
        else:
            other[j][1] = (other[j][1][0] % 3 + 1, other[j][1][1])
        c = _build([tuple(x) for x in other], rng)
        want = tuple(a) == tuple(c)
        equal += want
        assert same_legs(a, c) is want
        assert same_legs(c, a) is want
    assert equal < examples(4000)       # some mutations change the legs


def test_same_legs_does_not_expand_alike_runs():
    # 10^12 legs each, the second split in two runs: compared in a few item steps
    a, b = ItineraryBuilder(), ItineraryBuilder()
    block = [(1, "forward"), (2, "forward"), (2, "backward")]
    a.visit((1, "forward"))
    a.repeat(block, 10**12 // 3)
    b.visit((1, "forward"))
    b.repeat(block, 10**11)
    b.repeat(block, 10**12 // 3 - 10**11)
    x, y = a.build(), b.build()
    assert len(x) == len(y) > 10**11
    assert same_legs(x, y)
    c = ItineraryBuilder()       # the same length, the very last leg differs
    c.visit((1, "forward"))
    c.repeat(block, 10**12 // 3 - 1)
    c.repeat([(1, "forward"), (2, "forward"), (3, "backward")], 1)
    z = c.build()
    assert len(z) == len(x)
    assert not same_legs(x, z)
    assert not same_legs(z, x)
