"""Pipe chains of the paper's Section 4, computed with the exact engine.

What the chain claims are checked with:

* :func:`chains` -- classes of small chains in increasing size (the paper's ``L_i >= 2``);
* :func:`pieces` -- one representative height per piece of the exact partition of
  ``y0 in (0, 1)`` (:func:`solver.partition.partition`), so "for every y0" is decided
  exactly for one chain and slope;
* :func:`path` and :func:`crossings` -- the junction crossings of one replayed trajectory,
  read off its exact bounce points: the portal, the across coordinate ``w`` in the next
  segment's frame (0 = its right-hand wall), the direction and the heading;
* :func:`end_block` and :func:`first_pass` -- one forward pass through a segment's End
  Block computed from SPEC's geometry (the corrected Table 1, with the crossing point),
  which gives the true entry state of the next segment.

Conventions (SPEC.md): segment ``R_i`` has relative slope ``r_i = s`` for odd ``i`` and
``1/s`` for even ``i``; junction ``J_i`` is open on its side ``w = 0`` for a right turn and
``w = 1`` for a left turn.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from proofs_check.replay import pipe_spec, replay
from solver.engine import Decision, EntranceStart, run
from solver.errors import ReplayMismatch, SelfIntersection
from solver.geometry import EXITS, TURNS, Chain, side_of
from solver.numbers.exact import Number, from_sympy, to_text
from solver.numbers.parse import parse_algebraic
from solver.partition import partition

__all__ = [
    "HALVES",
    "INTEGERS",
    "Crossing",
    "FirstPass",
    "Pass",
    "Piece",
    "Slope",
    "chains",
    "crossings",
    "end_block",
    "first_pass",
    "fold",
    "forward_failures",
    "path",
    "pieces",
    "rel_slope",
    "rem",
    "segments",
    "simplest_between",
    "single_pass",
    "slope",
    "spec_of",
    "witness",
]

HALVES = tuple(mpq(n, 2) for n in range(4, 9))     # 2, 5/2, ..., 4 (the paper's L_i >= 2)
INTEGERS = (mpq(2), mpq(3), mpq(4))
TRACE_CAP = 20_000


# -- classes of chains -------------------------------------------------------------------


def chains(ks: Sequence[int], values: Sequence[mpq], exits: Sequence[str] = EXITS,
           turns: Sequence[str] = TURNS) -> tuple[Chain, ...]:
    """Every valid chain with ``k in ks`` and lengths in ``values``, smallest first.

    Order: ``k``, then the total length, then the lengths, the turns and the exit.
    Self-touching chains are left out (SPEC rejects them).
    """
    return _chains(tuple(ks), tuple(values), tuple(exits), tuple(turns))


@lru_cache(maxsize=64)
def _chains(ks: tuple[int, ...], values: tuple[mpq, ...], exits: tuple[str, ...],
            turns: tuple[str, ...]) -> tuple[Chain, ...]:
    out = []
    for k in ks:
        for ls in sorted(itertools.product(values, repeat=k), key=lambda t: (sum(t), t)):
            for ts in itertools.product(turns, repeat=k - 1):
                for ex in exits:
                    try:
                        out.append(Chain.build(list(ls), list(ts), ex))
                    except SelfIntersection:
                        continue
    return tuple(out)


# -- slopes ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Slope:
    """A slope as the spec's text and the exact number the engine uses."""

    text: str
    value: Number

    @property
    def rational(self) -> bool:
        return not hasattr(self.value, "field")


@lru_cache(maxsize=64)
def slope(text: str) -> Slope:
    """``slope("3/2")``, ``slope("sqrt(6)")``: one number field per text, shared."""
    expr = parse_algebraic(text, field="slope")  # the whitelist parser, even for our own text
    value, _ = from_sympy(expr)
    return Slope(text, value)


def rel_slope(s: mpq, i: int) -> mpq:
    """The relative slope in segment ``R_i`` (1-based): ``s`` if i is odd, ``1/s`` if even."""
    return s if i % 2 == 1 else 1 / s


