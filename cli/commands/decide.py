"""``pipechain decide`` and ``pipechain partition``: the engine on each spec of a file.

Each spec is the body of ``POST /v1/decide`` (``/v1/partition``) and the flags are its
query string, validated by :func:`solver.query.parse_query`; a flag left out takes the
layered default of :mod:`solver.budgets` (``PIPECHAIN_CROSSINGS``, ...), as on the server.
"""

from __future__ import annotations

import click

from cli.io import answer_each
from cli.params import file_argument
from solver.budgets import DEFAULT_LIMITS

__all__ = ["decide", "partition"]

_BUDGET = f"(default: $PIPECHAIN_CROSSINGS, else {DEFAULT_LIMITS.crossings})"


@click.command()
@file_argument()
@click.option("--trace", is_flag=True, help="add the bounce points to each answer")
@click.option("--trace-cap", type=int, default=None,
              help="at most this many bounce points with --trace "
                   f"(default: {DEFAULT_LIMITS.trace})")
@click.option("--budget", type=int, default=None,
              help="exact engine steps allowed for an irrational slope (docs/model.md, "
                   f"The budget) {_BUDGET}")
def decide(file: str, trace: bool, trace_cap: int | None, budget: int | None) -> int:
    """Decide the outcome of each spec: exit, returned, corner or trapped.

    One JSON answer per line, in input order; an invalid spec gets its error on its line.
    A spec with a ``network`` member (docs/networks.md) is decided in that network.
    """
    cap = (DEFAULT_LIMITS.trace if trace_cap is None else trace_cap) if trace else None
    return answer_each(file, _kind, options={"budget": budget, "trace": cap})


def _kind(spec: object) -> str:
    """A spec with a ``network`` member is a network decision (docs/networks.md)."""
    return "network" if isinstance(spec, dict) and "network" in spec else "decide"


@click.command()
@file_argument(what="specs without start.y0")
@click.option("--budget", type=int, default=None,
              help=f"junction crossings per piece, for an irrational slope {_BUDGET}")
def partition(file: str, budget: int | None) -> int:
    """Split all entry heights y0 by outcome, exactly: maximal open intervals of one
    outcome and the points between them, with exact ends and measures.

    A spec with a ``network`` member splits the offsets of its ``start.opening``, by
    outcome and opening reached (docs/networks.md).
    """
    return answer_each(file, _partition_kind, options={"budget": budget})


def _partition_kind(spec: object) -> str:
    return "network_partition" if isinstance(spec, dict) and "network" in spec else "partition"
