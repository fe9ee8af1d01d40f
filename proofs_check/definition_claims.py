"""The paper's definitions, checked for what they implicitly assert under SPEC.md.

A definition asserts nothing by itself, but each one here carries a claim about SPEC's model:
that bounces are specular and corners stop the robot (``def:symmetric_bounce``), that the
single pipe has the stated walls, opening and corners (the End Block setting), that
``eps_B`` and ``eps_T`` are the distances they are said to be, that chains have the stated
shape, that ``T_i`` maps [0,1] into [0,1] and is the entry position, that a single pass is
what it says, that a miss returns through ``J_{i-1}``, that ``(i, y, d)`` is a state.

The second route throughout is geometry read off the engine's trace: the bounce points, the
start and the final point give the whole polygonal path, exactly, and :func:`crossings`
finds where it crosses each junction window, in which direction and with which heading.
``sec:circular/theorem`` lies outside SPEC's model; only its exact sub-claims are checked.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import z3
from gmpy2 import mpq

from proofs_check.rect_claims import chain_class
from proofs_check.registry import Found, checks
from proofs_check.replay import pipe_spec, replay
from proofs_check.verdicts import Check, Reading, Repair, Verdict
from solver.decide import decide
from solver.engine import Outcome
from solver.errors import InvalidInput
from solver.geometry import Chain, side_of
from solver.numbers.exact import to_text
from solver.partition import partition
from solver.smt.check import Limits, smtlib, solve

__all__ = ["Crossing", "crossings", "path"]

LIMITS = Limits(timeout_ms=10_000, rlimit=20_000_000)
TRACE = 20_000
Point = tuple[mpq, mpq]


def _floor(x: mpq) -> int:
    return int(math.floor(x))  # noqa: RUF046 - gmpy2 floors to mpz, not int


def _t(x: Any) -> str:
    return to_text(mpq(x))


def _pt(p: Point) -> list[str]:
    return [_t(p[0]), _t(p[1])]


def _size(q: mpq) -> int:
    return max(abs(int(mpq(q).numerator)), int(mpq(q).denominator))


def _rats(limit: int) -> list[mpq]:
    qs = {mpq(p, q) for p in range(1, limit + 1) for q in range(1, limit + 1)}
    return sorted(qs, key=lambda q: (_size(q), q))


def _spec_of(chain: Chain, y0: mpq, slope: mpq, heading: str = "up") -> dict[str, Any]:
    return pipe_spec(list(chain.lengths), list(chain.turns), chain.exit, y0, slope, heading)


def _z3(name: str, solver: z3.Solver, logic: str, meaning: str) -> dict[str, Any]:
    text = smtlib(solver, logic, LIMITS)
    ans = solve(solver, LIMITS)
    return {"query": name, "meaning": meaning, "status": ans.status,
            "solver": ans.info(LIMITS), "smtlib": text}


def _proved_if_unsat(queries: list[dict[str, Any]], method: str, reason: str,
                     extra: dict[str, Any] | None = None, *, agree: bool = True) -> Check:
    statuses = {q["status"] for q in queries}
    ev = {"z3": queries, **(extra or {})}
    if statuses == {"unsat"} and agree:
        return Check(Verdict.PROVED, method, reason, None, ev)
    why = ", ".join(f"{q['query']}: {q['status']}" for q in queries)
    return Check(Verdict.UNKNOWN, method, f"not proved ({why}; second route agrees: {agree})",
                 None, ev)


# -- the path and its junction crossings ---------------------------------------------------

@dataclass(frozen=True)
class Run:
    """One decided entrance start with its whole polygonal path (start, bounces, end)."""

    chain: Chain
    spec: dict[str, Any]
    outcome: str
    bounces: int
    points: tuple[Point, ...]
    itinerary: tuple[tuple[int, str], ...] = ()
    crossings: int = 0


def path(chain: Chain, y0: mpq, slope: mpq, heading: str = "up") -> Run | None:
    """The run's path, or None when the trace was capped (never silently truncated)."""
    spec = _spec_of(chain, y0, slope, heading)
    d = decide(spec, trace=TRACE)
    trace = d.trace or ()
    if len(trace) != d.bounces or d.at is None:
        return None
    pts = ((mpq(0), mpq(y0)), *((mpq(x), mpq(y)) for x, y in trace),
           (mpq(d.at[0]), mpq(d.at[1])))
    return Run(chain, spec, d.outcome.value, d.bounces, pts, d.itinerary, d.crossings)


@dataclass(frozen=True)
class Crossing:
    """A crossing of junction J_i's window: ``y`` and the heading are in R_{i+1}'s frame."""

    junction: int      # 1-based i
    y: mpq             # transverse position along the window (R_{i+1}'s w)
    forward: bool      # into R_{i+1}
    heading: int       # +1 toward R_{i+1}'s w = 1, -1 toward w = 0
    leg: int           # index of the path leg (points[leg] -> points[leg + 1])


def _windows(chain: Chain) -> list[tuple[Point, Point]]:
    out = []
    for i in range(chain.k - 1):
        f, length, side = chain.frames[i], chain.lengths[i], side_of(chain.turns[i])
        out.append((f.to_global(length - 1, side), f.to_global(length, side)))
    return out  # type: ignore[return-value]


def crossings(run: Run) -> list[Crossing]:
    """Every crossing of a junction window's interior by the path, in order."""
    chain, out = run.chain, []
    wins = _windows(chain)
    for leg, (p, q) in enumerate(itertools.pairwise(run.points)):
        hits = []
        for i, (a, b) in enumerate(wins):
            axis = 1 if a[1] == b[1] else 0          # the coordinate constant on the window
            c = a[axis]
            other = 1 - axis
            lo, hi = sorted((a[other], b[other]))
            before, after = p[axis] - c, q[axis] - c
            if before * after < 0:
                t = (c - p[axis]) / (q[axis] - p[axis])
                z = p[other] + t * (q[other] - p[other])
                if not lo < z < hi:
                    continue
            elif before == 0 and after != 0 and lo <= p[other] <= hi:
                # a bounce exactly at the window's end (the far wall meets R_{i+1}'s wall):
                # the leg that leaves it crosses the window there
                t, z = mpq(0), p[other]
            else:
                continue
            point = (z, c) if axis == 1 else (c, z)
            g = chain.frames[i + 1]
            _, w = g.to_local(*point)
            v = (q[0] - p[0], q[1] - p[1])
            into = v[0] * g.e_u[0] + v[1] * g.e_u[1] > 0
            heading = 1 if v[0] * g.e_w[0] + v[1] * g.e_w[1] > 0 else -1
            hits.append((t, Crossing(i + 1, mpq(w), into, heading, leg)))
        out += [h for _, h in sorted(hits, key=lambda h: h[0])]
    return out


