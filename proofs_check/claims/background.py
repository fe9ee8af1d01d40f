"""Section 2 (Background): the symmetric bounce, def:symmetric_bounce."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from gmpy2 import mpq

from proofs_check.registry import Found
from proofs_check.toolkit.classes import GRID_SEARCH, GRID_TRACES, ChainClass, grid, height, rats
from proofs_check.toolkit.replay import pipe_spec, replay
from proofs_check.toolkit.trajectory import Point, Run, path, point_text, text_of
from proofs_check.verdicts import Check, Reading, refuted_or_unknown
from solver.engine import Outcome
from solver.geometry import Chain
from solver.partition import partition
from solver.verdicts import Verdict

# -- def:symmetric_bounce -----------------------------------------------------------------


def _edges(chain: Chain) -> list[tuple[Point, Point]]:
    ring = list(chain.polygon)
    return list(zip(ring, ring[1:] + ring[:1], strict=True))


def _on(p: Point, a: Point, b: Point) -> bool:
    """``p`` strictly inside the axis-parallel segment ab."""
    if a[0] == b[0] == p[0]:
        return min(a[1], b[1]) < p[1] < max(a[1], b[1])
    if a[1] == b[1] == p[1]:
        return min(a[0], b[0]) < p[0] < max(a[0], b[0])
    return False


def _bounce_ok(run: Run) -> str | None:
    """Why a bounce of ``run`` is not a symmetric bounce off a wall, or None."""
    chain = run.chain
    vertices = set(chain.polygon)
    openings = {tuple(sorted(o)) for o in chain.openings}
    walls = [e for e in _edges(chain) if tuple(sorted(e)) not in openings]
    for j in range(1, len(run.points) - 1):
        a, p, b = run.points[j - 1], run.points[j], run.points[j + 1]
        if p in vertices:
            return f"bounce {j} at the vertex {point_text(p)}"
        on = [e for e in walls if _on(p, *e)]
        if len(on) != 1:
            return f"bounce {j} at {point_text(p)} lies on {len(on)} walls"
        ((e0, e1),) = on
        d1, d2 = (p[0] - a[0], p[1] - a[1]), (b[0] - p[0], b[1] - p[1])
        normal = 1 if e0[1] == e1[1] else 0  # horizontal wall: the y-component
        tangent = 1 - normal
        # specular: the normal component flips, the tangential keeps its sign, and the
        # angles with the normal agree (|d_t / d_n| equal)
        if not (
            d1[normal] * d2[normal] < 0
            and d1[tangent] * d2[tangent] > 0
            and d1[tangent] * d2[normal] == -d2[tangent] * d1[normal]
        ):
            return f"bounce {j} at {point_text(p)}: in {point_text(d1)}, out {point_text(d2)}"
    if run.outcome == "corner" and run.points[-1] not in vertices:
        return f"corner outcome at {point_text(run.points[-1])}, not a vertex"
    return None


def _corner_alternatives() -> dict[str, Any] | None:
    """The smallest single pipe whose robot reaches (l0, 0), the exit's left end point."""
    for length, s in sorted(
        ((L, s) for L in (mpq(2), mpq(5, 2), mpq(3)) for s in rats(3)),
        key=lambda c: (height(c[0]) + height(c[1]), c),
    ):
        chain = Chain.build([length], [], "right")
        l0 = length - 1
        for pt in partition(chain, s).points:
            d = pt.decision
            if d.outcome is Outcome.CORNER and d.at == (l0, 0):
                y0 = mpq(pt.y0)
                got = replay(pipe_spec([length], [], "right", y0, s), expect={"corner"})
                run = path(chain, y0, s)
                if run is None or l0 == 0:
                    continue
                # reflected off the bottom wall at (l0, 0): the robot would head up, with
                # the same horizontal direction; start it a little way along that ray
                vx = s if run.points[-1][0] > run.points[-2][0] else -s
                t = min(mpq(1, 2), l0 / (2 * s), 1 / (2 * s))
                bounce = replay(
                    {
                        "chain": chain.as_json(),
                        "start": {
                            "point": point_text((l0 + vx * t, t)),
                            "velocity": [text_of(vx), "1"],
                        },
                    }
                )
                return {
                    **got,
                    "vertex": point_text((l0, 0)),
                    "alternatives": {
                        "SPEC: (l0,0) is a corner": got["outcome"],
                        "(l0,0) a point of the bottom wall: bounce, then": bounce["outcome"],
                        "bounce_continuation": {
                            k: bounce[k] for k in ("spec", "outcome", "bounces", "at")
                        },
                        "(l0,0) part of the exit window": "exit",
                    },
                    "why": "the paper never says which points are corners; here the "
                    "three choices give three different fates",
                }
    return None


def symmetric_bounce() -> Found:
    chains = list(
        ChainClass((1, 2), (mpq(2), mpq(5, 2), mpq(3)), ("end", "left", "right")).chains()
    )
    n, bounces, bad = 0, 0, None
    for chain in chains:
        for s in (mpq(1, 2), mpq(1), mpq(3, 2), mpq(5, 2)):
            for y0 in (mpq(1, 3), mpq(1, 2)):
                run = path(chain, y0, s)
                if run is None:
                    continue
                n += 1
                bounces += run.bounces
                why = _bounce_ok(run)
                if why is not None and bad is None:
                    bad = {
                        "spec": run.spec,
                        "outcome": run.outcome,
                        "bounces": run.bounces,
                        "at": point_text(run.points[-1]),
                        "why": why,
                    }
    cls = (
        f"{len(chains)} chains (k <= 2, lengths 2, 5/2, 3, all turns and exits) x slopes "
        f"1/2, 1, 3/2, 5/2 x y0 1/3, 1/2: {n} runs, {bounces} bounces"
    )
    method = "engine-exhaustive: every bounce of the engine's traces"
    main = (
        Check(
            Verdict.PROVED,
            method,
            f"checked over the class {cls}: every bounce is at a "
            "non-vertex wall point, flips the normal component only, with equal angles "
            "to the normal; every corner outcome is at a polygon vertex",
            None,
            {"runs": n, "bounces": bounces,
             "grid": grid((mpq(1, 2), mpq(1), mpq(3, 2), mpq(5, 2)), GRID_TRACES)},
        )
        if bad is None
        else Check(Verdict.REFUTED, method, "a bounce is not symmetric", bad, {"runs": n})
    )
    alt = _corner_alternatives()
    reading = refuted_or_unknown(
        alt,
        "engine-search: partition corner points",
        "the paper's corner rule does not determine this trajectory",
        unknown="no trajectory reaching (l0, 0) found",
        unknown_method="engine-search",
        evidence={"grid": grid(rats(3), GRID_SEARCH)},
    )
    return Found(
        main,
        None,
        (
            Reading(
                "paper's robot model: 'if it hits a corner, it stops', corners unlisted, "
                "determines every trajectory",
                reading,
            ),
        ),
    )


CHECKS: dict[str, Callable[[], Found]] = {
    "def:symmetric_bounce": symmetric_bounce,
}
