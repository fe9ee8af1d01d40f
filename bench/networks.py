"""Networks: cost per decision on networks of 10, 100 and 1,000 rectangles, beside chains.

* a k-segment staircase (bench.common.staircase, lengths 2 .. 10^9, and a short one with
  lengths 2 .. 5 where a robot crosses many segments) decided by the chain engine (step
  by step, and accelerated) and, built as a network of k rectangles, by the network
  engine: same outcome and bounces, cost per decision and per portal crossing;
* a comb of k rectangles (a bar with k - 1 teeth, every tooth open at its end), by the
  network engine only: a network that is no chain;
* the one-off cost of building a network (validation, corners, slabs and portals).

Slopes 3/7 and sqrt(2), 16 entry offsets each.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import sympy
from gmpy2 import mpq

from bench.common import report, staircase, timed
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.networks import Network, OpeningStart, run_network
from solver.networks.constructors import chain_start, from_chain
from solver.networks.engine import cells_of
from solver.networks.model import MAX_OPENINGS
from solver.numbers.exact import as_number, from_sympy

SIZES = (10, 100, 1000)
OFFSETS = [mpq(j, 17) for j in range(1, 17)]
SLOPES = (("3/7", sympy.Rational(3, 7)), ("sqrt(2)", sympy.sqrt(2)))


def comb(k: int) -> Network:
    """A bar ``[0, 2k] x [0, 1]`` with ``k - 1`` teeth of length 3 below it, each open at
    its end up to the network's bound on openings (:data:`MAX_OPENINGS`, the two ends of
    the bar included); the teeth past it are closed."""
    rects = [(0, 0, 2 * k, 1)] + [(2 * j + 1, -3, 2 * j + 2, 0) for j in range(k - 1)]
    openings = [("west", (0, 0), (0, 1)), ("east", (2 * k, 0), (2 * k, 1))]
    openings += [(f"tooth{j}", (2 * j + 1, -3), (2 * j + 2, -3))
                 for j in range(min(k - 1, MAX_OPENINGS - 2))]
    return Network.build(rects, openings)


def _built(make: Callable[[], Network]) -> tuple[float, Network]:
    t0 = time.perf_counter()
    net = make()
    cells_of(net)
    _ = net.corners
    return time.perf_counter() - t0, net


def _rows() -> list[dict[str, object]]:
    rows: list[dict[str, object]] = []
    for k in SIZES:
        rows += _chain_rows(k, "staircase", staircase(k))
        rows += _chain_rows(k, "short staircase", staircase(k, high=5))
        comb_s, teeth = _built(lambda k=k: comb(k))
        for text, expr in SLOPES:
            slope, field = from_sympy(expr)
            tooth = [OpeningStart("west", y0 * as_number(1, field), slope, "up")
                     for y0 in OFFSETS]
            comb_run_s, _, comb_got = timed(lambda tooth=tooth, teeth=teeth:
                                            [run_network(teeth, s) for s in tooth],
                                            min_seconds=0.5, max_runs=20)
            rows.append({
                "shape": f"comb k={k}", "rectangles": k, "cells": len(cells_of(teeth)),
                "slope": text, "build_ms": 1e3 * comb_s, "chain_ms_per_decision": None,
                "accelerated_ms_per_decision": None,
                "network_ms_per_decision": 1e3 * comb_run_s / len(tooth),
                "portal_crossings_per_decision": sum(d.crossings for d in comb_got) / len(tooth),
                "network_us_per_crossing": None, "same_answers": None,
            })
    return rows


def _chain_rows(k: int, name: str, chain: Chain) -> list[dict[str, object]]:
    rows: list[dict[str, object]] = []
    build_s, net = _built(lambda: from_chain(chain))
    for text, expr in SLOPES:
        slope, field = from_sympy(expr)
        starts = [EntranceStart(as_number(y0, field), slope, "up") for y0 in OFFSETS]
        nets = [chain_start(s) for s in starts]
        step_s, _, steps = timed(lambda starts=starts, chain=chain:
                                 [run(chain, s, accelerate=False) for s in starts],
                                 min_seconds=0.5, max_runs=20)
        accel_s, _, _ = timed(lambda starts=starts, chain=chain:
                              [run(chain, s) for s in starts], min_seconds=0.5, max_runs=20)
        net_s, _, got = timed(lambda nets=nets, net=net:
                              [run_network(net, s) for s in nets],
                              min_seconds=0.5, max_runs=20)
        same = all((a.outcome, a.bounces, a.at) == (b.outcome, b.bounces, b.at)
                   for a, b in zip(steps, got))
        events = sum(d.crossings for d in got)
        rows.append({
            "shape": f"{name} k={k}", "rectangles": k, "cells": len(cells_of(net)),
            "slope": text, "build_ms": 1e3 * build_s,
            "chain_ms_per_decision": 1e3 * step_s / len(starts),
            "accelerated_ms_per_decision": 1e3 * accel_s / len(starts),
            "network_ms_per_decision": 1e3 * net_s / len(starts),
            "portal_crossings_per_decision": events / len(starts),
            "network_us_per_crossing": 1e6 * net_s / events if events else None,
            "same_answers": same,
        })
    return rows


def main() -> None:
    report("networks", _rows())


if __name__ == "__main__":
    main()