def _chains(lengths: list[mpq], ks: tuple[int, ...], exits: tuple[str, ...] = ("end",)
            ) -> list[Chain]:
    """The valid chains with ``k in ks``, smallest first."""
    out = list(chain_class(lengths, 0, ks=ks, exits=exits))
    out.sort(key=lambda c: (c.k, sum(_size(x) for x in c.lengths), c.lengths, c.turns))
    return out


GRID_Y0 = [mpq(j, 12) for j in range(1, 12)]


# -- def:symmetric_bounce -----------------------------------------------------------------

def _edges(chain: Chain) -> list[tuple[Point, Point]]:
    ring = list(chain.polygon)
    return list(zip(ring, ring[1:] + ring[:1], strict=True))


def _on(p: Point, a: Point, b: Point) -> bool:
    """``p`` strictly inside the axis-parallel segment ab."""
    if a[0] == b[0] == p[0]:
        return min(a[1], b[1]) < p[1] < max(a[1], b[1])
    if a[1] == b[1] == p[1]:
        return min(a[0], b[0]) < p[0] < max(a[0], b[0])
    return False


def _bounce_ok(run: Run) -> str | None:
    """Why a bounce of ``run`` is not a symmetric bounce off a wall, or None."""
    chain = run.chain
    vertices = set(chain.polygon)
    openings = {tuple(sorted(o)) for o in chain.openings}
    walls = [e for e in _edges(chain) if tuple(sorted(e)) not in openings]
    for j in range(1, len(run.points) - 1):
        a, p, b = run.points[j - 1], run.points[j], run.points[j + 1]
        if p in vertices:
            return f"bounce {j} at the vertex {_pt(p)}"
        on = [e for e in walls if _on(p, *e)]
        if len(on) != 1:
            return f"bounce {j} at {_pt(p)} lies on {len(on)} walls"
        (e0, e1), = on
        d1, d2 = (p[0] - a[0], p[1] - a[1]), (b[0] - p[0], b[1] - p[1])
        normal = 1 if e0[1] == e1[1] else 0            # horizontal wall: the y-component
        tangent = 1 - normal
        # specular: the normal component flips, the tangential keeps its sign, and the
        # angles with the normal agree (|d_t / d_n| equal)
        if not (d1[normal] * d2[normal] < 0 and d1[tangent] * d2[tangent] > 0
                and d1[tangent] * d2[normal] == -d2[tangent] * d1[normal]):
            return f"bounce {j} at {_pt(p)}: in {_pt(d1)}, out {_pt(d2)}"
    if run.outcome == "corner" and run.points[-1] not in vertices:
        return f"corner outcome at {_pt(run.points[-1])}, not a vertex"
    return None


def _corner_alternatives() -> dict[str, Any] | None:
    """The smallest single pipe whose robot reaches (l0, 0), the exit's left end point."""
    for length, s in sorted(((L, s) for L in (mpq(2), mpq(5, 2), mpq(3)) for s in _rats(3)),
                            key=lambda c: (_size(c[0]) + _size(c[1]), c)):
        chain = Chain.build([length], [], "right")
        l0 = length - 1
        for pt in partition(chain, s).points:
            d = pt.decision
            if d.outcome is Outcome.CORNER and d.at == (l0, 0):
                y0 = mpq(pt.y0)
                got = replay(pipe_spec([length], [], "right", y0, s), expect={"corner"})
                run = path(chain, y0, s)
                if run is None or l0 == 0:
                    continue
                # reflected off the bottom wall at (l0, 0): the robot would head up, with
                # the same horizontal direction; start it a little way along that ray
                vx = s if run.points[-1][0] > run.points[-2][0] else -s
                t = min(mpq(1, 2), l0 / (2 * s), 1 / (2 * s))
                bounce = replay({"chain": chain.as_json(),
                                 "start": {"point": _pt((l0 + vx * t, t)),
                                           "velocity": [_t(vx), "1"]}})
                return {**got, "vertex": _pt((l0, 0)),
                        "alternatives": {
                            "SPEC: (l0,0) is a corner": got["outcome"],
                            "(l0,0) a point of the bottom wall: bounce, then":
                                bounce["outcome"],
                            "bounce_continuation": {k: bounce[k] for k in
                                                    ("spec", "outcome", "bounces", "at")},
                            "(l0,0) part of the exit window": "exit"},
                        "why": "the paper never says which points are corners; here the "
                               "three choices give three different fates"}
    return None


@checks("def:symmetric_bounce")
def symmetric_bounce() -> Found:
    chains = _chains([mpq(2), mpq(5, 2), mpq(3)], (1, 2), ("end", "left", "right"))
    n, bounces, bad = 0, 0, None
    for chain in chains:
        for s in (mpq(1, 2), mpq(1), mpq(3, 2), mpq(5, 2)):
            for y0 in (mpq(1, 3), mpq(1, 2)):
                run = path(chain, y0, s)
                if run is None:
                    continue
                n += 1
                bounces += run.bounces
                why = _bounce_ok(run)
                if why is not None and bad is None:
                    bad = {"spec": run.spec, "outcome": run.outcome, "bounces": run.bounces,
                           "at": _pt(run.points[-1]), "why": why}
    cls = (f"{len(chains)} chains (k <= 2, lengths 2, 5/2, 3, all turns and exits) x slopes "
           f"1/2, 1, 3/2, 5/2 x y0 1/3, 1/2: {n} runs, {bounces} bounces")
    method = "engine-exhaustive: every bounce of the engine's traces"
    main = (Check(Verdict.PROVED, method, f"proved over the class {cls}: every bounce is at a "
                  "non-vertex wall point, flips the normal component only, with equal angles "
                  "to the normal; every corner outcome is at a polygon vertex", None,
                  {"runs": n, "bounces": bounces}) if bad is None else
            Check(Verdict.REFUTED, method, "a bounce is not symmetric", bad, {"runs": n}))
    alt = _corner_alternatives()
    reading = (Check(Verdict.REFUTED, "engine-search: partition corner points",
                     "the paper's corner rule does not determine this trajectory", alt)
               if alt else Check(Verdict.UNKNOWN, "engine-search",
                                 "no trajectory reaching (l0, 0) found"))
    return Found(main, None, (
        Reading("paper's robot model: 'if it hits a corner, it stops', corners unlisted, "
                "determines every trajectory", reading),))


