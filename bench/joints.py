"""Circular joints: cost per decision, the precision needed, and agreement with the reference.

* staircases of k = 10, 100 and 1,000 segments (turns alternate left, right; lengths
  3 .. 10), every joint circular of inner radius 1/2, beside the same chain with square
  junctions in the square engine; slopes 3/7 and sqrt(2), sixteen heights each.  Each row
  gives decisions per second, bounces per decision, the largest working precision any
  decision needed (bits; 4096 is the cap) and how many were ``undecided``;
* the engine against the bounce-by-bounce ball reference (tests/joints_reference.py) on
  the random mixed chains of the property test (tests/joints_random.py): counts of
  agreement, disagreement and ``undecided`` on either side, and the time taken.
"""

from __future__ import annotations

import random
import time
from typing import Any

import sympy
from gmpy2 import mpq

from bench.common import report, timed
from solver.engine import EntranceStart, Outcome, run
from solver.geometry import Chain
from solver.joints import JointChain, run_joints
from solver.numbers.exact import as_number, from_sympy
from tests.joints_random import compare

Y0S = [mpq(j, 17) for j in range(1, 17)]
RADIUS = mpq(1, 2)


def _staircase(k: int) -> Chain:
    rng = random.Random(k)
    lengths = [mpq(rng.randint(3, 10)) for _ in range(k)]
    turns = ["left" if i % 2 == 0 else "right" for i in range(k - 1)]
    return Chain.build(lengths, turns, "end")


def _cost_rows() -> list[dict[str, Any]]:
    rows = []
    for k in (10, 100, 1000):
        chain = _staircase(k)
        jc = JointChain.build(chain, [RADIUS] * (k - 1))
        for text, expr in (("3/7", sympy.Rational(3, 7)), ("sqrt(2)", sympy.sqrt(2))):
            slope, field = from_sympy(expr)
            starts = [EntranceStart(as_number(y0, field), slope, "up") for y0 in Y0S]
            for joints in ("circular r=1/2", "square"):
                def batch(starts=starts, chain=chain, jc=jc, joints=joints) -> list[Any]:
                    if joints == "square":
                        return [run(chain, s) for s in starts]
                    return [run_joints(jc, s) for s in starts]

                seconds, _runs, last = timed(batch, min_seconds=1.0, max_runs=20)
                rows.append({
                    "k": k, "joints": joints, "slope": text,
                    "decisions_per_s": len(starts) / seconds,
                    "ms_per_decision": 1e3 * seconds / len(starts),
                    "bounces_per_decision": sum(d.bounces for d in last) / len(starts),
                    "max_precision": max((getattr(d, "precision", 0) for d in last),
                                         default=0) or None,
                    "undecided": sum(d.outcome == Outcome.UNDECIDED for d in last),
                    "outcomes": sorted({d.outcome.value for d in last}),
                })
    return rows


def _agreement_rows() -> list[dict[str, Any]]:
    rows = []
    for seed, n, quadratic in ((2026, 2000, False), (11, 1000, False), (5, 300, True)):
        t0 = time.perf_counter()
        counts = compare(n, seed, quadratic=quadratic, strict=False)
        rows.append({"seed": seed, "slopes": "sqrt(m) p/q" if quadratic else "p/q",
                     **counts, "seconds": time.perf_counter() - t0})
    return rows


def main() -> None:
    report("joints_cost", _cost_rows())
    report("joints_agreement", _agreement_rows())


if __name__ == "__main__":
    main()
