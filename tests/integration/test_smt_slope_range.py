"""Slope-range questions by bounded unrolling: a bound that is too small is ``unknown``.

Regression: the old single query counted a trajectory still running at the bound as
"outside S", so a short bound refuted a true ``exists`` and even the tautology
``for-all exit, returned, corner`` (with a "counterexample" that was really a corner).
"""

from __future__ import annotations

import pytest
from gmpy2 import mpq

from solver.engine import EntranceStart, run
from solver.smt.queries import prove
from solver.spec import parse_chain
from solver.verdicts import Verdict

ALL = ["exit", "returned", "corner"]
SIDE_EXIT = {"lengths": ["3", "3"], "turns": ["left"], "exit": "left"}
STRAIGHT = {"lengths": ["2"], "turns": [], "exit": "end"}


@pytest.mark.parametrize(("outcomes", "quantifier", "steps"),
                         [(["exit"], "exists", 2), (ALL, "for-all", 4)])
def test_a_short_bound_is_unknown_not_refuted(outcomes, quantifier, steps):
    r = prove(parse_chain(SIDE_EXIT), None, "up", outcomes, quantifier=quantifier,
              slope_range=(mpq(1, 3), mpq(3)), steps=steps)
    assert r.verdict is Verdict.UNKNOWN
    assert r.reason.startswith("bound too small")
    assert r.counterexample is None
    assert r.scope.startswith("unsettled: ")


def test_the_tautology_is_proved_when_the_bound_covers_the_range():
    atlas = prove(parse_chain(STRAIGHT), None, "up", ALL, quantifier="for-all",
                  slope_range=(mpq(1, 2), mpq(1)), method="atlas")
    assert atlas.verdict is Verdict.PROVED
    assert "the exact atlas" in atlas.scope
    r = prove(parse_chain(STRAIGHT), None, "up", ALL, quantifier="for-all",
              slope_range=(mpq(1, 2), mpq(1)), method="z3")
    assert r.verdict is Verdict.PROVED
    assert r.bound["complete"] is True
    assert r.scope == ("every y0 in (0, 1) and slope in [1/2, 1], heading up (every feasible "
                       "path of the linear encoding in (y0, 1/s) followed to its end)")
    assert r.as_json()["scope"] == r.scope
    bounded = prove(parse_chain(STRAIGHT), None, "up", ALL, quantifier="for-all",
                    slope_range=(mpq(1, 2), mpq(1)), method="z3", steps=4)
    assert bounded.verdict is Verdict.PROVED
    assert bounded.bound["complete"] is True
    assert bounded.scope == ("every y0 in (0, 1) and slope in [1/2, 1], heading up: complete "
                             "only within the unrolling bound of 4 steps (no trajectory is "
                             "still running at the bound)")


def test_a_refutation_replays_outside_the_claim():
    chain = parse_chain(STRAIGHT)
    r = prove(chain, None, "up", ["exit"], quantifier="for-all",
              slope_range=(mpq(1, 2), mpq(1)), method="z3")
    assert r.verdict is Verdict.REFUTED
    assert r.scope == "one replayed counterexample"
    cex = r.counterexample
    assert cex is not None
    assert cex["replayed"]
    assert cex["outcome"] != "exit"
    d = run(chain, EntranceStart(mpq(cex["y0"]), mpq(cex["slope"]), "up"))
    assert d.outcome.value == cex["outcome"]


def test_no_height_returns_through_a_straight_pipe():
    for method in ("atlas", "z3"):
        r = prove(parse_chain(STRAIGHT), None, "up", ["returned"], quantifier="exists",
                  slope_range=(mpq(1, 2), mpq(1)), method=method)
        assert r.verdict is Verdict.REFUTED, method
    assert "followed to its end" in r.scope
