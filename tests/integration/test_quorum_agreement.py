"""Z3 and cvc5 agree: every check of 200 random fixed-slope ``prove`` queries, and of the
orbit queries that test_smt_agreement runs, is decided by both (the quorum); none disagrees.

The figures (queries, checks, seconds per solver) are printed with ``-s``;
``python -m bench quorum`` runs a larger sample and the deep queries.
"""

from __future__ import annotations

import random

import pytest
from gmpy2 import mpq

from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.smt import Budgets, Solvers, find_orbits, prove
from solver.verdicts import Verdict
from tests.integration.test_smt_agreement import _engine_orbits

pytest.importorskip("cvc5")

LIMITS = Budgets(timeout_ms=60_000, rlimit=200_000_000)
QUORUM = Solvers.quorum()


def random_queries(n: int, seed: int, *, max_k: int = 6, max_length: int = 3):
    """Random fixed-slope prove queries: chains k <= max_k, rational slopes p/q."""
    rng = random.Random(seed)
    out = []
    while len(out) < n:
        k = rng.randint(1, max_k)
        lengths = [max(mpq(rng.randint(1, max_length), rng.choice([1, 2])), mpq(1))
                   for _ in range(k)]
        turns = [rng.choice(["left", "right"]) for _ in range(k - 1)]
        try:
            chain = Chain.build(lengths, turns, rng.choice(["end", "left", "right"]))
        except SelfIntersection:
            continue
        slope = mpq(rng.randint(1, 4), rng.randint(1, 3))
        out.append((chain, slope, rng.choice(["up", "down"]),
                    rng.choice([["exit"], ["returned"], ["exit", "corner"]]),
                    rng.choice(["for-all", "exists"])))
    return out


def _tally(totals, r):
    assert r.verdict is not Verdict.UNKNOWN, r.reason
    per = r.solver["solvers"]
    assert set(per) == {"z3", "cvc5"}
    assert per["z3"]["checks"] == per["cvc5"]["checks"]  # cvc5 decided every check too
    totals["queries"] += 1
    totals["checks"] += per["z3"]["checks"]
    for name in ("z3", "cvc5"):
        totals[name] += per[name]["seconds"]


@pytest.mark.slow
def test_z3_and_cvc5_agree_on_200_random_prove_queries():
    totals = {"queries": 0, "checks": 0, "z3": 0.0, "cvc5": 0.0}
    verdicts: dict[str, int] = {}
    for chain, slope, heading, outcomes, quantifier in random_queries(200, 7):
        r = prove(chain, slope, heading, outcomes, quantifier=quantifier, limits=LIMITS,
                  solvers=QUORUM)
        _tally(totals, r)
        verdicts[r.verdict.value] = verdicts.get(r.verdict.value, 0) + 1
        if r.counterexample is not None:
            assert r.counterexample["replayed"]
    print(f"\nquorum prove: {totals}, verdicts {verdicts}")
    assert totals["queries"] == 200
    assert min(verdicts.get("proved", 0), verdicts.get("refuted", 0)) >= 20


@pytest.mark.slow
def test_z3_and_cvc5_agree_on_the_orbit_queries():
    cases = [(Chain.build([mpq(1), mpq(3), mpq(1)], ["right", "left"], "right"), mpq(2), 4,
              Verdict.REFUTED),
             (Chain.build([mpq(5)], [], "right"), mpq(1), 4, Verdict.PROVED)]
    cases += [(c, s, p, Verdict.REFUTED) for c, s, p in _engine_orbits(11, 6)]
    totals = {"queries": 0, "checks": 0, "z3": 0.0, "cvc5": 0.0}
    for chain, slope, period, expected in cases:
        r = find_orbits(chain, slope, period, limits=LIMITS, solvers=QUORUM)
        assert r.verdict is expected, r.reason
        if chain.k > 1:
            _tally(totals, r)
    print(f"\nquorum orbits: {totals}")
    assert totals["queries"] == len(cases) - 1
