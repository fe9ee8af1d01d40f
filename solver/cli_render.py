"""``pipechain render`` and ``pipechain map``: pictures of a spec and of its escape map."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from solver.cli import read_specs
from solver.errors import InvalidInput

__all__ = ["register"]


def _first_spec(path: str) -> object:
    import sys

    text = sys.stdin.read() if path == "-" else Path(path).read_text(encoding="utf-8")
    for spec in read_specs(text):
        return spec
    raise InvalidInput("no spec in the input", field="")


def _render(args: argparse.Namespace) -> int:
    from solver.render import spec_svg

    svg = spec_svg(_first_spec(args.file))
    Path(args.output).write_text(svg, encoding="utf-8")
    print(json.dumps({"written": args.output, "bytes": len(svg)}))
    return 0


def _slope_grid(text: str) -> list[Any]:
    from gmpy2 import mpq

    from solver.numbers.parse import parse_rational

    parts = text.split(":")
    if len(parts) != 3:
        raise InvalidInput("must be A:B:N", field="slopes")
    a, b = (mpq(parse_rational(x, field="slopes")) for x in parts[:2])
    n = int(parts[2]) if parts[2].isdigit() else 0
    if not (0 < a < b and 2 <= n <= 2000):
        raise InvalidInput("need 0 < A < B and 2 <= N <= 2000", field="slopes")
    return [a + (b - a) * mpq(j, n - 1) for j in range(n)]


def escape_map(obj: object, slopes: list[Any]) -> list[tuple[Any, Any]]:
    """One exact partition per slope: the columns of the escape map."""
    from solver.partition import partition
    from solver.spec import parse_chain

    chain = parse_chain(obj.get("chain") if isinstance(obj, dict) else obj)
    start = obj.get("start", {}) if isinstance(obj, dict) else {}
    heading = start.get("heading", "up") if isinstance(start, dict) else "up"
    return [(s, partition(chain, s, heading)) for s in slopes]


def _map(args: argparse.Namespace) -> int:
    obj = _first_spec(args.file)
    columns = escape_map(obj, _slope_grid(args.slopes))
    if args.output.endswith(".png"):
        from solver.render_png import escape_map_png

        escape_map_png(columns, args.output)
    else:
        from solver.render import escape_map_svg

        Path(args.output).write_text(escape_map_svg(columns), encoding="utf-8")
    share = [float(p.measure.get("exit", 0)) for _, p in columns]
    print(json.dumps({"written": args.output, "columns": len(columns),
                      "mean_exit_share": sum(share) / len(share)}))
    return 0


def register(sub: Any) -> None:
    r = sub.add_parser("render", help="SVG of a chain with its trajectory (or partition strip)")
    r.add_argument("file")
    r.add_argument("-o", "--output", required=True)
    r.set_defaults(run=_render)
    m = sub.add_parser("map", help="the escape map: exact partitions over a slope grid")
    m.add_argument("file")
    m.add_argument("--slopes", required=True, metavar="A:B:N")
    m.add_argument("-o", "--output", required=True, help=".svg, or .png (matplotlib)")
    m.set_defaults(run=_map)