# -- sec:terminology/definition-endblock ----------------------------------------------------

EB_L = [mpq(1), mpq(3, 2), mpq(2), mpq(5, 2), mpq(7, 3), mpq(5), mpq(11, 2)]


@checks("sec:terminology/definition-endblock")
def endblock_setting() -> Found:
    wrong: list[dict[str, Any]] = []
    for length in EB_L:
        chain = Chain.build([length], [], "right")
        l0 = length - 1
        want = {(mpq(0), mpq(0)), (mpq(0), mpq(1)), (l0, mpq(0)), (length, mpq(0)),
                (length, mpq(1))}
        got = set(chain.polygon)
        entrance, exit_ = chain.openings
        if got != want or (l0 > 0 and (l0, mpq(1)) in got):
            wrong.append({"L": _t(length), "vertices": sorted(map(_pt, got))})
        if sorted(entrance) != [(0, 0), (0, 1)] or sorted(exit_) != [(l0, 0), (length, 0)]:
            wrong.append({"L": _t(length), "openings": [list(map(_pt, o)) for o in
                                                         (entrance, exit_)]})
    # between consecutive bounces on opposite walls the robot travels s horizontally
    runs = steps = 0
    for length in EB_L:
        chain = Chain.build([length], [], "right")
        for s in _rats(3):
            for y0 in (mpq(1, 3), mpq(1, 2)):
                run = path(chain, y0, s)
                if run is None:
                    continue
                runs += 1
                pts = run.points[1:-1]
                for p, q in itertools.pairwise(pts):
                    if {p[1], q[1]} == {0, 1}:
                        steps += 1
                        if abs(q[0] - p[0]) != s:
                            wrong.append({"spec": run.spec, "bounces": [_pt(p), _pt(q)]})
    method = "engine-exhaustive: solver geometry and traces"
    cls = (f"L in {[_t(x) for x in EB_L]}: vertices exactly (0,0), (0,1), (l0,0), (L,0), "
           "(L,1) ((l0,1) is not one), entrance x = 0, exit window (l0,L) x {0}; "
           f"{runs} runs, {steps} opposite-wall steps of horizontal length s")
    main = (Check(Verdict.PROVED, method, f"proved over the class: {cls}", None,
                  {"runs": runs, "steps": steps}) if not wrong else
            Check(Verdict.REFUTED, method, "the solver's single pipe differs", wrong[0]))
    rejected = []
    for y0 in ("0", "1"):
        try:
            decide(pipe_spec([mpq(5)], [], "right", mpq(y0), mpq(1)))
        except InvalidInput as exc:
            rejected.append({"y0": y0, "error": str(exc)})
    literal = (Check(Verdict.REFUTED, "definition: start range",
                     "the paper's y0 in [0,1] includes the entrance corners (0,0) and (0,1), "
                     "where the robot starts on a corner; SPEC's model has no such start",
                     {"starts": rejected, "why": "y0 = 0 and y0 = 1 are polygon vertices"})
               if len(rejected) == 2 else
               Check(Verdict.UNKNOWN, "definition", "the engine accepted y0 on a corner"))
    return Found(main, None, (
        Reading("paper literal: y0 in the closed [0,1], L >= 2", literal),))


# -- eps_B and eps_T ------------------------------------------------------------------------

def _rem(a: mpq, b: mpq) -> mpq:
    return a - b * _floor(a / b)


def _last_before(run: Run, l0: mpq, wall: int) -> mpq | None:
    """The x of the last real contact with ``y = wall`` at x <= l0: a bounce, or the corner
    (l0, 0) where the run ends (the path runs east until it passes x = l0)."""
    last = None
    for x, y in run.points[1:]:
        if x > l0:
            break
        if y == wall:
            last = x
    return last


def _entry_at_l0(run: Run, l0: mpq) -> tuple[mpq, int] | None:
    """Height and vertical direction where the path first reaches x = l0."""
    for p, q in itertools.pairwise(run.points):
        if p[0] < l0 <= q[0]:
            t = (l0 - p[0]) / (q[0] - p[0])
            return p[1] + t * (q[1] - p[1]), 1 if q[1] > p[1] else -1
    return None


def _eps_grid() -> Iterator[tuple[Run, mpq, mpq, mpq]]:
    for length in (mpq(2), mpq(5, 2), mpq(3), mpq(7, 2), mpq(5), mpq(11, 2)):
        chain = Chain.build([length], [], "right")
        for s in (*_rats(4), mpq(5), mpq(9, 2)):
            for y0 in (mpq(1, 4), mpq(1, 3), mpq(1, 2), mpq(3, 4)):
                run = path(chain, y0, s)
                if run is not None:
                    yield run, length - 1, y0, s


def _rem_query(name: str, start: Any, meaning: str) -> dict[str, Any]:
    """Z3: the last unfolded contact ``x_N = start + 2sN <= l0`` is ``l0 - Rem(l0 - start, 2s)``."""
    s, y0, l0 = z3.Reals("s y0 l0")
    n, k = z3.Ints("N k")
    x0 = start(s, y0)
    sol = z3.Solver()
    sol.add(s > 0, y0 > 0, y0 < 1, l0 >= 0,
            x0 + 2 * s * n <= l0, l0 < x0 + 2 * s * (n + 1),
            2 * s * k <= l0 - x0, l0 - x0 < 2 * s * (k + 1),
            l0 - (x0 + 2 * s * n) != (l0 - x0) - 2 * s * k)
    return _z3(name, sol, "QF_NIRA", meaning)


def _eps_b_queries() -> list[dict[str, Any]]:
    out = [_rem_query("eps_B distance", lambda s, y0: -y0 * s,
                      "the last (possibly virtual, x = -y0 s) bottom contact x_N <= l0 of the "
                      "unfolded ray satisfies l0 - x_N = Rem(l0 + y0 s, 2s)")]
    s, y0, l0, e, h = z3.Reals("s y0 l0 e h")
    k = z3.Int("k")
    sol = z3.Solver()
    # the unfolded height at x = l0 is h = y0 + l0/s = 2k + e/s
    sol.add(s > 0, y0 > 0, y0 < 1, l0 >= 0, e == l0 + y0 * s - 2 * s * k, e >= 0, e < 2 * s,
            h * s == l0 + y0 * s,
            z3.Not(z3.And((h - 2 * k) * s == e,
                          z3.Implies(e < s, (h - 2 * k) < 1),
                          z3.Implies(e >= s, (h - 2 * k) >= 1))))
    out.append(_z3("eps_B entry", sol, "QF_NIRA",
                   "at x = l0 the unfolded height is 2k + eps_B/s: ascending at eps_B/s when "
                   "eps_B < s (bottom entry), descending at 1 - (eps_B - s)/s otherwise"))
    return out


