"""The only place that calls Z3's ``check()``, always with a timeout and an rlimit.

:func:`solve` returns a :class:`SolverAnswer`: ``sat`` (with the model), ``unsat``
or ``unknown`` (with Z3's reason, typed as an :class:`~solver.smt.unknown.Unknown` in
``kind``).  Z3 exceptions become :class:`SolverFailure`.  With ``solvers=`` (a
:class:`~solver.smt.solvers.Solvers`, default :func:`~solver.smt.solvers.current_solvers`)
other solvers decide the same query too (:mod:`solver.smt.quorum`); ``answers`` then holds
each solver's own answer.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import z3

from solver.budgets import DEFAULT_BUDGETS, Budgets
from solver.errors import SolverFailure
from solver.smt.solvers import Solvers, current_solvers
from solver.smt.unknown import classify_z3

__all__ = ["DEFAULT_BUDGETS", "Budgets", "SolverAnswer", "smtlib", "solve", "z3_check"]

@dataclass(frozen=True)
class SolverAnswer:
    status: str                      # "sat", "unsat" or "unknown"
    model: Any                       # z3.ModelRef, or any object with a z3-like eval()
    reason: str
    seconds: float
    statistics: dict[str, Any] = field(default_factory=dict)
    kind: str = ""                   # unknown: an Unknown value (timeout, rlimit, ...)
    answers: tuple[dict[str, Any], ...] = ()  # each solver's answer when several decided

    def info(self, limits: Budgets) -> dict[str, Any]:
        out = {"name": "z3", "version": z3.get_version_string(), **limits.as_dict(),
               "status": self.status, "reason": self.reason,
               "seconds": round(self.seconds, 4), "statistics": self.statistics}
        if self.kind:
            out["kind"] = self.kind
        if self.answers:
            out["name"] = "+".join(a["name"] for a in self.answers)
            out["version"] = "+".join(a["version"] for a in self.answers)
            out["solvers"] = list(self.answers)
        return out


def smtlib(solver: z3.Solver, logic: str, limits: Budgets) -> str:
    """The query as SMT-LIB2 text, with its logic, Z3's version and the budgets."""
    head = (f"; pipechain query for z3 {z3.get_version_string()}\n"
            f"; timeout {limits.timeout_ms} ms, rlimit {limits.rlimit}\n"
            f"(set-logic {logic})\n"
            f"(set-option :timeout {limits.timeout_ms})\n"
            f"(set-option :rlimit {limits.rlimit})\n")
    return head + solver.sexpr() + "(check-sat)\n(get-model)\n"


def solve(solver: z3.Solver, limits: Budgets, *, solvers: Solvers | None = None
          ) -> SolverAnswer:
    """Check ``solver`` under ``limits``; interpret ``unknown`` with its reason.

    ``solvers`` other than Z3 alone hand the query to :func:`solver.smt.quorum.decide`.
    """
    chosen = solvers if solvers is not None else current_solvers()
    if not chosen.z3_only:
        from solver.smt.quorum import decide  # quorum builds on this module

        return decide(solver, limits, chosen)
    return z3_check(solver, limits)


def z3_check(solver: z3.Solver, limits: Budgets) -> SolverAnswer:
    """Z3 alone: the one call of ``check()``."""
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
    reason = solver.reason_unknown()
    kind = classify_z3(reason, rlimit_used=statistics.get("rlimit count"), rlimit=limits.rlimit,
                       seconds=seconds, timeout_ms=limits.timeout_ms)
    return SolverAnswer("unknown", None, reason, seconds, statistics, kind.value)
