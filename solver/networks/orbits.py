"""Trapped periodic orbits of a network at a rational slope, found by a complete search.

For a chain, ``pipechain orbits`` asks Z3 for a trapped periodic orbit; a network needs
no solver.  Let ``a = p/q = |vx| / |vy|`` (the chain's ``slope``) and ``G`` the lcm of the
network's denominators; put ``G' = 2 G``.  Every corner is a point of ``((1/G) Z)^2``.

* **Singular points lie on a lattice.**  On a horizontal line ``y = Y`` with ``Y`` in
  ``(1/G') Z``, the line of slope ``±a`` through a corner ``(X0, Y0)`` passes at
  ``x = X0 ± (p/q)(Y - Y0)``, in ``(1/(q G')) Z``; a reflection in a vertical line of
  ``(1/G) Z`` keeps that lattice.  So a point of such a line whose orbit (forwards or
  backwards) meets a corner has ``x`` in ``(1/(q G')) Z``.
* **An elementary interval moves as one.**  Between two neighbours of that lattice the
  flow carries the open interval as a translate, and no point of it meets a corner: all
  its points take the same walls, portals and openings.  Its midpoint stays a midpoint
  (half-lattice points go to half-lattice points), so the midpoint's orbit represents the
  interval, and a trapped midpoint has the period of every point of the interval (the
  return map is a translation fixing the midpoint, hence the identity).
* **Every trapped orbit meets a candidate.**  Each cell ``[xa, xb] x [ya, yb]`` has height
  at least ``1/G``, so its line ``y = ya + 1/G'`` lies inside it.  An orbit moving down
  in a cell crosses that line before leaving by the bottom; one moving up either reflects
  off the top (and then moves down in the same cell) or enters the cell above through
  its bottom, and crosses that cell's line.  An orbit that leaves by a side has reached
  an opening.  So every trapped orbit crosses some cell's line, at ``x`` inside the
  cell; if that ``x`` is a lattice point (no corner lies on the orbit), the orbit is a
  closed geodesic of the unfolded translation surface, the core of an open cylinder of
  parallel closed orbits of the same length and walls, which meets the line in an
  elementary interval too.

So the **candidates** -- the midpoints ``x = xa + (k + 1/2) / (q G')`` of every cell's
line, with each of the four pairs of velocity signs -- represent every trapped orbit at
slope ``a``, and running the exact engine from each one (it always terminates for
rational data, docs/networks.md "The rational bound") decides each family: it reaches an
opening, or it repeats an event state and answers ``trapped`` with its exact period.
Nothing is sampled.  A trapped candidate's other crossings of the candidate lines (read
off its bounce points) are not run again.

:func:`network_orbits` reports, like the chain's search, the verdict on "no trapped
periodic orbit of period <= P": ``proved`` when every candidate was run and none is
trapped with period <= P, ``refuted`` with the shortest one found (replayed again from
its JSON spec) and up to :data:`ORBITS_SHOWN` of them, ``unknown`` when the candidate
budget runs out first.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise
from typing import Any

from gmpy2 import mpq

from solver.engine import FreeStart, Outcome
from solver.errors import InvalidInput, ReplayMismatch
from solver.networks.engine import run_network
from solver.networks.model import Network
from solver.numbers.exact import to_text
from solver.verdicts import Verdict

__all__ = ["ORBITS_SHOWN", "NetworkOrbits", "candidates", "network_orbits"]

ORBITS_SHOWN = 20   # trapped orbits listed in an answer (the counts cover them all)
SIGNS = ((1, 1), (1, -1), (-1, 1), (-1, -1))

Key = tuple[mpq, mpq, int, int]


@dataclass(frozen=True)
class NetworkOrbits:
    """The search's result: the verdict, the orbits found (shortest first), the counts."""

    verdict: Verdict
    reason: str
    scope: str
    orbits: tuple[dict[str, Any], ...]
    candidates: int      # candidate starts in all
    runs: int            # engine runs made (the others lay on a trapped orbit already run)
    periods: tuple[int, ...]   # the distinct periods of every trapped family found
    complete: bool

    def as_json(self) -> dict[str, Any]:
        """The chain's orbit answer (``verdict``, ``reason``, ``scope``, ``solver``,
        ``bound``, ``orbit``), with ``orbits`` and the counts under ``bound``."""
        out: dict[str, Any] = {
            "verdict": self.verdict.value, "reason": self.reason, "scope": self.scope,
            "smtlib": "", "method": "candidates",
            "solver": {"name": "network engine", "method": "candidates"},
            "steps": self.runs,
            "bound": {"candidates": self.candidates, "runs": self.runs,
                      "periods": list(self.periods), "complete": self.complete},
            "orbits": list(self.orbits)}
        if self.verdict is Verdict.REFUTED:
            out["orbit"] = self.orbits[0]
        return out


