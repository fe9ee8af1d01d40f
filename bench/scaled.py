"""The rational hot path in integers scaled by a common denominator, against gmpy2 ``mpq``.

Issue 16 asks to measure a variant of the rational crossing loop that keeps the state in
machine integers: every coordinate times ``N = G * p * q`` (``G`` the lcm of the lengths'
and ``y0``'s denominators, slope ``p/q``), where the positions of the engine's lattice
(``solver/engine/run.py``'s docstring) are integers and every division is exact (checked:
a remainder raises).  :func:`run_scaled` is the step-by-step loop of
``run(..., accelerate=False)`` transcribed to such integers, for entrance starts; the
benchmark checks that its answers equal the engine's, field by field, then times both
on the same starts, interleaved, medians of ``ROUNDS`` (CPU time).

This is a measurement, not a second engine: the engine keeps whichever is faster.
"""

from __future__ import annotations

import math
import statistics
import time
from typing import Any

from gmpy2 import mpq

from bench.common import report, staircase
from solver.engine import EntranceStart, run
from solver.geometry import Chain

ROUNDS = 5
_clock = time.process_time


def _exact(num: int, den: int) -> int:
    q, r = divmod(num, den)
    if r:
        raise ArithmeticError("not on the scaled lattice")
    return q


_TABLES: dict[tuple[Chain, int], tuple[list[int], list[int], list[frozenset[Any]]]] = {}


def _tables(chain: Chain, n: int) -> tuple[list[int], list[int], list[frozenset[Any]]]:
    """The chain's lengths, corridor ends and vertices times ``n``: once per chain and scale."""
    hit = _TABLES.get((chain, n))
    if hit is None:
        hit = _TABLES[chain, n] = (
            [int(x * n) for x in chain.lengths], [int(x * n) for x in chain.corridor_ends],
            [frozenset((int(u * n), w) for u, w in vs) for vs in chain.local_vertices])
    return hit


def _ratio(num: Any, den: int) -> Any:
    return num / den


def run_scaled(chain: Chain, y0: mpq, slope: mpq, heading: str, *, scaled: bool = True
               ) -> tuple[Any, ...]:
    """(outcome, bounces, at, crossings, itinerary) of an entrance start, in scaled ints.

    With ``scaled=False`` the same loop runs on ``mpq`` (scale 1): it separates what the
    integers gain from what the inlining of one loop gains.
    """
    p, q = int(slope.numerator), int(slope.denominator)
    if scaled:
        g = math.lcm(chain.denominator_lcm, int(y0.denominator))
        n_ = g * p * q
        lengths, ends, verts = _tables(chain, n_)
        div = _exact

        def floor(x: int) -> int:
            return x // n_
    else:
        n_ = mpq(1)  # and coordinates 0 and 1 in mpq, as the engine's ``level``
        lengths, ends, verts = chain.lengths, chain.corridor_ends, chain.local_vertices  # type: ignore[assignment]
        div = _ratio
        floor = math.floor  # type: ignore[assignment]  # as the engine's fold: gmpy2's mpq // int is not a floor
    # r = along per unit across: p/q in horizontal segments, q/p in vertical ones
    ratios = ((p, q), (q, p))
    k, turns, open_sides = chain.k, chain.turns, chain.open_sides
    zero = 0 * n_
    w0 = int(y0 * n_) if scaled else y0
    i, u, w, sigma, tau = 0, zero, w0, 1, (1 if heading == "up" else -1)
    corridor = True
    bounces = crossings = 0
    itinerary = [(1, "forward")]

    def finish(outcome: str) -> tuple[Any, ...]:
        f = chain.frames[i]
        uu, ww = mpq(u) / n_, mpq(w) / n_
        at = (uu * f.e_u[0] + ww * f.e_w[0] + f.origin[0],
              uu * f.e_u[1] + ww * f.e_w[1] + f.origin[1])
        return outcome, bounces, at, crossings, tuple(itinerary)

    while True:
        length, c = lengths[i], ends[i]
        rp, rq = ratios[i % 2]
        if corridor:
            target = c if sigma > 0 else zero
            dist = target - u if sigma > 0 else u - target
            if dist:
                dz = div(dist * rq, rp)   # fold(w, tau, dist / r)
                z = w + dz if tau > 0 else w - dz
                if tau > 0:
                    last = -int(floor(-z)) - 1
                    touched = last - int(floor(w))
                else:
                    last = int(floor(z))
                    touched = -int(floor(-w)) - 1 - last
                if last % 2 == 0:
                    w = z - last * n_
                else:
                    w, tau = (last + 1) * n_ - z, -tau
                bounces += touched
            u = target
            if dist and (w == 0 or w == n_):
                if (u, 0 if w == 0 else 1) in verts[i]:
                    return finish("corner")
                bounces += 1
                tau = -tau
            if sigma > 0:
                if i == k - 1 and chain.exit == "end":
                    return finish("exit")
                corridor = False
                continue
            if i == 0:
                return finish("returned")
            back = lengths[i - 1]          # _back
            if turns[i - 1] == "left":
                i, u, w, sigma, tau = i - 1, back - w, n_, -tau, -1
            else:
                i, u, w, sigma, tau = i - 1, w + back - n_, zero, tau, 1
            corridor = False
        else:
            event = None                   # junction.traverse
            while event is None:
                along = length - u if sigma > 0 else u - c
                w_target = n_ if tau > 0 else zero
                across = div((w_target - w if tau > 0 else w) * rp, rq)
                if across < along:
                    u = u + across if sigma > 0 else u - across
                    w = w_target
                    if (w_target != 0) == (open_sides[i] != 0):
                        event = "side"
                        break
                    bounces += 1
                    tau = -tau
                    continue
                u_end = length if sigma > 0 else c
                if along < across:
                    step = div(along * rq, rp)
                    w = w + step if tau > 0 else w - step
                    u = u_end
                    if sigma < 0:
                        event = "back"
                        break
                    bounces += 1
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    continue
                u, w = u_end, w_target
                if (u, 1 if w_target else 0) in verts[i]:
                    return finish("corner")
                bounces += 1
                if sigma > 0:
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    event = "side"
                else:
                    tau = -tau
                    event = "back"
            if event == "back":
                corridor = True
                continue
            if i == k - 1:
                return finish("exit")
            if turns[i] == "left":         # _forward
                i, u, w, sigma, tau = i + 1, zero, length - u, tau, -sigma
            else:
                i, u, w, sigma, tau = i + 1, zero, u - (length - n_), -tau, sigma
            corridor = True
        crossings += 1
        step_ = (i + 1, "forward" if sigma > 0 else "backward")
        if itinerary[-1] != step_:
            itinerary.append(step_)


