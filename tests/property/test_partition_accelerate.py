"""The partition on the accelerated engine (solver/symbolic_replay.py) is the reference's.

The reference is the step-by-step symbolic walk (``partition(..., accelerate=False)``,
:func:`solver.symbolic.run_symbolic`); the accelerated partition replays the
accelerated engine's events on the symbolic height.  Both must give the same partition
field by field: intervals (ends, outcome, bounces, itineraries), points, measure, the
piece count and the certificate's fine cover; one symbolic run at a time, the same
interval, decision and Degenerate.  At an irrational slope the accelerated partition
has the engine's budget of work, not the reference's crossings: where the reference
decides every piece the two are the same; where it leaves pieces undecided, the
accelerated partition decides every height the reference decides, the same way, and
each of its other decisions is the reference's with a budget past the crossings.
At an irrational slope the accelerated partition is the induction's first
(:mod:`solver.engine.induction.partition`): it is checked the same way except for the
piece count and the fine cover, and the cover's (``induction=False``) field by field.
"""

from __future__ import annotations

import contextlib
import json
import math

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import certcheck
from solver.certificate import certificate
from solver.engine import EntranceStart, Outcome, run
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from solver.partition import partition, partition_json
from solver.symbolic import Degenerate, Validity, run_symbolic
from solver.symbolic_replay import run_replayed
from tests.budget import examples
from tests.chains import chains

CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")
ALGEBRAIC = ["sqrt(2)", "1 + sqrt(2)", "sqrt(3)/2", "2**(1/3)", "(1 + sqrt(5))/2"]


@st.composite
def small_slopes(draw, *, q_max=3000):
    """``1/q``, ``p/q`` or ``q/p`` with ``q`` up to ``q_max``: long runs that jump."""
    q = draw(st.integers(2, q_max))
    kind = draw(st.sampled_from(["1/q", "p/q", "q/p"]))
    if kind == "1/q":
        return mpq(1, q)
    p = draw(st.integers(1, q - 1))
    assume(math.gcd(p, q) == 1)
    return mpq(p, q) if kind == "p/q" else mpq(q, p)


def _same(a, b, *, work=True):
    """Field by field; ``work=False`` leaves out the piece count and the fine cover, which
    the induction's partition (an irrational slope's first try) does not share."""
    assert a.intervals == b.intervals
    assert a.points == b.points
    assert a.measure == b.measure
    assert a.budget == b.budget
    if work:
        assert a.pieces == b.pieces
        assert a.fine == b.fine


def _accelerated(chain, slope, heading, budget):
    """The accelerated partitions: ``[(partition, work)]``, the default one and, at an
    irrational slope (where the default is the induction's), the cover's too."""
    fast = partition(chain, slope, heading, budget=budget)
    if getattr(slope, "field", None) is None:
        return [(fast, True)]
    return [(fast, False), (partition(chain, slope, heading, budget=budget, induction=False),
                            True)]


@contextlib.contextmanager
def replay_all():
    """Every piece from the replay, however short its run (the cost rules off)."""
    import solver.symbolic_replay as replay

    names = ("DIRECT_SCALE", "SHORT", "SHORT_LONG", "SHORT_SURD", "REFERENCE_PER_STEP")
    saved = {name: getattr(replay, name) for name in names}
    try:
        for name in names:
            setattr(replay, name, 0)
        yield
    finally:
        for name, value in saved.items():
            setattr(replay, name, value)


def _partitions(chain, slope, heading, budget=100_000):
    ref = partition(chain, slope, heading, budget=budget, accelerate=False)
    tried = _accelerated(chain, slope, heading, budget)
    for fast, work in tried:
        _same(fast, ref, work=work)
    return tried[0][0]


def _at_algebraic(chain, text, scale, heading, budget):
    assume(chain.k >= 2)
    slope = from_sympy(sympy.sympify(text) / scale)[0]
    _agrees(chain, slope, heading, budget)


def _undecided(p):
    return [d for d in [x[2] for x in p.fine[0]] + list(p.fine[1].values())
            if d.outcome is Outcome.UNDECIDED]


def _decision_at(p, y0):
    """The decision the partition ``p`` gives the height ``y0`` (a piece's or a point's)."""
    if y0 in p.fine[1]:
        return p.fine[1][y0]
    (d,) = [d for lo, hi, d in p.fine[0] if lo < y0 < hi]
    return d


def _same_decision(a, b):
    assert (a.outcome, a.bounces, a.crossings) == (b.outcome, b.bounces, b.crossings)


def _agrees(chain, slope, heading, budget):
    """The accelerated partition at an irrational slope against the reference's (module
    docstring): the same where the reference decides every piece; else the same decision
    at every height of a decided reference piece sampled, undecided heights only where the
    reference has them, and the reference's decision, with a budget past the crossings, at
    heights of every decided accelerated piece and at its ends."""
    ref = partition(chain, slope, heading, budget=budget, accelerate=False)
    tried = _accelerated(chain, slope, heading, budget)
    for fast, work in tried:
        _agrees_with(chain, slope, heading, fast, ref, work)
    return tried[0][0], ref


