"""The crossing map as an interval exchange against the step-by-step engine.

Three checks, each against the engine itself, not against the map's own bookkeeping:
a label's translation and letter are one concrete engine step (``_step``) from the state
at a random interior point; the labels and their images tile the line, with
``|gaps| = |holes|``; and iterating the exchange from the entrance up to the first hole
(a plain loop here) gives ``run(..., accelerate=False)``'s outcome, crossings, bounces and
itinerary, or, where the first hole leaves the window, the engine's first steps.  Chains
are drawn at random, coarse, and periodic (where segments share their symbolic steps).
"""

from __future__ import annotations

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome, run
from solver.engine.accelerate.step import _CROSS, _step
from solver.engine.induction.crossing_map import HOLES, CrossingMap, crossing_map
from solver.errors import InvalidInput, SelfIntersection
from solver.geometry import Chain
from solver.numbers.exact import Algebraic, as_number, from_sympy
from tests.budget import examples
from tests.chains import chains

RATIONAL = [mpq(1, 3), mpq(2, 7), mpq(5, 2), mpq(3), mpq(1, 10**6), mpq(999_999, 10**6)]
ALGEBRAIC = ["sqrt(2)/100", "(1+sqrt(2))/10", "2**(1/3)/10"]
SLOPES = [*RATIONAL, *(from_sympy(sympy.sympify(text))[0] for text in ALGEBRAIC)]
MAX_LETTERS = 3000


def _field(slope):
    return slope.field if isinstance(slope, Algebraic) else None


def _fraction(draw):
    """A rational in (0, 1) with a random small denominator."""
    den = draw(st.integers(2, 1000))
    return mpq(draw(st.integers(1, den - 1)), den)


def _image(cm: CrossingMap, x):
    a = cm.label_at(x)
    return a, cm.images[a] + (x - cm.starts[a])


def _expected_legs(first, legs):
    out = []
    for leg in legs:
        if leg != (out[-1] if out else first):
            out.append(leg)
    return tuple(out)


class _Steps:
    """A concrete walk interface for one engine step (bounces and legs)."""

    recording = False

    def __init__(self):
        self.legs, self.bounces, self.i0 = [], 0, 0

    def bounce(self, i, u, w):
        self.bounces += 1

    def visit(self, i, sigma):
        self.legs.append((i + 1, "forward" if sigma > 0 else "backward"))


def _walk(chain, slope):
    from solver.engine.run import _Walk
    return _Walk.at_slope(chain, slope)


@st.composite
def periodic(draw):
    """A chain that repeats (a staircase or a zigzag), where segments share their steps."""
    k = draw(st.integers(2, 12))
    period = draw(st.lists(st.sampled_from([mpq(1), mpq(3, 2), mpq(2), mpq(3)]),
                           min_size=1, max_size=2))
    turns = draw(st.sampled_from([("left", "right"), ("left", "left", "right", "right")]))
    try:
        return Chain.build([period[j % len(period)] for j in range(k)],
                           [turns[j % len(turns)] for j in range(k - 1)],
                           draw(st.sampled_from(["end", "left", "right"])))
    except SelfIntersection:
        assume(False)
        raise


@st.composite
def maps(draw, max_k=5):
    chain = draw(st.one_of(chains(max_k=max_k), chains(max_k=8, coarse=True), periodic()))
    slope = draw(st.sampled_from(SLOPES))
    window = draw(st.sampled_from([chain.k, draw(st.integers(1, chain.k))]))
    return chain, slope, window


def _check_label(cm: CrossingMap, walk, a, x):
    """Label ``a``'s letter and translation at ``x`` are one concrete engine step."""
    st0 = cm.state(x)
    assert cm.locate(st0) == x
    rec = _Steps()
    kind, stop, after = _step(walk, rec, st0, False)
    letter = cm.letters[a]
    first = (st0[0] + 1, "forward" if st0[4] > 0 else "backward")
    assert letter.bounces == rec.bounces
    assert letter.legs == _expected_legs(first, rec.legs)
    if kind == _CROSS and after[0] < cm.window:
        assert letter.outcome is None
        assert cm.locate(after) == cm.images[a] + (x - cm.starts[a])
    elif kind == _CROSS:
        assert letter.outcome == "window"
    else:
        assert letter.outcome == stop[0].value
        assert stop[0].value in HOLES


