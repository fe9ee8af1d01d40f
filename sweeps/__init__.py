"""Counterexample sweeps: chains x slopes against a target, on local processes or Dask.

``make_space`` + ``parse_slopes`` give the reproducible tasks, ``parse_target`` what to
look for, and ``sweep`` runs it, writing each hit as a replayable JSON line.  Claim
targets (``claim:ID``) are handed in with ``register``.  This package imports only
``solver`` (an import-linter contract says so); Dask is imported only for a cluster.
"""

from sweeps.batch import Plan, TaskResult, run_batch
from sweeps.slopes import SURDS, parse_slopes
from sweeps.space import SearchSpace, StartSlope, Task, make_space
from sweeps.store import progress_path
from sweeps.sweep import StopReason, SweepReport, sweep
from sweeps.targets import (
    Finding,
    Status,
    Target,
    TargetKind,
    evaluate,
    parse_target,
    register,
    registered,
    simplest_between,
    unregister,
)

__all__ = [
    "SURDS",
    "Finding",
    "Plan",
    "SearchSpace",
    "StartSlope",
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
    "register",
    "registered",
    "run_batch",
    "simplest_between",
    "sweep",
    "unregister",
]
