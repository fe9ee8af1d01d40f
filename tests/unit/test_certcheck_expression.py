"""certcheck.expression, the checker's one reader of number text.

* The quadratic case reads what the old reader (``certcheck._expression`` until the
  eleventh session, kept here as the reference) read, to the same values, on a list of
  texts and on random ones; what it refused, the new reader refuses or reads as another
  field's number (then no certificate's number equals it).
* Texts of every kind (rational, quadratic, cubic, angles, nested radicals) read in
  their own field K: exactly a root of sympy's minimal polynomial (where sympy finds it),
  and within 10^-50 of sympy's value.
* End to end: certificates at ``tan(pi/5)/100``, ``sqrt(2 + sqrt(2))/10`` and
  ``(1 + sqrt(3 + sqrt(2)))/7`` are accepted, tampered ones rejected; a quadratic
  certificate whose spec writes its slope as a nested radical is read; fields over
  degree 32 are a clear ``unsupported``.
"""

from __future__ import annotations

import copy
import random
import re
from fractions import Fraction
from typing import Any

import pytest
import sympy
from gmpy2 import mpq

import certcheck
from certcheck.expression import Reader, UnsupportedText, own_value, parse
from certcheck.fields import Alg
from certcheck.numbers import Field, Num
from solver.geometry import Chain
from tests.budget import examples
from tests.certs import certified_answer

CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")
STAIRS = Chain.build([mpq(2)] * 5, ["left" if j % 2 == 0 else "right" for j in range(4)], "end")


# -- the reference: the quadratic reader certcheck had until the eleventh session ----------
class _Refused(Exception):
    pass


_TOKEN = re.compile(r"\s*(?:(\d+(?:\.\d+)?)|(sqrt)|(.))")


def old_expression(text: str, d: int) -> Num:
    """Rationals, ``sqrt(q)``, ``+ - * /`` and brackets, evaluated in Q(sqrt d)."""
    if not isinstance(text, str) or len(text) > 2000:
        raise _Refused
    tokens = [m.groups() for m in _TOKEN.finditer(text) if m.group(0).strip()]
    depth = 0
    for t in tokens:
        depth += (t[2] == "(") - (t[2] == ")")
        if depth > 50:
            raise _Refused
    pos = 0

    def peek() -> str:
        return "" if pos >= len(tokens) else (tokens[pos][0] or tokens[pos][1] or tokens[pos][2])

    def eat(t: str) -> None:
        nonlocal pos
        if peek() != t:
            raise _Refused
        pos += 1

    def expr() -> Num:
        v = term()
        while peek() in ("+", "-"):
            op = peek()
            eat(op)
            v = v + term() if op == "+" else v - term()
        return v

    def term() -> Num:
        v = factor()
        while peek() in ("*", "/") and not (peek() == "*" and pos + 1 < len(tokens)
                                             and tokens[pos + 1][2] == "*"):
            op = peek()
            eat(op)
            v = v * factor() if op == "*" else v / factor()
        return v

    def factor() -> Num:
        nonlocal pos
        t = peek()
        if t in ("-", "+"):
            eat(t)
            return -factor() if t == "-" else factor()
        if t == "(":
            eat("(")
            v = expr()
            eat(")")
            return v
        if t == "sqrt":
            eat("sqrt")
            eat("(")
            v = expr()
            eat(")")
            return old_sqrt(v, d)
        if pos < len(tokens) and tokens[pos][0]:
            pos += 1
            return Num(Fraction(t), Fraction(0), d)
        raise _Refused

    value = expr()
    if pos != len(tokens):
        raise _Refused
    return value


def old_sqrt(v: Num, d: int) -> Num:
    from math import isqrt
    if v.b or v.a < 0:
        raise _Refused
    q = v.a
    for base, scale in ((Fraction(1), False), (Fraction(d), True)):
        if base == 0:
            continue
        n, m = (q / base).numerator, (q / base).denominator
        if isqrt(n) ** 2 == n and isqrt(m) ** 2 == m:
            root = Fraction(isqrt(n), isqrt(m))
            return Num(Fraction(0), root, d) if scale else Num(root, Fraction(0), d)
    raise _Refused


