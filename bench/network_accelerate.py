"""Network acceleration: events and CPU time of one decision at slopes s/10 .. s/10^12.

On a T-junction, a ring with two ports (a hole) and a 100-rectangle staircase network
(bench.common.staircase(100, high=20), built as a network), from an opening at offset
1/3, slope ``s/q`` for ``q = 10, 10^3, 10^6, 10^9, 10^12`` and ``s`` = 1, sqrt(2),
1+sqrt(2), 2**(1/3):

* ``events``: the events the stepping engine pays (the true count, which the
  accelerated answer also reports through its crossings and bounces);
* ``steps``: the exact steps the accelerated engine pays (events stepped, jumps, tails);
* CPU time per decision, accelerated, and stepping (``accelerate=False``, the
  reference) where it costs under about a second (``q <= 10^3``, and the T at every q);
* ``same``: the two answers agree in every field where both were run.

``network_accelerate_spread``: one power of ten is one draw of the motion's structure
(how many times the robot crosses an arm before it reaches an opening), so for the ring
and the staircase at each irrational ``s`` and ``e = 3, 6, 9, 12`` the same figures over
``SPREAD`` slopes ``s/q`` with ``q`` drawn uniformly in ``[10^e, 2 * 10^e)`` (seeded):
the median and the largest exact steps, jumps and CPU time.  The growth law is read
there (issue 12's goal, for chains: time growing at most 3x per factor 1,000 of ``q``).
"""

from __future__ import annotations

import random
import statistics
import time
from typing import Any

import sympy
from gmpy2 import mpq

from bench.common import report, staircase
from solver.networks import OpeningStart, run_network
from solver.networks.constructors import from_chain, ring, t_junction
from solver.numbers.exact import as_number, from_sympy

QS = (10, 10**3, 10**6, 10**9, 10**12)
SLOPES = ("1", "sqrt(2)", "1+sqrt(2)", "2**(1/3)")
SPREAD = 20


def _cpu(fn):  # type: ignore[no-untyped-def]
    """CPU seconds per call (repeated up to 0.3 s) and the last result."""
    runs, t0 = 0, time.process_time()
    while True:
        got = fn()
        runs += 1
        spent = time.process_time() - t0
        if spent >= 0.3 or runs >= 50:
            return spent / runs, got


def _fields(d):  # type: ignore[no-untyped-def]
    return (d.outcome, d.bounces, d.at, d.opening, d.crossings, d.itinerary, d.period,
            d.signs, d.budget)


def _networks() -> list[tuple[str, Any, str]]:
    return [("T", t_junction(5, 4), "west"),
            ("ring", ring(6, 5, ports=[("p", "west", 1, 1), ("q", "east", 2, 1)]), "p"),
            ("staircase k=100", from_chain(staircase(100, high=20)), "entrance")]


def _slope(text: str) -> tuple[Any, Any]:
    """``s`` and its field (None for 1)."""
    return (mpq(1), None) if text == "1" else from_sympy(sympy.sympify(text))


def _over(text: str, q: object) -> str:
    """``s/q`` as text, ``s`` in parentheses when it is a sum."""
    return f"({text})/{q}" if "+" in text else f"{text}/{q}"


def _rows() -> list[dict[str, object]]:
    rows: list[dict[str, object]] = []
    for name, net, opening in _networks():
        for text in SLOPES:
            base, f = _slope(text)
            for q in QS:
                start = OpeningStart(opening, as_number(mpq(1, 3), f), base / q)
                fast_s, got = _cpu(lambda start=start, net=net: run_network(net, start))
                slow_s = same = events = None
                if q <= 10**3 or name == "T":
                    slow_s, want = _cpu(lambda start=start, net=net:
                                        run_network(net, start, accelerate=False))
                    same = _fields(got) == _fields(want)
                    events = want.steps
                rows.append({"network": name, "slope": _over(text, q), "cells": len(net.cells),
                             "outcome": got.outcome.value, "crossings": int(got.crossings),
                             "bounces": int(got.bounces), "events": events,
                             "steps": got.steps, "accelerated_ms": 1e3 * fast_s,
                             "stepping_ms": None if slow_s is None else 1e3 * slow_s,
                             "same": same})
    return rows


def _spread() -> list[dict[str, object]]:
    """Median and largest steps, jumps and CPU over ``SPREAD`` slopes ``s/q``, ``q`` in
    ``[10^e, 2 * 10^e)`` (module docstring); the jumps are counted where the accelerator
    lands one, patched for the measurement."""
    import solver.networks.accelerate as accelerate

    jumps = [0]
    real_land = accelerate.Accelerator._land

    def counting(self, *args):  # type: ignore[no-untyped-def]
        jumps[0] += 1
        return real_land(self, *args)

    rows: list[dict[str, object]] = []
    accelerate.Accelerator._land = counting  # type: ignore[method-assign]
    try:
        for name, net, opening in _networks()[1:]:
            for text in SLOPES[1:]:
                base, f = _slope(text)
                for e in (3, 6, 9, 12):
                    rng = random.Random(f"{name} {text} {e}")
                    steps, cpu, n_jumps = [], [], []
                    for _ in range(SPREAD):
                        q = rng.randrange(10**e, 2 * 10**e)
                        start = OpeningStart(opening, as_number(mpq(1, 3), f), base / q)
                        jumps[0] = 0
                        t0 = time.process_time()
                        got = run_network(net, start)
                        cpu.append(time.process_time() - t0)
                        steps.append(int(got.steps or 0))
                        n_jumps.append(jumps[0])
                    rows.append({"network": name, "slope": _over(text, "q"), "q": f"[1e{e}, 2e{e})",
                                 "steps_median": statistics.median(steps),
                                 "steps_max": max(steps),
                                 "jumps_median": statistics.median(n_jumps),
                                 "jumps_max": max(n_jumps),
                                 "ms_median": 1e3 * statistics.median(cpu),
                                 "ms_max": 1e3 * max(cpu)})
    finally:
        accelerate.Accelerator._land = real_land  # type: ignore[method-assign]
    return rows


def main() -> None:
    report("network_accelerate", _rows())
    report("network_accelerate_spread", _spread())


if __name__ == "__main__":
    main()
