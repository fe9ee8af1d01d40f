"""The atlas on hand-checked chains: exact lines, areas, budgets, JSON and validation."""

from __future__ import annotations

import json
from fractions import Fraction

import pytest
from gmpy2 import mpq

import solver.atlas
from solver.atlas import atlas, atlas_json, guarantee, guarantee_json
from solver.errors import InvalidInput
from solver.geometry import Chain
from solver.partition import partition
from tests.atlas_checks import check_atlas, check_slice

CHAIN = Chain.build([mpq(5), mpq(3), mpq(4)], ["right", "left"])


def test_exports_are_pinned():
    assert solver.atlas.__all__ == sorted(solver.atlas.__all__)
    assert set(solver.atlas.__all__) == {
        "Atlas", "Guarantee", "SlopeInterval", "atlas", "atlas_json", "guarantee",
        "guarantee_json", "slice_at"}


def test_issue_lines_are_cell_boundaries():
    # the issue measured y0 = 4 - 6u, 6 - 9u, 9 - 13u at slopes 151/100 .. 153/100
    at = atlas(CHAIN, "up", slopes=("151/100", "153/100"))
    lines = {e.line for e in at.edges}
    for a, c in ((4, 6), (6, 9), (9, 13)):
        assert (mpq(-a), mpq(1), mpq(c)) in lines  # -a + y0 + c*u = 0
    check_atlas(at, points_per_cell=20)
    for s in ("151/100", "152/100", "153/100"):
        assert check_slice(at, s)
        heights = {pt.y0 for pt in partition(CHAIN, mpq(s)).points}
        u = 1 / mpq(s)
        assert {4 - 6 * u, 6 - 9 * u, 9 - 13 * u} <= heights


def test_wide_range_is_exact_and_agrees_with_partition():
    at = atlas(CHAIN, "up", slopes=("1", "4"))
    assert at.complete
    assert check_atlas(at) > 100
    for s in ("1", "7/6", "3/2", "2", "5/2", "13/9", "4"):
        assert check_slice(at, s)


def test_budget_leaves_exact_undecided_area():
    at = atlas(CHAIN, "up", slopes=("1/2", "1"), budget=40)
    assert not at.complete
    assert at.reason == "cells"
    assert len(at.cells) == 40
    assert 0 < at.areas["undecided"] < at.total_area
    check_atlas(at)


def test_guarantee_single_pipe():
    pipe = Chain.build([mpq(5)], [], "right")
    g = guarantee(pipe, "up", slopes=("1/2", "3"))
    ex = g.sets["exit"]
    # each guaranteed slope really lets every height of the partition exit
    for iv in ex:
        for s in {iv.lo, iv.hi, (iv.lo + iv.hi) / 2}:
            p = partition(pipe, s)
            assert {i.outcome.value for i in p.intervals} == {"exit"}
            assert {q.decision.outcome.value for q in p.points} <= {"exit", "corner"}
    # and a slope outside the set does not
    p = partition(pipe, mpq(5, 2))
    assert "returned" in {i.outcome.value for i in p.intervals}
    assert g.max_exit_measure == 1
    assert g.max_attained


def test_guarantee_maximum_is_a_real_maximum():
    g = guarantee(CHAIN, "up", slopes=("1", "4"))
    best = g.max_exit_measure
    for s in ("1", "9/8", "5/4", "3/2", "2", "3", "4", "17/5"):
        p = partition(CHAIN, mpq(s))
        assert p.measure.get("exit", 0) <= best
    iv = g.argmax[0]
    assert partition(CHAIN, iv.lo).measure.get("exit") == best


def test_json_is_exact_text():
    at = atlas(CHAIN, "up", slopes=("3/2", "2"))
    j = json.loads(json.dumps(atlas_json(at)))
    total = sum(Fraction(c["area"]) for c in j["cells"])
    assert total == Fraction(j["area"]["total"]) == Fraction(2, 3) - Fraction(1, 2)
    assert all("/" in v or v.lstrip("-").isdigit() for c in j["cells"] for p in c["vertices"]
               for v in p)
    g = json.loads(json.dumps(guarantee_json(guarantee(CHAIN, slopes=("3/2", "2"), atlas_=at))))
    assert set(g["slopes"]) == {"exit", "never_returns", "never_corner"}


@pytest.mark.parametrize(("kw", "field"), [
    ({"slopes": ("2", "1")}, "slopes"),
    ({"slopes": ("0", "1")}, "slopes"),
    ({"slopes": ("x", "1")}, "slopes[0]"),
    ({"slopes": ("1",)}, "slopes"),
    ({"slopes": ("1", "2"), "budget": 0}, "budget"),
])
def test_validation_names_the_field(kw, field):
    with pytest.raises(InvalidInput) as e:
        atlas(CHAIN, "up", **kw)
    assert e.value.field == field


def test_heading_is_validated():
    with pytest.raises(InvalidInput):
        atlas(CHAIN, "sideways", slopes=("1", "2"))


def test_guarantee_with_a_budget_names_undecided_slopes():
    g = guarantee(CHAIN, "up", slopes=("1/2", "1"), budget=40)
    assert g.undecided
    for iv in g.sets["exit"]:
        for s in {iv.lo, iv.hi}:
            p = partition(CHAIN, s)
            assert {i.outcome.value for i in p.intervals} == {"exit"}
    undecided = {(iv.lo, iv.hi) for iv in g.undecided}
    assert not undecided & {(iv.lo, iv.hi) for iv in g.sets["exit"]}


def test_an_algebraic_range_end_is_read_exactly_and_one_of_higher_degree_named():
    from solver.errors import InvalidNumber
    from solver.numbers import as_rational
    from solver.query import parse_query

    spec = {"chain": {"lengths": ["5"]}, "start": {"heading": "up"}}
    q = parse_query({"spec": spec, "slopes": "1:sqrt(2)"}, kind="guarantee")
    assert q.slopes[0] == 1
    assert as_rational(q.slopes[1]) is None
    assert q.slopes[1] * q.slopes[1] == 2
    with pytest.raises(InvalidNumber) as exc:
        parse_query({"spec": spec, "slopes": "1:cbrt(2)"}, kind="guarantee")
    assert exc.value.field == "slopes[1]"
    assert "degree" in str(exc.value)