"""The chain's crossing map as an exact interval exchange, with what each piece does.

The domain.  A *crossing state* is what :func:`~solver.engine.run.step_by_step` holds just
after a junction crossing, and at the entrance: ``(i, part, u, w, sigma, tau)``, split by
:func:`~solver.engine.accelerate.step._split` into a discrete part and a free coordinate.
Over the segments ``1..window`` (0-based ``0..window-1``) the discrete parts are

* ``(i, CORRIDOR, sigma=+1, tau=+-1, u=0)`` with ``w in (0, 1)``: just after crossing
  forward into R(i+1) (for ``i = 0``: the entrance);
* ``(i, END, sigma=+-1, tau, w=o)`` with ``u in (Li - 1, Li)``: just after crossing back
  into the junction Ji (``o`` its open side, ``tau`` fixed by the turn:
  :func:`~solver.engine.run._back`), for ``i < min(window, k - 1)``.

Each is a *transversal*; together they are the domain ``D``.

One *step* (:func:`~solver.engine.accelerate.step._step`) goes from a crossing state to
the next one or to an outcome.  Run on a symbolic free coordinate (an
:class:`~solver.symbolic.Affine` under a :class:`~solver.symbolic.Validity`, split by
:func:`~solver.partition.cover` where a branch boundary passes through the sample), it
gives the open intervals of a transversal on which the step takes one sequence of branches:
there it is one affine map, with one count of wall touches, one list of legs and one
outcome (a :class:`Letter`).  Corners and exact wall hits are single points between them.

Transverse measure.  Measure a transversal by the flux of the velocity ``v`` through it,
``(v x d) dx`` for a free coordinate ``x`` along the global direction ``d``, times
``sign(vx) sign(vy)``: the flow carries a transversal to the next one preserving ``v x d``
(the image's tangent differs from ``d`` by a multiple of ``v``), and a reflection in an
axis-parallel wall reverses both the cross product (it reverses the plane's orientation)
and the product of the signs of ``v``'s components, so the product of the two is kept.
In these coordinates every piece is a translation; :func:`crossing_map` checks that the
slope of each piece is exactly ``+1`` (:class:`~solver.errors.EngineInvariant` if not).
``|vx|, |vy|`` are the engine's relative slopes: ``(|v_u|, |v_w|) = (1, 1/s)`` in the
horizontal segments and ``(1/s, 1)`` in the vertical ones, so the entrance has measure 1.

Holes, gaps, the glue.  A piece is a *hole* when its step ends the run (``exit``,
``returned``) or crosses forward out of the window (``window``).  The other pieces are
carried into ``D``, injectively (the billiard map is invertible); the rest of ``D`` is the
*gaps*: the entrance, the states just after coming in through the exit, and those just
after coming back from segment ``window + 1``.  The step preserves the measure, so
``|gaps| = |holes|`` (checked exactly).  The line is laid out as ``[entrance, the other
gaps, the rest]`` and the holes, in line order, are translated onto ``[0, prefix)``, the
gaps, in line order: the map becomes a bijection of ``D`` up to finitely many points, an
interval exchange whose labels are the pieces (cut where the layout cuts a transversal).
From the entrance, the first return to ``[0, prefix)`` is the robot's run up to its first
hole: each label on the way is one step, its :class:`Letter` what the step does.

Positions.  The entrance leads the line: ``[0, 1)`` heading up (``w = y0`` at ``y0``),
``[1, 2)`` heading down (at ``2 - y0``).  A label is the half-open ``[start, start +
length)``; its left end point is a boundary point of the step (a corner, an exact wall
hit, or a cut of the layout), where the label's letter need not be what the engine does.
Every corner hit meets such an end point on the way (a whole interval never ends in a
corner); so an orbit that lands on an end point is one for the reference engine.

Cost: four transversals per junction, each cut into a few pieces (a fold's wall count
takes at most two values on a transversal, a junction square holds at most two
reflections), each piece one symbolic step: ``O(window)``.  A step from segment ``i``
reads only that segment, the turns on either side and the previous length
(:func:`_neighbourhood`), so a chain that repeats pays its symbolic steps once per kind
of segment, and the rest is arithmetic on the line.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

from solver.engine.accelerate.step import _CROSS, _join, _split, _step
from solver.engine.induction.iet import IET
from solver.engine.run import CORRIDOR, END, Outcome, _Walk
from solver.errors import EngineInvariant, InvalidInput
from solver.geometry import Chain
from solver.numbers.exact import Number
from solver.partition import cover
from solver.symbolic import Affine, Validity

__all__ = ["HOLES", "CrossingMap", "Letter", "crossing_map"]

HOLES = ("exit", "returned", "window")
"""The outcomes of a hole's step: the run ends, or it crosses forward past the window."""

