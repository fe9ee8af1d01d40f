"""Which SMT solvers decide a query: Z3 alone (the default), cvc5 alone, or both (a quorum).

A :class:`Solvers` value is a keyword option of :func:`solver.smt.solve` and of every query
in :mod:`solver.smt.queries`; where a caller cannot pass it (proofs_check's encodings call
``solve`` directly), :func:`using` sets the default for the code inside a ``with`` block::

    with using(Solvers.quorum()):
        result = prove(chain, slope, "up", ["exit"], quantifier="for-all")

A member is a name (``"z3"``, ``"cvc5"``) or a backend object with ``name``, ``version()``
and ``check(solver, limits, *, model)`` (tests inject a fake one that disagrees).  The
first member's model is the one used; every model is still replayed by the engine.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

__all__ = ["Solvers", "current_solvers", "using"]

KNOWN = ("z3", "cvc5")


@dataclass(frozen=True)
class Solvers:
    """The solvers that must all agree, in order, and cvc5's own resource budget.

    ``cvc5_rlimit`` is cvc5's ``rlimit-per`` (its resource units per check, not Z3's); the
    wall clock of each check is the query's ``Budgets.timeout_ms`` for every solver.
    """

    members: tuple[Any, ...] = ("z3",)
    cvc5_rlimit: int = 100_000_000

    def __post_init__(self) -> None:
        if not self.members:
            raise ValueError("Solvers needs at least one member")
        for m in self.members:
            if isinstance(m, str) and m not in KNOWN:
                raise ValueError(f"unknown solver {m!r} (known: {', '.join(KNOWN)})")
        if self.cvc5_rlimit < 0:
            raise ValueError("cvc5_rlimit must be >= 0 (0: no limit)")

    @classmethod
    def quorum(cls, *, cvc5_rlimit: int = 100_000_000) -> Solvers:
        """Z3 and cvc5 must agree; Z3's model is used."""
        return cls(("z3", "cvc5"), cvc5_rlimit)

    @property
    def z3_only(self) -> bool:
        return self.members == ("z3",)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(m if isinstance(m, str) else str(m.name) for m in self.members)


Z3_ONLY = Solvers()
_CURRENT: ContextVar[Solvers] = ContextVar("pipechain_solvers", default=Z3_ONLY)


def current_solvers() -> Solvers:
    """The solvers a query uses when it is not told (Z3 alone unless :func:`using` says)."""
    return _CURRENT.get()


@contextmanager
def using(solvers: Solvers) -> Iterator[Solvers]:
    """Decide every query inside the block with ``solvers``."""
    token = _CURRENT.set(solvers)
    try:
        yield solvers
    finally:
        _CURRENT.reset(token)