def _agrees_with(chain, slope, heading, fast, ref, work):
    if not _undecided(ref):
        _same(fast, ref, work=work)
        return
    assert fast.measure.get("undecided", 0) <= ref.measure["undecided"]
    thirds = [mpq(1, 3), mpq(1, 2), mpq(2, 3)]
    for lo, hi, d in ref.fine[0]:
        if d.outcome is not Outcome.UNDECIDED:
            for j in thirds:
                _same_decision(_decision_at(fast, lo + (hi - lo) * j), d)
    for lo, hi, d in fast.fine[0]:
        if d.outcome is Outcome.UNDECIDED:
            continue
        for y0 in [lo + (hi - lo) * j for j in thirds] + [y for y in (lo, hi) if 0 < y < 1]:
            got = _decision_at(fast, y0)
            if got.outcome is Outcome.UNDECIDED:
                continue    # an end of a piece whose run outlasts the budget: no claim
            want = run(chain, EntranceStart(y0, slope, heading), accelerate=False,
                       budget=got.crossings + 2)
            _same_decision(got, want)


@settings(max_examples=examples(120), deadline=None)
@given(chains(max_k=5), small_slopes(), st.sampled_from(["up", "down"]))
def test_partition_is_the_reference_at_small_slopes(chain, slope, heading):
    assume(chain.k >= 2)
    _partitions(chain, slope, heading)


@settings(max_examples=examples(120), deadline=None)
@given(chains(max_k=5, coarse=True), small_slopes(q_max=400), st.sampled_from(["up", "down"]))
def test_partition_is_the_reference_on_corner_rich_chains(chain, slope, heading):
    assume(chain.k >= 2)
    _partitions(chain, slope, heading)


@settings(max_examples=examples(20, fast=2), deadline=None)
@given(chains(max_k=4), st.sampled_from(ALGEBRAIC), st.integers(20, 400),
       st.sampled_from(["up", "down"]), st.sampled_from([300, 1000]))
def test_partition_decides_what_the_reference_decides(chain, text, scale, heading, budget):
    # slopes small enough, and budgets too, for the reference to leave pieces undecided
    # (about one example in four; test_partition_decides_past_the_reference_budget is an
    # explicit one, always run)
    _at_algebraic(chain, text, scale, heading, budget)


def test_partition_decides_past_the_reference_budget():
    # a budget of 300: the reference leaves 5 pieces undecided, the engine's work decides
    # them all
    slope = from_sympy(sympy.sqrt(2) / 300)[0]
    fast, ref = _agrees(CHAIN_A, slope, "up", 300)
    assert _undecided(ref)
    assert not _undecided(fast)


def test_a_rational_merge_compares_long_itineraries_exactly():
    """Two segments turning left at 1/8024: the merged interval's pieces have long
    itineraries built apart, which a capped comparison could not tell equal (the merge
    then kept one twice); at a rational slope the merge compares exactly (found by
    ``test_partition_is_the_reference_at_smaller_slopes``)."""
    chain = Chain.build([mpq(11, 6), mpq(13, 5)], ["left"], "left")
    _partitions(chain, mpq(1, 8024), "up")


# slow (make test only, 2 s): in make test-fast the same rule is held by
# test_partition_decides_past_the_reference_budget (chain A at sqrt(2)/300, budget 300)
@pytest.mark.slow
def test_chain_a_at_sqrt2_over_a_million_is_decided():
    # the reference's pieces stop undecided at 10^5 crossings; the engine's runs decide in
    # a few hundred exact steps (252,540 to 12,795,270 crossings)
    slope = from_sympy(sympy.sqrt(2) / 10**6)[0]
    p = partition(CHAIN_A, slope)
    assert not _undecided(p)
    assert sum(p.measure.values()) == 1
    assert max(d.crossings for _, _, d in p.fine[0]) > 10**6


@settings(max_examples=examples(40, fast=2), deadline=None)
@given(chains(max_k=4), st.sampled_from(ALGEBRAIC), st.integers(1, 40),
       st.sampled_from(["up", "down"]))
def test_partition_is_the_reference_at_algebraic_slopes(chain, text, scale, heading):
    # budget 2000: pieces the reference leaves undecided come from its walk, the others
    # from the replay
    _at_algebraic(chain, text, scale, heading, 2000)


@settings(max_examples=examples(150), deadline=None)
@given(st.one_of(chains(max_k=5), chains(max_k=5, coarse=True)),
       st.one_of(small_slopes(q_max=300), st.sampled_from([mpq(1), mpq(2), mpq(3, 2)])),
       st.sampled_from(["up", "down"]))
def test_replayed_partition_is_the_reference(chain, slope, heading):
    # short runs replayed too: small chains and slopes meet corners, fold boundaries and
    # Degenerate representatives often
    with replay_all():
        _partitions(chain, slope, heading)


