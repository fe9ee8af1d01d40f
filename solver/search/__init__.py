"""Counterexample sweeps: chains x slopes against a target, on local processes or Dask.

``make_space`` + ``parse_slopes`` give the reproducible tasks, ``parse_target`` what to
look for, and ``sweep`` runs it, writing each hit as a replayable JSON line.
"""

from solver.search.batch import Plan, TaskResult, run_batch
from solver.search.slopes import SURDS, parse_slopes
from solver.search.space import SearchSpace, Slope, Task, make_space
from solver.search.store import progress_path
from solver.search.sweep import StopReason, SweepReport, sweep
from solver.search.targets import (
    Finding,
    Status,
    Target,
    TargetKind,
    evaluate,
    parse_target,
    simplest_between,
)

__all__ = [
    "SURDS",
    "Finding",
    "Plan",
    "SearchSpace",
    "Slope",
    "Status",
    "StopReason",
    "SweepReport",
    "Target",
    "TargetKind",
    "Task",
    "TaskResult",
    "evaluate",
    "make_space",
    "parse_slopes",
    "parse_target",
    "progress_path",
    "run_batch",
    "simplest_between",
    "sweep",
]
