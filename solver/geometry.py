"""The chain polygon of SPEC.md: segments R1..Rk of width 1, junctions, openings, corners.

Each segment Ri has a *frame*: an origin and two axis vectors, ``e_u`` along the
direction of travel and ``e_w`` across it, pointing left (counter-clockwise from
``e_u``).  In its frame Ri is ``[0, Li] x [0, 1]``; ``w = 0`` is its right-hand wall.
For i < k the last unit square ``[Li - 1, Li] x [0, 1]`` is the junction Ji, and
R(i+1) is glued to the side of Ji that the turn points to.

The frame change at a turn (derived once, used by the engine and by drawing):

* left:  ``u' = w - 1``,       ``w' = Li - u``        (R(i+1) on the side ``w = 1``)
* right: ``u' = -w``,          ``w' = u - (Li - 1)``  (R(i+1) on the side ``w = 0``)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import Literal

from gmpy2 import mpq

from solver.errors import InvalidChain, SelfIntersection

__all__ = ["EXITS", "TURNS", "Chain", "Frame", "side_of"]

Turn = Literal["left", "right"]
Exit = Literal["end", "left", "right"]
TURNS: tuple[str, ...] = ("left", "right")
EXITS: tuple[str, ...] = ("end", "left", "right")
MAX_SEGMENTS = 100_000

Vec = tuple[mpq, mpq]


def side_of(turn: str) -> int:
    """The wall ``w`` value of a side: 1 for "left", 0 for "right"."""
    return 1 if turn == "left" else 0


@dataclass(frozen=True)
class Frame:
    """Local coordinates of one segment: global = origin + u * e_u + w * e_w."""

    origin: Vec
    e_u: tuple[int, int]
    e_w: tuple[int, int]

    def to_global(self, u: object, w: object) -> tuple[object, object]:
        ox, oy = self.origin
        return (ox + u * self.e_u[0] + w * self.e_w[0],  # type: ignore[operator]
                oy + u * self.e_u[1] + w * self.e_w[1])  # type: ignore[operator]

    def to_local(self, x: object, y: object) -> tuple[object, object]:
        dx, dy = x - self.origin[0], y - self.origin[1]  # type: ignore[operator]
        return (dx * self.e_u[0] + dy * self.e_u[1],
                dx * self.e_w[0] + dy * self.e_w[1])


@dataclass(frozen=True)
class Chain:
    """A validated pipe chain. Build it with :meth:`Chain.build`, which names bad fields."""

    lengths: tuple[mpq, ...]
    turns: tuple[str, ...]
    exit: str = "end"

    @classmethod
    def build(cls, lengths: Sequence[mpq], turns: Sequence[str], exit: str = "end") -> Chain:
        """Validate and build; a chain seen recently is served from a small cache."""
        try:
            key = (tuple(mpq(x) for x in lengths), tuple(turns), exit)
            hash(key)
        except (TypeError, ValueError):
            return cls._build(lengths, turns, exit)
        return _cached_build(*key)

    @classmethod
    def _build(cls, lengths: Sequence[mpq], turns: Sequence[str], exit: str = "end") -> Chain:
        k = len(lengths)
        if k < 1:
            raise InvalidChain("a chain needs at least one segment", field="chain.lengths")
        if k > MAX_SEGMENTS:
            raise InvalidChain(f"at most {MAX_SEGMENTS} segments", field="chain.lengths")
        if len(turns) != k - 1:
            raise InvalidChain(
                f"a chain of {k} segments needs {k - 1} turns (got {len(turns)})",
                field="chain.turns")
        for i, t in enumerate(turns):
            if t not in TURNS:
                raise InvalidChain(f"must be 'left' or 'right' (got {t!r})",
                                   field=f"chain.turns[{i}]")
        if exit not in EXITS:
            raise InvalidChain(f"must be 'end', 'left' or 'right' (got {exit!r})",
                               field="chain.exit")
        for i, length in enumerate(lengths):
            last = i == k - 1
            need_unit = not last or exit != "end"
            if need_unit and length < 1:
                why = "a side exit needs Lk >= 1" if last else "each Li with i < k holds a junction"
                raise InvalidChain(f"must be >= 1 ({why}; got {_text(length)})",
                                   field=f"chain.lengths[{i}]")
            if length <= 0:
                raise InvalidChain(f"must be > 0 (got {_text(length)})",
                                   field=f"chain.lengths[{i}]")
        chain = cls(tuple(mpq(x) for x in lengths), tuple(turns), exit)
        chain._check_simple()
        return chain

    @property
    def k(self) -> int:
        return len(self.lengths)

    @cached_property
    def denominator_lcm(self) -> int:
        """The lcm of the lengths' denominators (the engine's crossing bound uses it)."""
        g = 1
        for length in self.lengths:
            g = math.lcm(g, int(length.denominator))
        return g

    @cached_property
    def corridor_ends(self) -> tuple[mpq, ...]:
        """For each segment, the far end ``c`` of its straight part: ``Li - 1``, or ``Lk``
        for the last segment when the exit is its end face (no End square)."""
        k = self.k
        return tuple(length if (i == k - 1 and self.exit == "end") else length - 1
                     for i, length in enumerate(self.lengths))

    @cached_property
    def open_sides(self) -> tuple[int, ...]:
        """For each segment, the ``w`` of the open side of its last unit square: the side
        of the next turn, or of a side exit (for an end exit the value is not used)."""
        sides = [side_of(t) for t in self.turns]
        return (*sides, side_of(self.exit))

    @cached_property
    def field_tables(self) -> dict[object, object]:
        """Per-chain tables of the engine in a slope's number field, keyed by the field.

        Kept on the chain rather than in a cache keyed by it: hashing a chain hashes all
        its k lengths, which a decision should not pay.  Not pickled (see __getstate__).
        """
        return {}

    def __getstate__(self) -> dict[str, object]:
        # the engine's per-field tables hold closures; a worker process rebuilds them
        state = dict(self.__dict__)
        state.pop("field_tables", None)
        return state

    @cached_property
    def frames(self) -> tuple[Frame, ...]:
        frames = [Frame((mpq(0), mpq(0)), (1, 0), (0, 1))]
        for i, turn in enumerate(self.turns):
            f, length = frames[-1], self.lengths[i]
            (ox, oy), (ux, uy), (wx, wy) = f.origin, f.e_u, f.e_w
            if turn == "left":
                origin = (ox + length * ux + wx, oy + length * uy + wy)
                frames.append(Frame(origin, (wx, wy), (-ux, -uy)))
            else:
                origin = (ox + (length - 1) * ux, oy + (length - 1) * uy)
                frames.append(Frame(origin, (-wx, -wy), (ux, uy)))
        return tuple(frames)

    def box(self, i: int) -> tuple[mpq, mpq, mpq, mpq]:
        """Closed bounding box (xmin, ymin, xmax, ymax) of segment i (0-based)."""
        f = self.frames[i]
        corners = [f.to_global(u, w) for u in (mpq(0), self.lengths[i]) for w in (0, 1)]
        xs = [c[0] for c in corners]
        ys = [c[1] for c in corners]
        return min(xs), min(ys), max(xs), max(ys)  # type: ignore[return-value,type-var]

    def _check_simple(self) -> None:
        """Non-neighbouring segments must not share a point (sweep over x).

        One exception keeps the polygon simple: across a unit segment in an S-bend,
        R(i) and R(i+2) meet at a single point, the reflex corner they share.
        """
        boxes = sorted((self.box(i), i) for i in range(self.k))
        active: list[tuple[tuple[mpq, mpq, mpq, mpq], int]] = []
        for box, i in boxes:
            active = [(b, j) for b, j in active if b[2] >= box[0]]
            for b, j in active:
                if abs(i - j) >= 2 and b[1] <= box[3] and box[1] <= b[3]:
                    if abs(i - j) == 2 and _meet_at_a_point(b, box):
                        continue
                    raise SelfIntersection(min(i, j) + 1, max(i, j) + 1)
            active.append((box, i))

    @cached_property
    def own_vertices(self) -> tuple[frozenset[tuple[mpq, int]], ...]:
        """For each segment, the polygon vertices it defines, as local ``(u, w)``.

        Its back corners (the entrance, or the reflex corner of the previous turn), the
        reflex and outer corner of its junction, and the ends of the exit.
        """
        out = []
        k = self.k
        for i in range(k):
            length = self.lengths[i]
            vs: set[tuple[mpq, int]] = set()
            if i == 0:
                vs |= {(mpq(0), 0), (mpq(0), 1)}
            else:
                vs.add((mpq(0), side_of(self.turns[i - 1])))
            if i < k - 1:
                s = side_of(self.turns[i])
                vs |= {(length - 1, s), (length, 1 - s)}
            elif self.exit == "end":
                vs |= {(length, 0), (length, 1)}
            else:
                e = side_of(self.exit)
                vs |= {(length - 1, e), (length, e), (length, 1 - e)}
            out.append(frozenset(vs))
        return tuple(out)

    @cached_property
    def local_vertices(self) -> tuple[frozenset[tuple[mpq, int]], ...]:
        """For each segment, every polygon vertex on its closed rectangle, as local ``(u, w)``.

        This includes vertices that neighbours define: through a unit segment, the
        reflex corner of the next turn can sit on this segment's junction side.
        """
        out = []
        for i in range(self.k):
            f, length = self.frames[i], self.lengths[i]
            vs: set[tuple[mpq, int]] = set()
            for j in range(max(0, i - 2), min(self.k, i + 3)):
                g = self.frames[j]
                for uj, wj in self.own_vertices[j]:
                    u, w = f.to_local(*g.to_global(uj, wj))
                    if 0 <= u <= length and w in (0, 1):  # type: ignore[operator]
                        vs.add((mpq(u), int(w)))  # type: ignore[call-overload]
            out.append(frozenset(vs))
        return tuple(out)

    @cached_property
    def polygon(self) -> tuple[Vec, ...]:
        """The pipe's boundary vertices, counter-clockwise, starting at the entrance (0, 0).

        Openings are boundary edges like the walls; see :meth:`openings`.
        """
        right: list[Vec] = []
        left: list[Vec] = []
        for i in range(self.k):
            f = self.frames[i]
            for (u, w) in sorted(self.own_vertices[i]):
                (right if w == 0 else left).append(f.to_global(u, w))  # type: ignore[arg-type]
        # walk the right-hand wall forward, then the left-hand wall back; a reflex corner
        # is listed by both segments that meet there, so drop repeats
        ring: list[Vec] = []
        for v in right + left[::-1]:
            if not ring or ring[-1] != v:
                ring.append(v)
        return tuple(ring)

    @cached_property
    def openings(self) -> tuple[tuple[Vec, Vec], tuple[Vec, Vec]]:
        """(entrance, exit) as pairs of global end points."""
        f = self.frames[-1]
        length = self.lengths[-1]
        if self.exit == "end":
            ends = (f.to_global(length, 0), f.to_global(length, 1))
        else:
            e = side_of(self.exit)
            ends = (f.to_global(length - 1, e), f.to_global(length, e))
        entrance = ((mpq(0), mpq(0)), (mpq(0), mpq(1)))
        return entrance, ends  # type: ignore[return-value]

    def as_json(self) -> dict[str, object]:
        return {"lengths": [_text(x) for x in self.lengths], "turns": list(self.turns),
                "exit": self.exit}


@lru_cache(maxsize=256)
def _cached_build(lengths: tuple[mpq, ...], turns: tuple[str, ...], exit: str) -> Chain:
    return Chain._build(lengths, turns, exit)


def _meet_at_a_point(a: tuple[mpq, ...], b: tuple[mpq, ...]) -> bool:
    """Two intersecting closed boxes share exactly one point."""
    return (a[2] == b[0] or b[2] == a[0]) and (a[3] == b[1] or b[3] == a[1])


def _text(q: mpq) -> str:
    q = mpq(q)
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"
