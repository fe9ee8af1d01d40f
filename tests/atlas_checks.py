"""Checks shared by the atlas tests: every claim of an atlas re-derived by the concrete engine."""

from __future__ import annotations

import itertools
import random

from gmpy2 import mpq

from solver import decide, partition
from solver.atlas import Atlas, slice_at
from solver.atlas.polygon import area
from solver.atlas.slices import merged


def spec(at: Atlas, y0, u):
    return {"chain": at.chain.as_json(),
            "start": {"y0": _t(y0), "slope": _t(1 / mpq(u)), "heading": at.heading}}


def _t(q):
    q = mpq(q)
    return f"{q.numerator}/{q.denominator}"


def interior_point(poly, rng):
    """An exact point strictly inside a convex polygon: positive random weights."""
    ws = [mpq(rng.randint(1, 1000)) for _ in poly]
    tot = sum(ws)
    return (sum(w * p[0] for w, p in zip(ws, poly)) / tot,
            sum(w * p[1] for w, p in zip(ws, poly)) / tot)


def check_atlas(at: Atlas, *, points_per_cell: int = 3, seed: int = 0) -> int:
    """Assert the atlas is exact and consistent; return how many points were compared."""
    rng = random.Random(seed)
    compared = 0
    # exact area: cells and undecided regions fill the rectangle once
    total = sum((c.area for c in at.cells), mpq(0)) + sum((area(g) for g in at.undecided),
                                                          mpq(0))
    assert total == at.u_hi - at.u_lo
    assert sum(at.areas.values(), mpq(0)) == total
    for c in at.cells:
        assert c.area > 0
        assert all(0 <= y <= 1 and at.u_lo <= u <= at.u_hi for y, u in c.polygon)
        n = len(c.polygon)
        for i in range(n):  # strictly convex, counter-clockwise
            (y1, u1), (y2, u2), (y3, u3) = c.polygon[i - 1], c.polygon[i], c.polygon[(i + 1) % n]
            assert (y2 - y1) * (u3 - u1) - (u2 - u1) * (y3 - y1) > 0
        for _ in range(points_per_cell):
            y0, u = interior_point(c.polygon, rng)
            d = decide(spec(at, y0, u))
            assert (d.outcome, d.bounces, d.itinerary) == (c.outcome, c.bounces, c.itinerary), \
                (c.id, y0, u)
            compared += 1
    for e in at.edges:
        a, b, cc = e.line
        for pc in e.pieces:
            for p in (pc.p, pc.q):
                assert a + b * p[0] + cc * p[1] == 0
            if pc.outcome.value == "undecided":
                continue
            w = mpq(rng.randint(1, 999), 1000)
            y0, u = pc.p[0] + w * (pc.q[0] - pc.p[0]), pc.p[1] + w * (pc.q[1] - pc.p[1])
            if 0 < y0 < 1:
                d = decide(spec(at, y0, u))
                assert (d.outcome, d.bounces, d.itinerary) == \
                    (pc.outcome, pc.bounces, pc.itinerary), (e.id, y0, u)
                compared += 1
    for v in at.vertices:
        assert 0 < v.point[0] < 1
        d = decide(spec(at, *v.point))
        assert (d.outcome, d.bounces) == (v.decision.outcome, v.decision.bounces)
    _check_edges_cover_boundaries(at)
    return compared


def _check_edges_cover_boundaries(at: Atlas) -> None:
    """Elementary edges on one line never overlap, and they cover every cell side in the
    domain (the sides on y0 = 0 and y0 = 1 are outside it)."""
    by_line: dict = {}
    for e in at.edges:
        by_line.setdefault(e.line, []).append(e)
    key = {}
    for line, es in by_line.items():
        t = 1 if line[1] != 0 else 0
        spans = sorted(tuple(sorted((e.p[t], e.q[t]))) for e in es)
        assert all(a[1] <= b[0] for a, b in itertools.pairwise(spans))
        key[line] = (t, spans)
    for c in at.cells:
        n = len(c.polygon)
        for i in range(n):
            p, q = c.polygon[i], c.polygon[(i + 1) % n]
            if p[0] == q[0] and p[0] in (0, 1):
                continue
            b, cc = -(q[1] - p[1]), q[0] - p[0]
            k = b if b != 0 else cc
            a = -(b * p[0] + cc * p[1])
            line = (a / k, b / k, cc / k)
            t, spans = key[line]
            lo, hi = sorted((p[t], q[t]))
            covered = sum(min(hi, s1) - max(lo, s0) for s0, s1 in spans if s0 < hi and lo < s1)
            assert covered == hi - lo


def check_slice(at: Atlas, s) -> bool:
    """The atlas at slope ``s`` equals the one-parameter partition; False if incomplete."""
    sl = slice_at(at, 1 / mpq(s))
    if not sl.complete:
        return False
    m = merged(sl)
    p = partition(at.chain, mpq(s), at.heading)
    assert [(iv.lo, iv.hi, iv.outcome, iv.bounces) for iv in p.intervals] == list(m.intervals)
    assert [(pt.y0, pt.decision.outcome, pt.decision.bounces) for pt in p.points] == \
        list(m.points)
    return True
