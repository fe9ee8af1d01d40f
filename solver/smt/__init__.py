"""Z3 encodings: for-all / exists entry heights, slope ranges, trapped orbits.

Each answer is a :class:`ProofResult` whose verdict is the one :class:`solver.verdicts.Verdict`.
"""

from solver.smt.check import DEFAULT_BUDGETS, Budgets, SolverAnswer, solve
from solver.smt.queries import ProofResult, entrance_never_trapped, find_orbits, prove

__all__ = [
    "DEFAULT_BUDGETS",
    "Budgets",
    "ProofResult",
    "SolverAnswer",
    "entrance_never_trapped",
    "find_orbits",
    "prove",
    "solve",
]

