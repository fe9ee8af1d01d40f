"""An adversarial review of the partition read off the induction (session eleven).

:func:`solver.partition.partition` at an irrational slope returns
:func:`~solver.engine.induction.partition.induced_partition` when it does not decline,
the piece-by-piece cover otherwise.  Here it is drawn where the other checks
(``test_induction_partition.py``, ``test_partition_accelerate.py``) rarely go: slopes of
degree 3 and 6 and nested radicals, slopes above 1, heading down, exits to the side,
tiny and equal lengths, chains longer than the first window (so it doubles), budgets at
the induction's batch count on one window and another, and starts at exact corner
heights.  Each draw compares the default partition with the cover's
(``induction=False``): intervals (ends, outcome, bounces), points (whole decisions),
measure, budget, each interval's *set* of itineraries, and ``partition_json`` apart from
``pieces`` and a long itinerary's run form (``itinerary_runs``/``itinerary_rules``: each
engine groups the legs its own way, docs/model.md; the legs are compared instead), and
where it decides, with the reference walk's partition (``accelerate=False``).  Where the
cover leaves a height ``undecided`` (an irrational slope past the budget) the induced
partition must decide every height the cover decides, the same way.  The induced fine
cover is the step-by-step walk at each piece's midpoint and at each point, and
certificates built from it must be accepted by :mod:`certcheck`.
"""

from __future__ import annotations

import json
import math

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import certcheck
from solver.certificate import certificate
from solver.certified import spec_json
from solver.engine import EntranceStart, Outcome, run
from solver.engine.induction.decide import _induced
from solver.engine.induction.partition import induced_partition
from solver.engine.itinerary import same_legs
from solver.errors import InvalidChain, SelfIntersection
from solver.geometry import Chain
from solver.numbers.exact import from_sympy
from solver.partition import partition, partition_json
from tests.budget import examples
from tests.partitions import assert_same_partition

SLOPES = ["2**(1/3)/{q}", "tan(pi/7)/{q}", "sqrt(2+sqrt(2))/{q}", "{q}*sqrt(2)",
          "cbrt(3)/{q}", "(1+sqrt(5))/{q}", "{q}/(1+sqrt(3))"]
COUNTS: dict[str, int] = {}


def _count(key: str) -> None:
    COUNTS[key] = COUNTS.get(key, 0) + 1


def _slope(text: str):
    return from_sympy(sympy.sympify(text))[0]


def staircase(k: int, length=3, exit_: str = "end") -> Chain:
    return Chain.build([mpq(length)] * k, ["left" if j % 2 == 0 else "right"
                                           for j in range(k - 1)], exit_)


@st.composite
def chains(draw):
    """Short chains with an exit to either side or the end, and lengths drawn so that
    many are equal, or one is a hair above the junction's width, or the last is tiny."""
    k = draw(st.integers(1, 5))
    kind = draw(st.sampled_from(["equal", "hair", "tiny", "mixed"]))
    if kind == "equal":
        lengths = [mpq(draw(st.integers(1, 12)), draw(st.integers(1, 3)))] * k
    elif kind == "mixed":
        lengths = [mpq(draw(st.integers(6, 60)), draw(st.integers(6, 12))) for _ in range(k)]
    else:
        lengths = [1 + mpq(draw(st.integers(0, 3)), draw(st.sampled_from([7, 100, 1000])))
                   for _ in range(k)]
    exit_ = draw(st.sampled_from(["end", "left", "right"]))
    if kind == "tiny":
        lengths[-1] = mpq(draw(st.integers(1, 3)), draw(st.sampled_from([7, 100, 1000])))
    turns = [draw(st.sampled_from(["left", "right"])) for _ in range(k - 1)]
    try:
        return Chain.build(lengths, turns, exit_)
    except (SelfIntersection, InvalidChain):
        assume(False)
        raise


@st.composite
def slopes(draw):
    """Degree 2, 3 and 6 and a nested radical, over ``q``, or above 1."""
    q = draw(st.sampled_from([1, 2, 3, 7, 10, 30]))
    return _slope(draw(st.sampled_from(SLOPES)).format(q=q))


def _undecided(p) -> bool:
    return any(iv.outcome is Outcome.UNDECIDED for iv in p.intervals) or \
        any(pt.decision.outcome is Outcome.UNDECIDED for pt in p.points)


def _expanded_json(p) -> dict:
    """``partition_json`` without ``pieces`` and with each long itinerary's run form (the
    engine's grouping, docs/model.md: "may group them otherwise") left out."""
    out = partition_json(p)
    out.pop("pieces")
    for iv in out["intervals"]:
        iv.pop("itinerary_runs", None)
        iv.pop("itinerary_rules", None)
    return out


