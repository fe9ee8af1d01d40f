"""The atlas from the accelerated engine's replay (solver/atlas/replay.py) is the atlas of
the step-by-step symbolic run: the same cells (polygons, outcomes, bounces, itineraries,
crossings, final points), gaps, edges, vertices and areas, on random chains and narrow
ranges of small slopes (long runs, with jumps).  The replay's thresholds are cost choices
only, so the tests set them to zero (every rational cell replayed, however short) as well
as leaving them at their values, and count the cells replayed so the comparison cannot
pass by falling back everywhere."""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import replace
from fractions import Fraction

import pytest
from gmpy2 import mpq
from hypothesis import example, given, settings
from hypothesis import strategies as st

from solver.atlas import atlas
from solver.atlas import cells as cells_module
from solver.atlas import replay as replay_module
from solver.atlas.cells import chain_runner, discover
from solver.atlas.region import PolygonRegion
from solver.geometry import Chain
from tests.budget import examples
from tests.chains import chains

CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")
REPLAYED = {"cells": 0, "replayed": 0, "edge_runs": 0, "edges_replayed": 0}
CHAIN_A_RANGE = (mpq(30), mpq(30) + mpq(1, 20))
"""``u`` over which chain A's atlas, every run replayed, has 5 cells and 9 edge runs, all
replayed (0.1 s): the explicit example on which the count of replayed runs rests."""


@st.composite
def small_ranges(draw, *, u_max=300):
    """``u = 1/s`` in a narrow range ``[u, u + w]``: runs of hundreds of crossings."""
    u = draw(st.fractions(Fraction(20), u_max, max_denominator=4))
    w = draw(st.fractions(Fraction(1, 50), Fraction(1, 2), max_denominator=50))
    return mpq(u), mpq(u + w)


def _cells(found):
    return ([(c.polygon, c.outcome, c.bounces, tuple(c.itinerary), c.crossings, c.at,
              c.sample) for c in found.cells],
            sorted(found.undecided), found.runs, found.degenerate, found.reason)


def _counting(chain, heading):
    """The accelerated runner, counting the cells the replay gave."""
    def go(region):
        stats: dict[str, int] = {}
        d = replay_module.run_region(chain, region, heading, stats=stats)
        _counted(region, stats)
        return d
    return go


def _counted(region, stats):
    REPLAYED["cells" if isinstance(region, PolygonRegion) else "edge_runs"] += 1
    if not stats["reference"]:
        REPLAYED["replayed" if isinstance(region, PolygonRegion) else "edges_replayed"] += 1


@contextmanager
def _replaying_everything():
    """Every rational run replayed, and counted (cells and the runs along edges)."""
    def counting(chain, region, heading):
        stats: dict[str, int] = {}
        d = replay_module.run_region(chain, region, heading, stats=stats)
        _counted(region, stats)
        return d

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(replay_module, "SHORT", 0)
        mp.setattr(replay_module, "REGION_PER_STEP", 0)
        mp.setattr(cells_module, "run_region", counting)
        yield


@pytest.mark.slow
@settings(max_examples=examples(40, fast=8), deadline=None)
@given(chains(max_k=5), small_ranges(), st.sampled_from(["up", "down"]))
def test_cells_are_the_reference_cells(chain, rng, heading):
    u_lo, u_hi = rng
    with _replaying_everything():
        runs = {acc: discover(chain, heading, u_lo, u_hi, max_cells=12, run_budget=10**6,
                              runner=_counting(chain, heading) if acc else
                              chain_runner(chain, heading, accelerate=False))
                for acc in (True, False)}
    assert _cells(runs[True]) == _cells(runs[False])


@pytest.mark.slow
@settings(max_examples=examples(30, fast=4), deadline=None)
@given(chains(max_k=4, coarse=True), small_ranges(u_max=200), st.sampled_from(["up", "down"]))
@example(CHAIN_A, CHAIN_A_RANGE, "up")
def test_atlas_is_the_reference_atlas(chain, rng, heading):
    _same_atlas(chain, rng, heading)


def _same_atlas(chain, rng, heading):
    u_lo, u_hi = rng
    a, b = 1 / u_hi, 1 / u_lo
    with _replaying_everything():
        fast, ref = (atlas(chain, heading, slopes=(a, b), budget=5, comparisons=10**6,
                           accelerate=acc) for acc in (True, False))
    # a cell's ``comparisons`` is its run's cost, the one field that differs
    assert [replace(c, comparisons=0) for c in fast.cells] == \
        [replace(c, comparisons=0) for c in ref.cells]
    assert (fast.edges, fast.vertices, fast.undecided, fast.areas, fast.reason, fast.runs) == \
        (ref.edges, ref.vertices, ref.undecided, ref.areas, ref.reason, ref.runs)


@pytest.mark.slow
def test_chain_a_at_slope_about_1_over_1000():
    """Chain A over ``u`` in ``[1000, 1001]`` at the default thresholds: replayed cells
(the first six, those found first whatever the route; make test only: make test-fast
replays chain A's cells and edges in test_chain_a_atlas_replays_its_cells_and_edges)."""
    before, most = REPLAYED["replayed"], 6
    fast = discover(CHAIN_A, "up", mpq(1000), mpq(1001), max_cells=most, run_budget=10**6,
                    runner=_counting(CHAIN_A, "up"))
    ref = discover(CHAIN_A, "up", mpq(1000), mpq(1001), max_cells=most, run_budget=10**6,
                   accelerate=False)
    assert _cells(fast) == _cells(ref)
    assert REPLAYED["replayed"] > before


def test_chain_a_atlas_replays_its_cells_and_edges():
    """The explicit example of the random atlases above (make test only), in make
    test-fast too: every cell and every run along an edge replayed, the reference's atlas,
    so the replay's count cannot be made by falling back everywhere."""
    before = dict(REPLAYED)
    _same_atlas(CHAIN_A, CHAIN_A_RANGE, "up")
    gained = {key: REPLAYED[key] - before[key] for key in REPLAYED}
    assert gained["replayed"] == gained["cells"] > 0, gained
    assert gained["edges_replayed"] == gained["edge_runs"] > 0, gained


def test_environment_selects_the_reference(monkeypatch):
    calls = []
    monkeypatch.setattr(cells_module, "run_region",
                        lambda *a, **k: calls.append(a) or pytest.fail("replayed"))
    monkeypatch.setenv("PIPECHAIN_ENGINE", "reference")
    region = PolygonRegion(((mpq(0), mpq(10)), (mpq(1), mpq(10)), (mpq(1), mpq(11)),
                            (mpq(0), mpq(11))), mpq(1, 3), mpq(21, 2), 10**5)
    assert chain_runner(CHAIN_A, "up")(region).crossings > 0
    assert not calls


def teardown_module(_module):
    print(f"\natlas replay: {REPLAYED}")
    if REPLAYED["cells"]:
        assert REPLAYED["replayed"] > 0, "no cell was replayed: the comparison is vacuous"
    if REPLAYED["edge_runs"]:
        assert REPLAYED["edges_replayed"] > 0, "no edge run was replayed"
