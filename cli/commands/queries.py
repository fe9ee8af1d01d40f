"""``pipechain prove`` and ``pipechain orbits``: Z3 queries on each spec of a file.

Each spec and the flags make the body of ``POST /v1/prove`` (``/v1/orbits``):
``{"spec": spec, "quantifier", "outcomes", "slope_range", "method", "steps", "limits"}``,
validated by :func:`solver.query.parse_query`.  ``--timeout-ms`` and ``--rlimit`` left out
take the layered defaults of :mod:`solver.budgets`, so the CLI and the server spend the
same budgets.
"""

from __future__ import annotations

import click

from cli.io import answer_each
from cli.params import file_argument, solver_limits
from solver.networks.spec import is_network_spec

__all__ = ["orbits", "prove"]

OUTCOMES = "a comma list of exit, returned, corner"


def _limits(timeout_ms: int | None, rlimit: int | None) -> dict[str, int | None]:
    return {"timeout_ms": timeout_ms, "rlimit": rlimit}


@click.command()
@file_argument(what="specs without start.y0")
@click.option("--for-all", "for_all", metavar="OUTCOMES",
              help=f"every entry height has one of these outcomes ({OUTCOMES})")
@click.option("--exists", metavar="OUTCOMES",
              help=f"some entry height has one of these outcomes ({OUTCOMES})")
@click.option("--slope-range", metavar="A:B", default=None,
              help="every / some slope in [A, B] too (0 < A < B: exact rationals, or "
                   "numbers a + b*sqrt(d) of one field such as 1:sqrt(2)); start then has "
                   "only heading")
@click.option("--method", type=click.Choice(["atlas", "z3"]), default=None,
              help="with --slope-range: the exact atlas (default) or Z3 on the linear "
                   "encoding in (y0, 1/s), every feasible path followed to its end")
@click.option("--steps", type=int, default=None,
              help="unrolling depth, with --slope-range only (Z3 then unrolls once)")
@solver_limits
def prove(file: str, for_all: str | None, exists: str | None, slope_range: str | None,
          method: str | None, steps: int | None, timeout_ms: int | None,
          rlimit: int | None) -> int:
    """Z3 decides for all / there exists an entry height (one of --for-all, --exists).

    A counterexample or witness is replayed in the engine before it is printed.

    A network spec (a ``network`` member, start ``{"opening", "slope", "heading"}``, or
    ``{"opening", "heading"}`` with --slope-range) is decided without Z3, from the exact
    partition of the opening's offsets or the network atlas (docs/networks.md, "Proofs");
    OUTCOMES may also name openings (reaching that opening).
    """
    if (for_all is None) == (exists is None):
        raise click.UsageError("give exactly one of --for-all and --exists")
    # the ends are read by solver.query's whitelist parser, which names slope_range[j]
    rng = None if slope_range is None else slope_range.split(":")
    claim = {"quantifier": "for-all" if for_all is not None else "exists",
             "outcomes": str(for_all if for_all is not None else exists).split(","),
             "slope_range": rng, "method": method, "steps": steps}

    def body(spec: object) -> dict[str, object]:
        if not is_network_spec(spec):
            return {**claim, "limits": _limits(timeout_ms, rlimit)}
        given = {k: v for k, v in _limits(timeout_ms, rlimit).items() if v is not None}
        return {**claim, **({"limits": given} if given else {})}

    return answer_each(file, lambda spec: "network_prove" if is_network_spec(spec)
                       else "prove", flags=body, flag_names=[*claim, "limits"])


@click.command()
@file_argument(what="specs without start.y0")
@click.option("--period", type=int, required=True,
              help="search trapped periodic orbits up to this period")
@click.option("--budget", type=int, default=None,
              help="network specs: the engine runs of the search (default 10000)")
@solver_limits
def orbits(file: str, period: int, budget: int | None, timeout_ms: int | None,
           rlimit: int | None) -> int:
    """Z3 decides "no trapped periodic orbit of period <= P" for a robot started inside:
    proved (the search was complete), refuted (an orbit, replayed), or unknown.

    A network spec (a ``network`` member, start ``{"slope"}``) is searched without Z3,
    over every candidate start (docs/networks.md, "Orbits"); ``--budget`` caps its runs.
    """
    def body(spec: object) -> dict[str, object]:
        if is_network_spec(spec):
            return {"period": period, "budget": budget}
        if budget is not None:
            raise click.UsageError("--budget applies to network specs only")
        return {"period": period, "limits": _limits(timeout_ms, rlimit)}

    return answer_each(file, lambda spec: "network_orbits" if is_network_spec(spec)
                       else "orbits", flags=body)