def assert_same(got, ref) -> None:
    """The induced partition against the cover's: everything but the work."""
    assert_same_partition(got, ref)
    for g, r in zip(got.intervals, ref.intervals):
        assert same_legs(g.itineraries[0], r.itineraries[0])
    assert _expanded_json(got) == _expanded_json(ref)


def compare(chain, slope, heading, budget=100_000, **kw):
    """The default partition, the cover's and, called alone, the induction's; returns the
    induction's (None where it declines, the default then being the cover's)."""
    stats: dict = {}
    induced = induced_partition(chain, slope, heading, budget=budget, limit=budget,
                                stats=stats, **kw)
    got = partition(chain, slope, heading, budget=budget)
    ref = partition(chain, slope, heading, budget=budget, induction=False)
    _count("draws")
    if induced is None:
        _count("declined")
        assert got == ref                        # pieces included: the cover itself
        return None, stats
    if not kw:
        assert got == induced
    if _undecided(ref):
        _count("undecided")
        _decides_what_the_cover_decides(chain, slope, heading, induced, ref)
        return induced, stats
    assert_same(induced, ref)
    return induced, stats


def _decides_what_the_cover_decides(chain, slope, heading, induced, ref) -> None:
    """Where the cover stops ``undecided`` the induction's pieces are still exact: every
    height the cover decides, the induction decides the same way."""
    assert not any(iv.outcome is Outcome.UNDECIDED for iv in induced.intervals)
    for lo, hi, d in ref.fine[0]:
        if d.outcome is Outcome.UNDECIDED:
            continue
        y0 = (lo + hi) / 2
        mine = [e for a, b, e in induced.fine[0] if a < y0 < b] or [induced.fine[1][y0]]
        assert (mine[0].outcome, mine[0].bounces) == (d.outcome, d.bounces)


@settings(max_examples=examples(60, fast=4), deadline=None)
@given(chains(), slopes(), st.sampled_from(["up", "down"]),
       st.sampled_from([100_000, 5000, 200, 50]))
def test_rare_chains_slopes_and_budgets_agree(chain, slope, heading, budget):
    got, _ = compare(chain, slope, heading, budget)
    if got is not None and budget == 100_000:
        ref = partition(chain, slope, heading, budget=budget, accelerate=False)
        if not _undecided(ref):
            _count("reference")
            assert_same(got, ref)


@settings(max_examples=examples(12, fast=1), deadline=None)
@given(st.integers(17, 20), st.sampled_from([(2, "sqrt(2)/10"), (2, "2**(1/3)/10"),
                                             (2, "sqrt(2+sqrt(2))/20"), (2, "3*sqrt(2)"),
                                             (3, "sqrt(2)/10")]),
       st.sampled_from(["end", "left"]), st.sampled_from(["up", "down"]))
def test_chains_past_the_first_window_agree(k, shape, exit_, heading):
    """More than 16 segments: a run that leaves the first window is redone on 17 to 20.
    (Left out, as too slow for a test: lengths 5/2 at sqrt(2)/10, or 3 at 2**(1/3)/10
    heading down; there the induction declines, a word of more than ITEMS items, and the
    cover takes minutes.)"""
    length, text = shape
    compare(staircase(k, length, exit_), _slope(text), heading)


@pytest.mark.parametrize(("text", "k", "length"),
                         [("3*sqrt(2)", 17, 3), ("sqrt(2)/10", 20, 3), ("2**(1/3)/10", 17, 2),
                          ("tan(pi/7)/10", 17, 2)][:examples(4, fast=1)])
def test_budgets_at_the_batch_count_of_each_window(text, k, length):
    """The budget bounds the batches of each window: at the largest window count the
    induction answers, one below it declines (on that window) and the partition is the
    cover's; the two agree at every budget tried, on each side of each window's count."""
    chain, slope = staircase(k, length), _slope(text)
    steps = {w: _induced(chain, slope, w, 10**6)[1].steps for w in (16, k)}
    _, stats = compare(chain, slope, "up")
    assert stats["windows"] == 2, stats          # both windows are needed
    for budget in sorted({s + d for s in steps.values() for d in (-1, 0)}):
        got, stats = compare(chain, slope, "up", budget)
        assert (got is None) == (budget < max(steps.values())), (steps, budget, stats)
        if got is None:
            assert stats["declined"] == "limit"
            assert stats.get("window") == (16 if steps[16] <= budget else None)


def _decision_at(p, y0):
    if y0 in p.fine[1]:
        return p.fine[1][y0]
    (d,) = [d for lo, hi, d in p.fine[0] if lo < y0 < hi]
    return d


