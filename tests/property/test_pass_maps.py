"""Learnt maps of whole passes (solver/engine/memo.py, ``PassMemo``): the same answer.

Along a periodic chain the accelerated engine's quiet stretches learn the map of a pass
(from a crossing of a portal to the next crossing of a portal of its residue modulo the
chain's period) and replace a pass whose start lies in an observed bracket by one exact
affine map.  That only changes the cost, so with the back-off forced after every couple of
recorded steps (:func:`forced_passes`: every stretch is quiet, every residue is learnt,
and passes are given up after a few crossings in some examples) the engine on random
periodic chains, with algebraic and rational slopes, is the step-by-step engine, field by
field, at three budgets (``assert_same``: the budget rule included).  And the maps are
used: on those examples, and on a long zigzag at the default thresholds, where they carry
most of the crossings.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from fractions import Fraction

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import example, given, settings
from hypothesis import strategies as st

import solver.engine.accelerate.loop as loop
from solver.engine import EntranceStart
from solver.engine.accelerate import run_accelerated
from solver.engine.accelerate.periodic import _period
from solver.engine.memo import PassMemo, portal
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.property.test_accelerate import assert_same
from tests.property.test_pair_stretches import BENCH_SLOPES, periodic_chains
from tests.property.test_pairs import HEADINGS
from tests.property.test_partition_accelerate import _partitions, replay_all
from tests.property.test_scaled import fields

USED = {"specs": 0, "passes": 0}
ZIGZAG_48 = Chain.build([mpq(2)] * 48, ["left" if j % 4 < 2 else "right" for j in range(47)],
                        "end")
"""A periodic chain on which the forced passes are taken (742 of them from 1/2 at
(1+sqrt(2))/100), an example every run draws: random draws may take few."""


@contextlib.contextmanager
def forced_passes(longest: int) -> Iterator[None]:
    """Quiet after every 2 recorded steps, for 64 steps; passes learnt at every residue
    whatever their length, given up after ``longest`` crossings."""
    names = ("_WINDOW_STEPS", "_PAYS", "_BACKOFF", "_PASS_PAYS", "_PASS_LONGEST")
    saved = {name: getattr(loop, name) for name in names}
    try:
        loop._WINDOW_STEPS, loop._PAYS, loop._BACKOFF = 2, 10**9, 64
        loop._PASS_PAYS, loop._PASS_LONGEST = 0, longest
        yield
    finally:
        for name, value in saved.items():
            setattr(loop, name, value)


def _slope(text: str, invert: bool):
    s, field = from_sympy(sympy.sympify(text))
    if invert:
        s = s.inverse() if field is not None else 1 / s
    return s, field


@settings(max_examples=examples(150), deadline=None)
@given(periodic_chains(max_k=48), st.sampled_from([*BENCH_SLOPES, "1/7", "3/11", "2/53"]),
       st.booleans(), st.fractions(0, 1, max_denominator=40).filter(lambda y: 0 < y < 1),
       HEADINGS, st.sampled_from([100_000, 300, 40]), st.sampled_from([4096, 6]))
@example(ZIGZAG_48, "(1+sqrt(2))/100", False, Fraction(1, 2), "up", 100_000, 4096)
def test_forced_passes_agree(chain, text, invert, y0, heading, budget, longest):
    """Every quiet stretch learning passes: the reference's answer, field by field."""
    s, field = _slope(text, invert)
    start = EntranceStart(as_number(mpq(y0.numerator, y0.denominator), field), s, heading)
    with forced_passes(longest):
        _got, stats = assert_same(chain, start, budget=budget)
    USED["specs"] += 1
    USED["passes"] += stats.get("passes", 0)


def test_forced_passes_are_used():
    """The examples above did take learnt passes (run after them: pytest keeps the file's
    order), so they test the pass maps and not only the engine without them (the
    explicit ``ZIGZAG_48`` example alone takes more passes than there are examples)."""
    if USED["specs"] >= 10:
        assert USED["passes"] > USED["specs"]


@pytest.mark.slow
def test_passes_carry_a_long_zigzag(monkeypatch):
    """The sqrt(2)/100 llrr zigzag of 1200 segments at the default thresholds: the
    reference's answer, with passes taken, and fewer exact steps than without them (the
    same answer: the reference is run once).  make test only (1.4 s of CPU at 600
    segments): under make test-fast, test_forced_passes_are_used checks that passes are
    taken."""
    s, field = from_sympy(sympy.sympify("sqrt(2)/100"))
    k = 1200
    chain = Chain.build([mpq(2)] * k, ["left" if j % 4 < 2 else "right" for j in range(k - 1)],
                        "end")
    start = EntranceStart(as_number(mpq(1, 2), field), s, "up")
    got, stats = assert_same(chain, start)
    assert stats.get("passes", 0) > 50
    monkeypatch.setattr(loop, "_period", lambda chain: 0)      # no passes
    without: dict[str, int] = {}
    plain = run_accelerated(chain, start, budget=100_000, trace_cap=None, stats=without)
    assert fields(plain) == fields(got)       # the reference's answer (assert_same above)
    assert "passes" not in without
    assert stats["steps"] < without["steps"]


def test_the_period_and_the_portals():
    stair = Chain.build([mpq(3, 2), mpq(3)] * 20, ["left", "right"] * 19 + ["left"], "end")
    zigzag = Chain.build([mpq(2)] * 40, ["left" if j % 4 < 2 else "right" for j in range(39)],
                         "end")
    chain_a = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                          ["right", "right", "left", "right"], "end")
    assert (_period(stair), _period(zigzag), _period(chain_a)) == (2, 4, 0)
    # a forward crossing lands in R(j) (part 0): portal j; a backward one in J(j-1): j
    assert portal((5, 0, 1, 1, 0)) == 5
    assert portal((4, 1, -1, 1, 1)) == 5


@pytest.mark.parametrize(("lengths", "zigzag", "slope"), [
    ((mpq(3, 2), mpq(3)), False, mpq(2, 53)), ((mpq(2),), True, mpq(3, 41))])
def test_the_partition_replays_passes(monkeypatch, lengths, zigzag, slope):
    """The partition replays the accelerated run's events on the symbolic height; a learnt
    pass is an ``("M", crossings, state)`` event that the replay steps through: the
    reference's partition, with passes taken."""
    k = 40
    turns = ["left" if (j % 2 == 0) != (zigzag and j % 4 >= 2) else "right"
             for j in range(k - 1)]
    chain = Chain.build([lengths[j % len(lengths)] for j in range(k)], turns, "end")
    hits = []
    lookup = PassMemo.lookup

    def counted(self, disc, x):
        piece = lookup(self, disc, x)
        hits.extend([piece] if piece is not None else [])
        return piece
    monkeypatch.setattr(PassMemo, "lookup", counted)
    with forced_passes(4096), replay_all():
        _partitions(chain, slope, "up")
    assert len(hits) > 10