@checks("sec:terminology/definition-epsB")
def eps_b() -> Found:
    queries = _eps_b_queries()
    runs, wrong, no_real, late_corner = 0, [], None, None
    for run, l0, y0, s in _eps_grid():
        runs += 1
        e = _rem(l0 + y0 * s, 2 * s)
        last = _last_before(run, l0, 0)
        dist = l0 - (last if last is not None else -y0 * s)
        entry = _entry_at_l0(run, l0)
        corner = run.outcome == "corner" and run.points[-1] == (l0, 0)
        on_arrival = corner and all(x < l0 for x, _ in run.points[:-1])
        ok = dist == e and (e == 0) == on_arrival
        if corner and e != 0 and late_corner is None:
            late_corner = {"spec": run.spec, "outcome": run.outcome, "bounces": run.bounces,
                           "at": _pt(run.points[-1]), "eps_B": _t(e),
                           "why": "the robot stops at (l0,0) on its way back out of the End "
                                  "Block although eps_B is not 0"}
        if entry is not None and e != 0:
            want = (e / s, 1) if e < s else (1 - (e - s) / s, -1)
            # eps_B = s: the robot meets x = l0 in a top bounce at (l0, 1)
            ok = ok and (entry == want if e != s else entry[0] == 1)
        if not ok:
            wrong.append({"spec": run.spec, "eps_B": _t(e), "distance": _t(dist)})
        if last is None and no_real is None and e != 0:
            no_real = {"spec": run.spec, "outcome": run.outcome, "bounces": run.bounces,
                       "at": _pt(run.points[-1]), "eps_B": _t(e),
                       "why": f"no bottom bounce precedes x = l0 = {_t(l0)}; eps_B = l0 + y0 s "
                              "is the distance to the virtual contact (-y0 s, 0)"}
    second = {"runs": runs, "wrong": wrong[:3]}
    main = _proved_if_unsat(
        queries, "endblock-z3: QF_NIRA with integer fold counts",
        "Z3: eps_B = Rem(y0 s + l0, 2s) is the distance from the last (possibly virtual) bottom "
        f"contact to x = l0, and fixes the entry side and height; the engine's traces of {runs} "
        "single pipes agree (eps_B = 0 exactly when the robot stops at (l0,0) on arriving "
        "there)",
        {"second_route": second}, agree=not wrong)
    literal = (Check(Verdict.REFUTED, "engine-search: traces",
                     "the literal 'last bounce on the bottom wall' need not exist", no_real)
               if no_real else Check(Verdict.UNKNOWN, "engine-search",
                                     "every run had a real bottom bounce before l0"))
    late = (Check(Verdict.REFUTED, "engine-search: traces",
                  "(l0,0) is also reached on the way back, with eps_B > 0", late_corner)
            if late_corner else Check(Verdict.UNKNOWN, "engine-search",
                                      f"(l0,0) was only hit with eps_B = 0 in {runs} runs"))
    return Found(main, None, (
        Reading("literal 'last bounce on the bottom wall' (a real bounce)", literal),
        Reading("formalization's 'eps_B = 0 iff the robot hits the corner (l0,0)'", late)))


def _eps_t_queries() -> list[dict[str, Any]]:
    out = [_rem_query("eps_T distance", lambda s, y0: (1 - y0) * s - 2 * s,
                      "the last (possibly virtual, x = -(1+y0)s) top contact x_M <= l0 satisfies "
                      "l0 - x_M = Rem(l0 - (1-y0)s, 2s)")]
    s, y0, l0 = z3.Reals("s y0 l0")
    k, j = z3.Ints("k j")
    e, t = z3.Reals("eps_B eps_T")
    sol = z3.Solver()
    sol.add(s > 0, y0 > 0, y0 < 1, l0 >= 0,
            e == l0 + y0 * s - 2 * s * k, e >= 0, e < 2 * s,
            t == l0 - (1 - y0) * s - 2 * s * j, t >= 0, t < 2 * s,
            z3.Not(z3.And(z3.Implies(e >= s, t == e - s), z3.Implies(e < s, t == e + s))))
    out.append(_z3("eps_T from eps_B", sol, "QF_NIRA",
                   "eps_T = Rem(eps_B - s, 2s): eps_B - s on top entry, eps_B + s otherwise"))
    return out


@checks("sec:terminology/definition-epsT")
def eps_t() -> Found:
    queries = _eps_t_queries()
    runs, wrong = 0, []
    frac_cex = next_cex = None
    for run, l0, y0, s in _eps_grid():
        runs += 1
        a = _rem(l0 - (1 - y0) * s, 2 * s)
        last = _last_before(run, l0, 1)
        dist = l0 - (last if last is not None else (1 - y0) * s - 2 * s)
        if dist != a:
            wrong.append({"spec": run.spec, "eps_T": _t(a), "distance": _t(dist)})
        e = _rem(l0 + y0 * s, 2 * s)
        base = {"spec": run.spec, "outcome": run.outcome, "bounces": run.bounces,
                "at": _pt(run.points[-1])}
        b = a / (2 * s)
        if frac_cex is None and b != dist:
            frac_cex = {**base, "reading_b": _t(b), "distance_to_last_top_contact": _t(dist),
                        "why": "frac((l0 - (1-y0)s)/(2s)) is not the distance to the last top "
                               "contact (it is that distance divided by 2s)"}
        # Case 9 (top entry, no End Block bounce): the exit point is the next bottom contact
        if next_cex is None and e > s and run.outcome == "exit" and run.bounces and \
                run.points[-2][0] <= l0:
            u = run.points[-1][0] - l0
            if u != a:
                next_cex = {**base, "u_next_bottom_contact": _t(u), "Rem_formula": _t(a),
                            "s_minus_eps_T": _t(s - a),
                            "why": "the next (virtual) bottom contact after the top entry is "
                                   "at u = s - eps_T, not at Rem(l0 - (1-y0)s, 2s)"}
    main = _proved_if_unsat(
        queries, "endblock-z3: QF_NIRA with integer fold counts",
        "Z3: with the modulus 2s supplied, eps_T = Rem(l0 - (1-y0)s, 2s) is the distance from "
        "the last (possibly virtual) top contact to x = l0 and equals Rem(eps_B - s, 2s) "
        f"(eps_B - s on top entry); the engine's traces of {runs} single pipes agree",
        {"second_route": {"runs": runs, "wrong": wrong[:3]}}, agree=not wrong)
    rb = (Check(Verdict.REFUTED, "engine-search: traces", "reading (b) is not the distance",
                frac_cex) if frac_cex else
          Check(Verdict.UNKNOWN, "engine-search", f"no mismatch among {runs} runs"))
    rc = (Check(Verdict.REFUTED, "engine-search: Case 9 exit points",
                "the appendix's 'exactly Rem(...)' fails for the next bottom contact", next_cex)
          if next_cex else Check(Verdict.UNKNOWN, "engine-search", "no Case 9 run found"))
    repair = Repair(
        "eps_T := Rem(l0 - (1-y0) tan(alpha), 2 tan(alpha)) (two arguments) is the distance "
        "from the last (possibly virtual) top contact before the End Block to x = l0; it equals "
        "Rem(eps_B - s, 2s), so on top entry eps_T = eps_B - s in [0, s), the robot crosses "
        "x = l0 at height 1 - eps_T/s, and the next bottom contact (the exit point in Case 9) "
        "is at u = s - eps_T", main)
    return Found(main, repair, (
        Reading("(b) one-argument Rem read as the fractional part of (l0-(1-y0)s)/(2s)", rb),
        Reading("(c) appendix: the next virtual bottom bounce after the initial top bounce "
                "is exactly Rem(...)", rc)))


