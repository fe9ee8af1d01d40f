"""A chain whose turns are square junctions or circular joints (docs/joints.md).

The segments keep the frames of the square chain with the same ``lengths`` and
``turns`` (:class:`solver.geometry.Chain`).  A circular joint of inner radius ``r``
at turn ``i`` is the quarter annulus centred, in the frame of ``Ri``, at

* left turn:  ``(Li - 1 - r, 1 + r)``,
* right turn: ``(Li - 1 - r, -r)``,

with radii ``r`` and ``r + 1``.  Its walls are tangent to the walls of ``Ri`` at
``u = Li - 1 - r`` and to those of ``R(i+1)`` at ``u' = r``; so the joint replaces the
junction square and the last ``r`` of ``Ri``'s straight part and the first ``r`` of
``R(i+1)``'s.  The annulus lies in the square chain's pipe except for the part, around
the reflex corner, of the ``r x r`` *corner square* between the reflex corner and the
centre.  A chain is valid when the square chain is, every straight part is nonnegative,

    a_i = r(i-1) (0 after a square turn or for R1),
    b_i = Li - 1 - r(i)  (Li - 1 before a square turn; Lk or Lk - 1 for the last segment),
    b_i >= a_i,

and no corner square overlaps (in its interior) another segment or corner square.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from gmpy2 import mpq

from solver.errors import InvalidChain
from solver.geometry import Chain

__all__ = ["JointChain"]


@dataclass(frozen=True)
class JointChain:
    """A validated chain with joints; ``radii[i]`` is None for a square turn ``i``."""

    chain: Chain
    radii: tuple[mpq | None, ...]

    @classmethod
    def build(cls, chain: Chain, radii: Sequence[mpq | None]) -> JointChain:
        if len(radii) != chain.k - 1:
            raise InvalidChain(f"a chain of {chain.k} segments needs {chain.k - 1} joints "
                               f"(got {len(radii)})", field="chain.joints")
        for i, r in enumerate(radii):
            if r is not None and r < 0:
                raise InvalidChain(f"must be >= 0 (got {_text(r)})",
                                   field=f"chain.joints[{i}].inner_radius")
        jc = cls(chain, tuple(None if r is None else mpq(r) for r in radii))
        for i in range(chain.k):
            a, b = jc.straight(i)
            if b < a:
                need = chain.lengths[i] + a - b
                raise InvalidChain(
                    f"must be >= {_text(need)} to carry its joints (the straight part "
                    f"between them would be {_text(b - a)}; got {_text(chain.lengths[i])})",
                    field=f"chain.lengths[{i}]")
        jc._check_simple()
        return jc

    def corner_square(self, i: int) -> tuple[mpq, mpq, mpq, mpq]:
        """The closed box (xmin, ymin, xmax, ymax) of the ``r x r`` square between joint
        ``i``'s reflex corner and its centre: the annulus leaves the square pipe only there
        (the part of that square outside the inner disk, around the reflex corner)."""
        r = self.radii[i]
        assert r is not None
        f, length = self.chain.frames[i], self.chain.lengths[i]
        w0, w1 = (mpq(1), 1 + r) if self.chain.turns[i] == "left" else (-r, mpq(0))
        pts = [f.to_global(u, w) for u in (length - 1 - r, length - 1) for w in (w0, w1)]
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        return min(xs), min(ys), max(xs), max(ys)  # type: ignore[return-value,type-var]

    def _check_simple(self) -> None:
        """The square chain is simple (Chain.build); a joint's corner square must not
        overlap (in its interior) another segment or another joint's corner square."""
        chain = self.chain
        squares = [(i, self.corner_square(i)) for i, r in enumerate(self.radii)
                   if r is not None and r > 0]
        for i, q in squares:
            for j in range(chain.k):
                if j in (i, i + 1):
                    continue
                if _overlap(q, chain.box(j)):
                    raise InvalidChain(
                        f"the joint between R{i + 1} and R{i + 2} reaches into R{j + 1}; "
                        "the pipe must be a simple polygon", field=f"chain.joints[{i}]")
            for j, q2 in squares:
                if j > i and _overlap(q, q2):
                    raise InvalidChain(
                        f"the joints after R{i + 1} and after R{j + 1} overlap; the pipe "
                        "must be a simple polygon", field=f"chain.joints[{i}]")

    @property
    def k(self) -> int:
        return self.chain.k

    @property
    def circular(self) -> bool:
        return any(r is not None for r in self.radii)

    def straight(self, i: int) -> tuple[mpq, mpq]:
        """``(a_i, b_i)``: the straight part of segment ``i`` in its frame's ``u``."""
        chain = self.chain
        k = chain.k
        a = mpq(0) if i == 0 or self.radii[i - 1] is None else self.radii[i - 1]
        length = chain.lengths[i]
        if i == k - 1:
            b = length if chain.exit == "end" else length - 1
        else:
            r = self.radii[i]
            b = length - 1 - (r if r is not None else 0)
        return a, b  # type: ignore[return-value]

    def centre(self, i: int) -> tuple[mpq, mpq]:
        """The centre of circular joint ``i`` in the frame of segment ``i``."""
        r = self.radii[i]
        assert r is not None
        c0 = self.chain.lengths[i] - 1 - r
        return (c0, 1 + r) if self.chain.turns[i] == "left" else (c0, -r)

    @cached_property
    def removed(self) -> frozenset[tuple[mpq, mpq]]:
        """Global square-chain vertices that circular joints round off."""
        return frozenset(self.rounded)

    @cached_property
    def rounded(self) -> dict[tuple[mpq, mpq], tuple[mpq, tuple[mpq, mpq]]]:
        """Each square-chain vertex that a circular joint rounds off, with the arc that
        replaces it: ``(radius, centre)`` (global).  The outer corner takes the outer arc
        (radius ``r + 1``), the reflex corner the inner one (radius ``r``, when ``r > 0``);
        each arc is tangent to the vertex's two edges at ``radius`` from the vertex."""
        out: dict[tuple[mpq, mpq], tuple[mpq, tuple[mpq, mpq]]] = {}
        chain = self.chain
        for i, r in enumerate(self.radii):
            if r is None:
                continue
            f, length = chain.frames[i], chain.lengths[i]
            s = 1 if chain.turns[i] == "left" else 0
            centre: Any = f.to_global(*self.centre(i))
            out[f.to_global(length, 1 - s)] = (r + 1, centre)  # type: ignore[index]
            if r > 0:
                out[f.to_global(length - 1, s)] = (r, centre)  # type: ignore[index]
        return out

    @cached_property
    def local_vertices(self) -> tuple[frozenset[tuple[mpq, int]], ...]:
        """Per segment, the polygon vertices on it as local ``(u, w)`` (corners only)."""
        chain = self.chain
        out = []
        for i in range(chain.k):
            f = chain.frames[i]
            out.append(frozenset(v for v in chain.local_vertices[i]
                                 if tuple(f.to_global(*v)) not in self.removed))
        return tuple(out)

    def joints_json(self) -> list[object]:
        return ["square" if r is None else {"inner_radius": _text(r)} for r in self.radii]


def _overlap(a: tuple[mpq, ...], b: tuple[mpq, ...]) -> bool:
    """The open box of ``a`` meets the closed box ``b``."""
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _text(q: mpq) -> str:
    q = mpq(q)
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"
