"""Chain claims (Section 4, Table 2): counterexamples replay, proofs survive a second route.

Second routes: the independent brute-force simulator of :mod:`tests.reference` (no
unfolding, no frames), fresh engine samples at heights and chains the checks did not use,
sympy for the Q(sqrt 2) orbit, and Z3 (:func:`solver.smt.prove`) against the partition.
"""

from __future__ import annotations

import itertools
import random
from fractions import Fraction

import pytest
import sympy
from gmpy2 import mpq

from proofs_check.claims import checkers
from proofs_check.claims.angle_propagation import frame_algebra
from proofs_check.claims.appendix_figures import extent
from proofs_check.claims.exit_guarantees import ABOVE, BELOW
from proofs_check.toolkit.classes import HALVES, INTEGERS, chains, rel_slope, slope
from proofs_check.toolkit.passes import eb_never_misses, first_pass, rem
from proofs_check.toolkit.pieces import pieces
from proofs_check.toolkit.trajectory import crossings, forward_failures, full_path, single_pass
from solver.budgets import Budgets
from solver.decide import decide
from solver.engine import EntranceStart, Outcome, crossing_bound, run
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.numbers.exact import to_text
from solver.smt import prove
from solver.spec import parse_spec
from solver.verdicts import Verdict
from tests.catalogue import RESULTS, claim_params
from tests.reference import Surd, simulate

IDS = ["thm:pi4_chain", "lem:dichotomy", "thm:irrational_chain", "cor:irrational_chain",
       "cor:rational_chain", "thm:single_pass", "thm:composite", "thm:eventual",
       *(f"tab:chain_summary#row{n}" for n in range(1, 6)), "sec:chains/remark",
       "apx:B/remark", "thm:propagation", "def:chain-transition", "rem:structure",
       "obs:angle", "lem:angle_chain"]
SAMPLE_Y0 = (*(mpq(n, 7) for n in range(1, 7)), mpq(2, 9), mpq(5, 11))


@pytest.fixture(scope="module")
def results():
    return RESULTS


def _checks(r):
    return [r.check] + [rd.check for rd in r.readings] + ([r.repair.check] if r.repair else [])


