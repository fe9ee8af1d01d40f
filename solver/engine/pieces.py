"""Pieces of heights already walked: a rational entrance decision read off its neighbours'.

Fix a chain, a rational slope and a heading.  The symbolic walk from a height ``y0``
(:func:`solver.symbolic.run_symbolic`, the partition's: :mod:`solver.partition`) returns,
with the decision at ``y0``, the largest open interval ``(lo, hi)`` around ``y0`` on which
the step-by-step engine takes the same branches.  Every height of it has the same
outcome, bounces, crossings and itinerary, and the end point ``at`` is an affine function
of the height: the unfolded trajectory moves parallel to itself, through the same walls.
Two concrete decisions in the piece, at ``y0`` and at a second height ``y1``, fix that
function; so the decision at any height ``t`` of the piece is theirs with
``at(t) = at(y0) + (t - y0) * (at(y1) - at(y0)) / (y1 - y0)``, in exact rationals.

That is the step-by-step engine's decision at ``t``, and :func:`~solver.engine.run.run`'s
where ``run`` answers with its scaled walk alone (:func:`~solver.engine.run.scaled_limit`:
a decision within its first crossings, whatever ``PIPECHAIN_ENGINE`` says; a longer run is
resumed by the accelerated engine, whose itinerary is written in run form).  Only such
decisions are learnt, and a piece is kept only when the symbolic walk and the walk at
``y1`` agree with the decision at ``y0`` in everything but ``at`` (they must: else it is
not kept, and the engine answers).  ``tests/property/test_pieces.py`` compares the
answers with ``run`` on random chains, slopes and heights.

:func:`decide` answers from a piece when the height lies in one, else by ``run``, and
learns the piece of a decided height once its (chain, slope, heading) has been asked
before (a one-off decision pays nothing more), and only while the key's pieces have
answered at least one decision fewer than it has learnt: learning costs about two walks,
so a key whose heights never fall in a learnt piece stops after two.  Bounded: the last
:data:`KEYS` keys, at most :data:`PIECES` pieces each, only decisions of at most
:data:`CROSSINGS` crossings on integers of at most about :data:`BITS` bits (a learnt
piece costs two such walks, a symbolic one and a concrete one, on the caller's clock:
:mod:`service.inline`'s, in the service).  The
pieces of a key are replaced whole (copy on write), so a reader in another thread, or a
call interrupted part way (:mod:`service.inline`), sees the old list or the new one.
"""

from __future__ import annotations

import bisect
from typing import Any

from gmpy2 import mpq

from solver.engine.run import DEFAULT_BUDGET, Decision, EntranceStart, Outcome, run, scaled_limit
from solver.geometry import Chain

__all__ = ["BITS", "COUNTS", "CROSSINGS", "KEYS", "PIECES", "decide", "forget"]

KEYS = 32
"""The (chain, slope, heading) keys whose pieces are kept, the most recently used."""
PIECES = 128
"""The most pieces kept for one key."""
CROSSINGS = 128
"""The most crossings of a decision whose piece is learnt."""
BITS = 160
"""The most bits of the walk's unit (the lcm of the lengths' denominators, the height's
denominator, the slope's numerator and denominator twice: the symbolic walk's scale) for
which a piece is learnt: learning stays a small part of the event loop's clock."""

COUNTS = {"hits": 0, "learnt": 0}
"""Decisions read off a piece, and pieces learnt, in this process (``/healthz``)."""
_MPQ = type(mpq(0))
_LEARNT = (Outcome.EXIT, Outcome.RETURNED)  # a corner or a boundary is a point, not a piece


class _Pieces:
    """One key's pieces: ``state = (los, entries)``, ``los`` sorted and
    ``entries[j] = (lo, hi, y0, at0, rate, decision)`` with
    ``at(t) = at0 + (t - y0) * rate`` (both pairs of ``mpq``); replaced whole."""

    __slots__ = ("chain", "hits", "learnt", "limit", "state")

    def __init__(self, chain: Chain, limit: int) -> None:
        self.chain = chain      # held, so that the key's id(chain) stays this chain's
        self.limit = limit
        self.state: tuple[tuple[Any, ...], tuple[tuple[Any, ...], ...]] = ((), ())
        self.hits = self.learnt = 0


_table: dict[tuple[int, Any, str], _Pieces] = {}
_LEGS: dict[tuple[int, str], tuple[int, str]] = {}   # at most 2 per segment of a kept chain