# -- the quadratic case against the reference -------------------------------------------
FIELDS = {  # a name -> (minpoly, interval, the slope's text): the slope is theta
    "sqrt2": (["-2", "0", "1"], ["1", "2"], "sqrt(2)"),   # Field.d = 8
    "sqrt2/10": (["-1/50", "0", "1"], ["1/8", "1/4"], "sqrt(2)/10"),   # Field.d = 50
    "golden": (["-1", "1", "1"], ["0", "1"], "-1/2 + sqrt(5)/2"),   # Field.d = 5
    "Q": (None, None, "3/7"),
}
TEXTS = ["1", "3/7", "0.25", "-2", "--2", "+3", "2*-3", "1/(2 - 3)", "(1 + 2) * (3 - 4/5)",
         "sqrt(2)", "sqrt(8)", "sqrt(1/2)", "sqrt(4)", "sqrt(0)", "sqrt(9/4) + 1",
         "sqrt(2)/10", "1/10 + sqrt(2)/10", "-sqrt(2) - 1", "(sqrt(2) + 1)**2", "sqrt(50)",
         "sqrt(5)", "sqrt(20)/4 - 1/2", "-1/2 + sqrt(5)/2", "1/(sqrt(5) - 1)", "sqrt(125)",
         "sqrt(2)*sqrt(2)", "sqrt(3)", "sqrt(-4)", "sqrt(2) +", "x", "2sqrt(2)", "sqrt 2",
         "(((1)))", "1.5*sqrt(2)", "sqrt(2)**2", "2**(1/2)", "sqrt(sqrt(16))", "1/0",
         "sqrt(2)/(sqrt(2) - sqrt(2))", "(" * 60 + "1" + ")" * 60, "tan(pi/4)", "cos(pi/3)"]


def _reader(name: str) -> Reader:
    poly, interval, text = FIELDS[name]
    if poly is None:
        return Reader(Field(None), Fraction(text), text)
    field = Field({"minpoly": poly, "interval": interval})
    return Reader(field, field.num(["0", "1"]), text)


def _compare(name: str, text: str) -> str:
    """Whether the reader reads ``text`` as the old one did: "same", "refused" by both,
    "more" (read by the new reader only, as a number outside Q(sqrt d) or one that the
    old grammar could not write)."""
    reader = _reader(name)
    d = reader.field.d
    try:
        old: Num | None = old_expression(text, d)
    except (_Refused, ZeroDivisionError):
        old = None
    try:
        parse(text)
    except UnsupportedText:
        assert old is None, text
        return "refused"
    if old is None:
        return "more"
    assert reader.same(text, old), (name, text)
    assert not reader.same(text, old + Fraction(1, 10**9)), (name, text)
    return "same"


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_the_quadratic_case_reads_what_the_old_reader_read(name):
    kinds = {text: _compare(name, text) for text in TEXTS}
    assert kinds["sqrt(2)/10"] == ("same" if name.startswith("sqrt2") else "more")
    assert kinds["-1/2 + sqrt(5)/2"] == ("same" if name == "golden" else "more")
    assert kinds["x"] == kinds["sqrt 2"] == kinds["2sqrt(2)"] == "refused"
    assert kinds["2**(1/2)"] == "more"   # the new grammar's power
    assert sum(k == "same" for k in kinds.values()) >= 12