Leg = tuple[int, str]


@dataclass(frozen=True)
class Letter:
    """What one piece of the crossing map does (constant on the piece)."""

    bounces: int                        # wall touches during the step (a hole: up to its outcome)
    legs: tuple[Leg, ...]               # what step_by_step appends to its itinerary during
                                        # the step (its dedup against the leg it starts on applied)
    outcome: str | None                 # None: the step ends in a crossing state in the window;
                                        # "exit", "returned": the step ends the run (a hole);
                                        # "window": it crosses forward into segment window+1
                                        # (a hole)


@dataclass(frozen=True)
class _Transversal:
    """The crossing states of one discrete part: the free coordinate in ``(lo, hi)``.

    ``kappa`` is the transverse measure per unit of the free coordinate (signed: the
    line runs with the measure, so against the coordinate where ``kappa < 0``).
    """

    disc: tuple[Any, ...]        # (i, part, sigma, tau, fixed coordinate): step._split
    lo: Number
    hi: Number
    kappa: Number
    ahead: bool = field(init=False)     # kappa > 0: the line runs with the coordinate
    size: Number = field(init=False)    # its measure

    def __post_init__(self) -> None:
        object.__setattr__(self, "ahead", self.kappa > 0)
        object.__setattr__(self, "size", abs(self.kappa) * (self.hi - self.lo))

    def offset(self, x: Number) -> Number:
        """The measure from the transversal's start (on the line) to the coordinate ``x``."""
        return self.kappa * (x - (self.lo if self.ahead else self.hi))  # type: ignore[no-any-return]

    def coordinate(self, m: Number) -> Number:
        """The free coordinate at measure offset ``m`` (the inverse of :meth:`offset`)."""
        return (self.lo if self.ahead else self.hi) + m / self.kappa  # type: ignore[no-any-return]


@dataclass(frozen=True)
class _Block:
    """A stretch ``[lo, hi)`` of a transversal's measure, laid on the line at ``start``."""

    start: Number
    transversal: int
    lo: Number
    hi: Number
    whole: bool = False     # the whole transversal (no gap in it)
    rank: int = 0           # its place along the transversal (blocks sort by it, not lo)