def _inlined_mpq(chain: Chain, y0: mpq, slope: mpq, heading: str) -> tuple[Any, ...]:
    return run_scaled(chain, y0, slope, heading, scaled=False)


def _engine(chain: Chain, y0: mpq, slope: mpq, heading: str) -> tuple[Any, ...]:
    d = run(chain, EntranceStart(y0, slope, heading), accelerate=False)
    return d.outcome.value, d.bounces, d.at, d.crossings, tuple(d.itinerary)


def _rows() -> list[dict[str, object]]:
    rows = []
    cases = [("staircase(200, 2..40)", staircase(200, low=2, high=40, seed=11)),
             ("staircase(100, 2..6)", staircase(100, low=2, high=6, seed=3))]
    for name, chain in cases:
        for slope in (mpq(7, 5), mpq(3, 7), mpq(2, 9)):
            starts = [(mpq(j, 13), h) for j in range(1, 13) for h in ("up", "down")]
            for y0, h in starts:
                assert run_scaled(chain, y0, slope, h) == _engine(chain, y0, slope, h)
                assert _inlined_mpq(chain, y0, slope, h) == _engine(chain, y0, slope, h)
            times: dict[str, list[float]] = {"mpq": [], "inlined mpq": [], "scaled int": []}
            crossings = sum(_engine(chain, y0, slope, h)[3] for y0, h in starts)
            for _ in range(ROUNDS):
                for label, fn in (("mpq", _engine), ("inlined mpq", _inlined_mpq),
                                  ("scaled int", run_scaled)):
                    t0 = _clock()
                    for y0, h in starts:
                        fn(chain, y0, slope, h)
                    times[label].append(1e6 * (_clock() - t0) / max(1, crossings))
            m, s = statistics.median(times["mpq"]), statistics.median(times["scaled int"])
            inl = statistics.median(times["inlined mpq"])
            rows.append({"chain": name, "slope": str(slope), "crossings": crossings,
                         "engine_mpq_us": m, "inlined_mpq_us": inl, "scaled_int_us": s,
                         "int_to_inlined_mpq": s / inl, "int_to_engine": s / m})
    return rows


def main() -> None:
    report("rational_scaled_ints", _rows())


if __name__ == "__main__":
    main()
