"""Z3 encodings: for-all / exists entry heights, slope ranges, trapped orbits."""

from solver.smt.check import DEFAULT_BUDGETS, Budgets, SolverAnswer, solve
from solver.smt.queries import ProofResult, Verdict, entrance_never_trapped, find_orbits, prove

__all__ = [
    "DEFAULT_BUDGETS",
    "Budgets",
    "ProofResult",
    "SolverAnswer",
    "Verdict",
    "entrance_never_trapped",
    "find_orbits",
    "prove",
    "solve",
]

