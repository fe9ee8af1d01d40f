"""The rectangle claims (proofs_check.rect_claims) and the definitions
(proofs_check.definition_claims): every check gives a verdict, every counterexample replays
in the engine (and in the brute-force reference), and where an independent route exists it
agrees with the verdict."""

from __future__ import annotations

import math
import random
from fractions import Fraction
from typing import Any

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from proofs_check.toolkit.rectangle import Rect, bounced, unfolded
from proofs_check.toolkit.trajectory import crossings, path
from proofs_check.verdicts import ClaimResult
from solver.budgets import Budgets
from solver.decide import decide
from solver.engine import Outcome
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from solver.smt import prove
from solver.spec import parse_spec
from solver.verdicts import Verdict
from tests.budget import examples
from tests.catalogue import RESULTS
from tests.reference import simulate

RECT_IDS = ["lem:periodic", "sec:rect/remark", "rmk:aperiodic_dense", "lemma:shallow",
            "rmk:special_case"]
DEF_IDS = ["def:symmetric_bounce", "sec:terminology/definition-endblock",
           "sec:terminology/definition-epsB", "sec:terminology/definition-epsT", "def:chain",
           "def:transition", "def:single_pass", "def:return", "def:global_state",
           "sec:circular/theorem"]
IDS = RECT_IDS + DEF_IDS


@pytest.fixture(scope="module")
def results() -> dict[str, ClaimResult]:
    return RESULTS


def _checks(r: ClaimResult) -> list[tuple[str, Any]]:
    out = [("main", r.check)]
    out += [(f"reading {rd.reading}", rd.check) for rd in r.readings]
    if r.repair:
        out.append(("repair", r.repair.check))
    return out


def _specs(obj: Any) -> list[dict[str, Any]]:
    """Every replayable record (a canonical spec with its reported outcome), nested anywhere."""
    found = []
    if isinstance(obj, dict):
        spec = obj.get("spec")
        if isinstance(spec, dict) and "chain" in spec and "start" in spec and "outcome" in obj:
            found.append(obj)
        for v in obj.values():
            found += _specs(v)
    elif isinstance(obj, list):
        for v in obj:
            found += _specs(v)
    return found


@pytest.mark.parametrize("cid", IDS)
def test_every_check_gives_a_verdict(results, cid):
    r = results[cid]
    for where, check in _checks(r):
        assert isinstance(check.verdict, Verdict), where
        assert check.method, where
        assert check.reason, where
        if check.verdict is Verdict.REFUTED:
            assert check.counterexample, f"{cid} {where}: refuted without a counterexample"
    if r.verdict is not Verdict.PROVED and r.kind != "definition":
        assert r.repair is not None or r.verdict is Verdict.UNKNOWN


@pytest.mark.parametrize("cid", IDS)
def test_counterexamples_replay(results, cid):
    """Decide every reported spec again; outcome, bounces and end point must match."""
    for record in _specs(results[cid].as_json()):
        d = decide(record["spec"])
        assert d.outcome.value == record["outcome"], record["spec"]
        if "bounces" in record:
            assert d.bounces == record["bounces"], record["spec"]


def _ref(x: Any) -> Fraction:
    q = mpq(x)
    return Fraction(int(q.numerator), int(q.denominator))


def _check_with_joints_reference(record: dict[str, Any]) -> None:
    """A spec with circular joints: the joints' ball reference (tests/joints_reference.py)."""
    from solver.query import parse_query
    from tests.joints_reference import simulate as simulate_joints

    spec = parse_query(record["spec"], kind="decide").spec
    start = spec.start
    radii = [None if r is None else _ref(r) for r in spec.joints.radii]
    want = simulate_joints(spec.chain, radii, _ref(start.y0), _ref(start.slope), start.heading)
    assert want[0] == record["outcome"], record["spec"]
    if "bounces" in record:
        assert want[1] == record["bounces"], record["spec"]


@pytest.mark.parametrize("cid", IDS)
def test_counterexamples_agree_with_the_reference(results, cid):
    """The brute-force reference simulator (tests/reference.py) on every rational spec."""
    for record in _specs(results[cid].as_json()):
        if record["spec"]["chain"].get("joints"):
            _check_with_joints_reference(record)
            continue
        spec = parse_spec(record["spec"])
        start = spec.start
        if spec.field is not None or not hasattr(start, "y0"):
            continue
        chain = spec.chain
        ring = [tuple(_ref(c) for c in v) for v in chain.polygon]
        entrance, exit_ = (tuple(tuple(_ref(c) for c in p) for p in o) for o in chain.openings)
        dy = 1 if start.heading == "up" else -1
        want = simulate(ring, entrance, exit_, (Fraction(0), _ref(start.y0)),
                        (_ref(start.slope), dy))
        assert want.outcome == record["outcome"], record["spec"]
        if "bounces" in record:
            assert want.bounces == record["bounces"], record["spec"]


