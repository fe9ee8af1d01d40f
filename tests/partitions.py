"""Two partitions of the same heights compared as answers, not as work.

Shared by tests/property/test_induction_partition.py and test_partition_review.py: the
partition read off the induction against the piece-by-piece cover's.
"""

from __future__ import annotations

from typing import Any

from solver.engine.itinerary import same_legs


def _written(legs: Any) -> tuple[Any, ...] | None:
    return tuple(legs) if len(legs) <= 20_000 else None


def assert_same_partition(got: Any, ref: Any) -> None:
    """Intervals (ends, outcome, bounces), points (the whole decision), measure, budget,
    and each interval's itineraries as a set (exactly by :func:`same_legs`, and written
    out where short)."""
    assert len(got.intervals) == len(ref.intervals)
    for g, r in zip(got.intervals, ref.intervals):
        assert (g.lo, g.hi, g.outcome, g.bounces) == (r.lo, r.hi, r.outcome, r.bounces)
        for mine, theirs in ((g.itineraries, r.itineraries), (r.itineraries, g.itineraries)):
            for legs in mine:
                assert any(same_legs(legs, other) for other in theirs)
        short = [{_written(x) for x in its} for its in (g.itineraries, r.itineraries)]
        if None not in short[0] | short[1]:
            assert short[0] == short[1]
    assert got.points == ref.points
    assert got.measure == ref.measure
    assert got.budget == ref.budget
