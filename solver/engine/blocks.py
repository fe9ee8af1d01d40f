"""Shared blocks: a long itinerary as a straight-line program (a grammar of rules).

The run form (:mod:`solver.engine.itinerary`) states a repeated *period* once; the
itinerary of an irrational slope is quasi-periodic (Sturmian-like: no large powers),
so runs barely compress it.  Here a repeated *sub-sequence* is stated once, as a rule,
and referred to: ``{"rule": i, "shift": s}`` stands for rule ``i``'s legs with ``s``
added to every segment number (a block of a staircase met again ``s`` pipes further on
is the same rule).  Rule ``i``'s items are legs, runs and references to rules ``< i``
only, so the expansion terminates: :func:`expand` is the whole definition, in ten
lines (docs/model.md, "A long itinerary", states it the same way).

The construction (:func:`shared_blocks`) compresses after the fact, by
*recompression* (Jeż, "Recompression: a simple and powerful technique for word
equations", 2013; the grammar form in "Approximation of grammar-based compression via
recompression", 2015), over the items of the run form, at every depth:

1. **Relative symbols.**  Item ``t`` is written relative to the last segment of item
   ``t - 1`` (``0`` before the first): its *shape* is the item with that segment
   subtracted, and its *displacement* ``D`` is its own last segment in the shape.  The
   expansion of the sequence is each shape expanded at the sum of the displacements
   before it, so equal shapes are one symbol wherever they occur, whatever the shift.
   A run repeated ``m > 1`` times is one symbol ``(body, m, shift)``, its body (its
   items, relative to the same segment) a sequence of its own: the top level and the
   bodies are compressed together, one split of the symbols for all of them in step 3,
   so that a block met in two runs (or in a run and outside) is one rule.
2. **Blocks.**  A maximal repetition ``a^k`` (``k >= 2``) of one symbol becomes the symbol
   ``(a, k)``: the run ``[[a], k, D(a)]``, of displacement ``k * D(a)``.
3. **Pairs.**  The symbols are split into a left set and a right set, greedily (each,
   in order of first use, opposite the heavier side among its neighbours already placed:
   so at least half the adjacent pairs are split), and oriented so that at least a
   quarter of the pairs fall from left to right; every adjacent ``ab`` with ``a`` left
   and ``b`` right becomes the symbol ``(a, b)``, of displacement ``D(a) + D(b)``.  Two
   such pairs never overlap (a symbol is not both left and right), and whether ``ab`` is
   paired depends on ``a`` and ``b`` alone, so equal sub-sequences are compressed alike
   except at their two ends: that local consistency is what makes repeated sub-sequences
   share rules.
4. Steps 2 and 3 repeat until one symbol is left.  After step 2 no two neighbours are
   equal, so each round replaces a quarter of the pairs at least and shortens the
   sequence by about a quarter: ``O(log n)`` rounds of ``O(n)`` work; the grammar is
   within a factor ``O(log n)`` of the smallest one (Jeż 2015).  Sturmian codings have
   small grammars (about the logarithm of their length for bounded partial quotients:
   their substitutive structure), so the rules stay few (``tests/unit/test_blocks.py``:
   82,918 legs of the Fibonacci word, 18 rules).
5. **Inlining.**  A symbol used once (counted through the symbols that are themselves
   inlined) is written in place; only symbols used at least twice become rules.  Rules
   are numbered in an order that puts a symbol after the symbols it holds (a depth-first
   walk from the top level), so a rule refers only to earlier ones.

Exactness: every step replaces a sub-sequence of symbols by one symbol whose expansion
(at the same offset) is that sub-sequence's (a run's body included, expanded at the
run's offset plus ``j * shift`` in repetition ``j``), and inlining writes a symbol's expansion
in place; the expansion of the answer is therefore the plain itinerary, always (checked
against the reference engine in ``tests/property/test_blocks.py``).

:func:`itinerary_json` chooses: the rule form only for an itinerary whose run form has
more than ``SHARE_FROM`` items, and only when it is the smaller in compact JSON bytes
(by a bound that spares writing the run form out).
"""

