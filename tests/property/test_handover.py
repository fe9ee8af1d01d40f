"""The accelerated engine's hand-over to the decision by induction ("Handing over" in
solver/engine/accelerate/loop.py): with the threshold forced low, every answer is still
the step-by-step engine's, field by field, and the hand-over does happen."""

from __future__ import annotations

from contextlib import contextmanager

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, Outcome, run
from solver.engine.accelerate import loop, run_accelerated
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.property.test_induction import same_itinerary


@contextmanager
def early(steps=3):
    """The hand-over after ``steps`` exact steps instead of thousands."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(loop, "_HANDOVER", steps)
        yield


def _staircase(k, pattern):
    lengths = [mpq(pattern[j % len(pattern)]) for j in range(k)]
    return Chain.build(lengths, ["left" if j % 2 == 0 else "right" for j in range(k - 1)], "end")


def _agree(chain, start, stats):
    ref = run(chain, start, budget=400_000, accelerate=False)
    with early():
        got = run_accelerated(chain, start, budget=400_000, trace_cap=None, stats=stats)
    if ref.outcome is Outcome.UNDECIDED:
        return
    assert (got.outcome, got.bounces, got.at, got.crossings) == \
        (ref.outcome, ref.bounces, ref.at, ref.crossings)
    same_itinerary(got.itinerary, ref.itinerary)


@settings(max_examples=examples(150, fast=10), deadline=None)
@given(st.integers(2, 30), st.sampled_from([(2,), (mpq(3, 2), 3), (mpq(5, 2), mpq(3, 2))]),
       st.sampled_from(["1/97", "3/400", "sqrt(2)/100", "(1+sqrt(2))/10", "2**(1/3)/10",
                        "(sqrt(5)-1)/20"]),
       st.integers(1, 39), st.sampled_from(["up", "down"]))
def test_answers_with_an_early_hand_over_are_the_reference(k, pattern, slope_text, y40,
                                                           heading):
    slope, field = from_sympy(sympy.sympify(slope_text))
    start = EntranceStart(as_number(mpq(y40, 40), field), slope, heading)
    _agree(_staircase(k, pattern), start, {})


def test_the_hand_over_happens():
    """An explicit long motion at one scale: the induction answers it."""
    stats: dict[str, int] = {}
    slope, field = from_sympy((sympy.sqrt(5) - 1) / 20)
    _agree(_staircase(12, (mpq(3, 2), 3)), EntranceStart(as_number(mpq(1, 2), field), slope),
           stats)
    assert stats.get("induction") == 1
    assert stats["induction_batches"] > 0
