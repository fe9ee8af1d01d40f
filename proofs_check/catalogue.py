"""The catalogue: every statement of the paper with its registered check, run on demand."""

from __future__ import annotations

import importlib
import time

from proofs_check.registry import CHECKERS
from proofs_check.statements import BY_ID, STATEMENTS, Statement
from proofs_check.verdicts import ClaimResult

__all__ = ["CHECK_MODULES", "ids", "missing", "run_all", "run_claim"]

# modules whose @checks decorators fill the registry
CHECK_MODULES = ("proofs_check.endblock_claims", "proofs_check.chain_claims",
                 "proofs_check.rect_claims", "proofs_check.definition_claims")


def _load() -> None:
    for name in CHECK_MODULES:
        try:
            importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:
                raise


def ids() -> list[str]:
    return [s.id for s in STATEMENTS]


def missing() -> list[str]:
    """Statements that have no check yet (reported, never silently passed)."""
    _load()
    return [s.id for s in STATEMENTS if s.id not in CHECKERS]


def run_claim(claim_id: str) -> ClaimResult:
    """Compute the verdict of one claim now. Raises KeyError for an unknown id."""
    _load()
    statement: Statement = BY_ID[claim_id]
    start = time.perf_counter()
    found = CHECKERS[claim_id]()
    return ClaimResult(statement.id, statement.kind, statement.title, statement.statement,
                       statement.formalization, found.check, found.repair, found.readings,
                       time.perf_counter() - start)


def run_all(only: list[str] | None = None) -> list[ClaimResult]:
    _load()
    chosen = [s.id for s in STATEMENTS if (not only or s.id in only) and s.id in CHECKERS]
    return [run_claim(i) for i in chosen]
