"""Subcommands beyond ``decide``: partition, prove, orbits, render, map, search."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

__all__ = ["register"]


def _partition(args: argparse.Namespace, each: Callable[..., int]) -> int:
    from solver.partition import partition, partition_json
    from solver.spec import parse_spec

    def answer(obj: object) -> dict[str, Any]:
        spec = parse_spec(obj, need_y0=False)
        if spec.start is not None:
            from solver.errors import InvalidStart

            raise InvalidStart("must be absent for a partition", field="start.y0")
        return partition_json(partition(spec.chain, spec.slope, spec.heading,
                                        budget=args.budget))

    return each(args.file, answer)


def register(sub: Any, each: Callable[..., int]) -> None:
    """Add the subcommands that exist so far to the ``pipechain`` parser."""
    from solver.engine import DEFAULT_BUDGET

    p = sub.add_parser("partition", help="split all entry heights y0 by outcome, exactly")
    p.add_argument("file", help="specs without start.y0; a path or - for stdin")
    p.add_argument("--budget", type=int, default=DEFAULT_BUDGET,
                   help="junction crossings per piece, for an irrational slope")
    p.set_defaults(run=lambda a: _partition(a, each))
