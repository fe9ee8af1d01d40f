"""Tests for solver.numbers.parse: exact values for good input, fast rejection of bad input."""

from __future__ import annotations

import ast
import os
import time
from collections.abc import Callable
from decimal import Decimal
from pathlib import Path

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.errors import InvalidNumber
from solver.numbers import parse
from solver.numbers.parse import parse_algebraic, parse_angle, parse_rational
from tests.budget import examples

FIELD = "start.y0"
SQRT2 = sympy.sqrt(2)
Parser = Callable[..., object]


def same(got: sympy.Expr, expected: sympy.Expr) -> bool:
    """Exact equality of two sympy numbers."""
    return bool(sympy.simplify(got - expected) == 0)


def rejected(parser: Parser, value: object) -> InvalidNumber:
    """Call ``parser`` and return the InvalidNumber it raised, checking field and speed."""
    start = time.perf_counter()
    with pytest.raises(InvalidNumber) as info:
        parser(value, field=FIELD)
    elapsed = time.perf_counter() - start
    assert elapsed < 1.0, f"rejecting {value!r:.40} took {elapsed:.3f} s"
    error = info.value
    assert error.field == FIELD
    assert error.message
    assert "\n" not in error.message
    return error


# -- good input ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("0.1", mpq(1, 10)),
        ("3/7", mpq(3, 7)),
        (7, mpq(7)),
        (-12, mpq(-12)),
        ("-3", mpq(-3)),
        ("  -2.50\t", mpq(-5, 2)),
        ("+5", mpq(5)),
        ("0", mpq(0)),
        (".5", mpq(1, 2)),
        ("1.", mpq(1)),
        ("1e-3", mpq(1, 1000)),
        ("2.5E2", mpq(250)),
        ("1/3+1/4", mpq(7, 12)),
        ("2**-3", mpq(1, 8)),
        ("(1 + 2) * 3 / 4", mpq(9, 4)),
        ("-(1/2)**2", mpq(-1, 4)),
        ("(-2)**3", mpq(-8)),
        ("10**10**1", mpq(10**10)),
        ("0**0", mpq(1)),
        ("9" * 60, mpq(int("9" * 60))),
    ],
)
def test_rational_good(value: object, expected: mpq) -> None:
    got = parse_rational(value, field=FIELD)
    assert isinstance(got, mpq)
    assert got == expected


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("tan(pi/8)", SQRT2 - 1),
        ("tan(3*pi/8)", SQRT2 + 1),
        ("tan(pi*3/8)", SQRT2 + 1),
        ("tan(9*pi/8)", SQRT2 - 1),
        ("tan(pi/2 - pi/8)", SQRT2 + 1),
        ("tan(0)", sympy.Integer(0)),
        ("1+sqrt(3)/2", 1 + sympy.sqrt(3) / 2),
        ("2**(1/3)", sympy.cbrt(2)),
        ("root(5, 4)", sympy.root(5, 4)),
        ("root(7, 1)", sympy.Integer(7)),
        ("sqrt(2)", SQRT2),
        ("-sqrt(2)", -SQRT2),
        ("cbrt(27)", sympy.Integer(3)),
        ("2**(-1/2)", SQRT2 / 2),
        ("4**(3/2)", sympy.Integer(8)),
        ("sqrt(0)", sympy.Integer(0)),
        ("sin(pi/6)", sympy.Rational(1, 2)),
        ("cos(pi/4)", SQRT2 / 2),
        ("cos(-pi/3)", sympy.Rational(1, 2)),
        ("tan(2*pi/7)", sympy.tan(2 * sympy.pi / 7)),
        ("sqrt(2)*sqrt(8)", sympy.Integer(4)),
        ("1/(sqrt(3)-sqrt(2))", sympy.sqrt(3) + SQRT2),
        ("(1+sqrt(2))**2", 3 + 2 * SQRT2),
        ("0.1", sympy.Rational(1, 10)),
        ("3/7", sympy.Rational(3, 7)),
        (7, sympy.Integer(7)),
    ],
)
def test_algebraic_good(value: object, expected: sympy.Expr) -> None:
    got = parse_algebraic(value, field=FIELD)
    assert isinstance(got, sympy.Expr)
    assert got.is_real
    assert same(got, expected)


