"""A cell from the accelerated engine's run at its representative, replayed on the forms.

The step-by-step symbolic run (:func:`~solver.atlas.cells.chain_runner`: the engine on
:class:`~solver.atlas.forms.Form` numbers) clips the region through every comparison of
the walk, crossing by crossing, so a cell costs time linear in its crossings (about
``0.67 * k * q`` at slope ``1/q``).  The cell it returns is the set ``V`` of points of the
region that take the branches of the representative ``(y0*, s*)`` at every comparison (an
intersection of open half-planes: the order of the cuts does not matter).
:func:`run_region` finds the same ``V``: the accelerated engine decides ``(y0*, s*)`` and
hands over its events, which :class:`~solver.symbolic_replay._Replay` (the partition's
replay, :mod:`solver.symbolic_replay`) walks on the region's forms, with the engine's own
step, so with the reference's comparisons.  Only the numbers differ: a coordinate is a
form in ``(y0, s)`` whose value at the representative is :meth:`PolygonRegion.value
<solver.atlas.region.PolygonRegion.value>`, and whose varying part is its terms in ``y0``
(``y0`` or ``-s * y0``: a ``Y``-like or an ``X``-like coordinate, :mod:`solver.atlas.forms`).

Why the polygon is exactly ``V``: the partition's argument, slope by slope.  Every cut of
the replay is a cut of the step-by-step run, so the replay's polygon ``J`` contains ``V``.
Fix a jump over ``m`` repetitions of a pattern ``Q`` from the state ``(d, x0(y0, s))``,
and fix a slope ``s``.  The set ``I_s`` of free coordinates ``x`` at ``d`` whose events of
``Q`` at slope ``s`` take the representative's branches is an intersection of half-lines
in ``x`` (at a fixed slope every comparison is affine in ``x``), so it is convex, and on it
the map ``F_s`` of ``Q`` is affine of slope ``+-1`` (a piecewise isometry).  The replay of
the first repetition gives ``x1 = F_s(x0)`` as a form; where its ``y0`` terms are those
of ``x0`` (slope ``+1``), ``delta = x1 - x0`` is a form in ``s`` alone and ``F_s`` is the
translation by ``delta(s)`` on ``I_s``.  The state is then moved by ``(m - 2) * delta``,
a form since ``m`` is an integer constant, and the last repetition is replayed: every
point of ``J`` has ``x0`` and ``x0 + (m - 1) * delta`` in ``I_s``, hence (convexity) every
``x0 + j * delta``, and by induction on ``j`` it takes ``Q``'s branches in every
repetition.  This holds also where ``delta(s*) = 0`` but ``delta`` varies with ``s`` (a
pattern the engine saw as moved at ``s*`` that drifts at other slopes): it is replayed as
a translation, which the two replayed repetitions cut to where it holds.  Only where
``delta`` is the zero form does the moved-pattern rule apply (``F_s(x0) = x0`` on all of
``J``, every repetition the first one); with slope ``-1`` the second repetition is
replayed too and must bring back ``x0`` as a form, as in the partition.  Nested jumps are
replayed by the same rule wherever they occur.  So ``J = V``, and the decision (outcome,
bounces, crossings, itinerary) is the representative's, which the accelerated engine
gives exactly as the step-by-step engine; the final point ``at`` is the replay's stopping
point in the global frame, the forms the step-by-step run ends on.  A comparison exactly
zero at the representative with a varying form raises
:class:`~solver.atlas.forms.Degenerate` in a replayed repetition; one not replayed makes
the comparisons of a replayed one at ``x`` moved along ``delta(s)``, which leaves the
``y0`` terms of each form unchanged, so it cannot vanish there either.

Along an edge (a :class:`~solver.atlas.region.SegmentRegion`, :mod:`solver.atlas.edges`)
the step-by-step run gives sign 0 to a form that vanishes on the whole segment (the
engine takes its equality branch all along) and cuts the interval by the others.  The
argument is the same: at a fixed slope an equality branch is a point or all of the line,
so ``I_s`` is still convex; a point of the replay's interval takes the replayed
repetitions' branches, equalities included, so every repetition's.  A form of a repetition
not replayed that vanishes at the representative is the form of a replayed one (which
vanishes there too, so on the whole segment, else the replay raised
:class:`~solver.atlas.forms.Degenerate`) at ``x`` moved along ``delta(s)``; it vanishes at
every point of the interval (those take the replayed branches), hence on the whole
segment: the step-by-step run does not raise there either.

Where it is not used (the step-by-step run gives the cell, with the same answer):

* a representative off the rationals (an algebraic end of the range: the centroid lies in
  its field, as do points of the sides ``u = 1/A``, ``u = 1/B``);
* a short run: one decided within ``SHORT`` crossings (walked first in scaled integers,
  about 1.5 us each), or whose replay would take more than ``1 / REGION_PER_STEP`` of its
  crossings in symbolic steps (a replayed step and a crossing of the step-by-step run cost
  the same form arithmetic; the accelerated run at ``(y0*, s*)`` is the extra).

The comparison budget counts the comparisons made, so the replay's (about two
repetitions per jump): a run the step-by-step walk gives up on (``comparisons``) may be
decided here.  Below the budget the atlas is the step-by-step one, cell for cell and edge
for edge (``tests/property/test_atlas_accelerate.py``).
"""

