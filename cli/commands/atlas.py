"""``pipechain atlas`` and ``pipechain guarantee``: the exact atlas of a slope range.

Each spec of the file gives a chain and a heading (no ``y0``, no slope); the command
builds the body ``{"spec", "slopes", "budget"}`` that ``POST /v1/atlas`` takes, validates
it with :func:`solver.query.parse_query` (so a fault has the field and message it has over
HTTP: ``slopes``, ``budget``, ``spec.chain.lengths[0]``), and prints
:func:`solver.atlas.atlas_json` or :func:`solver.atlas.guarantee_json`, one line per spec.
"""

from __future__ import annotations

from typing import Any

import click

from cli.io import each
from cli.params import file_argument
from solver.errors import InvalidInput

__all__ = ["atlas", "guarantee"]

SLOPES_HELP = ("the slope range A:B, 0 < A < B: exact rationals, or numbers a + b*sqrt(d) of "
               "one field such as sqrt(2)")
BUDGET_HELP = "the most cells (default: solver.atlas DEFAULT_CELLS); what is left is undecided"


def _answer(kind: str, slopes: str, budget: int | None) -> Any:
    def answer(obj: object) -> dict[str, Any]:
        from solver.answer import answer_json
        from solver.budgets import Bounds
        from solver.networks.spec import is_network_spec
        from solver.query import parse_query

        which = kind
        if is_network_spec(obj):
            if kind != "atlas":
                raise InvalidInput("a guarantee is read off a chain's atlas; for a network, "
                                   "use pipechain atlas (areas by opening reached)",
                                   field="network")
            which = "network_atlas"
        query = parse_query({"spec": obj, "slopes": slopes, "budget": budget}, kind=which,
                            bounds=Bounds.from_env())
        return answer_json(query)

    return answer


@click.command()
@file_argument(what="specs whose start has only heading")
@click.option("--slopes", required=True, metavar="A:B", help=SLOPES_HELP)
@click.option("--budget", type=int, default=None, help=BUDGET_HELP)
def atlas(file: str, slopes: str, budget: int | None) -> int:
    """The exact decomposition of (0,1) x [A,B] in (y0, slope): cells, edges, vertices.

    Coordinates are (y0, u) with u = 1/slope, where every boundary is a straight line;
    areas are exact in dy0 du.  Regions left when the budget runs out are undecided.
    A network spec (start {"opening", "heading"}) gives the atlas of that opening's
    offsets, with rational ends (docs/networks.md, "The atlas").
    """
    return each(file, _answer("atlas", slopes, budget))


@click.command()
@file_argument(what="specs whose start has only heading")
@click.option("--slopes", required=True, metavar="A:B", help=SLOPES_HELP)
@click.option("--budget", type=int, default=None, help=BUDGET_HELP)
def guarantee(file: str, slopes: str, budget: int | None) -> int:
    """The slopes of [A,B] for which every entry height exits (apart from corner heights),
    never returns, never hits a corner; and the slopes maximising the exiting measure."""
    return each(file, _answer("guarantee", slopes, budget))
