"""certcheck.fields and certcheck.expression: Q(theta) of degree >= 3 against solver.numbers.

Random elements of Q(2**(1/3)), Q(cos(2*pi/7)), Q(2**(1/4)) and Q(tan(pi/7)) (degree
6): sums, products, quotients and signs agree with the solver's field (flint and arb,
which the checker may not use); zero is detected (a multiple of the polynomial, reduced;
a nonzero polynomial of lower degree vanishing at theta when the certificate's
polynomial is reducible); a field whose interval isolates no root, two roots, or whose
polynomial is not squarefree is refused; spec texts are evaluated in the checker's own
field and matched with the certificate's.
"""

from __future__ import annotations

import random
from fractions import Fraction

import pytest
import sympy
from gmpy2 import mpq

from certcheck.expression import Embedding, UnsupportedText
from certcheck.fields import AlgField, isolate_root, sturm_count
from solver.numbers.exact import from_sympy
from tests.budget import examples

FIELDS = ["2**(1/3)", "cos(2*pi/7)", "2**(1/4)", "tan(pi/7)"]


def _pair(text: str) -> tuple[AlgField, object]:
    _, f = from_sympy(sympy.sympify(text))
    ours = AlgField([Fraction(int(c.numerator), int(c.denominator)) for c in f.minpoly],
                    Fraction(int(f.lo.numerator), int(f.lo.denominator)),
                    Fraction(int(f.hi.numerator), int(f.hi.denominator)))
    return ours, f


def _random(rng: random.Random, n: int) -> list[Fraction]:
    return [Fraction(rng.randint(-10**6, 10**6), rng.randint(1, 10**4)) * rng.choice([0, 1, 1])
            for _ in range(n)]


def _theirs(f, cs):
    x = f.one * mpq(0)
    for i, c in enumerate(cs):
        x = x + f.theta ** i * mpq(c.numerator, c.denominator)
    return x


def _coeffs(x) -> list[Fraction]:
    cs = [Fraction(int(c.numerator), int(c.denominator)) for c in x.coeffs]
    while cs and not cs[-1]:
        cs.pop()
    return cs


def _sign(x) -> int:
    return (x > 0) - (x < 0)


@pytest.mark.parametrize("text", FIELDS)
def test_arithmetic_and_signs_are_the_solvers(text):
    ours, f = _pair(text)
    rng = random.Random(text)
    for _ in range(examples(40, fast=6)):
        a, b = _random(rng, ours.degree), _random(rng, ours.degree)
        x, y = ours.element(a), ours.element(b)
        tx, ty = _theirs(f, a), _theirs(f, b)
        assert (x + y).coefficients == _coeffs(tx + ty)
        assert (x - y).coefficients == _coeffs(tx - ty)
        assert (x * y).coefficients == _coeffs(tx * ty)
        assert x.sign() == _sign(tx)
        assert (x - y).sign() == _sign(tx - ty)
        if y:
            assert (x / y).coefficients == _coeffs(tx / ty)
            assert (x / y * y - x).sign() == 0


@pytest.mark.parametrize("text", FIELDS)
def test_a_multiple_of_the_polynomial_is_zero(text):
    ours, _ = _pair(text)
    rng = random.Random(7)
    poly = ours.element([Fraction(0)]) + 0
    theta = ours.theta()
    for i, c in enumerate(ours.poly):
        poly = poly + theta ** i * c
    assert poly.sign() == 0
    assert not poly.coefficients
    for _ in range(5):
        q = ours.element(_random(rng, ours.degree))
        assert (poly * q).sign() == 0
        assert (q + poly * q).sign() == q.sign()


def test_signs_close_to_zero_are_exact():
    ours, _ = _pair("2**(1/3)")
    t = ours.theta()
    # 2**(1/3) = 1.2599210498948731647672...
    assert (t - Fraction(12599210498948731647, 10**19)).sign() == 1
    assert (t - Fraction(12599210498948731648, 10**19)).sign() == -1
    assert (t * t * t - 2).sign() == 0
    assert t ** 3 == 2