@settings(max_examples=examples(300, fast=15), deadline=None)
@given(maps(), st.data())
def test_a_label_is_one_engine_step(spec, data):
    chain, slope, window = spec
    cm = crossing_map(chain, slope, window)
    walk = _walk(chain, slope)
    one = as_number(1, _field(slope))
    for _ in range(4):
        a = data.draw(st.integers(0, len(cm.letters) - 1))
        _check_label(cm, walk, a, cm.starts[a] + cm.iet.lengths[a] * _fraction(data.draw) * one)


# what the shared steps (crossing_map._neighbourhood) must tell apart: R3 (east) and R5
# (west) alike but for their heading and the length before them; staircases with a
# periodic tail
STAIRS = ("left", "right") * 4
FIXED = [([2, 1, 3, 4, 3, 1], ("right", "left", "left", "left", "left"), "end"),
         ([2, 3, 4, 3, 5, 2, 2, 2, 2], STAIRS, "end"), ([3, 1, 3, 2, 3, 1, 3], STAIRS, "left")]


@pytest.mark.parametrize(("lengths", "turns", "exit_"), FIXED)
@pytest.mark.parametrize("slope", [mpq(1, 3), mpq(7, 5), SLOPES[-3]])
def test_every_label_is_one_engine_step(lengths, turns, exit_, slope):
    chain = Chain.build([mpq(x) for x in lengths], turns[:len(lengths) - 1], exit_)
    walk = _walk(chain, slope)
    for window in (chain.k - 2, chain.k):
        cm = crossing_map(chain, slope, window)
        for a, length in enumerate(cm.iet.lengths):
            _check_label(cm, walk, a, cm.starts[a] + length * mpq(1, 3))


@settings(max_examples=examples(300), deadline=None)
@given(maps())
def test_the_labels_tile_the_line(spec):
    chain, slope, window = spec
    cm = crossing_map(chain, slope, window)
    iet, n = cm.iet, len(cm.letters)
    assert sorted(iet.top) == list(range(n))
    assert sorted(iet.bottom) == list(range(n))
    assert all(length > 0 for length in iet.lengths)
    zero = 0 * as_number(1, _field(slope))
    total = sum(iet.lengths, zero)
    for order, starts in ((iet.top, cm.starts), (iet.bottom, cm.images)):
        at = zero
        for a in order:
            assert starts[a] == at
            at += iet.lengths[a]
        assert at == total
    holes = [a for a in range(n) if cm.letters[a].outcome is not None]
    assert sum((iet.lengths[a] for a in holes), zero) == cm.prefix
    # the holes, and only they, land in [0, prefix): the gaps
    for a in range(n):
        assert (cm.images[a] < cm.prefix) == (a in holes)
    # glued in line order: the holes' images follow the holes' order on the line
    assert [cm.images[a] for a in holes] == sorted(cm.images[a] for a in holes)
    assert cm.position(mpq(1, 2), "up") < cm.prefix
    assert cm.position(mpq(1, 2), "down") < cm.prefix
    # a whole chain loses its runs through its openings, a window also through its end
    if window == chain.k:
        assert any(cm.letters[a].outcome in ("exit", "returned") for a in holes)
    else:
        assert any(cm.letters[a].outcome == "window" for a in holes)


def _first_hole(cm: CrossingMap, x):
    """The labels from ``x`` to the first hole: (letters, passed a label's end point)."""
    letters, edge = [], False
    while len(letters) < MAX_LETTERS:
        a, y = _image(cm, x)
        edge = edge or x == cm.starts[a]
        letters.append(cm.letters[a])
        if cm.letters[a].outcome is not None:
            return letters, edge
        x = y
    return None, edge


