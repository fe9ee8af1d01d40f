"""Z3's slope-range route against the complete atlas, on random chains (k <= 8).

For each random chain, heading, rational slope range, quantifier and outcome set, both
routes of ``prove --slope-range`` answer.  Where Z3's answer is decisive (a replayed
witness, or a search or unrolling that covered every trajectory) the two verdicts must
agree; every refutation and witness of either route is replayed by the engine.  Writes
``bench/results/atlas_vs_z3.json``::

    python -m bench.atlas_vs_z3 [--cases N] [--seed S] [--timeout-ms T] [--min-k K]
                                [--depth search|atlas] [--witness-grid N]

Z3 decides the linear encoding in ``(y0, 1/s)`` (:mod:`solver.smt.unfolded`, QF_LIRA).
By default (``--depth search``) it follows every feasible path to its end
(:mod:`solver.smt.slope_range`: first the engine at a grid of rational points, where a
refutation is cheapest found, then the path search of :mod:`solver.smt.range_search`),
so no depth is chosen; ``z3_by_witness_search`` counts the answers the grid gave.
With ``--depth atlas`` it is a single unrolling of the depth the atlas suggests (five
steps per junction crossing of the longest itinerary of any cell, edge piece or vertex,
plus slack); Z3 still checks for
itself that no trajectory runs past it, so a wrong suggestion can only make its answer
``unknown``, never a verdict.  The summary counts decided cases, agreement and Z3's
seconds per k, and Z3's ``unknown`` answers where the atlas is complete (there the
crossing count is bounded, and the issue asks for none).

Kept for comparison: ``bench/results/atlas_vs_z3_nonlinear.json`` (the first 20 of the
default cases, 5 s a query) and ``atlas_vs_z3_k4_nonlinear.json`` (``--min-k 4 --depth
atlas --timeout-ms 20000``, 10 cases) were answered by the former nonlinear unrolling in
``(y0, s)`` (QF_NIRA, commit db77131); ``atlas_vs_z3_k4.json`` is the same 10 cases by
the linear search.  ``atlas_vs_z3_search_only.json`` is the default run with
``--witness-grid 0``: Z3's path search alone, without the engine's grid.
"""

from __future__ import annotations

import argparse
import json
import random
import time
from collections import Counter
from pathlib import Path
from typing import Any

from gmpy2 import mpq

from solver.engine import EntranceStart, run
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.query import MAX_STEPS
from solver.smt.check import Budgets
from solver.smt.queries import prove

WITNESS_REASON = "a height and slope found by the witness search"   # solver.smt.slope_range
OUTCOME_SETS = (["exit"], ["returned"], ["corner"], ["exit", "corner"], ["exit", "returned"],
                ["returned", "corner"], ["exit", "returned", "corner"])


def random_chain(rng: random.Random, max_k: int, min_k: int = 1) -> Chain:
    while True:
        k = rng.randint(min_k, max_k)
        lengths = [mpq(rng.randint(2, 8), rng.choice([1, 1, 2])) for _ in range(k)]
        turns = [rng.choice(["left", "right"]) for _ in range(k - 1)]
        try:
            return Chain.build(lengths, turns, rng.choice(["end", "end", "left", "right"]))
        except SelfIntersection:
            continue


def random_case(rng: random.Random, max_k: int, min_k: int = 1) -> dict[str, Any]:
    chain = random_chain(rng, max_k, min_k)
    a = mpq(rng.randint(2, 12), rng.randint(2, 4))
    b = a + mpq(rng.randint(1, 3), rng.randint(4, 12))
    return {"chain": chain, "heading": rng.choice(["up", "down"]), "range": (a, b),
            "quantifier": rng.choice(["for-all", "exists"]),
            "outcomes": rng.choice(OUTCOME_SETS)}


def decisive(r: Any) -> bool:
    """Z3's bounded answer is decisive: a witness found, or a bound that covered all."""
    return r.counterexample is not None or (r.verdict.value in ("proved", "refuted")
                                            and r.bound.get("complete") is True)


def replays(case: dict[str, Any], r: Any) -> bool:
    cex = r.counterexample
    if cex is None:
        return True
    d = run(case["chain"], EntranceStart(mpq(cex["y0"]), mpq(cex["slope"]), case["heading"]))
    lo, hi = case["range"]
    inside = lo <= mpq(cex["slope"]) <= hi and 0 < mpq(cex["y0"]) < 1
    wanted = d.outcome.value in case["outcomes"]
    ok_side = wanted if case["quantifier"] == "exists" else not wanted
    return bool(inside and d.outcome.value == cex["outcome"] and ok_side)


def atlas_depth(case: dict[str, Any], cells: int) -> int | None:
    """The unrolling depth the atlas suggests: five steps per leg of the longest itinerary
    of any element (cell, edge piece, vertex), plus one leg and four steps of slack."""
    from solver.atlas import atlas
    from solver.smt.queries import STEPS_PER_CROSSING

    at = atlas(case["chain"], case["heading"], slopes=case["range"], budget=cells)
    if not at.complete:
        return None
    legs = [len(c.itinerary) for c in at.cells]
    legs += [len(pc.itinerary) for e in at.edges for pc in e.pieces]
    legs += [len(v.decision.itinerary) for v in at.vertices]
    return min(MAX_STEPS, STEPS_PER_CROSSING * (max(legs) + 1) + 4)


