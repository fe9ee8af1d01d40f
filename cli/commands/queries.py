"""``pipechain prove`` and ``pipechain orbits``: Z3 queries on each spec of a file."""

from __future__ import annotations

from typing import Any

import click

from cli.io import each
from cli.params import RangeType, file_argument, solver_limits
from solver.errors import InvalidInput
from solver.numbers.ranges import Range

__all__ = ["orbits", "prove"]

OUTCOMES = "a comma list of exit, returned, corner"


def _limits(timeout_ms: int, rlimit: int) -> Any:
    from solver.smt import Limits

    return Limits(timeout_ms=timeout_ms, rlimit=rlimit)


def _slope_range(rng: Range | None) -> tuple[Any, Any] | None:
    if rng is None:
        return None
    if not 0 < rng.lo < rng.hi:
        raise InvalidInput("must satisfy 0 < A < B", field="slope_range")
    return rng.lo, rng.hi


@click.command()
@file_argument(what="specs without start.y0")
@click.option("--for-all", "for_all", metavar="OUTCOMES",
              help=f"every entry height has one of these outcomes ({OUTCOMES})")
@click.option("--exists", metavar="OUTCOMES",
              help=f"some entry height has one of these outcomes ({OUTCOMES})")
@click.option("--slope-range", type=RangeType(), default=None,
              help="every / some slope in [A, B] too (exact rationals, 0 < A < B); "
                   "start then has only heading")
@click.option("--steps", type=int, default=None,
              help="unrolling depth, with --slope-range only")
@solver_limits
def prove(file: str, for_all: str | None, exists: str | None, slope_range: Range | None,
          steps: int | None, timeout_ms: int, rlimit: int) -> int:
    """Z3 decides for all / there exists an entry height (one of --for-all, --exists).

    A counterexample or witness is replayed in the engine before it is printed.
    """
    if (for_all is None) == (exists is None):
        raise click.UsageError("give exactly one of --for-all and --exists")
    from solver.certified import fixed_slope_prove_answer
    from solver.engine import DEFAULT_BUDGET
    from solver.numbers.exact import is_rational
    from solver.smt import prove as prove_spec
    from solver.spec import parse_chain, parse_spec

    quantifier = "for-all" if for_all else "exists"
    outcomes = str(for_all or exists).split(",")
    rng = _slope_range(slope_range)
    limits = _limits(timeout_ms, rlimit)

    def answer(obj: object) -> dict[str, Any]:
        if rng is not None:
            chain = parse_chain(obj.get("chain") if isinstance(obj, dict) else obj)
            heading = obj.get("start", {}).get("heading", "up") if isinstance(obj, dict) else "up"
            return prove_spec(chain, None, heading, outcomes, quantifier=quantifier,
                              slope_range=rng, steps=steps, limits=limits).as_json()
        spec = parse_spec(obj, need_y0=False)
        if not is_rational(spec.slope):
            raise InvalidInput("Z3 queries at a fixed slope need a rational slope; give an "
                               "irrational one as a slope range", field="start.slope")
        return fixed_slope_prove_answer(spec.chain, spec.slope, spec.heading, outcomes,
                                        quantifier=quantifier, budgets=limits,
                                        crossings=DEFAULT_BUDGET)

    return each(file, answer)


@click.command()
@file_argument(what="specs without start.y0")
@click.option("--period", type=int, required=True,
              help="search trapped periodic orbits up to this period")
@solver_limits
def orbits(file: str, period: int, timeout_ms: int, rlimit: int) -> int:
    """Z3 searches trapped periodic orbits of a robot started inside, or proves there are
    none up to the period."""
    from solver.smt import find_orbits
    from solver.spec import parse_spec

    limits = _limits(timeout_ms, rlimit)

    def answer(obj: object) -> dict[str, Any]:
        spec = parse_spec(obj, need_y0=False)
        return find_orbits(spec.chain, spec.slope, period, limits=limits).as_json()

    return each(file, answer)
