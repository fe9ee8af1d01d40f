"""The spec's number text, read for a certificate's field: the checker's one reader of text.

A certificate's numbers are exact data of its field (:mod:`certcheck.numbers`: Q, Q(sqrt
d), or Q(theta) of degree 3 to 32 by :mod:`certcheck.fields`); the spec's slope and an
answer's summary are text, as the engine prints them.  :class:`Reader` decides whether a
text is a given number of the certificate's field, never by ``eval``:

1. The text is parsed (:func:`parse`: rationals, ``+ - * /``, ``**`` with a rational
   exponent, brackets, ``sqrt``, ``cbrt``, ``root(x, n)``, ``tan``, ``sin``, ``cos`` of a
   rational multiple of ``pi``) into a tree, and its irrational atoms are collected:
   tangents of rational multiples of ``pi`` (a sine or cosine of ``c*pi`` counts as the
   tangent of ``c*pi/2``), and roots ``x**(p/q)``, of a rational ``x > 0`` (per base ``b``,
   no perfect power, ``q_b`` the least common denominator of its exponents) or of an
   irrational radicand ``x`` (a nested radical, ``sqrt(5 - 2*sqrt(5))``).
2. In Q or Q(sqrt d), when every atom lies in the certificate's field (a square root of
   a rational ``r`` with ``r`` or ``r/d`` a rational square, a tangent 0 or +-1), the text is
   evaluated there (:class:`_InField`), the engine's quadratic texts and the fast case.
3. Otherwise the checker builds its own field K = Q(alpha) from the atoms
   (:class:`_Ring`): K0 = Q, or Q(tan(pi/L)) for angles (the least positive root of
   ``Im((1 + iX)**L) / X``, whose roots are ``tan(k*pi/L)``, ``0 < |k| < L/2``, increasing
   in ``k``; ``tan(k*pi/L) = Im((1 + i*t)**k) / Re((1 + i*t)**k)``, sine and cosine by the
   half angle, ``cos x = (1 - t^2)/(1 + t^2)``, ``sin x = 2t/(1 + t^2)``, ``t = tan(x/2)``),
   then each root adjoined in turn, rational bases first, then radicands by size (an inner
   radical before one that holds it), the radicand evaluated in the field so far
   (:meth:`_Ring._adjoin`, the tower step):

   K = Q[Y]/(m) for the field's modulus ``m`` (``m(alpha) = 0``), ``a`` in K with
   ``a > 0`` (a negative radicand is unsupported, 0 has root 0).  The ring R = K[Z]/(Z^q -
   a), of dimension ``N = q*deg m`` over Q, has the evaluation ``Y -> alpha``, ``Z ->
   a**(1/q)`` (the positive real root): a ring homomorphism to the reals, whether or not
   ``m`` or ``Z^q - a`` is irreducible.  For ``gamma = Z + c*Y``, the first ``c`` in
   0, 1, -1, 2, ... whose powers ``1, ..., gamma^(N-1)`` are a basis of R (exact Gauss
   elimination), ``gamma^N``, ``Y`` and ``Z`` are exact combinations of those powers:
   ``P0(gamma) = 0`` (``P0`` monic of degree ``N``), ``Y = s(gamma)``, ``Z = t(gamma)``.
   Through the homomorphism the real ``gamma* = a**(1/q) + c*alpha`` is a root of ``P0``,
   so of its squarefree part ``P``; an enclosure of ``gamma*`` (from enclosures of alpha
   and ``a``, refined) in which Sturm counts one root of ``P`` isolates it.  The new K is
   Q(gamma*) (:class:`certcheck.fields.AlgField`, sound whether or not ``P`` is
   irreducible), with ``alpha = s(gamma*)`` and ``a**(1/q) = t(gamma*)``.  A field of
   degree over 32 is unsupported.
4. The certificate's slope ``s = c0 + c1*theta`` (``c1 != 0``; a slope of another shape
   is unsupported) equals the spec's value ``v`` iff ``w = (v - c0)/c1`` is theta: the
   checker verifies that ``w`` is a root of the certificate's polynomial ``A`` and lies
   in its interval ``(lo, hi)``, where ``A`` has exactly one root, theta (checked by
   :class:`certcheck.fields.AlgField`); so ``w = theta`` and ``v = s``.  Then theta -> w
   embeds Q(theta) in K, and any element ``x(theta)`` of the certificate (a summary's
   interval end) is compared with a text as ``x(w)`` in K (:class:`Embedding`).  A
   quadratic field is read as Q(theta) for this; at a rational slope, the text's value
   in K is compared with the rational.

The work a text may cause is bounded, each bound an ``unsupported`` (or, for a sign that
needs more bisections, a rejection): the text's length and nodes, its powers, the bits of
every number it makes (``MAX_BITS``, ``MAX_ELEMENT_BITS`` in K, ``MAX_RADICAND_BITS``
under a root), K's degree and the bisections of K's interval (``MAX_TEXT_REFINE``).
``tan`` at an odd multiple of ``pi/2`` is no number (a division by zero).
"""

