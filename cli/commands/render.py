"""``pipechain render`` and ``pipechain map``: pictures of a spec and of its escape map.

The first spec of the file is validated by :func:`solver.query.parse_query` (kind
``render``, the body of ``POST /v1/render``; kind ``map``, a chain and a heading, with
``--slopes`` as the ``slopes`` option), then drawn.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from cli.io import STDIO, first_spec, print_json, write_output
from cli.params import file_argument, output_option
from solver.errors import InvalidInput
from solver.numbers.exact import to_text
from solver.numbers.ranges import parse_range
from solver.query import MAX_MAP_COLUMNS

if TYPE_CHECKING:
    from gmpy2 import mpq

    from solver.partition import Partition

__all__ = ["map_", "render"]


def _query(kind: str, obj: object, options: dict[str, object] | None = None) -> Any:
    from solver.budgets import Bounds
    from solver.query import parse_query

    return parse_query(obj, kind=kind, options=options, bounds=Bounds.from_env())


@click.command()
@file_argument(what="the first spec is drawn")
@output_option(required=True, help="the SVG file to write")
def render(file: str, output: str) -> int:
    """SVG of a chain with its trajectory (without start.y0: its partition strip), or
    of a network spec (a ``network`` member, docs/networks.md) with its path.

    Prints {"written": PATH, "bytes": N} (on stderr when the SVG goes to stdout).
    """
    from solver.answer import answer_json
    from solver.networks.spec import is_network_spec

    spec = first_spec(file)
    if is_network_spec(spec):
        svg = _network_svg(spec)
    else:
        svg = answer_json(_query("render", spec))["svg"]
    write_output(output, svg)
    print_json({"written": output, "bytes": len(svg)}, err=output == STDIO)
    return 0


def _network_svg(spec: object) -> str:
    """A network spec's picture: parsed as ``pipechain decide`` reads it (kind ``network``),
    decided with the picture's trace, and drawn (the SVG of ``POST /v1/network/render``)."""
    from solver.networks.render import RENDER_TRACE, network_spec_svg

    query = _query("network", spec, {"trace": RENDER_TRACE})
    return network_spec_svg(query.spec, budget=query.events, trace_cap=query.trace)


def _png(columns: list[tuple[mpq, Partition]], output: str) -> None:
    from solver.render_png import escape_map_png

    if output != STDIO:
        escape_map_png(columns, output)
        return
    fd, tmp = tempfile.mkstemp(suffix=".png")
    os.close(fd)
    try:
        escape_map_png(columns, tmp)
        write_output(STDIO, Path(tmp).read_bytes())
    finally:
        os.unlink(tmp)


@click.command("map")
@file_argument(what="the first spec's chain and heading are mapped")
@click.option("--slopes", required=True, metavar="A:B | A:B:N",
              help="A:B (0 < A < B): the exact map, drawn from the atlas's cells; A:B:N: "
                   f"N slopes evenly spaced from A to B, sampled (2 <= N <= {MAX_MAP_COLUMNS})")
@click.option("--budget", type=int, default=None,
              help="with A:B, the atlas's most cells (what is left is drawn undecided)")
@output_option(required=True, help="the picture to write: .svg, or .png (matplotlib, A:B:N)")
@click.option("--format", "fmt", type=click.Choice(["svg", "png"]), default=None,
              help="the picture's format (default: from the suffix of -o; svg for -)")
def map_(file: str, slopes: str, budget: int | None, output: str, fmt: str | None) -> int:
    """The escape map over slopes and entry heights.

    With --slopes A:B it is exact: the atlas's cells (solver.atlas) as vector polygons,
    slope across (the axis is linear in u = 1/slope, where the cells have straight sides),
    y0 up, the slopes that guarantee escape marked under the axis; it prints {"written",
    "cells", "complete", "area", "exit_slopes"}.  With --slopes A:B:N it samples: one
    exact partition of the entry heights per slope of the grid; it prints {"written",
    "columns", "mean_exit_share"}.  The spec's start gives only the heading.  (On stderr
    when the picture goes to stdout.)
    """
    if fmt is None:
        fmt = "png" if output.endswith(".png") else "svg"
    if slopes.count(":") == 1:
        return _exact_map(file, slopes, budget, output, fmt)
    if budget is not None:
        raise InvalidInput("applies only with --slopes A:B (the exact map)", field="budget")
    grid_range = parse_range(slopes, field="slopes", count=True)
    from solver.answer import escape_map, map_json

    grid = [to_text(grid_range.lo), to_text(grid_range.hi), grid_range.n]
    columns = escape_map(_query("map", first_spec(file), {"slopes": grid}))
    if fmt == "png":
        _png(columns, output)
    else:
        from solver.render import escape_map_svg

        write_output(output, escape_map_svg(columns))
    print_json(map_json(output, columns), err=output == STDIO)
    return 0


def _exact_map(file: str, slopes: str, budget: int | None, output: str, fmt: str) -> int:
    """``map --slopes A:B``: the atlas of the first spec, drawn from its cells."""
    if fmt != "svg":
        raise InvalidInput("the exact map (--slopes A:B) is vector SVG only; give A:B:N for "
                           "a sampled PNG", field="format")
    from solver.answer import atlas_map

    query = _query("atlas", {"spec": first_spec(file), "slopes": slopes, "budget": budget})
    answer = atlas_map(query)
    write_output(output, answer.pop("svg"))
    print_json({"written": output, **answer}, err=output == STDIO)
    return 0
