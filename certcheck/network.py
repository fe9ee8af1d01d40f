"""An independent checker for network partitions (format ``pipechain-network-cert/1``).

``check_network(cert)`` reads the certificate of the partition of one opening's offsets
``(0, L)`` at one rational slope, and returns ``Result(accepted, reason)``.  Like
:mod:`certcheck` it imports nothing of the project: the region is rebuilt from the
certificate's own ``network`` (rectangles and openings, exact rationals), numbers are
``fractions.Fraction``, and every trajectory is replayed here, with no step read from
the certificate.

What is checked, and why it suffices for "every offset of the cover has its claimed
outcome, opening and bounce count":

1. Region.  The coordinates of every rectangle side and opening end cut the plane into a
   grid; a grid cell is in ``P`` when a rectangle holds it.  A unit grid edge with ``P``
   on exactly one side is boundary, with that side inward.  A grid point is a *corner*
   when its four quadrants are neither all in ``P`` nor none nor a straight wall (a pinch
   is one), and the ends of every opening are corners.  Each opening must be a run of
   boundary unit edges with one inward side and no corner inside (the model's rule), and
   no unit edge is in two openings.  Unit edges of one line, contiguous, with one inward
   side and one label (a wall, or an opening's name) are merged into *pieces*; so a
   piece's interior holds no corner and its ends are corners (checked).
2. Cover.  The entries alternate open pieces and points,
   ``(0, x1), x1, (x1, x2), ..., (xn, L)`` with ``0 < x1 < ... < xn < L``: every offset
   lies in exactly one entry.
3. Replay.  An entry is replayed from the start ``right_end + t*tangent`` with velocity
   ``slope*inward + heading*tangent`` (``tangent`` the inward normal turned
   counter-clockwise, ``right_end`` the opening's end least along it), with the offset
   ``t`` ranging over the entry's closed ends ``[lo, hi]`` (a point: ``lo = hi``).  The
   velocity is constant up to signs and never axis-parallel, so every coordinate of the
   path is affine in ``t`` and is carried as its pair of values at ``lo`` and ``hi``
   (:class:`Pair`; the value at the midpoint is their mean).  One flight: for each piece,
   the time ``s`` the ray meets its line and the hit's position ``h`` along it are affine.
   The midpoint chooses the piece hit first; then, on the whole entry, the chosen ``s``
   is ``> 0`` and ``h`` strictly inside the piece (a sign condition on an affine form,
   which holds on the open interval when it holds, ``>= 0``, at both closed ends and is
   not ``= 0`` at both), and no offset of the entry meets another piece first: the
   offsets where ``0 < s' < s`` and ``h'`` lies in that piece's closed extent are
   where four affine forms have signs, an interval computed exactly, and it is
   empty (:func:`_somewhere`).  So for
   every offset of the entry the open flight meets no boundary and ends inside the same
   piece: a wall reflects (one bounce, the normal component flips), an opening ends the
   run (``returned`` for the start's own opening, else ``exit``).  At a point the hit
   may be a piece's end: then it is a corner and the run stops there (``corner``).
   The outcome, opening and bounce count so derived must be the entry's claims.
4. A ``claim`` (for-all / exists over ``S``: outcome words or openings' names, an
   opening standing for reaching it) has the verdict the checked entries imply.

Bounded: at most :data:`MAX_RECTANGLES` rectangles, :data:`MAX_OPENINGS` openings, a
grid of :data:`MAX_GRID` points and :data:`MAX_COVER` entries; a replay may not take
more flights than its claimed bounces plus one, and the flights times the pieces may
not exceed :data:`MAX_WORK`.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certcheck.replay import Reject, check_verdict

__all__ = ["MAX_WORK", "NETWORK_FORMAT", "OUTCOMES", "Piece", "Region", "Unsupported",
           "check_claim", "check_network", "rational"]

NETWORK_FORMAT = "pipechain-network-cert/1"
OUTCOMES = ("exit", "returned", "corner")
MAX_RECTANGLES = 200
MAX_OPENINGS = 100
MAX_COVER = 20_001
MAX_GRID = 250_000
MAX_WORK = 500_000
"""Flights times pieces, over the whole certificate (some 40 microseconds each: a
certificate past it is unsupported, and its verdict stays unknown)."""


MAX_NUMBER_TEXT = 1_000
_RATIONAL = re.compile(r"-?[0-9]+(?:/[0-9]+)?")


class Unsupported(Exception):
    pass


def rational(text: object) -> Fraction:
    """``"3"``, ``"-7/2"`` (the solver's exact text) or an int; no exponents, so a short
    text is a small number."""
    if isinstance(text, int) and not isinstance(text, bool):
        return Fraction(text)
    if not isinstance(text, str) or len(text) > MAX_NUMBER_TEXT or \
            not _RATIONAL.fullmatch(text):
        raise Reject(f"not an exact rational of at most {MAX_NUMBER_TEXT} characters: "
                     f"{str(text)[:40]!r}")
    return Fraction(text)


@dataclass(slots=True)
class Pair:
    """An affine form in the offset, by its values at the entry's two closed ends."""

    lo: Fraction
    hi: Fraction

    def __add__(self, o: Pair) -> Pair:
        return Pair(self.lo + o.lo, self.hi + o.hi)

    def __sub__(self, o: Pair) -> Pair:
        return Pair(self.lo - o.lo, self.hi - o.hi)

    def times(self, k: Fraction) -> Pair:
        return Pair(self.lo * k, self.hi * k)

    def mid(self) -> Fraction:
        return (self.lo + self.hi) / 2

    def positive(self, what: str) -> None:
        """``> 0`` on the open interval (at a point: there)."""
        if self.lo < 0 or self.hi < 0 or (self.lo == 0 and self.hi == 0):
            raise Reject(f"{what}: need > 0")


def const(c: Fraction) -> Pair:
    return Pair(c, c)


@dataclass(frozen=True)
class Piece:
    """A maximal boundary segment on the line ``x = c`` (vertical) or ``y = c``, from
    ``lo`` to ``hi`` along it, with its label (an opening's name; None: a wall)."""

    vertical: bool
    c: Fraction
    lo: Fraction
    hi: Fraction
    label: str | None


class Region:
    """The union of the rectangles, its pieces, corners and openings (docstring, 1)."""

    def __init__(self, network: dict[str, Any]) -> None:
        rects = network["rectangles"]
        openings = network.get("openings", [])
        if not isinstance(rects, list) or not 0 < len(rects) <= MAX_RECTANGLES:
            raise Unsupported(f"between 1 and {MAX_RECTANGLES} rectangles")
        if not isinstance(openings, list) or len(openings) > MAX_OPENINGS:
            raise Unsupported(f"at most {MAX_OPENINGS} openings")
        boxes = [tuple(rational(v) for v in r) for r in rects]
        if any(len(b) != 4 or not (b[0] < b[2] and b[1] < b[3]) for b in boxes):
            raise Reject("a rectangle must be [x0, y0, x1, y1] with x0 < x1, y0 < y1")
        ends = [(o["name"], tuple(map(rational, o["from"])),
                 tuple(map(rational, o["to"]))) for o in openings]
        self.xs = sorted({b[0] for b in boxes} | {b[2] for b in boxes}
                         | {p[0] for _, a, b in ends for p in (a, b)})
        self.ys = sorted({b[1] for b in boxes} | {b[3] for b in boxes}
                         | {p[1] for _, a, b in ends for p in (a, b)})
        ix = {x: i for i, x in enumerate(self.xs)}
        iy = {y: j for j, y in enumerate(self.ys)}
        if len(self.xs) * len(self.ys) > MAX_GRID:
            raise Unsupported(f"a grid of more than {MAX_GRID} points")
        # per grid column, +1 where a rectangle starts and -1 where it ends, summed upwards
        starts = [[0] * len(self.ys) for _ in self.xs]
        for x0, y0, x1, y1 in boxes:
            for i in range(ix[x0], ix[x1]):
                starts[i][iy[y0]] += 1
                starts[i][iy[y1]] -= 1
        self.full: set[tuple[int, int]] = set()
        for i, column in enumerate(starts):
            depth = 0
            for j, step in enumerate(column):
                depth += step
                if depth:
                    self.full.add((i, j))
        self.corners = {(x, y) for i, x in enumerate(self.xs) for j, y in enumerate(self.ys)
                        if self._vertex(i, j)}
        # unit boundary edges: (vertical, line index, index along) -> inward normal
        self.inward: dict[tuple[bool, int, int], tuple[int, int]] = {}
        for i in range(len(self.xs)):
            for j in range(len(self.ys) - 1):
                right, left = self._in(i, j), self._in(i - 1, j)
                if right != left:
                    self.inward[(True, i, j)] = (1, 0) if right else (-1, 0)
        for j in range(len(self.ys)):
            for i in range(len(self.xs) - 1):
                up, down = self._in(i, j), self._in(i, j - 1)
                if up != down:
                    self.inward[(False, j, i)] = (0, 1) if up else (0, -1)
        self.label: dict[tuple[bool, int, int], str] = {}
        self.openings: dict[str, tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction],
                                       tuple[int, int]]] = {}
        for name, a, b in ends:
            self._opening(name, a, b, ix, iy)
        self.pieces = list(self._merge())

    def frame(self, name: str) -> tuple[tuple[Fraction, Fraction], tuple[int, int],
                                        tuple[int, int], Fraction]:
        """The opening's start frame (docstring, 3): its right end, tangent, inward
        normal and size; offset ``t`` starts at ``right_end + t*tangent``."""
        a, b, (nx, ny) = self.openings[name]
        tx, ty = -ny, nx
        right = min((a, b), key=lambda p: p[0] * tx + p[1] * ty)
        return right, (tx, ty), (nx, ny), abs(b[0] - a[0]) + abs(b[1] - a[1])

    def _in(self, i: int, j: int) -> bool:
        return (i, j) in self.full

    def _vertex(self, i: int, j: int) -> bool:
        ne, nw, sw, se = (self._in(i, j), self._in(i - 1, j), self._in(i - 1, j - 1),
                          self._in(i, j - 1))
        if ne == nw == sw == se:
            return False
        return not ((ne == nw and sw == se) or (ne == se and nw == sw))

    def _opening(self, name: object, a: tuple[Fraction, ...], b: tuple[Fraction, ...],
                 ix: dict[Fraction, int], iy: dict[Fraction, int]) -> None:
        if not isinstance(name, str) or not name or name in self.openings or len(name) > 64:
            raise Reject(f"opening name {name!r}: empty, too long or repeated")
        if len(a) != 2 or len(b) != 2 or a == b or (a[0] != b[0] and a[1] != b[1]):
            raise Reject(f"opening {name!r} is not an axis-parallel segment")
        vertical = a[0] == b[0]
        if vertical:
            line, span = ix[a[0]], sorted((iy[a[1]], iy[b[1]]))
            inner = [(a[0], self.ys[k]) for k in range(span[0] + 1, span[1])]
        else:
            line, span = iy[a[1]], sorted((ix[a[0]], ix[b[0]]))
            inner = [(self.xs[k], a[1]) for k in range(span[0] + 1, span[1])]
        keys = [(vertical, line, k) for k in range(span[0], span[1])]
        sides = {self.inward.get(k) for k in keys}
        inward = sides.pop() if len(sides) == 1 else None
        if inward is None or any(p in self.corners for p in inner):
            raise Reject(f"opening {name!r} is not one wall of the boundary")
        for k in keys:
            if k in self.label:
                raise Reject(f"opening {name!r} overlaps opening {self.label[k]!r}")
            self.label[k] = name
        self.corners.update(((a[0], a[1]), (b[0], b[1])))
        self.openings[name] = ((a[0], a[1]), (b[0], b[1]), inward)

    def _merge(self) -> Iterator[Piece]:
        """Contiguous unit edges of one line, inward side and label: one piece each."""
        run: list[Any] = []   # [vertical, line, from, to, inward, label]
        for key in sorted(self.inward):
            vertical, line, k = key
            tag = (self.inward[key], self.label.get(key))
            if run and (run[0], run[1], run[3], run[4]) == (vertical, line, k, tag):
                run[3] = k + 1
                continue
            if run:
                yield self._piece(run)
            run = [vertical, line, k, k + 1, tag]
        if run:
            yield self._piece(run)

    def _piece(self, run: list[Any]) -> Piece:
        vertical, line, k0, k1, (_, label) = run
        c = (self.xs if vertical else self.ys)[line]
        along = self.ys if vertical else self.xs
        for k in (k0, k1):
            if ((c, along[k]) if vertical else (along[k], c)) not in self.corners:
                raise Reject("a boundary piece ends at a point that is not a corner")
        return Piece(vertical, c, along[k0], along[k1], label)


