"""``prove`` at a fixed slope: the partition+certificate route against Z3's path exploration.

``python -m bench prove_fixed_slope [N]``: N random chains (default 20; k <= 12 segments,
lengths up to 5 with thirds) at each of the slopes 1/7, 1/10 and 7/3, plus the two chains
where Z3 used to reach its timeout at path depth ~45, each asked ``for-all exit`` and
``exists corner``.  Every query goes through :func:`solver.certified.fixed_slope_prove_answer`
(what the CLI and the service answer); Z3 gets a reduced budget here (``Z3_MS``) so that the
run stays short on a shared machine -- it is the cross-check, not the deciding route --
except for the two hard chains, run again with Z3's default budget.

Writes bench/results/prove_fixed_slope.json (one row per slope: queries, verdicts that are
unknown, partition route seconds (median, max, with the checker), Z3 finished / agreed).
"""

from __future__ import annotations

import random
import statistics
import sys
import time

from gmpy2 import mpq

import certcheck
from bench.common import report
from solver.budgets import DEFAULT_BUDGETS, Budgets
from solver.certified import fixed_slope_prove_answer, spec_json
from solver.geometry import Chain
from solver.smt.by_partition import prove_by_partition
from tests.certs import random_spec

Z3_MS = 2000
SLOPES = ("1/7", "1/10", "7/3")
HARD = [([2, 2, 2], ["left", "right"], "1/10"),
        ([6, 2, 6, 2, 6, 2], ["left", "right", "left", "right", "left"], "1/7")]
QUERIES = [("for-all", ["exit"]), ("exists", ["corner"])]


def _chains(n: int, seed: int) -> list[Chain]:
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        c = random_spec(rng, max_k=12, surd_rate=0.0)["chain"]
        out.append(Chain.build([mpq(x) for x in c["lengths"]], c["turns"], c["exit"]))
    return out


def _partition_route(chain: Chain, slope: mpq, quantifier: str, outcomes: list[str]
                     ) -> tuple[float, str, bool]:
    t0 = time.perf_counter()
    by_p = prove_by_partition(chain, slope, "up", outcomes, quantifier=quantifier)
    from solver.answer import proof_json

    answer = {**proof_json(by_p.result), "spec": spec_json(chain, slope, "up"),
              "certificate": by_p.certificate}
    ok = by_p.certificate is not None and certcheck.check(answer).accepted
    return time.perf_counter() - t0, by_p.result.verdict.value, ok


def _row(label: str, cases: list[tuple[Chain, mpq]], z3_ms: int = Z3_MS) -> dict[str, object]:
    times, unknown, accepted, z3_done, agree, disagree, total, kmax = [], 0, 0, 0, 0, 0, [], 0
    for chain, slope in cases:
        kmax = max(kmax, chain.k)
        for quantifier, outcomes in QUERIES:
            dt, _, ok = _partition_route(chain, slope, quantifier, outcomes)
            times.append(dt)
            accepted += ok
            t0 = time.perf_counter()
            a = fixed_slope_prove_answer(chain, slope, "up", outcomes, quantifier=quantifier,
                                         budgets=Budgets(timeout_ms=z3_ms), crossings=100_000)
            total.append(time.perf_counter() - t0)
            unknown += a["verdict"] == "unknown"
            z3_done += a["routes"]["z3 path exploration"]["verdict"] in ("proved", "refuted")
            agree += a["agree"] is True
            disagree += a["agree"] is False
    return {"slope": label, "queries": len(times), "k_max": kmax, "unknown": unknown,
            "certified": accepted, "partition_s_median": statistics.median(times),
            "partition_s_max": max(times), "z3_ms": z3_ms, "z3_finished": z3_done,
            "agree": agree, "disagree": disagree, "answer_s_max": max(total)}


def main() -> None:
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 20
    rows = []
    for j, text in enumerate(SLOPES):
        rows.append(_row(text, [(c, mpq(text)) for c in _chains(n, 100 + j)]))
    for lengths, turns, text in HARD:
        chain = Chain.build([mpq(x) for x in lengths], turns, "end")
        rows.append(_row(f"{text} on {lengths}", [(chain, mpq(text))]))
        # and with Z3's default budget: Z3 still runs out, the certified verdict stands
        rows.append(_row(f"{text} on {lengths}", [(chain, mpq(text))],
                         DEFAULT_BUDGETS.timeout_ms))
    report("prove_fixed_slope", rows)


if __name__ == "__main__":
    main()
