"""The atlas: exact outcome cells over a range of launch slopes (the paper's title question).

For a fixed chain and heading, the boundaries between outcomes are straight lines in
``(y0, u)``, ``u = 1/s``; :func:`atlas` decomposes ``(0, 1) x [A, B]`` into convex cells,
edges and vertices, and :func:`guarantee` reads off the slopes for which every
entry height exits.  See :mod:`solver.atlas.cells` for the method.
"""

from __future__ import annotations

from solver.atlas.answers import atlas_json, guarantee_json
from solver.atlas.atlas import DEFAULT_CELLS, DEFAULT_COMPARISONS, Atlas, atlas
from solver.atlas.guarantee import Guarantee, SlopeInterval, guarantee_of
from solver.atlas.slices import slice_at
from solver.geometry import Chain

__all__ = [
    "Atlas",
    "Guarantee",
    "SlopeInterval",
    "atlas",
    "atlas_json",
    "guarantee",
    "guarantee_json",
    "slice_at",
]


def guarantee(chain: Chain, heading: str = "up", *, slopes: tuple[object, object],
              budget: int = DEFAULT_CELLS, comparisons: int = DEFAULT_COMPARISONS,
              atlas_: Atlas | None = None) -> Guarantee:
    """Slopes in ``[A, B]`` where every height exits (apart from finitely many corner
    heights), where none returns, where none hits a corner; and the slopes maximising
    the measure of exiting heights, with that exact measure.  ``atlas_`` reuses an atlas."""
    at = atlas_ if atlas_ is not None else atlas(chain, heading, slopes=slopes, budget=budget,
                                                 comparisons=comparisons)
    return guarantee_of(at)
