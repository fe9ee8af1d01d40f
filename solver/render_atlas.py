"""The exact escape map: the atlas's cells drawn as vector polygons, slope across, y0 up.

The picture's horizontal axis is ``u = 1/s`` (linear), reversed so that the slope grows to
the right, and labelled with *slopes*: in ``(y0, u)`` every cell of the atlas is a convex
polygon with straight sides (:mod:`solver.atlas.atlas`), so each cell is drawn as the one
``<polygon>`` of its exact vertices, and nothing is sampled.  (In ``(y0, s)`` the same
sides would be the curves ``y0 = alpha + beta/s``.)  The slope ticks sit at ``u = 1/s``,
so they are not evenly spaced.

Drawing is the one place floats are used: the vertices are exact, and are converted only
to place ink.  What the picture holds, for a viewer to read back:

* one ``<polygon class="cell">`` per cell, filled with the outcome's colour
  (:data:`solver.render.COLOURS`), with ``data-cell`` (its id), ``data-outcome``,
  ``data-bounces``, ``data-itinerary`` and the exact representative point ``data-y0``,
  ``data-slope`` (a start inside the cell, to replay its trajectory);
* one ``<polygon class="undecided">`` per region the budget left undecided;
* the edge pieces whose outcome is neither neighbour's (corner lines, mostly) as
  ``<line class="edge">`` in their outcome's colour;
* under the slope axis, the slopes that guarantee escape (every height exits apart from
  finitely many corner heights, :func:`solver.atlas.guarantee`) as
  ``<rect class="guarantee">`` (a single slope: a ``<circle>``), with the exact ends in
  ``data-from``/``data-to`` and whether they belong in ``data-closed``.
"""

from __future__ import annotations

import math
from fractions import Fraction
from html import escape
from typing import Any

from gmpy2 import mpq

from solver.atlas.atlas import Atlas
from solver.atlas.guarantee import Guarantee
from solver.numbers.exact import to_text
from solver.render import COLOURS

__all__ = ["MAX_ITINERARY_LEGS", "atlas_svg", "itinerary_text", "slope_ticks"]

MAX_ITINERARY_LEGS = 60   # legs of a cell's itinerary written into the picture
_LEFT, _RIGHT, _TOP, _BOTTOM = 48.0, 16.0, 28.0, 78.0


def itinerary_text(itinerary: Any, limit: int = MAX_ITINERARY_LEGS) -> str:
    """``R1→ R1← R2→ …``: the segments visited, forward (→) or backward (←)."""
    legs = [f"R{s}{'→' if d == 'forward' else '←'}" for s, d in itinerary]
    more = f" … ({len(legs)} legs)" if len(legs) > limit else ""
    return " ".join(legs[:limit]) + more


def slope_ticks(lo: Any, hi: Any, most: int = 10) -> list[Any]:
    """Exact slopes to label on the axis: the ends (rational or algebraic, as given), and
    the simplest rationals between (smallest denominators first) until ``most`` ticks."""
    ticks = [lo, hi]
    # keep ticks apart: at least 1/(3*most) of the axis (in u) between two labels
    gap = (1 / lo - 1 / hi) / (3 * most)
    for q in range(1, 9):
        for p in range(math.floor(lo * q), math.floor(hi * q) + 1):
            x = mpq(p, q)
            if len(ticks) >= most or not lo < x < hi:
                continue
            if all(1 / x - 1 / t >= gap or 1 / t - 1 / x >= gap for t in ticks):
                ticks.append(x)
    return sorted(ticks)