def test_algebraic_rationals_stay_rational() -> None:
    assert parse_algebraic("0.1", field=FIELD) == sympy.Rational(1, 10)
    assert parse_algebraic("1/3+1/4", field=FIELD) == sympy.Rational(7, 12)
    assert parse_algebraic("tan(pi/8)", field=FIELD) == SQRT2 - 1  # sympy simplifies this one


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("pi/4", sympy.Integer(1)),
        ("3*pi/8", SQRT2 + 1),
        ("pi*0.125", SQRT2 - 1),
        ("pi/8", SQRT2 - 1),
        ("pi/3", sympy.sqrt(3)),
        ("pi/6", sympy.sqrt(3) / 3),
        (" pi / 5 ", sympy.tan(sympy.pi / 5)),
        ("pi/2 - pi/8", SQRT2 + 1),
        ("2*pi/7", sympy.tan(2 * sympy.pi / 7)),
    ],
)
def test_angle_good(value: str, expected: sympy.Expr) -> None:
    got = parse_angle(value, field=FIELD)
    assert got.is_positive
    assert same(got, expected)


# -- bad input ----------------------------------------------------------------------------

BAD: list[tuple[Parser, object]] = [
    (parse_algebraic, "__import__('os')"),
    (parse_algebraic, "__import__('os').system('ls')"),
    (parse_algebraic, "__import__(1)"),
    (parse_algebraic, "pi.real"),
    (parse_algebraic, "pi"),
    (parse_algebraic, "2*pi"),
    (parse_algebraic, "sqrt(pi)"),
    (parse_algebraic, "tan(1)"),
    (parse_algebraic, "tan(pi/4 + 1)"),
    (parse_algebraic, "tan(sqrt(2))"),
    (parse_algebraic, "tan(pi*pi)"),
    (parse_algebraic, "E"),
    (parse_algebraic, "e"),
    (parse_algebraic, "x"),
    (parse_algebraic, "sqrt"),
    (parse_algebraic, "exp(1)"),
    (parse_algebraic, "log(2)"),
    (parse_algebraic, "foo(2)"),
    (parse_algebraic, "sqrt(2, 3)"),
    (parse_algebraic, "root(2)"),
    (parse_algebraic, "root(2, 0)"),
    (parse_algebraic, "root(2, 1/2)"),
    (parse_algebraic, "2**sqrt(2)"),
    (parse_algebraic, "2**pi"),
    (parse_algebraic, "1/0"),
    (parse_algebraic, "sqrt(2)/(sqrt(8)-2*sqrt(2))"),
    (parse_algebraic, "0**(-1/2)"),
    (parse_algebraic, "10**10**10"),
    (parse_algebraic, "9" * 100_000),
    (parse_algebraic, "(" * 200 + "1" + ")" * 200),
    (parse_algebraic, ""),
    (parse_algebraic, "   "),
    (parse_algebraic, "1j"),
    (parse_algebraic, "'a'"),
    (parse_algebraic, "[1]"),
    (parse_algebraic, "{1: 2}"),
    (parse_algebraic, "lambda: 1"),
    (parse_algebraic, "(x for x in y)"),
    (parse_algebraic, "1 if 1 else 2"),
    (parse_algebraic, "1 is 1"),
    (parse_algebraic, "1 or 2"),
    (parse_algebraic, "not 1"),
    (parse_algebraic, "1, 2"),
    (parse_algebraic, "True"),
    (parse_algebraic, "None"),
    (parse_algebraic, "sqrt(*x)"),
    (parse_algebraic, "2pi"),
    (parse_algebraic, "0x10"),
    (parse_algebraic, "1_000"),
    (parse_algebraic, "1if 1else 2"),
    (parse_algebraic, "1.5.2"),
    (parse_algebraic, "1 +"),
    (parse_algebraic, "1\n+2"),
    (parse_algebraic, "\x00"),
    (parse_algebraic, "２"),
    (parse_algebraic, "sqrt(-1)"),
    (parse_algebraic, "root(-16, 4)"),
    (parse_algebraic, "cbrt(-8)"),
    (parse_algebraic, "(-8)**(1/3)"),
    (parse_algebraic, "tan(pi/2)"),
    (parse_algebraic, "tan(-3*pi/2)"),
    (parse_algebraic, 0.5),
    (parse_algebraic, True),
    (parse_algebraic, None),
    (parse_algebraic, [1]),
    (parse_algebraic, 10**100),
    (parse_rational, "sqrt(2)"),
    (parse_rational, "pi"),
    (parse_rational, "tan(pi/4)"),
    (parse_rational, "2**(1/2)"),
    (parse_rational, "E"),
    (parse_rational, "1/0"),
    (parse_rational, "0**-1"),
    (parse_rational, "10**10**10"),
    (parse_rational, "2**65"),
    (parse_rational, "(10**60)**64"),
    (parse_rational, "9" * 100_000),
    (parse_rational, "9" * 61),
    (parse_rational, "0." + "0" * 60 + "1"),
    (parse_rational, "1e99999999"),
    (parse_rational, "-" * 20 + "1"),
    (parse_rational, "+".join(["1"] * 40)),
    (parse_rational, ""),
    (parse_rational, "1j"),
    (parse_rational, "__import__('os')"),
    (parse_rational, 0.5),
    (parse_rational, True),
    (parse_rational, False),
    (parse_rational, None),
    (parse_rational, mpq(1, 2)),
    (parse_rational, b"1"),
    (parse_rational, 10**60),
    (parse_angle, "1"),
    (parse_angle, "0.5"),
    (parse_angle, 1),
    (parse_angle, "pi/4 + 1"),
    (parse_angle, "pi/2"),
    (parse_angle, "0"),
    (parse_angle, "-pi/4"),
    (parse_angle, "3*pi/4"),
    (parse_angle, "sqrt(2)*pi"),
    (parse_angle, "pi*pi"),
    (parse_angle, "tan(pi/4)"),
    (parse_angle, "pi/0"),
    (parse_angle, "x"),
    (parse_angle, 0.7853981633974483),
]


