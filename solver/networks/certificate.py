"""Network partition certificates (format ``pipechain-network-cert/1``), checked by
:mod:`certcheck.network`.

The certificate holds what the checker needs to rebuild and replay everything itself:
the network as given (``Network.as_json()``: rectangles and openings), the opening, the
heading, the slope (rational), and the cover of ``(0, L)`` by the partition's pieces
*before merging* (each one branch class of the engine, so one bounce count) and the
points between them, each with its outcome, the opening reached and its bounces, and the
claim with its verdict.  No step is given: the checker derives every flight from the
geometry.
"""

from __future__ import annotations

from typing import Any

from solver.networks.model import Network
from solver.networks.partition import NetworkPartition
from solver.numbers.exact import Number, as_rational, to_text

__all__ = ["NETWORK_FORMAT", "network_certificate"]

NETWORK_FORMAT = "pipechain-network-cert/1"


def network_certificate(net: Network, p: NetworkPartition, heading: str, slope: Number,
                        claim: dict[str, Any] | None = None) -> dict[str, Any] | None:
    """The certificate of ``p`` (module docstring), or None at an irrational slope."""
    if as_rational(slope) is None:
        return None
    if any(as_rational(t) is None for lo, hi, _ in p.cover for t in (lo, hi)):
        return None
    ends = dict(p.ends)
    cover: list[dict[str, Any]] = []
    for lo, hi, d in p.cover:
        if cover:
            e = ends[lo]
            cover.append({"offset": _text(lo), "outcome": e.outcome.value,
                          "opening": e.opening, "bounces": e.bounces})
        cover.append({"from": _text(lo), "to": _text(hi), "outcome": d.outcome.value,
                      "opening": d.opening, "bounces": d.bounces})
    cert: dict[str, Any] = {"format": NETWORK_FORMAT, "network": net.as_json(),
                            "opening": p.opening, "heading": heading,
                            "slope": _text(slope), "cover": cover}
    if claim is not None:
        cert["claim"] = claim
    return cert


def _text(x: Number) -> str:
    q = as_rational(x)
    assert q is not None, "checked rational above"
    return to_text(q)
