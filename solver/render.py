"""SVG pictures: a chain with its trajectory, the partition strip, and the escape map.

Drawing is the one place floats are used: every position is computed exactly first
and converted only to place ink.  Outcome colours are fixed so that pictures compare.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from html import escape
from typing import TYPE_CHECKING, Any

from solver.engine import Decision
from solver.geometry import Chain
from solver.partition import Partition

if TYPE_CHECKING:
    from solver.joints import JointDecision

__all__ = ["COLOURS", "escape_map_svg", "partition_svg", "spec_svg", "trajectory_svg"]

COLOURS = {"exit": "#2e7d32", "returned": "#c62828", "corner": "#f9a825",
           "trapped": "#6a1b9a", "undecided": "#9e9e9e"}
_WALL, _OPENING = "#212121", "#1e88e5"


def _frame(points: Sequence[tuple[float, float]], width: int, margin: float
           ) -> tuple[float, float, float, int]:
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    span = max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
    scale = (width - 2 * margin) / span
    height = int((max(ys) - min(ys)) * scale + 2 * margin) + 40
    return min(xs), max(ys), scale, height


def trajectory_svg(chain: Chain, decision: Decision | JointDecision | None = None, *,
                   start: tuple[Any, Any] | None = None, width: int = 640,
                   title: str = "", rounded: Mapping[Any, tuple[Any, Any]] | None = None
                   ) -> str:
    """The pipe (walls black, openings blue, corners dotted) and the robot's path.

    ``decision`` (a :class:`~solver.engine.Decision`, or a joints decision whose points
    may be certified balls, drawn at their midpoints) should carry a trace
    (``run(..., trace_cap=N)``); ``start`` is its first point.  The final event is marked
    in the outcome's colour.  ``rounded`` maps a vertex that a circular joint rounds off
    to its arc's ``(radius, centre)`` (:attr:`solver.joints.JointChain.rounded`): the
    outline then draws SVG arcs there, and the path's chords cross the annulus.
    """
    margin = 20.0
    ring = [(float(x), float(y)) for x, y in chain.polygon]
    x0, y1, scale, height = _frame(ring, width, margin)

    def px(p: tuple[Any, Any]) -> tuple[float, float]:
        return (margin + (float(p[0]) - x0) * scale, margin + (y1 - float(p[1])) * scale)

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">',
             '<rect width="100%" height="100%" fill="white"/>']
    arcs = rounded or {}
    if arcs:
        outline = _rounded_outline(chain.polygon, arcs, px, scale)
        parts.append(f'<path d="{outline}" fill="#f5f5f5" stroke="{_WALL}" stroke-width="2"/>')
    else:
        pts = " ".join(f"{a:.2f},{b:.2f}" for a, b in (px(p) for p in chain.polygon))
        parts.append(f'<polygon points="{pts}" fill="#f5f5f5" stroke="{_WALL}" '
                     'stroke-width="2"/>')
    for a, b in chain.openings:
        (ax, ay), (bx, by) = px(a), px(b)
        parts.append(f'<line x1="{ax:.2f}" y1="{ay:.2f}" x2="{bx:.2f}" y2="{by:.2f}" '
                     f'stroke="{_OPENING}" stroke-width="4" stroke-dasharray="6 3"/>')
    for v in chain.polygon:
        if tuple(v) in arcs:
            continue                # a rounded corner is no corner
        cx, cy = px(v)
        parts.append(f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="2.5" fill="{_WALL}"/>')
    if decision is not None:
        path = ([start] if start is not None else []) + list(decision.trace or ())
        if decision.at is not None:
            path.append(decision.at)
        if len(path) >= 2:
            line = " ".join(f"{a:.2f},{b:.2f}" for a, b in (px(p) for p in path))
            parts.append(f'<polyline points="{line}" fill="none" stroke="#455a64" '
                         f'stroke-width="1.2" stroke-opacity="0.8"/>')
        for p in decision.trace or ():
            cx, cy = px(p)
            parts.append(f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="2" fill="#455a64"/>')
        colour = COLOURS[decision.outcome.value]
        if decision.at is not None:
            cx, cy = px(decision.at)
            parts.append(f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="6" fill="none" '
                         f'stroke="{colour}" stroke-width="3"/>')
        label = f"{decision.outcome.value}, {decision.bounces} bounces"
        parts.append(f'<text x="{margin}" y="{height - 12}" fill="{colour}">'
                     f'{escape(title + (": " if title else "") + label)}</text>')
    parts.append("</svg>")
    return "\n".join(parts)


def _rounded_outline(ring: Sequence[tuple[Any, Any]], arcs: Mapping[Any, tuple[Any, Any]],
                     px: Any, scale: float) -> str:
    """The SVG path of the pipe's outline, each rounded vertex replaced by its quarter arc.

    The arc of radius ``rho`` meets the vertex's two (axis-parallel) edges at ``rho`` from
    the vertex, so its ends are exact; the sweep flag is the sign of the turn from the
    first end to the second about the centre, in screen coordinates (y down)."""
    out: list[str] = []
    n = len(ring)
    for j, v in enumerate(ring):
        v = tuple(v)
        if v not in arcs:
            out.append(f"{'L' if out else 'M'} {_xy(px(v))}")
            continue
        rho, centre = arcs[v]
        ends = [_toward(v, tuple(ring[(j + d) % n]), rho) for d in (-1, 1)]
        out.append(f"{'L' if out else 'M'} {_xy(px(ends[0]))}")
        (ax, ay), (bx, by), (cx, cy) = px(ends[0]), px(ends[1]), px(centre)
        sweep = 1 if (ax - cx) * (by - cy) - (ay - cy) * (bx - cx) > 0 else 0
        radius = float(rho) * scale
        out.append(f"A {radius:.2f} {radius:.2f} 0 0 {sweep} {_xy(px(ends[1]))}")
    return " ".join(out) + " Z"


def _toward(v: tuple[Any, Any], w: tuple[Any, Any], d: Any) -> tuple[Any, Any]:
    """The point at distance ``d`` from ``v`` towards ``w`` on an axis-parallel edge."""
    sx = (w[0] > v[0]) - (w[0] < v[0])
    sy = (w[1] > v[1]) - (w[1] < v[1])
    return v[0] + sx * d, v[1] + sy * d


def _xy(p: tuple[float, float]) -> str:
    return f"{p[0]:.2f},{p[1]:.2f}"


def partition_svg(p: Partition, *, width: int = 640, title: str = "") -> str:
    """The strip y0 in (0, 1), coloured by outcome; points between intervals as ticks."""
    margin, bar = 20.0, 28
    inner = width - 2 * margin
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="90" '
             f'font-family="sans-serif" font-size="12">',
             '<rect width="100%" height="100%" fill="white"/>']
    for iv in p.intervals:
        a, b = float(iv.lo), float(iv.hi)
        parts.append(f'<rect x="{margin + a * inner:.2f}" y="20" width="{(b - a) * inner:.2f}" '
                     f'height="{bar}" fill="{COLOURS[iv.outcome.value]}">'
                     f'<title>{iv.outcome.value}: ({float(iv.lo):.6g}, {float(iv.hi):.6g})</title>'
                     f'</rect>')
    for pt in p.points:
        x = margin + float(pt.y0) * inner
        parts.append(f'<line x1="{x:.2f}" y1="16" x2="{x:.2f}" y2="{20 + bar + 4}" '
                     f'stroke="{COLOURS[pt.decision.outcome.value]}" stroke-width="2"/>')
    legend = ", ".join(f"{k} {float(v):.4f}" for k, v in sorted(p.measure.items()))
    parts.append(f'<text x="{margin}" y="70">{escape((title + ": ") if title else "")}'
                 f'y0 in (0,1): {escape(legend)}</text>')
    parts.append("</svg>")
    return "\n".join(parts)


def escape_map_svg(columns: Sequence[tuple[Any, Partition]], *, width: int = 640,
                   height: int = 400, title: str = "") -> str:
    """The escape map: one exact partition per slope, slope across, y0 up."""
    margin = 40.0
    n = max(len(columns), 1)
    col_w = (width - 2 * margin) / n
    inner_h = height - 2 * margin
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'font-family="sans-serif" font-size="12">',
             '<rect width="100%" height="100%" fill="white"/>']
    for j, (_slope, p) in enumerate(columns):
        x = margin + j * col_w
        for iv in p.intervals:
            top = margin + (1 - float(iv.hi)) * inner_h
            h = (float(iv.hi) - float(iv.lo)) * inner_h
            parts.append(f'<rect x="{x:.2f}" y="{top:.2f}" width="{col_w + 0.3:.2f}" '
                         f'height="{h:.3f}" fill="{COLOURS[iv.outcome.value]}"/>')
    if columns:
        first, last = float(columns[0][0]), float(columns[-1][0])
        parts.append(f'<text x="{margin}" y="{height - 12}">slope {first:.4g}</text>')
        parts.append(f'<text x="{width - margin - 80}" y="{height - 12}">slope {last:.4g}</text>')
    parts.append(f'<text x="4" y="{margin - 8}">y0=1</text>')
    parts.append(f'<text x="4" y="{height - margin + 14}">y0=0</text>')
    if title:
        parts.append(f'<text x="{margin}" y="16">{escape(title)}</text>')
    parts.append("</svg>")
    return "\n".join(parts)


def spec_svg(obj: object, *, trace_cap: int = 5000) -> str:
    """SVG of a spec (JSON, or a parsed :class:`~solver.spec.Spec`): with ``start.y0`` its
    trajectory, without it the partition strip too."""
    from solver.engine import EntranceStart, run
    from solver.errors import InvalidChain
    from solver.partition import partition
    from solver.query import RenderQuery, parse_query
    from solver.spec import Spec

    if isinstance(obj, Spec):
        spec = obj
        if spec.joints is not None and spec.start is None:
            raise InvalidChain("the partition strip is not drawn with circular joints yet",
                               field="chain.joints")
    else:
        query = parse_query(obj, kind="render")         # the one edge parser
        assert isinstance(query, RenderQuery)
        spec = query.spec
    if spec.start is None:
        p = partition(spec.chain, spec.slope, spec.heading)
        return partition_svg(p, title=f"slope {spec.canonical()['start']['slope']}")
    first = ((0, spec.start.y0) if isinstance(spec.start, EntranceStart)
             else spec.start.point)
    if spec.joints is not None:
        # circular joints (docs/joints.md): the joints engine's certified trace, and arcs
        from solver.joints import run_joints

        assert isinstance(spec.start, EntranceStart)
        jd = run_joints(spec.joints, spec.start, trace_cap=trace_cap)
        return trajectory_svg(spec.chain, jd, start=first, rounded=spec.joints.rounded)
    d = run(spec.chain, spec.start, trace_cap=trace_cap)
    return trajectory_svg(spec.chain, d, start=first)
