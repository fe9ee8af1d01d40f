"""Z3 encodings: for-all / exists entry heights, slope ranges, trapped orbits.

Every query can also be decided by cvc5, or by both as a quorum (:class:`Solvers`).
"""

from solver.smt.check import DEFAULT_BUDGETS, Budgets, SolverAnswer, solve
from solver.smt.queries import ProofResult, Verdict, entrance_never_trapped, find_orbits, prove
from solver.smt.solvers import Solvers, current_solvers, using
from solver.smt.unknown import Unknown

__all__ = [
    "DEFAULT_BUDGETS",
    "Budgets",
    "ProofResult",
    "SolverAnswer",
    "Solvers",
    "Unknown",
    "Verdict",
    "current_solvers",
    "entrance_never_trapped",
    "find_orbits",
    "prove",
    "solve",
    "using",
]

# Old names of solver.budgets.Budgets and DEFAULT_BUDGETS, kept (not exported) only until
# the CLI and proofs_check, which other rooms are moving, import the new ones.
Limits = Budgets
DEFAULT_LIMITS = DEFAULT_BUDGETS
