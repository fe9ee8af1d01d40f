"""Shared helpers for the benchmarks: timing, tables, result files."""

from __future__ import annotations

import json
import random
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from gmpy2 import mpq

from solver.geometry import Chain

RESULTS = Path(__file__).parent / "results"


def staircase(k: int, *, seed: int = 7, low: int = 2, high: int = 10**9, scale: int = 1) -> Chain:
    """A k-segment staircase (turns alternate left, right) with log-uniform lengths."""
    rng = random.Random(seed)
    lengths = [mpq(int(low * (high / low) ** rng.random())) * scale for _ in range(k)]
    turns = ["left" if i % 2 == 0 else "right" for i in range(k - 1)]
    return Chain.build(lengths, turns, "end")


def timed(fn: Callable[[], Any], *, min_seconds: float = 0.5, max_runs: int = 10_000
          ) -> tuple[float, int, Any]:
    """Run ``fn`` repeatedly for at least ``min_seconds``; return (seconds per run, runs, last)."""
    runs, start, last = 0, time.perf_counter(), None
    while True:
        last = fn()
        runs += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds or runs >= max_runs:
            return elapsed / runs, runs, last


def report(name: str, rows: list[dict[str, Any]]) -> None:
    """Write ``bench/results/NAME.json`` and print the rows as a table."""
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / f"{name}.json").write_text(json.dumps(rows, indent=2, default=float) + "\n")
    if not rows:
        return
    keys = list(rows[0])
    widths = [max(len(k), *(len(_fmt(r.get(k))) for r in rows)) for k in keys]
    print(f"\n== {name} ==")
    print("  ".join(k.ljust(w) for k, w in zip(keys, widths)))
    for r in rows:
        print("  ".join(_fmt(r.get(k)).ljust(w) for k, w in zip(keys, widths)))


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)
