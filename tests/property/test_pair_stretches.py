"""Stretches of an irrational run walked on pairs of integers: the same answer.

Where its jumps do not pay, the accelerated engine hands an irrational entrance start with
a height ``a + b/s`` to :func:`~solver.engine.pairs.walk_pairs` for a stretch and takes
its crossing state back (:class:`solver.engine.accelerate.rescale._Rescale`, ``paired``); and
:func:`~solver.engine.run.run` resumes the engine from the walk's first crossings instead
of starting again.  Both only change the cost, so:

* a walk on pairs cut at any crossing and resumed from its hand-over (once or twice) is
  the whole walk, field by field;
* with the hand-over forced every few exact steps (:func:`forced_stretches`), the
  accelerated engine on random periodic chains (staircases, zigzags, random motifs
  repeated) with the algebraic slopes of the benchmark is the step-by-step engine,
  field by field (``assert_same`` of ``test_accelerate``: the budget rule included);
* with the default policy, a long algebraic staircase is walked mostly on pairs, with
  few exact steps, and gives the reference's answer.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome, run
from solver.engine.accelerate import run_accelerated
from solver.engine.accelerate.rescale import _Rescale
from solver.engine.pairs import _to_pair, walk_pairs
from solver.engine.scaled import Handoff
from solver.errors import EngineInvariant, SelfIntersection
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.chains import chains
from tests.property.test_accelerate import assert_same
from tests.property.test_pairs import HEADINGS, heights, slopes
from tests.property.test_scaled import fields

BENCH_SLOPES = [f"({s})/{scale}" for s in ("sqrt(2)", "1+sqrt(2)", "2**(1/3)", "tan(pi/7)")
                for scale in (1, 10, 100)]
LENGTHS = [mpq(3, 2), mpq(2), mpq(5, 2), mpq(3), mpq(7, 2)]
PAIRED = {"specs": 0, "stretches": 0}


@contextlib.contextmanager
def forced_stretches() -> Iterator[None]:
    """Hand a stretch of 4 crossings (doubling) to the walk on pairs after every 4 exact
    steps, whatever the jumps paid."""
    saved = {name: getattr(_Rescale, name)
             for name in ("CHECK", "PAIR_PAYS", "QUADRATIC_PAYS", "PAIR_WINDOWS", "SPAN")}
    try:
        _Rescale.CHECK, _Rescale.PAIR_WINDOWS, _Rescale.SPAN = 4, 1, 4
        _Rescale.PAIR_PAYS = _Rescale.QUADRATIC_PAYS = 10**9
        yield
    finally:
        for name, value in saved.items():
            setattr(_Rescale, name, value)


@st.composite
def periodic_chains(draw, max_k=24):
    """A staircase, an llrr zigzag or a random motif of 1-4 segments, repeated."""
    kind = draw(st.sampled_from(["staircase", "zigzag", "motif"]))
    k = draw(st.integers(3, max_k))
    if kind == "motif":
        period = draw(st.integers(1, 4))
        motif = draw(st.lists(st.sampled_from(LENGTHS), min_size=period, max_size=period))
        turns_motif = draw(st.lists(st.sampled_from(["left", "right"]), min_size=period,
                                    max_size=period))
        lengths = [motif[j % period] for j in range(k)]
        turns = [turns_motif[j % period] for j in range(k - 1)]
    else:
        motif = draw(st.lists(st.sampled_from(LENGTHS), min_size=1, max_size=2))
        lengths = [motif[j % len(motif)] for j in range(k)]
        turns = ["left" if (j % 2 == 0 if kind == "staircase" else j % 4 < 2) else "right"
                 for j in range(k - 1)]
    try:
        return Chain.build(lengths, turns, draw(st.sampled_from(["end", "left", "right"])))
    except SelfIntersection:
        assume(False)
        raise


def bench_slope(text):
    s, field = from_sympy(sympy.sympify(text))
    return s, field


@settings(max_examples=examples(300, fast=15), deadline=None)
@given(st.one_of(chains(), chains(coarse=True)), slopes(), st.data(), HEADINGS,
       st.integers(1, 300), st.integers(1, 300))
def test_a_resumed_walk_is_the_whole_walk(chain, slope, data, heading, first, second):
    """Cut at ``first`` crossings and again ``second`` later, each time handed over in the
    slope's field and resumed: the same decision as the uncut walk."""
    s, field = slope
    start = EntranceStart(data.draw(heights(field)), s, heading)
    whole = walk_pairs(chain, start.y0, s, heading, budget=5000, limit=None)
    done = walk_pairs(chain, start.y0, s, heading, budget=5000, limit=first, handoff=True)
    legs: list[tuple[int, str]] = []
    for more in (second, None):
        if not isinstance(done, Handoff):
            break
        assert done.crossings == (first if not legs else done.crossings)
        legs.extend(done.itinerary[1:] if legs else done.itinerary)
        limit = None if more is None else done.crossings + more
        done = walk_pairs(chain, start.y0, s, heading, budget=5000, limit=limit,
                          handoff=True, resume=done)
    assert not isinstance(done, Handoff)
    legs.extend(done.itinerary[1:] if legs else done.itinerary)
    assert fields(done)[:6] == fields(whole)[:6]
    assert tuple(legs) == tuple(whole.itinerary)
    assert done.budget == whole.budget