def check_network(cert: dict[str, Any]) -> tuple[bool, str]:
    """``(accepted, reason)`` for the certificate (module docstring)."""
    return answer(_check, cert)


def answer(check: Callable[[dict[str, Any]], str], cert: dict[str, Any]) -> tuple[bool, str]:
    """``(accepted, reason)``: ``check``'s reason, or why it rejected (or could not read)
    the certificate; shared by the network checkers."""
    try:
        return True, check(cert)
    except Unsupported as exc:
        return False, f"unsupported: {exc}"
    except Reject as exc:
        return False, f"rejected: {exc}"
    except (KeyError, IndexError, TypeError, ValueError, ZeroDivisionError,
            AttributeError) as exc:
        return False, f"rejected: malformed ({type(exc).__name__}: {exc})"


def read_start(cert: dict[str, Any], fmt: str) -> tuple[Region, str, str]:
    """The certificate's format checked, its region rebuilt, its opening and heading read;
    shared by the network checkers."""
    if cert.get("format") != fmt:
        raise Reject(f"format must be {fmt!r}")
    region = Region(cert["network"])
    name, heading = cert["opening"], cert["heading"]
    if name not in region.openings:
        raise Reject(f"no opening named {name!r}")
    if heading not in ("up", "down"):
        raise Reject("heading must be up or down")
    return region, name, heading