from __future__ import annotations

import re
from fractions import Fraction
from functools import lru_cache
from math import floor, gcd, isqrt, lcm
from typing import Any, Union

from certcheck.fields import MAX_DEGREE, Alg, AlgField, isolate_root, squarefree, sturm_counter
from certcheck.numbers import Field, Num, Number, sign

__all__ = ["Embedding", "Reader", "UnsupportedText", "own_value", "parse"]

MAX_TEXT = 2000
MAX_NODES = 400
MAX_POWER = 64
MAX_RADICAND_BITS = 4096
"""The bits of a rational under a root (a 4,096-bit one is split into its perfect power
in about 0.07 s; a 500-digit number has 1,661 bits)."""
MAX_BITS = 1 << 13
"""The bits of any number a text's evaluation makes (a rational's numerator and
denominator, a field element's integers): ``(((9**64)**64)**64)**64`` or a root of a
100,000-bit integer would otherwise take minutes."""
MAX_ELEMENT_BITS = 1024
"""The bits of an element of a text's field K: a zero test or an inverse (a gcd with
K's polynomial, degree up to 32) of a 2,000-bit element took about 2 s, of a 1,000-bit
one about 0.4 s."""
MAX_TEXT_REFINE = 800
"""Bisections of a text's field's interval in all (a sign to about 800 bits, twice the
enclosures' 400 bits): each costs up to a few ms in degree 32 with numbers of
``MAX_BITS`` (``(root(2, 32) - 1)**2048``, nonzero but below 2**-11000, took minutes to
sign with the fields' 20,000)."""
MAX_FIELDS = 16
"""Fields K a reader builds, one per set of atoms (a summary's texts may add atoms)."""


class UnsupportedText(Exception):
    """A text outside the grammar or the field's degree (module docstring, 1 and 3)."""


class _Outside(Exception):
    """An atom not in the certificate's Q(sqrt d) (module docstring, 2)."""


_TOKEN = re.compile(r"\s*(?:(\d+(?:\.\d+)?)|([a-z]+)|(\*\*)|(.))")
_NAMES = {"sqrt": 1, "cbrt": 1, "root": 2, "tan": 1, "sin": 1, "cos": 1, "pi": 0}

Node = tuple[Any, ...]
Value = Union[Fraction, Num, Alg]


def parse(text: object) -> Node:
    """The tree of a number text: ``("q", Fraction)``, ``("pi",)``, ``(op, a, b)`` for
    ``+ - * / **``, ``("neg", a)``, ``(name, args...)`` for a function."""
    if not isinstance(text, str) or len(text) > MAX_TEXT:
        raise UnsupportedText("number text")
    tokens: list[str] = []
    for m in _TOKEN.finditer(text):
        if m.group(0).strip():
            tokens.append(m.group(m.lastindex or 0))
    if len(tokens) > MAX_NODES:
        raise UnsupportedText("number text too long")
    pos = 0

    def peek() -> str:
        return tokens[pos] if pos < len(tokens) else ""

    def eat(t: str) -> None:
        nonlocal pos
        if peek() != t:
            raise UnsupportedText(f"expression {text!r}")
        pos += 1

    def expr(depth: int) -> Node:
        if depth > 50:
            raise UnsupportedText("expression nested too deeply")
        v = term(depth)
        while peek() in ("+", "-"):
            op = peek()
            eat(op)
            v = (op, v, term(depth))
        return v

    def term(depth: int) -> Node:
        v = unary(depth)
        while peek() in ("*", "/"):
            op = peek()
            eat(op)
            v = (op, v, unary(depth))
        return v

    def unary(depth: int) -> Node:
        if peek() in ("-", "+"):
            op = peek()
            eat(op)
            v = unary(depth + 1)
            return ("neg", v) if op == "-" else v
        v = atom(depth)
        if peek() == "**":
            eat("**")
            return ("**", v, unary(depth + 1))
        return v

    def atom(depth: int) -> Node:
        nonlocal pos
        t = peek()
        if t == "(":
            eat("(")
            v = expr(depth + 1)
            eat(")")
            return v
        if t in _NAMES:
            pos += 1
            if t == "pi":
                return ("pi",)
            eat("(")
            args = [expr(depth + 1)]
            while peek() == ",":
                eat(",")
                args.append(expr(depth + 1))
            eat(")")
            if len(args) != _NAMES[t]:
                raise UnsupportedText(f"{t} takes {_NAMES[t]} arguments")
            return (t, *args)
        if t and t[0].isdigit():
            pos += 1
            return ("q", Fraction(t))
        raise UnsupportedText(f"expression {text!r}")

    tree = expr(0)
    if pos != len(tokens):
        raise UnsupportedText(f"expression {text!r}")
    return tree