# -- closed rectangle: the two routes, and the period statements -------------------------------

fracs = st.fractions(Fraction(1, 3), 5, max_denominator=7)


@settings(max_examples=examples(150))
@given(L=fracs.filter(lambda x: x >= 1), s=fracs, y0=st.fractions(0, 1, max_denominator=9)
       .filter(lambda y: 0 < y < 1))
def test_closed_rectangle_routes_and_periods(L, s, y0):
    """Unfolding and bounce-by-bounce agree; a corner-free ray has least period exactly
    denominator(s/L), as position-and-direction and as position alone (the remark's repair)."""
    r = Rect(mpq(L), mpq(1), mpq(y0), mpq(s))
    b = int((mpq(s) / mpq(L)).denominator)
    n = 2 * b + 4
    a, corner_a = unfolded(r, n)
    c, corner_c = bounced(r, n)
    assert a == c
    assert corner_a == corner_c
    if corner_a is None:
        xs = [x for x, _ in a]
        least = min(p for p in range(1, b + 1) if all(a[i] == a[i + p] for i in range(n - p)))
        least_x = min(p for p in range(1, b + 1) if all(xs[i] == xs[i + p] for i in range(n - p)))
        assert least == least_x == b


def test_irrational_rectangle_routes_agree():
    s, field = from_sympy(sympy.sqrt(3))
    r = Rect(as_number(mpq(5, 2), field), as_number(1, field), as_number(mpq(1, 3), field), s)
    a, ca = unfolded(r, 60)
    c, cc = bounced(r, 60)
    assert a == c
    assert ca is None
    assert cc is None
    assert len(set(a)) == 60          # no state repeats: the rotation is irrational


def test_periodic_readings_are_consistent(results):
    r = results["lem:periodic"]
    queries = r.check.evidence["z3"]
    assert (r.verdict is Verdict.PROVED) == all(q["status"] == "unsat" for q in queries)
    for q in queries:
        assert "(set-logic QF_LIRA)" in q["smtlib"]
    literal = r.readings[0].check.counterexample
    # the separating example really separates: periodic contacts, irrational cot criterion
    assert literal["contacts_periodic"] != literal["cot_criterion_rational"]


# -- the single pipe at shallow slopes and at slope 1 ------------------------------------------

def _eps_b(length, y0, s):
    a, m = length - 1 + y0 * s, 2 * s
    return a - m * math.floor(a / m)


def test_shallow_repair_by_sampling():
    """Outside the repair's finite class: s = p/q <= 1 with q <= 6, heights j/60."""
    for length in (Fraction(2), Fraction(9, 4), Fraction(3), Fraction(13, 3)):
        for s in {Fraction(p, q) for q in range(1, 7) for p in range(1, q + 1)}:
            chain = Chain.build([mpq(length)], [], "right")
            for j in range(1, 60):
                y0 = Fraction(j, 60)
                spec = {"chain": chain.as_json(),
                        "start": {"y0": f"{y0.numerator}/{y0.denominator}",
                                  "slope": f"{s.numerator}/{s.denominator}"}}
                d = decide(spec)
                e = _eps_b(length, y0, s)
                if e == 0:
                    assert d.outcome is Outcome.CORNER
                    assert d.at == (length - 1, 0)
                elif e == 2 * s - 1:
                    assert d.outcome is Outcome.CORNER
                    assert d.at == (length, 0)
                else:
                    assert d.outcome is Outcome.EXIT, spec


def test_special_case_repair_by_sampling():
    """Integer chains beyond the class (k <= 5, lengths 1..6): slope 1 always exits."""
    rng = random.Random(7)
    done = 0
    while done < 60:
        k = rng.randint(1, 5)
        lengths = [mpq(rng.randint(1, 6)) for _ in range(k)]
        try:
            chain = Chain.build(lengths, [rng.choice(["left", "right"]) for _ in range(k - 1)],
                                rng.choice(["end", "left", "right"]))
        except SelfIntersection:
            continue
        done += 1
        for j in range(1, 37, 5):
            for heading in ("up", "down"):
                spec = {"chain": chain.as_json(),
                        "start": {"y0": f"{j}/37", "slope": "1", "heading": heading}}
                assert decide(spec).outcome is Outcome.EXIT, spec