def compare(case: dict[str, Any], limits: Budgets, cells: int = 400,
            depth: str = "search") -> dict[str, Any]:
    args = (case["chain"], None, case["heading"], list(case["outcomes"]))
    kw = {"quantifier": case["quantifier"], "slope_range": case["range"]}
    t0 = time.perf_counter()
    ours = prove(*args, **kw, method="atlas", cells=cells)
    t1 = time.perf_counter()
    steps = atlas_depth(case, cells) if depth == "atlas" else None
    z3r = prove(*args, **kw, method="z3", limits=limits, steps=steps)
    t2 = time.perf_counter()
    return {"k": case["chain"].k, "atlas": ours.verdict.value, "z3": z3r.verdict.value,
            "z3_steps": z3r.bound.get("steps"),
            "z3_decisive": decisive(z3r), "z3_reason": z3r.reason,
            "agree": ours.verdict is z3r.verdict,
            "atlas_replays": replays(case, ours), "z3_replays": replays(case, z3r),
            "atlas_s": round(t1 - t0, 4), "z3_s": round(t2 - t1, 4),
            "spec": {"chain": case["chain"].as_json(), "heading": case["heading"],
                     "range": [str(case["range"][0]), str(case["range"][1])],
                     "quantifier": case["quantifier"], "outcomes": case["outcomes"]}}


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    dec = [r for r in rows if r["z3_decisive"]]
    both = [r for r in dec if r["atlas"] != "unknown"]
    return {"cases": len(rows), "z3_decisive": len(dec),
            "both_decisive": len(both),
            "agree_where_both_decisive": sum(r["agree"] for r in both),
            "disagree_where_both_decisive": sum(not r["agree"] for r in both),
            "atlas_unknown_where_z3_decisive": len(dec) - len(both),
            "z3_not_decisive_where_atlas_decided": sum(
                1 for r in rows if not r["z3_decisive"] and r["atlas"] != "unknown"),
            "atlas_verdicts": dict(Counter(r["atlas"] for r in rows)),
            "z3_verdicts": dict(Counter(r["z3"] for r in rows)),
            "atlas_unknown": sum(r["atlas"] == "unknown" for r in rows),
            "replay_failures": sum(not (r["atlas_replays"] and r["z3_replays"]) for r in rows),
            "z3_unknown_reasons": dict(Counter(r["z3_reason"].split(":")[0] for r in rows
                                               if r["z3"] == "unknown")),
            "by_k": {k: sum(r["k"] == k for r in rows) for k in range(1, 9)},
            "by_k_both_decisive": {k: sum(r["k"] == k for r in both) for k in range(1, 9)},
            "by_k_agree": {k: sum(r["k"] == k and r["agree"] for r in both)
                           for k in range(1, 9)},
            "z3_by_witness_search": sum(r["z3_reason"].startswith(WITNESS_REASON)
                                        for r in rows),
            "z3_unknown_where_atlas_decided": sum(
                1 for r in rows if r["z3"] == "unknown" and r["atlas"] != "unknown"),
            "by_k_z3_decisive": {k: sum(r["k"] == k for r in dec) for k in range(1, 9)},
            "by_k_z3_seconds": {k: round(sum(r["z3_s"] for r in rows if r["k"] == k), 2)
                                for k in range(1, 9)},
            "by_k_atlas_seconds": {k: round(sum(r["atlas_s"] for r in rows if r["k"] == k), 2)
                                   for k in range(1, 9)},
            "atlas_seconds": round(sum(r["atlas_s"] for r in rows), 2),
            "z3_seconds": round(sum(r["z3_s"] for r in rows), 2)}


def main(argv: list[str] | None = None) -> None:
    """The benchmark; ``make bench`` runs it with the defaults (``argv`` empty)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--max-k", type=int, default=8)
    ap.add_argument("--timeout-ms", type=int, default=20000)
    ap.add_argument("--min-k", type=int, default=1)
    ap.add_argument("--cells", type=int, default=400)
    ap.add_argument("--depth", choices=["search", "atlas"], default="search")
    ap.add_argument("--witness-grid", type=int, default=None,
                    help="the witness search's grid (0: none, the path search alone)")
    ap.add_argument("--out", default="bench/results/atlas_vs_z3.json")
    a = ap.parse_args([] if argv is None else argv)
    if a.witness_grid is not None:
        import solver.smt.slope_range as slope_range

        slope_range.WITNESS_GRID = a.witness_grid
    rng = random.Random(a.seed)
    limits = Budgets(timeout_ms=a.timeout_ms, rlimit=50_000_000)
    rows = []
    for j in range(a.cases):
        rows.append(compare(random_case(rng, a.max_k, a.min_k), limits, a.cells, a.depth))
        r = rows[-1]
        print(j, r["k"], r["atlas"], r["z3"], r["z3_decisive"], r["atlas_s"], r["z3_s"],
              flush=True)
    out = {"params": vars(a), "summary": summary(rows), "rows": rows}
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(out, indent=1) + "\n")
    print(json.dumps(out["summary"], indent=1))


if __name__ == "__main__":
    import sys

    main(sys.argv[1:])
