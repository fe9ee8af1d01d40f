"""Z3's path exploration with jumps over repeated patterns against the plain search, the
exact partition and the engine (solver.smt.paths).

The plain search (``accelerate=False``) is the reference: on random short chains at
slopes ``1/q`` and ``p/q`` both give the same verdict, the verdict is the one the
partition gives, and every counterexample or witness is replayed by the engine (``prove``
raises ReplayMismatch otherwise; here it is replayed once more).  A case where the jumps
must fire checks that they do and that they save checks; the recorded SMT-LIB2 script,
jumps included, is rerun by Z3's own front end and answers every check as the search did.
"""

from __future__ import annotations

import random

import pytest
import z3
from gmpy2 import mpq

from solver.budgets import Budgets
from solver.engine import EntranceStart, Outcome, run
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.partition import partition
from solver.smt import prove
from solver.smt.encode import CORNER, RETURNED
from solver.smt.paths import explore
from solver.smt.queries import _step_cap
from solver.verdicts import Verdict
from tests.budget import examples

LIMITS = Budgets(timeout_ms=120_000, rlimit=2_000_000_000)
OUTCOME_SETS = (["exit"], ["returned"], ["corner"], ["exit", "corner"], ["returned", "corner"])


def _chain(rng: random.Random) -> Chain:
    while True:
        k = rng.randint(2, 4)
        lengths = [mpq(rng.randint(2, 8), rng.choice([1, 1, 2])) for _ in range(k)]
        lengths = [max(x, mpq(2)) for x in lengths]
        turns = [rng.choice(["left", "right"]) for _ in range(k - 1)]
        try:
            return Chain.build(lengths, turns, rng.choice(["end", "left", "right"]))
        except SelfIntersection:
            continue


def _cases(n: int, seed: int, max_q: int) -> list[tuple[Chain, mpq, str, list[str], str]]:
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        q = rng.randint(2, max_q)
        p = 1 if rng.random() < 0.6 else rng.randint(2, 5)
        slope = mpq(p, q)
        out.append((_chain(rng), slope, rng.choice(["up", "down"]),
                    rng.choice(OUTCOME_SETS), rng.choice(["for-all", "exists"])))
    return out


def _expected(chain: Chain, slope: mpq, heading: str, outcomes: list[str], quantifier: str
              ) -> Verdict:
    p = partition(chain, slope, heading)
    seen = {iv.outcome for iv in p.intervals} | {pt.decision.outcome for pt in p.points}
    wanted = {Outcome(o) for o in outcomes}
    holds = seen <= wanted if quantifier == "for-all" else bool(seen & wanted)
    return Verdict.PROVED if holds else Verdict.REFUTED


def _replays(r, chain: Chain, slope: mpq, heading: str) -> None:
    if r.counterexample is None:
        return
    assert r.counterexample["replayed"]
    d = run(chain, EntranceStart(mpq(r.counterexample["y0"]), slope, heading))
    assert d.outcome.value == r.counterexample["outcome"] == r.counterexample["claimed"]


def _check(chain, slope, heading, outcomes, quantifier, *, reference: bool):
    expected = _expected(chain, slope, heading, outcomes, quantifier)
    fast = prove(chain, slope, heading, outcomes, quantifier=quantifier, limits=LIMITS)
    assert fast.verdict is expected, (fast.verdict, fast.reason, chain.as_json(), slope)
    _replays(fast, chain, slope, heading)
    if reference:
        plain = prove(chain, slope, heading, outcomes, quantifier=quantifier, limits=LIMITS,
                      accelerate=False)
        assert plain.verdict is expected, (plain.verdict, plain.reason)
        assert plain.solver["jumps"] == 0
        _replays(plain, chain, slope, heading)
    return fast


@pytest.mark.slow
@pytest.mark.parametrize("case", range(examples(40)))
def test_jumps_agree_with_the_plain_search_and_the_partition(case):
    chain, slope, heading, outcomes, quantifier = _cases(examples(40), 12, 12)[case]
    _check(chain, slope, heading, outcomes, quantifier, reference=True)


@pytest.mark.slow
@pytest.mark.parametrize("case", range(examples(40)))
def test_jumps_agree_with_the_partition_up_to_q_40(case):
    chain, slope, heading, outcomes, quantifier = _cases(examples(40), 13, 40)[case]
    _check(chain, slope, heading, outcomes, quantifier, reference=False)


def test_the_jumps_fire_and_save_checks():
    chain = Chain.build([mpq(2), mpq(2), mpq(2)], ["left", "right"], "end")
    slope = mpq(1, 6)
    fast = _check(chain, slope, "up", ["exit"], "for-all", reference=False)
    plain = prove(chain, slope, "up", ["exit"], quantifier="for-all", limits=LIMITS,
                  accelerate=False)
    assert plain.verdict is fast.verdict
    assert fast.solver["jumps"] > 0
    assert fast.solver["checks"] < plain.solver["checks"]
    assert fast.solver["max_depth"] < plain.solver["max_depth"]


def test_the_script_with_jumps_replays_in_z3():
    chain = Chain.build([mpq(2), mpq(2), mpq(2)], ["left", "right"], "end")
    slope = mpq(1, 6)
    cap = _step_cap(chain, slope)
    search = explore(chain, slope, "up", {RETURNED, CORNER}, cap=cap, limits=LIMITS)
    assert search.jumps > 0
    assert search.complete
    text = "(set-logic QF_LIRA)\n" + "\n".join(search.script)
    out = z3.Z3_eval_smtlib2_string(z3.Context().ref(), text)
    assert "error" not in out, out[:500]
    assert out.split() == search.answers