def _random_text(rng: random.Random, d: int, depth: int) -> str:
    r = rng.random()
    if depth == 0 or r < 0.3:
        q = Fraction(rng.randint(-9, 9), rng.randint(1, 9))
        if rng.random() < 0.4:
            square = Fraction(rng.randint(1, 5), rng.randint(1, 5)) ** 2
            return f"sqrt({square * (d or 1) if rng.random() < 0.7 else square})"
        return f"({q})" if q < 0 else str(q)
    a, b = _random_text(rng, d, depth - 1), _random_text(rng, d, depth - 1)
    op = rng.choice("+-*/")
    return f"({a} {op} {b})" if rng.random() < 0.5 else f"{a} {op} {b}"


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_random_quadratic_texts_read_as_the_old_reader_read_them(name):
    rng = random.Random(name)
    d = _reader(name).field.d
    kinds = [_compare(name, _random_text(rng, d, 3)) for _ in range(examples(60))]
    assert kinds.count("same") >= len(kinds) // 2, kinds


def test_the_summary_and_slope_are_compared_in_the_field():
    reader = _reader("sqrt2/10")   # slope sqrt(2)/10 in Q(sqrt 50)
    assert reader.same("sqrt(2)/10", Num(0, Fraction(1, 50), 50))
    assert reader.same("1/5", Fraction(1, 5))
    assert not reader.same("1/5", Fraction(1, 6))
    assert not reader.same("sqrt(3)/10", Num(0, Fraction(1, 50), 50))   # in its own K
    with pytest.raises(ValueError, match="slope"):
        Reader(reader.field, Num(0, Fraction(1, 50), 50), "sqrt(3)/10")


# -- texts of every kind in their own field against sympy -------------------------------
VALUES = ["3/7", "sqrt(2)/10", "1/7 + sqrt(3)/7", "2**(1/3)/10", "cbrt(3)/2 - 1",
          "root(5, 4)", "8**(2/3)*cbrt(2)/40", "tan(pi/7)/100", "cos(2*pi/7)",
          "sin(pi/12)", "sqrt(5)*cbrt(2)/10", "sqrt(2)*sqrt(3)", "2**(1/3) + tan(pi/7)",
          "sqrt(5 - 2*sqrt(5))", "sqrt(5 - 2*sqrt(5))/100", "sqrt(2 + sqrt(2))/10",
          "(1 + sqrt(3 + sqrt(2)))/7", "sqrt(2)*sqrt(5 - sqrt(5))/40",
          "sqrt(2 + sqrt(2 + sqrt(2)))", "cbrt(1 + sqrt(2))", "root(3 + cbrt(2), 4)",
          "sqrt(3 + 2*sqrt(2))", "sqrt(5 + 2*sqrt(5))*sqrt(5 - 2*sqrt(5))",
          "1/sqrt(2 - sqrt(2)) + sqrt(2 + sqrt(2))", "sqrt(7 - 2*cos(2*pi/7))",
          "(sqrt(2 + sqrt(3)) - 1)**3", "sqrt(sqrt(2)**2)", "sqrt(1 + tan(pi/5)**2)"]


def _real(v: Fraction | Alg) -> sympy.Rational:
    if isinstance(v, Fraction):
        return sympy.Rational(v.numerator, v.denominator)
    lo, _ = v.field.enclose(v, Fraction(1, 10**60))
    return sympy.Rational(lo.numerator, lo.denominator)


def _exactly(v: Fraction | Alg, text: str, *, exact: bool) -> None:
    """``v`` is the text's value: within 10^-50 of sympy's, and (``exact``) a root of its
    minimal polynomial, computed exactly in ``v``'s field."""
    s = sympy.sympify(text)
    assert abs(_real(v) - sympy.N(s, 80)) < sympy.Rational(1, 10**50), text
    if exact:
        x = sympy.Symbol("x")
        poly = sympy.Poly(sympy.minimal_polynomial(s, x), x).all_coeffs()[::-1]
        at: Any = Fraction(0)
        for c in reversed(poly):
            at = at * v + Fraction(int(c.p), int(c.q))
        assert not at, text


@pytest.mark.parametrize("text", VALUES)
def test_texts_read_in_their_own_field_are_sympys_numbers(text):
    v = own_value(text)
    _exactly(v, text, exact=True)


