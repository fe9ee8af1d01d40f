"""The step-growth benchmark's counts (bench/step_growth.py): what its tables rest on.

``visited`` reads the segments a run visits from the run-length itinerary without
expanding it; here it is compared with the expanded itinerary on random chains and
slopes, long runs (nested runs, shifts) included.  The estimate of nesting over varying
counts (``_cover``) is checked on sequences whose repetitions are known.
"""

from __future__ import annotations

import random

from bench import step_growth as sg
from solver.engine import run
from tests.budget import examples


def test_visited_is_the_expanded_itinerarys_top_segment() -> None:
    rng = random.Random(2026)
    for n in range(examples(40, fast=8)):
        spec = sg.random_chain(rng.choice((3, 5, 8, 20)), rng.randrange(10 ** 6))
        q = rng.choice((10, 1000, 10 ** 5))
        spec["slope"] = f"{rng.randint(1, 3)}/{q + rng.randint(0, 9)}"
        spec["y0"] = f"{rng.randint(1, 99)}/100"
        d = run(sg.chain_of(spec), sg.start_of(spec))
        legs = list(d.itinerary)
        assert sg.visited(d.itinerary) == max(seg for seg, _ in legs), (n, spec)
        assert min(seg for seg, _ in legs) == 1
    # the chain A figures of the issue, in run form (nested runs with shifts)
    spec = sg._with(sg.CHAIN_A, slope="1/1000000000")
    d = run(sg.chain_of(spec), sg.start_of(spec))
    assert not isinstance(d.itinerary, tuple)
    assert sg.visited(d.itinerary) == 4
    assert sg.answer_items(d.itinerary) > len(d.itinerary.runs)


def test_cover_finds_known_repetitions_and_charges_their_logarithm() -> None:
    # a block of 3 tokens 8 times, then 5 unrepeated tokens, then a block of 1 token 5 times
    tokens = ["a", "b", "c"] * 8 + ["u", "v", "w", "x", "y"] + ["z"] * 5
    new, costs, stretches, covered = sg._cover(tokens, [1] * len(tokens))
    assert (stretches, covered) == (2, 24 + 5)
    assert new == [("R", ("a", "b", "c")), "u", "v", "w", "x", "y", ("R", ("z",))]
    assert costs == [3 + 3, 1, 1, 1, 1, 1, 1 + 3]
    # nothing repeats: one token each, no stretch
    plain = list("abcdefg")
    assert sg._cover(plain, [1] * 7) == (plain, [1] * 7, 0, 0)


def test_convergents_are_exact_best_approximations() -> None:
    got = [slope for _label, slope in sg.convergents("sqrt(2)", 10 ** 6)]
    # sqrt(2) = [1; 2, 2, 2, ...]: the convergents p/q, q >= 10
    assert got[:3] == ["17/12", "41/29", "99/70"]
    assert all(abs(int(p) ** 2 - 2 * int(q) ** 2) == 1
               for p, q in (s.split("/") for s in got))
