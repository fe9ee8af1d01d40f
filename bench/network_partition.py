"""The partition of an opening's offsets on networks, beside the chain's partition.

* the named shapes of docs/networks.md (a T-junction from ``west``, a ring from its port
  ``in``, a cross from ``south``) at slopes 7/5, 4 and sqrt(2): pieces (symbolic runs),
  maximal intervals and milliseconds per partition;
* staircases of 10 and 100 segments (bench.common.staircase) partitioned by the chain's
  partition (solver/partition.py, its inlined symbolic run) and, built as networks, by
  the network partition (the network engine on an Affine offset): the same intervals,
  and the cost of each.
"""

from __future__ import annotations

from functools import partial

import sympy
from gmpy2 import mpq

from bench.common import report, staircase, timed
from solver.networks.constructors import cross, from_chain, ring, t_junction
from solver.networks.partition import network_partition
from solver.numbers.exact import from_sympy
from solver.partition import partition

SLOPES = (("7/5", mpq(7, 5)), ("4", mpq(4)), ("sqrt(2)", from_sympy(sympy.sqrt(2))[0]))


def _shapes() -> list[dict[str, object]]:
    shapes = [("t_junction(5, 2, at=2)", t_junction(5, 2, at=2), "west"),
              ("ring(6, 5), ports in/out", ring(6, 5, ports=[("in", "south", 1, 1),
                                                           ("out", "north", 4, 1)]), "in"),
              ("cross(2, 2, 2, 2)", cross(2, 2, 2, 2), "south")]
    rows: list[dict[str, object]] = []
    for name, net, opening in shapes:
        for text, slope in SLOPES:
            seconds, _, p = timed(partial(network_partition, net, opening, slope),
                                  min_seconds=0.3)
            rows.append({"shape": name, "opening": opening, "slope": text,
                         "pieces": p.pieces, "intervals": len(p.intervals),
                         "network ms": seconds * 1e3, "chain ms": None})
    return rows


def _staircases() -> list[dict[str, object]]:
    rows: list[dict[str, object]] = []
    for k in (10, 100):
        chain = staircase(k, high=5)
        net = from_chain(chain)
        for text, slope in SLOPES[:1] + SLOPES[2:]:
            t_chain, _, cp = timed(partial(partition, chain, slope), min_seconds=0.3)
            t_net, _, npn = timed(partial(network_partition, net, "entrance", slope),
                                  min_seconds=0.3)
            same = [(i.lo, i.hi, i.outcome) for i in cp.intervals] == \
                [(i.lo, i.hi, i.outcome) for i in npn.intervals]
            assert same, f"staircase k={k} slope {text}: the partitions differ"
            rows.append({"shape": f"short staircase k={k}", "opening": "entrance",
                         "slope": text, "pieces": npn.pieces, "intervals": len(npn.intervals),
                         "network ms": t_net * 1e3, "chain ms": t_chain * 1e3})
    return rows


def main() -> None:
    report("network_partition", _shapes() + _staircases())


if __name__ == "__main__":
    main()
