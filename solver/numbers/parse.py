"""Parse number text from user input into exact values, without ever evaluating code.

Contract
--------
``parse_rational(value, field=...) -> mpq``
    An ``int`` (not ``bool``; a float or Decimal with a zero fractional part is that
    integer, as JSON Schema reads ``1.0``: :mod:`solver.jsonexact`) or a string: an
    integer (``"-3"``), ``"p/q"``, an exact decimal (``"0.1"`` is 1/10, ``"1e-3"`` is
    1/1000), or ``+ - * /``, integer powers ``**`` and parentheses over those
    (``"1/3+1/4"``, ``"2**-3"``).
``parse_algebraic(value, field=...) -> sympy.Expr``
    A real algebraic number: the above, plus rational powers (``"2**(1/3)"``),
    ``sqrt(x)``, ``cbrt(x)``, ``root(x, n)``, and ``tan``, ``sin``, ``cos`` at rational
    multiples of pi (``"tan(pi/8)"``).  ``pi`` may appear only inside those calls, or
    where it cancels (``"pi/pi"``, ``"(2*pi)/(4*pi)"``).
    Roots of negative numbers are rejected, even odd ones.
``parse_angle(value, field=...) -> sympy.Expr``
    An angle ``c*pi`` with ``c`` rational and ``0 < c < 1/2``; the result is the exact
    slope ``tan(c*pi)``.  Or ``atan(x)`` for a real algebraic ``x``: the slope is ``x``.

A string is checked by a small lexer, parsed with ``ast.parse(mode="eval")`` and walked
with an explicit whitelist; literals are converted from their source text, so
``"0.1"`` is exactly 1/10.  Nothing is passed to ``eval``, ``sympify`` or the like.
Every rejection raises ``InvalidNumber(message, field=field)``, quickly, because
the caps below are checked before any work they bound:

- ``MAX_TEXT_LENGTH``  characters of text (checked before parsing),
- ``MAX_LITERAL_DIGITS`` digits in one literal (and the size of its decimal exponent),
- ``MAX_NODES`` and ``MAX_DEPTH``  size and nesting of the syntax tree,
- ``MAX_POWER`` and ``MAX_ROOT``  an exponent ``p/q`` needs ``|p| <= 64``, ``q <= 12``,
- ``MAX_BITS``  bits of any numerator or denominator met in rational arithmetic,
- ``MAX_ALGEBRAIC_BITS``  total bits of the rationals inside one algebraic value,
- ``MAX_ALGEBRAIC_NODES``  nodes of the sympy tree of one algebraic value.

Signs (of a radicand) and zeros (of a divisor, or of any sum inside a value) are decided
exactly for rationals and otherwise by certified ``arb`` ball arithmetic of bounded
precision (:mod:`solver.numbers.certified`); a value it cannot decide, such as a sum that
is exactly zero without looking it, is rejected.  Rationals are gmpy2 ``mpq``.

``degree_bound(value, field=...)`` is a cost estimate of an algebraic text, from its
syntax tree alone (the lexer and the caps above, no sympy): an upper bound on the degree
of the number it denotes.  The cost of building it (sympy's minimal polynomial and root
isolation) grows with that degree: ``sqrt(2)`` is 2 and parsed at once, ``tan(pi/400)``
is bounded by 640 and takes seconds, ``tan(pi/1000)`` by 1600 and takes minutes.

``plain_rational(value)`` is the common case alone: a plain literal (``"3"``, ``"-2/7"``,
``"0.25"``) as an ``mpq``, or None for anything else.  It reads what the full parser
reads, with the same value, and it needs no sympy: sympy (and FLINT) are imported only
when an algebraic value is built, so a process that sees only rationals never loads them.
"""

from __future__ import annotations

import ast
import math
import re
from decimal import Decimal
from functools import lru_cache
from typing import TYPE_CHECKING, NoReturn

from gmpy2 import mpq

from solver.errors import InvalidNumber
from solver.jsonexact import json_integer, shown

if TYPE_CHECKING:
    import sympy

__all__ = ["degree_bound", "parse_algebraic", "parse_angle", "parse_rational",
           "plain_rational"]

MAX_TEXT_LENGTH = 256  # characters of input text; checked before anything is parsed
MAX_LITERAL_DIGITS = 60  # digits in one numeric literal, and |e| of its exponent in "1e-3"
MAX_NODES = 64  # expression nodes in the syntax tree
MAX_DEPTH = 16  # nesting depth of the syntax tree
MAX_POWER = 64  # |n| of an integer exponent; |p| of a rational exponent p/q
MAX_ROOT = 12  # q of a rational exponent p/q; n of root(x, n)
MAX_BITS = 4096  # bits of a numerator or denominator in rational arithmetic
MAX_ALGEBRAIC_BITS = 1000  # total bits of the rationals in one sympy value (sympy factors them)
MAX_ALGEBRAIC_NODES = 512  # nodes of the sympy tree of one value