from __future__ import annotations

import collections
import itertools
import json
import operator
from collections.abc import Iterator, Sequence
from typing import Any

from solver.engine.itinerary import FLAT_ITINERARY_MAX, Itinerary, Leg, Run

__all__ = ["LEG_BYTES", "RUN_BYTES", "SHARE_FROM", "expand", "itinerary_json", "itinerary_members",
           "shared_blocks"]

SHARE_FROM = 2_000
"""Items (legs and runs, at every depth) of the run form up to which it is sent as it is."""

LEG_BYTES, RUN_BYTES = 13, 7
"""The fewest bytes of a leg and of a run's brackets and numbers in compact JSON."""

_LEG, _RUN, _BLOCK, _PAIR = 0, 1, 2, 3


class _Grammar:
    """Symbols as integers; ``kind``, ``a``, ``b`` and ``disp`` per symbol.

    A leg symbol has ``a`` the segment (relative) and ``b`` the direction; a run symbol
    ``a`` the index of its body in ``bodies`` and ``b`` the pair ``(m, shift)``; a block
    ``a`` the symbol and ``b`` the count; a pair ``a`` and ``b`` its two symbols.
    ``bodies[0]`` is the itinerary's top level, the others the bodies of its runs.
    """

    __slots__ = ("a", "b", "bodies", "disp", "interned", "kind")

    def __init__(self) -> None:
        self.kind: list[int] = []
        self.a: list[Any] = []
        self.b: list[Any] = []
        self.disp: list[int] = []
        self.interned: dict[Any, int] = {}
        self.bodies: list[list[int]] = [[]]

    def symbol(self, kind: int, a: Any, b: Any, disp: int, key: Any) -> int:
        found = self.interned.get(key)
        if found is not None:
            return found
        self.interned[key] = sym = len(self.kind)
        self.kind.append(kind)
        self.a.append(a)
        self.b.append(b)
        self.disp.append(disp)
        return sym

    def terminals(self, items: Sequence[Any], prev: int, seq: list[int]) -> int:
        """Append ``items`` to ``seq`` as relative symbols (step 1), the first relative to
        segment ``prev``; return the last segment.  A run repeated once is its items; a
        run repeated more is a symbol whose body (its items, relative to ``prev`` as
        well) is a sequence of its own, compressed with the others."""
        interned = self.interned
        for item in items:
            if type(item) is tuple:
                seg, way = item
                key = (seg - prev, way)
                sym = interned.get(key)
                seq.append(sym if sym is not None else
                           self.symbol(_LEG, seg - prev, way, seg - prev, key))
                prev = seg
            elif item.m == 1:
                prev = self.terminals(item.items, prev, seq)
            else:
                body: list[int] = []
                self.terminals(item.items, prev, body)
                shape = (_RUN, tuple(body), item.m, item.shift)
                sym = interned.get(shape)
                if sym is None:
                    self.bodies.append(body)
                    sym = self.symbol(_RUN, len(self.bodies) - 1, (item.m, item.shift),
                                      item.last[0] - prev, shape)
                seq.append(sym)
                prev = item.last[0]
        return prev

    def blocks(self, seq: list[int]) -> list[int]:
        """Step 2: every maximal ``a^k``, ``k >= 2``, as the symbol ``(a, k)``."""
        if not any(map(operator.eq, seq, seq[1:])):
            return seq                      # no repetition (the common case, at C speed)
        # the starts of the maximal repetitions, and the end
        starts = [0, *(i for i, (x, y) in enumerate(itertools.pairwise(seq), 1) if x != y),
                  len(seq)]
        return [seq[i] if j - i == 1 else self.block(seq[i], j - i)
                for i, j in itertools.pairwise(starts)]

    def block(self, a: int, k: int) -> int:
        return self.symbol(_BLOCK, a, k, k * self.disp[a], (_BLOCK, a, k))

    def pairs(self, seqs: list[list[int]]) -> list[list[int]]:
        """Step 3: the pairs from the left set to the right set, each as one symbol (one
        split of the symbols for all the sequences, so that they share pairs)."""
        weight: collections.Counter[tuple[int, int]] = collections.Counter()
        for seq in seqs:
            weight.update(itertools.pairwise(seq))
        near: dict[int, list[tuple[int, int]]] = {}     # neighbours, either side
        for (a, b), w in weight.items():
            near.setdefault(a, []).append((b, w))
            near.setdefault(b, []).append((a, w))
        left: dict[int, bool] = {}          # symbol -> in the left set; in order of first use
        for c in dict.fromkeys(itertools.chain.from_iterable(seqs)):
            # opposite the heavier side met so far: half of all pairs are split
            to_left = sum(w for x, w in near.get(c, ()) if left.get(x) is True)
            to_right = sum(w for x, w in near.get(c, ()) if left.get(x) is False)
            left[c] = to_right >= to_left
        forward = sum(w for (a, b), w in weight.items() if left[a] and not left[b])
        backward = sum(w for (a, b), w in weight.items() if left[b] and not left[a])
        if backward > forward:              # the other orientation pairs more
            left = {c: not v for c, v in left.items()}
        disp = self.disp
        made = {(a, b): self.symbol(_PAIR, a, b, disp[a] + disp[b], (_PAIR, a, b))
                for a, b in weight if left[a] and not left[b]}
        out = []
        for seq in seqs:
            # pair[i]: the symbol of (seq[i], seq[i+1]) if it is paired; pairs never
            # overlap, so item i is kept (as itself or its pair) unless item i - 1 paired it
            pair = [made.get(ab) for ab in itertools.pairwise(seq)]
            pair.append(None)
            out.append([a if p is None else p
                        for a, p, taken in zip(seq, pair, itertools.chain((None,), pair))
                        if taken is None])
        return out

    def children(self, s: int) -> Sequence[int]:
        kind = self.kind[s]
        if kind == _LEG:
            return ()
        if kind == _RUN:
            return self.bodies[self.a[s]]
        if kind == _BLOCK:
            return (self.a[s],)
        return (self.a[s], self.b[s])

    def order(self) -> list[int]:
        """The symbols reached from the top level, each after the symbols it holds."""
        done: set[int] = set()
        out: list[int] = []
        for root in self.bodies[0]:
            if root in done:
                continue
            stack = [(root, iter(self.children(root)))]
            done.add(root)
            while stack:
                s, rest = stack[-1]
                for c in rest:
                    if c not in done:
                        done.add(c)
                        stack.append((c, iter(self.children(c))))
                        break
                else:
                    stack.pop()
                    out.append(s)
        return out

    def uses(self, order: Sequence[int]) -> dict[int, int]:
        """How many times each symbol is written: at the top level, or in a rule (step 5);
        ``order`` puts a symbol after those it holds, so in reverse it meets a symbol
        after every symbol that holds it."""
        count: dict[int, int] = dict.fromkeys(order, 0)
        for s in self.bodies[0]:
            count[s] += 1
        for s in reversed(order):
            share = 1 if count[s] >= 2 and self.kind[s] != _LEG else count[s]
            for c in self.children(s):          # a rule is written once
                count[c] += share
        return count


