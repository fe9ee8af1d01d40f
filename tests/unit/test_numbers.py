"""Exact numbers: certified signs and floors, the quadratic and FLINT representations.

The property tests compare the new representations with the old generic one (power-basis
vectors of mpq, sympy inverses, exact interval refinement), kept in ``tests/old_exact.py``.
"""

from __future__ import annotations

import math
import random

import pytest
import sympy
from gmpy2 import mpq

from solver.decide import decide
from solver.numbers import Algebraic, from_sympy, parse_algebraic, parse_angle, parse_rational
from solver.numbers.certified import certified_sign
from solver.numbers.exact import is_positive, to_text
from solver.numbers.polynomial import Polynomial
from solver.numbers.quadratic import Quadratic
from tests import old_exact
from tests.budget import examples

QUADRATIC = [sympy.sqrt(2), 1 + sympy.sqrt(2), sympy.tan(sympy.pi / 8), sympy.sqrt(3) / 2,
             (1 + sympy.sqrt(5)) / 2]
HIGHER = [2 ** sympy.Rational(1, 3), sympy.tan(sympy.pi / 7)]


class _Counted:
    """Count comparisons of field elements; raise once ``limit`` is passed (so that an
    engine that walks one integer at a time fails here instead of hanging)."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch, limit: int) -> None:
        self.calls, self.limit = 0, limit
        for name in ("__lt__", "__le__", "__gt__", "__ge__"):
            original = getattr(Algebraic, name)
            monkeypatch.setattr(Algebraic, name, self._wrap(original))

    def _wrap(self, original):
        def counted(a, b):
            self.calls += 1
            if self.calls > self.limit:
                raise AssertionError(f"more than {self.limit} comparisons")
            return original(a, b)
        return counted


def _spec(lengths, slope, y0="1/3", turns=("right",), key="slope"):
    return {"chain": {"lengths": list(lengths), "turns": list(turns)},
            "start": {"y0": y0, key: slope}}


# -- regressions ---------------------------------------------------------------------------

def test_tiny_irrational_slope_decides(monkeypatch):
    counter = _Counted(monkeypatch, limit=1000)
    d = decide(_spec(["5", "3"], "sqrt(2)/10**30"))
    assert d.outcome.value == "exit"
    assert d.bounces == 2828427124746190097603377448419
    assert counter.calls < 1000


def test_huge_lengths_cost_a_few_comparisons(monkeypatch):
    big = "0" * 18
    counter = _Counted(monkeypatch, limit=400)
    d = decide(_spec(["400" + big, "300" + big, "500" + big], "sqrt(2)",
                     turns=("right", "left")))
    assert d.outcome.value == "exit"
    assert d.crossings == 2
    assert counter.calls < 400


def test_pi_that_cancels_is_a_rational_slope():
    assert parse_algebraic("pi/pi", field="s") == 1
    assert parse_algebraic("(2*pi)/(4*pi) + sqrt(2)", field="s") == sympy.Rational(1, 2) + \
        sympy.sqrt(2)
    assert decide(_spec(["5", "3"], "pi/pi")) == decide(_spec(["5", "3"], "1"))


def test_atan_angle_is_its_tangent():
    assert parse_angle("atan(2)", field="a") == 2
    assert parse_angle("atan(sqrt(2))", field="a") == sympy.sqrt(2)
    by_angle = decide(_spec(["5", "3"], "atan(2)", key="angle"))
    assert by_angle == decide(_spec(["5", "3"], "2"))


def test_atan_is_still_rejected_in_a_slope_and_inside_an_angle():
    from solver.errors import InvalidNumber

    with pytest.raises(InvalidNumber):
        parse_algebraic("atan(2)", field="s")
    with pytest.raises(InvalidNumber):
        parse_angle("atan(2) + pi/8", field="a")


def test_one_rational_type():
    assert type(parse_rational("0.1", field="x")) is type(mpq(1, 10))
    assert parse_rational("1e-3", field="x") == mpq(1, 1000)


# -- certified signs -----------------------------------------------------------------------

def test_certified_sign_of_near_cancellation():
    p, q = 665857, 470832  # a convergent of sqrt(2): |sqrt(2) - p/q| ~ 1.6e-12
    assert certified_sign(sympy.sqrt(2) - sympy.Rational(p, q)) == -1
    p, q = 1572584048032918633353217, 1111984844349868137938112  # p*p - 2*q*q == 1
    assert certified_sign(sympy.sqrt(2) - sympy.Rational(p, q)) == -1
    assert is_positive(sympy.Rational(p, q) - sympy.sqrt(2))
    assert not is_positive(sympy.sqrt(2) - sympy.Rational(p, q))


def test_certified_sign_never_signs_a_true_zero():
    zero = sympy.Mul(sympy.sqrt(2), sympy.sqrt(2), evaluate=False) - 2
    assert certified_sign(sympy.Add(zero, 0, evaluate=False), max_prec=256) in (None, 0)


@pytest.mark.parametrize("expr", QUADRATIC + HIGHER, ids=str)
def test_floor_and_sign_of_huge_and_tiny_multiples(expr):
    theta, _ = from_sympy(expr)
    value = sympy.N(expr, 120)
    for e in (0, 10, 30, 40, 60):
        for x, exact in ((theta * 10**e, value * 10**e), (theta / 10**e, value / 10**e)):
            n = math.floor(x)
            assert n == int(sympy.floor(exact))
            assert (x - n).sign() == 1
            assert (x - n - 1).sign() == -1


# -- the new representations against the old generic one -----------------------------------

def _old_field(expr):
    _value, field = old_exact.from_sympy(expr)
    return field


def _pairs(expr, rng, count, scale=10**6):
    new_theta, new_field = from_sympy(expr)
    old = _old_field(expr)
    n = new_field.degree
    for _ in range(count):
        cs = [mpq(rng.randint(-scale, scale), rng.randint(1, 1000)) for _ in range(n)]
        if rng.random() < 0.2:
            cs[1:] = [mpq(0)] * (n - 1)
        if n < 3:
            new = sum((c * new_theta**i for i, c in enumerate(cs)), new_field.element(0))
        else:
            new = Polynomial(new_field, _poly(cs))
        yield new, old_exact.Algebraic(old, tuple(cs))


def _poly(cs):
    from flint import fmpq_poly

    from solver.numbers.polynomial import to_fmpq
    return fmpq_poly([to_fmpq(c) for c in cs])


@pytest.mark.parametrize("expr", QUADRATIC, ids=str)
def test_quadratic_agrees_with_generic(expr):
    rng = random.Random(str(expr))
    items = list(_pairs(expr, rng, examples(2000)))
    for j, ((a, a_old), (b, b_old)) in enumerate(zip(items, items[1:] + items[:1])):
        assert isinstance(a, Quadratic)
        assert a.coeffs == a_old.coeffs
        assert a.sign() == a_old.sign()
        assert math.floor(a) == math.floor(a_old)
        assert (a * b).coeffs == (a_old * b_old).coeffs
        assert (a - b).sign() == (a_old - b_old).sign()
        assert (a < b) == (a_old < b_old)
        if j < examples(300):  # the old inverse and text go through sympy: slow
            if a_old.sign():
                assert a.inverse().coeffs == a_old.inverse().coeffs
            assert to_text(a) == old_exact.to_text(a_old)


@pytest.mark.parametrize("expr", HIGHER, ids=str)
def test_flint_fields_agree_with_generic(expr):
    rng = random.Random(str(expr))
    items = list(_pairs(expr, rng, examples(1000)))
    for j, ((a, a_old), (b, b_old)) in enumerate(zip(items, items[1:] + items[:1])):
        assert isinstance(a, Polynomial)
        assert a.coeffs == a_old.coeffs
        assert a.sign() == a_old.sign()
        assert math.floor(a) == math.floor(a_old)
        assert (a * b).coeffs == (a_old * b_old).coeffs
        assert (a - b).sign() == (a_old - b_old).sign()
        if j < examples(150) and a_old.sign():  # the old inverse goes through sympy: slow
            assert a.inverse().coeffs == a_old.inverse().coeffs
            assert a * a.inverse() == 1


@pytest.mark.parametrize("expr", QUADRATIC + HIGHER, ids=str)
def test_near_cancellation_signs(expr):
    """Elements a + b*theta with a ~ -b*theta: the hard case for a sign, checked by floors."""
    theta, _field = from_sympy(expr)
    rng = random.Random(7)
    for _ in range(300):
        b = mpq(rng.randint(1, 10**12), rng.randint(1, 10**3))
        n = math.floor(theta * b)
        for x in (theta * b - n, n - theta * b, theta * b - n - 1):
            s = x.sign()
            assert s != 0
            assert (s > 0) == (math.floor(x) >= 0)
            assert (-x).sign() == -s


def test_fields_are_interned():
    assert from_sympy(sympy.sqrt(2))[1] is from_sympy(sympy.sqrt(2))[1]
    assert from_sympy(2 ** sympy.Rational(1, 3))[1] is from_sympy(2 ** sympy.Rational(1, 3))[1]


def test_rational_elements_hash_like_rationals():
    theta, field = from_sympy(sympy.sqrt(2))
    assert field.element(mpq(3, 4)) == mpq(3, 4)
    assert hash(field.element(mpq(3, 4))) == hash(mpq(3, 4))
    assert not field.element(0)
    assert theta * theta == 2


@pytest.mark.parametrize("expr", [sympy.sqrt(2), 2 ** sympy.Rational(1, 3)], ids=str)
def test_elements_pickle_into_the_interned_field(expr):
    import pickle

    theta, field = from_sympy(expr)
    x = theta * 3 + mpq(1, 7)
    y = pickle.loads(pickle.dumps(x))
    assert y == x
    assert y.field is field
    assert hash(y) == hash(x)


def test_chain_pickles_without_its_field_tables():
    import pickle

    from solver.engine import EntranceStart, run
    from solver.geometry import Chain

    chain = Chain.build([mpq(5), mpq(3)], ["right"])
    theta, field = from_sympy(sympy.sqrt(2))
    # the step-by-step walk embeds the chain in the field; the scaled walks keep it in
    # units of 1/G (solver.engine.scaled): both tables live in field_tables
    run(chain, EntranceStart(field.element(mpq(1, 3)), theta), accelerate=False)
    run(chain, EntranceStart(mpq(1, 3), mpq(3, 2)))
    assert field in chain.field_tables
    assert len(chain.field_tables) == 2
    again = pickle.loads(pickle.dumps(chain))
    assert again == chain
    assert "field_tables" not in again.__dict__


def test_public_names_of_solver_numbers():
    import solver.numbers

    assert solver.numbers.__all__ == [
        "Algebraic", "Number", "NumberField", "as_number", "as_rational", "from_sympy",
        "is_positive", "is_rational", "parse_algebraic", "parse_angle", "parse_rational",
        "simplest_between", "to_text",
    ]
