"""pipechain's solver: exact numbers, the chain polygon, the engine, partition, Z3, pictures.

The public surface is small; each name is documented where it is defined.
"""

from solver.budgets import Bounds, Budgets, Limits
from solver.decide import decide
from solver.engine import Decision, EntranceStart, FreeStart, Outcome, run
from solver.errors import InvalidInput, PipeError
from solver.geometry import Chain
from solver.partition import Partition, partition
from solver.query import parse_query
from solver.smt import ProofResult, Verdict, find_orbits, prove
from solver.spec import Spec, parse_spec

__all__ = [
    "Bounds",
    "Budgets",
    "Chain",
    "Decision",
    "EntranceStart",
    "FreeStart",
    "InvalidInput",
    "Limits",
    "Outcome",
    "Partition",
    "PipeError",
    "ProofResult",
    "Spec",
    "Verdict",
    "decide",
    "find_orbits",
    "parse_query",
    "parse_spec",
    "partition",
    "prove",
    "run",
]
