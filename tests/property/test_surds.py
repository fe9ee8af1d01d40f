"""The quadratic fast path of the parser gives what the sympy path gives, or leaves the text.

Thousands of random texts in one field Q(sqrt(d)) (and some that are not): the fast path
(:func:`solver.numbers.surds.parse_surd`) runs first, so its fields are built without
sympy; then the sympy path (``parse_algebraic`` and ``from_sympy``) must give the equal
number in the same field, the same canonical text and sign, or the same error; and a
spec read either way must decide the same.
"""

from __future__ import annotations

import json
import random
import subprocess
import sys

import pytest
import sympy
from gmpy2 import mpq

import solver.spec
from solver.decide import decide
from solver.errors import InvalidNumber
from solver.numbers.algebraic import Algebraic
from solver.numbers.exact import (
    NumberField,
    _isolating_interval,
    from_sympy,
    is_positive,
    to_text,
)
from solver.numbers.parse import parse_algebraic
from solver.numbers.surds import parse_surd
from solver.spec import parse_spec
from tests.budget import examples

RADICANDS = [2, 3, 5, 6, 7, 10, 13, 30, 1009 * 2, 4093 * 4099]


def _rational(rng: random.Random) -> str:
    return rng.choice([
        str(rng.randint(-9, 9)), f"{rng.randint(-30, 30)}/{rng.randint(1, 12)}",
        f"0.{rng.randint(1, 99)}", "1e-2", str(rng.randint(10**6, 10**9)),
    ])


def _surd(rng: random.Random, d: int) -> str:
    k, m = rng.randint(1, 6), rng.randint(1, 5)
    return rng.choice([
        f"sqrt({d})", f"sqrt({d * k * k})", f"sqrt({d * k * k}/{m * m})",
        f"sqrt({k * k}/{d * m * m})", f"{d}**(1/2)", f"root({d}, 2)", f"{d * k * k}**(3/2)",
        f"{d}**(-1/2)", f"sqrt({_rational(rng).lstrip('-')})",
    ])


def _stranger(rng: random.Random, d: int) -> str:
    """A part that leaves the field, or the fast path (the sympy path decides those)."""
    other = rng.choice([r for r in RADICANDS if r != d])
    return rng.choice([
        f"sqrt({other})", f"sqrt(1+sqrt({d}))", "cbrt(2)", "tan(pi/8)", f"sqrt(-{d})",
        "pi/pi", f"(1+sqrt({d}))**2", f"sqrt({d}-{d})", f"1/(1+sqrt({d}))",
    ])


def _expression(rng: random.Random, d: int, depth: int) -> str:
    roll = rng.random()
    if depth == 0 or roll < 0.3:
        pick = rng.random()
        if pick < 0.4:
            return _rational(rng)
        return _surd(rng, d) if pick < 0.95 else _stranger(rng, d)
    if roll < 0.4:
        return f"-({_expression(rng, d, depth - 1)})"
    if roll < 0.5:
        return f"({_expression(rng, d, depth - 1)})**{rng.choice([0, 1, 2, 3, -1, -2])}"
    op = rng.choice("+-*/")
    return f"({_expression(rng, d, depth - 1)}){op}({_expression(rng, d, depth - 1)})"


def _texts(count: int, seed: int) -> list[str]:
    rng = random.Random(seed)
    return [_expression(rng, rng.choice(RADICANDS), rng.randint(0, 3)) for _ in range(count)]


def _decision(spec: object) -> tuple[object, ...]:
    d = decide(spec, budget=200)
    at = None if d.at is None else tuple(to_text(x) for x in d.at)
    return d.outcome, d.bounces, at, d.crossings, tuple(d.itinerary)


def _compare(text: str, monkeypatch: pytest.MonkeyPatch | None = None) -> str:
    """Check one text; return which path decided it: 'fast', 'fallback' or 'error'."""
    try:
        fast = parse_surd(text, field="start.slope")
        fast_error = None
    except InvalidNumber as exc:
        fast, fast_error = None, str(exc)
    try:
        expr = parse_algebraic(text, field="start.slope")
        slow_error = None
    except InvalidNumber as exc:
        slow_error = str(exc)
    if slow_error is not None:
        assert fast is None
        assert fast_error in (None, slow_error)  # an error is the sympy path's own
        return "error"
    assert fast_error is None
    if fast is None:
        return "fallback"
    value, field = from_sympy(expr)
    assert fast == value, text
    assert (fast.field if isinstance(fast, Algebraic) else None) is field
    assert to_text(fast) == to_text(expr) == to_text(value), text
    assert is_positive(fast) == is_positive(expr)
    return "fast"