def test_a_reducible_polynomial_still_gives_exact_signs():
    """(x^3 - 2)(x^2 - 3) with an interval around 2**(1/3): x^3 - 2, of lower degree
    than the polynomial, is 0 at theta; x^2 - 3 is not, and is negative."""
    x3, x2 = [-2, 0, 0, 1], [-3, 0, 1]
    poly = [Fraction(0)] * 6
    for i, a in enumerate(x3):
        for j, b in enumerate(x2):
            poly[i + j] += a * b
    f = AlgField(poly, Fraction(1), Fraction(3, 2))
    assert f.element([Fraction(c) for c in x3]).sign() == 0
    assert f.element([Fraction(c) for c in x2]).sign() == -1
    t = f.theta()
    assert t * t * t == 2
    assert (1 / t) * t == 1
    assert f.n == 3   # the modulus shrank to x^3 - 2
    # a rational theta: (x - 5)(x^3 - 2) around 5
    g = AlgField([Fraction(10), Fraction(-2), Fraction(0), Fraction(-5), Fraction(1)],
                 Fraction(4), Fraction(6))
    assert (g.theta() - 5).sign() == 0
    assert g.theta().rational() == 5


@pytest.mark.parametrize(("poly", "lo", "hi", "why"), [
    ([-2, 0, 0, 1], 2, 3, "0 roots"), ([-2, 0, 0, 1], 0, 1, "0 roots"),
    ([0, -2, 0, 1], -2, 2, "3 roots"), ([4, 0, -4, 0, 1], 0, 2, "not squarefree"),
    ([-1, 0, 0, 1], 1, 2, "neither end a root"), ([-1, 0, 0, 1], 0, 1, "neither end")])
def test_a_bad_field_is_refused(poly, lo, hi, why):
    with pytest.raises(ValueError, match=why.split()[0] if why[0].isdigit() else why):
        AlgField([Fraction(c) for c in poly], Fraction(lo), Fraction(hi))


def test_sturm_and_isolation():
    p = [Fraction(c) for c in (0, -2, 0, 1)]   # x^3 - 2x: roots 0, +-sqrt(2)
    assert sturm_count(p, Fraction(-3), Fraction(3)) == 3
    assert sturm_count(p, Fraction(-1, 2), Fraction(1, 2)) == 1
    lo, hi = isolate_root([Fraction(c) for c in (-2, 0, 1)], 1)
    assert (lo < Fraction(141421, 100000) and Fraction(141422, 100000) < hi) or \
        sturm_count([Fraction(c) for c in (-2, 0, 1)], lo, hi) == 1


@pytest.mark.parametrize(("slope", "texts"), [
    ("2**(1/3)/10", {"254 - 160*2**(2/3)": (254, 0, -16000),   # 2**(2/3) = 100*theta^2
                     "cbrt(2)/10": (0, 1, 0), "root(2, 3)/10 + 1/2": (Fraction(1, 2), 1, 0),
                     "1/7": (Fraction(1, 7), 0, 0), "cbrt(8)": (2, 0, 0),
                     "8**(2/3)*cbrt(2)/40": (0, 1, 0), "sqrt(4)*2**(1/3)/20": (0, 1, 0),
                     "(cbrt(2)/10)**-1": (0, 0, 500), "sqrt(2)**2": (2, 0, 0)}),
    ("1 + 2**(1/3)", {"2**(1/3)": (-1, 1, 0), "cbrt(16)": (-2, 2, 0)}),
    ("tan(pi/7)/100", {"tan(pi/7)": (0, 100, 0, 0, 0, 0), "tan(8*pi/7)/100": (0, 1, 0, 0, 0, 0),
                       "-tan(-pi/7)/100": (0, 1, 0, 0, 0, 0)}),
    ("cos(2*pi/7)", {"cos(2*pi/7)": (0, 1, 0), "sin(pi/2 - 2*pi/7)": (0, 1, 0),
                     "2*cos(pi/7)**2 - 1": (0, 1, 0)}),
    # two bases of coprime orders: K = Q(sqrt(5)*cbrt(2)), theta = sqrt(5)*cbrt(2)/10
    ("sqrt(5)*cbrt(2)/10", {"cbrt(2)*sqrt(5)": (0, 10, 0, 0, 0, 0),
                            "sqrt(5)**2*cbrt(4)": (0, 0, 100, 0, 0, 0),
                            "cbrt(2)**3 + sqrt(125)/sqrt(5)": (7, 0, 0, 0, 0, 0)}),
])
def test_texts_are_read_in_the_checkers_own_field(slope, texts):
    _, f = from_sympy(sympy.sympify(slope))
    ours = AlgField([Fraction(int(c.numerator), int(c.denominator)) for c in f.minpoly],
                    Fraction(int(f.lo.numerator), int(f.lo.denominator)),
                    Fraction(int(f.hi.numerator), int(f.hi.denominator)))
    e = Embedding(ours, ours.theta(), slope)
    for text, cs in texts.items():
        x = ours.element([Fraction(c) for c in cs])
        assert e.same(text, x), text
        assert not e.same(text, x + Fraction(1, 10**9)), text


