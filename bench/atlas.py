"""Atlas cost: cells, edges, vertices and time over slope ranges (``bench/results/atlas_*.json``).

* a k = 10 staircase (lengths 2 .. 8) over slopes [1/4, 4], with a cell budget;
* growth with k (staircases k = 2 .. 10, slopes [1, 2]);
* growth with the width of the range (k = 4, slopes [1, 1 + w]).

Each row gives wall and CPU time (the machine is shared) and how much area
(``dy0 du``) the budget left undecided.
"""

from __future__ import annotations

import os
import time

from gmpy2 import mpq

from bench.common import report, staircase
from solver.atlas import atlas

BUDGET = int(os.environ.get("ATLAS_BENCH_CELLS", "1000"))
GROWTH_BUDGET = int(os.environ.get("ATLAS_BENCH_GROWTH_CELLS", "400"))


def _row(label: str, k: int, lo: str, hi: str, budget: int = BUDGET) -> dict[str, object]:
    chain = staircase(k, low=2, high=8)
    t0, c0 = time.perf_counter(), time.process_time()
    at = atlas(chain, "up", slopes=(lo, hi), budget=budget)
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    und = at.areas.get("undecided", mpq(0))
    return {"case": label, "k": k, "slopes": f"[{lo}, {hi}]", "cell_budget": budget,
            "cells": len(at.cells), "edges": len(at.edges), "vertices": len(at.vertices),
            "runs": at.runs, "seconds": seconds, "cpu_seconds": cpu,
            "cpu_ms_per_cell": 1e3 * cpu / max(1, len(at.cells)),
            "area_total": float(at.total_area), "area_undecided": float(und),
            "undecided_share": float(und / at.total_area), "complete": at.complete}


def main() -> None:
    report("atlas_k10", [_row("k=10 staircase", 10, "1/4", "4")])
    report("atlas_growth_k", [_row(f"k={k}", k, "1", "2", GROWTH_BUDGET) for k in (2, 4, 6, 8, 10)])
    report("atlas_growth_width", [_row(f"w={w}", 4, "1", str(1 + mpq(w)), GROWTH_BUDGET)
                                  for w in ("1/4", "1/2", "1", "2")])


if __name__ == "__main__":
    main()