# -- def:chain ------------------------------------------------------------------------------

def _meet(a: tuple[mpq, ...], b: tuple[mpq, ...]) -> tuple[mpq, mpq, mpq, mpq] | None:
    x0, y0, x1, y1 = max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3])
    return (x0, y0, x1, y1) if x0 <= x1 and y0 <= y1 else None


def _chain_shape(chain: Chain) -> str | None:
    """Why ``chain`` is not a linear pipe chain of def:chain (SPEC version), or None."""
    for i in range(chain.k):
        f = chain.frames[i]
        horizontal = f.e_u[1] == 0
        if horizontal != (i % 2 == 0):
            return f"R{i + 1} is {'horizontal' if horizontal else 'vertical'}"
        x0, y0, x1, y1 = chain.box(i)
        dims = sorted((x1 - x0, y1 - y0))
        if dims != sorted((mpq(1), chain.lengths[i])):
            return f"R{i + 1} is {dims} not 1 x L"
    for i in range(chain.k - 1):
        m = _meet(chain.box(i), chain.box(i + 1))
        f, length, side = chain.frames[i], chain.lengths[i], side_of(chain.turns[i])
        ends = sorted((f.to_global(length - 1, side), f.to_global(length, side)))
        if m is None or sorted([(m[0], m[1]), (m[2], m[3])]) != ends:
            return f"R{i + 1} and R{i + 2} do not meet exactly in J{i + 1}'s side"
    for i in range(chain.k):
        for j in range(i + 2, chain.k):
            m = _meet(chain.box(i), chain.box(j))
            if m is not None and not (j == i + 2 and m[0] == m[2] and m[1] == m[3]):
                return f"R{i + 1} and R{j + 1} meet"
    entrance, exit_ = chain.openings
    f, length = chain.frames[-1], chain.lengths[-1]
    if sorted(entrance) != [(0, 0), (0, 1)]:
        return "the entrance is not R1's free end"
    if chain.exit == "end" and sorted(exit_) != sorted((f.to_global(length, 0),
                                                        f.to_global(length, 1))):
        return "the exit is not R_k's free end"
    return None


@checks("def:chain")
def chain_definition() -> Found:
    # frame algebra: each turn rotates e_u by a right angle, so the axes alternate
    axes = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    algebra = []
    for e_u in axes:
        e_w = (-e_u[1], e_u[0])
        for turn in ("left", "right"):
            new = e_w if turn == "left" else (-e_w[0], -e_w[1])
            algebra.append(e_u[0] * new[0] + e_u[1] * new[1] == 0 and new in axes)
    chains = list(chain_class((1, 2, 3), 4))
    bad = next(((c, why) for c in chains if (why := _chain_shape(c)) is not None), None)
    method = "definition: solver geometry, exhaustive"
    ok = all(algebra) and bad is None
    main = Check(Verdict.PROVED if ok else Verdict.REFUTED, method,
                 f"the frame algebra (8 cases: each turn turns e_u by 90 degrees) makes odd "
                 f"segments horizontal and even ones vertical for every k; over the class of "
                 f"{len(chains)} chains (k <= 4, lengths 1..3, all turns and exits): width-1 "
                 "rectangles, R_i and R_{i+1} meeting exactly in the unit side of J_i, others "
                 "disjoint (S-bend point excepted), entrance and end exit at the free ends"
                 if ok else f"not a linear pipe chain: {bad[1] if bad else 'frame algebra'}",
                 None if bad is None else {"chain": bad[0].as_json(), "why": bad[1]},
                 {"chains": len(chains), "frame_cases": len(algebra)})
    two = Chain.build([mpq(2), mpq(2)], ["right"], "end")
    m = _meet(two.box(0), two.box(1))
    overlap = m is not None and m[0] < m[2] and m[1] < m[3]
    shared = Check(Verdict.REFUTED if not overlap else Verdict.PROVED,
                   "definition: solver geometry",
                   "in SPEC J_i belongs to R_i alone; R_i and R_{i+1} share only J_i's unit "
                   "side, not the square" if not overlap else "the segments overlap",
                   {"chain": two.as_json(), "R1": list(map(_t, two.box(0))),
                    "R2": list(map(_t, two.box(1))),
                    "intersection": None if m is None else list(map(_t, m))})
    differ = None
    for length in (mpq(2), mpq(5, 2), mpq(3)):
        for s in _rats(3):
            for y0 in (mpq(1, 2), mpq(1, 3)):
                a = replay(pipe_spec([length], [], "end", y0, s))
                b = replay(pipe_spec([length], [], "right", y0, s))
                if a["outcome"] != b["outcome"]:
                    differ = {**a, "side_window": {k: b[k] for k in ("spec", "outcome",
                                                                      "bounces", "at")},
                              "why": "the same start exits through the free end but not "
                                     "through the side window of the last unit"}
                    break
            if differ:
                break
        if differ:
            break
    exits = (Check(Verdict.REFUTED, "engine-search", "the two exits give different fates",
                   differ) if differ else
             Check(Verdict.UNKNOWN, "engine-search", "no start separates the two exits"))
    return Found(main, None, (
        Reading("paper: J_i 'shared' by R_i and R_{i+1} (overlapping rectangles)", shared),
        Reading("terminal exit at the free end vs a side window: the choice does not matter",
                exits)))