def _rational(node: Node) -> Fraction:
    """The value of a tree with no atom (an exponent, a rational radicand)."""
    op = node[0]
    if op == "q":
        return node[1]
    if op == "neg":
        return -_rational(node[1])
    if op in ("+", "-", "*", "/"):
        a, b = _rational(node[1]), _rational(node[2])
        if op == "/" and b == 0:
            raise ZeroDivisionError("division by zero in the spec's number")
        return _checked(a + b if op == "+" else a - b if op == "-" else a * b if op == "*"
                        else a / b)
    if op == "**":
        base, e = _rational(node[1]), _rational(node[2])
        if e.denominator == 1 and abs(e) <= MAX_POWER and (base or e >= 0):
            _bounded(_bits(base) * abs(int(e)), base)
            return _checked(base ** int(e))
    raise UnsupportedText("an exponent must be rational")


def _rational_or_none(node: Node) -> Fraction | None:
    """The value of a tree with no atom, or None for a tree with one."""
    try:
        return _rational(node)
    except UnsupportedText:
        return None


def _pi_multiple(node: Node) -> Fraction:
    """``c`` for a tree of value ``c*pi`` (an angle)."""
    op = node[0]
    if op == "pi":
        return Fraction(1)
    if op == "neg":
        return -_pi_multiple(node[1])
    if op in ("+", "-"):
        a, b = _pi_multiple(node[1]), _pi_multiple(node[2])
        return a + b if op == "+" else a - b
    if op == "*":
        for x, y in ((node[1], node[2]), (node[2], node[1])):
            if _has_pi(x) and not _has_pi(y):
                return _pi_multiple(x) * _rational(y)
    if op == "/" and not _has_pi(node[2]):
        d = _rational(node[2])
        if d:
            return _pi_multiple(node[1]) / d
    raise UnsupportedText("an angle must be a rational multiple of pi")


def _has_pi(node: Node) -> bool:
    return node[0] == "pi" or any(isinstance(x, tuple) and _has_pi(x) for x in node[1:])


def _root_atom(node: Node) -> tuple[Node, Fraction] | None:
    """``(x, e)`` for a root ``x**e`` (``e`` not an integer), else None."""
    op = node[0]
    if op == "sqrt" or op == "cbrt":
        return node[1], Fraction(1, 2 if op == "sqrt" else 3)
    if op == "root":
        n = _rational(node[2])
        if n.denominator != 1 or n < 2:
            raise UnsupportedText("root(x, n) needs an integer n >= 2")
        return node[1], Fraction(1, n.numerator)
    if op == "**":
        e = _rational(node[2])
        return None if e.denominator == 1 else (node[1], e)
    return None


def _atoms(node: Node, out: set[tuple[Any, ...]]) -> None:
    """Collect the atoms (module docstring, 1): ``("root", b, q)`` for ``r**(p/q)`` with
    ``r = b**k`` rational (``q`` the denominator of ``k*p/q``), ``("root", x, q)`` for an
    irrational radicand's tree ``x`` (its own atoms first), ``("angle", c)`` for a
    tangent of ``c*pi``."""
    op = node[0]
    if op == "pi":
        raise UnsupportedText("pi is not algebraic")
    root = _root_atom(node)
    if root is not None:
        x, e = root
        r = _rational_or_none(x)
        if r is None:
            _atoms(x, out)
            out.add(("root", x, e.denominator))
        elif r < 0:
            raise UnsupportedText("a root of a negative number")
        elif r not in (0, 1):
            b, k = _perfect_power(r)
            if (e * k).denominator != 1:   # else r**e is rational: no atom
                out.add(("root", b, (e * k).denominator))
        return
    if op in ("tan", "sin", "cos"):
        c = _pi_multiple(node[1])
        out.add(("angle", c if op == "tan" else c / 2))
        return
    for x in node[1:]:
        if isinstance(x, tuple):
            _atoms(x, out)