@dataclass(frozen=True)
class CrossingMap:
    """The crossing map of segments ``1..window`` at one slope, as an interval exchange.

    Label ``a`` starts at ``starts[a]`` on the line (``iet.top`` is ``0..n-1``: labels are
    numbered in line order) and is translated to ``images[a]``; ``letters[a]`` is what its
    step does.  ``[0, prefix)`` is the gaps, the entrance first (heading ``up``, then
    ``down``, each of measure 1).
    """

    iet: IET
    letters: tuple[Letter, ...]
    prefix: Number
    window: int
    chain: Chain = field(repr=False, compare=False)   # window_chain: what the steps read
    starts: tuple[Number, ...] = field(repr=False, compare=False)
    images: tuple[Number, ...] = field(repr=False, compare=False)
    transversals: tuple[_Transversal, ...] = field(repr=False, compare=False)
    blocks: tuple[_Block, ...] = field(repr=False, compare=False)

    def position(self, y0: Number, heading: str) -> Number:
        """The line position of ``EntranceStart(y0, slope, heading)``'s state (0 < y0 < 1)."""
        t = 0 if heading == "up" else 1
        return self._line(t, self.transversals[t].offset(y0))

    def state(self, x: Number) -> tuple[Any, ...]:
        """The engine crossing state ``(i, part, u, w, sigma, tau)`` at line position ``x``
        (strictly inside a transversal's block), in the slope's field."""
        b = self.blocks[bisect.bisect_right(self._block_starts, x) - 1]
        t = self.transversals[b.transversal]
        return _join(t.disc, t.coordinate(b.lo + (x - b.start)))

    def locate(self, st: tuple[Any, ...]) -> Number:
        """The line position of the crossing state ``st`` (the inverse of :meth:`state`);
        ``KeyError`` if its discrete part lies outside the window."""
        disc, x = _split(st)  # type: ignore[arg-type]
        t = self._index[disc[:4]]
        return self._line(t, self.transversals[t].offset(x))

    def label_at(self, x: Number) -> int:
        """The label whose (half-open) interval ``[start, start + length)`` holds ``x``."""
        return bisect.bisect_right(self.starts, x) - 1

    def _line(self, t: int, m: Number) -> Number:
        los, ids = self._by_transversal[t]
        b = self.blocks[ids[bisect.bisect_right(los, m) - 1]]
        return b.start + (m - b.lo)  # type: ignore[no-any-return]

    @property
    def _index(self) -> dict[tuple[Any, ...], int]:
        got = self.__dict__.get("_index_cache")
        if got is None:
            got = {t.disc[:4]: n for n, t in enumerate(self.transversals)}
            object.__setattr__(self, "_index_cache", got)
        return got  # type: ignore[no-any-return]

    @property
    def _block_starts(self) -> list[Number]:
        got = self.__dict__.get("_starts_cache")
        if got is None:
            got = [b.start for b in self.blocks]
            object.__setattr__(self, "_starts_cache", got)
        return got  # type: ignore[no-any-return]

    @property
    def _by_transversal(self) -> list[tuple[list[Number], list[int]]]:
        got = self.__dict__.get("_by_t_cache")
        if got is None:
            got = [([], []) for _ in self.transversals]
            order = sorted(enumerate(self.blocks),
                           key=lambda nb: (nb[1].transversal, nb[1].rank))
            for n, b in order:
                got[b.transversal][0].append(b.lo)
                got[b.transversal][1].append(n)
            object.__setattr__(self, "_by_t_cache", got)
        return got  # type: ignore[no-any-return]


def crossing_map(chain: Chain, slope: Number, window: int) -> CrossingMap:
    """The crossing map of ``chain``'s segments ``1..window`` at ``slope`` (module docstring).

    Exact: every piece comes from one symbolic engine step, every length is in the slope's
    field.  Cached for the last few ``(chain, slope, window)``.
    """
    if not 1 <= window <= chain.k:
        raise InvalidInput(f"must be in 1..{chain.k} (got {window})", field="window")
    if not slope > 0:
        raise InvalidInput("must be > 0", field="slope")
    return _cached(chain, slope, window)


@lru_cache(maxsize=4)
def _cached(chain: Chain, slope: Number, window: int) -> CrossingMap:
    return _build(window_chain(chain, window), slope, window, _seen(chain, slope))


@lru_cache(maxsize=8)
def _seen(chain: Chain, slope: Number) -> dict[tuple[Any, ...], Any]:
    """The symbolic steps and their measures by neighbourhood (:func:`_pieces`), shared by
    the windows of one chain and slope: a neighbourhood is the same in every window's
    chain (:func:`window_chain`) and a measure records whether the window ends after its
    segment, so when :func:`~solver.engine.induction.decide.decide` doubles the window,
    only the new kinds of segment take symbolic steps."""
    return {}


