"""The two routes of prove --slope-range against each other: the complete atlas and Z3 on
the linear encoding in (y0, 1/s) (its complete path search, or a bounded unrolling).  Where
Z3 is decisive (a replayed witness, or a search or unrolling that covered every trajectory)
and the atlas is complete, the verdicts agree; every refutation and witness of either route
replays in the engine.  (bench/atlas_vs_z3.py runs many more.)"""

from __future__ import annotations

import random

import pytest
from gmpy2 import mpq

from bench.atlas_vs_z3 import compare, random_case
from solver.smt.check import Budgets
from solver.spec import parse_chain

LIMITS = Budgets(timeout_ms=4000, rlimit=50_000_000)
STRAIGHT = {"lengths": ["2"], "turns": [], "exit": "end"}
SIDE = {"lengths": ["3"], "turns": [], "exit": "right"}

FIXED = [(chain, heading, rng, q, s)
         for chain in (STRAIGHT, SIDE) for heading in ("up", "down")
         for rng in (("1/2", "1"), ("1", "3/2"))
         for q, s in (("for-all", ["exit"]), ("exists", ["returned"]),
                      ("for-all", ["exit", "returned", "corner"]), ("exists", ["corner"]))]


def _case(chain, heading, rng, quantifier, outcomes):
    return {"chain": parse_chain(chain), "heading": heading,
            "range": (mpq(rng[0]), mpq(rng[1])), "quantifier": quantifier,
            "outcomes": outcomes}


@pytest.mark.slow
@pytest.mark.parametrize("args", FIXED, ids=lambda a: f"{a[0]['exit']}-{a[1]}-{a[2][0]}-{a[3]}-"
                                                      f"{'+'.join(a[4])}")
def test_the_routes_agree_on_one_segment(args):
    row = compare(_case(*args), LIMITS)
    assert row["atlas_replays"]
    assert row["z3_replays"]
    assert row["atlas"] != "unknown"
    if row["z3_decisive"]:
        assert row["agree"], row


@pytest.mark.slow
def test_the_routes_agree_on_random_chains_up_to_k8():
    rng = random.Random(2026)
    rows = [compare(random_case(rng, 8), LIMITS, 300) for _ in range(4)]
    for row in rows:
        assert row["atlas_replays"], row
        assert row["z3_replays"], row
        if row["z3_decisive"] and row["atlas"] != "unknown":
            assert row["agree"], row
    assert any(row["k"] > 1 for row in rows)


@pytest.mark.slow
def test_z3s_complete_search_decides_k4_chains_and_agrees():
    """The nonlinear unrolling decided 1 of 10 such cases in 20 s each; the linear search
    decides them (no depth chosen), agreeing with the atlas."""
    rng = random.Random(13)
    rows = [compare(random_case(rng, 8, 4), Budgets(timeout_ms=20_000, rlimit=10**9), 400)
            for _ in range(2)]
    for row in rows:
        assert row["k"] >= 4
        assert row["z3_decisive"], row
        assert row["agree"], row
        assert row["atlas_replays"], row
        assert row["z3_replays"], row


K4_CASE = ({"lengths": ["2", "4", "2", "5/2"], "turns": ["left", "right", "right"],
            "exit": "end"}, "down", ("3", "37/12"), "exists", ["corner"])


@pytest.mark.slow
def test_with_the_atlas_depth_z3_decides_a_k4_chain_and_agrees():
    """Given the depth the atlas suggests (Z3 checks that no trajectory runs past it), one
    linear unrolling finds the witness, and the routes agree."""
    case = _case(*K4_CASE)
    row = compare(case, Budgets(timeout_ms=30_000, rlimit=500_000_000), 400, "atlas")
    assert row["z3_decisive"], row
    assert row["agree"], row
    assert row["atlas_replays"]
    assert row["z3_replays"]


LEFT_LEFT = {"lengths": ["3", "2", "5", "4"], "turns": ["left", "left", "left"],
             "exit": "end"}


@pytest.mark.slow
def test_near_an_accumulation_both_routes_say_unknown_and_decide_the_same_slopes(monkeypatch):
    """[3, 2, 5, 4] accumulates cells at (y0, s) = (0, 2/3) (tests/unit/
    test_atlas_accumulation.py).  With a small step budget Z3's search stops with paths
    still running near 2/3 and every other path ended: ``unknown``, reason ``unbounded``,
    and the slopes it decided.  The atlas route is ``unknown`` too (its cell budget), and
    on Z3's largest decided subrange it proves the claim completely."""
    import solver.smt.slope_range as slope_range
    from solver.atlas.prove import prove_over_range
    from solver.smt.queries import prove

    monkeypatch.setattr(slope_range, "RANGE_CAP_STEPS", 20)
    chain = parse_chain(LEFT_LEFT)
    every = ["exit", "returned", "corner"]
    rng = (mpq(2, 3), mpq(1))
    z = prove(chain, None, "up", every, quantifier="for-all", slope_range=rng, method="z3",
              limits=Budgets(timeout_ms=120_000, rlimit=50_000_000))
    assert z.verdict.value == "unknown"
    assert z.reason.startswith("unbounded: "), z.reason
    assert "the engine says" in z.reason                 # a point of an open path, replayed
    lo, hi = mpq(z.bound["largest_decided"]["from"]), mpq(z.bound["largest_decided"]["to"])
    assert mpq(2, 3) < lo < hi == 1
    assert all(mpq(a) <= mpq(2, 3) + mpq(1, 10) for a, _ in z.bound["open_slopes"][:1])
    at = prove_over_range(chain, "up", every, quantifier="for-all", slope_range=rng, cells=60)
    assert at.verdict.value == "unknown"
    assert at.bound["largest_decided"] is not None
    inner = prove_over_range(chain, "up", every, quantifier="for-all",
                             slope_range=((lo + hi) / 2, hi), cells=400)
    assert inner.verdict.value == "proved"
    assert inner.bound["certificate"]["accepted"]
