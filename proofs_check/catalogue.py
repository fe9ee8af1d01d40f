"""The catalogue: every statement of the paper with its check, run on demand."""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import cache

from proofs_check.claims import checkers
from proofs_check.registry import Found
from proofs_check.statements import BY_ID, STATEMENTS, Statement
from proofs_check.verdicts import ClaimResult

__all__ = ["ids", "missing", "run_all", "run_claim"]


@cache
def _checkers() -> dict[str, Callable[[], Found]]:
    return checkers()


def ids() -> list[str]:
    return [s.id for s in STATEMENTS]


def missing() -> list[str]:
    """Statements that have no check yet (reported, never silently passed)."""
    return [s.id for s in STATEMENTS if s.id not in _checkers()]


def run_claim(claim_id: str) -> ClaimResult:
    """Compute the verdict of one claim now. Raises KeyError for an unknown id."""
    statement: Statement = BY_ID[claim_id]
    start = time.perf_counter()
    found = _checkers()[claim_id]()
    return ClaimResult(statement.id, statement.kind, statement.title, statement.statement,
                       statement.formalization, found.check, found.repair, found.readings,
                       time.perf_counter() - start)


def run_all(only: list[str] | None = None) -> list[ClaimResult]:
    chosen = [s.id for s in STATEMENTS if (not only or s.id in only) and s.id in _checkers()]
    return [run_claim(i) for i in chosen]
