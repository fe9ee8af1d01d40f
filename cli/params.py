"""Parameter types and options shared by the commands.

:class:`RangeType` is the one way a command takes ``A:B`` or ``A:B:N``: the ends are
exact numbers read by the whitelist parser (:func:`solver.numbers.ranges.parse_range`),
never evaluated.  A bad range raises :class:`~solver.errors.InvalidInput` naming the
option (``field`` is the option's name, such as ``slope_range``), printed as the JSON
``{"error": ...}`` line of exit status 2, like every other invalid input.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any, TypeVar

import click

from solver.budgets import DEFAULT_BUDGETS
from solver.numbers.ranges import Range, parse_range

__all__ = ["FILE_HELP", "RangeType", "file_argument", "output_option", "solver_limits"]

F = TypeVar("F", bound=Callable[..., Any])

FILE_HELP = "a JSON object, a JSON array or JSON Lines (one per line); - reads stdin."


class RangeType(click.ParamType):
    """``A:B`` (``count=True``: ``A:B:N``; ``single=True``: also a lone ``A``) as a
    :class:`~solver.numbers.ranges.Range` of exact ends."""

    def __init__(self, *, count: bool = False, single: bool = False,
                 integer: bool = False) -> None:
        self.count, self.single, self.integer = count, single, integer
        self.name = "A:B:N" if count else "A:B"

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> Range:
        if isinstance(value, Range):
            return value
        field = param.name if param is not None and param.name else "range"
        return parse_range(value, field=field, count=self.count, single=self.single,
                           integer=self.integer)


def file_argument(*, what: str = "specs") -> Callable[[F], F]:
    """The ``FILE`` argument, its help put at the end of the command's help text (click
    arguments have none of their own)."""

    def decorate(f: F) -> F:
        f.__doc__ = (f"{inspect.cleandoc(f.__doc__ or '')}\n\n"
                     f"FILE: {what}, as {FILE_HELP}")
        return click.argument("file", metavar="FILE")(f)

    return decorate


def output_option(*, required: bool, help: str) -> Callable[[F], F]:
    """``-o/--output PATH``, where ``-`` is stdout."""
    return click.option("-o", "--output", "output", required=required, metavar="PATH",
                        help=f"{help}; - writes to stdout")


def solver_limits(f: F) -> F:
    """``--timeout-ms`` and ``--rlimit`` of a Z3 query; left out, they take the layered
    defaults of :mod:`solver.budgets` (``PIPECHAIN_TIMEOUT_MS``, ``PIPECHAIN_RLIMIT``), as a
    request to the server does."""
    f = click.option("--rlimit", type=int, default=None,
                     help="Z3's deterministic resource limit per check (default: "
                          f"$PIPECHAIN_RLIMIT, else {DEFAULT_BUDGETS.rlimit})")(f)
    return click.option("--timeout-ms", type=int, default=None,
                        help="Z3's wall clock per check, in milliseconds (default: "
                             f"$PIPECHAIN_TIMEOUT_MS, else {DEFAULT_BUDGETS.timeout_ms})")(f)