class _Values:
    """A tree's value, its atoms' values given by the subclass (:meth:`_root`,
    :meth:`_tangent`)."""

    def value(self, node: Node) -> Value:
        op = node[0]
        if op == "q":
            return node[1]
        if op == "neg":
            return -self.value(node[1])
        root = _root_atom(node)
        if root is not None:
            x, e = root
            r = _rational_or_none(x)
            if r is None:
                return self._root(x, e)
            if r < 0:
                raise UnsupportedText("a root of a negative number")
            if r in (0, 1):
                if r == 0 and e < 0:
                    raise ZeroDivisionError("division by zero in the spec's number")
                return r
            base, j = _perfect_power(r)   # r**e = base**(j*e)
            if (j * e).denominator == 1:
                return _power(base, j * e)
            return self._root(base, j * e)
        if op in ("+", "-", "*", "/"):
            a, b = self.value(node[1]), self.value(node[2])
            if op == "/" and not b:
                raise ZeroDivisionError("division by zero in the spec's number")
            return _checked(a + b if op == "+" else a - b if op == "-" else a * b if op == "*"
                            else a / b)
        if op == "**":
            return _power(self.value(node[1]), _rational(node[2]))
        if op == "tan":
            return self._tan(_pi_multiple(node[1]))
        if op in ("sin", "cos"):
            c = _pi_multiple(node[1]) % 2
            if c == 1:
                return Fraction(0 if op == "sin" else -1)
            t = self._tan(c / 2)
            return (2 * t if op == "sin" else 1 - t * t) / (1 + t * t)
        raise UnsupportedText(f"{op}")

    def _tan(self, c: Fraction) -> Value:
        """``tan(c*pi)``: ``c`` reduced to ``[-1/2, 1/2)``, ``-1/2`` a pole (so is every
        odd multiple of ``pi/2``: ``tan(pi/2)`` is no number)."""
        c = c - floor(c + Fraction(1, 2))
        if c == Fraction(-1, 2):
            raise ZeroDivisionError("tan of an odd multiple of pi/2")
        return Fraction(0) if c == 0 else self._tangent(c)

    def _root(self, base: Fraction | Node, e: Fraction) -> Value:
        """``base**e``: ``base`` a rational (no perfect power) or an irrational
        radicand's tree, ``e`` not an integer."""
        raise NotImplementedError

    def _tangent(self, c: Fraction) -> Value:
        """``tan(c*pi)`` for ``0 < |c| < 1/2``."""
        raise NotImplementedError


class _InField(_Values):
    """The text in the certificate's Q(sqrt d) (``d = 0``: Q), or :class:`_Outside`."""

    def __init__(self, d: int) -> None:
        self.d = d

    def _root(self, base: Fraction | Node, e: Fraction) -> Value:
        if isinstance(base, Fraction) and e.denominator == 2 and self.d:
            ratio = base / self.d   # sqrt(base) = sqrt(ratio)*sqrt(d)
            n, m = _kth_root(ratio.numerator, 2), _kth_root(ratio.denominator, 2)
            if n is not None and m is not None:
                return _power(Num(Fraction(0), Fraction(n, m), self.d), 2 * e)
        raise _Outside

    def _tangent(self, c: Fraction) -> Value:
        if abs(c) == Fraction(1, 4):
            return Fraction(4 * c)
        raise _Outside


_SHIFTS = (0, *(s * k for k in range(1, 9) for s in (1, -1)))
"""The ``c`` tried for a primitive element ``Z + c*Y`` (module docstring, 3): 0, 1, -1,
..., 8, -8.  In a product of fields only finitely many ``c`` fail (those where two
conjugates of ``gamma`` meet), and the first few rarely do."""
_PRECISION = (8, 16, 32, 64, 128, 256, 400)
"""Bits of the enclosures tried when isolating a primitive element."""


