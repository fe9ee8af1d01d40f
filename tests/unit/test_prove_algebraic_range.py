"""``prove --slope-range A:B`` with ends ``a + b*sqrt(d)``: both routes, exact ends.

Z3's search runs on a rational outer range (:mod:`solver.smt.range_ends`); a deciding path
counts only where it meets ``[A, B]``, at a rational point strictly inside it.  The tests
widen the outer range on purpose (two binary digits: ``[1, 3/2]`` for ``[1, ~1.33]``) so
that refutations in the sliver outside the range are there to be wrongly taken; the
witness grid is off, so the search itself must find or discard them.
"""

from __future__ import annotations

import random

import pytest
import z3
from gmpy2 import mpq

import solver.smt.range_ends as range_ends
import solver.smt.slope_range as slope_range
from bench.atlas_vs_z3 import OUTCOME_SETS, random_chain
from solver.engine import EntranceStart, run
from solver.numbers import as_rational
from solver.query import parse_query
from solver.smt.check import Budgets
from solver.smt.queries import prove
from solver.smt.range_ends import RangeEnds
from solver.spec import parse_chain
from tests.budget import examples

LIMITS = Budgets(timeout_ms=4000, rlimit=50_000_000)
DECIDES = Budgets(timeout_ms=60_000, rlimit=LIMITS.rlimit)
"""For the explicit cases that must be decided (about 1 s of CPU): the timeout is of wall
time, and on a loaded machine 4 s left the search on the sliver unknown (a load of 9 on
the 2 cores, nice 10); Z3's rlimit, which counts work, is the same."""
# exit is guaranteed for every height on [1, 4/3] going up, not just above 4/3
CHAIN = parse_chain({"lengths": ["3", "2"], "turns": ["left"], "exit": "end"})
BELOW = "403/300 - sqrt(2)/100"     # 1.329..., just below 4/3


def _ends(lo: str, hi: str) -> RangeEnds:
    q = parse_query({"spec": {"chain": CHAIN.as_json(), "start": {"heading": "up"}},
                     "quantifier": "exists", "outcomes": ["exit"], "slope_range": [lo, hi]},
                    kind="prove")
    return RangeEnds(*q.slope_range)


@pytest.fixture
def wide(monkeypatch):
    """The outer range rounded to 2 binary digits, and no witness grid."""
    monkeypatch.setattr(range_ends, "FIRST_DIGITS", 2)
    monkeypatch.setattr(slope_range, "WITNESS_GRID", 0)


def test_the_rational_roundings_hold_and_sit_inside_the_algebraic_ends():
    ends = _ends("sqrt(2) - 2/5", BELOW)
    for digits in (2, 8, 20, 60):
        (a, b), inner = ends.outer(digits), ends.inner(digits)
        assert a < ends.lo
        assert ends.hi < b
        if inner is not None:
            assert ends.lo < inner[0] < inner[1] < ends.hi
            assert inner[0] - a == b - inner[1] == mpq(1, 2 ** digits)
    rational = _ends("1", "3/2")
    assert rational.rational
    assert rational.outer() == rational.inner() == (1, mpq(3, 2))


def _check(base):
    def check(extra):
        s = z3.Solver()
        s.add(*base, *extra)
        r = s.check()
        return s.model() if r == z3.sat else None
    return check


def test_a_region_is_placed_inside_the_range_or_found_outside_it():
    ends = _ends("1", "sqrt(2)")            # u in [1/sqrt(2), 1], 1/sqrt(2) = 0.7071...
    u, y0 = z3.Real("u"), z3.Real("y0")
    box = [y0 > 0, y0 < 1, u >= z3.RealVal("1/2"), u <= 1]
    outside = [*box, u < z3.RealVal("7071/10000")]        # slopes above sqrt(2) only
    assert ends.place(outside, u, _check(outside)) == "outside"
    across = [*box, u <= z3.RealVal("70711/100000"), y0 == 1 - u]   # a segment across it
    model = ends.place(across, u, _check(across))
    assert isinstance(model, z3.ModelRef)
    s = 1 / mpq(model.eval(u).as_fraction())
    assert ends.lo < s < ends.hi            # strictly inside: rational, s > 1.41421...
    on_line = [*box, u == z3.RealVal("3/4")]               # a level u = 3/4 inside
    model = ends.place(on_line, u, _check(on_line))
    assert mpq(model.eval(u).as_fraction()) == mpq(3, 4)