def shared_blocks(itinerary: Itinerary) -> tuple[list[list[Any]], list[list[Any]]]:
    """``(runs, rules)``: the itinerary as one top-level run and its rule table.

    ``runs`` is ``[[items, 1, 0]]``; an item is a leg, a run or ``{"rule": i, "shift": s}``
    (module docstring); its expansion with ``rules`` is ``itinerary``'s legs.
    """
    g = _Grammar()
    g.terminals(itinerary.runs, 0, g.bodies[0])
    seqs = g.bodies
    while any(len(seq) > 1 for seq in seqs):
        shorter = g.pairs([g.blocks(seq) for seq in seqs])
        if sum(map(len, shorter)) == sum(map(len, seqs)):   # not met: a round pairs a
            break                                          # quarter of the pairs at least
        seqs = shorter
    g.bodies = seqs
    order = g.order()
    count = g.uses(order)
    index: dict[int, int] = {}
    for s in order:                         # a rule refers only to rules before it
        if count[s] >= 2 and g.kind[s] != _LEG:
            index[s] = len(index)
    rules: list[list[Any]] = []

    def write(s: int, off: int, out: list[Any], define: bool = False) -> None:
        kind = g.kind[s]
        if not define and s in index:
            out.append({"rule": index[s], "shift": off})
        elif kind == _LEG:
            out.append([g.a[s] + off, g.b[s]])
        elif kind == _RUN:
            m, shift = g.b[s]
            out.append([write_all(g.bodies[g.a[s]], off), m, shift])
        elif kind == _BLOCK:
            out.append([write_all((g.a[s],), off), g.b[s], g.disp[g.a[s]]])
        else:
            write(g.a[s], off, out)
            write(g.b[s], off + g.disp[g.a[s]], out)

    def write_all(seq: Sequence[int], off: int) -> list[Any]:
        out: list[Any] = []
        for s in seq:
            write(s, off, out)
            off += g.disp[s]
        return out

    for s in index:                         # in order: a rule refers to earlier ones
        body: list[Any] = []
        write(s, 0, body, define=True)
        rules.append(body)
    return [[write_all(g.bodies[0], 0), 1, 0]], rules