class _Ring(_Values):
    """K for a set of atoms (module docstring, 3): ``self.field`` (None for Q), the
    values of ``tan(pi/L)`` and of each base's ``b**(1/q_b)`` in it."""

    def __init__(self, atoms: set[tuple[Any, ...]]) -> None:
        self.field: AlgField | None = None
        self.tan1: Fraction | Alg = Fraction(0)
        self.L = lcm(*(Fraction(a[1]).denominator for a in atoms if a[0] == "angle"))
        if self.L > MAX_DEGREE + 2:
            raise UnsupportedText(f"an angle pi/{self.L}: degree over {MAX_DEGREE}")
        if self.L > 2:   # else every tangent is 0 or a pole
            poly = _tan_poly(self.L)
            self.field = _field(poly, *isolate_root(poly, 1))
            self.tan1 = self.field.theta()
        self.qs: dict[Any, int] = {}   # per base (a rational or a tree) its q_b
        for a in atoms:
            if a[0] == "root":
                self.qs[a[1]] = lcm(self.qs.get(a[1], 1), a[2])
        rational = sorted(b for b in self.qs if isinstance(b, Fraction))
        nested = sorted((b for b in self.qs if not isinstance(b, Fraction)),
                        key=lambda x: (_size(x), repr(x)))
        self.roots: dict[Any, Fraction | Alg] = {}
        for b in rational + nested:
            radicand = b if isinstance(b, Fraction) else self.value(b)
            self.roots[b] = self._adjoin(radicand, self.qs[b])

    def _root(self, base: Fraction | Node, e: Fraction) -> Value:
        return _power(self.roots[base], e * self.qs[base])

    def _tangent(self, c: Fraction) -> Value:
        k = int(c * self.L)
        re: Any = Fraction(1)   # re + i*imv = (1 + i*t)**|k|, t = tan(pi/L)
        imv: Any = Fraction(0)
        for _ in range(abs(k)):
            re, imv = re - imv * self.tan1, imv + re * self.tan1
        return imv / re if k > 0 else -(imv / re)

    def _adjoin(self, a: Value, q: int) -> Fraction | Alg:
        """``a**(1/q)``, K replaced by K(a**(1/q)) (module docstring, 3)."""
        if sign(a) < 0:
            raise UnsupportedText("a root of a negative number")
        if sign(a) == 0:
            return Fraction(0)
        f = self.field
        m = f.modulus if f is not None else [Fraction(0), Fraction(1)]   # K = Q[Y]/(m)
        n = len(m) - 1
        size = n * q
        if size > MAX_DEGREE:
            raise UnsupportedText(f"a field of degree {size}, over {MAX_DEGREE}")
        r = a.rational() if isinstance(a, Alg) else a
        if isinstance(r, Fraction):   # a rational radicand: its root may be rational
            num, den = _kth_root(r.numerator, q), _kth_root(r.denominator, q)
            if num is not None and den is not None:
                return Fraction(num, den)
        av = _coordinates(a, n)
        unit = [Fraction(0)] * size
        targets = [list(unit), list(unit)]   # Y and Z in the basis Y^i Z^j (index j*n + i)
        if n > 1:
            targets[0][1] = Fraction(1)
        else:
            targets[0][0] = -m[0]   # Y = -m[0] in Q[Y]/(Y + m[0])
        targets[1][n] = Fraction(1)
        for c in _SHIFTS if n > 1 else (0,):
            powers = [[Fraction(1), *unit[1:]]]
            for _ in range(size):
                powers.append(_times_gamma(powers[-1], av, m, q, c))
            solved = _solve(powers[:size], [powers[size], *targets])
            if solved is not None:
                break
        else:
            raise UnsupportedText("no primitive element for a nested radical")
        relation, s, t = solved
        poly = squarefree([-x for x in relation] + [Fraction(1)])
        if len(poly) < 3:
            raise UnsupportedText("a nested radical's field collapsed to Q")
        new = _field(poly, *self._isolate(poly, a, q, c))
        image = new.element(s)
        self.field = new
        self.tan1 = _image(self.tan1, image)
        self.roots = {b: _image(v, image) for b, v in self.roots.items()}
        return new.element(t)

    def _isolate(self, poly: list[Fraction], a: Value, q: int, c: int
                 ) -> tuple[Fraction, Fraction]:
        """An interval isolating ``gamma* = a**(1/q) + c*alpha`` among ``poly``'s roots."""
        f, count = self.field, sturm_counter(poly)
        for bits in _PRECISION:
            width = Fraction(1, 1 << bits)
            if f is not None and isinstance(a, Alg):
                alo, ahi = f.enclose(a, width)
            else:   # K = Q: a is rational
                alo = ahi = a   # type: ignore[assignment]
            if alo <= 0:
                continue
            scale = 1 << (bits * q)
            lo = Fraction(_floor_root(floor(alo * scale), q) - 1, 1 << bits)
            hi = Fraction(_floor_root(-floor(-ahi * scale), q) + 1, 1 << bits)
            if f is not None and c:
                ylo, yhi = f.enclose(f.theta(), width)
                lo, hi = (lo + c * ylo, hi + c * yhi) if c > 0 else (lo + c * yhi, hi + c * ylo)
            if _at(poly, lo) and _at(poly, hi) and count(lo, hi) == 1:
                return lo, hi
        raise UnsupportedText("a nested radical's root was not isolated")