@pytest.mark.parametrize("method", [pytest.param("z3", marks=pytest.mark.slow), "atlas"])
def test_a_proof_stands_though_the_outer_range_holds_counterexamples(wide, method):
    ends = _ends("1", BELOW)
    assert ends.outer()[1] == mpq(3, 2)     # the sliver (1.329.., 3/2] returns
    kw = {"slope_range": (ends.lo, ends.hi), "method": method, "limits": DECIDES}
    r = prove(CHAIN, None, "up", ["exit", "corner"], quantifier="for-all", **kw)
    assert r.verdict.value == "proved", r.reason
    if method == "z3":
        assert r.bound["searched"]["slopes"] == ["1", "3/2"]
    else:
        assert r.bound["certificate"]["accepted"]
        assert "403/300 - sqrt(2)/100]" in r.bound["certificate"]["reason"]   # the true end
    r = prove(CHAIN, None, "up", ["returned"], quantifier="exists", **kw)
    assert r.verdict.value == "refuted", r.reason
    # on the sliver itself the claim fails: the search did meet such paths
    outer = prove(CHAIN, None, "up", ["exit", "corner"], quantifier="for-all",
                  slope_range=(mpq(4, 3), mpq(3, 2)), method="z3", limits=DECIDES)
    assert outer.verdict.value == "refuted"


@pytest.mark.parametrize("method", ["z3", "atlas"])
def test_a_refutation_replays_at_a_rational_slope_strictly_inside(wide, method):
    ends = _ends("1", "sqrt(2)")
    r = prove(CHAIN, None, "up", ["exit", "corner"], quantifier="for-all",
              slope_range=(ends.lo, ends.hi), method=method, limits=DECIDES)
    assert r.verdict.value == "refuted"
    s, y0 = mpq(r.counterexample["slope"]), mpq(r.counterexample["y0"])
    assert mpq(4, 3) < s < ends.hi
    assert 0 < y0 < 1
    assert run(CHAIN, EntranceStart(y0, s, "up")).outcome.value == "returned"


def _random_range(rng: random.Random) -> tuple[str, str]:
    """``a +- sqrt(d)/q`` (within 0.45 of ``a``) and a second end: ``a + 1/2``, ``a - 1/2``
    or the first plus a small rational."""
    a, d, q = mpq(rng.randint(4, 12), 4), rng.choice([2, 3, 5, 7]), rng.randint(6, 12)
    end = f"{a} {rng.choice('+-')} sqrt({d})/{q}"
    return rng.choice([(end, str(a + mpq(1, 2))), (str(a - mpq(1, 2)), end),
                       (end, f"{end} + 1/{rng.randint(4, 8)}")])


@pytest.mark.slow
def test_the_routes_agree_on_random_chains_with_algebraic_ends(wide):
    """Both routes, every decided pair agreeing; every point rational (a cell's or Z3's)
    unless the atlas's element lies on an algebraic side, and inside the range exactly."""
    rng = random.Random(813)
    decided = 0
    for _ in range(examples(40) // 4):
        chain, heading = random_chain(rng, 2), rng.choice(["up", "down"])
        lo, hi = _random_range(rng)
        ends = _ends(lo, hi)
        quantifier, outcomes = rng.choice(["for-all", "exists"]), rng.choice(OUTCOME_SETS)
        answers = {}
        for method in ("z3", "atlas"):
            r = prove(chain, None, heading, list(outcomes), quantifier=quantifier,
                      slope_range=(ends.lo, ends.hi), method=method, limits=LIMITS,
                      cells=300)
            answers[method] = r.verdict.value
            if r.counterexample is not None:
                cex = r.counterexample
                y0, s = (as_rational(x) for x in (mpq(cex["y0"]), mpq(cex["slope"])))
                assert ends.contains(s), (method, cex, lo, hi)
                d = run(chain, EntranceStart(y0, s, heading))
                assert (d.outcome.value in outcomes) == (quantifier == "exists")
        if "unknown" not in answers.values():
            decided += 1
            assert answers["z3"] == answers["atlas"], (chain.as_json(), heading, lo, hi,
                                                         quantifier, outcomes)
    assert decided >= len(range(examples(40) // 4)) // 2


@pytest.mark.processes  # the service's worker pools
def test_http_takes_algebraic_ends_and_names_a_cubic_one(tmp_path):
    from fastapi.testclient import TestClient

    from service.app import create_app
    from service.config import Settings

    body = {"spec": {"chain": CHAIN.as_json(), "start": {"heading": "up"}},
            "quantifier": "for-all", "outcomes": ["exit", "corner"]}
    # its own store (not ./data) and a clock that a loaded machine does not run out of
    settings = Settings(data_dir=tmp_path, workers=1, decide_workers=1, sync_wall_s=120.0)
    with TestClient(create_app(settings)) as client:
        r = client.post("/v1/prove", json={**body, "slope_range": ["1", BELOW]})
        assert r.status_code == 200
        assert r.json()["verdict"] == "proved"
        r = client.post("/v1/prove", json={**body, "slope_range": ["1", "cbrt(2)"]})
        assert r.status_code == 422
        assert r.json()["error"]["field"] == "slope_range[1]"