def candidates(net: Network, a: mpq) -> list[Key]:
    """Every candidate start ``(x, y, sx, sy)`` at slope ``a`` (module docstring)."""
    g2 = 2 * net.denominator_lcm
    step = mpq(1, int(a.denominator) * g2)
    out: list[Key] = []
    for cell in net.cells:
        y = cell.ya + mpq(1, g2)
        n = int((cell.xb - cell.xa) / step)
        for k in range(n):
            x = cell.xa + (k + mpq(1, 2)) * step
            out.extend((x, y, sx, sy) for sx, sy in SIGNS)
    return out


def network_orbits(net: Network, slope: mpq, period: int, *, budget: int,
                   spec_json: dict[str, Any]) -> NetworkOrbits:
    """Search every trapped periodic orbit at ``slope`` (module docstring); ``budget``
    caps the engine runs, ``spec_json`` is the network's JSON for the orbits' specs."""
    if not isinstance(slope, type(mpq(0))) or slope <= 0:
        raise InvalidInput("an orbit search needs a positive rational slope",
                           field="start.slope")
    a = mpq(slope)
    todo = candidates(net, a)
    heights = sorted({k[1] for k in todo})
    pending = set(todo)
    runs = 0
    found: list[tuple[int, mpq, mpq, FreeStart, int]] = []
    periods: set[int] = set()
    complete = True
    for key in todo:
        if key not in pending:
            continue
        if runs >= budget:
            complete = False
            break
        runs += 1
        x, y, sx, sy = key
        start = FreeStart((x, y), (sx * a, mpq(sy)))
        d = run_network(net, start, trace_cap=period + 1)
        if d.outcome is not Outcome.TRAPPED:
            continue
        assert d.period is not None
        periods.add(d.period)
        if d.trace is not None and len(d.trace) > d.period:
            pending -= _crossings(((x, y), *d.trace[:d.period + 1]), heights)
        pending.discard(key)
        if d.period <= period:
            found.append((d.period, y, x, start, d.crossings))
    found.sort(key=lambda f: f[:3])
    shown = tuple(_orbit(net, spec_json, start, p, n)
                  for p, _, _, start, n in found[:ORBITS_SHOWN])
    text = to_text(a)
    cases = (f"every trapped periodic orbit of period <= {period} at slope {text} "
             f"(a complete search over {len(todo)} candidate starts)")
    if found:
        return NetworkOrbits(Verdict.REFUTED, f"a trapped orbit of period <= {period}, "
                             "found and replayed", "one replayed orbit",
                             shown, len(todo), runs,
                             tuple(sorted(periods)), complete)
    if not complete:
        return NetworkOrbits(Verdict.UNKNOWN, f"the budget of {budget} engine runs ran out "
                             f"before every candidate was run", f"unsettled: {cases}", (),
                             len(todo), runs, tuple(sorted(periods)), False)
    return NetworkOrbits(Verdict.PROVED, f"no trapped orbit of period <= {period}", cases, (),
                         len(todo), runs, tuple(sorted(periods)), True)


def _crossings(points: tuple[tuple[Any, Any], ...], heights: list[mpq]) -> set[Key]:
    """The crossings ``(x, Y, sx, sy)`` of the candidate heights by the polyline through
    ``points`` (a start and bounce points: straight between them)."""
    out: set[Key] = set()
    for (x1, y1), (x2, y2) in pairwise(points):
        sx, sy = (1 if x2 > x1 else -1), (1 if y2 > y1 else -1)
        lo, hi = min(y1, y2), max(y1, y2)
        for h in heights:
            if lo < h < hi:
                out.add((mpq(x1 + (h - y1) * (x2 - x1) / (y2 - y1)), h, sx, sy))
    return out


def _orbit(net: Network, spec_json: dict[str, Any], start: FreeStart, period: int,
           crossings: int) -> dict[str, Any]:
    """A trapped orbit's JSON, replayed from its own spec text by the engine first."""
    from solver.networks.spec import parse_network_start

    point = [to_text(c) for c in start.point]
    velocity = [to_text(c) for c in start.velocity]
    spec = {"network": spec_json, "start": {"point": point, "velocity": velocity}}
    replay = run_network(net, parse_network_start(net, spec["start"]))
    if replay.outcome is not Outcome.TRAPPED or replay.period != period:
        raise ReplayMismatch(f"the orbit through ({point[0]}, {point[1]}) replays as "
                             f"{replay.outcome.value} (period {replay.period}), not trapped "
                             f"with period {period}")
    return {"point": point, "velocity": velocity, "period": period, "crossings": crossings,
            "spec": spec, "replayed": True}
