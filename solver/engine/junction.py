"""The last unit square of a segment: a junction Ji, or the End Block of a side exit.

In the segment's frame the square is ``[c, L] x [0, 1]`` with ``c = L - 1``.  Its far
wall ``u = L`` and its side wall ``w = 1 - o`` reflect; its side ``w = o`` is open (to
R(i+1), or the exit window), and so is its back ``u = c`` (to the corridor).

Computed from first principles, not from the paper's table of Cases 1-9: from the entry
point the robot travels to the nearest of the square's boundary lines; it reaches the
far wall after ``L - u`` along, and the side line after ``|target - w| * r`` along.
At most two reflections happen before it leaves, so the loop runs at most three times.
Touching a polygon vertex stops it; the other corners of the square lie on straight
walls and reflect (at ``(L, o)`` of a junction the far wall continues into R(i+1)'s wall).
"""

from __future__ import annotations

from collections.abc import Set
from typing import Protocol

from solver.numbers.exact import Number

__all__ = ["BACK", "CORNER", "SIDE", "traverse"]

CORNER, BACK, SIDE = "corner", "back", "side"


class _Counter(Protocol):
    def bounce(self, i: int, u: Number, w: Number) -> None: ...
    def visit(self, i: int, sigma: int) -> None: ...


def traverse(walk: _Counter, i: int, u: Number, w: Number, sigma: int, tau: int, c: Number,
             length: Number, r: Number, rinv: Number, vertices: Set[tuple[Number, int]],
             open_side: int, level: tuple[Number, Number]) -> tuple[str, Number, Number, int, int]:
    """Move through the square from ``(u, w)`` until the robot leaves it or hits a corner.

    Returns ``(event, u, w, sigma, tau)`` where ``event`` is ``CORNER`` (stopped at the
    vertex ``(u, w)``), ``BACK`` (at ``u = c`` moving back into the corridor) or ``SIDE``
    (on the open side ``w = open_side``, moving out through it).  ``level`` holds 0 and 1
    in the number type of the coordinates (one lookup instead of ``w * 0 + 1``).
    """
    while True:
        along = length - u if sigma > 0 else u - c
        w_target = 1 if tau > 0 else 0
        across = (w_target - w if tau > 0 else w) * r
        if across < along:
            u = u + across if sigma > 0 else u - across
            w = level[w_target]
            if w_target == open_side:
                return SIDE, u, w, sigma, tau
            walk.bounce(i, u, w)
            tau = -tau
            continue
        u_end = length if sigma > 0 else c
        if along < across:
            w = w + along * rinv if tau > 0 else w - along * rinv
            u = u_end
            if sigma < 0:
                return BACK, u, w, sigma, tau
            walk.bounce(i, u, w)
            sigma = -sigma
            walk.visit(i, sigma)
            continue
        u, w = u_end, level[w_target]
        if (u, w_target) in vertices:
            return CORNER, u, w, sigma, tau
        walk.bounce(i, u, w)
        if sigma > 0:
            # (L, o) of a junction: the far wall reflects, and the robot is on the open side
            sigma = -sigma
            walk.visit(i, sigma)
            return SIDE, u, w, sigma, tau
        # (c, 1 - o): the side wall reflects, and the robot is at the corridor's mouth
        tau = -tau
        return BACK, u, w, sigma, tau