def forget() -> None:
    """Drop every piece (the tests)."""
    _table.clear()
    _LEGS.clear()


def decide(chain: Chain, start: EntranceStart, *, budget: int = DEFAULT_BUDGET) -> Decision:
    """``run(chain, start, budget=budget)`` for a rational entrance start (module docstring):
    read off a piece when ``start.y0`` lies in one, else walked (and its piece learnt)."""
    key = (id(chain), start.slope, start.heading)
    pieces = _table.pop(key, None)
    if pieces is None or pieces.chain is not chain:
        pieces = None
    else:
        _table[key] = pieces   # the most recently used
        hit = _read(pieces, start.y0)
        if hit is not None:
            COUNTS["hits"] += 1
            pieces.hits += 1
            return hit
    decision = run(chain, start, budget=budget)
    if pieces is None:
        while len(_table) >= KEYS:
            try:
                _table.pop(next(iter(_table)), None)   # the least recently used
            except (RuntimeError, StopIteration):   # another thread changed the table
                break
        _table[key] = _Pieces(chain, scaled_limit(chain, start.slope))  # seen once: no walk
    elif pieces.learnt <= pieces.hits + 1:  # learning pays for itself, or stops
        _learn(pieces, start, decision)
    return decision


def _read(pieces: _Pieces, y0: Any) -> Decision | None:
    los, entries = pieces.state
    j = bisect.bisect_right(los, y0) - 1
    if j < 0:
        return None
    lo, hi, t0, (x0, z0), (dx, dz), d = entries[j]
    if not lo < y0 < hi:
        return None
    dt = y0 - t0
    return Decision(d.outcome, d.bounces, (x0 + dt * dx, z0 + dt * dz), d.crossings,
                    d.itinerary)


def _same_walk(a: Decision, b: Decision) -> bool:
    return (a.outcome, a.bounces, a.crossings, a.itinerary, a.period, a.budget, a.trace) == \
        (b.outcome, b.bounces, b.crossings, b.itinerary, b.period, b.budget, b.trace)


def _learn(pieces: _Pieces, start: EntranceStart, d: Decision) -> None:
    """Add the piece of ``start.y0``'s decision ``d`` (module docstring), if it qualifies."""
    limit = pieces.limit
    los, entries = pieces.state
    if d.outcome not in _LEARNT or d.crossings > CROSSINGS or d.at is None or \
            d.crossings >= limit or type(d.itinerary) is not tuple \
            or len(entries) >= PIECES or type(start.y0) is not _MPQ \
            or type(start.slope) is not _MPQ:  # (the symbolic walk in scaled integers)
        return
    slope: Any = start.slope
    y0: Any = start.y0
    scale = pieces.chain.denominator_lcm.bit_length() + int(y0.denominator).bit_length() + \
        2 * (int(slope.numerator).bit_length() + int(slope.denominator).bit_length())
    if scale > BITS:
        return
    from solver.symbolic import Degenerate, Validity, run_symbolic

    chain, heading = pieces.chain, start.heading
    validity = Validity(y0, mpq(0), mpq(1))
    try:
        symbolic = run_symbolic(chain, validity, slope, heading, budget=DEFAULT_BUDGET)
    except Degenerate:
        return
    lo, hi = validity.lo, validity.hi
    if not (lo < y0 < hi and _same_walk(symbolic, d) and symbolic.at == d.at):
        return
    y1 = (lo + y0) / 2 if y0 - lo >= hi - y0 else (y0 + hi) / 2
    other = run(chain, EntranceStart(y1, slope, heading), budget=DEFAULT_BUDGET)
    if not _same_walk(other, d) or other.at is None:
        return
    dt = y1 - y0
    at0 = (mpq(d.at[0]), mpq(d.at[1]))
    rate = ((other.at[0] - at0[0]) / dt, (other.at[1] - at0[1]) / dt)
    legs = tuple(_LEGS.setdefault(leg, leg) for leg in d.itinerary)  # one object per leg
    kept = Decision(d.outcome, d.bounces, at0, d.crossings, legs)
    j = bisect.bisect_right(los, lo)
    now = (*entries[:j], (lo, hi, y0, at0, rate, kept), *entries[j:])
    pieces.state = (tuple(e[0] for e in now), now)
    pieces.learnt += 1
    COUNTS["learnt"] += 1