# -- heights of a partition --------------------------------------------------------------


@dataclass(frozen=True)
class Piece:
    """One height standing for a piece of the partition: an open interval or a point."""

    y0: Number
    outcome: str
    bounces: tuple[int, int]
    itineraries: tuple[tuple[tuple[int, str], ...], ...]
    bounds: tuple[Number, Number] | None   # the interval; None for a single height

    @property
    def rational(self) -> bool:
        return not hasattr(self.y0, "field")

    def as_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"y0": to_text(self.y0), "outcome": self.outcome}
        if self.bounds is not None:
            out["heights"] = [to_text(self.bounds[0]), to_text(self.bounds[1])]
        return out


def simplest_between(lo: Number, hi: Number) -> mpq:
    """The rational of least denominator in the open interval ``(lo, hi)``.

    >>> simplest_between(mpq(1, 3), mpq(3, 4))
    mpq(1,2)
    """
    for d in itertools.count(1):
        n = math.floor(lo * d) + 1
        if mpq(n, d) < hi:
            return mpq(n, d)
    raise AssertionError("unreachable")  # pragma: no cover


def pieces(chain: Chain, s: Slope, heading: str = "up", *, budget: int = 2_000
           ) -> tuple[Piece, ...]:
    """The exact partition of ``y0 in (0, 1)``, one :class:`Piece` per interval and point.

    Intervals stand at their simplest rational height; points at their own height
    (irrational for an irrational slope, and then no SPEC start).
    """
    return _pieces(chain, s, heading, budget)


@lru_cache(maxsize=4096)
def _pieces(chain: Chain, s: Slope, heading: str, budget: int) -> tuple[Piece, ...]:
    p = partition(chain, s.value, heading, budget=budget)
    out = [Piece(simplest_between(iv.lo, iv.hi), iv.outcome.value, iv.bounces, iv.itineraries,
                 (iv.lo, iv.hi)) for iv in p.intervals]
    out += [Piece(pt.y0, pt.decision.outcome.value, (pt.decision.bounces,) * 2,
                  (pt.decision.itinerary,), None) for pt in p.points]
    return tuple(sorted(out, key=lambda q: q.y0))


def spec_of(chain: Chain, y0: mpq, s: Slope, heading: str = "up") -> dict[str, Any]:
    return pipe_spec(list(chain.lengths), list(chain.turns), chain.exit, y0, s.text, heading)


def witness(chain: Chain, s: Slope, piece: Piece, heading: str = "up", **extra: Any
            ) -> dict[str, Any]:
    """Replay ``piece``'s height with the engine (it must give the piece's outcome)."""
    got = replay(spec_of(chain, mpq(piece.y0), s, heading), expect={piece.outcome})
    out = {k: got[k] for k in ("spec", "outcome", "bounces", "at", "at_float", "itinerary")}
    if piece.bounds is not None:
        out["heights"] = [to_text(piece.bounds[0]), to_text(piece.bounds[1])]
        out["note"] = "every y0 in these heights has this outcome (exact partition)"
    out.update(extra)
    return out


# -- itineraries -------------------------------------------------------------------------


def segments(itinerary: Sequence[tuple[int, str]]) -> tuple[int, ...]:
    """The segments visited, in order, without the turns inside a segment."""
    out: list[int] = []
    for seg, _ in itinerary:
        if not out or out[-1] != seg:
            out.append(seg)
    return tuple(out)


def single_pass(outcome: str, itinerary: Sequence[tuple[int, str]], k: int) -> bool:
    """Paper's single pass: R_1, ..., R_k in order, never back, ending at the exit."""
    return outcome == "exit" and segments(itinerary) == tuple(range(1, k + 1))


