"""The linear encoding in ``(y0, u = 1/s)`` (solver.smt.unfolded) and Z3's complete
slope-range search on it (solver.smt.slope_range).

* it is linear: the logic its formulas need is QF_LIRA, for the old encoding QF_NIRA;
* at a single slope (the range ``[s, s]``) the complete search agrees with the fixed-slope
  path exploration of the original encoding, so the scaled coordinates change nothing;
* every witness it returns replays in the engine, inside the range.
"""

from __future__ import annotations

import random

import pytest
import z3
from gmpy2 import mpq

from bench.atlas_vs_z3 import random_chain
from solver.engine import EntranceStart, run
from solver.smt.check import Budgets
from solver.smt.encode import Encoding
from solver.smt.portable import features
from solver.smt.queries import prove
from solver.smt.unfolded import UnfoldedEncoding, fold_bound
from solver.spec import parse_chain
from solver.verdicts import Verdict

LIMITS = Budgets(timeout_ms=20_000, rlimit=100_000_000)
CHAIN = {"lengths": ["5", "3", "4"], "turns": ["right", "left"], "exit": "end"}


def test_the_unfolded_encoding_is_linear_and_the_old_one_is_not():
    chain = parse_chain(CHAIN)
    lin = UnfoldedEncoding(chain, mpq(3, 2), mpq(2), 2)
    assert features(lin.constraints).logic == "QF_LIRA"
    old = Encoding(chain, z3.Real("slope"), 2)
    assert features(old.constraints).logic == "QF_NIRA"


def test_the_fold_bound_covers_every_corridor():
    chain = parse_chain(CHAIN)
    # no corridor is longer than the longest segment (5); the largest relative slope over
    # [1/3, 2] is 3; one fold either side of the start's unit interval, one of slack
    assert fold_bound(chain, mpq(1, 3), mpq(2)) == 5 * 3 + 2


@pytest.mark.slow
def test_at_one_slope_the_search_agrees_with_the_fixed_slope_exploration():
    rng = random.Random(13)
    seen = 0
    for _ in range(6):
        chain = random_chain(rng, 3)
        s = mpq(rng.randint(2, 9), rng.randint(2, 4))
        heading = rng.choice(["up", "down"])
        q = rng.choice(["for-all", "exists"])
        outs = rng.choice([["exit"], ["returned"], ["corner"], ["exit", "corner"]])
        fixed = prove(chain, s, heading, outs, quantifier=q, limits=LIMITS)
        ranged = prove(chain, None, heading, outs, quantifier=q, slope_range=(s, s),
                       method="z3", limits=LIMITS)
        if Verdict.UNKNOWN in (fixed.verdict, ranged.verdict):
            continue
        seen += 1
        assert fixed.verdict is ranged.verdict, (chain.as_json(), s, heading, q, outs)
    assert seen >= 4


def test_a_witness_replays_inside_the_range():
    chain = parse_chain(CHAIN)
    lo, hi = mpq(3, 2), mpq(8, 5)
    r = prove(chain, None, "up", ["corner"], quantifier="exists", slope_range=(lo, hi),
              method="z3", limits=LIMITS)
    assert r.verdict is Verdict.PROVED
    cex = r.counterexample
    assert cex is not None
    assert cex["replayed"]
    y0, s = mpq(cex["y0"]), mpq(cex["slope"])
    assert 0 < y0 < 1
    assert lo <= s <= hi
    assert run(chain, EntranceStart(y0, s, "up")).outcome.value == "corner"
    assert r.solver["encoding"].startswith("QF_LIRA")


def test_a_complete_search_proves_a_for_all_over_a_range():
    chain = parse_chain({"lengths": ["3"], "turns": [], "exit": "end"})
    r = prove(chain, None, "up", ["exit", "corner"], quantifier="for-all",
              slope_range=(mpq(1, 3), mpq(3)), method="z3", limits=LIMITS)
    assert r.verdict is Verdict.PROVED
    assert r.bound["complete"] is True
    assert r.counterexample is None


def test_a_path_still_running_at_the_cap_is_unknown_with_a_replayed_point(monkeypatch):
    import solver.smt.slope_range as slope_range

    monkeypatch.setattr(slope_range, "RANGE_CAP_STEPS", 3)
    chain = parse_chain(CHAIN)
    r = prove(chain, None, "up", ["exit", "returned", "corner"], quantifier="for-all",
              slope_range=(mpq(3, 2), mpq(8, 5)), method="z3", limits=LIMITS)
    assert r.verdict is Verdict.UNKNOWN
    assert r.reason.startswith("unbounded: ")
    assert "after 3 steps (the step budget)" in r.reason
    assert "the engine says" in r.reason
    assert r.bound["complete"] is False
    assert r.scope.startswith("unsettled: ")
