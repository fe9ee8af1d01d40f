"""Chain validation names the field; the polygon is the one SPEC.md describes."""

from __future__ import annotations

import pytest
from gmpy2 import mpq

from solver.errors import InvalidChain, SelfIntersection
from solver.geometry import Chain
from solver.spec import parse_spec


def q(*xs):
    return [mpq(x) for x in xs]


def test_spec_example_polygon():
    chain = Chain.build(q(5, 3), ["right"], "end")
    assert chain.polygon == ((0, 0), (4, 0), (4, -3), (5, -3), (5, 1), (0, 1))
    assert chain.openings[1] == ((4, -3), (5, -3))


def test_side_exit_window():
    chain = Chain.build(q(5), [], "right")
    assert chain.openings[1] == ((4, 0), (5, 0))


@pytest.mark.parametrize(("lengths", "turns", "exit_", "field"), [
    (["5", "1/2"], ["left"], "end", ""),
    (["1/2", "3"], ["left"], "end", "chain.lengths[0]"),
    (["5", "1/2"], ["left"], "right", "chain.lengths[1]"),
    (["5", "0"], ["left"], "end", "chain.lengths[1]"),
    (["5", "3"], ["up"], "end", "chain.turns[0]"),
    (["5", "3"], [], "end", "chain.turns"),
    (["5"], [], "top", "chain.exit"),
    ([], [], "end", "chain.lengths"),
])
def test_bad_chains_name_the_field(lengths, turns, exit_, field):
    spec = {"chain": {"lengths": lengths, "turns": turns, "exit": exit_},
            "start": {"y0": "1/2", "slope": "1"}}
    if field == "":
        parse_spec(spec)
        return
    with pytest.raises(InvalidChain) as info:
        parse_spec(spec)
    assert info.value.field == field


def test_self_intersection_names_the_segments():
    with pytest.raises(SelfIntersection) as info:
        Chain.build(q(3, 3, 3, 3), ["left", "left", "left"], "end")
    assert info.value.segments == (1, 4)
    assert "R1" in info.value.message
    assert "R4" in info.value.message


def test_u_turn_through_a_unit_segment_touches_itself():
    with pytest.raises(SelfIntersection):
        Chain.build(q(5, 1, 3), ["left", "left"], "end")


def test_s_bend_through_a_unit_segment_is_simple():
    chain = Chain.build(q(3, 2, 1, 3), ["right", "left", "right"], "end")
    assert len(set(chain.polygon)) == len(chain.polygon)