def _field(poly: list[Fraction], lo: Fraction, hi: Fraction) -> AlgField:
    """A text's field: its bisections bounded by ``MAX_TEXT_REFINE``."""
    try:
        field = AlgField(poly, lo, hi)
    except ValueError as exc:
        raise UnsupportedText(f"the text's field: {exc}") from None
    field.max_refine = MAX_TEXT_REFINE
    return field


def _size(node: Node) -> int:
    return 1 + sum(_size(x) for x in node[1:] if isinstance(x, tuple))


def _at(p: list[Fraction], x: Any) -> Any:
    """``p(x)`` (Horner), ``x`` a rational or a field element."""
    v: Any = Fraction(0)
    for c in reversed(p):
        v = v * x + c
    return v


def _image(x: Fraction | Alg, image: Value) -> Any:
    """``x = p(alpha)`` as ``p(image)``."""
    return _at(x.coefficients, image) if isinstance(x, Alg) else x


def _coordinates(a: Value, n: int) -> list[Fraction]:
    """``a`` (in K: a rational or an Alg) in K's basis ``1, Y, ..., Y^(n-1)``."""
    cs: list[Any] = a.field.element(a.coefficients).coefficients if isinstance(a, Alg) \
        else [a]
    return cs + [Fraction(0)] * (n - len(cs))


def _reduce(p: list[Fraction], m: list[Fraction]) -> list[Fraction]:
    """``p`` modulo the monic ``m``, as ``deg m`` coefficients."""
    n, p = len(m) - 1, list(p)
    for i in range(len(p) - 1, n - 1, -1):
        c = p[i]
        if c:
            for j in range(n):
                p[i - n + j] -= c * m[j]
    return (p + [Fraction(0)] * n)[:n]


def _times_gamma(v: list[Fraction], a: list[Fraction], m: list[Fraction], q: int, c: int
                 ) -> list[Fraction]:
    """``(Z + c*Y) * v`` in R = K[Z]/(Z^q - a), K = Q[Y]/(m), on coordinates (index
    ``j*n + i`` for ``Y^i Z^j``)."""
    n = len(m) - 1
    blocks = [v[j * n:(j + 1) * n] for j in range(q)]
    product = [Fraction(0)] * (2 * n - 1)   # Z^q = a: the top block times a
    for i, x in enumerate(blocks[-1]):
        if x:
            for k, y in enumerate(a):
                product[i + k] += x * y
    out = [_reduce(product, m), *blocks[:-1]]   # Z * v
    if c:
        for j in range(q):
            shifted = _reduce([Fraction(0), *blocks[j]], m)
            out[j] = [x + c * y for x, y in zip(out[j], shifted)]
    return [x for block in out for x in block]


def _solve(columns: list[list[Fraction]], rights: list[list[Fraction]]
           ) -> list[list[Fraction]] | None:
    """The coordinates of each of ``rights`` over the basis ``columns`` (exact Gauss
    elimination), or None when the columns are not a basis."""
    size = len(columns)
    rows = [[columns[k][r] for k in range(size)] + [b[r] for b in rights] for r in range(size)]
    for k in range(size):
        pivot = next((r for r in range(k, size) if rows[r][k]), None)
        if pivot is None:
            return None
        rows[k], rows[pivot] = rows[pivot], rows[k]
        inv = 1 / rows[k][k]
        rows[k] = [x * inv for x in rows[k]]
        for r in range(size):
            if r != k and rows[r][k]:
                f = rows[r][k]
                rows[r] = [x - f * y for x, y in zip(rows[r], rows[k])]
    return [[rows[r][size + j] for r in range(size)] for j in range(len(rights))]