def atlas_svg(at: Atlas, g: Guarantee | None = None, *, width: int = 720, height: int = 460,
              title: str = "") -> str:
    """The escape map of an atlas (module docstring); ``g`` marks the guaranteed slopes."""
    inner_w, inner_h = width - _LEFT - _RIGHT, height - _TOP - _BOTTOM
    du = at.u_hi - at.u_lo

    def x(u: Any) -> float:
        return _LEFT + float((at.u_hi - u) / du) * inner_w

    def y(y0: Any) -> float:
        return _TOP + (1 - float(y0)) * inner_h

    def points(poly: Any) -> str:
        return " ".join(f"{x(u):.3f},{y(y0):.3f}" for y0, u in poly)

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12" '
             f'class="atlas-map" data-slopes="{to_text(at.slopes[0])}:{to_text(at.slopes[1])}"'
             f' data-complete="{str(at.complete).lower()}">',
             '<rect width="100%" height="100%" fill="white"/>']
    for c in at.cells:
        out = c.outcome.value
        itin = itinerary_text(c.itinerary)
        y0, s = to_text(c.sample[0]), to_text(1 / c.sample[1])
        parts.append(
            f'<polygon class="cell {out}" points="{points(c.polygon)}" fill="{COLOURS[out]}" '
            f'stroke="{COLOURS[out]}" stroke-width="0.4" data-cell="{c.id}" '
            f'data-outcome="{out}" data-bounces="{c.bounces}" '
            f'data-itinerary="{escape(itin)}" data-y0="{y0}" data-slope="{s}">'
            f'<title>cell {c.id}: {out} after {c.bounces} bounces; {escape(itin)}</title>'
            f'</polygon>')
    for j, poly in enumerate(at.undecided):
        parts.append(f'<polygon class="undecided" points="{points(poly)}" '
                     f'fill="{COLOURS["undecided"]}" data-undecided="{j}">'
                     f'<title>undecided (the budget ran out)</title></polygon>')
    outcome_of = {c.id: c.outcome for c in at.cells}
    for e in at.edges:
        sides = {outcome_of[i] for i in e.cells if i in outcome_of}
        for pc in e.pieces:
            if pc.outcome in sides:
                continue
            out = pc.outcome.value
            parts.append(f'<line class="edge" x1="{x(pc.p[1]):.3f}" y1="{y(pc.p[0]):.3f}" '
                         f'x2="{x(pc.q[1]):.3f}" y2="{y(pc.q[0]):.3f}" stroke="{COLOURS[out]}" '
                         f'stroke-width="1.2" data-edge="{e.id}" data-outcome="{out}">'
                         f'<title>edge {e.id}: {out} after {pc.bounces} bounces</title></line>')
    base = _TOP + inner_h
    parts.append(f'<rect x="{_LEFT}" y="{_TOP}" width="{inner_w}" height="{inner_h}" '
                 f'fill="none" stroke="#212121" stroke-width="0.8"/>')
    for t in slope_ticks(*at.slopes):
        tx = x(1 / t)
        parts.append(f'<line x1="{tx:.3f}" y1="{base}" x2="{tx:.3f}" y2="{base + 5}" '
                     f'stroke="#212121"/>')
        parts.append(f'<text class="tick" x="{tx:.3f}" y="{base + 17}" text-anchor="middle">'
                     f'{escape(to_text(t))}</text>')
    parts.append(f'<text x="{_LEFT + inner_w / 2:.1f}" y="{base + 31}" text-anchor="middle">'
                 f'slope s (axis linear in u = 1/s)</text>')
    for label, v in (("1", 1), ("1/2", Fraction(1, 2)), ("0", 0)):
        parts.append(f'<text x="{_LEFT - 6}" y="{y(v) + 4:.1f}" text-anchor="end">{label}</text>')
    parts.append(f'<text x="{_LEFT - 6}" y="{_TOP - 10}" text-anchor="end">y0</text>')
    if g is not None:
        bar = base + 40
        parts.append(f'<text x="{_LEFT}" y="{bar + 24}" fill="{COLOURS["exit"]}">'
                     f'guaranteed escape: every height exits (apart from corner heights)</text>')
        for iv in g.sets["exit"]:
            closed = f"{str(iv.lo_closed).lower()},{str(iv.hi_closed).lower()}"
            data = (f'class="guarantee" data-from="{to_text(iv.lo)}" data-to="{to_text(iv.hi)}" '
                    f'data-closed="{closed}" fill="{COLOURS["exit"]}"')
            what = f"every height exits for slopes {_interval(iv)}"
            x1, x2 = x(1 / iv.lo), x(1 / iv.hi)
            if iv.lo == iv.hi:
                parts.append(f'<circle cx="{x1:.3f}" cy="{bar + 5}" r="4" {data}>'
                             f'<title>{escape(what)}</title></circle>')
            else:
                parts.append(f'<rect x="{x1:.3f}" y="{bar}" width="{x2 - x1:.3f}" height="10" '
                             f'{data}><title>{escape(what)}</title></rect>')
    if title:
        parts.append(f'<text x="{_LEFT}" y="16">{escape(title)}</text>')
    parts.append("</svg>")
    return "\n".join(parts)


def _interval(iv: Any) -> str:
    if iv.lo == iv.hi:
        return f"s = {to_text(iv.lo)}"
    return (f"{'[' if iv.lo_closed else '('}{to_text(iv.lo)}, {to_text(iv.hi)}"
            f"{']' if iv.hi_closed else ')'}")
