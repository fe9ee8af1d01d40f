"""The only place that calls Z3's ``check()``, always with a timeout and an rlimit.

:func:`solve` returns a :class:`SolverAnswer`: ``sat`` (with the model), ``unsat``
or ``unknown`` (with Z3's reason).  Z3 exceptions become :class:`SolverFailure`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import z3

from solver.budgets import DEFAULT_BUDGETS, Budgets
from solver.errors import SolverFailure

__all__ = ["DEFAULT_BUDGETS", "Budgets", "SolverAnswer", "smtlib", "solve"]

@dataclass(frozen=True)
class SolverAnswer:
    status: str                      # "sat", "unsat" or "unknown"
    model: z3.ModelRef | None
    reason: str
    seconds: float
    statistics: dict[str, Any] = field(default_factory=dict)

    def info(self, limits: Budgets) -> dict[str, Any]:
        return {"name": "z3", "version": z3.get_version_string(), **limits.as_dict(),
                "status": self.status, "reason": self.reason,
                "seconds": round(self.seconds, 4), "statistics": self.statistics}


def smtlib(solver: z3.Solver, logic: str, limits: Budgets) -> str:
    """The query as SMT-LIB2 text, with its logic, Z3's version and the budgets."""
    head = (f"; pipechain query for z3 {z3.get_version_string()}\n"
            f"; timeout {limits.timeout_ms} ms, rlimit {limits.rlimit}\n"
            f"(set-logic {logic})\n"
            f"(set-option :timeout {limits.timeout_ms})\n"
            f"(set-option :rlimit {limits.rlimit})\n")
    return head + solver.sexpr() + "(check-sat)\n(get-model)\n"


def solve(solver: z3.Solver, limits: Budgets) -> SolverAnswer:
    """Check ``solver`` under ``limits``; interpret ``unknown`` with its reason."""
    solver.set("timeout", int(limits.timeout_ms))
    solver.set("rlimit", int(limits.rlimit))
    start = time.perf_counter()
    try:
        result = solver.check()
    except z3.Z3Exception as exc:
        raise SolverFailure(f"z3 failed: {exc}") from exc
    seconds = time.perf_counter() - start
    stats = solver.statistics()
    statistics = {k: v for k, v in stats}  # z3 iterates Statistics as (key, value) pairs
    if result == z3.sat:
        return SolverAnswer("sat", solver.model(), "", seconds, statistics)
    if result == z3.unsat:
        return SolverAnswer("unsat", None, "", seconds, statistics)
    return SolverAnswer("unknown", None, solver.reason_unknown(), seconds, statistics)