def forward_failures(outcome: str, itinerary: Sequence[tuple[int, str]], k: int,
                     which: Callable[[int], bool]) -> list[tuple[int, str]]:
    """Forward entries into a segment ``j`` with ``which(j)`` that do not leave it forward.

    Returns ``(j, how)`` with ``how`` "back" (left through its start, or ``returned``
    from R_1) or "corner" (stopped inside it).  An ``undecided`` run ends without a verdict.
    """
    seq = segments(itinerary)
    bad = []
    for t, j in enumerate(seq):
        if not (t == 0 or seq[t - 1] == j - 1) or not which(j):
            continue
        if t + 1 < len(seq):
            if seq[t + 1] != j + 1:
                bad.append((j, "back"))
        elif outcome in ("corner", "returned"):
            bad.append((j, "corner" if outcome == "corner" else "back"))
    return bad


# -- junction crossings of one trajectory ------------------------------------------------


@dataclass(frozen=True)
class Crossing:
    """The robot crossing junction ``J_portal``'s window (between R_portal and R_portal+1).

    ``w`` and ``tau`` are the across coordinate and direction in R_(portal+1)'s frame.
    """

    portal: int
    w: Number
    forward: bool
    tau: int
    point: tuple[Number, Number]

    def state(self) -> tuple[int, Number, str]:
        """The paper's global state (i, y, d)."""
        return self.portal, self.w, "+" if self.forward else "-"

    def as_json(self) -> dict[str, Any]:
        return {"junction": self.portal, "y": to_text(self.w),
                "d": "+" if self.forward else "-",
                "heading": "away from the right-hand wall" if self.tau > 0
                else "toward the right-hand wall",
                "point": [to_text(self.point[0]), to_text(self.point[1])]}


def path(chain: Chain, y0: mpq, s: Slope, heading: str = "up"
         ) -> tuple[Decision, list[tuple[Number, Number]]]:
    """Run the engine and return the polyline: start, every bounce point, final point."""
    d = run(chain, EntranceStart(mpq(y0), s.value, heading), trace_cap=TRACE_CAP)
    assert d.trace is not None
    if d.bounces > TRACE_CAP:
        raise ValueError(f"trajectory longer than {TRACE_CAP} bounces")
    points = [(mpq(0), mpq(y0)), *d.trace]
    if d.at is not None:
        points.append(d.at)
    return d, points


def crossings(chain: Chain, points: Sequence[tuple[Number, Number]],
              decision: Decision | None = None) -> tuple[Crossing, ...]:
    """Every junction crossing of the polyline, in order.

    A leg crosses portal j where it passes from one side of the line ``u' = 0`` of
    R_(j+1) to the other with ``0 < w' < 1``; a bounce exactly on the portal's end
    (the far wall's point ``(L_j, o)``) counts when the legs on either side of it lie on
    opposite sides.  With ``decision``, the count must match the engine's.
    """
    out: list[Crossing] = []
    frames = chain.frames
    locs = [[frames[j].to_local(*p) for p in points] for j in range(1, chain.k)]
    for a in range(len(points) - 1):
        found: list[tuple[Number, Crossing]] = []
        for j in range(1, chain.k):
            (ua, wa), (ub, wb) = locs[j - 1][a], locs[j - 1][a + 1]
            if (ua < 0 < ub) or (ub < 0 < ua):
                t = ua / (ua - ub)
                w = wa + t * (wb - wa)
                if 0 < w < 1:
                    pt = (points[a][0] + t * (points[a + 1][0] - points[a][0]),
                          points[a][1] + t * (points[a + 1][1] - points[a][1]))
                    found.append((t, Crossing(j, w, ub > 0, 1 if wb > wa else -1, pt)))
            elif ua == 0 and a > 0 and 0 <= wa <= 1:
                before = locs[j - 1][a - 1][0]
                if (before < 0 < ub) or (ub < 0 < before):
                    found.append((0 * ua, Crossing(j, wa, ub > 0, 1 if wb > wa else -1,
                                                   points[a])))
        out += [c for _, c in sorted(found, key=lambda tc: tc[0])]
    if decision is not None and len(out) != decision.crossings:
        raise ReplayMismatch(f"{len(out)} crossings read off the trace, the engine counted "
                             f"{decision.crossings}")
    return tuple(out)


# -- one forward pass through an End Block -----------------------------------------------


