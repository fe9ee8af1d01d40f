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


def _check(chain, slope, heading, outcomes, quantifier):
    expected = _expected(chain, slope, heading, outcomes, quantifier)
    fast = prove(chain, slope, heading, outcomes, quantifier=quantifier, limits=LIMITS)
    assert fast.verdict is expected, (fast.verdict, fast.reason, chain.as_json(), slope)
    _replays(fast, chain, slope, heading)
    return fast


REFERENCE = _cases(examples(16), 12, 8)
WIDE = _cases(examples(30), 13, 40)


@pytest.mark.slow
def test_jumps_agree_with_the_plain_search_and_the_partition():
    """The plain search is slow (its checks slow down with the depth), so it gets 30 s a
    query; most queries it decides, and every one it decides agrees."""
    decided = 0
    for chain, slope, heading, outcomes, quantifier in REFERENCE:
        fast = _check(chain, slope, heading, outcomes, quantifier)
        plain = prove(chain, slope, heading, outcomes, quantifier=quantifier,
                      limits=Budgets(timeout_ms=30_000, rlimit=2_000_000_000),
                      accelerate=False)
        assert plain.solver["jumps"] == 0
        if plain.verdict is Verdict.UNKNOWN:
            assert "timeout" in plain.reason, plain.reason
            continue
        decided += 1
        assert plain.verdict is fast.verdict, (plain.reason, chain.as_json(), slope)
        _replays(plain, chain, slope, heading)
    assert decided >= len(REFERENCE) * 2 // 3


@pytest.mark.slow
@pytest.mark.parametrize("case", range(len(WIDE)))
def test_jumps_agree_with_the_partition_up_to_q_40(case):
    _check(*WIDE[case])


STAIRS = Chain.build([mpq(2), mpq(2), mpq(2)], ["left", "right"], "end")


@pytest.mark.slow
def test_the_jumps_fire_and_save_checks():
    slope = mpq(1, 20)
    fast = _check(STAIRS, slope, "up", ["exit"], "for-all")
    plain = prove(STAIRS, slope, "up", ["exit"], quantifier="for-all", limits=LIMITS,
                  accelerate=False)
    assert plain.verdict is fast.verdict is Verdict.PROVED
    assert fast.solver["jumps"] > 0
    assert fast.solver["checks"] < plain.solver["checks"]
    assert fast.solver["max_depth"] < plain.solver["max_depth"]


@pytest.mark.slow
def test_the_depth_does_not_grow_with_q():
    """At 1/100 and 1/1000 the same steps and jumps: the jumps stand for the repetitions."""
    runs = [prove(STAIRS, mpq(1, q), "up", ["exit"], quantifier="for-all", limits=LIMITS)
            for q in (100, 1000)]
    assert all(r.verdict is Verdict.PROVED for r in runs)
    assert runs[0].solver["jumps"] == runs[1].solver["jumps"] > 0
    assert runs[0].solver["max_depth"] == runs[1].solver["max_depth"]
    # the engine crosses ~1.67 q junctions, each at least one step of the plain search
    crossings = run(STAIRS, EntranceStart(mpq(1, 2), mpq(1, 1000), "up")).crossings
    assert runs[1].solver["max_depth"] < crossings / 10


def test_the_script_with_jumps_replays_in_z3():
    slope = mpq(1, 20)
    cap = _step_cap(STAIRS, slope)
    search = explore(STAIRS, slope, "up", {RETURNED, CORNER}, cap=cap, limits=LIMITS)
    assert search.jumps > 0
    assert search.complete
    text = "(set-logic QF_LIRA)\n" + "\n".join(search.script)
    ctx = z3.Context()   # kept alive while Z3 reads the script
    out = z3.Z3_eval_smtlib2_string(ctx.ref(), text)
    assert "error" not in out, out[:500]
    assert out.split() == search.answers
