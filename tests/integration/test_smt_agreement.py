"""Z3 against the partition and the engine: both kinds of answer can be read off a partition."""

from __future__ import annotations

import random

import pytest
from gmpy2 import mpq

from solver.budgets import Budgets
from solver.engine import EntranceStart, FreeStart, Outcome, run
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.partition import partition
from solver.smt import entrance_never_trapped, find_orbits, prove
from solver.verdicts import Verdict

LIMITS = Budgets(timeout_ms=60_000, rlimit=200_000_000)


def _random_chains(n, seed):
    rng = random.Random(seed)
    out = []
    while len(out) < n:
        k = rng.randint(1, 5)
        lengths = [mpq(rng.randint(2, 12), rng.choice([1, 2, 3])) for _ in range(k)]
        lengths = [max(x, mpq(1)) for x in lengths]
        turns = [rng.choice(["left", "right"]) for _ in range(k - 1)]
        try:
            chain = Chain.build(lengths, turns, rng.choice(["end", "left", "right"]))
        except SelfIntersection:
            continue
        slope = mpq(rng.randint(1, 7), rng.randint(1, 5))
        out.append((chain, slope, rng.choice(["up", "down"]),
                    rng.choice([["exit"], ["returned"], ["exit", "corner"]])))
    return out


@pytest.mark.slow
@pytest.mark.parametrize(("chain", "slope", "heading", "outcomes"), _random_chains(30, 5))
def test_z3_agrees_with_partition(chain, slope, heading, outcomes):
    p = partition(chain, slope, heading)
    wanted = {Outcome(o) for o in outcomes}
    seen = {iv.outcome for iv in p.intervals} | {pt.decision.outcome for pt in p.points}
    for quantifier, expected in (("for-all", seen <= wanted), ("exists", bool(seen & wanted))):
        r = prove(chain, slope, heading, outcomes, quantifier=quantifier, limits=LIMITS)
        assert r.verdict is not Verdict.UNKNOWN, r.reason
        holds = r.verdict is Verdict.PROVED
        assert holds == expected, (quantifier, r.verdict, r.counterexample)
        if r.counterexample is not None:
            assert r.counterexample["replayed"]
            assert r.bound["complete"]


def test_single_pipe_corner_counterexample_replays():
    chain = Chain.build([mpq(5)], [], "right")
    r = prove(chain, mpq(5, 2), "up", ["exit"], quantifier="for-all", limits=LIMITS)
    assert r.verdict is Verdict.REFUTED
    cex = r.counterexample
    d = run(chain, EntranceStart(mpq(cex["y0"]), mpq(5, 2), "up"))
    assert d.outcome.value == cex["outcome"] != "exit"
    assert "(set-logic QF_LIRA)" in r.smtlib
    assert r.solver["timeout_ms"] == LIMITS.timeout_ms
    assert r.solver["rlimit"] == LIMITS.rlimit


def test_pi_over_4_single_pipe_is_proved():
    chain = Chain.build([mpq(5)], [], "right")
    r = prove(chain, mpq(1), "up", ["exit"], quantifier="for-all", limits=LIMITS)
    assert r.verdict is Verdict.PROVED


@pytest.mark.slow
def test_orbit_found_replays_and_matches_an_engine_orbit():
    chain = Chain.build([mpq(1), mpq(3), mpq(1)], ["right", "left"], "right")
    # an engine-found trapped orbit exists here with period 4
    d = run(chain, FreeStart((mpq(5, 4), mpq(-21, 8)), (mpq(2), mpq(1))))
    assert d.outcome is Outcome.TRAPPED
    assert d.period == 4
    r = find_orbits(chain, mpq(2), 4, limits=LIMITS)
    assert r.verdict is Verdict.REFUTED  # "no trapped orbit of period <= 4" is false
    assert r.as_json()["orbit"] == r.counterexample
    assert r.scope == "one replayed orbit"
    spec = r.counterexample["spec"]["start"]
    again = run(chain, FreeStart(tuple(mpq(c) for c in spec["point"]),
                                 tuple(mpq(c) for c in spec["velocity"])))
    assert again.outcome is Outcome.TRAPPED


def test_no_orbit_of_small_period_in_a_single_pipe():
    chain = Chain.build([mpq(5)], [], "right")
    r = find_orbits(chain, mpq(1), 4, limits=LIMITS)
    assert r.verdict is Verdict.PROVED  # "no trapped orbit of period <= 4" holds
    assert "orbit" not in r.as_json()
    assert r.scope == "every orbit of a single segment"


@pytest.mark.slow
def test_entrance_is_never_trapped():
    chain = Chain.build([mpq(5), mpq(3), mpq(4)], ["left", "right"], "end")
    r = entrance_never_trapped(chain, mpq(2, 7), "up", 10, limits=LIMITS)
    assert r.verdict is Verdict.PROVED


def _engine_orbits(seed, n):
    """Trapped free starts found by the engine on small integer chains: (chain, slope, period)."""
    rng = random.Random(seed)
    out = []
    while len(out) < n:
        k = rng.randint(2, 4)
        try:
            chain = Chain.build([mpq(rng.randint(1, 4)) for _ in range(k)],
                                [rng.choice(["left", "right"]) for _ in range(k - 1)],
                                rng.choice(["end", "left", "right"]))
        except SelfIntersection:
            continue
        i = rng.randrange(k)
        u = mpq(rng.randint(1, 7), 8) * chain.lengths[i]
        w = mpq(rng.randint(1, 7), 8)
        s = mpq(rng.choice([1, 2]), rng.choice([1, 2]))
        v = (rng.choice([-1, 1]) * s, mpq(rng.choice([-1, 1])))
        d = run(chain, FreeStart(chain.frames[i].to_global(u, w), v))
        if d.outcome is Outcome.TRAPPED and d.period <= 8:
            out.append((chain, s, d.period))
    return out


@pytest.mark.slow
@pytest.mark.parametrize(("chain", "slope", "period"), _engine_orbits(11, 6))
def test_z3_finds_an_orbit_wherever_the_engine_found_one(chain, slope, period):
    r = find_orbits(chain, slope, period, limits=LIMITS)
    assert r.verdict is Verdict.REFUTED, r.reason
    start = r.counterexample["spec"]["start"]
    d = run(chain, FreeStart(tuple(mpq(c) for c in start["point"]),
                             tuple(mpq(c) for c in start["velocity"])))
    assert d.outcome is Outcome.TRAPPED
    assert d.period <= period
