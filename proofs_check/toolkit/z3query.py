"""The one place proofs_check asks Z3: a query, its SMT-LIB text and its answer.

Every query goes through :func:`ask`, which writes the SMT-LIB of the assertions (so anyone
can rerun it with ``z3 -smt2``), calls :func:`solver.smt.check.solve` under explicit limits
and keeps the answer's statistics.  :func:`proved_if_unsat` is the one reading of a set of
answers: all ``unsat`` (and the second route agreeing) proves, anything else does not, and
an ``unknown`` answer is reported with its reason, never rounded up.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import z3

from proofs_check.verdicts import Check
from solver.budgets import Budgets
from solver.smt.check import smtlib, solve
from solver.verdicts import Verdict

__all__ = [
    "LONG",
    "SHORT",
    "Query",
    "answer",
    "ask",
    "proof_verdict",
    "proved_if_unsat",
    "query_json",
    "settled",
    "z3_query",
]

SHORT = Budgets(timeout_ms=10_000, rlimit=20_000_000)  # one-step identities
LONG = Budgets(timeout_ms=20_000, rlimit=20_000_000)  # End Block paths, chain lemmas


@dataclass(frozen=True)
class Query:
    """One Z3 query and its answer: ``status`` is "sat", "unsat" or "unknown"."""

    name: str
    meaning: str
    status: str
    model: Any
    solver: dict[str, Any]
    smtlib: str


def ask(
    solver: z3.Solver, logic: str, name: str, *, meaning: str = "", limits: Budgets = SHORT
) -> Query:
    """Decide the assertions of ``solver`` under ``limits``, keeping the SMT-LIB."""
    text = smtlib(solver, logic, limits)
    ans = solve(solver, limits)
    return Query(name, meaning, ans.status, ans.model, ans.info(limits), text)


def query_json(
    name: str, solver: z3.Solver, logic: str, meaning: str, *, limits: Budgets = SHORT
) -> dict[str, Any]:
    """:func:`ask` as evidence: ``{"query", "meaning", "status", "solver", "smtlib"}``."""
    q = ask(solver, logic, name, meaning=meaning, limits=limits)
    return {
        "query": q.name,
        "meaning": q.meaning,
        "status": q.status,
        "solver": q.solver,
        "smtlib": q.smtlib,
    }


def z3_query(formula: z3.BoolRef, logic: str, what: str) -> tuple[str, dict[str, Any]]:
    """Is ``formula`` satisfiable?  The status and ``{"query", "smtlib", "solver"}``."""
    solver = z3.Solver()
    solver.add(formula)
    q = ask(solver, logic, what, limits=LONG)
    return q.status, {"query": what, "smtlib": q.smtlib, "solver": q.solver}


def answer(status: str) -> str:
    """What one answer means for a search for a breaking case: "found" (sat: a model to
    replay), "none" (unsat), or "unknown" (a timeout, rlimit or incomplete theory)."""
    return {"sat": "found", "unsat": "none"}.get(status, "unknown")


def settled(statuses: Iterable[str]) -> str:
    """The status of a conjunction of queries: "unsat" when all are, "sat" when one is,
    else "unknown" (a timeout or rlimit is never read as unsat)."""
    got = set(statuses)
    if got == {"unsat"}:
        return "unsat"
    return "sat" if "sat" in got else "unknown"


def proof_verdict(statuses: Iterable[str], *, agree: bool = True) -> Verdict:
    """PROVED when every query is ``unsat`` and the second route agrees, else UNKNOWN."""
    return Verdict.PROVED if settled(statuses) == "unsat" and agree else Verdict.UNKNOWN


def proved_if_unsat(
    queries: list[dict[str, Any]],
    method: str,
    reason: str,
    extra: dict[str, Any] | None = None,
    *,
    agree: bool = True,
) -> Check:
    """PROVED when every query is ``unsat`` and the second route agrees, else UNKNOWN."""
    ev = {"z3": queries, **(extra or {})}
    if proof_verdict((q["status"] for q in queries), agree=agree) is Verdict.PROVED:
        return Check(Verdict.PROVED, method, reason, None, ev)
    why = ", ".join(f"{q['query']}: {q['status']}" for q in queries)
    return Check(
        Verdict.UNKNOWN, method, f"not proved ({why}; second route agrees: {agree})", None, ev
    )