# -- def:transition -------------------------------------------------------------------------

def _tent(v: mpq) -> mpq:
    r = v - 2 * _floor(v / 2)
    return 1 - abs(r - 1)


@dataclass(frozen=True)
class Event:
    run: Run
    index: int               # position in crossings(run)
    cross: Crossing
    after: tuple[Crossing, ...]


def _events(chains: list[Chain], slopes: list[mpq], y0s: list[mpq]) -> Iterator[Event]:
    for chain in chains:
        for s in slopes:
            for y0 in y0s:
                run = path(chain, y0, s)
                if run is None:
                    continue
                cs = crossings(run)
                for j, c in enumerate(cs):
                    yield Event(run, j, c, tuple(cs[j + 1:]))


def _first_forward_j1(chains: list[Chain], slopes: list[mpq]) -> Iterator[tuple[Run, mpq, mpq]]:
    for ev in _events(chains, slopes, GRID_Y0):
        if ev.index == 0 and ev.cross.junction == 1 and ev.cross.forward:
            yield ev.run, ev.cross.y, mpq(ev.run.spec["start"]["slope"])


def _heading_pair(chains: list[Chain], slopes: list[mpq], future: Any
                  ) -> dict[str, Any] | None:
    """Two runs crossing the same window point in the same direction with opposite headings
    whose futures (``future(event)``, not None) differ."""
    for chain in chains:
        for s in slopes:
            seen: dict[tuple[int, mpq, bool], dict[int, Event]] = {}
            for ev in _events([chain], [s], GRID_Y0):
                key = (ev.cross.junction, ev.cross.y, ev.cross.forward)
                if future(ev) is None:
                    continue
                other = seen.setdefault(key, {})
                twin = other.get(-ev.cross.heading)
                if twin is not None and future(twin) != future(ev):
                    first, second = twin, ev
                    a = replay(first.run.spec, expect={first.run.outcome})
                    b = replay(second.run.spec, expect={second.run.outcome})
                    return {**{k: a[k] for k in ("spec", "outcome", "bounces", "at")},
                            "partner": {k: b[k] for k in ("spec", "outcome", "bounces", "at")},
                            "junction": key[0], "y": _t(key[1]),
                            "direction": "+" if key[2] else "-",
                            "headings": [first.cross.heading, second.cross.heading],
                            "futures": [str(future(first)), str(future(second))]}
                other.setdefault(ev.cross.heading, ev)
    return None


TWO_CHAINS = _chains([mpq(2), mpq(3), mpq(5, 2)], (2,))
THREE_CHAINS = _chains([mpq(2), mpq(3)], (3,))
PAIR_SLOPES = [mpq(1, 2), mpq(2), mpq(3, 2), mpq(2, 3), mpq(3), mpq(5, 2)]


@checks("def:transition")
def transition() -> Found:
    y, dd, r = z3.Reals("y D r")
    q = z3.Int("q")
    tt = 1 - z3.If(r - 1 >= 0, r - 1, 1 - r)
    sol = z3.Solver()
    sol.add(y >= 0, y <= 1, dd >= 0, r >= 0, r < 2, y + dd == 2 * q + r,
            z3.Or(tt < 0, tt > 1))
    into = _z3("T maps into [0,1]", sol, "QF_LIRA",
               "T(y) = 1 - |((y + D) mod 2) - 1| lies in [0,1] for every y in [0,1], D >= 0")
    main = _proved_if_unsat([into], "definition: Z3 QF_LIRA",
                            "Z3: T_i maps [0,1] into [0,1] (for any displacement L_i tan(alpha_i))")
    formulas = {
        "literal: displacement L_i tan(alpha_i)": lambda L, s: L * s,
        "cot: displacement L_i / tan(alpha_i)": lambda L, s: L / s,
        "cot, junction excluded: (L_i - 1) / tan(alpha_i)": lambda L, s: (L - 1) / s,
    }
    readings = []
    for name, disp in formulas.items():
        cex, n = None, 0
        for run, y2, s in _first_forward_j1(TWO_CHAINS[:6], PAIR_SLOPES):
            n += 1
            y0 = mpq(run.spec["start"]["y0"])
            got = _tent(y0 + disp(run.chain.lengths[0], s))
            if got != y2:
                cex = {"spec": run.spec, "outcome": run.outcome, "bounces": run.bounces,
                       "at": _pt(run.points[-1]), "T_1(y0)": _t(got),
                       "entry_into_R2": _t(y2),
                       "why": "T_1(y0) is not the transverse position where the robot "
                              "enters R2 (read off the engine's path)"}
                break
        readings.append(Reading(f"{name} = the entry position into R_(i+1)",
                                Check(Verdict.REFUTED, "engine-search: junction crossings",
                                      "T_1(y0) differs from the entry position", cex)
                                if cex else Check(Verdict.UNKNOWN, "engine-search",
                                                  f"T agreed on all {n} crossings")))

    def next_entry(ev: Event) -> Any:
        if not ev.cross.forward or not ev.after:
            return None
        nxt = ev.after[0]
        return nxt.y if nxt.forward and nxt.junction == ev.cross.junction + 1 else None

    pair = _heading_pair(THREE_CHAINS, PAIR_SLOPES, next_entry)
    readings.append(Reading(
        "the entry position into R_(i+2) is a function of y_(i+1) alone (T_i : [0,1] -> [0,1])",
        Check(Verdict.REFUTED, "engine-search: junction crossings",
              "the same entry position into R2 with opposite headings leads to different entry "
              "positions into R3", pair) if pair else
        Check(Verdict.UNKNOWN, "engine-search", "no such pair found")))
    return Found(main, None, tuple(readings))


# -- def:single_pass ------------------------------------------------------------------------