def _check(cert: dict[str, Any]) -> str:
    region, name, heading = read_start(cert, NETWORK_FORMAT)
    slope = rational(cert["slope"])
    if slope <= 0:
        raise Reject("the slope must be positive")
    right, (tx, ty), (nx, ny), size = region.frame(name)
    h = 1 if heading == "up" else -1
    velocity = (slope * nx + h * tx, slope * ny + h * ty)
    cover = cert["cover"]
    if not isinstance(cover, list) or len(cover) % 2 != 1 or len(cover) > MAX_COVER:
        raise Reject(f"cover must alternate pieces and points (at most {MAX_COVER}), "
                     "starting and ending with a piece")
    budget = [MAX_WORK]
    prev = Fraction(0)
    reached: list[tuple[str, str | None]] = []
    for j, entry in enumerate(cover):
        if j % 2 == 0:
            lo, hi = rational(entry["from"]), rational(entry["to"])
            if lo != prev or not lo < hi:
                raise Reject(f"cover[{j}]: piece ({lo}, {hi}) does not continue at {prev}")
            prev = hi
        else:
            lo = hi = rational(entry["offset"])
            if lo != prev:
                raise Reject(f"cover[{j}]: point {lo} is not the end {prev} of the piece "
                             "before")
        claimed = (entry["outcome"], entry.get("opening"), entry["bounces"])
        if not isinstance(claimed[2], int) or isinstance(claimed[2], bool) or claimed[2] < 0:
            raise Reject(f"cover[{j}]: bounces must be a non-negative integer")
        start = (const(right[0]) + Pair(lo * tx, hi * tx), const(right[1]) + Pair(lo * ty, hi * ty))
        try:
            got = _replay(region, name, start, velocity, lo == hi, claimed[2], budget)
        except Reject as exc:
            raise Reject(f"cover[{j}]: {exc}") from None
        if got != claimed:
            raise Reject(f"cover[{j}]: replay gives {got}, claimed {claimed}")
        reached.append((entry["outcome"], entry.get("opening")))
    if prev != size:
        raise Reject(f"the last piece does not end at the opening's size {size}")
    if "claim" in cert:
        check_claim(cert["claim"], reached, set(region.openings))
    return (f"{len(cover) // 2 + 1} pieces and {len(cover) // 2} points checked "
            f"({MAX_WORK - budget[0]} flight-piece checks)")


