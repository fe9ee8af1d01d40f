"""The network atlas: cells, edges, vertices, symbolic runs and CPU time of one atlas.

On a T-junction (from its west end and from its stem), a cross, a ring with two ports
(a hole), a variable-width chain and small chains built as networks (beside the chain
atlas of the same chain and range: the same areas by outcome when both are complete),
over a slope range ``[A, B]``, with a budget of ``BUDGET`` cells (2,000,000 comparisons
per run).  Some ranges have infinitely many cells (they accumulate near a slope where
escape takes unboundedly long, as for chains): those rows stop at the budget
(``complete`` false) and show the cost of that many cells, whose vertices' rationals
grow.  ``same_areas`` compares the network atlas's areas by outcome with the chain
atlas's (chains only; both complete or both stopped at the same budget).
"""

from __future__ import annotations

import time

from gmpy2 import mpq

from bench.common import report
from solver.atlas import atlas
from solver.geometry import Chain
from solver.networks.atlas import network_atlas
from solver.networks.constructors import (
    cross,
    from_chain,
    ring,
    t_junction,
    variable_width_chain,
)

BUDGET = 200


def _cpu(fn):  # type: ignore[no-untyped-def]
    t0 = time.process_time()
    got = fn()
    return time.process_time() - t0, got


def _rows() -> list[dict[str, object]]:
    q = mpq
    cases = [
        ("T west", t_junction(5, 3), "west", (q(1, 2), q(2)), None),
        ("T south", t_junction(5, 3), "south", (q(1, 2), q(2)), None),
        ("cross", cross(3, 2, 4, 3), "east", (q(1, 2), q(2)), None),
        ("ring, 2 ports", ring(6, 5, ports=[("p", "west", 1, 1), ("q", "east", 2, 1)]), "p",
         (q(1), q(2)), None),
        ("variable width", variable_width_chain([3, 4, 2], [1, 2, q(1, 2)],
                                                ["left", "right"]), "entrance",
         (q(1), q(2)), None),
    ]
    for lengths, turns in (((3, 2, 4), ("left", "right")), ((5, 3), ("right",)),
                           ((4, 2, 3, 5), ("left", "left", "right"))):
        chain = Chain.build([q(x) for x in lengths], list(turns), "end")
        cases.append((f"chain {'-'.join(map(str, lengths))}", from_chain(chain), "entrance",
                      (q(1), q(2)), chain))
    rows: list[dict[str, object]] = []
    for name, net, opening, slopes, chain in cases:
        for heading in ("up", "down"):
            spent, at = _cpu(lambda net=net, opening=opening, slopes=slopes, heading=heading:
                             network_atlas(net, opening, heading, slopes=slopes,
                                           budget=BUDGET))
            row: dict[str, object] = {
                "network": name, "heading": heading, "rectangles": len(net.rectangles),
                "slopes": f"{slopes[0]}:{slopes[1]}", "cells": len(at.cells),
                "edges": len(at.edges), "vertices": len(at.vertices), "runs": at.runs,
                "complete": at.complete, "seconds": spent,
                "openings": ",".join(sorted(at.by_opening)), "chain_cells": None,
                "chain_seconds": None, "same_areas": None}
            if chain is not None:
                chain_s, ca = _cpu(lambda chain=chain, slopes=slopes, heading=heading:
                                   atlas(chain, heading, slopes=slopes, budget=BUDGET))
                row.update(chain_cells=len(ca.cells), chain_seconds=chain_s,
                           same_areas=ca.areas == at.areas)
            rows.append(row)
    return rows


def main() -> None:
    report("network_atlas", _rows())


if __name__ == "__main__":
    main()
