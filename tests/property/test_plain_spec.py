"""The plain entrance spec read directly (:func:`solver.query.plain_entrance_spec`) is
:func:`solver.spec.parse_spec`'s.

Random bodies near the plain shape (plain and other number texts, integers, nulls, a
heading that is not one, extra or missing members, chains that are valid, invalid or not
plain): wherever the direct reader answers, its spec equals ``parse_spec``'s field by field;
where ``parse_spec`` raises, the direct reader gives up (None) or raises the same error,
with the same field; and ``parse_query`` answers the same either way.
"""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from solver.errors import PipeError
from solver.query import parse_query, plain_entrance_spec
from solver.spec import parse_spec
from tests.budget import examples

NUMBERS = st.one_of(
    st.sampled_from(["1/3", "2/3", "1/2", " 1/4 ", "0.25", "0.5", "-1/3", "0", "1", "3", "3/7",
                     "7/3", "1/0", "0/4", "4/4", "5/4", "-3/7", "0.999", "1e-3", "1/3+1/4",
                     "sqrt(2)", "(1+sqrt(5))/2", "", " ", "1" * 61 + "/" + "3" * 62,
                     "1/" + "9" * 60, "0." + "1" * 60, "01/3", "+1/3", "1//3"]),
    st.fractions(-2, 3, max_denominator=99992).map(str),
    st.integers(-2, 3), st.none(), st.floats(0, 2), st.booleans())
HEADING = st.sampled_from(["up", "down", "left", "", None, 1, True, "UP"])
CHAINS = st.sampled_from([
    {"lengths": ["35/11", "23/5", "73/10", "59/9", "7/5"],
     "turns": ["right", "left", "right", "right"], "exit": "end"},
    {"lengths": ["5", "3"], "turns": ["right"]},
    {"lengths": ["5"], "exit": "right"},
    {"lengths": [5, "3"], "turns": ["left"], "exit": "left"},
    {"lengths": ["1/2", "3"], "turns": ["left"]},           # a short junction: an error
    {"lengths": ["5", "3"], "turns": []},                   # a turn missing
    {"lengths": ["5", "3"], "turns": ["up"]},
    {"lengths": ["5", "3"], "turns": ["right"], "joints": ["square"]},  # not plain
    {"lengths": ["5", "3"], "turns": ["right"], "exit": None},
    {"lengths": [True]}, {"lengths": "5"}, None, 5,
])
MEMBERS = ("y0", "slope", "heading", "angle", "point")


@st.composite
def bodies(draw):
    start = {}
    for name in MEMBERS:
        if draw(st.integers(0, 9)) < (8 if name in ("y0", "slope") else 3 if
                                      name == "heading" else 1):
            start[name] = draw(HEADING if name == "heading" else NUMBERS)
    body = {"chain": draw(CHAINS), "start": start}
    extra = draw(st.integers(0, 19))
    if extra == 0:
        body["network"] = {}
    elif extra == 1:
        del body["start"]
    elif extra == 2:
        body["start"] = draw(NUMBERS)
    return body


def outcome(fn, *args, **kw):
    try:
        return "ok", fn(*args, **kw)
    except PipeError as exc:
        return "error", (type(exc).__name__, exc.as_dict())


@settings(max_examples=examples(3000, fast=100), deadline=None)
@given(bodies())
def test_the_direct_reader_is_parse_specs(body):
    got = outcome(plain_entrance_spec, body)
    want = outcome(parse_spec, body, joints=True)
    if got == ("ok", None):
        pass  # not plain: parse_spec's answer or error stands
    else:
        assert got == want
    kind, query = outcome(parse_query, body, kind="decide")
    assert kind == want[0]
    assert (query.spec if kind == "ok" else query) == want[1]


def test_the_common_body_is_read_directly():
    """The reader applies where it is meant to (else the test above compares nothing)."""
    body = {"chain": {"lengths": ["35/11", "23/5", "73/10", "59/9", "7/5"],
                      "turns": ["right", "left", "right", "right"], "exit": "end"},
            "start": {"y0": "17/99992", "slope": "3/7", "heading": "up"}}
    spec = plain_entrance_spec(body)
    assert spec is not None
    assert spec == parse_spec(body, joints=True)
    assert plain_entrance_spec({**body, "start": {"y0": "17/99992", "slope": "3/7"}}) == \
        parse_spec({**body, "start": {"y0": "17/99992", "slope": "3/7"}})
