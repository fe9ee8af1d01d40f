"""The network partition's certificate checked by certcheck.network, beside the partition.

For the named shapes of docs/networks.md and short staircases built as networks, at
rational slopes: the partition's milliseconds, the certificate's entries, the checker's
milliseconds and flight-piece checks (its work bound is ``certcheck.network.MAX_WORK``),
and whether it accepts.  The checker replays every entry itself with plain
``Fraction``s, so it costs more than the partition: this says how much.
"""

from __future__ import annotations

from functools import partial

from gmpy2 import mpq

from bench.common import report, staircase, timed
from certcheck.network import check_network
from solver.networks.certificate import network_certificate
from solver.networks.constructors import cross, from_chain, ring, t_junction
from solver.networks.partition import network_partition

SLOPES = (mpq(7, 5), mpq(4), mpq(31, 17))


def main() -> None:
    shapes = [("t_junction(5, 2, at=2)", t_junction(5, 2, at=2), "west"),
              ("ring(6, 5), ports in/out", ring(6, 5, ports=[("in", "south", 1, 1),
                                                           ("out", "north", 4, 1)]), "in"),
              ("cross(2, 2, 2, 2)", cross(2, 2, 2, 2), "south"),
              ("staircase k=10", from_chain(staircase(10, high=5)), "entrance")]
    rows = []
    for name, net, opening in shapes:
        for slope in SLOPES:
            t_p, _, p = timed(partial(network_partition, net, opening, slope),
                              min_seconds=0.2)
            cert = network_certificate(net, p, "up", slope)
            t_c, _, (accepted, reason) = timed(partial(check_network, cert), min_seconds=0.2)
            work = reason.rsplit("(", 1)[-1].split(" ")[0] if accepted else None
            rows.append({"shape": name, "slope": str(slope), "entries": len(cert["cover"]),
                         "partition ms": t_p * 1e3, "check ms": t_c * 1e3,
                         "flight-piece checks": work, "accepted": accepted})
    report("network_certificate", rows)


if __name__ == "__main__":
    main()
