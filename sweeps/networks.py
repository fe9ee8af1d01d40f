"""A first sweep over networks (docs/networks.md, "A first sweep").

* In a T-junction, which opening does a robot reach, by slope?  Starts on one opening at
  15 offsets and both headings, at every slope ``p/q`` with ``1 <= p, q <= 6``.
* In a ring with two ports, can a robot be trapped?  From a port, never: the engine's
  invariant (docs/networks.md, "The rational bound") would stop it, and every start here
  is decided.  Free starts on a grid of points and small velocities: how many are
  trapped, and with which periods.

``python -m sweeps.networks`` prints the tables of the doc; ``--pictures DIR`` writes
its pictures (:func:`pictures`).  Everything is exact; the sweep only counts the
engine's answers.

``pipechain search --target network:SHAPE[:FROM]`` runs the same sweeps on a named shape
of :data:`SHAPES` (:func:`parse_network_target`): with ``FROM`` an opening (default the
shape's first), one row per slope of ``--slopes`` says where the starts end
(:func:`opening_rows`); with ``FROM`` = ``free``, the free starts' trapped orbits are the
hits (:func:`trapped_orbits`), each a network spec replayed through the edge parser
before it is reported.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from gmpy2 import mpq

from solver.engine import FreeStart
from solver.errors import InvalidInput
from solver.networks import Network, OpeningStart, run_network
from solver.networks.constructors import ring, t_junction
from solver.networks.spec import parse_network, parse_network_start
from solver.numbers.exact import to_text

__all__ = ["SHAPES", "NetworkTarget", "opening_by_slope", "opening_rows",
           "parse_network_target", "pictures", "ring_free_orbits", "slopes_up_to",
           "trapped_orbits"]

SHAPES: dict[str, dict[str, Any]] = {
    "t-junction": {"t_junction": {"bar": "5", "stem": "2", "at": "2"}},
    "cross": {"cross": {"east": "3", "north": "2", "west": "2", "south": "2"}},
    "ring": {"ring": {"width": "6", "height": "5", "ports": [
        {"name": "in", "side": "south", "offset": "1", "size": "1"},
        {"name": "out", "side": "north", "offset": "4", "size": "1"}]}},
    "variable-width": {"variable_width": {"lengths": ["3", "4", "2"],
                                          "widths": ["1", "2", "1/2"],
                                          "turns": ["left", "right"]}},
}
"""The named networks of ``--target network:SHAPE`` (the JSON of docs/networks.md)."""

OFFSETS = 15  # starts j/16 of the opening, j = 1..15, as in the doc's tables


@dataclass(frozen=True)
class NetworkTarget:
    """``network:SHAPE[:FROM]``: a shape of :data:`SHAPES` and an opening, or ``free``."""

    shape: str
    start: str              # an opening's name, or "free"
    network: Any            # the validated Network

    @property
    def text(self) -> str:
        return f"network:{self.shape}:{self.start}"


def parse_network_target(text: str) -> NetworkTarget:
    """Parse ``network:SHAPE[:FROM]``; an unknown shape or opening is an ``InvalidInput``
    naming ``target``."""
    _, _, rest = text.strip().partition(":")
    shape, _, start = rest.partition(":")
    if shape not in SHAPES:
        raise InvalidInput(f"unknown network {shape!r} (one of: {', '.join(SHAPES)}); use "
                           "network:SHAPE, network:SHAPE:OPENING or network:SHAPE:free",
                           field="target")
    net = parse_network(SHAPES[shape])
    names = [o.name for o in net.openings]
    start = start or names[0]
    if start != "free" and start not in names:
        raise InvalidInput(f"network {shape} has no opening {start!r} (one of: "
                           f"{', '.join(names)}, or free)", field="target")
    return NetworkTarget(shape, start, net)


def opening_rows(target: NetworkTarget, slopes: list[dict[str, str]],
                 headings: tuple[str, ...], *, budget: int) -> Iterator[dict[str, Any]]:
    """One row per slope (``{"slope": text}`` or ``{"angle": text}``): where the
    ``OFFSETS`` starts on ``target.start`` per heading end (an opening's name, ``corner``,
    ``undecided``), exactly."""
    net = target.network
    size = net.opening(target.start).size
    for slope in slopes:
        ends: Counter[str] = Counter()
        for j in range(1, OFFSETS + 1):
            for heading in headings:
                start = {"opening": target.start, "offset": to_text(size * mpq(j, OFFSETS + 1)),
                         **slope, "heading": heading}
                d = run_network(net, parse_network_start(net, start), budget=budget)
                ends[_label(d)] += 1
        yield {"network": target.shape, "from": target.start, **slope,
               "starts": sum(ends.values()), "ends": dict(sorted(ends.items()))}


def trapped_orbits(target: NetworkTarget, *, grid: int = 4, speed: int = 3
                   ) -> Iterator[dict[str, Any]]:
    """Every free start of :func:`ring_free_orbits`'s grid that is trapped, as a network
    spec replayed through :func:`solver.query.parse_query` (the answer must be
    ``trapped`` again, with the same period)."""
    from solver.answer import answer_json
    from solver.query import parse_query

    net = target.network
    x0, y0 = min(r[0] for r in net.rectangles), min(r[1] for r in net.rectangles)
    x1, y1 = max(r[2] for r in net.rectangles), max(r[3] for r in net.rectangles)
    velocities = [(p * sx, q * sy) for p in range(1, speed + 1) for q in range(1, speed + 1)
                  if Fraction(p, q).denominator == q for sx in (1, -1) for sy in (1, -1)]
    for i in range(int(x0 * grid) + 1, int(x1 * grid)):
        for j in range(int(y0 * grid) + 1, int(y1 * grid)):
            point = (mpq(i, grid), mpq(j, grid))
            if not net.contains_interior(*point):
                continue
            for vx, vy in velocities:
                d = run_network(net, FreeStart(point, (mpq(vx), mpq(vy))))
                if d.period is None:
                    continue
                spec = {"network": SHAPES[target.shape],
                        "start": {"point": [to_text(point[0]), to_text(point[1])],
                                  "velocity": [vx, vy]}}
                replay = answer_json(parse_query(spec, kind="network"))
                if replay["outcome"] != "trapped" or replay["period"] != d.period:
                    raise AssertionError(f"a trapped orbit did not replay: {spec}")
                yield {"spec": spec, "outcome": "trapped", "period": d.period,
                       "at": replay["at"]}


def slopes_up_to(n: int) -> list[mpq]:
    """Every distinct ``p/q`` with ``1 <= p, q <= n``, in increasing order."""
    return sorted({mpq(p, q) for p in range(1, n + 1) for q in range(1, n + 1)})


def _label(d) -> str:  # type: ignore[no-untyped-def]
    return d.opening if d.opening is not None else d.outcome.value


def opening_by_slope(net: Network, opening: str, slopes: list[mpq], offsets: int = 15
                     ) -> list[tuple[mpq, Counter[str]]]:
    """For each slope, where the starts on ``opening`` end (an opening's name, or corner)."""
    size = net.opening(opening).size
    rows = []
    for s in slopes:
        ends: Counter[str] = Counter()
        for j in range(1, offsets + 1):
            for heading in ("up", "down"):
                d = run_network(net, OpeningStart(opening, size * mpq(j, offsets + 1), s,
                                                  heading))
                ends[_label(d)] += 1
        rows.append((s, ends))
    return rows


def ring_free_orbits(net: Network, grid: int = 4, speed: int = 3
                     ) -> tuple[Counter[str], Counter[int], list[tuple[object, ...]]]:
    """Free starts at the interior points of ``(1/grid) Z^2`` with velocities ``(±p, ±q)``,
    ``1 <= p, q <= speed`` coprime: the outcomes, the periods of the trapped ones, and a
    few trapped examples ``(point, velocity, period)``."""
    x0, y0, x1, y1 = (min(r[0] for r in net.rectangles), min(r[1] for r in net.rectangles),
                      max(r[2] for r in net.rectangles), max(r[3] for r in net.rectangles))
    outcomes: Counter[str] = Counter()
    periods: Counter[int] = Counter()
    examples: list[tuple[object, ...]] = []
    velocities = [(p * sx, q * sy) for p in range(1, speed + 1) for q in range(1, speed + 1)
                  if Fraction(p, q).denominator == q for sx in (1, -1) for sy in (1, -1)]
    for i in range(int(x0 * grid) + 1, int(x1 * grid)):
        for j in range(int(y0 * grid) + 1, int(y1 * grid)):
            point = (mpq(i, grid), mpq(j, grid))
            if not net.contains_interior(*point):
                continue
            for vx, vy in velocities:
                d = run_network(net, FreeStart(point, (mpq(vx), mpq(vy))))
                outcomes[_label(d)] += 1
                if d.period is not None:
                    periods[d.period] += 1
                    if len(examples) < 5 and all(e[2] != d.period for e in examples):
                        examples.append((point, (vx, vy), d.period))
    return outcomes, periods, examples


def _text(q: mpq) -> str:
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


def _table(title: str, rows: list[tuple[mpq, Counter[str]]]) -> None:
    names = sorted({k for _, c in rows for k in c})
    print(f"\n{title}\n")
    print("| slope | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for s, c in rows:
        print(f"| {_text(s)} | " + " | ".join(str(c.get(n, 0)) for n in names) + " |")


def pictures(directory: str) -> list[str]:
    """The doc's pictures: a T-junction run, a ring from its port, a trapped ring orbit."""
    from pathlib import Path

    from solver.networks.render import network_svg

    t = t_junction(5, 2, at=2)
    r = ring(6, 5, ports=[("in", "south", 1, 1), ("out", "north", 4, 1)])
    cases: list[tuple[str, Network, OpeningStart | FreeStart, str]] = [
        ("networks-t.svg", t, OpeningStart("west", mpq(1, 3), mpq(3, 4), "up"),
         "T-junction from west, offset 1/3, slope 3/4"),
        ("networks-ring.svg", r, OpeningStart("in", mpq(1, 4), mpq(3, 2), "up"),
         "ring from in, offset 1/4, slope 3/2"),
        ("networks-ring-trapped.svg", r, FreeStart((mpq(1, 4), mpq(1, 4)), (mpq(3), mpq(2))),
         "ring, free start (1/4, 1/4), velocity (3, 2)"),
    ]
    written = []
    for name, net, start, title in cases:
        d = run_network(net, start, trace_cap=200)
        path = Path(directory) / name
        path.write_text(network_svg(net, start, d, title=title), encoding="utf-8")
        written.append(str(path))
    return written


def main() -> None:
    import sys

    if sys.argv[1:2] == ["--pictures"]:
        for path in pictures(sys.argv[2] if len(sys.argv) > 2 else "docs"):
            print(path)
        return
    t = t_junction(5, 2, at=2)
    for opening in ("west", "south"):
        _table(f"T-junction bar 5, stem 2 at x = 2, from {opening} (30 starts per slope)",
               opening_by_slope(t, opening, slopes_up_to(6)))
    r = ring(6, 5, ports=[("in", "south", 1, 1), ("out", "north", 4, 1)])
    _table("ring 6 x 5, ports in (south, [1, 2]) and out (north, [4, 5]), from in",
           opening_by_slope(r, "in", slopes_up_to(4)))
    outcomes, periods, examples = ring_free_orbits(r)
    print(f"\nfree starts in the ring: {dict(sorted(outcomes.items()))}")
    print(f"periods of the trapped ones: {dict(sorted(periods.items()))}")
    for point, v, period in examples:
        print(f"  trapped: point ({_text(point[0])}, {_text(point[1])}) "  # type: ignore[index]
              f"velocity {v} period {period}")


if __name__ == "__main__":
    main()