def _replay(region: Region, came_in: str, start: tuple[Pair, Pair],
            velocity: tuple[Fraction, Fraction], point: bool, claimed: int,
            budget: list[int]) -> tuple[str, str | None, int]:
    """Outcome, opening reached and bounces of every offset of the entry (docstring, 3)."""
    (x, y), (vx, vy) = start, velocity
    bounces = 0
    while bounces <= claimed:
        budget[0] -= len(region.pieces)
        if budget[0] < 0:
            raise Unsupported(f"more than {MAX_WORK} flight-piece checks")
        hits = [hit for p in region.pieces if (hit := _flight(p, x, y, vx, vy))]
        first = min((hit for hit in hits if hit[1].lo + hit[1].hi > 0
                     and 2 * hit[0].lo <= hit[2].lo + hit[2].hi <= 2 * hit[0].hi),
                    key=lambda hit: hit[1].lo + hit[1].hi, default=None)
        if first is None:
            raise Reject("the path leaves the region")
        p, s, along = first
        s.positive("the flight's time")
        at_end = along.mid() in (p.lo, p.hi)
        if at_end and not point:
            raise Reject(f"the midpoint's path meets the corner at {along.mid()} of a piece")
        latest = max(s.lo, s.hi)
        for q, sq, aq in hits:
            # a cheap necessary condition first (each form lies between its end values)
            if q is p or max(sq.lo, sq.hi) <= 0 or min(sq.lo, sq.hi) >= latest or \
                    max(aq.lo, aq.hi) < q.lo or min(aq.lo, aq.hi) > q.hi:
                continue
            if _somewhere(point, (sq, True), (s - sq, True), (aq - const(q.lo), False),
                          (const(q.hi) - aq, False)):
                raise Reject("the flight meets another piece first, for some offset")
        if at_end:
            return "corner", None, bounces
        (along - const(p.lo)).positive("the hit after the piece's start")
        (const(p.hi) - along).positive("the hit before the piece's end")
        if p.label is not None:
            return ("returned" if p.label == came_in else "exit"), p.label, bounces
        bounces += 1
        if p.vertical:
            x, y, vx = const(p.c), along, -vx
        else:
            x, y, vy = along, const(p.c), -vy
    raise Reject(f"more than the claimed {claimed} bounces")


