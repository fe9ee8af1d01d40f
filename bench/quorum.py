"""Z3 against cvc5: agreement of the quorum, time per solver, and the deep fixed-slope queries.

* ``quorum_agreement``: random fixed-slope ``prove`` queries (k <= 6, rational slopes, lengths
  up to 6, larger than the test's) decided by the quorum: queries, checks, disagreements,
  unknowns by kind, and the seconds each solver spent;
* ``quorum_deep``: ``prove --for-all exit`` at a fixed slope on chains where Z3's path search
  reaches its timeout near depth 40 (``[2,2,2]`` left,right at 1/10; ``[6,2,6,2,6,2]`` at
  1/7): the search by Z3 alone and by cvc5 alone, then each recorded SMT-LIB2 script run by
  both solvers as text (Z3 through its SMT-LIB2 front end, cvc5 through ``run_script``).

``PIPECHAIN_BENCH_QUERIES`` (default 300) and ``PIPECHAIN_BENCH_TIMEOUT_MS`` (default 30000)
size the run.
"""

from __future__ import annotations

import os
import time
from typing import Any

import z3
from gmpy2 import mpq

from bench.common import report
from solver.geometry import Chain
from solver.smt import Budgets, Solvers, prove
from solver.smt.cvc5_backend import run_script
from solver.verdicts import Verdict
from tests.integration.test_quorum_agreement import random_queries

N = int(os.environ.get("PIPECHAIN_BENCH_QUERIES", "300"))
TIMEOUT_MS = int(os.environ.get("PIPECHAIN_BENCH_TIMEOUT_MS", "30000"))
LIMITS = Budgets(timeout_ms=TIMEOUT_MS, rlimit=2_000_000_000)
DEEP = [("[2,2,2] left,right", [2, 2, 2], ["left", "right"], mpq(1, 10)),
        ("[6,2,6,2,6,2]", [6, 2, 6, 2, 6, 2], ["left", "right", "left", "right", "left"],
         mpq(1, 7))]


def _agreement_rows() -> list[dict[str, Any]]:
    tally: dict[str, Any] = {"queries": 0, "decided": 0, "checks": 0, "disagreements": 0,
                             "unknown": {}, "z3_s": 0.0, "cvc5_s": 0.0}
    t0 = time.perf_counter()
    for chain, slope, heading, outcomes, q in random_queries(N, 11, max_length=6):
        r = prove(chain, slope, heading, outcomes, quantifier=q, limits=LIMITS,
                  solvers=Solvers.quorum())
        per = r.solver.get("solvers", {})
        tally["queries"] += 1
        tally["checks"] += per.get("z3", {}).get("checks", 0)
        tally["z3_s"] += per.get("z3", {}).get("seconds", 0.0)
        tally["cvc5_s"] += per.get("cvc5", {}).get("seconds", 0.0)
        if r.verdict is Verdict.UNKNOWN:
            kind = "disagreement" if "disagree" in r.reason else r.reason.split("(")[-1][:20]
            tally["disagreements"] += kind == "disagreement"
            tally["unknown"][kind] = tally["unknown"].get(kind, 0) + 1
        else:
            tally["decided"] += 1
    tally["wall_s"] = time.perf_counter() - t0
    tally["unknown"] = ", ".join(f"{k}: {v}" for k, v in tally["unknown"].items()) or "none"
    return [tally]


def _z3_script(text: str) -> tuple[list[str], float]:
    """Z3 on the same SMT-LIB2 text (its own front end), with the wall clock per check."""
    ctx = z3.Context()
    head = f"(set-option :timeout {TIMEOUT_MS})\n"
    t0 = time.perf_counter()
    out = z3.Z3_eval_smtlib2_string(ctx.ref(), head + text)
    return [w for w in out.split() if w in ("sat", "unsat", "unknown")], \
        time.perf_counter() - t0


def _deep_rows() -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    for name, lengths, turns, slope in DEEP:
        chain = Chain.build([mpq(x) for x in lengths], turns, "end")
        scripts = {}
        for label, solvers in (("z3", Solvers()), ("cvc5", Solvers(("cvc5",)))):
            t0 = time.perf_counter()
            r = prove(chain, slope, "up", ["exit"], quantifier="for-all", limits=LIMITS,
                      solvers=solvers)
            rows.append({"chain": name, "slope": str(slope), "run": f"search by {label}",
                         "verdict": r.verdict.value, "depth": r.steps,
                         "checks": r.solver.get("checks"),
                         "seconds": time.perf_counter() - t0, "reason": r.reason[:60]})
            scripts[label] = r.smtlib
        for label, text in scripts.items():
            z3_answers, z3_s = _z3_script(text)
            t0 = time.perf_counter()
            cv = run_script(text, timeout_ms=TIMEOUT_MS, stop_after=TIMEOUT_MS / 1000)
            cv_s = time.perf_counter() - t0
            same = sum(a == c.status for a, c in zip(z3_answers, cv))
            for solver_name, answers, secs in (("z3", z3_answers, z3_s),
                                               ("cvc5", [c.status for c in cv], cv_s)):
                rows.append({"chain": name, "slope": str(slope),
                             "run": f"{label}'s script ({text.count('(check-sat)')} checks) "
                                    f"in {solver_name}",
                             "verdict": f"{len(answers)} answered, "
                                        f"{answers.count('unknown')} unknown",
                             "depth": "", "checks": len(answers), "seconds": secs,
                             "reason": f"{same} answers equal to the other solver's"})
    return rows


def main() -> None:
    report("quorum_deep", _deep_rows())
    report("quorum_agreement", _agreement_rows())


if __name__ == "__main__":
    main()