@pytest.mark.parametrize(("text", "value"), [
    ("sqrt(3 + 2*sqrt(2)) - 1 - sqrt(2)", 0),
    ("sqrt(5 + 2*sqrt(5))*sqrt(5 - 2*sqrt(5)) - sqrt(5)", 0),
    ("cbrt(sqrt(5) + 2) - cbrt(sqrt(5) - 2)", 1),   # Cardano's
    ("sqrt(2 - sqrt(3)) - (sqrt(6) - sqrt(2))/2", 0), ("tan(pi/5) - sqrt(5 - 2*sqrt(5))", 0),
    ("sqrt(1 + tan(pi/5)**2)*cos(pi/5)", 1), ("(sqrt(2 + sqrt(2))*sqrt(2 - sqrt(2)))**2", 2)])
def test_identities_of_nested_radicals_hold_exactly(text, value):
    """Denestings and identities between radicals and angles: the difference is exactly
    0 in the text's own field (a reducible tower: ``Z^2 - (3 + 2*sqrt(2))`` has the root
    ``1 + sqrt(2)`` in Q(sqrt 2)), and a perturbation is not."""
    assert not own_value(text) - value
    assert own_value(f"{text} + 1/10**30") - value


def test_random_nested_radicals_against_sympy():
    """``sqrt(a + b*sqrt(c))``, ``cbrt`` of it, sums and products of two (one ``c``): read,
    within 10^-50 of sympy's value, and (one radical) exactly a root of sympy's minimal
    polynomial."""
    rng = random.Random(11)
    for _ in range(examples(12, fast=3)):
        parts, c = [], rng.choice([2, 3, 5, 6, 7])   # one c: degree at most 2*3*3*... <= 32
        for _ in range(rng.randint(1, 2)):
            a, b = rng.randint(1, 9), rng.choice([-1, 1]) * rng.randint(1, 4)
            if b < 0 and a * a <= b * b * c:   # the radicand a + b*sqrt(c) must be positive
                a += 2 * abs(b) * c
            parts.append(f"{rng.choice(['sqrt', 'cbrt'])}({a} + {b}*sqrt({c}))")
        text = f" {rng.choice('+*')} ".join(parts) + f"/{rng.randint(1, 9)}"
        v = own_value(text)
        _exactly(v, text, exact=len(parts) == 1)


@pytest.mark.parametrize(("text", "reason"), [
    ("sqrt(1 - sqrt(2))", "negative"), ("cbrt(-2 + sqrt(2))", "negative"),
    ("2**(1/33)", "degree"), ("root(2 + sqrt(2), 17)", "degree"),
    ("sqrt(2)*sqrt(3)*sqrt(5)*sqrt(7)*sqrt(11)*sqrt(13)", "degree"),
    ("root(4, 1267650600228229401496703205376)", "degree"),
    ("root(2 + sqrt(2), 1267650600228229401496703205376)", "degree"),
    ("sqrt(2)**5000", "power"),
    ("sqrt(2 + pi)", "pi"), ("exp(2)", "expression"), ("sqrt(2)**sqrt(2)", "rational")])
def test_unreadable_texts_are_refused_with_a_reason(text, reason):
    with pytest.raises(UnsupportedText, match=reason):
        own_value(text)


# -- end to end -------------------------------------------------------------------------
answer = certified_answer


NESTED = [(CHAIN_A, "tan(pi/5)/100"), (CHAIN_A, "sqrt(2 + sqrt(2))/10"),
          (STAIRS, "(1 + sqrt(3 + sqrt(2)))/7")]


@pytest.fixture(scope="module")
def nested() -> list[dict[str, Any]]:
    return [answer(c, t) for c, t in NESTED]


def test_certificates_at_nested_radicals_are_accepted(nested):
    for a in nested:
        text = a["spec"]["start"]["slope"]
        assert "sqrt(" in text.replace("sqrt(", "", 1), text   # a nested radical
        assert len(a["certificate"]["field"]["minpoly"]) == 5
        r = certcheck.check(a)
        assert r.accepted, (text, r.reason)


