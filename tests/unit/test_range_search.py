"""The slope-range search's pieces: the decided slopes left by unfinished paths, the
witness search by the engine, and a complete search that partitions the range."""

from __future__ import annotations

import pytest
from gmpy2 import mpq

from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.smt.check import Budgets
from solver.smt.encode import CORNER, EXIT, RETURNED
from solver.smt.range_search import explore_range
from solver.smt.slope_range import _complement, witness_search

CHAIN = Chain.build([mpq(5), mpq(3), mpq(4)], ["right", "left"])
LIMITS = Budgets(timeout_ms=60_000, rlimit=50_000_000)


@pytest.mark.parametrize(("open_", "decided"), [
    ([], [("1", "3", True, True)]),
    ([(mpq(1), mpq(3, 2)), (mpq(2), mpq(5, 2))],
     [("3/2", "2", False, False), ("5/2", "3", False, True)]),
    ([(mpq(3, 2), mpq(2))], [("1", "3/2", True, False), ("2", "3", False, True)]),
    ([(mpq(1, 2), mpq(7, 2))], []),
    ([(mpq(2), mpq(3))], [("1", "2", True, False)])])
def test_the_decided_slopes_are_the_range_outside_the_closed_open_intervals(open_, decided):
    got = _complement((mpq(1), mpq(3)), open_)
    assert [(str(a), str(b), a_in, b_in) for a, b, a_in, b_in in got] == decided


def test_nothing_is_decided_when_the_open_slopes_are_not_known():
    assert _complement((mpq(1), mpq(3)), None) == []


def test_the_witness_search_finds_a_returning_start_and_none_where_there_is_none():
    seen = witness_search(CHAIN, mpq(3, 2), mpq(2), "up", {RETURNED})
    assert seen is not None
    d = run(CHAIN, EntranceStart(seen["y0"], seen["slope"], "up"))
    assert d.outcome.value == "returned"
    assert mpq(3, 2) <= seen["slope"] <= 2
    pipe = Chain.build([mpq(5, 2)], [], "end")
    assert witness_search(pipe, mpq(1), mpq(2), "up", {RETURNED}) is None


@pytest.mark.slow
def test_a_complete_search_ends_every_path_and_finds_what_the_atlas_finds():
    from solver.atlas import atlas

    at = atlas(CHAIN, "up", slopes=("3/2", "2"))
    out = explore_range(CHAIN, mpq(3, 2), mpq(2), "up", set(), cap=600, limits=LIMITS)
    assert out.complete
    assert out.open_slopes is None
    # every cell, edge piece and vertex of the atlas is one terminal path at least
    pieces = len(at.cells) + sum(len(e.pieces) for e in at.edges) + len(at.vertices)
    assert out.paths >= len(at.cells)
    assert out.paths <= 4 * pieces   # no needless splitting of a branch class (39 vs 49)
    found = explore_range(CHAIN, mpq(3, 2), mpq(2), "up", {CORNER}, cap=600, limits=LIMITS)
    assert found.found is not None
    assert found.found["status"] == CORNER
    d = run(CHAIN, EntranceStart(found.found["y0"], found.found["slope"], "up"))
    assert d.outcome.value == "corner"
    assert explore_range(CHAIN, mpq(3, 2), mpq(2), "up", {EXIT}, cap=600,
                         limits=LIMITS).found["status"] == EXIT
