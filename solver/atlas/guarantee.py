"""``guarantee``: which slopes of a range make every entry height exit, exactly.

The slice of the atlas at ``u = 1/s`` changes only where ``u`` passes the ``u`` of a
vertex (of a cell, an edge piece or an undecided region).  Between two consecutive such
values ``u1 < u2`` the line crosses the same cells and edges; every chord is linear in
``u`` there, so the exit measure is ``alpha + beta*u`` (a rational function
``alpha + beta/s`` of the slope), and every exceptional height is on one edge
``y0 = a + b*u``.  So each property is decided once per open interval (at an
interior point) and once at each event value, and the maximum of the exit measure,
continuous and piecewise linear in ``u``, is attained at an event value.

Properties of a slope (all heights ``0 < y0 < 1``, from a complete slice):

* ``exit``: every height exits apart from finitely many that hit a corner (every chord
  exits; every point exits or hits a corner);
* ``never_returns``: no height returns;
* ``never_corner``: no height hits a corner (the exceptional heights are named anyway).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from gmpy2 import mpq

from solver.atlas.atlas import Atlas
from solver.atlas.slices import Slice, slice_at
from solver.engine import Outcome
from solver.numbers import as_rational

__all__ = ["PROPERTIES", "Guarantee", "SlopeInterval", "decided_slopes", "guarantee_of"]

PROPERTIES = ("exit", "never_returns", "never_corner")


@dataclass(frozen=True)
class SlopeInterval:
    """Slopes from ``lo`` to ``hi``; ``lo_closed``/``hi_closed`` say whether the ends belong."""

    lo: Any
    hi: Any
    lo_closed: bool
    hi_closed: bool
    exceptions: tuple[tuple[Any, Any, str], ...]   # (a, b, outcome): y0 = a + b*u


@dataclass(frozen=True)
class Atom:
    """One event value ``u`` (``lo == hi``) or the open interval between two of them."""

    lo: Any
    hi: Any
    slice: Slice
    holds: dict[str, bool | None]   # None: the slice is not complete (undecided heights)
    exit_measure: tuple[Any, Any] | None   # (alpha, beta): alpha + beta*u on the atom


@dataclass(frozen=True)
class Guarantee:
    sets: dict[str, tuple[SlopeInterval, ...]]
    undecided: tuple[SlopeInterval, ...]
    max_exit_measure: Any | None
    argmax: tuple[SlopeInterval, ...]
    max_attained: bool
    atoms: tuple[Atom, ...]


def _holds(sl: Slice) -> dict[str, bool | None]:
    outs = {c.outcome for c in sl.chords}
    pts = {p.outcome for p in sl.points}
    if not sl.complete or Outcome.UNDECIDED in outs | pts:
        return dict.fromkeys(PROPERTIES)
    return {"exit": outs <= {Outcome.EXIT} and pts <= {Outcome.EXIT, Outcome.CORNER},
            "never_returns": Outcome.RETURNED not in outs | pts,
            "never_corner": Outcome.CORNER not in outs | pts}


def _events(at: Atlas) -> list[Any]:
    us = {at.u_lo, at.u_hi}
    for c in at.cells:
        us |= {v[1] for v in c.polygon}
    for e in at.edges:
        for pc in e.pieces:
            us |= {pc.p[1], pc.q[1]}
    for g in at.undecided:
        us |= {v[1] for v in g}
    # an algebraic end's field holds rational values too: one number for one slope
    exact = {q if (q := as_rational(u)) is not None else u for u in us}
    return sorted(u for u in exact if at.u_lo <= u <= at.u_hi)


def guarantee_of(at: Atlas) -> Guarantee:
    """The guarantee sets of an atlas (module docstring); slopes increase in the answer."""
    us = _events(at)
    atoms: list[Atom] = []
    for j, u in enumerate(us):
        sl = slice_at(at, u)
        m = sl.measure(Outcome.EXIT) if _holds(sl)["exit"] is not None else None
        atoms.append(Atom(u, u, sl, _holds(sl), None if m is None else (m, mpq(0))))
        if j + 1 < len(us):
            u2 = us[j + 1]
            s1, s2 = slice_at(at, u + (u2 - u) / 3), slice_at(at, u + 2 * (u2 - u) / 3)
            lin = None
            if _holds(s1)["exit"] is not None and _holds(s2)["exit"] is not None:
                m1, m2 = s1.measure(Outcome.EXIT), s2.measure(Outcome.EXIT)
                beta = (m2 - m1) / ((u2 - u) / 3)
                lin = (m1 - beta * s1.u, beta)
            atoms.append(Atom(u, u2, s1, _holds(s1), lin))
    atoms.reverse()  # slopes s = 1/u increase
    sets = {p: _intervals(atoms, lambda a, p=p: a.holds[p] is True) for p in PROPERTIES}
    undecided = _intervals(atoms, lambda a: a.holds["exit"] is None)
    best, argmax, attained = _maximum(atoms)
    return Guarantee(sets, undecided, best, argmax, attained, tuple(atoms))


def decided_slopes(at: Atlas, g: Guarantee | None = None) -> tuple[SlopeInterval, ...]:
    """The maximal slope intervals on which every height is decided (complete slices)."""
    chosen = g if g is not None else guarantee_of(at)
    return _intervals(list(chosen.atoms), lambda a: a.holds["exit"] is not None)


def _exceptions(atom: Atom) -> set[tuple[Any, Any, str]]:
    return {(p.line[0], p.line[1], p.outcome.value) for p in atom.slice.points
            if p.line is not None and p.outcome is not Outcome.EXIT}


def _intervals(atoms: list[Atom], ok: Any) -> tuple[SlopeInterval, ...]:
    """Maximal runs of atoms where ``ok`` holds, as slope intervals."""
    out: list[SlopeInterval] = []
    run: list[Atom] = []
    for a in [*atoms, None]:
        if a is not None and ok(a):
            run.append(a)
            continue
        if run:
            first, last = run[0], run[-1]
            exc: set[tuple[Any, Any, str]] = set()
            for r in run:
                if r.lo != r.hi:
                    exc |= _exceptions(r)
            out.append(SlopeInterval(1 / first.hi, 1 / last.lo, first.lo == first.hi,
                                     last.lo == last.hi, tuple(sorted(exc))))
            run = []
    return tuple(out)


def _maximum(atoms: list[Atom]) -> tuple[Any | None, tuple[SlopeInterval, ...], bool]:
    """The largest exit measure over slopes with complete slices, and where it is reached."""
    values: list[Any] = []
    for a in atoms:
        if a.exit_measure is None:
            continue
        alpha, beta = a.exit_measure
        values += [alpha + beta * a.lo, alpha + beta * a.hi]
    if not values:
        return None, (), False
    best = max(values)
    hits = [a for a in atoms if a.exit_measure is not None and (
        (a.lo == a.hi and a.exit_measure[0] == best)
        or (a.lo != a.hi and a.exit_measure == (best, 0)))]
    attained = bool(hits)
    return best, _intervals(atoms, lambda a: a in hits), attained
