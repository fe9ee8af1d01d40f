"""Known patterns (solver/engine/accelerate/known.py): the guess from a filed least room,
and patterns tried after another lead than the one they were filed under."""

from __future__ import annotations

from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart
from solver.engine.accelerate.known import _INEXACT, _room
from solver.engine.accelerate.pattern import _guess
from solver.geometry import Chain
from tests.budget import examples
from tests.property.test_accelerate import CHAIN_A, assert_same

fractions = st.builds(mpq, st.integers(-50, 50), st.integers(1, 40))


@st.composite
def coordinates(draw):
    """Event coordinates (``(w, None)`` in ``(0, 1)`` or ``(u, L)`` in ``(L - 1, L)``) with
    their steps per repetition, some zero."""
    n = draw(st.integers(1, 8))
    vals, steps = [], []
    for _ in range(n):
        length = draw(st.sampled_from([None, mpq(4), mpq(22, 7)]))
        lo = 0 if length is None else length - 1
        vals.append((lo + mpq(draw(st.integers(1, 99)), 100), length))
        steps.append(draw(st.one_of(st.just(mpq(0)), fractions)) / 1000)
    return vals, steps


@settings(max_examples=examples(2000, fast=60), deadline=None)
@given(coordinates(), fractions)
def test_the_filed_room_gives_the_guess(coords, off):
    """``ceil(room - off) - 1`` is :func:`_guess` of the coordinates moved ``off``
    repetitions on, where that is positive (where it is not, both are: no try is made):
    what :func:`_known_jump` takes instead of moving every coordinate."""
    vals, steps = coords
    room = _room(vals, steps)
    assert room is not _INEXACT
    moved = [(v + off * step, length) for (v, length), step in zip(vals, steps)]
    want = _guess(moved, steps)
    if room is None:
        assert want is None
        assert not any(steps)
        return
    left = room - off
    got = int((left.numerator - 1) // left.denominator)
    if want <= 0:
        assert got <= 0     # _guess stops at a coordinate without room: no jump either way
    else:
        assert got == want


def test_patterns_are_tried_after_another_lead():
    """Chain A at 1/10**5 turns in segments 2 and 3 with varying steps into the same
    patterns: they are jumped over again although filed after another lead."""
    chain = Chain.build(*CHAIN_A, "end")
    _got, stats = assert_same(chain, EntranceStart(mpq(63, 1000), mpq(1, 10**5), "up"))
    assert stats.get("loose", 0) >= 3
    assert stats["steps"] <= 125


@settings(max_examples=examples(60, fast=5), deadline=None)
@given(st.permutations(CHAIN_A[0]), st.lists(st.sampled_from(["left", "right"]), min_size=4,
                                            max_size=4),
       st.integers(3000, 30000), st.integers(1, 999), st.sampled_from(["up", "down"]))
def test_loose_known_jumps_agree(lengths, turns, q, y1000, heading):
    """Chains of chain A's lengths at slopes 1/q where the motion turns between long
    patterns (the loose tries of _Known.find are taken): the answer is the reference's."""
    from solver.errors import SelfIntersection
    try:
        chain = Chain.build(list(lengths), turns, "end")
    except SelfIntersection:
        return
    assert_same(chain, EntranceStart(mpq(y1000, 1000), mpq(1, q), heading))


def test_proved_ends_spare_the_probe_after_a_replay():
    """Chain A at 1/10**4: known jumps whose start is replayed (not yet proved) but whose
    guessed last repetition lies in an interval proved before take no probe (151 exact
    steps with the probe, 135 without); the answer is the reference's."""
    chain = Chain.build(*CHAIN_A, "end")
    _got, stats = assert_same(chain, EntranceStart(mpq(63, 1000), mpq(1, 10**4), "up"))
    assert stats["steps"] <= 140
    assert stats.get("known", 0) >= 30