@settings(max_examples=examples(60, fast=2), deadline=None)
@given(chains(max_k=4), st.sampled_from(ALGEBRAIC), st.integers(1, 30),
       st.sampled_from(["up", "down"]))
def test_replayed_partition_is_the_reference_at_algebraic_slopes(chain, text, scale, heading):
    with replay_all():
        _at_algebraic(chain, text, scale, heading, 3000)


@settings(max_examples=examples(300), deadline=None)
@given(chains(max_k=5, coarse=True), small_slopes(q_max=200), st.sampled_from(["up", "down"]),
       st.integers(0, 63), st.integers(1, 64), st.data())
def test_one_run_is_the_reference_run(chain, slope, heading, a, width, data):
    # one symbolic run on a random interval: the same interval, decision or Degenerate
    # (coarse chains put corners and fold boundaries on simple heights)
    lo, hi = mpq(a, 64), min(mpq(1), mpq(a + width, 64))
    assume(lo < hi)
    sample = lo + (hi - lo) * mpq(data.draw(st.integers(1, 15)), 16)
    results = []
    for walk in (run_symbolic, run_replayed):
        validity = Validity(sample, lo, hi)
        try:
            with replay_all():
                d = walk(chain, validity, slope, heading, budget=100_000)
        except Degenerate:
            results.append("degenerate")
            continue
        results.append((validity.lo, validity.hi, d))
    assert results[0] == results[1]


@pytest.mark.slow
def test_chain_a_jumps():
    # at 1/10^5 the reference walks about 2 * 10^5 symbolic crossings per piece; the
    # replay takes a few hundred symbolic steps
    slope = mpq(1, 10**5)
    validity = Validity(mpq(1, 2), mpq(0), mpq(1))
    stats: dict[str, int] = {}
    d = run_replayed(CHAIN_A, validity, slope, "up", budget=100_000, stats=stats)
    assert d.crossings > 10**5
    assert stats["jumps"] >= 5
    assert stats["symbolic_steps"] < d.crossings / 500
    ref = Validity(mpq(1, 2), mpq(0), mpq(1))
    assert run_symbolic(CHAIN_A, ref, slope, "up", budget=100_000) == d
    assert (ref.lo, ref.hi) == (validity.lo, validity.hi)


def test_chain_a_far_down():
    # 1/10^9: the reference would walk about 10^10 crossings; the partition is three
    # pieces, each with the concrete engine's decision at its own heights
    slope = mpq(1, 10**9)
    p = partition(CHAIN_A, slope)
    assert sum(p.measure.values()) == 1
    for iv in p.intervals:
        for j in (1, 2):
            y0 = iv.lo + (iv.hi - iv.lo) * mpq(j, 3)
            d = run(CHAIN_A, EntranceStart(y0, slope, "up"))
            assert d.outcome is iv.outcome
            assert iv.bounces[0] <= d.bounces <= iv.bounces[1]
            assert any(len(d.itinerary) == len(it) for it in iv.itineraries)
    assert max(len(it) for iv in p.intervals for it in iv.itineraries) > 10**9


@pytest.mark.parametrize("slope", [mpq(1, 301), mpq(3, 100), mpq(1000, 7)])
def test_certificate_of_the_accelerated_partition_is_accepted(slope):
    fast = _partitions(CHAIN_A, slope, "up")
    cert = certificate(CHAIN_A, slope, "up", fast)
    ref = partition(CHAIN_A, slope, "up", accelerate=False)
    assert cert == certificate(CHAIN_A, slope, "up", ref)
    answer = partition_json(fast, certificate=cert)
    spec = {"chain": {"lengths": ["4", "20", "22/7", "5", "6"],
                      "turns": ["right", "right", "left", "right"], "exit": "end"},
            "start": {"slope": str(slope), "heading": "up"}}
    verdict = certcheck.check(json.loads(json.dumps({**answer, "spec": spec})))
    assert verdict.accepted, verdict.reason


@pytest.mark.slow
@settings(max_examples=examples(60), deadline=None)
@given(chains(max_k=5), st.integers(3000, 20000), st.integers(1, 9),
       st.sampled_from(["up", "down"]))
def test_partition_is_the_reference_at_smaller_slopes(chain, q, p, heading):
    assume(chain.k >= 2 and math.gcd(p, q) == 1)
    _partitions(chain, mpq(p, q), heading)


@pytest.mark.slow
@settings(max_examples=examples(60), deadline=None)
@given(chains(max_k=5), st.sampled_from(ALGEBRAIC), st.integers(1, 200),
       st.sampled_from(["up", "down"]))
def test_partition_is_the_reference_at_small_algebraic_slopes(chain, text, scale, heading):
    _at_algebraic(chain, text, scale, heading, 20_000)


def test_zero_one_fields():
    # the unit interval in the slope's field (a quadratic slope): as the reference
    slope = from_sympy(sympy.sqrt(2) / 7)[0]
    field = slope.field
    p = _partitions(CHAIN_A, slope, "up", budget=3000)
    assert p.intervals[0].lo == as_number(0, field)
