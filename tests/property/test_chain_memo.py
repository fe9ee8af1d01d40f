"""The per-chain memos of the quick decide (issue 11, throughput) change no answer.

``solver.spec.parse_chain`` remembers the chain of a plain chain object, and
``service.quick.spec_accepted`` whether the HTTP model accepts it; both must conclude
what the uncached reading concludes, error for error, the first time and every later
time, whatever order the chains come in.
"""

from __future__ import annotations

from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from service.quick import _SPEC, spec_accepted
from solver.errors import PipeError
from solver.spec import _read_chain, chain_key, parse_chain

LENGTH = st.sampled_from(["5", "1/2", "7/3", "0", "-1", "1e2", "2.5", " 3 ", "x", "", "9" * 70,
                          3, 1, 0, True, 2.0, None, "sqrt(2)", "(1+2)/3"])
TURN = st.sampled_from(["left", "right", "up", 1, None])
CHAIN = st.fixed_dictionaries(
    {"lengths": st.lists(LENGTH, min_size=0, max_size=5)},
    optional={"turns": st.lists(TURN, max_size=4),
              "exit": st.sampled_from(["end", "left", "right", "middle", 3]),
              "joints": st.just(["square"]), "colour": st.just("red")})
START = st.sampled_from([{"y0": "1/3", "slope": "3/7"}, {"y0": "1/3", "slope": "3/7",
                                                          "heading": "down"},
                         {"y0": "2", "slope": "1"}, {"y0": "1/3", "angle": "pi/5"},
                         {"y0": "1/3"}, {"slope": "1"}, "up", {"point": ["1/2", "1/2"],
                                                               "velocity": ["1", "2"]}])


def _outcome(read: Any, obj: object) -> tuple[str, Any]:
    """What ``read(obj)`` concludes: the chain, or the error's type, field and text."""
    try:
        chain = read(obj, what="")
    except PipeError as exc:
        return "error", (type(exc).__name__, exc.field, str(exc))
    return "chain", chain


def _model_accepts(body: object) -> bool:
    try:
        _SPEC.validate_python(body)
    except ValidationError:
        return False
    return True


@settings(max_examples=60, deadline=None)
@given(st.lists(CHAIN, min_size=1, max_size=6))
def test_parse_chain_remembers_nothing_it_should_not(chains):
    for obj in chains + chains:  # each chain twice: once cold, once remembered
        assert _outcome(parse_chain, obj) == _outcome(_read_chain, obj)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(CHAIN, START), min_size=1, max_size=6))
def test_spec_accepted_is_the_models_answer(pairs):
    bodies: list[object] = [{"chain": c, "start": s} for c, s in pairs]
    bodies += [{"chain": c, "start": s, "extra": 1} for c, s in pairs[:1]]
    bodies += [{"chain": c} for c, _ in pairs[:1]]
    for body in bodies + bodies:
        assert spec_accepted(body) == _model_accepts(body), body


@pytest.mark.parametrize("obj", [{"lengths": ["1"] * 5000}, {"lengths": ["5"], "joints": []},
                                 {"lengths": [True]}, {"lengths": ("5",)}, ["5"]])
def test_what_is_not_remembered(obj):
    assert chain_key(obj) is None


def test_a_remembered_chain_is_the_same_chain():
    obj = {"lengths": ["35/11", "23/5"], "turns": ["right"]}
    assert parse_chain(obj) is parse_chain(dict(obj)) is parse_chain({**obj, "exit": "end"})
