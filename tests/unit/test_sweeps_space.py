"""The search space: tasks are a function of (space, index) alone; options are validated."""

from __future__ import annotations

import math

import pytest
from gmpy2 import mpq

import sweeps
from solver.errors import InvalidInput, InvalidNumber
from sweeps import SURDS, StartSlope, make_space, parse_slopes


def _space(**overrides):
    options = {"k": (1, 4), "lengths": (mpq(1, 2), mpq(6)), "denominator": 3,
               "exits": ("end", "left", "right"), "slopes": parse_slopes(["grid:1/2:3:6"]),
               "headings": ("up", "down"), "mode": "random", "seed": 11}
    options.update(overrides)
    return make_space(**options)


def test_public_names_are_pinned():
    assert sweeps.__all__ == [
        "SURDS", "Finding", "Plan", "SearchSpace", "StartSlope", "Status", "StopReason",
        "SweepReport", "Target", "TargetKind", "Task", "TaskResult", "evaluate", "make_space",
        "parse_slopes", "parse_target", "progress_path", "register", "registered", "run_batch",
        "simplest_between", "sweep", "unregister"]


def test_same_seed_same_tasks_in_any_order():
    a, b = _space(), _space()
    forward = [a.task(i) for i in range(60)]
    backward = [b.task(i) for i in reversed(range(60))][::-1]
    assert forward == backward
    assert [t.chain for t in forward] != [_space(seed=12).task(i).chain for i in range(60)]


def test_random_tasks_respect_the_ranges():
    space = _space()
    for i in range(200):
        t = space.task(i)
        assert t.chain is not None, t.rejected
        c = t.chain
        assert 1 <= c.k <= 4
        assert c.exit in ("end", "left", "right")
        for j, length in enumerate(c.lengths):
            assert mpq(1, 2) <= length <= 6
            assert length.denominator <= 3
            if j < c.k - 1 or c.exit != "end":
                assert length >= 1
        assert t.slope in space.slopes
        assert t.heading in ("up", "down")


def test_enumeration_is_the_whole_product_in_order():
    space = _space(k=(1, 3), lengths=(mpq(1, 2), mpq(2)), denominator=2, exits=("end", "left"),
                   slopes=parse_slopes(["1", "sqrt(2)"]), headings=("up",), mode="enumerate")
    # grid 1/2, 1, 3/2, 2 (3 of them >= 1), 2 slopes: k=1: (4 + 3) * 2; k=2: 2*3*(4+3)*2;
    # k=3: 4*9*(4+3)*2
    assert space.size == 14 + 84 + 504
    tasks = [space.task(i) for i in range(space.size)]
    assert tasks[0].chain.as_json() == {"lengths": ["1/2"], "turns": [], "exit": "end"}
    assert [t.slope.text for t in tasks[:2]] == ["1", "sqrt(2)"]
    valid = [(t.chain, t.slope) for t in tasks if t.chain is not None]
    assert len(valid) == len(set(valid))
    rejected = [t for t in tasks if t.chain is None]
    assert rejected
    assert all("overlap or touch" in t.rejected for t in rejected)
    with pytest.raises(IndexError):
        space.task(space.size)


def test_random_space_has_no_end():
    assert _space().size is None


@pytest.mark.parametrize(("options", "field"), [
    ({"k": (0, 2)}, "k"),
    ({"k": (3, 2)}, "k"),
    ({"lengths": (mpq(0), mpq(2))}, "lengths"),
    ({"lengths": (mpq(1, 3), mpq(1, 2)), "denominator": 1}, "lengths"),
    ({"lengths": (mpq(1, 4), mpq(1, 2)), "k": (2, 2)}, "lengths"),
    ({"denominator": 0}, "denominator"),
    ({"exits": ("end", "top")}, "exits"),
    ({"exits": ()}, "exits"),
    ({"headings": ("sideways",)}, "heading"),
    ({"mode": "grid"}, "mode"),
    ({"slopes": ()}, "slopes"),
    ({"lengths": (mpq(1), mpq(10**6)), "denominator": 1000, "mode": "enumerate"}, "lengths"),
])
def test_bad_options_name_their_field(options, field):
    with pytest.raises(InvalidInput) as info:
        _space(**options)
    assert info.value.field == field


def test_slope_specs():
    assert [s.text for s in parse_slopes(["grid:1/4:1:4"])] == ["1/4", "1/2", "3/4", "1"]
    assert [s.text for s in parse_slopes(["grid:2:2:1"])] == ["2"]
    surds = parse_slopes(["surds"])
    assert len(surds) == len(SURDS)
    assert all(s.key == "slope" for s in surds)
    assert "1/2 + sqrt(5)/2" in [s.text for s in surds]
    assert parse_slopes(["angles:pi/8,pi/5"]) == (StartSlope("angle", "pi/8"),
                                                  StartSlope("angle", "pi/5"))
    listed = parse_slopes(["1/2, root(5, 4), 2**(1/3)", "1/2"])
    assert [s.text for s in listed] == ["1/2", "5**(1/4)", "2**(1/3)"]


@pytest.mark.parametrize("spec", ["grid:1:2", "grid:0:1:3", "grid:2:1:3", "grid:1:2:x",
                                  "angles:pi/2", "angles:1/3", "-1", "pi", "tan(1)",
                                  "__import__('os')", "1/2,,2", ""])
def test_bad_slope_specs(spec):
    with pytest.raises(InvalidInput) as info:
        parse_slopes([spec])
    assert info.value.field == "slopes"


def test_slope_text_is_parsed_never_evaluated():
    with pytest.raises(InvalidNumber):
        parse_slopes(["().__class__"])


def test_denominators_are_drawn_only_where_a_length_exists():
    space = _space(lengths=(mpq(3, 2), mpq(3, 2)), denominator=6, k=(1, 1), exits=("end",))
    assert {space.task(i).chain.lengths[0] for i in range(20)} == {mpq(3, 2)}
    assert math.isclose(float(space.task(0).chain.lengths[0]), 1.5)