@lru_cache(maxsize=256)
def _perfect_power(r: Fraction) -> tuple[Fraction, int]:
    """``(b, k)`` with ``r = b**k`` and ``k`` the largest such (``r > 0``, ``r != 1``),
    so that roots of ``16`` and ``2`` share the base 2.  With ``r = b**K``, ``b`` no
    perfect power, ``r`` is a ``p``-th power exactly when ``p`` divides ``K``: so ``b`` is
    reached by taking prime roots while they exist, ``p`` at most the bits of ``r``'s
    numerator and denominator other than 1 (a ``p``-th power of an integer ``>= 2`` has
    at least ``p`` bits)."""
    n, m, k = r.numerator, r.denominator, 1
    if _bits(r) > MAX_RADICAND_BITS:   # a 32,000-bit radicand took 36 s
        raise UnsupportedText(f"a root of a number of more than {MAX_RADICAND_BITS} bits")
    p = 2
    while p <= min(x.bit_length() for x in (n, m) if x > 1):
        a, b = _kth_root(n, p), _kth_root(m, p)
        if a is not None and b is not None:
            n, m, k = a, b, k * p
        else:
            p = _next_prime(p)
    return Fraction(n, m), k


def _next_prime(p: int) -> int:
    p += 1
    while any(p % d == 0 for d in range(2, isqrt(p) + 1)):
        p += 1
    return p