def _flight(p: Piece, x: Pair, y: Pair, vx: Fraction, vy: Fraction
            ) -> tuple[Piece, Pair, Pair] | None:
    """The time the ray from ``(x, y)`` meets the line of ``p``, and where along it; None
    when that time is ``<= 0`` at both ends (the line is behind: never hit, nor first)."""
    across, v = (x, vx) if p.vertical else (y, vy)
    if (p.c <= across.lo and p.c <= across.hi) if v > 0 else \
            (p.c >= across.lo and p.c >= across.hi):
        return None
    if p.vertical:
        s0, s1 = (p.c - x.lo) / vx, (p.c - x.hi) / vx
        return p, Pair(s0, s1), Pair(y.lo + s0 * vy, y.hi + s1 * vy)
    s0, s1 = (p.c - y.lo) / vy, (p.c - y.hi) / vy
    return p, Pair(s0, s1), Pair(x.lo + s0 * vx, x.hi + s1 * vx)


def _somewhere(point: bool, *conditions: tuple[Pair, bool]) -> bool:
    """Whether some offset of the entry meets every condition ``f > 0`` (strict) or
    ``f >= 0``.  On the open interval, with ``t = lo + u (hi - lo)`` and ``0 < u < 1``,
    each condition on the affine ``f`` is a half-line of ``u``: their meet is an interval,
    empty or not, computed exactly."""
    if point:
        return all(f.lo > 0 or (f.lo == 0 and not strict) for f, strict in conditions)
    low, low_open, high, high_open = Fraction(0), True, Fraction(1), True
    for f, strict in conditions:
        slope = f.hi - f.lo
        if slope == 0:
            if f.lo < 0 or (f.lo == 0 and strict):
                return False
            continue
        root = -f.lo / slope   # f(u) = f.lo + u * slope vanishes at u = root
        if slope > 0 and (root > low or (root == low and strict)):
            low, low_open = root, strict
        elif slope < 0 and (root < high or (root == high and strict)):
            high, high_open = root, strict
    return low < high or (low == high and not low_open and not high_open)


def check_claim(claim: dict[str, Any], reached: list[tuple[str, str | None]],
                names: set[str], undecided: bool = False) -> None:
    """The claim's verdict is the one the checked ``(outcome, opening)`` pairs give (an
    opening in ``S`` stands for reaching it); with ``undecided`` parts of the domain, a
    verdict that needs all of it (for-all proved, exists refuted) must be ``unknown``."""
    wanted = set(claim["outcomes"])
    if claim["quantifier"] not in ("for-all", "exists"):
        raise Reject("claim quantifier must be for-all or exists")
    if not wanted or not wanted <= set(OUTCOMES) | names:
        raise Reject("claim outcomes must be outcome words or openings' names")
    inside = [o in wanted or (n is not None and n in wanted and n not in OUTCOMES)
              for o, n in reached]
    if undecided and (all(inside) if claim["quantifier"] == "for-all" else not any(inside)):
        if claim["verdict"] != "unknown":
            raise Reject(f"claim verdict {claim['verdict']!r}, but part of the domain is "
                         "undecided: unknown")
        return
    check_verdict(claim, inside)
