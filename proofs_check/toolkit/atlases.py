"""The exact atlas of a slope range with its certificate checked, for claims over slopes.

A claim that quantifies over a rational range of slopes ``[A, B]`` (with every entry
height) is decided by the atlas of ``(0, 1) x [A, B]`` (:mod:`solver.atlas`) instead of a
finite grid of slopes: each cell, edge piece and vertex has one outcome for every start in
it.  What a claim takes from it counts only if the independent checker accepts the atlas's
certificate (:func:`certcheck.atlas.check_atlas`: the cells tile the rectangle, the
skeleton covers their sides, every element is replayed with the height and the slope both
variables); :func:`certified_atlas` returns the checker's result beside the atlas.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from certcheck.atlas import check_atlas
from solver.atlas import Atlas, atlas
from solver.atlas.certificate import atlas_certificate
from solver.geometry import Chain

__all__ = ["CertifiedAtlas", "certified_atlas", "elements_with_points"]


@dataclass(frozen=True)
class CertifiedAtlas:
    atlas: Atlas
    accepted: bool
    reason: str

    @property
    def decided(self) -> bool:
        """Complete, and its certificate accepted: the atlas speaks for every start."""
        return self.atlas.complete and self.accepted


@lru_cache(maxsize=256)
def certified_atlas(chain: Chain, heading: str, lo: mpq, hi: mpq,
                    budget: int = 20_000) -> CertifiedAtlas:
    """The atlas of ``chain`` over slopes ``[lo, hi]`` and its checked certificate."""
    at = atlas(chain, heading, slopes=(lo, hi), budget=budget)
    if not at.complete:
        return CertifiedAtlas(at, False, "the atlas is incomplete (its cell budget ran out)")
    result = check_atlas(atlas_certificate(at))
    return CertifiedAtlas(at, result.accepted, result.reason)


def elements_with_points(at: Atlas) -> list[tuple[str, Any, tuple[Any, ...]]]:
    """``(outcome, kind, points)`` for every element: a cell's vertices (an open polygon),
    an edge piece's two ends (an open segment), a vertex (one point), in ``(y0, u)``."""
    out: list[tuple[str, Any, tuple[Any, ...]]] = [
        (c.outcome.value, "cell", tuple(c.polygon)) for c in at.cells]
    for e in at.edges:
        for pc in e.pieces:
            if 0 < (pc.p[0] + pc.q[0]) / 2 < 1:
                out.append((pc.outcome.value, "edge", (pc.p, pc.q)))
    out += [(v.decision.outcome.value, "vertex", (v.point,)) for v in at.vertices]
    return out