@pytest.mark.slow
def test_random_quadratic_texts_agree_with_the_sympy_path():
    seen = {"fast": 0, "fallback": 0, "error": 0}
    for text in _texts(3000, seed=16):
        seen[_compare(text)] += 1
    # neither side is vacuous: most texts take the fast path, some the others
    assert seen["fast"] > 1200, seen
    assert seen["fallback"] > 100, seen
    assert seen["error"] > 10, seen


@pytest.mark.parametrize("text", _texts(examples(150, fast=50), seed=7))
def test_a_sample_agrees_with_the_sympy_path(text):
    _compare(text)


def test_a_field_built_without_sympy_is_the_one_from_sympy_builds():
    d = 4_000_037  # a prime no other test uses: the fast path makes this field first
    fast = parse_surd(f"(3 - sqrt({4 * d}))/7", field="start.slope")
    assert isinstance(fast, Algebraic)
    f = fast.field
    expr = parse_algebraic(f"(3 - sqrt({4 * d}))/7", field="start.slope")
    x = sympy.Symbol("x")
    monic = sympy.Poly(sympy.minimal_polynomial(expr, x), x, domain="QQ").monic()
    coeffs = [mpq(int(c.p), int(c.q)) for c in reversed(monic.all_coeffs())]
    slow = NumberField(expr, coeffs, *_isolating_interval(expr, monic))
    assert (f.minpoly, f.d, f.t0, f.t1) == (slow.minpoly, slow.d, slow.t0, slow.t1)
    assert (f.lo, f.hi) == (slow.lo, slow.hi)  # sympy's interval, found on demand
    assert f.generator == expr
    assert from_sympy(expr)[1] is f


@pytest.mark.parametrize("text", [
    "sqrt(2)+sqrt(3)", "(1+sqrt(2))*(1-sqrt(2))", "sqrt(1+sqrt(2))", "(1+sqrt(2))**2",
    "1/(1+sqrt(2))", "cbrt(2)", "tan(pi/8)", "2**(1/3)", f"sqrt({2**31 + 11})",
    "sqrt(2)*(1+sqrt(2))", f"sqrt(2)*{10**60 - 1}**3",
])
def test_other_texts_are_left_to_the_sympy_path(text):
    assert parse_surd(text, field="start.slope") is None
    parse_algebraic(text, field="start.slope")  # which reads them


@pytest.mark.parametrize("text", ["sqrt(-2)", "sqrt(2)/0", "sqrt(2)**1000", "sqrt(x)", "2**(1/13)"])
def test_a_bad_text_fails_as_on_the_sympy_path(text):
    with pytest.raises(InvalidNumber) as fast:
        parse_surd(text, field="start.slope") or parse_algebraic(text, field="start.slope")
    with pytest.raises(InvalidNumber) as slow:
        parse_algebraic(text, field="start.slope")
    assert str(fast.value) == str(slow.value)


@pytest.mark.parametrize("text", ["sqrt(2)", "1+sqrt(2)", "(1+sqrt(5))/2", "sqrt(8)/3",
                                  "3*sqrt(2)/7 + 1/3", "sqrt(7/3)", "2/sqrt(3)"])
@pytest.mark.parametrize("y0", ["1/3", "3/7"])
def test_a_spec_read_either_way_decides_the_same(text, y0, monkeypatch):
    obj = {"chain": {"lengths": ["5", "3", "2"], "turns": ["right", "left"]},
           "start": {"y0": y0, "slope": text}}
    fast = parse_spec(obj)
    assert isinstance(fast.slope, Algebraic)
    fast_decision = _decision(obj)
    monkeypatch.setattr(solver.spec, "parse_surd", lambda value, field: None)
    slow = parse_spec(obj)
    assert (slow.slope, slow.field, slow.canonical()) == (fast.slope, fast.field, fast.canonical())
    assert _decision(obj) == fast_decision


@pytest.mark.processes
@pytest.mark.parametrize("text", ["1+sqrt(2)", "sqrt(8)/3"])
def test_a_quadratic_decide_loads_no_sympy(tmp_path, text):
    path = tmp_path / "spec.json"
    path.write_text(json.dumps({"chain": {"lengths": ["5", "3"], "turns": ["right"]},
                                "start": {"y0": "1/3", "slope": text}}))
    probe = ("import sys; from cli.main import main; status = main(['decide', sys.argv[1]]);"
             " assert 'sympy' not in sys.modules, 'loaded'; sys.exit(status)")
    out = subprocess.run([sys.executable, "-c", probe, str(path)], capture_output=True,
                         text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["outcome"] == "exit"
