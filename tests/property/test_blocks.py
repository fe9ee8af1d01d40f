"""Shared blocks (solver/engine/blocks.py): the rule form expands to the plain itinerary.

Every accelerated answer is taken in run form here (``FLAT_ITINERARY_MAX`` set to 0) and
compressed to rules whatever its length (``SHARE_FROM`` set to 0), then expanded by this
file's own reader of docs/model.md's definition and compared with the itinerary of the
step-by-step reference engine (``run(..., accelerate=False)``), rational and algebraic
slopes alike.
"""

from __future__ import annotations

import json
from fractions import Fraction
from unittest import mock

import sympy
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.answer import decision_json
from solver.engine import EntranceStart, Outcome, blocks, run
from solver.engine.accelerate import answers, run_accelerated
from solver.engine.blocks import shared_blocks
from solver.engine.itinerary import Itinerary, ItineraryBuilder
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.chains import SURDS, chains, surd_expr
from tests.property.test_accelerate import _build, builder_ops, legs_st

SLOPES = ["2**(1/3)", "sqrt(2)", "1+sqrt(2)", "tan(pi/7)", "(1+sqrt(5))/2", "3**(1/3)/10"]


def expand(items, rules, off=0):
    """The plain legs of items (legs, runs ``[items, m, shift]``, rule references)."""
    out = []
    for item in items:
        if isinstance(item, dict):
            assert set(item) == {"rule", "shift"}
            out += expand(rules[item["rule"]], rules, off + item["shift"])
        elif isinstance(item[0], int):
            out.append((item[0] + off, item[1]))
        else:
            body, m, shift = item
            for j in range(m):
                out += expand(body, rules, off + j * shift)
    return out


def assert_rules_expand(it: Itinerary, want) -> None:
    runs, rules = shared_blocks(it)
    assert len(runs) == 1
    assert runs[0][1:] == [1, 0]
    for i, rule in enumerate(rules):     # a rule refers to earlier rules only
        text = json.dumps(rule)
        assert all(f'"rule": {j},' not in text for j in range(i, len(rules)))
    assert expand(runs, rules) == list(want)


def decide_both(chain, start, budget):
    ref = run(chain, start, budget=budget, accelerate=False)
    with mock.patch.object(answers, "FLAT_ITINERARY_MAX", 0):
        got = run_accelerated(chain, start, budget=budget, trace_cap=None)
    return ref, got


def check(chain, start, budget=20_000):
    ref, got = decide_both(chain, start, budget)
    if got.outcome is Outcome.UNDECIDED or ref.outcome is Outcome.UNDECIDED:
        return
    assert isinstance(got.itinerary, Itinerary)
    assert_rules_expand(got.itinerary, ref.itinerary)
    with mock.patch.object(blocks, "SHARE_FROM", 0):
        answer = decision_json(got)      # the served form, rules or not
    assert answer["itinerary_length"] == len(ref.itinerary)
    assert expand(answer["itinerary_runs"], answer.get("itinerary_rules", [])) == \
        list(ref.itinerary)


@st.composite
def any_slope(draw):
    """A rational ``p/q`` (small or large), a surd, or a higher-degree algebraic slope."""
    kind = draw(st.integers(0, 3))
    if kind == 0:
        expr = sympy.Rational(draw(st.integers(1, 9)), draw(st.integers(1, 400)))
    elif kind == 1:
        expr = surd_expr(*draw(st.sampled_from(SURDS)))
    else:
        expr = sympy.sympify(draw(st.sampled_from(SLOPES)))
    if draw(st.booleans()):
        expr = 1 / expr
    return sympy.nsimplify(expr) if expr.is_Rational else expr


@settings(max_examples=examples(1500, fast=12), deadline=None)
@given(chains(), any_slope(), st.fractions(0, 1, max_denominator=40),
       st.sampled_from(["up", "down"]))
def test_rules_expand_to_the_reference_itinerary(chain, slope_expr, y0, heading):
    if not 0 < y0 < 1:
        return
    slope, field = from_sympy(slope_expr)
    check(chain, EntranceStart(as_number(mpq(y0), field), slope, heading))


@settings(max_examples=examples(600, fast=6), deadline=None)
@given(st.integers(5, 400), st.sampled_from([(mpq(5, 2), mpq(3, 2)), (mpq(3, 2), mpq(3)),
                                              (mpq(2),), (mpq(2), mpq(3), mpq(5, 2))]),
       st.sampled_from([*SLOPES, "1/7", "2/301", "13/5"]), st.booleans(),
       st.fractions(Fraction(1, 20), Fraction(19, 20), max_denominator=20),
       st.sampled_from(["up", "down"]))
def test_long_staircases_expand(k, pattern, slope_text, zigzag, y0, heading):
    """Staircases and zigzags, where the itinerary is long and quasi-periodic."""
    turns = ["left" if (j % 2 == 0) != (zigzag and j % 4 >= 2) else "right"
             for j in range(k - 1)]
    chain = Chain.build([pattern[j % len(pattern)] for j in range(k)], turns, "end")
    slope, field = from_sympy(sympy.sympify(slope_text))
    check(chain, EntranceStart(as_number(mpq(y0), field), slope, heading))


@settings(max_examples=examples(1500, fast=12), deadline=None)
@given(st.lists(legs_st, max_size=3), builder_ops(depth=3), st.integers(1, 6))
def test_rules_expand_built_itineraries(prefix, ops, times):
    """Random nested runs and visits, as the engine builds them, repeated and shifted."""
    b = ItineraryBuilder()
    for leg in prefix:
        b.visit(leg)
    for j in range(times):
        _build([("n", ops, 1 + j % 3, j - 2)], b)
    it = b.build()
    assert_rules_expand(it, list(it))
