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


def _limits(args: argparse.Namespace) -> Any:
    from solver.smt import Limits

    return Limits(timeout_ms=args.timeout_ms, rlimit=args.rlimit)


def _slope_range(text: str | None) -> Any:
    if text is None:
        return None
    from gmpy2 import mpq

    from solver.errors import InvalidInput
    from solver.numbers.parse import parse_rational

    parts = text.split(":")
    if len(parts) != 2:
        raise InvalidInput("must be A:B with rationals A < B", field="slope_range")
    lo, hi = (mpq(parse_rational(x, field="slope_range")) for x in parts)
    if not 0 < lo < hi:
        raise InvalidInput("must satisfy 0 < A < B", field="slope_range")
    return lo, hi


def _prove(args: argparse.Namespace, each: Callable[..., int]) -> int:
    from solver.smt import prove
    from solver.spec import parse_chain, parse_spec

    quantifier = "for-all" if args.for_all else "exists"
    outcomes = (args.for_all or args.exists).split(",")
    rng = _slope_range(args.slope_range)

    def answer(obj: object) -> dict[str, Any]:
        if rng is not None:
            chain = parse_chain(obj.get("chain") if isinstance(obj, dict) else obj)
            heading = obj.get("start", {}).get("heading", "up") if isinstance(obj, dict) else "up"
            return prove(chain, None, heading, outcomes, quantifier=quantifier,
                         slope_range=rng, steps=args.steps, limits=_limits(args)).as_json()
        spec = parse_spec(obj, need_y0=False)
        return prove(spec.chain, spec.slope, spec.heading, outcomes, quantifier=quantifier,
                     limits=_limits(args)).as_json()

    return each(args.file, answer)


def _orbits(args: argparse.Namespace, each: Callable[..., int]) -> int:
    from solver.smt import find_orbits
    from solver.spec import parse_spec

    def answer(obj: object) -> dict[str, Any]:
        spec = parse_spec(obj, need_y0=False)
        return find_orbits(spec.chain, spec.slope, args.period, limits=_limits(args)).as_json()

    return each(args.file, answer)


def _solver_options(p: Any) -> None:
    from solver.smt import DEFAULT_LIMITS

    p.add_argument("--timeout-ms", type=int, default=DEFAULT_LIMITS.timeout_ms)
    p.add_argument("--rlimit", type=int, default=DEFAULT_LIMITS.rlimit)


def register(sub: Any, each: Callable[..., int]) -> None:
    """Add the subcommands that exist so far to the ``pipechain`` parser."""
    from solver.engine import DEFAULT_BUDGET

    p = sub.add_parser("partition", help="split all entry heights y0 by outcome, exactly")
    p.add_argument("file", help="specs without start.y0; a path or - for stdin")
    p.add_argument("--budget", type=int, default=DEFAULT_BUDGET,
                   help="junction crossings per piece, for an irrational slope")
    p.set_defaults(run=lambda a: _partition(a, each))

    pr = sub.add_parser("prove", help="Z3: for all / there exists an entry height")
    pr.add_argument("file")
    group = pr.add_mutually_exclusive_group(required=True)
    group.add_argument("--for-all", metavar="OUTCOMES", help="comma list of exit,returned,corner")
    group.add_argument("--exists", metavar="OUTCOMES")
    pr.add_argument("--slope-range", metavar="A:B", help="every / some slope in [A, B]")
    pr.add_argument("--steps", type=int, default=None, help="unrolling depth for a slope range")
    _solver_options(pr)
    pr.set_defaults(run=lambda a: _prove(a, each))

    orb = sub.add_parser("orbits", help="Z3: trapped periodic orbits up to a period")
    orb.add_argument("file")
    orb.add_argument("--period", type=int, required=True)
    _solver_options(orb)
    orb.set_defaults(run=lambda a: _orbits(a, each))

    from solver.search.command import add_arguments as _search_arguments

    se = sub.add_parser("search", help="sweep chains x slopes for a target (counterexamples)")
    _search_arguments(se)
    se.set_defaults(run=_search)


def _search(args: argparse.Namespace) -> int:
    from solver.search.command import run

    return run(args)
