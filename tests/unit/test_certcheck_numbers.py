"""certcheck's numbers a + b*sqrt(d) on integers (certcheck.numbers.Num) against pairs of
Fractions, the reference: sums, products, inverses, signs, equality and hashes, and the
sign of ``m + n*t`` at a piece's end (``sign_at``) that builds no number."""

from __future__ import annotations

import random
from fractions import Fraction

import pytest

from certcheck.numbers import Field, Num, sign, sign_at
from tests.budget import examples

RADICANDS = [2, 3, 5, 228, 12_500_000]


def _q(rng: random.Random) -> Fraction:
    return Fraction(rng.randint(-10**6, 10**6), rng.choice([1, 2, 7, 10**4, rng.randint(1, 10**9)]))


def _ref_sign(a: Fraction, b: Fraction, d: int) -> int:
    """The sign of a + b*sqrt(d), by squares (the reference)."""
    sa, sb = (a > 0) - (a < 0), (b > 0) - (b < 0)
    if sa == sb or sb == 0:
        return sa
    if sa == 0:
        return sb
    return sa if a * a > b * b * d else sb


def test_num_is_its_pair_of_fractions():
    rng = random.Random(3)
    for _ in range(examples(3000, fast=300)):
        d = rng.choice(RADICANDS)
        a1, b1, a2, b2 = (_q(rng) if rng.random() < 0.8 else Fraction(0) for _ in range(4))
        x, y = Num(a1, b1, d), Num(a2, b2, d)
        assert (x.a, x.b) == (a1, b1)
        assert ((x + y).a, (x + y).b) == (a1 + a2, b1 + b2)
        assert ((x - y).a, (x - y).b) == (a1 - a2, b1 - b2)
        assert ((x * y).a, (x * y).b) == (a1 * a2 + b1 * b2 * d, a1 * b2 + a2 * b1)
        k = _q(rng)
        assert ((x * k).a, (k * x).b) == (a1 * k, b1 * k)
        assert ((x + k).a, (k - x).b) == (a1 + k, -b1)
        assert x.sign() == sign(x) == _ref_sign(a1, b1, d)
        assert (x < y) == (_ref_sign(a1 - a2, b1 - b2, d) < 0)
        assert (x == y) == ((a1, b1) == (a2, b2))
        if x == y:
            assert hash(x) == hash(y)
        if a1 or b1:
            one = x * x.inverse()
            assert (one.a, one.b) == (1, 0)
            assert ((y / x) * x - y).sign() == 0
        t = Num(_q(rng), _q(rng) if rng.random() < 0.7 else 0, d)
        for m, n in ((x, y), (a1, y), (x, a2), (a1, a2)):
            assert sign_at(m, n, t) == sign(m + n * t)
        assert sign_at(a1, a2, k) == sign(a1 + a2 * k)


def test_a_rational_num_is_its_fraction():
    x = Num(Fraction(3, 4), 0, 2)
    assert x == Fraction(3, 4)
    assert Fraction(3, 4) == x
    assert {x} == {Fraction(3, 4)}
    assert hash(x) == hash(Fraction(3, 4))
    assert not Num(0, 0, 2)
    assert Num(0, 1, 2)
    with pytest.raises(ValueError, match="two different fields"):
        Num(0, 1, 2) + Num(0, 1, 3)
    with pytest.raises(ValueError, match="two different fields"):
        sign_at(Num(0, 1, 2), 1, Num(0, 1, 3))
    with pytest.raises(ValueError, match="integer"):
        Num(0, 1, Fraction(1, 2))
    with pytest.raises(ZeroDivisionError):
        Num(0, 0, 2).inverse()


def test_a_field_of_rational_discriminant():
    """theta^2 - theta/2 - 1/3 = 0: the discriminant 19/12 is no integer, and the field's
    radicand is 19*12 = 228 (sqrt(19/12) = sqrt(228)/12)."""
    f = Field({"minpoly": ["-1/3", "-1/2", "1"], "interval": ["0", "1"]})
    theta = f.theta
    assert f.d == 228
    assert theta * theta - theta * Fraction(1, 2) - Fraction(1, 3) == 0
    assert 0 < theta < 1
    assert f.num(["1", "2"]) == 1 + 2 * theta