def _tampered(a: dict[str, Any], kind: str) -> dict[str, Any]:
    b = copy.deepcopy(a)
    cert = b["certificate"]
    if kind == "slope text":
        b["spec"]["start"]["slope"] = b["spec"]["start"]["slope"].replace("sqrt(", "sqrt(1 + ", 1)
    elif kind == "inner radicand":
        b["spec"]["start"]["slope"] = re.sub(r"sqrt\((\d+)\)", r"sqrt(\1 + 1)",
                                             b["spec"]["start"]["slope"], count=1)
    elif kind == "slope":
        cert["slope"][1] = str(Fraction(cert["slope"][1]) + Fraction(1, 10**9))
    elif kind == "summary":
        iv = b["intervals"][0]
        iv["to"] = f"({iv['to']}) + 1/10**9" if isinstance(iv["to"], str) else iv["to"]
    elif kind == "bounces":
        cert["cover"][0]["bounces"] += 1
    return b


@pytest.mark.parametrize("kind", ["slope text", "inner radicand", "slope", "summary", "bounces"])
def test_tampered_nested_certificates_are_rejected(nested, kind):
    for a in nested:
        r = certcheck.check(_tampered(a, kind))
        assert r.reason.startswith("rejected: "), (kind, a["spec"]["start"]["slope"], r.reason)


def test_a_quadratic_slope_written_as_a_nested_radical_is_read():
    """sqrt(3 + 2*sqrt(2)) = 1 + sqrt(2): the engine writes the slope as ``1/10 +
    sqrt(2)/10``; a spec that writes it nested is read in the text's own field (the
    quadratic field embedded), and so is tan(pi/8) = sqrt(2) - 1."""
    for text, nested_text in (("sqrt(3 + 2*sqrt(2))/10", "sqrt(3 + 2*sqrt(2))/10"),
                              ("tan(pi/8)/10", "tan(pi/8)/10")):
        a = answer(STAIRS, text)
        assert len(a["certificate"]["field"]["minpoly"]) == 3
        assert "sqrt(3" not in a["spec"]["start"]["slope"]
        a["spec"]["start"]["slope"] = nested_text
        r = certcheck.check(a)
        assert r.accepted, r.reason
        a["spec"]["start"]["slope"] = nested_text.replace("3 + ", "3 + 1/10**9 + ")
        a["spec"]["start"]["slope"] = a["spec"]["start"]["slope"].replace("pi/8", "pi/9")
        assert certcheck.check(a).reason.startswith("rejected: slope differs")


def test_a_rational_slope_written_with_roots():
    a = answer(STAIRS, "3/7")
    a["spec"]["start"]["slope"] = "sqrt(9)/7"
    assert certcheck.check(a).accepted
    a["spec"]["start"]["slope"] = "sqrt(2)/7"   # a number, but not the slope
    assert certcheck.check(a).reason.startswith("rejected: slope differs")


def test_a_field_over_degree_32_is_unsupported(nested):
    a = copy.deepcopy(nested[1])
    a["spec"]["start"]["slope"] += " + 0*root(3 + sqrt(2), 9)"   # degree 4*2*9 = 72
    r = certcheck.check(a)
    assert r.reason.startswith("unsupported: "), r.reason
    assert "degree" in r.reason, r.reason


def test_a_reader_builds_a_bounded_number_of_fields():
    """Each summary text may bring atoms of its own, so a field of its own: at most
    MAX_FIELDS of them per certificate."""
    from certcheck.expression import MAX_FIELDS
    reader = _reader("sqrt2/10")
    for k in range(MAX_FIELDS - 1):
        assert not reader.same(f"sqrt({k + 2} + sqrt(3))", Fraction(1))
    with pytest.raises(UnsupportedText, match="fields"):
        reader.same("sqrt(100 + sqrt(3))", Fraction(1))