REACH = 3
"""Segments past the window that its steps read (through the vertices of segment ``i``,
which come from segments ``i - 2 .. i + 2``: :attr:`~solver.geometry.Chain.local_vertices`)."""


@lru_cache(maxsize=16)
def window_chain(chain: Chain, window: int) -> Chain:
    """The chain that the crossing map of ``window`` segments is built on: ``chain``'s
    first ``window + REACH`` segments (exit ``end``), or ``chain`` itself if it is no longer.

    A step from segment ``i < window`` reads segment ``i``'s length, turns and vertices,
    the previous length, and whether ``i`` is the last segment (:func:`_neighbourhood`);
    segment ``i``'s vertices are those that segments ``i - 2 .. i + 2`` define, and they
    depend on the exit only for the last one.  With ``window + REACH`` segments none of
    those is the last, so every such step, every measure and every frame is the chain's
    own, and a long chain's tables (its vertices in the slope's field) are built for the
    window only.
    """
    if window + REACH >= chain.k:
        return chain
    n = window + REACH
    return Chain.build(chain.lengths[:n], chain.turns[:n - 1], "end")


@dataclass
class _Piece:
    """One piece of the step: measure ``[lo, hi)`` of transversal ``t`` and what it does;
    unless it is a hole, it goes to transversal ``target`` translated by ``delta``."""

    t: int
    lo: Number
    hi: Number
    letter: Letter
    target: int | None
    delta: Number | None


def _build(chain: Chain, slope: Number, window: int,
           seen: dict[tuple[Any, ...], Any]) -> CrossingMap:
    walk = _Walk.at_slope(chain, slope)
    zero = walk.level[0]
    transversals = _transversals(chain, walk, window)
    index = {t.disc[:4]: n for n, t in enumerate(transversals)}
    pieces: list[_Piece] = []
    for n, t in enumerate(transversals):
        pieces += _pieces(walk, n, t, window, transversals, index, seen)
    # the images of the pieces that are not holes, per transversal; the gaps are the rest
    images: list[list[tuple[Number, Number]]] = [[] for _ in transversals]
    for p in pieces:
        if p.target is not None:
            images[p.target].append((p.lo + p.delta, p.hi + p.delta))
    gaps = [_complement(sorted(ims, key=lambda ab: ab[0]), tr.size, zero)
            for ims, tr in zip(images, transversals)]
    for entrance in (0, 1):
        if gaps[entrance] != [(zero, transversals[entrance].size)]:
            raise EngineInvariant("a step lands on the entrance")
    blocks = _layout(transversals, gaps, zero)
    prefix = sum((b - a for g in gaps for a, b in g), zero)
    hole_measure = sum((p.hi - p.lo for p in pieces if p.target is None), zero)
    if prefix != hole_measure:
        raise EngineInvariant(f"|gaps| = {prefix} but |holes| = {hole_measure}")
    return _exchange(chain, pieces, blocks, transversals, prefix, window, zero)


def _transversals(chain: Chain, walk: _Walk, window: int) -> list[_Transversal]:
    """The entrance (heading up, then down), then per segment its forward crossings and
    the back crossings into its junction."""
    zero, one = walk.level
    discs: list[tuple[Any, ...]] = [(0, CORRIDOR, 1, 1, zero), (0, CORRIDOR, 1, -1, zero)]
    for i in range(window):
        if i > 0:
            discs += [(i, CORRIDOR, 1, 1, zero), (i, CORRIDOR, 1, -1, zero)]
        if i < chain.k - 1:
            side = chain.open_sides[i]
            tau = -1 if side == 1 else 1      # run._back: left turns arrive with tau -1
            discs += [(i, END, sigma, tau, walk.level[side]) for sigma in (1, -1)]
    out: list[_Transversal] = []
    kappas: dict[tuple[Any, ...], Number] = {}
    for d in discs:
        i, part = d[0], d[1]
        lo, hi = (zero, one) if part == CORRIDOR else (walk.lengths[i] - one, walk.lengths[i])
        key = (i % 2, *d[1:4])    # what the measure depends on (see _pieces)
        kappa = kappas.get(key)
        if kappa is None:
            kappa = kappas[key] = _kappa(chain, walk, d)
        out.append(_Transversal(d, lo, hi, kappa))
    return out


