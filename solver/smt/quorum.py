"""A quorum of SMT solvers: a query counts as ``sat`` or ``unsat`` only if all of them say so.

:func:`decide` asks each member of a :class:`~solver.smt.solvers.Solvers` in turn about the
current assertions of one Z3 solver (Z3 through :func:`solver.smt.check.z3_check`, cvc5
through :class:`~solver.smt.cvc5_backend.Cvc5`, or an injected backend) and combines:

* all ``sat`` -> ``sat`` with the first member's model (Z3's, in the quorum), which the
  caller still replays in the engine;
* all ``unsat`` -> ``unsat``;
* ``sat`` against ``unsat`` -> ``unknown`` of kind ``disagreement``, naming both answers;
* any ``unknown`` -> ``unknown`` with that solver's typed reason; the members after it are
  not asked, since nothing they say can change the answer.

``answers`` of the result lists each member that answered: name, version, status, kind,
reason and seconds.
"""

from __future__ import annotations

import functools
from typing import Any, Protocol

import z3

from solver.budgets import Budgets
from solver.smt.check import SolverAnswer, z3_check
from solver.smt.solvers import Solvers
from solver.smt.unknown import Unknown

__all__ = ["Z3", "Backend", "backends", "decide"]


class Backend(Protocol):
    name: str

    def version(self) -> str: ...

    def check(self, solver: z3.Solver, limits: Budgets, *, model: bool = True
              ) -> SolverAnswer: ...


class Z3:
    """Z3 itself, as a quorum member."""

    name = "z3"

    def version(self) -> str:
        return str(z3.get_version_string())

    def check(self, solver: z3.Solver, limits: Budgets, *, model: bool = True) -> SolverAnswer:
        return z3_check(solver, limits)


@functools.cache
def _builtin_version(name: str) -> str:
    return str(Z3().version()) if name == "z3" else _cvc5_version()


def _cvc5_version() -> str:
    from solver.smt.cvc5_backend import version

    return version()


def backends(solvers: Solvers) -> list[Backend]:
    """The members as backend objects, in order."""
    from solver.smt.cvc5_backend import Cvc5

    out: list[Backend] = []
    for m in solvers.members:
        if m == "z3":
            out.append(Z3())
        elif m == "cvc5":
            out.append(Cvc5(rlimit=solvers.cvc5_rlimit))
        else:
            out.append(m)
    return out


def _record(b: Backend, a: SolverAnswer) -> dict[str, Any]:
    builtin = type(b).__module__.startswith("solver.smt.")
    version = _builtin_version(b.name) if builtin else str(b.version())
    return {"name": b.name, "version": version, "status": a.status, "kind": a.kind,
            "reason": a.reason, "seconds": round(a.seconds, 4)}


def decide(solver: z3.Solver, limits: Budgets, solvers: Solvers) -> SolverAnswer:
    """Every member decides ``solver``'s assertions under ``limits``; see the module doc."""
    answers: list[tuple[Backend, SolverAnswer]] = []
    for i, b in enumerate(backends(solvers)):
        a = b.check(solver, limits, model=i == 0)
        answers.append((b, a))
        if a.status == "unknown":
            break
    records = tuple(_record(b, a) for b, a in answers)
    seconds = sum(a.seconds for _, a in answers)
    first = answers[0][1]
    for b, a in answers:
        if a.status == "unknown":
            return SolverAnswer("unknown", None, f"{b.name} unknown ({a.kind}): {a.reason}",
                                seconds, a.statistics, a.kind or Unknown.OTHER.value, records)
    statuses = {a.status for _, a in answers}
    if len(statuses) > 1:
        said = ", ".join(f"{b.name} says {a.status}" for b, a in answers)
        return SolverAnswer("unknown", None, f"the solvers disagree: {said}", seconds,
                            first.statistics, Unknown.DISAGREEMENT.value, records)
    return SolverAnswer(first.status, first.model, "", seconds, first.statistics, "", records)