_CLOSED_FORM_NODES = 64  # a bigger closed form of tan/sin/cos(c*pi) is kept as tan(c*pi) etc.
_SIGN_BITS = 4096  # the highest precision of the ball tests that decide signs and zeros

_NEED_RATIONAL = "a rational number is required (an integer, p/q or an exact decimal)"
_NEED_ALGEBRAIC = "a slope must be a real algebraic number"
_NEED_ANGLE = "an angle must be a rational multiple of pi, such as pi/4 or 3*pi/8, or atan(x)"
_NEED_EXPONENT = "an exponent must be a rational number such as 1/3"
_NEED_DEGREE = f"the degree of root(x, n) must be an integer n with 1 <= n <= {MAX_ROOT}"
_NEED_TRIG = "trig functions are allowed only at rational multiples of pi"

_ARITY = {"sqrt": 1, "cbrt": 1, "root": 2, "tan": 1, "sin": 1, "cos": 1}
_EXAMPLE = {
    "sqrt": "sqrt(2)", "cbrt": "cbrt(2)", "root": "root(5, 4)",
    "tan": "tan(pi/8)", "sin": "sin(pi/8)", "cos": "cos(pi/8)",
}
_TRIG = frozenset({"tan", "sin", "cos"})
_TRANSCENDENTAL = frozenset({
    "exp", "log", "ln", "log2", "log10", "sinh", "cosh", "tanh", "asin", "acos", "atan",
    "atan2", "arcsin", "arccos", "arctan", "gamma", "zeta", "erf",
})
_EULER = frozenset({"e", "E"})
_BINOPS = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)
_UNARY = (ast.UAdd, ast.USub)
_ZERO, _ONE = mpq(0), mpq(1)

# The whole lexical grammar.  Anything else (quotes, brackets, '.', ':', '=', '\\', non-ASCII)
# is rejected before ast.parse, which therefore never sees a string literal or emits a warning.
_TOKEN = re.compile(
    r"(?P<number>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?[jJ]?)"
    r"|[A-Za-z_][A-Za-z0-9_]*|\*\*|[-+*/(),]|[ \t]+"
)
_DECIMAL = re.compile(r"([0-9]*)(?:\.([0-9]*))?(?:[eE]([+-]?[0-9]+))?")
_RUNS_ON = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.")

_Linear = tuple[mpq, mpq]  # a*pi + b

# The common case, "p", "p/q" or "-0.25", skips the syntax tree: same caps, same answers.
_PLAIN = re.compile(r"\s*(-?)(0|[1-9][0-9]{0,59})(?:/([1-9][0-9]{0,59})|\.([0-9]{1,60}))?\s*")


class _NotPiMultiple(Exception):
    """Internal: a subexpression is not of the form a*pi + b with a, b rational."""


def parse_rational(value: object, *, field: str) -> mpq:
    """Return the exact rational that ``value`` (an int or a number string) denotes."""
    whole = json_integer(value)
    if whole is not None:
        return mpq(_small_int(whole, field))
    plain = _plain(value)
    if plain is not None:
        return plain
    walker = _Walker(_text(value, field), field, _NEED_RATIONAL)
    return walker.rational(walker.body, _NEED_RATIONAL)


def plain_rational(value: object) -> mpq | None:
    """``value`` as an ``mpq`` when it is a plain literal string, else None.

    A plain literal is ``p``, ``p/q`` or a decimal ``p.d`` (optional ``-``, digits within
    MAX_LITERAL_DIGITS, a nonzero ``q``); every other text is the full parser's, which
    gives the same value for these.

    >>> plain_rational("6/4"), plain_rational(" -0.25 "), plain_rational("sqrt(2)")
    (mpq(3,2), mpq(-1,4), None)
    """
    if not isinstance(value, str) or len(value) > MAX_TEXT_LENGTH:
        return None
    m = _PLAIN.fullmatch(value)
    if m is not None and len(m.group(2) + (m.group(4) or "")) > MAX_LITERAL_DIGITS:
        # the full parser counts a decimal's digits together (parse_rational's _plain
        # does not, and keeps its answers): leave such a literal to the full parser
        return None
    return _plain(value)


def _plain(value: object) -> mpq | None:
    """``value`` as a rational when it is a plain literal with a nonzero denominator."""
    if not isinstance(value, str) or len(value) > MAX_TEXT_LENGTH:
        return None
    m = _PLAIN.fullmatch(value)
    if m is None:
        return None
    sign, whole, den, frac = m.groups()
    if den is not None:
        if int(den) == 0:
            return None  # the full parser explains the division by zero
        q = mpq(int(whole), int(den))
    elif frac is not None:
        q = mpq(int(whole + frac), 10 ** len(frac))
    else:
        q = mpq(int(whole))
    return -q if sign else q


