"""The rule form of a long itinerary: the expander on hand-made tables, and its size."""

from __future__ import annotations

import itertools
import json

import pytest
import sympy
from gmpy2 import mpq

from solver.answer import decision_json
from solver.engine import EntranceStart, run
from solver.engine.blocks import expand, itinerary_json, itinerary_members, shared_blocks
from solver.engine.itinerary import Itinerary, ItineraryBuilder, Run
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy

F, B = "forward", "backward"


def test_expander_on_hand_made_rules():
    rules = [
        [[1, F], [1, B]],                                  # 0: a bounce back in pipe 1
        [{"rule": 0, "shift": 0}, [2, F]],                 # 1: rule 0, then pipe 2
        [[[{"rule": 1, "shift": 0}], 3, 2]],               # 2: rule 1 three times, 2 on
    ]
    runs = [[[[5, F], {"rule": 2, "shift": 10}, {"rule": 0, "shift": -3}], 1, 0],
            [[[7, F]], 2, 1]]
    assert list(expand(runs, rules)) == [
        (5, F), (11, F), (11, B), (12, F), (13, F), (13, B), (14, F),
        (15, F), (15, B), (16, F), (-2, F), (-2, B), (7, F), (8, F)]


def test_expander_without_rules_reads_the_run_form():
    runs = [[[[1, F], [[[2, F], [2, B]], 2, 3]], 2, 1]]
    assert list(expand(runs)) == [(1, F), (2, F), (2, B), (5, F), (5, B),
                                  (2, F), (3, F), (3, B), (6, F), (6, B)]


def test_an_unknown_rule_is_an_index_error():
    with pytest.raises(IndexError):
        list(expand([{"rule": 1, "shift": 0}], [[[1, F]]]))


def _itinerary(legs) -> Itinerary:
    b = ItineraryBuilder()
    for leg in legs:
        b.visit(leg)
    return b.build()


def _fibonacci(n: int) -> str:
    a, b = "a", "ab"
    while len(b) < n:
        a, b = b, b + a
    return b[:n]


def test_a_sturmian_word_has_a_logarithmic_grammar():
    """The Fibonacci word's letters as legs climbing a staircase (``a``: one pipe on, ``b``:
    one pipe on and back): 82,918 legs, 18 rules, the same legs."""
    legs = []
    for seg, letter in enumerate(_fibonacci(60_000), start=1):
        legs.append((seg, F))
        if letter == "b":
            legs.append((seg, B))
    it = _itinerary(legs)
    runs, rules = shared_blocks(it)
    assert list(expand(runs, rules)) == legs
    assert len(rules) < 40                          # 18 today
    assert len(json.dumps([runs, rules])) < 4_000 < len(json.dumps(it.runs_json())) // 100


def test_rules_are_taken_only_when_smaller():
    periodic = ItineraryBuilder()
    periodic.repeat([(1, F), (1, B)], 10**6, 1)
    answer = itinerary_json(periodic.build())      # a few items: the run form as it is
    assert "itinerary_rules" not in answer
    assert answer["itinerary_runs"] == periodic.build().runs_json()
    assert answer["itinerary_length"] == 2 * 10**6
    legs = [(j, F if j % 2 else B) for j in range(1, 30_001)]
    answer = itinerary_json(Itinerary([Run(legs, 1, 0)]))   # 30,000 plain legs: one block
    assert answer["itinerary_runs"] == [[[[[[1, F], [2, B]], 15_000, 2]], 1, 0]]
    assert answer["itinerary_rules"] == []
    assert list(expand(answer["itinerary_runs"], answer["itinerary_rules"])) == legs


@pytest.mark.slow
def test_the_cube_root_staircase_answer_is_small():
    """The 2**(1/3) staircase of issue 12 (k = 8000, lengths 5/2, 3/2): 121,516 legs, and
    an answer of about 12 KB (2.2 MB in the run form alone).

    Slow (2.5 s): ``make test-fast`` has the same staircase at k = 300 in the accelerated
    engine (tests/property/test_accelerate.py), and the long answers' compression on the
    122,600 legs below and on the Fibonacci word above."""
    s, field = from_sympy(sympy.sympify("2**(1/3)"))
    chain = Chain.build([mpq(5, 2) if j % 2 == 0 else mpq(3, 2) for j in range(8000)],
                        ["left" if j % 2 == 0 else "right" for j in range(7999)], "end")
    got = run(chain, EntranceStart(as_number(mpq(1, 2), field), s, "up"))
    assert isinstance(got.itinerary, Itinerary)
    answer = decision_json(got)
    assert answer["itinerary"] is None
    assert len(json.dumps(answer)) < 40_000
    legs = expand(answer["itinerary_runs"], answer["itinerary_rules"])
    assert list(itertools.islice(legs, 30)) == list(got.itinerary[:30])
    assert sum(1 for _ in legs) + 30 == answer["itinerary_length"] == len(got.itinerary)
    assert list(expand(answer["itinerary_runs"], answer["itinerary_rules"])) == \
        list(got.itinerary)


def test_a_long_itinerary_of_the_reference_engine_is_sent_the_same_way():
    """The step-by-step engine's plain tuple of 122,600 legs (the k=100 staircase at slope
    1/1000) is not sent as a 1.7 MB list: the answer's shape does not depend on the engine."""
    chain = Chain.build([mpq(2)] * 100, ["left" if j % 2 == 0 else "right" for j in range(99)],
                        "end")
    ref = run(chain, EntranceStart(mpq(1, 3), mpq(1, 1000), "up"), accelerate=False)
    assert isinstance(ref.itinerary, tuple)
    assert len(ref.itinerary) == 122_600
    answer = decision_json(ref)
    assert answer["itinerary"] is None
    assert answer["itinerary_length"] == 122_600
    assert len(json.dumps(answer)) < 20_000
    assert list(expand(answer["itinerary_runs"], answer["itinerary_rules"])) == \
        list(ref.itinerary)


def test_itinerary_members_keep_short_lists_plain():
    legs = tuple((j, F) for j in range(1, 10_001))
    assert itinerary_members(legs) == {"itinerary": [[j, F] for j in range(1, 10_001)]}
    longer = (*legs, (10_001, B))
    out = itinerary_members(longer)
    assert out["itinerary"] is None
    assert out["itinerary_length"] == 10_001
    assert list(expand(out["itinerary_runs"], out.get("itinerary_rules", []))) == \
        list(longer)
