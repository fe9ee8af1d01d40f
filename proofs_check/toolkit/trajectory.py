"""The one trajectory reader: an engine run as a polygonal path and its junction crossings."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from gmpy2 import mpq

from proofs_check.toolkit.replay import pipe_spec
from solver.engine import Decision, EntranceStart, run
from solver.errors import ReplayMismatch
from solver.geometry import Chain
from solver.numbers.exact import Number, to_text

TRACE_CAP = 20_000
Point = tuple[Number, Number]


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


def forward_failures(
    outcome: str, itinerary: Sequence[tuple[int, str]], k: int, which: Callable[[int], bool]
) -> list[tuple[int, str]]:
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


# -- the path of one run and its junction crossings ---------------------------------------


@dataclass(frozen=True)
class Run:
    """One decided entrance start with its whole polygonal path (start, bounces, end)."""

    chain: Chain
    spec: dict[str, Any]
    decision: Decision
    points: tuple[Point, ...]

    @property
    def outcome(self) -> str:
        return self.decision.outcome.value

    @property
    def bounces(self) -> int:
        return self.decision.bounces

    @property
    def itinerary(self) -> tuple[tuple[int, str], ...]:
        return tuple(self.decision.itinerary)

    @property
    def crossings(self) -> int:
        """The number of junction crossings the engine counted."""
        return self.decision.crossings


def path(chain: Chain, y0: Number, slope: Number, heading: str = "up") -> Run | None:
    """The run's path, or None when it is longer than TRACE_CAP bounces (never truncated)."""
    d = run(chain, EntranceStart(mpq(y0), slope, heading), trace_cap=TRACE_CAP)
    if d.trace is None or len(d.trace) != d.bounces or d.at is None:
        return None
    points = ((mpq(0), mpq(y0)), *d.trace, d.at)
    spec = pipe_spec(list(chain.lengths), list(chain.turns), chain.exit, y0, slope, heading)
    return Run(chain, spec, d, points)


def full_path(chain: Chain, y0: Number, slope: Number, heading: str = "up") -> Run:
    """:func:`path`, raising ValueError when the path is longer than TRACE_CAP bounces."""
    got = path(chain, y0, slope, heading)
    if got is None:
        raise ValueError(f"trajectory longer than {TRACE_CAP} bounces")
    return got


@dataclass(frozen=True)
class Crossing:
    """The robot crossing junction ``J_junction``'s window (between R_i and R_(i+1)).

    ``y`` and ``heading`` are the across coordinate and direction in R_(i+1)'s frame
    (``heading`` +1 toward its w = 1); ``leg`` is the index of the path leg
    (``points[leg] -> points[leg + 1]``) on which it happens.
    """

    junction: int
    y: Number
    forward: bool
    heading: int
    point: tuple[Number, Number]
    leg: int

    def state(self) -> tuple[int, Number, str]:
        """The paper's global state (i, y, d)."""
        return self.junction, self.y, "+" if self.forward else "-"

    def as_json(self) -> dict[str, Any]:
        return {
            "junction": self.junction,
            "y": to_text(self.y),
            "d": "+" if self.forward else "-",
            "heading": "away from the right-hand wall"
            if self.heading > 0
            else "toward the right-hand wall",
            "point": [to_text(self.point[0]), to_text(self.point[1])],
        }


def crossings(run_: Run) -> tuple[Crossing, ...]:
    """Every junction crossing of the path, in order; the count must match the engine's.

    A leg crosses junction j where it passes from one side of the line ``u' = 0`` of
    R_(j+1) to the other with ``0 < w' < 1``; a bounce exactly on the window's end
    (the far wall's point ``(L_j, o)``) counts when the legs on either side of it lie on
    opposite sides.  ReplayMismatch when the count differs from the engine's.
    """
    chain, points = run_.chain, run_.points
    out: list[Crossing] = []
    frames = chain.frames
    locs: list[list[tuple[Any, Any]]] = [
        [frames[j].to_local(*p) for p in points] for j in range(1, chain.k)
    ]
    for a in range(len(points) - 1):
        found: list[tuple[Number, Crossing]] = []
        for j in range(1, chain.k):
            (ua, wa), (ub, wb) = locs[j - 1][a], locs[j - 1][a + 1]
            if (ua < 0 < ub) or (ub < 0 < ua):
                t = ua / (ua - ub)
                w = wa + t * (wb - wa)
                if 0 < w < 1:
                    pt = (
                        points[a][0] + t * (points[a + 1][0] - points[a][0]),
                        points[a][1] + t * (points[a + 1][1] - points[a][1]),
                    )
                    found.append((t, Crossing(j, w, ub > 0, 1 if wb > wa else -1, pt, a)))
            elif ua == 0 and a > 0 and 0 <= wa <= 1:
                before = locs[j - 1][a - 1][0]
                if (before < 0 < ub) or (ub < 0 < before):
                    found.append(
                        (0 * ua, Crossing(j, wa, ub > 0, 1 if wb > wa else -1, points[a], a))
                    )
        out += [c for _, c in sorted(found, key=lambda tc: tc[0])]
    if len(out) != run_.crossings:
        raise ReplayMismatch(
            f"{len(out)} crossings read off the trace, the engine counted {run_.crossings}"
        )
    return tuple(out)


def text_of(x: Any) -> str:
    return to_text(mpq(x))


def point_text(p: Point) -> list[str]:
    return [text_of(p[0]), text_of(p[1])]