def expand(runs: Sequence[Any], rules: Sequence[Any] = (), off: int = 0
           ) -> Iterator[tuple[int, str]]:
    """The plain legs of ``runs`` (a list of items: legs, runs, rule references), lazily."""
    for item in runs:
        if isinstance(item, dict):
            yield from expand(rules[item["rule"]], rules, off + item["shift"])
        elif isinstance(item[0], int):
            yield item[0] + off, item[1]
        else:
            for j in range(item[1]):
                yield from expand(item[0], rules, off + j * item[2])


def _counts(runs: Sequence[Run]) -> tuple[int, int]:
    """``(legs, runs)``: the items of the run form, at every depth."""
    legs = count = 0
    for run in runs:
        count += 1
        for item in run.items:
            if type(item) is tuple:
                legs += 1
            else:
                more = _counts((item,))  # type: ignore[arg-type]
                legs, count = legs + more[0], count + more[1]
    return legs, count


def itinerary_json(itinerary: Itinerary) -> dict[str, Any]:
    """The answer's members for a long itinerary: ``itinerary_length``, ``itinerary_runs``
    and, when shared blocks make it smaller, ``itinerary_rules`` (module docstring).

    The rule form is taken for a run form of more than ``SHARE_FROM`` items (legs and
    runs, at every depth) when its compact JSON is shorter than ``LEG_BYTES`` bytes per
    leg and ``RUN_BYTES`` per run of the run form: each takes at least that many
    (``[1,"forward"]``; ``[[`` and ``],2,0]`` around a run's items), so the rule form is
    then the shorter, and the run form need not be written out to know it.
    """
    out: dict[str, Any] = {"itinerary_length": len(itinerary)}
    legs, runs_count = _counts(itinerary.runs)
    if legs + runs_count > SHARE_FROM:
        runs, rules = shared_blocks(itinerary)
        least = LEG_BYTES * legs + RUN_BYTES * runs_count
        if len(json.dumps([runs, rules], separators=(",", ":"))) < least:
            return {**out, "itinerary_runs": runs, "itinerary_rules": rules}
    return {**out, "itinerary_runs": itinerary.runs_json()}


def itinerary_members(legs: Sequence[Leg]) -> dict[str, Any]:
    """The itinerary's members of a decision's JSON, from any engine.

    ``{"itinerary": [[segment, direction], ...]}`` for at most ``FLAT_ITINERARY_MAX``
    legs; a longer itinerary (the accelerated engine's :class:`Itinerary`, or a plain
    tuple of the reference or joints engine) is ``{"itinerary": None}`` and the members
    of :func:`itinerary_json`.
    """
    if not isinstance(legs, Itinerary):
        if len(legs) <= FLAT_ITINERARY_MAX:
            return {"itinerary": [[seg, way] for seg, way in legs]}
        legs = Itinerary([Run(legs, 1, 0)])
    return {"itinerary": None, **itinerary_json(legs)}
