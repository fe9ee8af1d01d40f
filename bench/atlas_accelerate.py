"""The atlas's cells from the accelerated engine's replay against the step-by-step run.

``discover`` (solver/atlas/cells.py) over narrow ranges of small slopes, ``u = 1/s`` in
``[q, q + 1]``: chain A (lengths 4, 20, 22/7, 5, 6; turns r, r, l, r) at ``q = 10**3,
10**4, 10**5`` and the k = 20 staircase (lengths 2) at ``q = 10**3, 10**4``, a fixed number
of cells each.  Per row: the cells, the mean and largest crossings of a cell's run, the
CPU seconds per cell with the replay (``after``: solver/atlas/replay.py) and with the
step-by-step symbolic run (``before``: ``accelerate=False``, linear in the crossings),
whether the two discoveries are equal (polygons, outcomes, bounces, itineraries,
crossings, final points, gaps), how many cells the replay gave (the rest were short
runs, given by the step-by-step run), and the most symbolic steps of a replayed cell.

``atlas_accelerate_whole``: the whole atlas (cells, then the edges' one-parameter runs
along the cells' sides, also replayed, and the vertices) of chain A and the staircase over
``u`` in ``[1000, 1001]``, 10 cells, before and after, and whether the two are equal
(cells but for their comparison counts, edges, vertices, areas).

The reference runs where its predicted time stays under two minutes (``--reference``:
always); elsewhere the row says ``not run``.  Times are CPU seconds
(``time.process_time``): the machine is shared.  ``python -m bench atlas_accelerate``.
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from typing import Any

from gmpy2 import mpq

from bench.common import report
from solver.atlas import atlas, replay
from solver.atlas.cells import Discovery, chain_runner, discover
from solver.geometry import Chain

CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")
STAIRCASE = Chain.build([mpq(2)] * 20, ["left" if j % 2 == 0 else "right" for j in range(19)],
                        "end")
CASES = [("chain A", CHAIN_A, 10**3, 40), ("chain A", CHAIN_A, 10**4, 10),
         ("chain A", CHAIN_A, 10**5, 10), ("staircase k=20 L=2", STAIRCASE, 10**3, 20),
         ("staircase k=20 L=2", STAIRCASE, 10**4, 10)]
BEFORE_PER_CROSSING = 170e-6      # CPU seconds per crossing of the step-by-step run (measured)


def _key(found: Discovery) -> Any:
    return ([(c.polygon, c.outcome, c.bounces, tuple(c.itinerary), c.crossings, c.at,
              c.sample) for c in found.cells], sorted(found.undecided), found.runs,
            found.degenerate, found.reason)


def _discover(chain: Chain, q: int, cells: int, runner: Any) -> tuple[Discovery, float]:
    t = time.process_time()
    found = discover(chain, "up", mpq(q), mpq(q + 1), max_cells=cells,
                     run_budget=10**9, runner=runner)
    return found, time.process_time() - t


def _rows(full: bool) -> list[dict[str, Any]]:
    rows = []
    for name, chain, q, cells in CASES:
        most = {"replayed": 0, "symbolic_steps": 0}

        def counting(region: Any, chain: Chain = chain, most: dict[str, int] = most) -> Any:
            stats: dict[str, int] = {}
            d = replay.run_region(chain, region, "up", stats=stats)
            if not stats["reference"]:
                most["replayed"] += 1
                most["symbolic_steps"] = max(most["symbolic_steps"], stats["symbolic_steps"])
            return d

        fast, after = _discover(chain, q, cells, counting)
        n = max(1, len(fast.cells))
        crossings = [c.crossings for c in fast.cells]
        row: dict[str, Any] = {
            "chain": name, "u": f"[{q}, {q + 1}]", "cells": len(fast.cells),
            "mean_crossings": round(sum(crossings) / n), "most_crossings": max(crossings),
            "after_s_per_cell": round(after / n, 4), **most}
        predicted = BEFORE_PER_CROSSING * sum(crossings)
        if full or predicted < 120:
            ref, before = _discover(chain, q, cells,
                                    chain_runner(chain, "up", accelerate=False))
            row.update(before_s_per_cell=round(before / n, 4),
                       speedup=round(before / after, 1), equal=_key(ref) == _key(fast))
        else:
            row.update(before_s_per_cell=f"not run (about {predicted / n:.0f} s a cell)",
                       speedup="-", equal="-")
        rows.append(row)
    return rows


def _whole() -> list[dict[str, Any]]:
    rows = []
    for name, chain in (("chain A", CHAIN_A), ("staircase k=20 L=2", STAIRCASE)):
        got: dict[bool, Any] = {}
        row: dict[str, Any] = {"chain": name, "u": "[1000, 1001]", "cells": 10}
        for accelerate, label in ((True, "after_s"), (False, "before_s")):
            t = time.process_time()
            got[accelerate] = atlas(chain, "up", slopes=(mpq(1, 1001), mpq(1, 1000)),
                                    budget=10, accelerate=accelerate)
            row[label] = round(time.process_time() - t, 3)
        fast, ref = got[True], got[False]
        row.update(edges=len(fast.edges), vertices=len(fast.vertices),
                   speedup=round(row["before_s"] / row["after_s"], 1),
                   equal=[replace(c, comparisons=0) for c in fast.cells]
                   == [replace(c, comparisons=0) for c in ref.cells]
                   and (fast.edges, fast.vertices, fast.areas) == (ref.edges, ref.vertices,
                                                                   ref.areas))
        rows.append(row)
    return rows


def main() -> None:
    report("atlas_accelerate", _rows("--reference" in sys.argv))
    report("atlas_accelerate_whole", _whole())


if __name__ == "__main__":
    main()