@pytest.mark.parametrize(("slope", "error"), [
    ("2**(1/3)/10 + 1/10**9", ValueError), ("2**(1/3)/11", ValueError),
    ("-2**(1/3)/10", ValueError), ("3**(1/3)/10", ValueError),
    # read in towers since the eleventh session, and not the slope
    ("sqrt(2)*sqrt(3)/10", ValueError), ("2**(1/3) + 3**(1/3)", ValueError),
    ("2**(1/3) + tan(pi/7)", ValueError), ("sqrt(2 + sqrt(2))/10", ValueError),
    ("pi/10", UnsupportedText), ("sqrt(5)*cbrt(2)/10", ValueError),
    ("exp(2)", UnsupportedText), ("sqrt(1 - sqrt(2))", UnsupportedText),
    ("2**(1/33)", UnsupportedText), ("sqrt(2)*sqrt(3)*sqrt(5)*sqrt(7)*sqrt(11)*sqrt(13)",
                                     UnsupportedText),
    ("1/10", ValueError)])
def test_a_text_that_is_not_the_slope_is_refused(slope, error):
    _, f = from_sympy(sympy.sympify("2**(1/3)/10"))
    ours = AlgField([Fraction(int(c.numerator), int(c.denominator)) for c in f.minpoly],
                    Fraction(0), Fraction(1))
    with pytest.raises(error):
        Embedding(ours, ours.theta(), slope)


def test_hostile_fields_are_refused_quickly():
    """The work per field is bounded: degree at most 32, 512-bit coefficients; a field of
    degree 32 at that bound is built, and an element inverted, in a few seconds."""
    import time

    from certcheck.fields import MAX_BITS, MAX_DEGREE

    with pytest.raises(ValueError, match="degree"):
        AlgField([Fraction(-2)] + [Fraction(0)] * MAX_DEGREE + [Fraction(1)],
                 Fraction(1), Fraction(2))
    with pytest.raises(ValueError, match="bits"):
        AlgField([Fraction(-2 ** (MAX_BITS + 1)), Fraction(0), Fraction(0), Fraction(1)],
                 Fraction(1), Fraction(2 ** 200))
    with pytest.raises(ValueError, match="bits"):
        AlgField([Fraction(-2), Fraction(0), Fraction(0), Fraction(1)],
                 Fraction(1), Fraction(2 ** 600 + 1, 2 ** 600))
    if not examples(1, fast=0):   # the field at the bound costs 2-4 s: make test only
        return
    rng = random.Random(2)
    poly = [Fraction(0)] * (MAX_DEGREE + 1)   # x^32 + c*x^17 + e*x^5 - d: one positive root
    poly[0], poly[5], poly[17], poly[32] = (Fraction(-rng.randint(1, 10**150)),
                                            Fraction(rng.randint(1, 10**150)),
                                            Fraction(rng.randint(1, 10**150)), Fraction(1))
    t = time.process_time()
    f = AlgField(poly, Fraction(0), Fraction(10**151))
    x = f.element([Fraction(rng.randint(-10**6, 10**6), rng.randint(1, 100))
                   for _ in range(MAX_DEGREE)])
    assert (x * (1 / x) - 1).sign() == 0
    assert time.process_time() - t < 20