def parse_algebraic(value: object, *, field: str) -> sympy.Expr:
    """Return the exact real algebraic number that ``value`` denotes, as a sympy expression.

    A text parsed once is served from a cache (the expression is immutable).
    """
    import sympy

    whole = json_integer(value)
    if whole is not None:
        return sympy.Integer(_small_int(whole, field))
    if isinstance(value, str) and len(value) <= MAX_TEXT_LENGTH:
        return _parse_algebraic_text(value, field)
    return _parse_algebraic(value, field)


@lru_cache(maxsize=1024)
def _parse_algebraic_text(value: str, field: str) -> sympy.Expr:
    return _parse_algebraic(value, field)


def _parse_algebraic(value: object, field: str) -> sympy.Expr:
    walker = _Walker(_text(value, field), field, _NEED_ALGEBRAIC)
    return walker.algebraic(walker.body)


def degree_bound(value: object, *, field: str, angle: bool = False) -> int:
    """An upper bound on the degree of the algebraic number that ``value`` denotes (as a
    slope; with ``angle``, the slope ``tan`` of the angle it denotes), from its syntax tree
    alone, or :class:`InvalidNumber` where the parser would reject its text or shape.

    The bound is ``r * phi(C)``: every ``tan``, ``sin``, ``cos`` of ``(p/q)*pi`` lies in
    the real subfield of the cyclotomic field of conductor ``4q`` (of degree at most
    ``phi(4q)`` over Q), all of them together in that of the lcm ``C`` of their
    conductors, and each root of index ``n`` (``sqrt``, ``cbrt``, ``root(x, n)``, a power
    ``p/n``) multiplies the degree over that field by at most ``n``, even over a bigger base
    field (so ``r`` is the product of all root indices).  Past ``limit`` the count stops:
    ``phi(C) >= sqrt(C/2)``, so a conductor over ``2 * limit**2`` is over the limit.

    >>> degree_bound("3/4", field="s"), degree_bound("sqrt(2)+cbrt(3)", field="s")
    (1, 6)
    >>> degree_bound("tan(pi/8)", field="s"), degree_bound("tan(pi/1000)", field="s")
    (16, 1600)
    >>> degree_bound("cos(pi/120)**2 + sin(pi/120)**2", field="s")
    128
    """
    whole = json_integer(value)
    if whole is not None or _plain(value) is not None:
        return 1
    walker = _Walker(_text(value, field), field, _NEED_ANGLE if angle else _NEED_ALGEBRAIC)
    body = walker.body
    if angle:
        if isinstance(body, ast.Call) and _callee(body) == "atan":
            body = body.args[0]
        else:
            try:
                coefficient, _rest = walker.pi_linear(body)
            except _NotPiMultiple:
                return 1  # the parser explains why it is not an angle
            return _totient(4 * int(coefficient.denominator))
    radicals, conductor = walker.degree_parts(body)
    return radicals * _totient(conductor)


_TOTIENT_LIMIT = 1 << 17  # a conductor past this has phi > 256, counted as this bound