def _trajectories(obj):
    """Every nested dict that is a replayable trajectory: a spec with a y0 start."""
    if isinstance(obj, dict):
        spec = obj.get("spec")
        if isinstance(spec, dict) and "y0" in spec.get("start", {}) and "outcome" in obj:
            yield obj
        for v in obj.values():
            yield from _trajectories(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _trajectories(v)


def _claim_trajectories(results, claim_id):
    for c in _checks(results[claim_id]):
        yield from _trajectories([c.counterexample, c.evidence])


def _frac(x):
    return Fraction(int(x.numerator), int(x.denominator))


def _reference(chain, y0, slope_text, heading="up"):
    """The brute-force simulator on the chain's polygon (rational or sqrt(d) slope)."""
    ring = [tuple(_frac(c) for c in v) for v in chain.polygon]
    entrance, exit_ = (tuple(tuple(_frac(c) for c in p) for p in o) for o in chain.openings)
    expr = sympy.sympify(slope_text, rational=True)
    if expr.is_Rational:
        s = Fraction(int(expr.p), int(expr.q))
    else:
        assert expr.func is sympy.Pow, slope_text
        d = int(expr.args[0])
        assert expr == sympy.sqrt(d), slope_text
        s = Surd(Fraction(0), Fraction(1), d)
    dy = 1 if heading == "up" else -1
    return simulate(ring, entrance, exit_, (Fraction(0), Fraction(y0)), (s, Fraction(dy)))


@pytest.mark.parametrize("claim_id", claim_params(IDS))
def test_every_claim_is_registered_and_has_a_verdict(results, claim_id):
    assert claim_id in checkers()
    for c in _checks(results[claim_id]):
        assert c.verdict in tuple(Verdict)
        assert c.reason


@pytest.mark.parametrize("claim_id", claim_params(IDS))
def test_refuted_checks_carry_counterexamples_that_replay(results, claim_id):
    for c in _checks(results[claim_id]):
        if c.verdict is Verdict.REFUTED:
            assert c.counterexample, (claim_id, c.reason)
        for t in _trajectories([c.counterexample, c.evidence]):
            d = decide(t["spec"])
            assert d.outcome.value == t["outcome"], (claim_id, t["spec"])
            assert d.bounces == t["bounces"]
            assert [to_text(x) for x in d.at] == t["at"]


@pytest.mark.parametrize("claim_id", claim_params(IDS))
def test_counterexamples_agree_with_the_reference_simulator(results, claim_id):
    for t in _claim_trajectories(results, claim_id):
        spec = parse_spec(t["spec"])
        start = t["spec"]["start"]
        want = _reference(spec.chain, Fraction(start["y0"]), start["slope"], start["heading"])
        assert want.outcome == t["outcome"], (claim_id, t["spec"])
        assert want.bounces == t["bounces"], (claim_id, t["spec"])


@pytest.mark.parametrize("claim_id", claim_params(IDS))
def test_refuted_claims_have_repairs(results, claim_id):
    r = results[claim_id]
    if r.verdict is Verdict.REFUTED:
        assert r.repair is not None, claim_id
        assert r.repair.check.verdict is not Verdict.REFUTED, claim_id


def _first_crossings(results, claim_id):
    """The trajectories of the claim whose first crossing is forward through J_1."""
    for t in _claim_trajectories(results, claim_id):
        first = t.get("crossing") or (t.get("crossings") or [None])[0]
        if first and first["d"] == "+" and first["junction"] == 1:
            yield t, first


@pytest.mark.parametrize("claim_id", claim_params(IDS))
def test_reported_crossings_are_the_window_crossings_of_the_reference(results, claim_id):
    """A first-pass crossing of J_1 is the exit point of R_1 alone, opened on the turn side.

    The truncated pipe [L_1] with exit = turns[0] has J_1's window as its exit; up to the
    crossing the two polygons agree, so the reference's exit point is the crossing point.
    """
    for t, first in _first_crossings(results, claim_id):
        chain = parse_spec(t["spec"]).chain
        alone = Chain.build([chain.lengths[0]], [], chain.turns[0])
        want = _reference(alone, Fraction(t["spec"]["start"]["y0"]), t["spec"]["start"]["slope"])
        assert want.outcome == "exit"
        assert [str(c) for c in want.at] == first["point"]


@pytest.mark.slow
def test_the_claims_carry_enough_trajectories_and_crossings(results):
    """The two tests above compare at least 20 trajectories and 2 crossings in all."""
    assert sum(1 for i in IDS for _ in _claim_trajectories(results, i)) >= 20
    assert sum(1 for i in IDS for _ in _first_crossings(results, i)) >= 2


def test_first_pass_formula_agrees_with_the_reference_on_fresh_chains():
    """The corrected crossing map (thm:propagation's repair) on chains outside its class."""
    rng = random.Random(7)
    checked = 0
    while checked < 60:
        k = rng.randint(2, 3)
        lengths = [mpq(rng.randint(4, 14), rng.choice([2, 3])) for _ in range(k)]
        turns = [rng.choice(["left", "right"]) for _ in range(k - 1)]
        try:
            chain = Chain.build(lengths, turns, "end")
        except SelfIntersection:
            continue
        s = mpq(rng.randint(1, 9), rng.randint(1, 5))
        y0 = mpq(rng.randint(1, 12), 13)
        fp = first_pass(chain, y0, s)
        if len(fp.entries) < 2:
            continue
        alone = Chain.build([chain.lengths[0]], [], chain.turns[0])
        want = _reference(alone, Fraction(y0), to_text(s))
        assert want.outcome == "exit"
        x, y = (mpq(c.numerator, c.denominator) for c in want.at)
        w = chain.frames[1].to_local(x, y)[1]
        assert w == fp.entries[1][0]
        got = run(chain, EntranceStart(y0, s))
        assert single_pass(got.outcome.value, got.itinerary, k) == (fp.failed is None)
        checked += 1


def test_pi4_repair_survives_fresh_heights():
    """Integer chains at slope 1: single-pass exit at heights the partition did not pick."""
    for chain in chains((1, 2, 3), INTEGERS)[::2]:
        for y0 in SAMPLE_Y0:
            d = run(chain, EntranceStart(y0, mpq(1)))
            assert single_pass(d.outcome.value, d.itinerary, chain.k), (chain, y0)


def test_guaranteed_segments_are_never_left_backward_at_fresh_heights():
    for text in BELOW + ABOVE:
        s = mpq(sympy.Rational(text).p, sympy.Rational(text).q)
        for chain in chains((1, 2), HALVES)[::3]:
            for y0 in SAMPLE_Y0:
                d = run(chain, EntranceStart(y0, s))
                bad = forward_failures(d.outcome.value, d.itinerary, chain.k,
                                       lambda j, s=s: rel_slope(s, j) <= 1)
                assert all(how == "corner" for _, how in bad), (chain, text, y0)


def test_irrational_runs_agree_with_the_reference_and_never_corner():
    for text in ("sqrt(6)", "sqrt(37)"):
        s = slope(text)
        for chain in chains((1,), (mpq(2), mpq(5, 2), mpq(3))):
            for y0 in SAMPLE_Y0[:4]:
                d = run(chain, EntranceStart(y0, s.value), budget=1000)
                want = _reference(chain, Fraction(y0), text)
                assert d.outcome.value == want.outcome in ("exit", "returned")


def test_decidable_runs_stay_within_the_crossing_bound_at_fresh_heights():
    for chain in chains((2, 3), (mpq(2), mpq(5, 2)))[::2]:
        for text in ("1/2", "3/2", "5/3"):
            s = slope(text)
            for y0 in SAMPLE_Y0:
                d = run(chain, EntranceStart(y0, s.value))
                assert d.outcome in (Outcome.EXIT, Outcome.RETURNED, Outcome.CORNER)
                assert d.crossings <= crossing_bound(chain, s.value, y0.denominator)


def test_unfolding_extent_formula_at_fresh_heights():
    s = slope("1")
    for chain in chains((2,), HALVES, exits=("end",)):
        a, b = chain.lengths
        for y0 in SAMPLE_Y0:
            r = full_path(chain, y0, s.value)
            d, pts = r.decision, list(r.points)
            if d.outcome is not Outcome.EXIT:
                continue
            eps_b = rem(y0 + a - (1 if chain.turns[0] == "right" else 2), mpq(2))
            assert extent(pts) == a + b + 1 - eps_b


def test_composite_counterexample_shares_the_state_and_parts_ways(results):
    assert results["thm:composite"].verdict is Verdict.REFUTED
    cex = results["thm:composite"].check.counterexample
    state = cex["state"]
    seen = []
    for t in (cex["first"], cex["second"]):
        spec = parse_spec(t["spec"])
        r = full_path(spec.chain, mpq(t["spec"]["start"]["y0"]),
                      slope(t["spec"]["start"]["slope"]).value)
        d, cr = r.decision, crossings(r)
        hit = [j for j, x in enumerate(cr)
               if (x.junction, to_text(x.y), "+" if x.forward else "-")
               == (state["junction"], state["y"], state["d"])]
        assert hit
        j = hit[0]
        seen.append(cr[j + 1].state() if j + 1 < len(cr) else ("end", d.outcome.value))
    assert seen[0] != seen[1]


def test_t_orbit_in_q_sqrt2_by_sympy(results):
    """rem:structure's reading 2: the exact orbit, recomputed with sympy."""
    delta = sympy.sqrt(2) - 1

    def t(y):
        z = y + delta
        m = z - 2 * sympy.floor(z / 2)
        return sympy.nsimplify(1 - sympy.Abs(m - 1))

    y = sympy.Rational(9, 10)
    assert sympy.simplify(t(t(y)) - y) == 0
    reading = results["rem:structure"].readings[0].check
    if reading.verdict is Verdict.REFUTED:
        assert reading.counterexample["period"] in (1, 2)


def test_t_dynamics_on_a_rational_grid(results):
    """The Z3 lemma of rem:structure's repair, sampled: T(T(y)) = y or T drifts."""
    assert results["rem:structure"].repair.check.verdict is Verdict.PROVED
    for p, q, n in itertools.product(range(8), (3, 4, 7), range(8)):
        delta, y = Fraction(p, q) % 2, Fraction(n, 7)
        if y > 1:
            continue
        tf = _t(y, delta)
        assert tf in (y + delta, 2 - delta - y, y + delta - 2)
        assert _t(tf, delta) == y or tf in (y + delta, y + delta - 2)


def _t(y, delta):
    z = (y + delta) % 2
    return 1 - abs(z - 1)


def test_z3_agrees_with_the_partition_at_slope_one():
    """Z3's for-all over a half-integer chain (a corner height) and an integer chain."""
    limits = Budgets(timeout_ms=60_000, rlimit=200_000_000)
    for lengths, turns in ((["5/2"], []), (["2", "2"], ["right"])):
        chain = Chain.build([mpq(x) for x in lengths], turns, "end")
        exits_everywhere = all(p.outcome == "exit" for p in pieces(chain, slope("1")))
        r = prove(chain, mpq(1), "up", ["exit"], quantifier="for-all", limits=limits)
        assert r.verdict is not Verdict.UNKNOWN, r.reason
        assert (r.verdict is Verdict.PROVED) == exits_everywhere


def test_eb_lemma_and_frame_algebra_are_proved():
    """Certain mathematics: the End Block never misses at relative slope <= 1 (Lemma 2 of
    the End Block analysis), and turns alternate horizontal and vertical segments."""
    assert eb_never_misses("<=1").verdict is Verdict.PROVED
    assert frame_algebra().verdict is Verdict.PROVED