def _floor_root(n: int, k: int) -> int:
    """The largest integer ``a >= 0`` with ``a**k <= n`` (``n >= 0``): Newton's
    iteration on integers from ``2**ceil(bits/k) > a``, which decreases while above the
    root (the arithmetic-geometric mean inequality) and stops at it."""
    if n < 2:
        return n
    x = 1 << -(-n.bit_length() // k)
    while True:
        y = ((k - 1) * x + n // x ** (k - 1)) // k
        if y >= x:
            return x
        x = y


def _kth_root(n: int, k: int) -> int | None:
    """The integer ``a`` with ``a**k == n``, or None."""
    a = _floor_root(n, k)
    return a if a ** k == n else None


def _power(x: Value, e: Fraction) -> Value:
    """``x**e`` for an integer ``e`` (square and multiply)."""
    if e.denominator != 1 or abs(e) > MAX_POWER * MAX_DEGREE:
        raise UnsupportedText(f"a power must be an integer of at most {MAX_POWER * MAX_DEGREE}")
    k = int(e)
    if k < 0:
        if not x:
            raise ZeroDivisionError("division by zero in the spec's number")
        x, k = 1 / x, -k
    _bounded(_bits(x) * k, x)
    out: Value = Fraction(1)
    while k:
        if k & 1:
            out = _checked(out * x)
        k >>= 1
        if k:
            x = _checked(x * x)
    return out


def _bits(x: Value) -> int:
    """The most bits of the integers that hold ``x``."""
    if isinstance(x, Alg):
        return max([abs(c).bit_length() for c in x.cs] + [x.den.bit_length()])
    if isinstance(x, Num):
        return max(abs(x.p).bit_length(), abs(x.r).bit_length(), x.q.bit_length())
    return max(abs(x.numerator).bit_length(), x.denominator.bit_length())


def _bounded(bits: int, x: Value) -> None:
    """UnsupportedText if ``bits`` is over the bound for ``x``'s kind."""
    bound = MAX_ELEMENT_BITS if isinstance(x, Alg) else MAX_BITS
    if bits > bound:
        raise UnsupportedText(f"a number of more than {bound} bits")


def _checked(x: Any) -> Any:
    """``x``, a value of at most ``MAX_BITS`` bits, ``MAX_ELEMENT_BITS`` in a field (else
    UnsupportedText)."""
    _bounded(_bits(x), x)
    return x


def _tan_poly(n: int) -> list[Fraction]:
    """``Im((1 + iX)**n) / X``, lowest degree first: its roots are ``tan(k*pi/n)`` for
    ``0 < |k| < n/2``."""
    from math import comb
    out = [Fraction(0)] * n
    for j in range(1, n + 1, 2):
        out[j - 1] = Fraction(comb(n, j) * (-1) ** ((j - 1) // 2))
    while not out[-1]:
        out.pop()
    g = 0
    for c in out:
        g = gcd(g, int(c))
    return [c / g for c in out]


def own_value(text: object) -> Fraction | Alg:
    """The text's value in its own field K (module docstring, 3): a rational, or an
    element of K (``value.field``)."""
    tree = parse(text)
    atoms: set[tuple[Any, ...]] = set()
    _atoms(tree, atoms)
    v = _Ring(atoms).value(tree)
    assert not isinstance(v, Num)
    return v


class Embedding:
    """The certificate's field Q(theta) mapped into the text's K (module docstring, 4),
    one K per set of atoms (the slope's with a text's); ``field`` None: Q."""

    def __init__(self, field: AlgField | None, slope: object, slope_text: object) -> None:
        self.field, self.slope_tree = field, parse(slope_text)
        if not isinstance(slope, (Alg, Fraction)):
            raise ValueError("the slope is not a number of the certificate's field")
        cs = slope.coefficients if isinstance(slope, Alg) else [slope]
        if field is not None and len(cs) == 1:
            raise ValueError("a rational slope in a field of degree >= 2")
        if len(cs) > 2:
            raise UnsupportedText("a slope of degree >= 3 must be c0 + c1*theta in its field")
        self.slope = slope
        self.slope_atoms: set[tuple[Any, ...]] = set()
        _atoms(self.slope_tree, self.slope_atoms)
        self._rings: dict[frozenset[tuple[Any, ...]], tuple[_Ring, Value]] = {}
        self._ring(self.slope_atoms)

    def _ring(self, atoms: set[tuple[Any, ...]]) -> tuple[_Ring, Value]:
        key = frozenset(atoms | self.slope_atoms)
        got = self._rings.get(key)
        if got is None:
            if len(self._rings) >= MAX_FIELDS:
                raise UnsupportedText(f"texts of more than {MAX_FIELDS} fields")
            ring = _Ring(set(key))
            v = ring.value(self.slope_tree)
            w: Value = v   # a rational certificate: theta unused, the slope is v
            if self.field is not None:
                if not isinstance(v, Alg):
                    raise ValueError("the spec's slope is rational, the certificate's "
                                     "field of degree >= 2")
                c0, c1 = self.slope.coefficients   # type: ignore[union-attr]
                w = (v - c0) / c1
                lo, hi = self.field.initial
                if _at(self.field.poly, w) or not lo < w < hi:
                    raise ValueError("the spec's slope is not the certificate's")
            elif v != self.slope:
                raise ValueError("the spec's slope is not the certificate's")
            got = self._rings[key] = (ring, w)
        return got

    def same(self, text: object, x: Fraction | Alg) -> bool:
        """Whether the number ``text`` is ``x``, an element of the certificate's field."""
        tree = parse(text)
        atoms: set[tuple[Any, ...]] = set()
        _atoms(tree, atoms)
        ring, w = self._ring(atoms)
        return not (ring.value(tree) - (x if self.field is None else _image(x, w)))


class Reader:
    """The spec's number texts for one certificate's field (module docstring): built on
    the spec's slope text, which must be the certificate's slope (else ValueError)."""

    def __init__(self, field: Field, slope: Number, slope_text: object) -> None:
        self.field, self.slope, self.slope_text = field, slope, slope_text
        self._alg: AlgField | None = field.alg   # a quadratic field's: built when needed
        self._embedding: Embedding | None = None
        if field.alg is not None:
            self._embedding = Embedding(field.alg, slope, slope_text)
        elif not self.same(slope_text, slope):
            raise ValueError("the spec's slope is not the certificate's")

    def same(self, text: object, x: Number) -> bool:
        """Whether the number ``text`` is ``x``, a number of the certificate's field."""
        if self.field.alg is None:
            try:
                return bool(_InField(self.field.d).value(parse(text)) == x)
            except _Outside:
                pass
        return self._own().same(text, self._over_theta(x))

    def _own(self) -> Embedding:
        """The text's own field (module docstring, 3-4); for Q or Q(sqrt d), built the
        first time a text leaves it."""
        if self._embedding is None:
            if self.field.degree == 2:
                self._alg = _field(self.field.minpoly, *self.field.interval)
            self._embedding = Embedding(self._alg, self._over_theta(self.slope),
                                        self.slope_text)
        return self._embedding

    def _over_theta(self, x: Number) -> Fraction | Alg:
        """``x`` of Q(sqrt d), ``a + b*sqrt(d)``, as ``c0 + c1*theta`` in Q(theta)."""
        if not isinstance(x, Num):
            return x
        if not x.b:
            return x.a
        theta, alg = self.field.theta, self._alg   # theta = t0 + t1*sqrt(d), t1 != 0
        if alg is None or not isinstance(theta, Num):
            raise ValueError("a number a + b*sqrt(d) outside a quadratic field")
        c1 = x.b / theta.b
        return alg.element([x.a - c1 * theta.a, c1])
