"""The partition of entry heights: symbolic replays against the induced map.

:func:`solver.partition.partition` covers ``(0, 1)`` by symbolic replays of the
accelerated engine, one per piece; :func:`~solver.engine.induction.partition.induced_partition`
reads the pieces off the first return of the crossing map to its gaps, one induction per
window (its module docstring).  Both decide the points between pieces with the engine.
Each row (heading up):

* ``partition_s``, ``induced_s``: CPU seconds (``time.process_time``), one cold call each
  (the induction's caches cleared first, :func:`bench.induction.clear`); ``not run`` past
  the row's CPU alarm (60 s by default);
* ``pieces``: each side's pieces before merging (its work), ``intervals`` and ``points``
  of the merged answer;
* ``windows``, ``batches``, ``window``: the induced maps built, their Zorich batches
  summed (the induction's exact steps) and the last window's segments;
* ``induced``: ``yes``, or ``declined`` and why (``limit``, ``window`` or ``items``:
  :func:`~solver.engine.induction.partition.induced_partition`); ``induced_s`` is then the
  time it took to decline;
* ``equal``: the same intervals (ends, outcome, bounces, and the same itineraries),
  points and measure (:func:`agree`: ``sampled`` where an itinerary was too long to
  compare leg by leg); None when a side did not run or the induction declined, ``not
  settled`` when the comparison passed the alarm.

``python -m bench.induction_partition [seconds]`` (the alarm per side, default 60).
"""

from __future__ import annotations

import random
import sys
import time
from collections.abc import Sequence
from typing import Any

from bench import induction as ib
from bench import step_growth as sg
from bench.common import report
from solver.engine.induction.partition import induced_partition
from solver.engine.itinerary import same_legs
from solver.partition import Partition, partition

EXACT_LEGS = 1_000_000
"""The longest itineraries compared leg by leg (:func:`agree`)."""

SAMPLES = 300
"""Random indices compared on a longer pair (besides 50 legs at each end)."""

Leg = tuple[int, str]

ROWS: list[tuple[str, sg.Spec]] = [
    *((f"chain A 1/10^{e}", sg._with(sg.CHAIN_A, slope=f"1/{10 ** e}")) for e in range(3, 10)),
    ("chain A sqrt(2)/10^3", sg._with(sg.CHAIN_A, slope="sqrt(2)/10**3")),
    ("chain A sqrt(2)/10^6", sg._with(sg.CHAIN_A, slope="sqrt(2)/10**6")),
    ("golden staircase k=10", sg._with(sg.STAIR, k=10, slope="(sqrt(5)-1)/200")),
    ("golden staircase k=20", sg._with(sg.STAIR, k=20, slope="(sqrt(5)-1)/200")),
    ("golden staircase k=100", sg._with(sg.STAIR, k=100, slope="(sqrt(5)-1)/200")),
    ("golden staircase k=1000", sg._with(sg.STAIR, k=1000, slope="(sqrt(5)-1)/200")),
    ("staircase 2 k=100 1/10^4", sg._with(sg.STAIR2, k=100, slope="1/10000")),
]


def agree(a: Partition, b: Partition) -> bool | str:
    """The same intervals (ends, outcome, bounces, itineraries as sets), points (height,
    outcome, bounces, ``at``, crossings, itinerary) and measure.

    The itineraries are compared as sets: at an irrational slope
    :func:`solver.partition._merge` may keep one twice (its comparison is bounded), and
    the two sides' long itineraries are built apart, so their counts may differ.
    Itineraries up to :data:`EXACT_LEGS` legs are compared exactly (:func:`same_legs`);
    longer ones, built apart (runs of the accelerated engine against the grammar's powers),
    would be walked leg by leg, so they are compared by length, both ends and
    :data:`SAMPLES` indices, and a match is ``"sampled"``, not True.
    """
    if len(a.intervals) != len(b.intervals) or len(a.points) != len(b.points) or \
            a.measure != b.measure:
        return False
    sampled = False
    for p, q in zip(a.points, b.points):
        x, y = p.decision, q.decision
        if (p.y0, x.outcome, x.bounces, x.at, x.crossings) != \
                (q.y0, y.outcome, y.bounces, y.at, y.crossings):
            return False
        sampled = sampled or len(x.itinerary) > EXACT_LEGS
        if not _same(x.itinerary, y.itinerary):
            return False
    for x, y in zip(a.intervals, b.intervals):
        if (x.lo, x.hi, x.outcome, x.bounces) != (y.lo, y.hi, y.outcome, y.bounces):
            return False
        for mine, theirs in ((x.itineraries, y.itineraries), (y.itineraries, x.itineraries)):
            for legs in mine:
                sampled = sampled or len(legs) > EXACT_LEGS
                if not any(_same(legs, other) for other in theirs):
                    return False
    return "sampled" if sampled else True


def _same(a: Sequence[Leg], b: Sequence[Leg]) -> bool:
    if len(a) != len(b):
        return False
    n = len(a)
    if n <= EXACT_LEGS:
        return bool(same_legs(a, b))
    rng = random.Random(n)
    picks = [*range(50), *range(n - 50, n), *(rng.randrange(n) for _ in range(SAMPLES))]
    return all(a[i] == b[i] for i in picks)


def _timed(seconds: float, fn: Any) -> tuple[float | None, Any]:
    """``(CPU seconds, fn())``, or ``(None, None)`` past ``seconds`` of CPU."""
    t0 = time.process_time()
    late, got = ib._late(seconds, fn)
    return (None, None) if late else (time.process_time() - t0, got)


def row(name: str, spec: sg.Spec, seconds: float) -> dict[str, Any]:
    chain, start = sg.chain_of(spec), sg.start_of(spec)
    chain.local_vertices  # noqa: B018  (geometry set-up, cached, not either side's cost)
    stats: dict[str, int] = {}
    ib.clear()
    induced_s, got = _timed(seconds, lambda: induced_partition(
        chain, start.slope, start.heading, stats=stats))
    partition_s, ref = _timed(seconds, lambda: partition(
        chain, start.slope, start.heading, induction=False))
    out: dict[str, Any] = {
        "case": name,
        "partition_s": "not run" if partition_s is None else partition_s,
        "induced_s": "not run" if induced_s is None else induced_s,
        "induced": None if induced_s is None else
        f"declined ({stats.get('declined')})" if got is None else "yes",
        "pieces": ref.pieces if ref is not None else None,
        "induced_pieces": got.pieces if got is not None else None,
        "intervals": len((ref or got).intervals) if (ref or got) is not None else None,
        "points": len((ref or got).points) if (ref or got) is not None else None,
        **{k: stats.get(k) for k in ("windows", "batches", "window")},
        "equal": None,
    }
    if ref is not None and got is not None:
        compare_s, same = _timed(seconds, lambda: agree(ref, got))
        out["equal"] = "not settled" if compare_s is None else same
    if out["equal"] is False:
        print(f"!!! {name}: the two partitions differ", file=sys.stderr, flush=True)
    return out


def main(argv: list[str] | None = None) -> None:
    args = argv or []      # python -m bench passes none: its argv names the benches
    seconds = float(args[0]) if args else 60.0
    rows = []
    for name, spec in ROWS:
        rows.append(row(name, spec, seconds))
        print(rows[-1], flush=True)
    report("induction_partition", rows)


if __name__ == "__main__":
    main(sys.argv[1:])
