"""``service.decisions.costly_number``'s quick first pass gives the full reading's answer."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from service.decisions import _costly, costly_number
from tests.budget import examples

TEXTS = st.sampled_from(["1/3", "3/7", "", " ", "1//3", "1/3+1/4", "-2", "0.5", "1/0",
                         "sqrt(2)", "(1+sqrt(5))/2", "cbrt(2)", "tan(pi/1000)", "tan(pi/8)",
                         "pi/5", "atan(2)", "2**(1/3)", "x", 3, None])
VALUES = st.one_of(TEXTS, st.lists(TEXTS, max_size=3))


@settings(max_examples=examples(1500), deadline=None)
@given(st.dictionaries(st.sampled_from(["y0", "slope", "angle", "velocity", "point"]), VALUES,
                       max_size=4), st.booleans())
def test_the_quick_pass_answers_as_the_full_reading(start, nested):
    body = {"spec": {"start": start}} if nested else {"start": start}
    where = "spec" if nested else ""
    assert costly_number(body, where) == _costly(body, where, quick=False)


def test_a_costly_slope_is_found_and_a_rational_one_is_not():
    assert costly_number({"start": {"y0": "1/3", "slope": "tan(pi/1000)"}}) == \
        ("start.slope", 1600)
    assert costly_number({"start": {"y0": "1/3", "slope": "1/3+1/4"}}) is None
    assert costly_number({"start": {"slope": "1//3", "angle": "tan(pi/1000)"}}) is None
