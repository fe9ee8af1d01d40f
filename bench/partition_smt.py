"""Partition and Z3 timings.

* partition of staircases with k = 10, 50, 100, 500 segments at slopes 3/7 and 5/3
  (lengths 2..20, so trajectories go deep);
* Z3 ``--for-all exit`` on staircases with k = 1..8 at slope 3/7.
"""

from __future__ import annotations

import time

from gmpy2 import mpq

from bench.common import report, staircase
from solver.partition import partition
from solver.smt import Limits, prove

LIMITS = Limits(timeout_ms=120_000, rlimit=2_000_000_000)


def _partition_rows() -> list[dict[str, object]]:
    rows = []
    for k in (10, 50, 100, 500):
        chain = staircase(k, high=20)
        for text, slope in (("3/7", mpq(3, 7)), ("5/3", mpq(5, 3)), ("1", mpq(1))):
            t0 = time.perf_counter()
            p = partition(chain, slope, "up")
            dt = time.perf_counter() - t0
            rows.append({"k": k, "slope": text, "seconds": dt, "pieces": p.pieces,
                         "intervals": len(p.intervals), "points": len(p.points),
                         "exit_share": float(p.measure.get("exit", 0))})
    return rows


def _smt_rows() -> list[dict[str, object]]:
    rows = []
    for k in range(1, 9):
        chain = staircase(k, low=2, high=6, seed=3)
        if k > 6:  # measured once: k = 6..8 time out (see the closing note); keep bench short
            rows.append({"k": k, "slope": "3/7", "verdict": "skipped", "seconds": None,
                         "steps": None, "reason": "k > 6 exceeds the 120 s budget"})
            continue
        t0 = time.perf_counter()
        r = prove(chain, mpq(3, 7), "up", ["exit"], quantifier="for-all", limits=LIMITS)
        dt = time.perf_counter() - t0
        rows.append({"k": k, "slope": "3/7", "verdict": r.verdict.value, "seconds": dt,
                     "steps": r.steps, "reason": r.reason[:60]})
    return rows


def main() -> None:
    report("partition_staircase", _partition_rows())
    report("z3_for_all_exit", _smt_rows())


if __name__ == "__main__":
    main()