@settings(max_examples=examples(400, fast=20), deadline=None)
@given(maps(), st.data())
def test_the_first_hole_is_the_run(spec, data):
    chain, slope, window = spec
    heading = data.draw(st.sampled_from(["up", "down"]))
    y0 = _fraction(data.draw)
    if isinstance(slope, Algebraic) and data.draw(st.booleans()):
        y0 = y0 * mpq(1, 2) + slope * mpq(1, 8)   # a height in the slope's field
        assume(0 < y0 < 1)
    cm = crossing_map(chain, slope, window)
    letters, edge = _first_hole(cm, cm.position(y0, heading))
    assume(letters is not None and not edge)
    legs = [(1, "forward")]
    for letter in letters:
        legs += letter.legs
    if letters[-1].outcome == "window":
        # the run goes on past the window: the engine's first steps are the letters
        walk = _walk(chain, slope)
        one = as_number(1, _field(slope))
        state, rec = (0, 0, 0 * one, y0 * one, 1, 1 if heading == "up" else -1), _Steps()
        for _ in letters:
            kind, _, state = _step(walk, rec, state, False)
            assert kind == _CROSS
        assert state[0] == window
        assert rec.bounces == sum(x.bounces for x in letters)
        assert tuple(legs) == ((1, "forward"), *_expected_legs((1, "forward"), rec.legs))
        return
    ref = run(chain, EntranceStart(y0, slope, heading), budget=MAX_LETTERS + 10,
              accelerate=False)
    assert ref.outcome is not Outcome.CORNER          # a corner hit starts on an end point
    assert ref.outcome.value == letters[-1].outcome
    assert ref.crossings == len(letters) - 1
    assert ref.bounces == sum(letter.bounces for letter in letters)
    assert tuple(ref.itinerary) == tuple(legs)


def test_the_entrance_leads_the_line_and_measures_one():
    chain = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                        ["right", "right", "left", "right"])
    for slope in (mpq(1, 612028), SLOPES[-1]):
        for window in (1, 3, 5):
            cm = crossing_map(chain, slope, window)
            one = as_number(1, _field(slope))
            assert cm.position(mpq(1, 4), "up") == mpq(1, 4) * one   # tau = +1: w runs with it
            assert cm.position(mpq(1, 4), "down") == one + mpq(3, 4) * one
            assert cm.state(cm.position(mpq(1, 4), "down"))[3] == mpq(1, 4) * one
            assert cm.prefix >= 2 * one


def test_a_window_outside_the_chain_is_refused():
    chain = Chain.build([mpq(3), mpq(2)], ["left"])
    for window in (0, 3):
        with pytest.raises(InvalidInput, match="window"):
            crossing_map(chain, mpq(1, 3), window)


@settings(max_examples=examples(150), deadline=None)
@given(st.one_of(chains(max_k=12), chains(max_k=12, coarse=True), periodic()),
       st.sampled_from(SLOPES), st.data())
def test_the_windows_chain_gives_the_whole_chains_map(chain, slope, data):
    """crossing_map builds on window_chain (the first window + REACH segments) and shares
    the symbolic steps between windows: the map must be the one built on the whole chain,
    from scratch."""
    from solver.engine.induction.crossing_map import REACH, _build, window_chain

    window = data.draw(st.integers(1, chain.k))
    short = window_chain(chain, window)
    assert short.k == min(chain.k, window + REACH)
    if short.k < chain.k:
        assert short.lengths == chain.lengths[:short.k]
    for w in sorted({max(1, window // 2), window}):   # the smaller window fills the cache
        shared = crossing_map(chain, slope, w)
    whole = _build(chain, slope, window, {})
    assert shared.iet == whole.iet
    assert shared.letters == whole.letters
    assert shared.prefix == whole.prefix
    assert shared.starts == whole.starts
    assert shared.images == whole.images