@checks("def:single_pass")
def single_pass() -> Found:
    chains = _chains([mpq(2), mpq(3)], (1, 2, 3), ("end", "right"))
    n = both = back = 0
    bad = None
    for chain in chains:
        for s in (mpq(1, 2), mpq(1), mpq(3, 2), mpq(5, 2)):
            for y0 in (mpq(1, 4), mpq(1, 2), mpq(3, 4)):
                run = path(chain, y0, s)
                if run is None:
                    continue
                n += 1
                cs = crossings(run)
                k = chain.k
                geometric = run.outcome == "exit" and [(c.junction, c.forward) for c in cs] \
                    == [(i, True) for i in range(1, k)]
                segments = [seg for seg, _ in run.itinerary]
                visited = [seg for j, seg in enumerate(segments)
                           if j == 0 or seg != segments[j - 1]]
                itinerary = run.outcome == "exit" and visited == list(range(1, k + 1))
                counted = run.outcome == "exit" and run.crossings == k - 1
                if len({geometric, itinerary, counted}) != 1 and bad is None:
                    bad = {"spec": run.spec, "outcome": run.outcome, "bounces": run.bounces,
                           "at": _pt(run.points[-1]), "geometric": geometric,
                           "itinerary": itinerary, "crossings": counted}
                both += geometric
                back += run.outcome == "exit" and not geometric
    method = "engine-exhaustive: path geometry vs itinerary vs crossing count"
    main = (Check(Verdict.PROVED, method,
                  f"proved over the class {len(chains)} chains (k <= 3, lengths 2, 3, exits end "
                  f"and right) x 4 slopes x 3 heights ({n} runs): 'crosses J_1, ..., J_(k-1) "
                  "forward once each, in order, and exits' (path geometry) <=> the itinerary "
                  "visits R_1, ..., R_k in order, none twice (turning back inside R_i's last "
                  "unit is not a re-entry) <=> k-1 crossings and exit; both kinds occur "
                  f"({both} single-pass exits, {back} exits after backtracking)", None,
                  {"runs": n, "single_pass": both, "backtracking_exits": back})
            if bad is None and both and back else
            Check(Verdict.REFUTED if bad else Verdict.UNKNOWN, method,
                  "the formulations disagree" if bad else "one kind of run never occurs", bad))
    return Found(main)


# -- def:return and def:global_state ----------------------------------------------------------

def _entrance_corner() -> tuple[dict[str, Any] | None, int]:
    """A single pipe whose robot misses the End Block and stops at an entrance corner."""
    tried = 0
    for length, s in sorted(((L, s) for L in (mpq(2), mpq(5, 2), mpq(3), mpq(7, 2))
                             for s in _rats(5)), key=lambda c: (_size(c[0]) + _size(c[1]), c)):
        tried += 1
        part = partition(Chain.build([length], [], "right"), s)
        for pt in part.points:
            d = pt.decision
            if d.outcome is Outcome.CORNER and d.at is not None and d.at[0] == 0:
                got = replay(pipe_spec([length], [], "right", mpq(pt.y0), s), expect={"corner"})
                if [1, "backward"] not in got["itinerary"]:
                    continue
                return {**got, "why": "the robot missed the End Block and came back, but "
                                      "stops at the entrance corner instead of returning "
                                      "through J_0 (the entrance)"}, tried
    return None, tried


def _return_pair() -> dict[str, Any] | None:
    """A segment with its End Block (a single pipe, as R_k of a chain seen from J_(k-1))
    entered at the same y with either heading: both return, at different heights."""
    for length, s in sorted(((L, s) for L in (mpq(2), mpq(5, 2), mpq(3)) for s in _rats(3)),
                            key=lambda c: (_size(c[0]) + _size(c[1]), c)):
        for y0 in GRID_Y0:
            up, down = (replay(pipe_spec([length], [], "right", y0, s, h)) for h in ("up", "down"))
            if up["outcome"] == down["outcome"] == "returned" and up["at"] != down["at"]:
                return {**{k: up[k] for k in ("spec", "outcome", "bounces", "at")},
                        "partner": {k: down[k] for k in ("spec", "outcome", "bounces", "at")},
                        "y_in": _t(y0), "y_ret": [up["at"][1], down["at"][1]],
                        "why": "R_i entered at the same y_i returns at two different heights, "
                               "so Tbar_i is not a function of y_i alone (the heading matters)"}
    return None


def _replays_from_state(chains: list[Chain], limit: int = 60
                        ) -> tuple[int, dict[str, Any] | None]:
    """Rebuild the robot from (i, y, d, h) and the slope alone and run it again.

    At a window crossing the quadruple fixes the point (y along J_i's window) and the
    velocity (|vx| = s, |vy| = 1 everywhere; d and h give its signs along and across
    R_(i+1)).  A free start just past the crossing with that velocity must reproduce the
    rest of the entrance run exactly: the same bounce points and the same end.
    """
    n = 0
    for ev in _events(chains, PAIR_SLOPES[:3], GRID_Y0[::2]):
        if n >= limit:
            break
        run, c = ev.run, ev.cross
        chain = run.chain
        s = mpq(run.spec["start"]["slope"])
        g = chain.frames[c.junction]
        along, across = (1 if c.forward else -1), c.heading
        v = tuple(along * g.e_u[j] + across * g.e_w[j] for j in range(2))
        v = (v[0] * s, v[1] * 1)
        point = g.to_global(0, c.y)
        nxt = run.points[c.leg + 1]
        start = ((point[0] + nxt[0]) / 2, (point[1] + nxt[1]) / 2)
        spec = {"chain": chain.as_json(), "start": {"point": _pt(start), "velocity": _pt(v)}}
        d = decide(spec, trace=TRACE)
        rest = run.points[c.leg + 1:]
        got = (*((mpq(x), mpq(y)) for x, y in d.trace or ()), tuple(map(mpq, d.at or ())))
        n += 1
        if d.outcome.value != run.outcome or got != rest:
            return n, {"spec": run.spec, "outcome": run.outcome, "state": [
                c.junction, _t(c.y), "+" if c.forward else "-", c.heading],
                "rebuilt": spec, "rebuilt_outcome": d.outcome.value}
    return n, None


@checks("def:return")
def return_map() -> Found:
    corner, tried = _entrance_corner()
    method = "engine-search: exact partition of single pipes"
    main = (Check(Verdict.REFUTED, method, "after a miss the robot can stop at a corner instead "
                  "of returning through J_(i-1)", corner, {"tried": tried}) if corner else
            Check(Verdict.UNKNOWN, method, f"every miss returned in {tried} pipes"))
    pair = _return_pair()
    alone = (Check(Verdict.REFUTED, "engine-search: single pipes, both headings",
                   "the same entry position with opposite headings returns at different "
                   "positions", pair) if pair else
             Check(Verdict.UNKNOWN, "engine-search", "no such pair found"))
    # repair: corner stops happen only at isolated heights (partition points)
    n, intervals = 0, []
    for length in (mpq(2), mpq(5, 2), mpq(3), mpq(7, 2), mpq(5)):
        for s in _rats(4):
            for heading in ("up", "down"):
                n += 1
                part = partition(Chain.build([length], [], "right"), s, heading)
                intervals += [(length, s) for iv in part.intervals
                              if iv.outcome is Outcome.CORNER]
    ok = not intervals and pair is not None
    rep = Check(Verdict.PROVED if ok else Verdict.UNKNOWN,
                "engine-exhaustive: exact partition",
                f"proved over {n} single pipes with a heading (L in 2, 5/2, 3, 7/2, 5; slopes "
                "p/q, p, q <= 4; up and down), every y0: a miss ends in a return except at "
                "finitely many heights (corner outcomes occur only at partition points, never on "
                "an interval); the heading dependence is the replayed pair of the reading"
                if ok else "a whole interval stops at a corner, or no heading pair was found",
                None, {"pipes": n, "heading_pair": pair})
    return Found(main, Repair(
        "If the robot misses the End Block of R_i it returns through J_(i-1), except at "
        "finitely many entry heights (for a given slope and heading) where it stops at a "
        "corner; the return position depends on the heading as well as on y_i, so the return "
        "map is Tbar_i(y_i, tau_i)", rep),
        (Reading("function of y_i alone (as written)", alone),))