def _totient(n: int) -> int:
    """Euler's phi(n) by trial division, for n up to ``_TOTIENT_LIMIT``; past that a lower
    bound over 256 (phi(n) >= sqrt(n/2)), which is all a cost estimate needs."""
    if n > _TOTIENT_LIMIT:
        return max(_TOTIENT_LIMIT, int((n // 2) ** 0.5))
    result, m, p = n, n, 2
    while p * p <= m:
        if m % p == 0:
            while m % p == 0:
                m //= p
            result -= result // p
        p += 1
    if m > 1:
        result -= result // m
    return result


def parse_angle(value: object, *, field: str) -> sympy.Expr:
    """Return the exact slope tan(alpha) for an angle alpha, 0 < alpha < pi/2.

    The angle is ``c*pi`` with ``c`` rational, or ``atan(x)`` for a real algebraic
    ``x`` (whose tangent is ``x`` itself; the caller checks ``x > 0``).
    """
    whole = json_integer(value)
    if whole is not None:
        value = str(_small_int(whole, field))
    if isinstance(value, str) and len(value) <= MAX_TEXT_LENGTH:
        return _parse_angle_text(value, field)
    return _parse_angle(value, field)


@lru_cache(maxsize=1024)
def _parse_angle_text(value: str, field: str) -> sympy.Expr:
    return _parse_angle(value, field)


def _parse_angle(value: object, field: str) -> sympy.Expr:
    walker = _Walker(_text(value, field), field, _NEED_ANGLE)
    text = walker.text
    body = walker.body
    if isinstance(body, ast.Call) and _callee(body) == "atan":
        return walker.algebraic(body.args[0])  # tan(atan(x)) = x, exactly
    try:
        coefficient, rest = walker.pi_linear(walker.body)
    except _NotPiMultiple:
        walker.fail(f"{text!r} is not an allowed angle; {_NEED_ANGLE}")
    if rest != 0:
        walker.fail(
            f"the angle {text!r} is not a rational multiple of pi, and by Lindemann's theorem"
            " its tangent is transcendental, so it cannot give an exact slope"
        )
    if not _ZERO < coefficient < mpq(1, 2):
        walker.fail(f"the angle {text!r} is out of range: it must be strictly between 0 and pi/2")
    walker.check_algebraic_size(coefficient, walker.body)
    import sympy

    return sympy.tan(sympy.pi * _to_sympy(coefficient))


def _small_int(value: int, field: str) -> int:
    if abs(value) >= 10**MAX_LITERAL_DIGITS:
        raise InvalidNumber(
            f"the integer has more than {MAX_LITERAL_DIGITS} digits (MAX_LITERAL_DIGITS)",
            field=field,
        )
    return value


def _text(value: object, field: str) -> str:
    """Check the type and length of ``value`` and return it stripped."""
    if isinstance(value, bool):
        raise InvalidNumber(f"expected a number, got the boolean {value!r}", field=field)
    if isinstance(value, float | Decimal):
        raise InvalidNumber(
            f"the JSON number {shown(value)} is not an integer; give an exact string such "
            "as \"0.1\"",
            field=field,
        )
    if not isinstance(value, str):
        raise InvalidNumber(
            f"expected a number string or an integer, got {type(value).__name__}", field=field
        )
    if len(value) > MAX_TEXT_LENGTH:
        raise InvalidNumber(
            f"the number text has {len(value)} characters; the limit is {MAX_TEXT_LENGTH}"
            " (MAX_TEXT_LENGTH)",
            field=field,
        )
    text = value.strip()
    if not text:
        raise InvalidNumber("the number text is empty", field=field)
    return text


def _to_sympy(value: mpq) -> sympy.Rational:
    import sympy

    return sympy.Rational(int(value.numerator), int(value.denominator))


def _callee(node: ast.Call) -> str:
    """The function name of a call (the shape check allows only plain names)."""
    return node.func.id if isinstance(node.func, ast.Name) else ""


def _fraction_bits(value: mpq) -> int:
    return max(value.numerator.bit_length(), value.denominator.bit_length())


def _tree_size(expr: sympy.Expr) -> int:
    import sympy

    return sum(1 for _ in sympy.preorder_traversal(expr))


def _numeric_sign(expr: sympy.Expr) -> int | None:
    """The sign of a real sympy number when ``arb`` balls prove it; None if undecided.

    The precision is raised up to ``_SIGN_BITS``; an exact zero never gets a sign here.
    """
    from solver.numbers.certified import certified_sign

    return certified_sign(expr, max_prec=_SIGN_BITS)


def _sympy_bits(expr: sympy.Expr) -> int:
    """Total bits of the distinct rationals inside ``expr``: a bound on what sympy factors."""
    import sympy

    atoms = expr.atoms(sympy.Rational)
    return sum(int(r.p).bit_length() + int(r.q).bit_length() for r in atoms)


class _Walker:
    """One parse: the lexed and parsed text, and the evaluators over its tree."""

    def __init__(self, text: str, field: str, need: str) -> None:
        self.text = text
        self.field = field
        self.need = need
        self.literals: dict[int, mpq] = {}
        self.callees: set[int] = set()
        self.settled: set[sympy.Expr] = set()  # sums already shown to be nonzero
        self._lex()
        try:
            tree = ast.parse(text, mode="eval")
        except SyntaxError as exc:
            self.fail(f"{text!r} is not a valid number expression ({exc.msg})")
        except (ValueError, RecursionError, MemoryError):
            self.fail(f"{text!r} is not a valid number expression")
        self.body = tree.body
        self._check_shape()

    # -- helpers -------------------------------------------------------------------------

    def fail(self, message: str) -> NoReturn:
        raise InvalidNumber(message, field=self.field)

    def src(self, node: ast.AST) -> str:
        return ast.get_source_segment(self.text, node) or self.text

    # -- lexing and shape ----------------------------------------------------------------

    def _lex(self) -> None:
        text, pos = self.text, 0
        while pos < len(text):
            match = _TOKEN.match(text, pos)
            if match is None:
                char = text[pos]
                if char in "'\"":
                    self.fail("quotes are not allowed: a number is not a string")
                self.fail(f"the character {char!r} is not allowed in a number")
            pos = match.end()
            if match.group("number") and pos < len(text) and text[pos] in _RUNS_ON:
                self.fail(
                    f"the number {match.group()!r} runs into {text[pos]!r}: write decimal"
                    " digits followed by an operator, as in 2*pi rather than 2pi"
                )

    def _check_shape(self) -> None:
        nodes = [node for node in ast.walk(self.body) if isinstance(node, ast.expr)]
        if len(nodes) > MAX_NODES:
            self.fail(
                f"the expression has {len(nodes)} parts; the limit is {MAX_NODES} (MAX_NODES)"
            )
        stack = [(self.body, 1)]
        while stack:
            node, depth = stack.pop()
            if depth > MAX_DEPTH:
                self.fail(f"the expression is nested more than {MAX_DEPTH} deep (MAX_DEPTH)")
            children = ast.iter_child_nodes(node)
            stack.extend((child, depth + 1) for child in children if isinstance(child, ast.expr))
        for node in nodes:  # breadth first: a call is checked before its function name
            self._check_node(node)

    def _check_node(self, node: ast.expr) -> None:
        if isinstance(node, ast.Constant):
            self._check_constant(node)
        elif isinstance(node, ast.BinOp):
            if not isinstance(node.op, _BINOPS):
                self.fail(f"the operator in {self.src(node)!r} is not allowed; use + - * / **")
        elif isinstance(node, ast.UnaryOp):
            if not isinstance(node.op, _UNARY):
                self.fail(f"the operator in {self.src(node)!r} is not allowed; use + - * / **")
        elif isinstance(node, ast.Name):
            if id(node) not in self.callees:
                self._check_name(node.id)
        elif isinstance(node, ast.Call):
            self._check_call(node)
        elif isinstance(node, ast.Tuple):
            self.fail(f"{self.src(node)!r} is a list of values, not a number")
        else:
            self.fail(f"{self.src(node)!r} is not allowed in a number; {self.need}")

    def _check_constant(self, node: ast.Constant) -> None:
        value = node.value
        if isinstance(value, bool):
            self.fail(f"{value!r} is a boolean, not a number")
        if isinstance(value, complex):
            self.fail(f"{self.src(node)!r} is imaginary; the number must be real")
        if not isinstance(value, int | float):
            self.fail(f"{self.src(node)!r} is not a number")
        self.literals[id(node)] = self._literal(node)

    def _literal(self, node: ast.Constant) -> mpq:
        """Convert a numeric literal exactly from its source text."""
        text = self.src(node)
        match = _DECIMAL.fullmatch(text)
        if match is None:
            self.fail(f"{text!r} is not a decimal number")
        whole, decimals, exponent = match.group(1), match.group(2) or "", match.group(3)
        if len(whole) + len(decimals) > MAX_LITERAL_DIGITS:
            self.fail(
                f"the number {text[:12]}... has more than {MAX_LITERAL_DIGITS} digits"
                " (MAX_LITERAL_DIGITS)"
            )
        power = int(exponent) if exponent else 0
        if abs(power) > MAX_LITERAL_DIGITS:
            self.fail(
                f"the decimal exponent of {text!r} is too large; the limit is"
                f" |e| <= {MAX_LITERAL_DIGITS} (MAX_LITERAL_DIGITS)"
            )
        return mpq(int(whole + decimals or "0"), 10 ** len(decimals)) * mpq(10) ** power

    def _check_name(self, name: str) -> None:
        if name == "pi":
            return
        if name in _ARITY:
            self.fail(f"{name} is a function and must be called, as in {_EXAMPLE[name]}")
        if name in _EULER:
            self.fail(f"unknown name {name!r}: Euler's number e is transcendental; {self.need}")
        if name in _TRANSCENDENTAL:
            self.fail(f"{name} is not allowed: it gives transcendental numbers; {self.need}")
        self.fail(f"unknown name {name!r}; {self.need}")

    def _check_call(self, node: ast.Call) -> None:
        func = node.func
        if not isinstance(func, ast.Name):
            self.fail(
                f"{self.src(func)!r} is not an allowed function;"
                " only sqrt, cbrt, root, tan, sin and cos may be called"
            )
        self.callees.add(id(func))
        name = func.id
        if name == "atan" and self.need == _NEED_ANGLE and node is self.body:
            if node.keywords or len(node.args) != 1:
                self.fail("atan takes exactly 1 positional argument, as in atan(2)")
            return
        if name in _TRANSCENDENTAL:
            self.fail(f"{name} is not allowed: it gives transcendental numbers; {self.need}")
        if name not in _ARITY:
            self.fail(
                f"unknown function {name!r}; only sqrt, cbrt, root, tan, sin and cos may be called"
            )
        if node.keywords or len(node.args) != _ARITY[name]:
            count = _ARITY[name]
            self.fail(
                f"{name} takes exactly {count} positional argument{'s' * (count > 1)},"
                f" as in {_EXAMPLE[name]}"
            )

    # -- rational arithmetic -------------------------------------------------------------

    def rational(self, node: ast.expr, need: str) -> mpq:
        """Evaluate a tree of literals, + - * / and integer powers with mpqs."""
        if isinstance(node, ast.Constant):
            return self.literals[id(node)]
        if isinstance(node, ast.UnaryOp):
            value = self.rational(node.operand, need)
            return -value if isinstance(node.op, ast.USub) else value
        if isinstance(node, ast.BinOp):
            left = self.rational(node.left, need)
            right = self.rational(node.right, need)
            if isinstance(node.op, ast.Pow):
                if right.denominator != 1:
                    self.fail(
                        f"the exponent in {self.src(node)!r} is not an integer,"
                        f" so the power may be irrational; {need}"
                    )
                return self.power(node, left, int(right.numerator))
            return self.arith(node, left, right)
        if isinstance(node, ast.Name):
            self.fail(f"pi is transcendental; {need}")
        self.fail(f"{self.src(node)} is not allowed here; {need}")

    def arith(self, node: ast.BinOp, left: mpq, right: mpq) -> mpq:
        """Apply + - * / to two mpqs, within MAX_BITS."""
        if isinstance(node.op, ast.Add):
            value = left + right
        elif isinstance(node.op, ast.Sub):
            value = left - right
        elif isinstance(node.op, ast.Mult):
            value = left * right
        else:
            if right == 0:
                self.fail(f"division by zero in {self.src(node)!r}")
            value = left / right
        self.check_bits(value, node)
        return value

    def power(self, node: ast.AST, base: mpq, exponent: int) -> mpq:
        """Return base**exponent, checking the caps before computing anything."""
        if abs(exponent) > MAX_POWER:
            self.fail(
                f"the exponent in {self.src(node)!r} is too large; integer powers need"
                f" |n| <= {MAX_POWER} (MAX_POWER)"
            )
        if base == 0 and exponent < 0:
            self.fail(f"division by zero in {self.src(node)!r}")
        if _fraction_bits(base) * abs(exponent) > MAX_BITS:  # checked before computing it
            self._too_many_bits(node)
        return base**exponent

    def check_bits(self, value: mpq, node: ast.AST) -> None:
        if _fraction_bits(value) > MAX_BITS:
            self._too_many_bits(node)

    def _too_many_bits(self, node: ast.AST) -> NoReturn:
        self.fail(
            f"{self.src(node)!r} is too large; exact rationals are limited to {MAX_BITS}"
            " bits (MAX_BITS)"
        )

    def pi_linear(self, node: ast.expr) -> _Linear:
        """Evaluate ``node`` as a*pi + b with a, b rational, or raise _NotPiMultiple."""
        if isinstance(node, ast.Constant):
            return _ZERO, self.literals[id(node)]
        if isinstance(node, ast.Name):  # the shape check lets only pi through
            return _ONE, _ZERO
        if isinstance(node, ast.UnaryOp):
            a, b = self.pi_linear(node.operand)
            return (-a, -b) if isinstance(node.op, ast.USub) else (a, b)
        if not isinstance(node, ast.BinOp):
            raise _NotPiMultiple
        (la, lb), (ra, rb) = self.pi_linear(node.left), self.pi_linear(node.right)
        op = node.op
        if isinstance(op, ast.Add | ast.Sub):
            return self.arith(node, la, ra), self.arith(node, lb, rb)
        if isinstance(op, ast.Mult):
            if la != 0 and ra != 0:
                raise _NotPiMultiple
            if la == 0:
                return self.arith(node, lb, ra), self.arith(node, lb, rb)
            return self.arith(node, la, rb), self.arith(node, lb, rb)
        if isinstance(op, ast.Div):
            if ra != 0:
                if lb != 0 or rb != 0:
                    raise _NotPiMultiple
                return _ZERO, self.arith(node, la, ra)  # (la*pi) / (ra*pi)
            return self.arith(node, la, rb), self.arith(node, lb, rb)
        if la != 0 or ra != 0 or rb.denominator != 1:
            raise _NotPiMultiple
        return _ZERO, self.power(node, lb, int(rb.numerator))

    # -- algebraic numbers ---------------------------------------------------------------

    def algebraic(self, node: ast.expr) -> sympy.Expr:
        """The checked and built value of an algebraic subtree (the whole text, or atan's x)."""
        import sympy

        self.check_algebraic(node)  # static checks first, with cheap mpq arithmetic
        result = self.build(node)
        if result.has(sympy.zoo, sympy.oo, -sympy.oo, sympy.nan, sympy.I):
            self.fail(f"{self.text!r} is not a finite real number")
        return result

    def pi_constant(self, node: ast.expr) -> mpq | None:
        """The rational value of a subtree in which pi cancels (``pi/pi``, ``(2*pi)/(4*pi)``)."""
        if not isinstance(node, ast.BinOp | ast.UnaryOp):
            return None
        bare = [n for n in ast.walk(node) if isinstance(n, ast.Name) and id(n) not in self.callees]
        if not bare:
            return None
        try:
            a, b = self.pi_linear(node)
        except _NotPiMultiple:
            return None
        return b if a == 0 else None

    def check_algebraic(self, node: ast.expr) -> None:
        """Static checks of an algebraic tree: pi, trig arguments, exponents, root degrees."""
        if self.pi_constant(node) is not None:
            return
        if isinstance(node, ast.Name):
            self.fail("pi is transcendental; a slope must be a real algebraic number")
        if isinstance(node, ast.UnaryOp):
            self.check_algebraic(node.operand)
        elif isinstance(node, ast.BinOp):
            self.check_algebraic(node.left)
            if isinstance(node.op, ast.Pow):
                self.exponent(node)
            else:
                self.check_algebraic(node.right)
        elif isinstance(node, ast.Call):
            if _callee(node) in _TRIG:
                self.trig_coefficient(node)
            else:
                self.check_algebraic(node.args[0])
                if _callee(node) == "root":
                    self.degree(node)

    def degree_parts(self, node: ast.expr) -> tuple[int, int]:
        """``(r, C)`` of :func:`degree_bound` for a subtree: the product of its root
        indices and the lcm of its trig conductors (1 where there is none)."""
        if self.pi_constant(node) is not None or isinstance(node, ast.Constant | ast.Name):
            return 1, 1
        if isinstance(node, ast.UnaryOp):
            return self.degree_parts(node.operand)
        if isinstance(node, ast.BinOp):
            r, c = self.degree_parts(node.left)
            if isinstance(node.op, ast.Pow):
                return r * int(self.exponent(node).denominator), c
            r2, c2 = self.degree_parts(node.right)
            return r * r2, min(math.lcm(c, c2), 2 * _TOTIENT_LIMIT)
        if isinstance(node, ast.Call) and node.args:
            name = _callee(node)
            if name in _TRIG:
                return 1, min(4 * int(self.trig_coefficient(node).denominator),
                              2 * _TOTIENT_LIMIT)
            r, c = self.degree_parts(node.args[0])
            index = {"sqrt": 2, "cbrt": 3}.get(name) or (self.degree(node) if name == "root"
                                                         else 1)
            return r * index, c
        return 1, 1  # the parser rejects what is left

    def exponent(self, node: ast.BinOp) -> mpq:
        """The rational exponent p/q of a power, with |p| <= MAX_POWER and q <= MAX_ROOT."""
        value = self.rational(node.right, _NEED_EXPONENT)
        if abs(value.numerator) > MAX_POWER or value.denominator > MAX_ROOT:
            self.fail(
                f"the exponent in {self.src(node)!r} is too large; a power p/q needs"
                f" |p| <= {MAX_POWER} (MAX_POWER) and q <= {MAX_ROOT} (MAX_ROOT)"
            )
        return value

    def degree(self, node: ast.Call) -> int:
        value = self.rational(node.args[1], _NEED_DEGREE)
        if value.denominator != 1 or not 1 <= value <= MAX_ROOT:
            self.fail(f"{self.src(node)!r} is not allowed; {_NEED_DEGREE} (MAX_ROOT)")
        return int(value.numerator)

    def trig_coefficient(self, node: ast.Call) -> mpq:
        """The c of tan/sin/cos(c*pi), reduced by the period; reject anything else."""
        name, text = _callee(node), self.src(node)
        try:
            a, b = self.pi_linear(node.args[0])
        except _NotPiMultiple:
            self.fail(f"{text} is not allowed: {_NEED_TRIG}, such as {name}(pi/8)")
        if b != 0:
            self.fail(f"{text} is transcendental: {_NEED_TRIG}")
        coefficient = a % (1 if name == "tan" else 2)
        if name == "tan" and coefficient == mpq(1, 2):
            self.fail(f"{text} is undefined: tan is infinite at odd multiples of pi/2")
        self.check_algebraic_size(coefficient, node)
        return coefficient

    def check_algebraic_size(self, value: mpq, node: ast.AST) -> None:
        if value.numerator.bit_length() + value.denominator.bit_length() > MAX_ALGEBRAIC_BITS:
            self._too_large(node)

    def _too_large(self, node: ast.AST) -> NoReturn:
        self.fail(
            f"{self.src(node)!r} is too large; an algebraic value may hold rationals of at most"
            f" {MAX_ALGEBRAIC_BITS} bits in all (MAX_ALGEBRAIC_BITS)"
        )

    def build(self, node: ast.expr) -> sympy.Expr:
        """Build the sympy value of a tree that passed check_algebraic."""
        import sympy

        constant = self.pi_constant(node)
        if constant is not None:
            self.check_algebraic_size(constant, node)
            return _to_sympy(constant)
        if isinstance(node, ast.Constant):
            value = self.literals[id(node)]
            self.check_algebraic_size(value, node)
            return _to_sympy(value)
        if isinstance(node, ast.UnaryOp):
            operand = self.build(node.operand)
            return self.settle(-operand if isinstance(node.op, ast.USub) else operand, node)
        if isinstance(node, ast.BinOp):
            left = self.build(node.left)
            if isinstance(node.op, ast.Pow):
                return self.root_power(node, left, self.exponent(node))
            right = self.build(node.right)
            if _sympy_bits(left) + _sympy_bits(right) > MAX_ALGEBRAIC_BITS:
                self._too_large(node)
            if isinstance(node.op, ast.Div) and self.sign(right, node) == 0:
                self.fail(f"division by zero in {self.src(node)!r}")
            return self.settle(self._sympy_op(node, left, right), node)
        if not isinstance(node, ast.Call):  # unreachable after the shape check
            self.fail(f"{self.src(node)!r} is not allowed in a number; {self.need}")
        name = _callee(node)
        if name in _TRIG:
            function = getattr(sympy, name)
            angle = sympy.pi * _to_sympy(self.trig_coefficient(node))
            value = function(angle)
            if _tree_size(value) > _CLOSED_FORM_NODES:
                value = function(angle, evaluate=False)
            return self.settle(value, node)
        degree = {"sqrt": 2, "cbrt": 3}.get(name) or self.degree(node)
        return self.root_power(node, self.build(node.args[0]), mpq(1, degree))

    def _sympy_op(self, node: ast.BinOp, left: sympy.Expr, right: sympy.Expr) -> sympy.Expr:
        try:
            if isinstance(node.op, ast.Add):
                return left + right
            if isinstance(node.op, ast.Sub):
                return left - right
            if isinstance(node.op, ast.Mult):
                return left * right
            return left / right
        except (ArithmeticError, ValueError):  # sympy gave up on a huge number
            self._too_large(node)

    def root_power(self, node: ast.AST, base: sympy.Expr, exponent: mpq) -> sympy.Expr:
        """Return base**exponent for a real base, rejecting roots of negative numbers."""
        import sympy

        p, q = int(exponent.numerator), int(exponent.denominator)
        if isinstance(base, sympy.Rational) and q == 1:
            value = self.power(node, mpq(int(base.p), int(base.q)), p)
            self.check_algebraic_size(value, node)
            return _to_sympy(value)
        if _sympy_bits(base) * (abs(p) // q + 1) > MAX_ALGEBRAIC_BITS:
            self._too_large(node)
        if q > 1 or p < 0:
            sign = self.sign(base, node)
            if sign < 0 and q % 2 == 0:
                self.fail(f"{self.src(node)} is not real: it is an even root of a negative number")
            if sign < 0:
                self.fail(
                    f"{self.src(node)} is a root of a negative number, which is not allowed;"
                    " put the minus sign outside, as in -cbrt(8)"
                )
            if sign == 0 and p < 0:
                self.fail(f"division by zero in {self.src(node)!r}")
        try:
            return self.settle(sympy.Pow(base, sympy.Rational(p, q)), node)
        except (ArithmeticError, ValueError):  # sympy gave up on a huge number
            self._too_large(node)

    def settle(self, value: sympy.Expr, node: ast.AST) -> sympy.Expr:
        """Check a value just built: its size, and that each sum in it is clearly nonzero.

        sympy's own zero and sign tests can take minutes on a sum that is exactly zero
        without looking it (tan(pi/15)*tan(2*pi/15)*tan(4*pi/15)*tan(7*pi/15) - 1), so
        such sums are rejected here, by a numeric test of bounded precision, before any
        further sympy operation can meet them.
        """
        import sympy

        if isinstance(value, sympy.Rational):
            return value
        if _sympy_bits(value) > MAX_ALGEBRAIC_BITS:
            self._too_large(node)
        for size, part in enumerate(sympy.preorder_traversal(value), start=1):
            if size > MAX_ALGEBRAIC_NODES:
                self.fail(
                    f"{self.src(node)!r} is too large; an algebraic value may have at most"
                    f" {MAX_ALGEBRAIC_NODES} parts (MAX_ALGEBRAIC_NODES)"
                )
            if isinstance(part, sympy.Add) and part not in self.settled:
                if _numeric_sign(part) is None:
                    self.fail(
                        f"cannot decide exactly whether {self.src(node)!r} or a sum in it is"
                        " zero; simplify the expression"
                    )
                self.settled.add(part)
        return value

    def sign(self, expr: sympy.Expr, node: ast.AST) -> int:
        """The sign of a built value, decided exactly for rationals and numerically otherwise."""
        import sympy

        if isinstance(expr, sympy.Rational):
            return (expr.p > 0) - (expr.p < 0)
        sign = _numeric_sign(expr)
        if sign is None:
            self.fail(f"cannot decide the sign of a part of {self.src(node)!r}; simplify it")
        return sign