@pytest.mark.parametrize(("parser", "value"), BAD, ids=[f"{p.__name__}-{v!r:.30}" for p, v in BAD])
def test_bad_input_is_rejected_fast_with_field(parser: Parser, value: object) -> None:
    rejected(parser, value)


@pytest.mark.parametrize(
    ("parser", "value", "fragment"),
    [
        (parse_algebraic, "pi", "pi is transcendental; a slope must be a real algebraic number"),
        (
            parse_algebraic,
            "tan(1)",
            "tan(1) is transcendental: trig functions are allowed only at rational multiples of pi",
        ),
        (parse_algebraic, "E", "Euler's number e is transcendental"),
        (parse_algebraic, "x", "unknown name 'x'"),
        (parse_algebraic, "exp(1)", "transcendental"),
        (parse_algebraic, "__import__(1)", "unknown function '__import__'"),
        (parse_algebraic, "1/0", "division by zero"),
        (parse_algebraic, "sqrt(-1)", "not real"),
        (parse_algebraic, "cbrt(-8)", "negative"),
        (parse_algebraic, "tan(pi/2)", "undefined"),
        (parse_algebraic, "1j", "imaginary"),
        (parse_algebraic, "", "empty"),
        (parse_algebraic, "   ", "empty"),
        (parse_algebraic, "1 +", "not a valid number expression"),
        (parse_rational, "sqrt(2)", "a rational number is required"),
        (parse_rational, "pi", "a rational number is required"),
        (parse_rational, 0.5, 'give an exact string such as "0.1"'),
        (parse_rational, True, "boolean"),
        (parse_angle, "1", "Lindemann"),
        (parse_angle, "pi/2", "strictly between 0 and pi/2"),
        (parse_angle, "0", "strictly between 0 and pi/2"),
        (parse_angle, "sqrt(2)*pi", "rational multiple of pi"),
    ],
)
def test_rejection_messages_say_why(parser: Parser, value: object, fragment: str) -> None:
    assert fragment in rejected(parser, value).message


