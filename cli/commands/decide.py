"""``pipechain decide`` and ``pipechain partition``: the engine on each spec of a file."""

from __future__ import annotations

from typing import Any

import click

from cli.io import each
from cli.params import file_argument
from solver.engine import DEFAULT_BUDGET

__all__ = ["decide", "partition"]


@click.command()
@file_argument()
@click.option("--trace", is_flag=True, help="add the bounce points to each answer")
@click.option("--trace-cap", type=int, default=10_000, show_default=True,
              help="at most this many bounce points with --trace")
@click.option("--budget", type=int, default=DEFAULT_BUDGET, show_default=True,
              help="junction crossings allowed for an irrational slope")
def decide(file: str, trace: bool, trace_cap: int, budget: int) -> int:
    """Decide the outcome of each spec: exit, returned, corner or trapped.

    One JSON answer per line, in input order; an invalid spec gets its error on its line.
    """
    from solver.answer import decision_json
    from solver.decide import decide as decide_spec

    def answer(spec: object) -> dict[str, Any]:
        return decision_json(decide_spec(spec, budget=budget,
                                         trace=trace_cap if trace else None))

    return each(file, answer)


@click.command()
@file_argument(what="specs without start.y0")
@click.option("--budget", type=int, default=DEFAULT_BUDGET, show_default=True,
              help="junction crossings per piece, for an irrational slope")
def partition(file: str, budget: int) -> int:
    """Split all entry heights y0 by outcome, exactly: maximal open intervals of one
    outcome and the points between them, with exact ends and measures."""
    from solver.certified import partition_answer
    from solver.errors import InvalidStart
    from solver.partition import partition as partition_of
    from solver.spec import parse_spec

    def answer(obj: object) -> dict[str, Any]:
        spec = parse_spec(obj, need_y0=False)
        if spec.start is not None:
            raise InvalidStart("must be absent for a partition", field="start.y0")
        return partition_answer(spec.chain, spec.slope, spec.heading,
                                partition_of(spec.chain, spec.slope, spec.heading,
                                             budget=budget))

    return each(file, answer)

