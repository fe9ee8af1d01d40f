"""The exact escape map against the sampled one (``bench/results/atlas_map.json``).

For chains whose atlas is complete, the exact map (:func:`solver.render_atlas.atlas_svg`:
one polygon per cell) is compared with a sampled map of ``N x N`` pixels: ``N`` slopes
evenly spaced over ``[A, B]``, one exact partition each (:func:`solver.partition.partition`),
and ``N`` pixel rows of ``y0``.  A pixel takes the outcome at its centre.

* ``wrong``: pixels whose centre's outcome from the partition differs from the atlas's
  (the cell, edge or vertex that the slice ``u = 1/s`` puts there): an agreement count of
  the two exact methods, 0 when they agree;
* ``ambiguous``: pixels whose ``y0`` span, at the column's slope, holds a boundary between
  two outcomes: one colour misrepresents them (and between columns the sampled map shows
  nothing of the cells' slope extent at all).

Times: the atlas, drawing the exact SVG, and the ``N`` partitions.
"""

from __future__ import annotations

import os
import time
from typing import Any

from gmpy2 import mpq

from bench.common import report, staircase
from solver.atlas import atlas, guarantee
from solver.atlas.slices import slice_at
from solver.geometry import Chain
from solver.partition import partition
from solver.render_atlas import atlas_svg

PIXELS = int(os.environ.get("ATLAS_MAP_PIXELS", "400"))


def _outcome_at(items: list[tuple[Any, Any, str]], points: dict[Any, str], y: Any) -> str:
    if y in points:
        return points[y]
    for lo, hi, out in items:
        if lo < y < hi:
            return out
    return "undecided"


def _row(label: str, chain: Chain, lo: str, hi: str) -> dict[str, Any]:
    c0 = time.process_time()
    at = atlas(chain, "up", slopes=(lo, hi))
    c1 = time.process_time()
    svg = atlas_svg(at, guarantee(chain, "up", slopes=(lo, hi), atlas_=at))
    c2 = time.process_time()
    a, b = mpq(lo), mpq(hi)
    n = PIXELS
    slopes = [a + (b - a) * j / (n - 1) for j in range(n)]
    part_cpu = 0.0
    wrong = ambiguous = 0
    for s in slopes:
        t = time.process_time()
        p = partition(chain, s, "up")
        part_cpu += time.process_time() - t
        items = [(iv.lo, iv.hi, iv.outcome.value) for iv in p.intervals]
        pts = {pt.y0: pt.decision.outcome.value for pt in p.points}
        sl = slice_at(at, 1 / s)
        a_items = [(c.lo, c.hi, c.outcome.value) for c in sl.chords]
        a_pts = {q.y0: q.outcome.value for q in sl.points}
        for i in range(n):
            y = mpq(2 * i + 1, 2 * n)
            if _outcome_at(items, pts, y) != _outcome_at(a_items, a_pts, y):
                wrong += 1
            lo_y, hi_y = mpq(i, n), mpq(i + 1, n)
            span = {o for lo_, hi_, o in items if lo_ < hi_y and hi_ > lo_y}
            span |= {o for x, o in pts.items() if lo_y <= x <= hi_y}
            ambiguous += len(span) > 1
    return {"case": label, "k": chain.k, "slopes": f"[{lo}, {hi}]", "cells": len(at.cells),
            "complete": at.complete, "atlas_cpu_s": c1 - c0, "svg_cpu_s": c2 - c1,
            "svg_bytes": len(svg), "pixels": n * n, "partitions_cpu_s": part_cpu,
            "wrong": wrong, "ambiguous": ambiguous,
            "ambiguous_share": ambiguous / (n * n)}


def main() -> None:
    rows = [_row("lengths 5,3,4", Chain.build([mpq(5), mpq(3), mpq(4)], ["right", "left"]),
                 "1", "4"),
            _row("k=4 staircase", staircase(4, low=2, high=8), "1", "3/2"),
            _row("k=6 staircase", staircase(6, low=2, high=8), "1", "9/8"),
            _row("k=8 staircase", staircase(8, low=2, high=8), "1", "17/16")]
    report("atlas_map", rows)


if __name__ == "__main__":
    main()
