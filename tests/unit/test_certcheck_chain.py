"""certcheck's chain rebuild: its sweep finds touching segments as comparing every pair does.

The sweep (``certcheck.replay.Chain``) compares only boxes whose ranges meet on one axis;
the reference here compares every pair of non-neighbours, with the same rule (closed
boxes may meet in one point only around a unit square between them).
"""

from __future__ import annotations

import contextlib
import random
from fractions import Fraction

from certcheck.replay import Chain, Reject
from tests.budget import FAST, examples


def _touching_pair(ch: Chain) -> bool:
    """Whether two non-neighbouring segments touch, every pair compared."""
    boxes = []
    for i in range(ch.k):
        pts = [ch.point(i, u, w) for u in (0, ch.lengths[i]) for w in (0, 1)]
        boxes.append((min(p[0] for p in pts), max(p[0] for p in pts),
                      min(p[1] for p in pts), max(p[1] for p in pts)))
    for i in range(ch.k):
        for j in range(i + 2, ch.k):
            a, b = boxes[i], boxes[j]
            dx, dy = min(a[1], b[1]) - max(a[0], b[0]), min(a[3], b[3]) - max(a[2], b[2])
            if dx >= 0 and dy >= 0 and (dx > 0 or dy > 0 or j > i + 2):
                return True
    return False


def _rebuilt(lengths: list[Fraction], turns: list[str]) -> bool:
    """Whether certcheck rebuilds the chain (else it must say that two segments touch)."""
    why = ""
    try:
        Chain(lengths, turns, "end")
    except Reject as exc:
        why = str(exc)
    assert not why or "touch" in why, why
    return not why


def test_the_sweep_agrees_with_every_pair():
    rng = random.Random(3)
    accepted = rejected = 0
    for _ in range(examples(1000)):
        k = rng.randint(3, 14)
        lengths = [Fraction(rng.choice([1, 1, 2, 3, 4]), rng.choice([1, 1, 2])) for _ in range(k)]
        lengths = [max(x, Fraction(1)) for x in lengths]
        turns = [rng.choice(["left", "right"]) for _ in range(k - 1)]
        ok = _rebuilt(lengths, turns)
        ch = Chain(lengths, turns, "end") if ok else None
        if ok:
            assert ch is not None
            assert not _touching_pair(ch), (lengths, turns)
            accepted += 1
        else:
            rejected += 1
            # the frames alone (no test): rebuilt with the test switched off by a subclass
            assert _touching_pair(_Untested(lengths, turns, "end")), (lengths, turns)
    assert accepted >= examples(1000) // 10
    assert rejected >= examples(1000) // 10


class _Untested(Chain):
    """The chain's frames without the touching test (the reference runs its own)."""

    def __init__(self, lengths: list[Fraction], turns: list[str], exit: str) -> None:
        with contextlib.suppress(Reject):    # the frames are built before the test raises
            super().__init__(lengths, turns, exit)


def test_long_periodic_chains_are_rebuilt():
    """A staircase and a zigzag of 4,000 segments (500 under make test-fast; their boxes
    meet along one axis, not both; every pair compared would be 8 million), and a zigzag
    whose tail turns back into it."""
    k = 500 if FAST else 4000
    for motif in (["left", "right"], ["left", "left", "right", "right"]):
        turns = [motif[j % len(motif)] for j in range(k - 1)]
        assert _rebuilt([Fraction(2)] * k, turns)
    turns = [["left", "left", "right", "right"][j % 4] for j in range(k - 1)] + \
        ["left", "left", "left"]
    assert not _rebuilt([Fraction(2)] * k + [Fraction(3)] * 3, turns)
