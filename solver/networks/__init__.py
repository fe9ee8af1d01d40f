"""Pipe networks (docs/networks.md): unions of rectangles with named openings.

:mod:`~solver.networks.model` validates a network, :mod:`~solver.networks.cells` cuts it
into maximal horizontal slabs glued by portals, :mod:`~solver.networks.engine` decides a
start exactly, and :mod:`~solver.networks.constructors` builds chains, T-junctions,
crosses, rings and variable-width chains.
"""

from solver.networks.engine import NetworkDecision, OpeningStart, run_network
from solver.networks.model import Network, Opening

__all__ = ["Network", "NetworkDecision", "Opening", "OpeningStart", "run_network"]
