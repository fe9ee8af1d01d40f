"""pipechain's solver: exact numbers, the chain polygon, the engine, partition, Z3, pictures.

The public surface is small; each name is documented where it is defined.  The names
are loaded on first use (PEP 562), so ``import solver.numbers.parse`` or
``import solver.engine`` does not load Z3 or the partition: only ``solver.smt`` does.
"""

from __future__ import annotations

import sys
import types
from typing import TYPE_CHECKING, Any

from solver.lazy import lazy_exports

if TYPE_CHECKING:
    from solver.budgets import Bounds, Budgets, Limits
    from solver.decide import decide
    from solver.engine import Decision, EntranceStart, FreeStart, Outcome, run
    from solver.errors import InvalidInput, PipeError
    from solver.geometry import Chain
    from solver.partition import Partition, partition
    from solver.query import parse_query
    from solver.smt import ProofResult, find_orbits, prove
    from solver.spec import Spec, parse_spec
    from solver.verdicts import Verdict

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

# public name -> the module that defines it
_HOME = {
    "Bounds": "solver.budgets",
    "Budgets": "solver.budgets",
    "Chain": "solver.geometry",
    "Decision": "solver.engine",
    "EntranceStart": "solver.engine",
    "FreeStart": "solver.engine",
    "InvalidInput": "solver.errors",
    "Limits": "solver.budgets",
    "Outcome": "solver.engine",
    "Partition": "solver.partition",
    "PipeError": "solver.errors",
    "ProofResult": "solver.smt",
    "Spec": "solver.spec",
    "Verdict": "solver.verdicts",
    "decide": "solver.decide",
    "find_orbits": "solver.smt",
    "parse_query": "solver.query",
    "parse_spec": "solver.spec",
    "partition": "solver.partition",
    "prove": "solver.smt",
    "run": "solver.engine",
}


__getattr__, __dir__ = lazy_exports(__name__, _HOME, __all__)


class _Facade(types.ModuleType):
    """The package, where a public function wins over its module of the same name.

    ``solver.decide`` and ``solver.partition`` are both a module and the function it
    defines; importing the module binds it on the package, which would hide the function.
    """

    def __setattr__(self, name: str, value: Any) -> None:
        if (isinstance(value, types.ModuleType) and value.__name__ == f"{__name__}.{name}"
                and _HOME.get(name) == value.__name__):
            value = getattr(value, name)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Facade
