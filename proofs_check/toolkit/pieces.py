"""Every height at once: the exact partition's pieces, their witnesses and replayed
counterexamples.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from proofs_check.toolkit.classes import Slope
from proofs_check.toolkit.replay import pipe_spec, replay
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.numbers import as_rational, is_rational, simplest_between
from solver.numbers.exact import Number, to_text
from solver.partition import partition

# -- heights of a partition --------------------------------------------------------------


@dataclass(frozen=True)
class Piece:
    """One height standing for a piece of the partition: an open interval or a point."""

    y0: Number
    outcome: str
    bounces: tuple[int, int]
    itineraries: tuple[Sequence[tuple[int, str]], ...]   # a long one in run form
    bounds: tuple[Number, Number] | None  # the interval; None for a single height

    @property
    def rational(self) -> bool:
        return is_rational(self.y0)

    def as_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"y0": to_text(self.y0), "outcome": self.outcome}
        if self.bounds is not None:
            out["heights"] = [to_text(self.bounds[0]), to_text(self.bounds[1])]
        return out


def pieces(
    chain: Chain, s: Slope, heading: str = "up", *, budget: int = 2_000
) -> tuple[Piece, ...]:
    """The exact partition of ``y0 in (0, 1)``, one :class:`Piece` per interval and point.

    Intervals stand at their simplest rational height; points at their own height
    (irrational for an irrational slope, and then no SPEC start).
    """
    return _pieces(chain, s, heading, budget)


@lru_cache(maxsize=4096)
def _pieces(chain: Chain, s: Slope, heading: str, budget: int) -> tuple[Piece, ...]:
    p = partition(chain, s.value, heading, budget=budget)
    out = [
        Piece(
            simplest_between(iv.lo, iv.hi),
            iv.outcome.value,
            iv.bounces,
            iv.itineraries,
            (iv.lo, iv.hi),
        )
        for iv in p.intervals
    ]
    out += [
        Piece(
            pt.y0,
            pt.decision.outcome.value,
            (pt.decision.bounces,) * 2,
            (tuple(pt.decision.itinerary),),
            None,
        )
        for pt in p.points
    ]
    return tuple(sorted(out, key=lambda q: q.y0))


def spec_of(chain: Chain, y0: mpq, s: Slope, heading: str = "up") -> dict[str, Any]:
    return pipe_spec(list(chain.lengths), list(chain.turns), chain.exit, y0, s.text, heading)


def witness(
    chain: Chain, s: Slope, piece: Piece, heading: str = "up", **extra: Any
) -> dict[str, Any]:
    """Replay ``piece``'s height with the engine (it must give the piece's outcome)."""
    got = replay(spec_of(chain, mpq(piece.y0), s, heading), expect={piece.outcome})
    out = {k: got[k] for k in ("spec", "outcome", "bounces", "at", "at_float", "itinerary")}
    if piece.bounds is not None:
        out["heights"] = [to_text(piece.bounds[0]), to_text(piece.bounds[1])]
        out["note"] = "every y0 in these heights has this outcome (exact partition)"
    out.update(extra)
    return out


def fail_json(chain: Chain, s: Slope, p: Piece, **extra: Any) -> dict[str, Any]:
    return {"chain": chain.as_json(), "slope": s.text, **p.as_json(), **extra}


def sample_height(
    chain: Chain, s: Slope, p: Piece, heading: str, bad: Callable[[Any], bool]
) -> mpq | None:
    """A rational height of ``p`` whose own run is bad (a merged interval holds several
    itineraries, so its simplest height need not show the failing one)."""
    y = as_rational(p.y0)
    if y is not None and bad(run(chain, EntranceStart(y, s.value, heading))):
        return y
    if p.bounds is None:
        return None
    lo, hi = p.bounds
    for n in (8, 64, 512):
        for j in range(n):
            y = simplest_between(lo + (hi - lo) * j / n, lo + (hi - lo) * (j + 1) / n)
            if bad(run(chain, EntranceStart(y, s.value, heading))):
                return y
    return None


def replayed(chain: Chain, s: Slope, y0: mpq, heading: str = "up", **extra: Any) -> dict[str, Any]:
    """A counterexample: the canonical spec, replayed through :func:`solver.decide.decide`.

    The replay must give the outcome of the in-memory run it was found with.
    """
    found = run(chain, EntranceStart(mpq(y0), s.value, heading)).outcome.value
    got = replay(spec_of(chain, y0, s, heading), expect={found})
    out = {k: got[k] for k in ("spec", "outcome", "bounces", "at", "at_float", "itinerary")}
    out.update(extra)
    return out
