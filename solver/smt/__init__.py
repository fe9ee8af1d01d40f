"""Z3 encodings: for-all / exists entry heights, slope ranges, trapped orbits.

Every query can also be decided by cvc5, or by both as a quorum (:class:`Solvers`).
"""

from solver.smt.check import DEFAULT_LIMITS, Limits, SolverAnswer, solve
from solver.smt.queries import ProofResult, Verdict, entrance_never_trapped, find_orbits, prove
from solver.smt.solvers import Solvers, current_solvers, using
from solver.smt.unknown import Unknown

__all__ = [
    "DEFAULT_LIMITS",
    "Limits",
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
