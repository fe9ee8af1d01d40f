"""A decision read off the first return of the crossing map to its gaps.

:func:`decide` builds the crossing map of the chain's first ``window`` segments
(:func:`~solver.engine.induction.crossing_map.crossing_map`), induces it onto the gaps
(:func:`~solver.engine.induction.iet.induce`) and reads the start's induced label: its
word is the pieces of the crossing map that the robot's crossing states lie in, from the
entrance to the first hole (the package docstring says why).  The fields follow:

* ``crossings``: the word's length less one (every letter but the hole ends in a crossing);
* ``bounces``: the letters' bounces, summed over the word (a fold of the grammar);
* ``itinerary``: the entrance leg, then the letters' legs in order (a letter's legs start
  after the leg of the state it starts from, so the concatenation repeats no leg); a power
  in the word is a :class:`~solver.engine.itinerary.Run`;
* ``outcome`` and ``at``: one engine step from the state the last letter starts from, at
  the start's position plus the translations of the word less its last letter.

A hole that leaves the window doubles the window.  A start on an endpoint of an induced
label (its orbit meets a corner, or an endpoint of a piece of the crossing map) is not
decided here: :func:`decide` returns None, and so it does when the induction needs more
than ``limit`` batches or the word nests deeper than :data:`DEPTH`; the caller then asks
the other engines.
"""

from __future__ import annotations

from functools import lru_cache

from solver.engine.accelerate.step import _STOP, _QuietRecorder, _step
from solver.engine.induction.crossing_map import CrossingMap, Letter, crossing_map
from solver.engine.induction.iet import Induced, induce
from solver.engine.induction.words import Word
from solver.engine.itinerary import FLAT_ITINERARY_MAX, Item, ItineraryBuilder, Run
from solver.engine.run import Decision, EntranceStart, Outcome, _global, _Walk
from solver.errors import EngineInvariant, LimitReached
from solver.geometry import Chain
from solver.numbers.exact import Number

__all__ = ["BATCHES", "DEPTH", "ITEMS", "WINDOW_FIRST", "decide"]

WINDOW_FIRST = 16
"""Segments of the first window (doubled while the robot leaves it)."""

BATCHES = 100_000
"""The induction's default limit on exact steps (Zorich batches) for one window."""

DEPTH = 100
"""The deepest nesting of powers written as runs (the itinerary's code recurses on it)."""

ITEMS = 200_000
"""The most itinerary items (legs and runs) an answer is written with (:func:`_items`)."""


def decide(chain: Chain, start: EntranceStart, *, limit: int = BATCHES,
           window: int = WINDOW_FIRST, max_window: int | None = None,
           stats: dict[str, int] | None = None) -> Decision | None:
    """The step-by-step engine's :class:`Decision` for ``start``, or None (module docstring).

    The first window has ``window`` segments; past ``max_window`` segments (default: the
    whole chain) :func:`decide` declines.  ``stats``, when given, receives the crossing
    map's ``labels``, the induction's ``batches`` (its exact steps) and ``rauzy`` steps,
    and the ``window``.
    """
    top = chain.k if max_window is None else min(chain.k, max_window)
    window = min(top, window)
    while True:
        got = _induced(chain, start.slope, window, limit)
        if got is None:
            return None
        cm, induced = got
        if stats is not None:
            stats.update(labels=len(cm.letters), batches=induced.steps,
                         rauzy=induced.rauzy, window=window)
        x = cm.position(start.y0, start.heading)
        label, _, inside = induced.iet.locate(x)
        if not inside:
            return None
        word = induced.words[label]
        if cm.letters[word.last].outcome == "window":
            if window == chain.k:
                raise EngineInvariant("a hole past the last segment")
            if window == top:
                return None
            window = min(top, 2 * window)
            continue
        return _decision(chain, start, cm, word, x)


@lru_cache(maxsize=4)
def _induced(chain: Chain, slope: Number, window: int, limit: int
             ) -> tuple[CrossingMap, Induced] | None:
    """The crossing map and its first return to the gaps (one per chain, slope, window:
    it answers every start at once)."""
    cm = crossing_map(chain, slope, window)
    try:
        return cm, induce(cm.iet, cm.prefix, limit=limit)
    except LimitReached:
        return None


def _decision(chain: Chain, start: EntranceStart, cm: CrossingMap, word: Word, x: Number
              ) -> Decision | None:
    letters = cm.letters
    items = _items(word, letters)
    if items is None:
        return None
    before = word.without_last()
    last = x if before is None else x + cm.iet.translation(before)
    walk = _Walk.at_slope(cm.chain, start.slope)  # the window's chain (window_chain)
    rec = _QuietRecorder(walk)
    kind, stop, _ = _step(walk, rec, cm.state(last), False)
    hole = letters[word.last]
    if kind != _STOP or stop[0].value != hole.outcome or rec.bounces != hole.bounces:
        raise EngineInvariant("the hole's step does not end the run as its letter says")
    outcome, i, u, w = stop
    legs = ItineraryBuilder()
    legs.visit((1, "forward"))
    legs.extend(items)
    it = legs.build()
    itinerary = tuple(it) if len(it) <= FLAT_ITINERARY_MAX else it
    bounces = word.fold(lambda a: letters[a].bounces)
    return Decision(Outcome(outcome), int(bounces), _global(walk, i, u, w),
                    word.length - 1, itinerary)  # type: ignore[arg-type]


def _items(word: Word, letters: tuple[Letter, ...]) -> list[Item] | None:
    """The word's legs as itinerary items: a concatenation written out, a power one
    :class:`~solver.engine.itinerary.Run` over its base's items, built once per base.

    The work is the items written: those of the word and of each distinct base of a power
    (a word's concatenations may share sub-words, so this can be far more than its nodes).
    Past :data:`ITEMS` of them, or :data:`DEPTH` nested runs, None: the caller declines.
    """
    size: dict[int, int] = {}
    depth: dict[int, int] = {}
    bases: dict[int, Word] = {}
    for node in word.nodes():                           # children before parents
        parts = node.children()
        if not parts:
            size[id(node)], depth[id(node)] = len(letters[node.first].legs), 0
        elif len(parts) == 2:
            left, right = parts
            size[id(node)] = size[id(left)] + size[id(right)]
            depth[id(node)] = max(depth[id(left)], depth[id(right)])
        else:
            (base,) = parts
            size[id(node)], depth[id(node)] = 1, depth[id(base)] + 1
            bases[id(base)] = base
    if depth[id(word)] > DEPTH or \
            size[id(word)] + sum(size[b] for b in bases) > ITEMS:
        return None
    bodies: dict[int, list[Item]] = {}

    def written(top: Word) -> list[Item]:
        out: list[Item] = []
        stack = [top]
        while stack:
            node = stack.pop()
            parts = node.children()
            if not parts:
                out.extend(letters[node.first].legs)
            elif len(parts) == 2:
                stack += (parts[1], parts[0])
            else:
                (base,) = parts
                body = bodies.get(id(base))
                if body is None:
                    body = bodies[id(base)] = written(base)   # nested at most DEPTH deep
                if body:
                    out.append(Run(body, node.length // base.length, 0))
        return out

    return written(word)