def rem(a: mpq, b: mpq) -> mpq:
    """The paper's Rem(a, b) = a - b floor(a / b)."""
    return a - b * math.floor(a / b)


def fold(z: mpq) -> mpq:
    """``1 - |(z mod 2) - 1|``: the unfolded across coordinate folded into [0, 1]."""
    return 1 - abs(rem(z, mpq(2)) - 1)


@dataclass(frozen=True)
class Pass:
    """A forward exit from an End Block: Table 1's case, the window offset, the direction.

    ``off`` is the crossing's distance from the junction's start ``u = L - 1`` (also its
    distance from the reflex corner); ``sigma`` is the along-direction when it crosses.
    """

    case: str
    off: mpq
    sigma: int


def end_block(length: mpq, r: mpq, w: mpq, tau: int, open_side: int, *, junction: bool
              ) -> Pass | None:
    """The forward pass through the last unit square of a segment, entered at ``(0, w)``.

    Computed from SPEC's geometry (nothing from the paper's conditions): ``None`` when the
    robot misses the window (goes back) or touches a corner.  In the frame mirrored so
    that the window is on ``w = 0``: ``eps_B = Rem(l0 + y r, 2r)`` heading away from it,
    ``Rem(l0 - y r, 2r)`` heading toward it, with ``l0 = L - 1``.  A junction's far end
    ``(L, o)`` lies on a straight wall, so reaching it reflects the robot into the next
    segment; for a side exit it is a corner.
    """
    y, up = (w, tau > 0) if open_side == 0 else (1 - w, tau < 0)
    l0 = length - 1
    e = rem(l0 + y * r if up else l0 - y * r, 2 * r)
    if e == 0:
        return None                                       # the reflex corner (l0, o)
    if e < r:                                             # bottom entry
        if r >= 1 + e:
            return None                                   # (L, 1) or the side first: miss
        down = 2 * r - e                                  # top, then down to the window line
        if down < 1:
            return Pass("1", down, 1)
        if down == 1:
            return Pass("1/2", mpq(1), -1) if junction else None
        off = 2 + e - 2 * r
        return Pass("2", off, -1) if off > 0 else None
    t = e - r                                             # top entry, eps_T = eps_B - s
    down = r - t
    if down < 1:
        return Pass("9", down, 1)
    if down == 1:
        return Pass("9/8", mpq(1), -1) if junction else None
    off = 2 + t - r
    return Pass("8", off, -1) if off > 0 else None


@dataclass(frozen=True)
class FirstPass:
    """The first pass predicted from :func:`end_block`: entry states and the passes.

    ``entries[i]`` is ``(w, tau)`` at R_(i+1)'s start; ``failed`` is the 1-based segment
    whose End Block (or exit face) is not left forward, or None for a single pass.
    """

    entries: tuple[tuple[mpq, int], ...]
    passes: tuple[Pass, ...]
    failed: int | None


def first_pass(chain: Chain, y0: mpq, s: mpq, heading: str = "up") -> FirstPass:
    """Follow the repaired propagation map segment by segment (rational slope)."""
    w, tau = mpq(y0), 1 if heading == "up" else -1
    entries, passes = [(w, tau)], []
    k = chain.k
    for i in range(1, k + 1):
        r, length = rel_slope(s, i), chain.lengths[i - 1]
        if i == k and chain.exit == "end":
            z = w + length / r if tau > 0 else w - length / r
            ok = z != math.floor(z)                       # not an end of the exit face
            return FirstPass(tuple(entries), tuple(passes), None if ok else i)
        side = side_of(chain.turns[i - 1]) if i < k else side_of(chain.exit)
        p = end_block(length, r, w, tau, side, junction=i < k)
        if p is None:
            return FirstPass(tuple(entries), tuple(passes), i)
        passes.append(p)
        if i == k:
            return FirstPass(tuple(entries), tuple(passes), None)
        if chain.turns[i - 1] == "right":
            w, tau = p.off, p.sigma
        else:
            w, tau = 1 - p.off, -p.sigma
        entries.append((w, tau))
    raise AssertionError("unreachable")  # pragma: no cover