def _kappa(chain: Chain, walk: _Walk, disc: tuple[Any, ...]) -> Number:
    """The transverse measure per unit of a transversal's free coordinate (module
    docstring): ``sign(vx) sign(vy) (v x d)``."""
    i, part, sigma, tau, _ = disc
    one, inverse = walk.level[1], walk.inverses[0]
    along, across = (one, inverse) if i % 2 == 0 else (inverse, one)
    f = chain.frames[i]
    vx = sigma * along * f.e_u[0] + tau * across * f.e_w[0]
    vy = sigma * along * f.e_u[1] + tau * across * f.e_w[1]
    d = f.e_w if part == CORRIDOR else f.e_u
    sign = (1 if vx > 0 else -1) * (1 if vy > 0 else -1)
    return sign * (vx * d[1] - vy * d[0])  # type: ignore[no-any-return]


class _Record:
    """The walk interface of one symbolic step: its wall touches and its legs."""

    recording = False

    def __init__(self) -> None:
        self.legs: list[Leg] = []
        self.bounces = 0
        self.i0 = 0

    def bounce(self, i: int, u: Number, w: Number) -> None:
        self.bounces += 1

    def visit(self, i: int, sigma: int) -> None:
        self.legs.append((i + 1, "forward" if sigma > 0 else "backward"))


_Raw = tuple[Any, Any, int, tuple[Leg, ...], "str | None", "tuple[Any, ...] | None"]


def _pieces(walk: _Walk, n: int, t: _Transversal, window: int,
            transversals: Sequence[_Transversal], index: dict[tuple[Any, ...], int],
            seen: dict[tuple[Any, ...], Any]) -> list[_Piece]:
    """The pieces of transversal ``n``, in its measure, with their letters and targets.

    The steps come from :func:`_steps`, taken once per neighbourhood (``seen``): a step
    from segment ``i`` reads only segment ``i``'s data and the turn it crosses, so on a
    chain that repeats, the same few symbolic steps serve every segment, and their
    measures (per neighbourhood and whether the window ends after segment ``i``).
    """
    chain, i = walk.chain, t.disc[0]
    key = _neighbourhood(chain, i, t.disc)
    raw = seen.get(key)
    if raw is None:
        raw = seen[key] = _steps(walk, t)
    # the measures too: a transversal's measure per unit depends on its segment's parity
    # and its discrete part only (a half-turn of the frame reverses v, d and both of v's
    # components, which leaves sign(vx) sign(vy) (v x d) as it is)
    near = (key, i + 1 >= window)
    measured = seen.get(near)
    if measured is None:
        measured = seen[near] = _measured(raw, i, t, window, transversals, index)
    out = []
    for m0, m1, bounces, rel, outcome, goes in measured:
        legs = tuple((i + seg, way) for seg, way in rel)
        if goes is None:
            out.append(_Piece(n, m0, m1, Letter(bounces, legs, outcome), None, None))
        else:
            di, part, sigma, tau, delta = goes
            out.append(_Piece(n, m0, m1, Letter(bounces, legs, None),
                              index[(i + di, part, sigma, tau)], delta))
    return out