from __future__ import annotations

from typing import Any

from gmpy2 import mpq

from solver.atlas.forms import Form
from solver.atlas.region import PolygonRegion, SegmentRegion
from solver.engine import DEFAULT_BUDGET, Decision, EntranceStart, run
from solver.engine.accelerate import run_accelerated
from solver.engine.run import CORRIDOR, _global, _Walk
from solver.engine.scaled import walk_scaled
from solver.geometry import Chain
from solver.symbolic_replay import State, _Replay, _replay_steps

__all__ = ["REGION_PER_STEP", "SHORT", "run_region"]

SHORT = 256
"""Crossings at the representative below which the step-by-step run gives the cell."""
REGION_PER_STEP = 2
"""Crossings of the step-by-step run that cost about one replayed step with its share of
the accelerated run (measured: bench/atlas_accelerate.py)."""

_MPQ = type(mpq(0))


class _FormReplay(_Replay):
    """The replay on forms in ``(y0, s)`` over a region (module docstring)."""

    def __init__(self, walk: _Walk, state: State, region: PolygonRegion | SegmentRegion
                 ) -> None:
        super().__init__(walk, state)
        self.region = region

    def value(self, x: Any) -> Any:
        return self.region.value(x) if type(x) is Form else x

    def slope(self, x: Any) -> Any:
        if type(x) is not Form:
            return ()
        return tuple(sorted((e, v) for (j, e), v in x.t.items() if j))

    def delta(self, x1: Any, x0: Any, delta: Any) -> Any:
        d = x1 - x0
        if type(d) is Form:
            k = d.constant()
            return d if k is None else (k if k else None)
        return d if d else None

    def same(self, x1: Any, x0: Any) -> bool:
        return self.delta(x1, x0, None) is None


def run_region(chain: Chain, region: PolygonRegion | SegmentRegion, heading: str, *,
               stats: dict[str, int] | None = None) -> Decision:
    """The step-by-step symbolic run's decision over ``region`` (the same decision, the
    same polygon, the same :class:`~solver.atlas.forms.Degenerate`), from the accelerated
    run at its representative replayed on the forms where that pays (module docstring).

    ``stats``, when given, receives ``symbolic_steps``, ``events`` and ``jumps``, and
    ``reference`` (1 where the step-by-step run gave the cell)."""
    y0, s = region.y0, region.s
    y0_form, s_form = region.forms()
    start = EntranceStart(y0_form, s_form, heading)  # type: ignore[arg-type]
    if (type(y0) is not _MPQ or type(s) is not _MPQ
            or walk_scaled(chain, y0, s, heading, limit=SHORT, guard=None) is not None):
        return _reference(chain, start, stats)
    events: list[Any] = []
    d = run_accelerated(chain, EntranceStart(y0, s, heading), budget=DEFAULT_BUDGET,
                        trace_cap=None, events=events)
    if d.crossings < REGION_PER_STEP * _replay_steps(events):
        return _reference(chain, start, stats)
    inverse = 1 / s_form
    walk = _Walk(chain, chain.lengths, chain.local_vertices, (s_form, inverse),
                 (inverse, s_form), None, (mpq(0), mpq(1)))
    tau = 1 if heading == "up" else -1
    replay = _FormReplay(walk, (0, CORRIDOR, mpq(0), y0_form, 1, tau), region)
    replay.events(events)
    _, i, u, w = replay.stop
    if stats is not None:
        stats.update(symbolic_steps=replay.steps, events=len(events),
                     jumps=sum(e[0] == "J" for e in events), reference=0)
    return Decision(d.outcome, d.bounces, _global(walk, i, u, w), d.crossings,
                    tuple(d.itinerary))


def _reference(chain: Chain, start: EntranceStart, stats: dict[str, int] | None) -> Decision:
    if stats is not None:
        stats["reference"] = 1
    return run(chain, start)