@pytest.mark.parametrize(
    ("parser", "value", "cap"),
    [
        (parse_rational, "9" * 100_000, "MAX_TEXT_LENGTH"),
        (parse_rational, "(" * 200 + "1" + ")" * 200, "MAX_TEXT_LENGTH"),
        (parse_rational, "9" * 61, "MAX_LITERAL_DIGITS"),
        (parse_rational, 10**60, "MAX_LITERAL_DIGITS"),
        (parse_rational, "1e61", "MAX_LITERAL_DIGITS"),
        (parse_rational, "+".join(["1"] * 40), "MAX_NODES"),
        (parse_rational, "-" * 20 + "1", "MAX_DEPTH"),
        (parse_algebraic, "sqrt(" * 17 + "2" + ")" * 17, "MAX_DEPTH"),
        (parse_rational, "10**10**10", "MAX_POWER"),
        (parse_algebraic, "10**10**10", "MAX_POWER"),
        (parse_algebraic, "2**(65/2)", "MAX_POWER"),
        (parse_algebraic, "2**(1/13)", "MAX_ROOT"),
        (parse_algebraic, "root(2, 13)", "MAX_ROOT"),
        (parse_rational, "(10**60)**64", "MAX_BITS"),
        (parse_rational, "((10**60)**60)**60", "MAX_BITS"),
        (parse_algebraic, "(10**60-7)**20", "MAX_ALGEBRAIC_BITS"),
        (parse_algebraic, "sqrt((10**60-7)**17)*sqrt((10**60-7)**17+1)", "MAX_ALGEBRAIC_BITS"),
        (parse_algebraic, "tan(pi/(10**60)**10)", "MAX_ALGEBRAIC_BITS"),
    ],
)
def test_caps_are_named(parser: Parser, value: object, cap: str) -> None:
    assert cap in rejected(parser, value).message


# Sums that are exactly zero without looking it; sympy's own zero tests can take minutes on
# the first one, so the parser must reject them by its bounded numeric test instead.
HIDDEN_ZEROS = [
    "(tan(pi/15)*tan(2*pi/15)*tan(4*pi/15)*tan(7*pi/15)-1)",
    "(cbrt(cbrt(2)-1)-cbrt(1/9)+cbrt(2/9)-cbrt(4/9))",
    "(sqrt(2)+sqrt(3)-sqrt(5+2*sqrt(6)))",
    "(cos(pi/120)**2+sin(pi/120)**2-1)",
    "(tan(pi/7)*tan(2*pi/7)*tan(3*pi/7)-sqrt(7))",
]
HIDDEN_ZERO_USES = [
    "{}", "1/{}", "sqrt({})", "cbrt({}*sqrt(2)+1)", "1/({}*sqrt(2)+1)", "(({})**2)**(1/2)",
    "(sqrt({}**2+1)+1)**(1/3)", "({}*sqrt(2))**(1/2)", "({}+1)**(1/3)", "2*{}+sqrt(3)",
]


@pytest.mark.parametrize("zero", HIDDEN_ZEROS)
@pytest.mark.parametrize("use", HIDDEN_ZERO_USES)
def test_hidden_zeros_are_rejected_fast(zero: str, use: str) -> None:
    assert "cannot decide" in rejected(parse_algebraic, use.format(zero)).message


def test_visible_zeros_are_exact() -> None:
    assert parse_algebraic("sqrt(2)*sqrt(2)-2", field=FIELD) == 0
    assert parse_algebraic("sqrt(tan(pi/8)-sqrt(2)+1)", field=FIELD) == 0
    assert "division by zero" in rejected(parse_algebraic, "1/(tan(pi/8)-sqrt(2)+1)").message
    assert "division by zero" in rejected(parse_algebraic, "(cbrt(2)-2**(1/3))**-1").message


