"""``pipechain render`` and ``pipechain map``: pictures of a spec and of its escape map."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import click

from cli.io import STDIO, first_spec, print_json, write_output
from cli.params import RangeType, file_argument, output_option
from solver.errors import InvalidInput
from solver.numbers.ranges import Range

__all__ = ["escape_map", "map_", "render"]

MAX_COLUMNS = 2000


@click.command()
@file_argument(what="the first spec is drawn")
@output_option(required=True, help="the SVG file to write")
def render(file: str, output: str) -> int:
    """SVG of a chain with its trajectory (without start.y0: its partition strip).

    Prints {"written": PATH, "bytes": N} (on stderr when the SVG goes to stdout).
    """
    from solver.render import spec_svg

    svg = spec_svg(first_spec(file))
    write_output(output, svg)
    print_json({"written": output, "bytes": len(svg)}, err=output == STDIO)
    return 0


def _slope_grid(grid: Range) -> list[Any]:
    assert grid.n is not None
    if not (0 < grid.lo < grid.hi and 2 <= grid.n <= MAX_COLUMNS):
        raise InvalidInput(f"need 0 < A < B and 2 <= N <= {MAX_COLUMNS}", field="slopes")
    return grid.grid()


def escape_map(obj: object, slopes: list[Any]) -> list[tuple[Any, Any]]:
    """One exact partition per slope: the columns of the escape map."""
    from solver.partition import partition
    from solver.spec import parse_chain

    chain = parse_chain(obj.get("chain") if isinstance(obj, dict) else obj)
    start = obj.get("start", {}) if isinstance(obj, dict) else {}
    heading = start.get("heading", "up") if isinstance(start, dict) else "up"
    return [(s, partition(chain, s, heading)) for s in slopes]


def _png(columns: list[tuple[Any, Any]], output: str) -> None:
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
@click.option("--slopes", type=RangeType(count=True), required=True,
              help=f"N slopes evenly spaced from A to B (0 < A < B, 2 <= N <= {MAX_COLUMNS})")
@output_option(required=True, help="the picture to write: .svg, or .png (matplotlib)")
@click.option("--format", "fmt", type=click.Choice(["svg", "png"]), default=None,
              help="the picture's format (default: from the suffix of -o; svg for -)")
def map_(file: str, slopes: Range, output: str, fmt: str | None) -> int:
    """The escape map: one exact partition of the entry heights per slope of a grid.

    Prints {"written", "columns", "mean_exit_share"} (on stderr when the picture goes to
    stdout).
    """
    obj = first_spec(file)
    columns = escape_map(obj, _slope_grid(slopes))
    if fmt is None:
        fmt = "png" if output.endswith(".png") else "svg"
    if fmt == "png":
        _png(columns, output)
    else:
        from solver.render import escape_map_svg

        write_output(output, escape_map_svg(columns))
    share = [float(p.measure.get("exit", 0)) for _, p in columns]
    print_json({"written": output, "columns": len(columns),
                "mean_exit_share": sum(share) / len(share)}, err=output == STDIO)
    return 0
