"""The rational hot path in integers scaled by a common unit, against gmpy2 ``mpq``.

Issue 16 asks to measure a variant of the rational crossing loop that keeps the state in
machine integers (every coordinate times ``N = G * p * q``; :mod:`solver.engine.scaled`
proves every division exact) and to keep the faster.  The engine kept it: a rational
entrance start walks in scaled integers (:func:`~solver.engine.scaled.walk_scaled`).
This times, on the same starts, interleaved, medians of ``ROUNDS`` (CPU time):

* ``mpq_us``: :func:`~solver.engine.run.step_by_step`, the walk on ``mpq``;
* ``scaled_int_us``: ``run(..., accelerate=False)``, which is the scaled walk;
* ``default_us``: ``run(...)`` as served (the scaled walk for the first crossings, then
  the accelerated engine),

per junction crossing, after checking that the three answers agree field by field.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any

from gmpy2 import mpq

from bench.common import report, staircase
from solver.engine import EntranceStart, run
from solver.engine.run import step_by_step

ROUNDS = 5
_clock = time.process_time


def _fields(d: Any) -> tuple[Any, ...]:
    return d.outcome, d.bounces, d.at, d.crossings, tuple(d.itinerary), d.period


def _rows() -> list[dict[str, object]]:
    rows = []
    cases = [("staircase(200, 2..40)", staircase(200, low=2, high=40, seed=11)),
             ("staircase(100, 2..6)", staircase(100, low=2, high=6, seed=3))]
    ways: dict[str, Callable[..., Any]] = {
        "mpq": lambda chain, s: step_by_step(chain, s),
        "scaled int": lambda chain, s: run(chain, s, accelerate=False),
        "default": lambda chain, s: run(chain, s)}
    for name, chain in cases:
        for slope in (mpq(7, 5), mpq(3, 7), mpq(2, 9)):
            starts = [EntranceStart(mpq(j, 13), slope, h) for j in range(1, 13)
                      for h in ("up", "down")]
            for s in starts:
                want = _fields(step_by_step(chain, s))
                assert all(_fields(fn(chain, s)) == want for fn in ways.values())
            crossings = sum(step_by_step(chain, s).crossings for s in starts)
            times: dict[str, list[float]] = {label: [] for label in ways}
            for _ in range(ROUNDS):
                for label, fn in ways.items():
                    t0 = _clock()
                    for s in starts:
                        fn(chain, s)
                    times[label].append(1e6 * (_clock() - t0) / max(1, crossings))
            m, s_ = statistics.median(times["mpq"]), statistics.median(times["scaled int"])
            rows.append({"chain": name, "slope": str(slope), "crossings": crossings,
                         "mpq_us": m, "scaled_int_us": s_,
                         "default_us": statistics.median(times["default"]),
                         "int_to_mpq": statistics.median(
                             a / b for a, b in zip(times["scaled int"], times["mpq"]))})
    return rows


def main() -> None:
    report("rational_scaled_ints", _rows())


if __name__ == "__main__":
    main()
