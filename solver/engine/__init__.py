"""The exact trajectory engine: unfolding of straight stretches, junction squares, the loop."""

from solver.engine.run import (
    DEFAULT_BUDGET,
    MAX_BUDGET,
    Decision,
    EntranceStart,
    FreeStart,
    Outcome,
    crossing_bound,
    run,
)

__all__ = [
    "DEFAULT_BUDGET",
    "MAX_BUDGET",
    "Decision",
    "EntranceStart",
    "FreeStart",
    "Outcome",
    "crossing_bound",
    "run",
]
