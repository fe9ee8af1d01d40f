"""Targets: parsing, the verdict on one task, witnesses, and the claim-target registry."""

from __future__ import annotations

import pickle
from fractions import Fraction

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import given
from hypothesis import strategies as st

from solver.engine import Outcome
from solver.errors import InvalidInput
from solver.geometry import Chain
from solver.numbers.exact import from_sympy
from sweeps import (
    Status,
    TargetKind,
    evaluate,
    parse_target,
    register,
    registered,
    simplest_between,
    unregister,
)
from sweeps import targets as targets_module

PIPE5 = Chain.build([mpq(5)], [], "right")  # the paper's single pipe, SPEC.md worked cases


def _slope(text):
    return from_sympy(sympy.sympify(text))[0]


@pytest.mark.parametrize(("text", "canonical", "kind"), [
    ("some-y0:returned", "some-y0:returned", TargetKind.SOME_Y0),
    ("all-y0:exit", "all-y0:exit", TargetKind.ALL_Y0),
    ("not-all-y0:exit", "not-all-y0:exit", TargetKind.NOT_ALL_Y0),
    ("corner-at:1/2", "y0:1/2:corner", TargetKind.AT_Y0),
    ("y0:0.25:returned", "y0:1/4:returned", TargetKind.AT_Y0),
])
def test_parse_target(text, canonical, kind):
    target = parse_target(text)
    assert (target.text, target.kind) == (canonical, kind)
    assert parse_target(target.text) == target


@pytest.mark.parametrize("text", ["some-y0:escaped", "y0:1:exit", "y0:1/2", "corner-at:",
                                  "corner-at:__import__('os')", "every-y0:exit", "claim:"])
def test_bad_targets_name_the_field(text):
    with pytest.raises(InvalidInput) as info:
        parse_target(text)
    assert info.value.field == "target"


@pytest.mark.parametrize(("slope", "target", "status", "y0", "outcome"), [
    ("1", "all-y0:exit", Status.HIT, mpq(1, 2), Outcome.EXIT),
    ("1", "not-all-y0:exit", Status.MISS, None, None),
    ("1", "y0:1/2:exit", Status.HIT, mpq(1, 2), Outcome.EXIT),
    ("2", "corner-at:1/2", Status.HIT, mpq(1, 2), Outcome.CORNER),
    ("5/2", "y0:1/2:returned", Status.HIT, mpq(1, 2), Outcome.RETURNED),
    ("5/2", "some-y0:returned", Status.HIT, mpq(1, 2), Outcome.RETURNED),   # in (2/5, 1)
    ("5/2", "not-all-y0:exit", Status.HIT, mpq(1, 2), Outcome.RETURNED),    # interval first
    ("5/2", "some-y0:corner", Status.HIT, mpq(2, 5), Outcome.CORNER),       # a single height
    ("3", "some-y0:corner", Status.HIT, mpq(1, 3), Outcome.CORNER),
    ("3", "all-y0:exit", Status.MISS, None, None),
    ("sqrt(2)", "some-y0:corner", Status.NO_RATIONAL_WITNESS, None, None),
    ("sqrt(2)", "some-y0:returned", Status.MISS, None, None),
])
def test_verdicts_on_the_single_pipe(slope, target, status, y0, outcome):
    f = evaluate(parse_target(target), PIPE5, _slope(slope), "up", budget=1000)
    assert (f.status, f.y0, f.outcome) == (status, y0, outcome)


def test_interval_witness_carries_the_interval_and_the_measure():
    f = evaluate(parse_target("some-y0:returned"), PIPE5, _slope("5/2"), "up")
    assert f.found == {"interval": ["2/5", "1"], "measure": {"exit": "2/5", "returned": "3/5"}}


def test_a_budget_that_runs_out_is_undecided_not_a_miss():
    chain = Chain.build([mpq(40), mpq(30), mpq(50)], ["right", "left"], "end")
    slope = _slope("sqrt(2)/50")
    for text in ("some-y0:returned", "all-y0:exit", "y0:1/3:exit"):
        assert evaluate(parse_target(text), chain, slope, "up", budget=1).status \
            is Status.UNDECIDED
    assert evaluate(parse_target("some-y0:undecided"), chain, slope, "up", budget=1).status \
        is Status.HIT


@given(st.fractions(0, 5, max_denominator=40), st.fractions(0, 5, max_denominator=40))
def test_simplest_between_is_inside_and_has_the_least_denominator(a, b):
    lo, hi = min(a, b), max(a, b)
    if lo == hi:
        return
    x = simplest_between(mpq(lo.numerator, lo.denominator), mpq(hi.numerator, hi.denominator))
    assert lo < Fraction(int(x.numerator), int(x.denominator)) < hi
    for q in range(1, int(x.denominator)):
        p = lo.numerator * q // lo.denominator + 1  # the least p with p/q > lo
        assert not Fraction(p, q) < hi


def test_simplest_between_algebraic_ends():
    lo = _slope("sqrt(2)") - 1   # 0.4142...
    assert simplest_between(lo, lo + mpq(1, 100)) == mpq(5, 12)
    assert simplest_between(lo * 0, lo) == mpq(1, 3)


def _fake_check(chain, slope, heading):
    """A module-level claim check (it travels to worker processes by pickle)."""
    if slope == 5 / mpq(2):
        return {"y0": "1/2", "outcome": "returned", "note": "from the fake claim"}
    return None


@pytest.fixture
def empty_registry(monkeypatch):
    monkeypatch.setattr(targets_module, "_CLAIMS", {})


def test_claim_targets_need_a_registered_check(empty_registry):
    with pytest.raises(InvalidInput, match="registered") as info:
        parse_target("claim:returns")
    assert info.value.field == "target"


def test_claim_targets_use_the_registered_check(empty_registry):
    register("returns", _fake_check)
    assert registered() == ("returns",)
    target = parse_target("claim:returns")
    with pytest.raises(InvalidInput, match="unknown claim 'nope' \\(one of returns\\)"):
        parse_target("claim:nope")
    hit = evaluate(target, PIPE5, _slope("5/2"), "up")
    assert (hit.status, hit.y0, hit.outcome, hit.found) == (
        Status.HIT, mpq(1, 2), Outcome.RETURNED, {"note": "from the fake claim"})
    assert evaluate(target, PIPE5, _slope("1"), "up").status is Status.MISS
    unregister("returns")
    assert registered() == ()


def test_a_parsed_claim_target_carries_its_check_to_a_worker(empty_registry):
    register("returns", _fake_check)
    target = pickle.loads(pickle.dumps(parse_target("claim:returns")))
    unregister("returns")  # a spawned worker has an empty registry too
    assert target.check is _fake_check
    assert evaluate(target, PIPE5, _slope("5/2"), "up").status is Status.HIT


def test_register_refuses_what_is_not_a_check(empty_registry):
    with pytest.raises(TypeError):
        register("", _fake_check)
    with pytest.raises(TypeError):
        register("returns", "not callable")


def test_the_cli_registers_the_claims_of_proofs_check(empty_registry):
    from cli.commands.search import register_claim_targets
    from proofs_check.api import search_target

    register_claim_targets()
    assert "thm:pi4_chain" in registered()
    assert targets_module.claim_function("thm:pi4_chain") is search_target("thm:pi4_chain")