@checks("def:global_state")
def global_state() -> Found:
    pair = _heading_pair(TWO_CHAINS, PAIR_SLOPES, lambda ev: ev.run.outcome)
    method = "engine-search: junction crossings of entrance runs"
    main = (Check(Verdict.REFUTED, method, "two robots at the same (i, y, d) have different "
                  "futures: the heading along the window is missing from the state", pair)
            if pair else Check(Verdict.UNKNOWN, method, "no such pair found"))
    n, bad = _replays_from_state(TWO_CHAINS)
    rep = (Check(Verdict.PROVED, "engine-exhaustive: junction crossings replayed as free starts",
                 f"proved over the first {n} junction crossings of entrance runs in two-segment "
                 "chains (slopes 1/2, 2, 3/2; y0 = 1/12, 3/12, ..., 11/12): a robot rebuilt from "
                 "(i, y, d, h) and the slope alone repeats the rest of the run exactly (bounce "
                 "points and end)", None, {"crossings": n}) if bad is None and n else
           Check(Verdict.REFUTED if bad else Verdict.UNKNOWN, "engine-exhaustive",
                 "the quadruple does not determine the future" if bad else
                 "no crossing to rebuild", bad))
    return Found(main, Repair(
        "The state at junction J_i is (i, y, d, h) with h the heading along the window (the "
        "sign of the velocity across R_(i+1)), together with the terminal states exit, returned "
        "and corner", rep))


# -- sec:circular/theorem ---------------------------------------------------------------------

def _circle_queries() -> list[dict[str, Any]]:
    px, py, vx, vy = z3.Reals("px py vx vy")
    pp = px * px + py * py
    k = 2 * (vx * px + vy * py)
    # reflected velocity times |p|^2, to stay polynomial: v' |p|^2 = v |p|^2 - k p
    wx, wy = vx * pp - k * px, vy * pp - k * py
    out = []
    sol = z3.Solver()
    sol.add(pp > 0, px * wy - py * wx != (px * vy - py * vx) * pp)
    out.append(_z3("angular momentum", sol, "QF_NRA",
                   "reflection off a circle centred at the origin keeps p x v"))
    sol = z3.Solver()
    tx, ty = -py, px
    sol.add(pp > 0, wx * tx + wy * ty != (vx * tx + vy * ty) * pp)
    out.append(_z3("tangential component", sol, "QF_NRA",
                   "reflection keeps the velocity's component along the tangent, so the angle "
                   "with the tangent is unchanged"))
    return out


def _circle_instance() -> dict[str, Any]:
    """The proof's 'strictly larger angle with the tangent', at a rational point of a circle."""
    p = (mpq(3, 5), mpq(4, 5))
    v = (mpq(-1), mpq(-1, 2))          # incoming, towards the inner wall
    k = 2 * (v[0] * p[0] + v[1] * p[1]) / (p[0] ** 2 + p[1] ** 2)
    w = (v[0] - k * p[0], v[1] - k * p[1])
    t = (-p[1], p[0])

    def cos2(a: tuple[mpq, mpq]) -> mpq:
        dot = a[0] * t[0] + a[1] * t[1]
        return dot * dot / ((a[0] ** 2 + a[1] ** 2) * (t[0] ** 2 + t[1] ** 2))

    return {"point": _pt(p), "incoming": _pt(v), "reflected": _pt(w),
            "cos2_angle_with_tangent": [_t(cos2(v)), _t(cos2(w))],
            "equal": cos2(v) == cos2(w),
            "why": "the reflected ray makes the same angle with the tangent as the incident ray, "
                   "not a strictly larger one"}


@checks("sec:circular/theorem")
def circular() -> Found:
    queries = _circle_queries()
    inst = _circle_instance()
    main = Check(Verdict.UNKNOWN, "definition: outside SPEC's model",
                 "SPEC has no circular joints (only orthogonal junction squares) and the engine "
                 "cannot run a circular annulus exactly (its chords meet circles at irrational "
                 "points), so the theorem's conclusion is not computed; its proof step is "
                 "checked below", None, {"proof_step": inst})
    step = (Check(Verdict.REFUTED, "definition: exact rational reflection",
                  "the proof's 'strictly larger angle with the tangent' fails: the angles are "
                  "equal (Z3 proves it for every reflection)", inst,
                  {"z3": [q for q in queries if q["query"] == "tangential component"]})
            if inst["equal"] else
            Check(Verdict.UNKNOWN, "definition", "the instance's angles differ"))
    case7 = replay(pipe_spec([mpq(5)], [], "right", mpq(1, 2), mpq(9, 2)))
    window = Check(Verdict.UNKNOWN, "definition: outside SPEC's model",
                   "with a side-window exit the last straight pipe is an End Block that can "
                   f"send the robot back (SPEC run: {case7['outcome']}); whether some circular "
                   "joint feeds such a start is not computable here", None,
                   {"last_pipe_alone": {k: case7[k] for k in ("spec", "outcome", "bounces",
                                                              "at")}})
    rep = _proved_if_unsat(queries, "definition: Z3 QF_NRA",
                           "Z3: reflection off either circle of a concentric annulus keeps the "
                           "angular momentum about the centre and the tangential component of "
                           "the velocity")
    return Found(main, Repair(
        "In a concentric annular joint, specular reflection off either wall keeps the angular "
        "momentum about the joint's centre (and the velocity's tangential component), so a "
        "robot that enters with nonzero angular momentum advances monotonically through the "
        "joint and never reverses inside it", rep),
        (Reading("proof step: after every reflection the ray makes a strictly larger angle "
                 "with the tangent", step),
         Reading("terminal exit = side window of the last unit with a closed end face",
                 window)))
