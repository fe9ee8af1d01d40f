"""Z3's path exploration at a small slope: the plain search against the one that jumps.

``python -m bench paths_accelerate``: ``prove --for-all exit`` at slopes ``1/10 .. 1/1000``
on a few short chains, by the plain search (one check per step, ``accelerate=False``) and
by the search that follows a repeated pattern symbolically (:mod:`solver.smt.paths`).
Each row: the verdict, checks, terminal paths, depth, jumps and seconds of each search;
the verdicts are compared with the exact partition's.  The plain search gets ``PLAIN_MS``
(it is hopeless beyond small ``q``: a row that runs out says ``unknown``), the jumping one
``FAST_MS``.  ``PIPECHAIN_BENCH_PLAIN_MS`` / ``PIPECHAIN_BENCH_FAST_MS`` size the run.

Writes bench/results/paths_accelerate.json.
"""

from __future__ import annotations

import os
import time
from typing import Any

from gmpy2 import mpq

from bench.common import report
from solver.budgets import Budgets
from solver.engine import Outcome
from solver.geometry import Chain
from solver.partition import partition
from solver.smt import prove

PLAIN_MS = int(os.environ.get("PIPECHAIN_BENCH_PLAIN_MS", "30000"))
FAST_MS = int(os.environ.get("PIPECHAIN_BENCH_FAST_MS", "60000"))
CHAINS = [("[2,2,2] l,r", [2, 2, 2], ["left", "right"], "end"),
          ("[3,2,3] l,l", [3, 2, 3], ["left", "left"], "end"),
          ("[2,3,2,3] l,r,l", [2, 3, 2, 3], ["left", "right", "left"], "end")]
QS = (10, 30, 100, 300, 1000)


def _expected(chain: Chain, slope: mpq) -> str:
    p = partition(chain, slope, "up")
    seen = {iv.outcome for iv in p.intervals} | {pt.decision.outcome for pt in p.points}
    return "proved" if seen <= {Outcome.EXIT} else "refuted"


def _search(chain: Chain, slope: mpq, accelerate: bool, ms: int) -> dict[str, Any]:
    t0 = time.perf_counter()
    r = prove(chain, slope, "up", ["exit"], quantifier="for-all",
              limits=Budgets(timeout_ms=ms, rlimit=2_000_000_000), accelerate=accelerate)
    return {"verdict": r.verdict.value, "checks": r.solver.get("checks"),
            "paths": r.solver.get("paths"), "depth": r.solver.get("max_depth"),
            "jumps": r.solver.get("jumps"), "seconds": time.perf_counter() - t0}


def _rows() -> list[dict[str, Any]]:
    rows = []
    for name, lengths, turns, exit_ in CHAINS:
        chain = Chain.build([mpq(x) for x in lengths], turns, exit_)
        plain_gave_up = False
        for q in QS:
            slope = mpq(1, q)
            plain = ({"verdict": "not run", "checks": "", "paths": "", "depth": "",
                      "jumps": "", "seconds": 0.0} if plain_gave_up
                     else _search(chain, slope, False, PLAIN_MS))
            plain_gave_up = plain_gave_up or plain["verdict"] == "unknown"
            fast = _search(chain, slope, True, FAST_MS)
            rows.append({"chain": name, "slope": f"1/{q}", "partition": _expected(chain, slope),
                         **{f"plain_{k}": v for k, v in plain.items() if k != "jumps"},
                         **{f"jump_{k}": v for k, v in fast.items()}})
            if fast["verdict"] == "unknown":
                break
    return rows


def main() -> None:
    report("paths_accelerate", _rows())


if __name__ == "__main__":
    main()