@settings(max_examples=examples(30, fast=4), deadline=None)
@given(chains(), slopes(), st.sampled_from(["up", "down"]))
def test_starts_at_exact_corner_heights(chain, slope, heading):
    """From ``y0 = ceil(s L1) - s L1`` (heading up; ``s L1 - floor(s L1)`` heading down) the
    robot meets the first junction's wall line exactly at its end: the induced partition's
    decision there is the reference walk's, and a corner hit is one of its points."""
    got, _ = compare(chain, slope, heading)
    assume(got is not None)
    rise = slope * chain.lengths[0]
    y0 = (math.ceil(rise) - rise) if heading == "up" else (rise - math.floor(rise))
    assume(0 < y0 < 1)
    want = run(chain, EntranceStart(y0, slope, heading), accelerate=False)
    mine = _decision_at(got, y0)
    assert (mine.outcome, mine.bounces) == (want.outcome, want.bounces)
    if want.outcome is Outcome.CORNER:
        _count("corner")
        assert y0 in [p.y0 for p in got.points]
        assert mine.at == want.at


CERTIFIED = [(staircase(5, 2, "left"), "sqrt(2+sqrt(2))/10", "up"),
             (Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                          ["right", "right", "left", "right"], "right"), "3*sqrt(2)", "down"),
             (staircase(7, 2), "tan(pi/7)/10", "down"), (staircase(20), "sqrt(2)/10", "up"),
             (staircase(4, 2, "right"), "2**(1/3)/10", "down")]


@pytest.mark.parametrize(("chain", "text", "heading"),
                         CERTIFIED[:examples(len(CERTIFIED), fast=2)])
def test_certificates_of_induced_partitions_are_accepted(chain, text, heading):
    """The certificate is built from the induced fine cover (its own pieces, ``at`` at
    each piece's midpoint) and the checker replays every piece and point of it."""
    slope = _slope(text)
    got = partition(chain, slope, heading)
    assert got == induced_partition(chain, slope, heading)    # the induction answered
    cert = certificate(chain, slope, heading, got)
    answer = {**partition_json(got, certificate=cert), "spec": spec_json(chain, slope, heading)}
    verdict = certcheck.check(json.loads(json.dumps(answer)))
    assert verdict.accepted, verdict.reason

@settings(max_examples=examples(40, fast=4), deadline=None)
@given(chains(), slopes(), st.sampled_from(["up", "down"]))
def test_each_induced_piece_is_the_reference_walk_at_its_midpoint(chain, slope, heading):
    """The fine cover a certificate is built from: each piece's decision (``at`` taken at
    its midpoint) and each point's is the step-by-step walk's there, field by field."""
    got = induced_partition(chain, slope, heading)
    assume(got is not None)
    pieces, points = got.fine
    for y0, d in [((lo + hi) / 2, d) for lo, hi, d in pieces] + list(points.items()):
        want = run(chain, EntranceStart(y0, slope, heading), accelerate=False)
        if want.outcome is Outcome.UNDECIDED:
            continue
        _count("corner points" if d.outcome is Outcome.CORNER and y0 in points else "walked")
        assert (d.outcome, d.bounces, d.crossings, d.at) == \
            (want.outcome, want.bounces, want.crossings, want.at)
        assert same_legs(d.itinerary, want.itinerary)


CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")


@pytest.mark.parametrize("text", ["sqrt(2)/10**3", "(1+sqrt(5))/10**4", "sqrt(2)/10**4"]
                         [:examples(3, fast=1)])
def test_a_budget_the_cover_runs_out_of(text):
    """At a budget of exactly the induction's batches chain A's cover leaves pieces
    ``undecided`` (its runs need more steps) while the induction answers: every height
    the cover decides is decided the same way, and the rest are decided too."""
    slope = _slope(text)
    batches = _induced(CHAIN_A, slope, CHAIN_A.k, 10**6)[1].steps
    got, _ = compare(CHAIN_A, slope, "up", batches)
    assert got is not None
    cover = partition(CHAIN_A, slope, "up", budget=batches, induction=False)
    assert _undecided(cover)
    assert "undecided" not in got.measure
    for lo, hi, d in got.fine[0]:       # the engine, with budget to spare, agrees
        y0 = (lo + hi) / 2
        want = run(CHAIN_A, EntranceStart(y0, slope, "up"), budget=10**6)
        assert (d.outcome, d.bounces, d.crossings) == \
            (want.outcome, want.bounces, want.crossings)



def test_the_draws_were_worth_something():
    """The comparisons above count only if the induction answers most of them."""
    assert COUNTS.get("draws", 0) >= 10
    assert COUNTS.get("declined", 0) <= COUNTS["draws"] // 2, COUNTS
