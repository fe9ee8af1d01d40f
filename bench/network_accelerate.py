"""Network acceleration: events and CPU time of one decision at slopes 1/10 .. 1/10^9.

On a T-junction, a ring with two ports (a hole) and a 100-rectangle staircase network
(bench.common.staircase(100, high=20), built as a network), from an opening at offset
1/3, slope ``1/q`` for ``q = 10, 10^3, 10^6, 10^9``, and at ``sqrt(2)/q``:

* ``events``: the events the stepping engine pays (the true count, which the
  accelerated answer also reports through its crossings and bounces);
* ``steps``: the exact steps the accelerated engine pays (events stepped and jumps);
* CPU time per decision, accelerated, and stepping (``accelerate=False``, the
  reference) where it costs under about a second (``q <= 10^3``, and the T at every q);
* ``same``: the two answers agree in every field where both were run.

The goal (issue 12's for chains): time growing at most 3x per factor 1,000 of ``q``.
"""

from __future__ import annotations

import time

import sympy
from gmpy2 import mpq

from bench.common import report, staircase
from solver.networks import OpeningStart, run_network
from solver.networks.constructors import from_chain, ring, t_junction
from solver.numbers.exact import as_number, from_sympy

QS = (10, 10**3, 10**6, 10**9)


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


def _rows() -> list[dict[str, object]]:
    nets = [("T", t_junction(5, 4), "west"),
            ("ring", ring(6, 5, ports=[("p", "west", 1, 1), ("q", "east", 2, 1)]), "p"),
            ("staircase k=100", from_chain(staircase(100, high=20)), "entrance")]
    root2, field = from_sympy(sympy.sqrt(2))
    rows: list[dict[str, object]] = []
    for name, net, opening in nets:
        for text, base, f in (("1", mpq(1), None), ("sqrt(2)", root2, field)):
            for q in QS:
                start = OpeningStart(opening, as_number(mpq(1, 3), f), base / q)
                fast_s, got = _cpu(lambda start=start, net=net: run_network(net, start))
                slow_s = same = events = None
                if q <= 10**3 or name == "T":
                    slow_s, want = _cpu(lambda start=start, net=net:
                                        run_network(net, start, accelerate=False))
                    same = _fields(got) == _fields(want)
                    events = want.steps
                rows.append({"network": name, "slope": f"{text}/{q}", "cells": len(net.cells),
                             "outcome": got.outcome.value, "crossings": int(got.crossings),
                             "bounces": int(got.bounces), "events": events,
                             "steps": got.steps, "accelerated_ms": 1e3 * fast_s,
                             "stepping_ms": None if slow_s is None else 1e3 * slow_s,
                             "same": same})
    return rows


def main() -> None:
    report("network_accelerate", _rows())


if __name__ == "__main__":
    main()