def _measured(raw: list[_Raw], i: int, t: _Transversal, window: int,
              transversals: Sequence[_Transversal], index: dict[tuple[Any, ...], int]
              ) -> list[tuple[Any, ...]]:
    """The steps of ``t`` (segment ``i``) in transverse measure: each piece's measure
    ``[m0, m1)`` and, unless it is a hole, the translation ``delta`` to its target,
    checked to be a translation (slope exactly ``+1``) into the target's measure."""
    out: list[tuple[Any, ...]] = []
    for lo, hi, bounces, rel, outcome, goes in raw:
        m0, m1 = t.offset(lo), t.offset(hi)
        if m1 < m0:
            m0, m1 = m1, m0
        if goes is not None and i + goes[0] >= window:
            outcome, goes = "window", None
        if goes is None:
            out.append((m0, m1, bounces, rel, outcome, None))
            continue
        di, part, sigma, tau, a, b = goes
        u = transversals[index[(i + di, part, sigma, tau)]]
        if u.kappa * b != t.kappa:
            raise EngineInvariant(f"a piece of {t.disc[:4]} -> {u.disc[:4]} has slope "
                                  f"{u.kappa * b / t.kappa} in transverse measure, not +1")
        delta = u.offset(a + b * lo) - t.offset(lo)
        if not (m0 + delta >= 0 and m1 + delta <= u.size):
            raise EngineInvariant("a step's image leaves its transversal")
        out.append((m0, m1, bounces, rel, None, (di, part, sigma, tau, delta)))
    out.sort(key=lambda piece: piece[0])
    return out


def _neighbourhood(chain: Chain, i: int, disc: tuple[Any, ...]) -> tuple[Any, ...]:
    """Everything a step from ``disc`` in segment ``i`` reads of the chain (``_step``,
    ``_forward``, ``_back``): its parity, length and vertices, the turns on either side
    and the previous length, whether it is the first or the last segment, the exit."""
    last = i == chain.k - 1
    return (disc[1:4], i % 2, chain.lengths[i], chain.local_vertices[i], i == 0, last,
            chain.lengths[i - 1] if i else None, chain.turns[i - 1] if i else None,
            chain.exit if last else chain.turns[i])


def _steps(walk: _Walk, t: _Transversal) -> list[_Raw]:
    """The pieces of ``t`` in its free coordinate: one symbolic step each, cut by
    ``cover``; legs and the target's segment relative to ``t``'s segment, the target
    coordinate ``a + b x``."""
    one = walk.level[1]
    i, _, sigma, _, _ = t.disc
    first: Leg = (i + 1, "forward" if sigma > 0 else "backward")

    def symbolic(validity: Validity) -> tuple[Any, ...]:
        rec = _Record()
        kind, stop, after = _step(walk, rec, _join(t.disc, Affine(0 * one, one, validity)),
                                  False)
        legs: list[Leg] = []
        for leg in rec.legs:
            if leg != (legs[-1] if legs else first):
                legs.append(leg)
        rel = tuple((seg - i, way) for seg, way in legs)
        if kind != _CROSS:
            outcome = stop[0]
            if outcome not in (Outcome.EXIT, Outcome.RETURNED):
                raise EngineInvariant(f"a whole interval of states ends in {outcome.value}")
            return rec.bounces, rel, outcome.value, None
        disc, x = _split(after)
        if type(x) is not Affine or not x.b:
            raise EngineInvariant("a step's free coordinate does not move with its start")
        return rec.bounces, rel, None, (disc[0] - i, *disc[1:4], x.a, x.b)

    found, _ = cover(t.lo, t.hi, symbolic, _nothing)
    return [(lo, hi, *got) for lo, hi, got in found]


def _nothing(x: Number) -> tuple[Any, ...]:
    """What ``cover`` asks of a single point between pieces: nothing (a boundary point)."""
    return ()


def _complement(images: list[tuple[Number, Number]], size: Number, zero: Number
                ) -> list[tuple[Number, Number]]:
    """The intervals of positive length of ``[0, size)`` outside the sorted ``images``."""
    out, at = [], zero
    for a, b in images:
        if a < at:
            raise EngineInvariant("two steps' images overlap")
        if a > at:
            out.append((at, a))
        at = b
    if at < size:
        out.append((at, size))
    return out


