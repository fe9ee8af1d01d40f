"""The network atlas's certificate checked by certcheck.network_atlas, beside the atlas.

For the named shapes of docs/networks.md and a chain built as a network, over slope
ranges: the atlas's cells, edges and vertices and its CPU seconds, the certificate's
elements and JSON size, the checker's seconds and flight-piece checks (its work bound is
``certcheck.network_atlas.MAX_WORK``), and whether it accepts.  The checker replays
every cell, edge piece and vertex itself with the offset and ``1/s`` symbolic, in plain
``Fraction``s, clipping polygons for the "no other piece first" test: this says what
that costs against the size of the atlas.  A ring's atlas has many cells: its rows stop
at a small cell budget (``complete`` false; the checker then checks what is decided).
"""

from __future__ import annotations

import json
import time
from typing import Any

from gmpy2 import mpq

from bench.common import report
from certcheck.network_atlas import check_network_atlas
from solver.geometry import Chain
from solver.networks.atlas import network_atlas
from solver.networks.atlas_certificate import network_atlas_certificate
from solver.networks.constructors import cross, from_chain, ring, t_junction

BUDGET = 200


def _cpu(fn: Any) -> tuple[float, Any]:
    t0 = time.process_time()
    got = fn()
    return time.process_time() - t0, got


def main() -> None:
    q = mpq
    chain = Chain.build([q(3), q(2), q(4)], ["left", "right"], "end")
    tee = t_junction(5, 2, at=2)
    ringed = ring(6, 5, ports=[("in", "south", 1, 1), ("out", "north", 4, 1)])
    shapes = [("T west", tee, "west", (q(1, 2), q(2)), BUDGET),
              ("T west", tee, "west", (q(1), q(4)), BUDGET),
              ("T west", tee, "west", (q(1, 4), q(4)), BUDGET),
              ("cross", cross(2, 2, 2, 2), "south", (q(1, 2), q(2)), BUDGET),
              ("chain 3-2-4", from_chain(chain), "entrance", (q(1), q(2)), BUDGET),
              ("ring(6, 5), 2 ports", ringed, "in", (q(1), q(3, 2)), 25),
              ("ring(6, 5), 2 ports", ringed, "in", (q(1), q(3, 2)), 50)]
    rows = []
    for name, net, opening, slopes, budget in shapes:
        t_a, at = _cpu(lambda net=net, opening=opening, slopes=slopes, budget=budget:
                       network_atlas(net, opening, "up", slopes=slopes, budget=budget))
        cert = network_atlas_certificate(at)
        t_c, (accepted, reason) = _cpu(lambda cert=cert: check_network_atlas(cert))
        work = reason.rsplit("(", 1)[-1].split(" ")[0] if accepted else reason
        rows.append({"network": name, "slopes": f"{slopes[0]}:{slopes[1]}",
                     "rectangles": len(net.rectangles), "cells": len(at.cells),
                     "edges": len(at.edges), "vertices": len(at.vertices),
                     "complete": at.complete, "atlas s": t_a,
                     "elements": len(cert["cells"]) + len(cert["edges"])
                     + len(cert["vertices"]),
                     "certificate kB": len(json.dumps(cert)) / 1e3, "check s": t_c,
                     "flight-piece checks": work, "accepted": accepted})
    report("network_atlas_certificate", rows)


if __name__ == "__main__":
    main()
