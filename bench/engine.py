"""Engine throughput: decisions per second and cost per junction crossing.

* a 1,000-segment staircase, lengths 2 .. 10^9, slopes 3/7, 2/9 and sqrt(2);
* the same chain with every length multiplied by 10^6 (cost must stay within 2x);
* the speed-up over the brute-force reference on [400, 300, 500], slope 1/25, y0 1/3.
"""

from __future__ import annotations

import time
from fractions import Fraction

import sympy
from gmpy2 import mpq

from bench.common import report, staircase, timed
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from tests.reference import simulate

Y0S = [mpq(j, 17) for j in range(1, 17)]


def _staircase_rows() -> list[dict[str, object]]:
    rows = []
    for scale in (1, 10**6):
        chain = staircase(1000, scale=scale)
        for text, expr in (("3/7", sympy.Rational(3, 7)), ("2/9", sympy.Rational(2, 9)),
                           ("sqrt(2)", sympy.sqrt(2))):
            slope, field = from_sympy(expr)
            starts = [EntranceStart(as_number(y0, field), slope, "up") for y0 in Y0S]

            def batch(starts=starts, chain=chain):
                return [run(chain, s) for s in starts]

            seconds, _runs, last = timed(batch, min_seconds=1.0, max_runs=50)
            crossings = sum(d.crossings for d in last)
            bounces = sum(d.bounces for d in last)
            rows.append({
                "chain": f"staircase k=1000 x{scale}", "slope": text,
                "decisions_per_s": len(starts) / seconds,
                "crossings_per_decision": float(crossings / len(starts)),
                "bounces_per_decision": float(bounces / len(starts)),
                "crossings_per_s": crossings / seconds if crossings else None,
                "us_per_crossing": 1e6 * seconds / crossings if crossings else None,
            })
    return rows


def _speedup_row() -> dict[str, object]:
    chain = Chain.build([mpq(400), mpq(300), mpq(500)], ["right", "left"], "end")
    start = EntranceStart(mpq(1, 3), mpq(1, 25), "up")
    engine_s, _, d = timed(lambda: run(chain, start), min_seconds=1.0)
    ring = [tuple(Fraction(int(c.numerator), int(c.denominator)) for c in v)
            for v in chain.polygon]
    ent, ex = (tuple(tuple(Fraction(int(c.numerator), int(c.denominator)) for c in p) for p in o)
               for o in chain.openings)
    t0 = time.perf_counter()
    ref = simulate(ring, ent, ex, (Fraction(0), Fraction(1, 3)), (Fraction(1, 25), Fraction(1)))
    ref_s = time.perf_counter() - t0
    assert ref.bounces == d.bounces
    assert ref.outcome == d.outcome.value
    return {"case": "[400,300,500] right,left slope 1/25 y0 1/3", "bounces": d.bounces,
            "outcome": d.outcome.value, "engine_s": engine_s, "reference_s": ref_s,
            "speedup": ref_s / engine_s}


def main() -> None:
    rows = _staircase_rows()
    report("engine_staircase", rows)
    by = {(r["chain"], r["slope"]): r for r in rows}
    ratio = [{"slope": s,
              "us_per_crossing_x1": by[("staircase k=1000 x1", s)]["us_per_crossing"],
              "us_per_crossing_x1e6": by[("staircase k=1000 x1000000", s)]["us_per_crossing"]}
             for s in ("3/7", "2/9", "sqrt(2)")]
    for r in ratio:
        a, b = r["us_per_crossing_x1"], r["us_per_crossing_x1e6"]
        r["ratio"] = (b / a) if a and b else None
    report("engine_length_scaling", ratio)
    report("engine_speedup", [_speedup_row()])


if __name__ == "__main__":
    main()