def _layout(transversals: Sequence[_Transversal], gaps: Sequence[list[tuple[Number, Number]]],
            zero: Number) -> list[_Block]:
    """The line: the gaps (the entrance's first), then the rest of every transversal."""
    # a transversal's gap i is its block 2i + 1 along it, the rest before it 2i, the
    # rest after the last gap 2 len(gaps): ranks that sort its blocks without comparing
    spans = [(t, a, b, False, 2 * i + 1) for t, g in enumerate(gaps)
             for i, (a, b) in enumerate(g)]
    for t, (g, tr) in enumerate(zip(gaps, transversals)):
        if not g:
            spans.append((t, zero, tr.size, True, 0))
            continue
        at = zero
        for i, (a, b) in enumerate([*g, (tr.size, tr.size)]):
            if a > at:
                spans.append((t, at, a, False, 2 * i))
            at = b
    blocks, start = [], zero
    for t, a, b, whole, rank in spans:
        blocks.append(_Block(start, t, a, b, whole, rank))
        start = start + (b - a)
    return blocks


def _exchange(chain: Chain, pieces: Sequence[_Piece], blocks: Sequence[_Block],
              transversals: Sequence[_Transversal], prefix: Number, window: int,
              zero: Number) -> CrossingMap:
    """The labels: the pieces cut by the blocks, holes glued onto the gaps in line order."""
    per_t: list[list[_Block]] = [[] for _ in transversals]
    for b in blocks:
        per_t[b.transversal].append(b)
    for bs in per_t:
        bs.sort(key=lambda b: b.rank)
    los = [[b.lo for b in bs] for bs in per_t]

    def locate(t: int, m: Number) -> _Block:
        return per_t[t][bisect.bisect_right(los[t], m) - 1]

    block_of = {id(b): n for n, b in enumerate(blocks)}
    on: list[list[_Piece]] = [[] for _ in transversals]
    for p in pieces:
        on[p.t].append(p)      # in order: _measured sorts them
    # in line order: block by block, each block's pieces by their place in it; an image's
    # place is (its block, its offset there), the holes' before every block's (the gaps)
    starts: list[Number] = []
    lengths: list[Number] = []
    letters: list[Letter] = []
    images: list[Number] = []
    places: list[tuple[int, Any]] = []
    glue = zero
    for b in blocks:
        for p in on[b.transversal]:
            if b.whole:
                a, e = p.lo, p.hi
            else:
                a, e = max(p.lo, b.lo), min(p.hi, b.hi)
                if not a < e:
                    continue
            if p.target is None:
                image, place = glue, (-1, len(starts))
                glue = glue + (e - a)
            else:
                there, at = a + p.delta, per_t[p.target][0]
                if at.whole:       # _measured checked that the image is inside
                    image = at.start + there
                else:
                    at = locate(p.target, there)
                    if at.hi < e + p.delta:
                        raise EngineInvariant("a step's image crosses a gap")
                    image = at.start + (there - at.lo)
                place = (block_of[id(at)], there)
            starts.append(b.start + (a - b.lo))
            lengths.append(e - a)
            letters.append(p.letter)
            images.append(image)
            places.append(place)
    if glue != prefix:
        raise EngineInvariant("the holes do not fill the gaps")
    n = len(starts)
    bottom = sorted(range(n), key=places.__getitem__)
    _check_tiling(starts, lengths, range(n), zero)
    _check_tiling(images, lengths, bottom, zero)
    iet = IET(tuple(lengths), tuple(range(n)), tuple(bottom))
    return CrossingMap(iet, tuple(letters), prefix, window, chain, tuple(starts),
                       tuple(images), tuple(transversals), tuple(blocks))


def _check_tiling(starts: Sequence[Number], lengths: Sequence[Number], order: Sequence[int],
                  zero: Number) -> None:
    at = zero
    for a in order:
        if starts[a] != at or not lengths[a] > 0:
            raise EngineInvariant("the labels do not tile the line")
        at = at + lengths[a]