def test_big_closed_forms_stay_unevaluated() -> None:
    got = parse_algebraic("tan(pi/240)", field=FIELD)
    assert sum(1 for _ in sympy.preorder_traversal(got)) <= 64
    assert abs(got.evalf(50) - sympy.tan(sympy.pi / 240).evalf(50)) < sympy.Float("1e-45")


def test_algebraic_node_cap(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(parse, "MAX_ALGEBRAIC_NODES", 20)
    assert "MAX_ALGEBRAIC_NODES" in rejected(parse_algebraic, "tan(pi/15)").message
    assert parse_algebraic("tan(pi/8)", field=FIELD) == SQRT2 - 1


def test_static_errors_come_before_slow_sympy_work() -> None:
    heavy = "+".join(["sqrt((10**59-7)**5+1)"] * 4)
    assert "tan(1) is transcendental" in rejected(parse_algebraic, f"{heavy}+tan(1)").message
    assert "pi is transcendental" in rejected(parse_algebraic, f"{heavy}+pi").message


def test_code_is_never_run(monkeypatch: pytest.MonkeyPatch) -> None:
    def forbidden(*args: object, **kwargs: object) -> None:
        raise AssertionError("user text reached os.system")

    monkeypatch.setattr(os, "system", forbidden)
    for value in ["__import__('os').system('ls')", "__import__(1).system(2)", "(__import__)(1)"]:
        for parser in (parse_rational, parse_algebraic, parse_angle):
            rejected(parser, value)


def test_module_uses_no_evaluating_function() -> None:
    banned = {"eval", "exec", "compile", "sympify", "parse_expr", "S", "__import__"}
    used = set()
    for node in ast.walk(ast.parse(Path(parse.__file__).read_text())):
        if isinstance(node, ast.Name):
            used.add(node.id)
        elif isinstance(node, ast.Attribute) and ast.unparse(node) != "re.compile":
            used.add(node.attr)
    assert not used & banned


# -- properties ---------------------------------------------------------------------------

big = 10**25  # numerators stay within MAX_LITERAL_DIGITS


@given(st.fractions(min_value=-big, max_value=big, max_denominator=big))
def test_fraction_round_trip(value: mpq) -> None:
    assert parse_rational(str(value), field=FIELD) == value
    assert parse_algebraic(str(value), field=FIELD) == sympy.Rational(
        value.numerator, value.denominator
    )


@given(st.decimals(min_value=-(10**20), max_value=10**20, places=12))
def test_decimal_round_trip(value: Decimal) -> None:
    assert parse_rational(str(value), field=FIELD) == mpq(value)


@given(st.integers(min_value=-(10**59), max_value=10**59))
def test_int_round_trip(value: int) -> None:
    assert parse_rational(value, field=FIELD) == value
    assert parse_rational(str(value), field=FIELD) == value


def outcomes(text: str) -> list[object]:
    """Parse ``text`` three ways; every failure must be an InvalidNumber naming FIELD."""
    results: list[object] = []
    for parser in (parse_rational, parse_algebraic, parse_angle):
        try:
            results.append(parser(text, field=FIELD))
        except InvalidNumber as error:
            results.append(error)
    errors = [r for r in results if isinstance(r, InvalidNumber)]
    assert all(error.field == FIELD for error in errors)
    return results


@settings(max_examples=examples(300), deadline=1000)
@given(st.text(max_size=300))
def test_random_text_raises_only_invalid_number(text: str) -> None:
    outcomes(text)


@settings(max_examples=examples(500), deadline=1000)
@given(st.text(alphabet="0123456789.+-*/() ,eEjpisqrtancobx_", max_size=40))
def test_random_characters_raise_only_invalid_number(text: str) -> None:
    outcomes(text)


ATOMS = st.sampled_from(
    ["0", "1", "2", "3", "-1", "0.5", "1/3", "7", "10**20", "pi", "x", "pi/8", "2*pi/15",
     "tan(pi/15)", "sqrt(2)", HIDDEN_ZEROS[2]]
)


def calls(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    unary = st.tuples(st.sampled_from(["sqrt", "cbrt", "tan", "sin", "cos", "exp"]), inner)
    binary = st.tuples(st.sampled_from(["+", "-", "*", "/", "**"]), inner, inner)
    return st.one_of(
        unary.map(lambda t: f"{t[0]}({t[1]})"),
        st.tuples(inner, st.integers(-1, 14)).map(lambda t: f"root({t[0]}, {t[1]})"),
        binary.map(lambda t: f"({t[1]}){t[0]}({t[2]})"),
        inner.map(lambda t: f"-({t})"),
    )


@settings(max_examples=examples(300), deadline=2000)
@given(st.recursive(ATOMS, calls, max_leaves=8))
def test_random_expressions_give_real_values_or_invalid_number(text: str) -> None:
    rational, algebraic, angle = outcomes(text)
    assert isinstance(rational, mpq | InvalidNumber)
    if isinstance(algebraic, sympy.Expr):
        assert algebraic.is_real is not False
        assert algebraic.is_finite is not False
        if isinstance(rational, mpq):
            assert algebraic == sympy.Rational(int(rational.numerator), int(rational.denominator))
    else:
        assert isinstance(algebraic, InvalidNumber)
    if isinstance(angle, sympy.Expr):
        assert angle.is_positive is not False


# -- degree_bound: a cost estimate that is never below the true degree ----------------------

_ATOMS = st.one_of(
    st.integers(2, 7).map(lambda n: f"sqrt({n})"),
    st.integers(2, 5).map(lambda n: f"cbrt({n})"),
    st.tuples(st.sampled_from(["tan", "sin", "cos"]), st.integers(1, 5), st.integers(3, 13))
    .filter(lambda t: t[0] != "tan" or 2 * t[1] != t[2])
    .map(lambda t: f"{t[0]}({t[1]}*pi/{t[2]})"),
    st.tuples(st.integers(2, 5), st.integers(2, 4)).map(lambda t: f"{t[0]}**(1/{t[1]})"),
    st.fractions(min_value=1, max_value=9, max_denominator=9).map(str),
)


@settings(max_examples=examples(60), deadline=None)
@given(st.lists(_ATOMS, min_size=1, max_size=2), st.sampled_from(["+", "*"]))
def test_degree_bound_is_never_below_the_minimal_polynomials_degree(atoms, op) -> None:
    text = op.join(atoms)
    bound = parse.degree_bound(text, field=FIELD)
    try:
        value = parse_algebraic(text, field=FIELD)
    except InvalidNumber:
        return  # a zero sum or a negative radicand: nothing to bound
    x = sympy.Symbol("x")
    degree = sympy.degree(sympy.minimal_polynomial(value, x), x)
    assert degree <= bound, (text, degree, bound)


def test_degree_bound_of_the_costly_texts_and_the_cheap_ones() -> None:
    bound = parse.degree_bound
    assert bound("3/4", field=FIELD) == bound(7, field=FIELD) == 1
    assert bound("(1+sqrt(5))/2", field=FIELD) == 2
    assert bound("tan(pi/400)", field=FIELD) == 640  # phi(1600)
    assert bound("tan(pi/1000)", field=FIELD) == 1600  # phi(4000)
    assert bound("pi/1000", field=FIELD, angle=True) == 1600
    assert bound("atan(sqrt(2))", field=FIELD, angle=True) == 2
    # one conductor for all the trig terms: these five live in Q(zeta_60)
    assert bound("tan(pi/15)*tan(2*pi/15)*tan(4*pi/15)*tan(7*pi/15)", field=FIELD) == 16
    assert bound(f"tan(pi/{10**50})", field=FIELD) > 10**5  # no factoring of a huge q
    assert "MAX_ROOT" in rejected(lambda v, field: bound(v, field=field), "root(2, 13)").message


def test_degree_bound_is_quick_on_the_largest_texts() -> None:
    text = "*".join(f"tan(pi/{q})" for q in (997, 991, 983, 977, 971, 967, 953, 947, 941))
    start = time.perf_counter()
    assert parse.degree_bound(text, field=FIELD) > 10**5  # a product of nine conductors
    assert time.perf_counter() - start < 0.05
