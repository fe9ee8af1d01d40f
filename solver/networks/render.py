"""SVG pictures of a network and a trajectory in it (the chain pictures' colours).

Walls are the cells' sides and the parts of their top and bottom edges that are not
portals; openings are blue, dashed and named; corners are dots.  As in
:mod:`solver.render`, every position is exact until it is converted to place ink.
"""

from __future__ import annotations

from html import escape
from typing import Any

from solver.engine import FreeStart
from solver.networks.cells import PORTAL
from solver.networks.engine import NetworkDecision, OpeningStart, run_network
from solver.networks.model import Network
from solver.networks.spec import NetworkSpec
from solver.render import COLOURS

__all__ = ["RENDER_TRACE", "network_spec_svg", "network_svg", "start_point"]

RENDER_TRACE = 2_000
"""Bounce points drawn when no trace length is asked for (``pipechain render``)."""

_WALL, _OPENING, _PATH = "#212121", "#1e88e5", "#455a64"


def start_point(net: Network, start: OpeningStart | FreeStart) -> tuple[Any, Any]:
    """Where a start begins: on its opening at its offset, or its free point."""
    if isinstance(start, FreeStart):
        return start.point
    o = net.opening(start.opening)
    (rx, ry), (tx, ty) = o.right_end, o.tangent
    return rx + start.offset * tx, ry + start.offset * ty


def _walls(net: Network) -> list[tuple[Any, Any, Any, Any]]:
    """Wall and opening segments ``(x1, y1, x2, y2)``: cell sides, and edge gaps between
    portals."""
    out = []
    for c in net.cells:
        out += [(c.xa, c.ya, c.xa, c.yb), (c.xb, c.ya, c.xb, c.yb)]
        for edge, y in ((0, c.ya), (1, c.yb)):
            x = c.xa
            for p1, p2, kind, _ in c.edges[edge]:
                if kind == PORTAL:
                    if p1 > x:
                        out.append((x, y, p1, y))
                    x = p2
            if x < c.xb:
                out.append((x, y, c.xb, y))
    return out


def network_svg(net: Network, start: OpeningStart | FreeStart | None = None,
                decision: NetworkDecision | None = None, *, width: int = 640,
                title: str = "") -> str:
    """The network and, with ``decision`` (run with ``trace_cap``), the robot's path."""
    margin = 44.0
    xs = [float(v) for r in net.rectangles for v in (r[0], r[2])]
    ys = [float(v) for r in net.rectangles for v in (r[1], r[3])]
    span = max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
    scale = (width - 2 * margin) / span
    height = int((max(ys) - min(ys)) * scale + 2 * margin) + 40
    x0, y1 = min(xs), max(ys)

    def px(p: tuple[Any, Any]) -> tuple[float, float]:
        return (margin + (float(p[0]) - x0) * scale, margin + (y1 - float(p[1])) * scale)

    def line(a: tuple[Any, Any], b: tuple[Any, Any], style: str) -> str:
        (ax, ay), (bx, by) = px(a), px(b)
        return f'<line x1="{ax:.2f}" y1="{ay:.2f}" x2="{bx:.2f}" y2="{by:.2f}" {style}/>'

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">',
             '<rect width="100%" height="100%" fill="white"/>']
    for c in net.cells:
        (ax, ay), (bx, by) = px((c.xa, c.yb)), px((c.xb, c.ya))
        parts.append(f'<rect x="{ax:.2f}" y="{ay:.2f}" width="{bx - ax:.2f}" '
                     f'height="{by - ay:.2f}" fill="#f5f5f5"/>')
    for x1, ya, x2, yb in _walls(net):
        parts.append(line((x1, ya), (x2, yb), f'stroke="{_WALL}" stroke-width="2"'))
    for o in net.openings:
        parts.append(line(o.a, o.b, f'stroke="{_OPENING}" stroke-width="4" '
                                    'stroke-dasharray="6 3"'))
        mx, my = px(((o.a[0] + o.b[0]) / 2, (o.a[1] + o.b[1]) / 2))
        nx, ny = o.inward
        parts.append(f'<text x="{mx - 14 * nx:.2f}" y="{my + 14 * ny + 4:.2f}" '
                     f'text-anchor="middle" fill="{_OPENING}">{escape(o.name)}</text>')
    for v in net.corners:
        cx, cy = px(v)
        parts.append(f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="2.5" fill="{_WALL}"/>')
    if decision is not None:
        path = ([start_point(net, start)] if start is not None else [])
        path += list(decision.trace or ())
        if decision.at is not None and decision.period is None:
            path.append(decision.at)
        if len(path) >= 2:
            pts = " ".join(f"{a:.2f},{b:.2f}" for a, b in (px(p) for p in path))
            parts.append(f'<polyline points="{pts}" fill="none" stroke="{_PATH}" '
                         'stroke-width="1.2" stroke-opacity="0.8"/>')
        colour = COLOURS[decision.outcome.value]
        if decision.at is not None:
            cx, cy = px(decision.at)
            parts.append(f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="6" fill="none" '
                         f'stroke="{colour}" stroke-width="3"/>')
        where = f" by {decision.opening}" if decision.opening else ""
        period = f", period {decision.period}" if decision.period else ""
        label = f"{decision.outcome.value}{where}, {decision.bounces} bounces{period}"
        parts.append(f'<text x="{margin}" y="{height - 12}" fill="{colour}">'
                     f'{escape(title + (": " if title else "") + label)}</text>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def network_spec_svg(spec: NetworkSpec, *, budget: int, trace_cap: int | None = None) -> str:
    """The picture of a network spec: its network, and the path decided from its start.

    The decision is the engine's (:func:`~solver.networks.engine.run_network`, with
    ``budget`` events for an irrational slope), run with ``trace_cap`` bounce points
    (default :data:`RENDER_TRACE`); the path drawn is those points, exactly placed.
    """
    cap = RENDER_TRACE if trace_cap is None else trace_cap
    decision = run_network(spec.network, spec.start, budget=budget, trace_cap=cap)
    return network_svg(spec.network, spec.start, decision)
