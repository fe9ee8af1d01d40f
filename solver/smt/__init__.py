"""Z3 encodings: for-all / exists entry heights, slope ranges, trapped orbits.

Each answer is a :class:`ProofResult` whose verdict is the one :class:`solver.verdicts.Verdict`.
Every query can also be decided by cvc5, or by both as a quorum (:class:`Solvers`).
"""

from solver.smt.check import DEFAULT_BUDGETS, Budgets, SolverAnswer, solve
from solver.smt.queries import ProofResult, entrance_never_trapped, find_orbits, prove
from solver.smt.solvers import Solvers, current_solvers, using
from solver.smt.unknown import Unknown

__all__ = [
    "DEFAULT_BUDGETS",
    "Budgets",
    "ProofResult",
    "SolverAnswer",
    "Solvers",
    "Unknown",
    "current_solvers",
    "entrance_never_trapped",
    "find_orbits",
    "prove",
    "solve",
    "using",
]

