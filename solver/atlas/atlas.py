"""``atlas(chain, heading, slopes=(A, B))``: the exact decomposition of a slope range.

The domain is ``(0, 1) x [A, B]`` in ``(y0, s)``; the atlas works in ``(y0, u)`` with
``u = 1/s``, where it is the rectangle ``(0, 1) x [1/B, 1/A]`` and every boundary is a
straight line (:mod:`solver.atlas.forms`).  It is split exactly once into

* cells: open convex polygons, each one branch class of the engine
  (:mod:`solver.atlas.cells`), with one outcome, bounce count and itinerary;
* edges: open segments between cells, and the two sides ``s = A``, ``s = B``, each a
  one-parameter partition into sub-segments (:mod:`solver.atlas.edges`);
* vertices: points, each decided by the concrete engine;
* undecided regions: convex polygons left when the cell budget (or a run's comparison
  budget) ran out, with exact areas.

Areas are Lebesgue measure ``dy0 du`` in the ``(y0, u)`` plane: the cell areas plus the
undecided areas sum to ``1/A - 1/B`` exactly.  (In ``(y0, s)`` the same cell has area
``integral of chord(u) / u**2 du``, which has logarithms; ``dy0 du`` keeps it rational.)
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from gmpy2 import mpq

from solver.atlas.cells import Cell, discover
from solver.atlas.edges import Edge, Vertex, skeleton
from solver.atlas.polygon import Poly, area
from solver.errors import InvalidInput
from solver.geometry import Chain
from solver.numbers import as_rational, from_sympy, parse_algebraic
from solver.numbers.algebraic import Algebraic
from solver.numbers.exact import to_text

__all__ = ["DEFAULT_CELLS", "DEFAULT_COMPARISONS", "MAX_CELLS", "Atlas", "atlas",
           "incomplete_reason"]

DEFAULT_CELLS = 20_000
MAX_CELLS = 1_000_000
DEFAULT_COMPARISONS = 2_000_000


@dataclass(frozen=True)
class Atlas:
    """The decomposition (module docstring).  ``u_lo = 1/B < u_hi = 1/A``."""

    chain: Chain
    heading: str
    slopes: tuple[Any, Any]
    u_lo: Any
    u_hi: Any
    cells: tuple[Cell, ...]
    edges: tuple[Edge, ...]
    vertices: tuple[Vertex, ...]
    undecided: tuple[Poly, ...]
    areas: dict[str, Any]           # outcome -> exact area in (y0, u); also "undecided"
    budget: dict[str, int]
    reason: str | None              # what left undecided regions: "cells", "comparisons"
    runs: int

    @property
    def total_area(self) -> Any:
        return self.u_hi - self.u_lo

    @property
    def complete(self) -> bool:
        return not self.undecided


def incomplete_reason(reason: str | None, budget: dict[str, int]) -> str:
    """Why an atlas (a chain's or a network's) left regions undecided, in words: its
    ``reason`` ("cells", "comparisons", "degenerate") with its ``budget``."""
    return {"cells": f"the cell budget ({budget['cells']}) ran out",
            "comparisons": f"a run exceeded its comparison budget ({budget['comparisons']})",
            "degenerate": "some gap had no point off every branch line"}.get(
        reason or "", "some edge pieces are undecided")


def _rational(x: object, field: str) -> mpq:
    if isinstance(x, bool):
        raise InvalidInput("must be a rational number", field=field)
    try:
        if isinstance(x, str):
            q = mpq(Fraction(x.strip()))
        elif isinstance(x, (int, Fraction)) or type(x) is type(mpq(0)):
            q = mpq(x)
        else:
            raise TypeError
    except (TypeError, ValueError, ZeroDivisionError) as e:
        raise InvalidInput(f"must be a rational number such as '3/2' (got {x!r})",
                           field=field) from e
    return q


def _end(x: object, field: str) -> tuple[Any, Any]:
    """A range end: a rational, or a real algebraic text such as ``"sqrt(2)"`` (read by the
    whitelist parser, never sympify), as ``(number, its field or None)``.

    An algebraic end is exact: the rectangle's side ``u = 1/B`` is then a line with
    coefficients in that end's number field, cells' vertices on it lie in the field, and
    the engine decides the side's starts (slope ``B`` itself) in the field.  Every inner
    boundary is still a rational line (the branches' forms do not involve the ends).
    """
    if isinstance(x, Algebraic):   # already exact (a parsed query's end)
        return (x, x.field) if as_rational(x) is None else (as_rational(x), None)
    try:
        return _rational(x, field), None
    except InvalidInput:
        if not isinstance(x, str):
            raise
    return from_sympy(parse_algebraic(x, field=field), where=field)


def atlas(chain: Chain, heading: str = "up", *, slopes: tuple[object, object],
          budget: int = DEFAULT_CELLS, comparisons: int = DEFAULT_COMPARISONS,
          accelerate: bool | None = None) -> Atlas:
    """The exact atlas of ``(0, 1) x [A, B]`` for ``0 < A < B``, rational or real algebraic
    (in one number field; see :func:`_end`).

    ``budget`` caps the number of cells (largest gaps are explored first), and
    ``comparisons`` the branches of one symbolic run; what they leave is ``undecided``.
    ``accelerate`` (default: on, unless ``PIPECHAIN_ENGINE=reference``) finds each cell
    from the accelerated engine's run at its representative (:mod:`solver.atlas.replay`):
    the same atlas, below the comparison budget.
    """
    if not isinstance(chain, Chain):
        raise InvalidInput("must be a Chain", field="chain")
    if heading not in ("up", "down"):
        raise InvalidInput(f"must be 'up' or 'down' (got {heading!r})", field="heading")
    if not isinstance(slopes, (tuple, list)) or len(slopes) != 2:
        raise InvalidInput("must be a pair (A, B)", field="slopes")
    (a, fa), (b, fb) = _end(slopes[0], "slopes[0]"), _end(slopes[1], "slopes[1]")
    if fa is not None and fb is not None and fa is not fb:
        raise InvalidInput("algebraic ends must lie in one number field (give both in "
                           "terms of the same generator, or one end rational)", field="slopes")
    if not 0 < a < b:
        raise InvalidInput(f"needs 0 < A < B (got {to_text(a)}, {to_text(b)})", field="slopes")
    for name, v, hi in (("budget", budget, MAX_CELLS), ("comparisons", comparisons, 10**9)):
        if not isinstance(v, int) or isinstance(v, bool) or not 1 <= v <= hi:
            raise InvalidInput(f"must be an integer in [1, {hi}]", field=name)
    u_lo, u_hi = 1 / b, 1 / a
    found = discover(chain, heading, u_lo, u_hi, max_cells=budget, run_budget=comparisons,
                     accelerate=accelerate)
    skel = skeleton(chain, heading, found.cells, run_budget=comparisons, accelerate=accelerate)
    areas: dict[str, Any] = {}
    for c in found.cells:
        areas[c.outcome.value] = areas.get(c.outcome.value, mpq(0)) + c.area
    if found.undecided:
        areas["undecided"] = sum((area(p) for p in found.undecided), mpq(0))
    return Atlas(chain, heading, (a, b), u_lo, u_hi, found.cells, skel.edges, skel.vertices,
                 found.undecided, areas, {"cells": budget, "comparisons": comparisons},
                 found.reason, found.runs + skel.runs)