@pytest.mark.slow
def test_special_case_z3_agrees_with_the_partition(results):
    """Z3 over the counterexample's chain refutes 'every y0 exits'; on [3] it proves it."""
    cex = results["rmk:special_case"].check.counterexample
    limits = Budgets(timeout_ms=60_000, rlimit=200_000_000)
    lengths = [mpq(x) for x in cex["spec"]["chain"]["lengths"]]
    bad = prove(Chain.build(lengths, [], "right"), mpq(1), "up", ["exit"],
                quantifier="for-all", limits=limits)
    assert bad.verdict is Verdict.REFUTED
    good = prove(Chain.build([mpq(3)], [], "right"), mpq(1), "up", ["exit"],
                 quantifier="for-all", limits=limits)
    assert good.verdict is Verdict.PROVED


def test_aperiodic_witness_by_sampling(results):
    """The pipe reported as 'no y0 exits' returns at every sampled height."""
    w = results["rmk:aperiodic_dense"].check.evidence["all_y0_fail"]
    for j in range(1, 64):
        spec = {"chain": {"lengths": w["lengths"], "turns": [], "exit": "right"},
                "start": {"y0": f"{j}/64", "slope": w["slope"]}}
        assert decide(spec).outcome is not Outcome.EXIT


# -- eps_B / eps_T, definitions ----------------------------------------------------------------

@settings(max_examples=examples(80))
@given(L=st.fractions(2, 7, max_denominator=4), s=st.fractions(Fraction(1, 4), 6,
       max_denominator=5), y0=st.fractions(0, 1, max_denominator=8).filter(lambda y: 0 < y < 1))
def test_eps_b_is_the_distance_to_the_last_bottom_contact(L, s, y0):
    run = path(Chain.build([mpq(L)], [], "right"), mpq(y0), mpq(s))
    assert run is not None
    l0 = mpq(L) - 1
    last = -mpq(y0) * mpq(s)
    for x, y in run.points[1:]:
        if x > l0:
            break
        if y == 0:
            last = x
    e = _eps_b(Fraction(L), Fraction(y0), Fraction(s))
    assert _ref(l0 - last) == e


def test_global_state_pair_shares_the_state(results):
    cex = results["def:global_state"].check.counterexample
    states = []
    for spec in (cex["spec"], cex["partner"]["spec"]):
        chain = parse_spec(spec).chain
        run = path(chain, mpq(spec["start"]["y0"]), mpq(spec["start"]["slope"]))
        states.append({(c.junction, c.y, c.forward, c.heading) for c in crossings(run)})
    j, y = cex["junction"], mpq(cex["y"])
    a = {h for (i, yy, f, h) in states[0] if (i, yy, f) == (j, y, True)}
    b = {h for (i, yy, f, h) in states[1] if (i, yy, f) == (j, y, True)}
    assert a
    assert b
    assert a != b
    assert cex["outcome"] != cex["partner"]["outcome"]


@settings(max_examples=examples(40))
@given(seed=st.integers(0, 10_000))
def test_single_pass_formulations_agree(seed):
    rng = random.Random(seed)
    k = rng.randint(1, 4)
    try:
        chain = Chain.build([mpq(rng.randint(2, 5), rng.choice([1, 2])) for _ in range(k)],
                            [rng.choice(["left", "right"]) for _ in range(k - 1)], "end")
    except SelfIntersection:
        return
    run = path(chain, mpq(rng.randint(1, 11), 12), mpq(rng.randint(1, 6), rng.randint(1, 3)))
    assert run is not None
    geometric = run.outcome == "exit" and [(c.junction, c.forward) for c in crossings(run)] \
        == [(i, True) for i in range(1, k)]
    assert geometric == (run.outcome == "exit" and run.crossings == k - 1)


def test_circular_is_outside_the_model(results):
    """Circular joints are in the model (docs/joints.md): the theorem's 'definitely exit'
    is refuted by a replayed corner at the exit face's end; the Z3 lemma is the repair."""
    r = results["sec:circular/theorem"]
    assert r.verdict is Verdict.REFUTED
    assert r.check.counterexample["outcome"] == "corner"
    for q in r.repair.check.evidence["z3"]:
        assert q["status"] == "unsat" or r.repair.check.verdict is not Verdict.PROVED


def test_total_time_is_small(results):
    assert sum(results[cid].seconds for cid in IDS) < 60
