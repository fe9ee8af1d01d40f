"""Exact arithmetic in Q(theta), theta a real algebraic number of any degree.

The certificate gives theta by a polynomial ``A`` (rational coefficients, lowest degree
first) and a rational interval ``[lo, hi]``.  The checker verifies, with a Sturm
sequence (:func:`sturm_count`), that ``A`` is squarefree and has exactly one real root
in ``(lo, hi)``, neither end a root; that root is theta.  An element is ``p(theta)`` for
a polynomial ``p`` of degree below ``deg A``, held as integers over one denominator
(:class:`Alg`); a product is reduced modulo ``A``.

**Zero and sign, whether or not ``A`` is irreducible.**  The checker does not test
irreducibility (that is factoring).  So a nonzero ``p`` of lower degree may vanish at
theta when ``A`` has a factor of lower degree.  The zero test is therefore
``g = gcd(p, A)`` vanishing at theta, decided thus: ``g`` divides ``A``, which is
squarefree with theta its only root in ``[lo, hi]``, so ``g`` has at most one root
there, a simple one, and it is theta exactly when ``g(lo)`` and ``g(hi)`` differ in sign
(neither is 0, as ``A`` is not 0 at the ends).  When the test finds theta a root of
``g`` of lower degree, ``A`` is replaced by ``g`` (monic): theta's minimal polynomial
divides it, every element is still its representative modulo ``g``, and ``p`` is 0
there.  (When ``g(theta) != 0`` and ``g`` is not constant, ``A`` becomes ``A/g``.)  So
``A`` only ever shrinks to factors that keep theta, and a sign is never wrong.

A nonzero value's sign comes from a rational interval evaluation (Horner on integers:
:meth:`AlgField._interval`) of ``p`` on the field's isolating interval, which is
bisected (the sign of ``A`` at the midpoint) until the evaluation excludes 0.  The
refined interval is kept by the field, so later signs start from it.  The gcd is
computed only when a few bisections have not excluded 0 (a value that may be zero); after
it, a small nonzero value is bisected on in growing groups (one interval evaluation per
group), each midpoint's sign computed on integers.
Plain integers and :class:`fractions.Fraction` only; no floats.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from itertools import pairwise
from math import gcd
from typing import Any

from certcheck.ordered import Ordered

__all__ = ["MAX_BITS", "MAX_DEGREE", "MAX_REFINE", "Alg", "AlgField", "isolate_root", "squarefree",
           "sturm_count", "sturm_counter"]

MAX_DEGREE = 32
MAX_BITS = 512
"""The largest degree of a field's polynomial, and the bits of its integer coefficients
(its primitive multiple's) and of its interval's ends: its Sturm sequence and a gcd with
it then take about a second at worst (degree 32, 500-bit coefficients)."""
MAX_REFINE = 20_000
"""Bisections of the isolating interval the checker makes in all, per field."""
_TRY = 6
"""Bisections tried for one sign before the zero test (the gcd) is run."""

Poly = list[Fraction]   # lowest degree first, no trailing zero (the zero polynomial: [])


def _trim(p: list[Any]) -> list[Any]:
    while p and not p[-1]:
        p.pop()
    return p


def _divmod(p: Poly, q: Poly) -> tuple[Poly, Poly]:
    """Quotient and remainder of ``p`` by ``q != 0`` over Q."""
    r, lead, dq = list(p), q[-1], len(q) - 1
    quot = [Fraction(0)] * max(0, len(p) - dq)
    for i in range(len(p) - 1, dq - 1, -1):
        c = r[i] / lead
        if c:
            quot[i - dq] = c
            for j, x in enumerate(q):
                r[i - dq + j] -= c * x
    return _trim(quot), _trim(r[:dq])


def _gcd(p: Poly, q: Poly) -> Poly:
    """The monic gcd over Q (``[]`` for two zero polynomials), by the primitive remainder
    sequence on integers (:func:`_prem`): a remainder over Q, scaled to a primitive
    integer polynomial, so the coefficients do not swell as they do over Q."""
    a, b = _primitive(p), _primitive(q)
    while b:
        a, b = b, _primitive(_prem(a, b))
    return [Fraction(c, a[-1]) for c in a] if a else []


def _integers(p: Poly) -> list[int]:
    """A positive multiple of ``p`` with integer coefficients."""
    den = 1
    for c in p:
        den = den * c.denominator // gcd(den, c.denominator)
    return [int(c * den) for c in p]


def _primitive(p: Poly | list[int]) -> list[int]:
    """``p`` times a positive rational: integers with no common factor."""
    q = _trim(list(p) if all(type(c) is int for c in p) else _integers([Fraction(c) for c in p]))
    g = 0
    for c in q:
        g = gcd(g, c)
    return [c // g for c in q] if g > 1 else q


def _prem(a: list[int], b: list[int]) -> list[int]:
    """A positive multiple of the remainder of ``a`` by ``b`` (integers): pseudo-division
    by ``b`` made to lead positive, so the multiple is a power of its leading coefficient."""
    if b[-1] < 0:
        b = [-c for c in b]
    lead, db = b[-1], len(b) - 1
    r = list(a)
    while len(r) - 1 >= db and r:
        c, shift = r[-1], len(r) - 1 - db
        r = [x * lead for x in r]
        for j, y in enumerate(b):
            r[shift + j] -= c * y
        _trim(r)
    return r


def _derivative(p: Poly) -> Poly:
    return _trim([i * c for i, c in enumerate(p)][1:])


def _value(p: Poly, x: Fraction) -> Fraction:
    v = Fraction(0)
    for c in reversed(p):
        v = v * x + c
    return v


def _homogeneous(cs: list[int], t: int, d: int) -> int:
    """``d**n * p(t/d)`` for ``p = sum cs[i] x^i`` of degree ``n`` (integers, no
    fraction: its sign is ``p(t/d)``'s for ``d > 0``)."""
    v, power = cs[-1], 1
    for c in reversed(cs[:-1]):
        power *= d
        v = v * t + c * power
    return v


def _sign(x: Any) -> int:
    return (x > 0) - (x < 0)


def _sturm(p: Poly) -> list[Poly]:
    """A Sturm sequence of ``p``: each term a positive multiple of the next remainder's
    negative (so the sign changes at any point are the classical sequence's)."""
    seq = [_primitive(p), _primitive(_derivative(p))]
    while seq[-1]:
        seq.append(_primitive([-c for c in _prem(seq[-2], seq[-1])]))
    return [[Fraction(c) for c in q] for q in seq[:-1]]


def _variations(seq: list[Poly], x: Fraction) -> int:
    signs = [s for s in (_sign(_value(p, x)) for p in seq) if s]
    return sum(a != b for a, b in pairwise(signs))


def sturm_count(p: Poly, lo: Fraction, hi: Fraction) -> int:
    """The number of distinct real roots of ``p`` in ``(lo, hi]`` (Sturm's theorem), or
    -1 when ``p`` is not squarefree (its Sturm sequence ends in a non-constant)."""
    return sturm_counter(p)(lo, hi)


def sturm_counter(p: Poly) -> Callable[[Fraction, Fraction], int]:
    """:func:`sturm_count` for one ``p`` on many intervals: its Sturm sequence built once."""
    seq = _sturm(p)
    if len(seq[-1]) > 1:
        return lambda lo, hi: -1
    return lambda lo, hi: _variations(seq, lo) - _variations(seq, hi)


def squarefree(p: Poly) -> Poly:
    """``p / gcd(p, p')``: the same roots, each simple (``p`` not constant)."""
    return _divmod(p, _gcd(p, _derivative(p)))[0]


def isolate_root(p: Poly, k: int) -> tuple[Fraction, Fraction]:
    """An interval with rational ends, neither a root, holding the ``k``-th smallest
    positive root of the squarefree ``p`` and no other root (bisection by Sturm counts)."""
    bound = 1 + max(abs(c / p[-1]) for c in p[:-1])   # Cauchy's: every root below it
    seq = _sturm(p)
    lo, hi, below = Fraction(0), Fraction(bound), 0   # `below`: roots in (0, lo]
    if _value(p, lo) == 0 or _variations(seq, lo) - _variations(seq, hi) < k:
        raise ValueError(f"no {k}-th positive root")
    for _ in range(MAX_REFINE):
        inside = _variations(seq, lo) - _variations(seq, hi)
        if inside == 1 and below == k - 1:
            return lo, hi
        mid = (lo + hi) / 2
        if _value(p, mid) == 0:
            mid = (lo + 2 * hi) / 3 if _value(p, (lo + 2 * hi) / 3) else (2 * lo + hi) / 3
        left = _variations(seq, lo) - _variations(seq, mid)
        if below + left >= k:
            hi = mid
        else:
            lo, below = mid, below + left
    raise ValueError("root isolation did not converge")


class AlgField:
    """Q(theta) for the one root theta of ``poly`` in ``(lo, hi)`` (module docstring)."""

    def __init__(self, poly: list[Fraction], lo: Fraction, hi: Fraction) -> None:
        poly = _trim([Fraction(c) for c in poly])
        if not 2 <= len(poly) - 1 <= MAX_DEGREE:
            raise ValueError(f"a field's polynomial must have degree 2..{MAX_DEGREE}")
        if any(abs(c).bit_length() > MAX_BITS for c in _primitive(poly)) or any(
                max(x.numerator.bit_length(), x.denominator.bit_length()) > MAX_BITS
                for x in (lo, hi)):
            raise ValueError(f"a field's polynomial or interval has numbers over {MAX_BITS} "
                             "bits")
        if not lo < hi or _value(poly, lo) == 0 or _value(poly, hi) == 0:
            raise ValueError("the interval must be lo < hi, neither end a root")
        count = sturm_count(poly, lo, hi)
        if count == -1:
            raise ValueError("the field's polynomial is not squarefree")
        if count != 1:
            raise ValueError(f"the interval holds {count} roots of the polynomial, not one")
        self.degree = len(poly) - 1   # the announced degree: coefficient lists' length
        self.poly, self.initial = poly, (lo, hi)   # as given: theta its one root in (lo, hi)
        self.refined = 0
        self.max_refine = MAX_REFINE   # a text's own field sets a lower one (expression)
        self._set_modulus([c / poly[-1] for c in poly])
        den = lo.denominator * hi.denominator
        self._lo, self._hi, self._den = lo.numerator * hi.denominator, \
            hi.numerator * lo.denominator, den
        self._left = _sign(_value(self.modulus, lo))

    def _set_modulus(self, monic: Poly) -> None:
        self.modulus = monic
        den = 1
        for c in monic:
            den = den * c.denominator // gcd(den, c.denominator)
        self._mod_int = [int(c * den) for c in monic]   # primitive up to a common factor
        self.n = len(monic) - 1

    @property
    def interval(self) -> tuple[Fraction, Fraction]:
        return Fraction(self._lo, self._den), Fraction(self._hi, self._den)

    def element(self, coeffs: list[Fraction]) -> Alg:
        """``sum coeffs[i] * theta**i``."""
        cs = [Fraction(c) for c in coeffs]
        den = 1
        for c in cs:
            den = den * c.denominator // gcd(den, c.denominator)
        return self._reduced([int(c * den) for c in cs], den)

    def theta(self) -> Alg:
        return self.element([Fraction(0), Fraction(1)])

    def _reduced(self, cs: list[int], den: int) -> Alg:
        """``(sum cs[i] theta^i) / den`` reduced modulo the field's polynomial."""
        m, n = self._mod_int, self.n
        lead = m[-1]
        if len(cs) > n:
            cs = list(cs)
            for i in range(len(cs) - 1, n - 1, -1):
                c = cs[i]
                if c:
                    if lead != 1:
                        cs = [x * lead for x in cs]
                        den *= lead
                    for j in range(n):
                        cs[i - n + j] -= c * m[j]
                cs[i] = 0
            del cs[n:]
        return _alg(self, cs, den)

    # -- signs ---------------------------------------------------------------------
    def _interval(self, cs: list[int]) -> int:
        """The sign of ``sum cs[i] x^i`` on the whole current interval, or 0 if unknown."""
        lo, hi, _ = self._horner(cs)
        return 1 if lo > 0 else -1 if hi < 0 else 0

    def _horner(self, cs: list[int]) -> tuple[int, int, int]:
        """``(lo, hi, s)``: ``sum cs[i] x^i`` lies in ``[lo/s, hi/s]`` on the current
        interval (homogeneous interval Horner on integers: ``x = t/D`` with ``t`` in
        ``[a, b]``, ``s = D^k``)."""
        a, b, d = self._lo, self._hi, self._den
        k = len(cs) - 1
        lo = hi = cs[k]
        scale = 1
        for i in range(k - 1, -1, -1):
            scale *= d
            ps = (lo * a, lo * b, hi * a, hi * b)
            c = cs[i] * scale
            lo, hi = min(ps) + c, max(ps) + c
        return lo, hi, scale

    def enclose(self, x: Alg, width: Fraction) -> tuple[Fraction, Fraction]:
        """Rational bounds on ``x``, at most ``width`` apart: the interval evaluation on
        the field's interval, bisected until it is that narrow (within ``MAX_REFINE``)."""
        while True:
            if len(x.cs) > self.n:   # the modulus shrank
                x = self._reduced(x.cs, x.den)
            if not x.cs:
                return Fraction(0), Fraction(0)
            lo, hi, scale = self._horner(x.cs)
            if Fraction(hi - lo, scale * x.den) <= width:
                return Fraction(lo, scale * x.den), Fraction(hi, scale * x.den)
            self._bisect()

    def _bisect(self) -> None:
        self.refined += 1
        if self.refined > self.max_refine:
            raise ValueError(f"a sign needs more than {self.max_refine} bisections")
        a, b, d = 2 * self._lo, 2 * self._hi, 2 * self._den
        mid = (a + b) // 2
        s = _sign(_homogeneous(self._mod_int, mid, d))
        if s == 0:   # theta is rational: the modulus shrinks to x - mid/d
            self._set_modulus([Fraction(-mid, d), Fraction(1)])
            self._lo, self._hi, self._den = 2 * mid - 1, 2 * mid + 1, 2 * d
            self._left = -1
            return
        if s == self._left:
            self._lo, self._hi, self._den = mid, b, d
        else:
            self._lo, self._hi, self._den = a, mid, d

    def sign(self, x: Alg) -> int:
        """The sign of ``x``, exactly (module docstring)."""
        cs = x.cs
        if len(cs) > self.n:   # the modulus shrank since x was made
            x = self._reduced(cs, x.den)
            cs = x.cs
        if not cs:
            return 0
        if len(cs) == 1:
            return _sign(cs[0])
        for tries in range(MAX_REFINE):
            s = self._interval(cs)
            if s:
                return s
            if tries == _TRY and self._is_zero([Fraction(c) for c in cs]):
                return 0
            for _ in range(1 + max(0, tries - _TRY)):   # a small value: bisect on
                self._bisect()
        raise ValueError("sign undecided")

    def _is_zero(self, p: Poly) -> bool:
        """Whether ``p(theta) = 0``, by ``gcd(p, A)`` (module docstring); shrinks ``A``."""
        g = _gcd(self.modulus, _trim(p))
        if len(g) <= 1:
            return False
        lo, hi = self.interval
        if _sign(_value(g, lo)) != _sign(_value(g, hi)):
            self._set_modulus(g)
            self._left = _sign(_value(g, lo))
            return True
        rest = _divmod(self.modulus, g)[0]
        self._set_modulus(rest)
        self._left = _sign(_value(rest, lo))
        return False

    def inverse(self, x: Alg) -> Alg:
        """``1/x`` (``x != 0``) by the extended Euclid algorithm on integers
        (:func:`_cofactor`); a common factor ``g`` of ``x`` and the modulus has
        ``g(theta) != 0`` (``x`` is not 0), so the modulus becomes ``A/g`` and it is tried
        again."""
        if self.sign(x) == 0:
            raise ZeroDivisionError("division by zero")
        if len(x.cs) > self.n:
            x = self._reduced(x.cs, x.den)
        while True:
            g0 = 0
            for c in x.cs:
                g0 = gcd(g0, c)
            s, common = _cofactor([c // g0 for c in x.cs], _primitive(self.modulus))
            if s is not None:   # x = g0*p(theta)/den and s*p = 1: 1/x = den*s/g0
                return self.element([v * x.den / g0 for v in s])
            self._is_zero([Fraction(c, common[-1]) for c in common])
            x = self._reduced(x.cs, x.den)


def _cofactor(p: list[int], a: list[int]) -> tuple[list[Fraction] | None, list[int]]:
    """``(s, [])`` with ``s*p = 1`` modulo ``a`` (integer polynomials, ``p`` of lower
    degree), or ``(None, g)`` with ``g`` a common factor of positive degree.  The
    remainders are primitive integer polynomials (:func:`_pdivmod`), and each cofactor
    ``s_i`` follows its remainder: ``r_i = s_i*p`` modulo ``a`` throughout."""
    r0, r1 = a, p
    s0: list[Fraction] = []
    s1 = [Fraction(1)]
    while len(r1) > 1:
        if r1[-1] < 0:
            r1, s1 = [-c for c in r1], [-c for c in s1]
        m, q, r = _pdivmod(r0, r1)   # m*r0 = q*r1 + r
        if not r:
            return None, r1
        g = 0
        for c in r:
            g = gcd(g, c)
        s2 = _trim(_sub([c * m for c in s0], _mul([Fraction(c) for c in q], s1)))
        r0, r1, s0, s1 = r1, [c // g for c in r], s1, [c / g for c in s2]
    return [c / r1[0] for c in s1], []


def _pdivmod(a: list[int], b: list[int]) -> tuple[int, list[int], list[int]]:
    """``(m, q, r)`` with ``m*a = q*b + r``, ``m = lead(b)**(deg a - deg b + 1)``, ``deg r <
    deg b`` (integer pseudo-division; ``lead(b) > 0``)."""
    lead, db = b[-1], len(b) - 1
    k = len(a) - 1 - db
    if k < 0:
        return 1, [], list(a)
    q, r = [0] * (k + 1), list(a)
    for i in range(k, -1, -1):
        c = r[db + i]
        q = [x * lead for x in q]
        r = [x * lead for x in r]
        q[i] += c
        for j, y in enumerate(b):
            r[i + j] -= c * y
    return lead ** (k + 1), q, _trim(r[:db])


def _mul(p: Poly, q: Poly) -> Poly:
    if not p or not q:
        return []
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


def _sub(p: Poly, q: Poly) -> Poly:
    n = max(len(p), len(q))
    zero = Fraction(0)
    return [(p[i] if i < len(p) else zero) - (q[i] if i < len(q) else zero) for i in range(n)]


def _alg(field: AlgField, cs: list[int], den: int) -> Alg:
    while cs and not cs[-1]:
        cs.pop()
    g = den
    for c in cs:
        g = gcd(g, c)
        if g == 1:
            break
    if den < 0:
        g = -g
    if g != 1:
        cs, den = [c // g for c in cs], den // g
    x = object.__new__(Alg)
    x.field, x.cs, x.den = field, cs, den
    return x


class Alg(Ordered):
    """``(sum cs[i] * theta^i) / den`` in an :class:`AlgField` (integers, ``den > 0``,
    no common factor, no trailing zero).  Compared exactly by the field's sign."""

    __slots__ = ("cs", "den", "field")

    field: AlgField
    cs: list[int]
    den: int

    @property
    def coefficients(self) -> list[Fraction]:
        return [Fraction(c, self.den) for c in self.cs]

    def _plus(self, o: object, k: int) -> Alg:
        """``self + k*o`` (``k`` is 1 or -1)."""
        f, cs, d = self.field, self.cs, self.den
        if type(o) is Alg:
            if o.field is not f:
                raise ValueError("numbers from two different fields")
            oc, od = o.cs, o.den
            if len(cs) < len(oc):
                out = [c * d for c in oc] if k == 1 else [-c * d for c in oc]
                for i, c in enumerate(cs):
                    out[i] += c * od
            else:
                out = [c * od for c in cs]
                for i, c in enumerate(oc):
                    out[i] += k * c * d
            return _alg(f, out, d * od)
        if type(o) is int or isinstance(o, Fraction):
            n, m = o.numerator, o.denominator
            out = [c * m for c in cs] if m != 1 else list(cs)
            if out:
                out[0] += k * n * d
            else:
                out = [k * n * d]
            return _alg(f, out, d * m)
        return NotImplemented

    def __add__(self, o: object) -> Alg:
        return self._plus(o, 1)

    __radd__ = __add__

    def __sub__(self, o: object) -> Alg:
        return self._plus(o, -1)

    def __rsub__(self, o: object) -> Alg:
        return (-self)._plus(o, 1)

    def __neg__(self) -> Alg:
        x = object.__new__(Alg)
        x.field, x.cs, x.den = self.field, [-c for c in self.cs], self.den
        return x

    def __mul__(self, o: object) -> Alg:
        f = self.field
        if type(o) is Alg:
            if o.field is not f:
                raise ValueError("numbers from two different fields")
            a, b = self.cs, o.cs
            if not a or not b:
                return _alg(f, [], 1)
            out = [0] * (len(a) + len(b) - 1)
            for i, x in enumerate(a):
                if x:
                    for j, y in enumerate(b):
                        out[i + j] += x * y
            return f._reduced(out, self.den * o.den)
        if type(o) is int or isinstance(o, Fraction):
            n, m = o.numerator, o.denominator
            if n == 1 and m == 1:
                return self
            return _alg(f, [c * n for c in self.cs], self.den * m)
        return NotImplemented

    __rmul__ = __mul__

    def inverse(self) -> Alg:
        return self.field.inverse(self)

    def __truediv__(self, o: object) -> Alg:
        if type(o) is int or isinstance(o, Fraction):
            return self * (1 / Fraction(o))
        if type(o) is Alg:
            return self * o.inverse()
        return NotImplemented

    def __rtruediv__(self, o: object) -> Alg:
        if type(o) is int or isinstance(o, Fraction):
            return self.inverse() * o
        return NotImplemented

    def __pow__(self, k: int) -> Alg:
        if type(k) is not int or k < 0:
            raise ValueError("only non-negative integer powers")
        out, base = self.field.element([Fraction(1)]), self
        while k:
            if k & 1:
                out = out * base
            base, k = base * base, k >> 1
        return out

    def sign(self) -> int:
        return self.field.sign(self)

    def rational(self) -> Fraction | None:
        """The value if it is rational, else None (a constant representative; with a
        reducible polynomial a rational value may have another one: then None too)."""
        x = self if len(self.cs) <= self.field.n else self.field._reduced(self.cs, self.den)
        if len(x.cs) > 1:
            return None
        return Fraction(x.cs[0] if x.cs else 0, x.den)

    def __bool__(self) -> bool:
        return self.sign() != 0

    def __eq__(self, o: object) -> bool:
        if type(o) is Alg or type(o) is int or isinstance(o, Fraction):
            return (self - o).sign() == 0
        return NotImplemented

    def __hash__(self) -> int:
        q = self.rational()
        return hash(q) if q is not None else hash((tuple(self.cs), self.den))

    def __repr__(self) -> str:
        terms = [f"{Fraction(c, self.den)}*t^{i}" for i, c in enumerate(self.cs) if c]
        return " + ".join(terms) or "0"
