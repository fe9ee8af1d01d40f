"""Partition and Z3 timings.

* partition of staircases with k = 10, 50, 100, 500 segments at slopes 3/7 and 5/3
  (lengths 2..20, so trajectories go deep);
* Z3 ``--for-all exit`` on staircases with k = 1..8 at slope 3/7, and a for-all that holds
  (exit or corner at slope 1) on the same chains.
"""

from __future__ import annotations

import time

from gmpy2 import mpq

from bench.common import report, staircase
from solver.budgets import Budgets
from solver.partition import partition
from solver.smt import prove

LIMITS = Budgets(timeout_ms=120_000, rlimit=2_000_000_000)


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
        t0 = time.perf_counter()
        r = prove(chain, mpq(3, 7), "up", ["exit"], quantifier="for-all", limits=LIMITS)
        dt = time.perf_counter() - t0
        rows.append({"k": k, "slope": "3/7", "verdict": r.verdict.value, "seconds": dt,
                     "checks": r.solver.get("checks"), "paths": r.solver.get("paths"),
                     "depth": r.steps, "reason": r.reason[:50]})
        # the same chain at slope 1, where every non-corner height exits: a proof, not a hunt
        t0 = time.perf_counter()
        r = prove(chain, mpq(1), "up", ["exit", "corner"], quantifier="for-all", limits=LIMITS)
        dt = time.perf_counter() - t0
        rows.append({"k": k, "slope": "1 (exit or corner)", "verdict": r.verdict.value,
                     "seconds": dt, "checks": r.solver.get("checks"),
                     "paths": r.solver.get("paths"), "depth": r.steps,
                     "reason": r.reason[:50]})
    return rows


def main() -> None:
    report("partition_staircase", _partition_rows())
    report("z3_for_all_exit", _smt_rows())


if __name__ == "__main__":
    main()