def test_a_coordinate_of_another_kind_is_an_engine_bug():
    s, _field = bench_slope("2**(1/3)")
    assert _to_pair(s / 4 + mpq(1, 2), s, 4) == (2, 1)
    assert _to_pair(as_number(mpq(3, 4), s.field), s, 4) == (3, 0)
    with pytest.raises(EngineInvariant, match="kind"):
        _to_pair(s * s, s, 4)
    with pytest.raises(EngineInvariant, match="grid"):
        _to_pair(s / 8, s, 4)


@settings(max_examples=examples(400, fast=10), deadline=None)
@given(periodic_chains(), st.sampled_from(BENCH_SLOPES), st.booleans(),
       st.fractions(0, 1, max_denominator=40).filter(lambda y: 0 < y < 1), HEADINGS,
       st.sampled_from([100_000, 300, 20]))
def test_forced_stretches_agree(chain, text, invert, y0, heading, budget):
    """The hand-over forced every 4 exact steps: the reference's answer, field by field."""
    s, field = bench_slope(text)
    if invert:
        s = s.inverse()
    start = EntranceStart(as_number(mpq(y0.numerator, y0.denominator), field), s, heading)
    with forced_stretches():
        _got, stats = assert_same(chain, start, budget)
    PAIRED["specs"] += 1
    PAIRED["stretches"] += stats.get("rescaled", 0)


@settings(max_examples=examples(150, fast=8), deadline=None)
@given(periodic_chains(), st.sampled_from(BENCH_SLOPES),
       st.fractions(-3, 3, max_denominator=7).filter(bool),
       st.sampled_from([mpq(0), mpq(1, 3), mpq(1, 2), mpq(1)]), HEADINGS)
def test_forced_stretches_from_heights_a_plus_b_over_s(chain, text, b, c, heading):
    """A height ``a + b/s`` (the partition's cut points), here ``(frac(b/s) + c) / 2``:
    its coordinates lie on a finer grid, which the hand-over keeps."""
    s, _field = bench_slope(text)
    x = s.inverse() * mpq(b.numerator, b.denominator)
    y0 = (x - math.floor(x) + c) / 2
    with forced_stretches():
        assert_same(chain, EntranceStart(y0, s, heading))


def test_forced_stretches_are_taken():
    """The draws above do hand stretches over (the test would compare nothing else)."""
    s, field = bench_slope("(2**(1/3))/100")
    chain = Chain.build([mpq(5, 2), mpq(3, 2)] * 10, ["left", "right"] * 9 + ["left"], "end")
    start = EntranceStart(as_number(mpq(1, 2), field), s, "up")
    with forced_stretches():
        got, stats = assert_same(chain, start)
    assert stats["rescaled"] >= 5
    assert stats["paired"] > got.crossings / 2
    assert stats["work"] <= got.crossings + 1


@pytest.mark.slow
@settings(max_examples=examples(40), deadline=None)
@given(periodic_chains(max_k=200), st.sampled_from(BENCH_SLOPES),
       st.fractions(0, 1, max_denominator=40).filter(lambda y: 0 < y < 1), HEADINGS)
def test_forced_stretches_agree_on_long_chains(chain, text, y0, heading):
    s, field = bench_slope(text)
    start = EntranceStart(as_number(mpq(y0.numerator, y0.denominator), field), s, heading)
    with forced_stretches():
        assert_same(chain, start)


@pytest.mark.slow
def test_a_long_staircase_is_walked_on_pairs():
    """tan(pi/7)/100 on a 5/2, 3/2 staircase of 300 segments, with the default policy:
    most crossings on pairs, few exact steps, and the whole walk's answer (the walk on
    pairs is the reference's: test_pairs); run() resumes from its first walk."""
    s, field = bench_slope("tan(pi/7)/100")
    chain = Chain.build([mpq(5, 2), mpq(3, 2)] * 150, ["left", "right"] * 149 + ["left"],
                        "end")
    start = EntranceStart(as_number(mpq(1, 2), field), s, "up")
    want = walk_pairs(chain, start.y0, s, "up", budget=None, limit=None)
    stats: dict[str, int] = {}
    got = run_accelerated(chain, start, budget=100_000, trace_cap=None, stats=stats)
    assert got.outcome is not Outcome.UNDECIDED
    assert fields(got)[:6] == fields(want)[:6]
    assert tuple(got.itinerary) == want.itinerary
    assert stats["paired"] > got.crossings / 2 > 10 * stats["steps"]
    assert stats["work"] <= got.crossings + 1
    resumed: dict[str, int] = {}
    again = run(chain, start, stats=resumed)
    assert fields(again)[:6] == fields(want)[:6]
    assert tuple(again.itinerary) == want.itinerary
    assert resumed["work"] >= _Rescale.units(4096)     # the first walk's crossings, counted


def test_a_stretch_on_pairs_counts_toward_the_budget():
    """Forced stretches at a small budget: undecided, naming the steps, with work at most
    the crossings; the reference at that budget is undecided too (assert_same)."""
    s, field = bench_slope("(tan(pi/7))/100")
    chain = Chain.build([mpq(5, 2), mpq(3, 2)] * 40, ["left", "right"] * 39 + ["left"], "end")
    start = EntranceStart(as_number(mpq(1, 2), field), s, "up")
    with forced_stretches():
        got, stats = assert_same(chain, start, budget=40)
    assert got.outcome is Outcome.UNDECIDED
    assert got.budget == {"steps": 40}
    assert stats["paired"] > 0
