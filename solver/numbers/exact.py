"""Exact numbers: rationals (gmpy2 ``mpq``) and elements of a real number field Q(s).

Every coordinate the engine meets lies in Q(s), where s is the slope: lengths and
``y0`` are rational, and the relative slopes are s and 1/s.  For a rational slope
the engine works in ``mpq`` alone.  For an irrational algebraic slope it works in
:class:`Algebraic` elements of a :class:`NumberField`: ``a + b*sqrt(d)`` for a quadratic
field (:mod:`solver.numbers.quadratic`), a FLINT polynomial modulo the minimal polynomial
for higher degrees (:mod:`solver.numbers.polynomial`).

No float decides anything.  Quadratic signs compare squares; other signs and floors
come from ``arb`` balls whose precision is raised until they decide, and an element is
zero exactly when its coefficients are.  A slope's field (minimal polynomial, isolating
interval, enclosures of the generator) is built once per expression and shared by every
spec of the process (:func:`from_sympy` interns it).

sympy and FLINT are loaded on first use (a field, a sympy expression): a process that
meets only rationals, such as ``pipechain decide`` on a rational spec, never imports them.
A slope in a quadratic field that the parser's fast path reads (:mod:`solver.numbers.surds`)
becomes a field through :func:`quadratic_number`, without sympy: the same field
``from_sympy`` gives (fields of degree 2 are interned by their generator's value), which
finds sympy's isolating interval and generator only when asked (a certificate, a pickle).
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING, Any, Union

import gmpy2
from gmpy2 import mpq

from solver.errors import InvalidNumber
from solver.numbers.algebraic import MPQ, Algebraic, sympy_rational
from solver.numbers.quadratic import Quadratic, surd_text

if TYPE_CHECKING:
    import sympy
    from flint import arb, fmpq_poly

__all__ = [
    "Algebraic",
    "Number",
    "NumberField",
    "as_number",
    "as_rational",
    "from_sympy",
    "is_positive",
    "is_rational",
    "quadratic_number",
    "to_float",
    "to_text",
]

_SMALL_PRIMES = [p for p in range(2, 1000) if all(p % q for q in range(2, int(p**0.5) + 1))]


class NumberField:
    """Q(theta) for a real algebraic theta, given by its minimal polynomial and a root interval.

    ``minpoly`` holds rational coefficients, lowest degree first, monic.  ``(lo, hi)``
    is a rational interval containing theta and no other root; it only shrinks.
    A quadratic field also holds ``theta = t0 + t1*sqrt(d)``; one built without sympy
    (:func:`quadratic_number`) gets ``root`` (+1 for the larger root, -1 for the smaller)
    instead of an interval, and finds sympy's interval and its generator on first use.
    """

    def __init__(self, generator: sympy.Expr | None, minpoly: Sequence[mpq],
                 lo: mpq | None, hi: mpq | None, *, root: int = 0) -> None:
        self._generator = generator
        self.minpoly = tuple(mpq(c) for c in minpoly)
        self.degree = len(self.minpoly) - 1
        self._lo: mpq | None = None if lo is None else mpq(lo)
        self._hi: mpq | None = None if hi is None else mpq(hi)
        self._balls: dict[int, arb] = {}
        if self.degree == 2:
            self._init_quadratic(root)
            self.one: Algebraic = Quadratic(self, mpq(1), mpq(0))
            self.theta: Algebraic = Quadratic(self, self.t0, self.t1)
        else:
            from flint import fmpq_poly

            from solver.numbers.polynomial import Polynomial

            self.one = Polynomial(self, fmpq_poly([1]))
            self.theta = Polynomial(self, fmpq_poly([0, 1]))

    @property
    def generator(self) -> sympy.Expr:
        """The sympy expression of theta; built on first use for a field made without sympy
        (:func:`quadratic_number`), as ``t0 + t1*sqrt(d)``, which sympy puts in the
        canonical form the parser's expression has."""
        if self._generator is None:
            import sympy

            self._generator = sympy_rational(self.t0) + sympy_rational(self.t1) * sympy.sqrt(
                int(self.d))
        return self._generator

    @property
    def lo(self) -> mpq:
        """The lower end of theta's isolating interval (sympy's, found on first use)."""
        if self._lo is None:
            self._isolate()
        assert self._lo is not None
        return self._lo

    @lo.setter
    def lo(self, value: mpq) -> None:
        self._lo = value

    @property
    def hi(self) -> mpq:
        if self._hi is None:
            self._isolate()
        assert self._hi is not None
        return self._hi

    @hi.setter
    def hi(self, value: mpq) -> None:
        self._hi = value

    def _isolate(self) -> None:
        """The interval from_sympy finds for a quadratic field: sympy's isolating interval
        of the minimal polynomial, bisected until it leaves out t0 (see _init_quadratic)."""
        import sympy

        x = sympy.Symbol("x")
        monic = sympy.Poly([sympy_rational(c) for c in reversed(self.minpoly)], x, domain="QQ")
        self._lo, self._hi = _isolating_interval(self.generator, monic)
        while self.lo <= self.t0 <= self.hi:
            self.refine()

    @cached_property
    def modulus(self) -> fmpq_poly:
        """The minimal polynomial as a FLINT polynomial (the reduction of Polynomial)."""
        from flint import fmpq_poly

        from solver.numbers.polynomial import to_fmpq

        return fmpq_poly([to_fmpq(c) for c in self.minpoly])

    def __repr__(self) -> str:
        return f"NumberField({self.generator})"

    def __reduce__(self) -> tuple[object, tuple[object, ...]]:
        # a field pickles as its generator (and, when it has them, its minimal polynomial
        # and isolating interval) and unpickles as that process's interned field: the
        # data spare that process sympy's minimal polynomial (a parse sent to a worker)
        if self._lo is None or self._hi is None:
            return _field_of, (self.generator,)
        return _field_of, (self.generator, self.minpoly, self._lo, self._hi)

    def _init_quadratic(self, root: int) -> None:
        m0, m1 = self.minpoly[0], self.minpoly[1]
        disc = m1 * m1 - 4 * m0
        n = int(disc.numerator) * int(disc.denominator)  # sqrt(disc) = sqrt(n) / den
        s = 1
        for p in _SMALL_PRIMES:
            while n % (p * p) == 0:
                n //= p * p
                s *= p
        if gmpy2.is_square(n):  # pragma: no cover - an irreducible quadratic
            raise ArithmeticError("the minimal polynomial has rational roots")
        self.d = gmpy2.mpz(n)
        self.t0 = -m1 / 2
        if not root:  # given an interval: the two roots lie either side of t0
            while self.lo <= self.t0 <= self.hi:
                self.refine()
            root = 1 if self.lo > self.t0 else -1
        self.t1 = mpq(s, 2 * int(disc.denominator)) * root

    def _minpoly_at(self, t: mpq) -> mpq:
        acc = mpq(0)
        for c in reversed(self.minpoly):
            acc = acc * t + c
        return acc

    def refine(self) -> None:
        """Halve the isolating interval of theta (exact rational bisection)."""
        mid = (self.lo + self.hi) / 2
        f_mid = self._minpoly_at(mid)
        if f_mid == 0:  # impossible for an irreducible polynomial of degree >= 2
            raise ArithmeticError("minimal polynomial has a rational root")
        if (self._minpoly_at(self.lo) < 0) == (f_mid < 0):
            self.lo = mid
        else:
            self.hi = mid

    def theta_ball(self, prec: int) -> arb:
        """A certified enclosure of theta at ``prec`` bits (cached per precision)."""
        ball = self._balls.get(prec)
        if ball is None:
            ball = self._theta_ball(prec)
        return ball

    def _theta_ball(self, prec: int) -> arb:
        from flint import arb

        from solver.numbers.certified import enclose, precision
        from solver.numbers.polynomial import to_fmpq

        # the generator's own enclosure is rigorous (it is theta by definition)
        ball = enclose(self.generator, prec)
        if ball is None or not ball.is_finite():
            # no closed form FLINT evaluates: bisect the isolating interval
            while (self.hi - self.lo) * (mpq(2) ** prec) > 1:
                self.refine()
            with precision(prec):
                lo, hi = to_fmpq(self.lo), to_fmpq(self.hi)
                ball = arb((lo + hi) / 2, (hi - lo) / 2)
        self._balls[prec] = ball
        return ball

    def evaluate(self, p: fmpq_poly, prec: int, *, exact_scale: bool = True) -> arb:
        """A certified enclosure of ``p(theta)`` at ``prec`` bits.

        With ``exact_scale=False`` it encloses ``p(theta)`` times the (positive) common
        denominator of ``p``: same sign, one division less.
        """
        from flint import ctx

        theta = self.theta_ball(prec)
        old = ctx.prec
        ctx.prec = prec
        try:
            value = p.numer()(theta)
            return value / p.denom() if exact_scale else value
        finally:
            ctx.prec = old

    def element(self, value: Union[int, mpq]) -> Algebraic:
        if self.degree == 2:
            return Quadratic(self, mpq(value), mpq(0))
        from flint import fmpq_poly

        from solver.numbers.polynomial import Polynomial, to_fmpq

        return Polynomial(self, fmpq_poly([to_fmpq(mpq(value))]))

    @cached_property
    def powers(self) -> list[sympy.Expr]:
        return [self.generator**i for i in range(self.degree)]


Number = Union[mpq, Algebraic]


def _field_of(generator: sympy.Expr, minpoly: Sequence[mpq] | None = None,
              lo: mpq | None = None, hi: mpq | None = None) -> NumberField:
    """The interned field of ``generator``; one with the data of a pickled field is built
    from them, without sympy, if this process has none yet (:data:`_SEEDED`)."""
    if minpoly is not None:
        _SEEDED.setdefault(generator, (tuple(minpoly), lo, hi))
    try:
        field = from_sympy(generator)[1]
    finally:
        _SEEDED.pop(generator, None)
    assert field is not None
    return field


_SEEDED: dict[Any, tuple[tuple[mpq, ...], mpq | None, mpq | None]] = {}
"""Minimal polynomials and isolating intervals of fields being unpickled, by generator:
:func:`_interned` takes one instead of asking sympy (the data come from this program's
own worker processes, the only source of pickles it reads)."""


def is_positive(expr: sympy.Expr) -> bool:
    """Whether a real algebraic ``expr`` is > 0, exactly.

    A ball enclosure decides when it excludes 0; otherwise the expression's minimal
    polynomial and isolating interval do (exact, see :func:`from_sympy`).
    """
    return _is_positive(expr)


def _is_positive(expr: Any) -> bool:
    if isinstance(expr, MPQ | int):  # a plain rational slope (solver.spec): no sympy
        return bool(expr > 0)
    if isinstance(expr, Algebraic):  # a slope the parser's fast path built: no sympy
        return expr.sign() > 0
    return _is_positive_expr(expr)


@lru_cache(maxsize=1024)
def _is_positive_expr(expr: sympy.Expr) -> bool:
    import sympy

    from solver.numbers.certified import certified_sign

    if isinstance(expr, sympy.Rational):
        return bool(expr > 0)
    sign = certified_sign(expr, max_prec=1024)
    if sign is not None:
        return sign > 0
    value, _field = from_sympy(expr)
    return (value.sign() if isinstance(value, Algebraic) else (value > 0) - (value < 0)) > 0


def from_sympy(expr: sympy.Expr | mpq, *, where: str = "") -> tuple[Number, NumberField | None]:
    """Turn an exact real algebraic sympy expression into a :data:`Number`.

    Returns the number and the field it lives in (``None`` for a rational).
    The field's generator is ``expr`` itself, and it is interned: the same expression
    gives the same field, built once per process.  When sympy cannot find a minimal
    polynomial, :class:`~solver.errors.InvalidNumber` names the input field ``where``.

    >>> import sympy
    >>> from_sympy(sympy.Rational(3, 7))
    (mpq(3,7), None)
    >>> from_sympy(sympy.sqrt(2))[1] is from_sympy(sympy.sqrt(2))[1]
    True

    An ``mpq`` (a plain rational the parser read without sympy) is itself, and so is an
    element of a field (a slope :func:`quadratic_number` built), with its field.
    """
    if isinstance(expr, MPQ):
        return expr, None
    if isinstance(expr, Algebraic):
        return expr, expr.field
    import sympy

    expr = sympy.nsimplify(expr) if expr.is_Float else expr
    if expr.is_Rational:
        return mpq(int(expr.p), int(expr.q)), None
    try:
        return _interned(expr)
    except _NoMinimalPolynomial as exc:
        raise InvalidNumber(f"cannot compute an exact minimal polynomial for {expr}",
                            field=where) from exc.__cause__


class _NoMinimalPolynomial(Exception):
    pass


@lru_cache(maxsize=512)
def _interned(expr: sympy.Expr) -> tuple[Number, NumberField | None]:
    seeded = _SEEDED.get(expr)
    if seeded is not None:
        field = NumberField(expr, *seeded)
    else:
        import sympy

        x = sympy.Symbol("x")
        try:
            poly = sympy.Poly(sympy.minimal_polynomial(expr, x), x, domain="QQ")
        except (NotImplementedError, ValueError) as exc:
            raise _NoMinimalPolynomial from exc
        if poly.degree() == 1:
            root = -poly.all_coeffs()[1] / poly.all_coeffs()[0]
            return mpq(int(root.p), int(root.q)), None
        monic = poly.monic()
        coeffs = [mpq(int(c.p), int(c.q)) for c in reversed(monic.all_coeffs())]
        lo, hi = _isolating_interval(expr, monic)
        field = NumberField(expr, coeffs, lo, hi)
    if field.degree == 2:
        field = _QUADRATIC_FIELDS.setdefault(_quadratic_key(field.t0, field.t1, field.d), field)
    return field.theta, field


_QUADRATIC_FIELDS: dict[tuple[mpq, mpq, int], NumberField] = {}
"""Quadratic fields by their generator's value, shared by from_sympy and quadratic_number."""


def _quadratic_key(a: mpq, b: mpq, d: Any) -> tuple[mpq, mpq, int]:
    """The key of ``a + b*sqrt(d)``: its monic minimal polynomial and which root it is."""
    return a * a - b * b * d, -2 * a, 1 if b > 0 else -1


def quadratic_number(a: mpq, b: mpq, d: int) -> tuple[Number, NumberField | None]:
    """``a + b*sqrt(d)`` (``d`` not a square) as from_sympy gives it for that value.

    The same number in the same field: its minimal polynomial is ``x**2 - 2*a*x +
    a**2 - b**2*d``, of which it is the larger root when ``b > 0``, and a field is
    interned by these (a field from_sympy built first is the one returned), so no sympy
    is needed; the field finds sympy's isolating interval only if it is asked for.
    """
    a, b = mpq(a), mpq(b)
    if not b:
        return a, None
    key = _quadratic_key(a, b, d)
    field = _QUADRATIC_FIELDS.get(key)
    if field is None:
        field = NumberField(None, (key[0], key[1], mpq(1)), None, None, root=key[2])
        field = _QUADRATIC_FIELDS.setdefault(key, field)
    return field.theta, field


def _isolating_interval(expr: sympy.Expr, monic: sympy.Poly) -> tuple[mpq, mpq]:
    """The isolating interval of ``monic`` (exact, from sympy) that holds ``expr`` (by balls)."""
    import sympy
    from flint import arb

    from solver.numbers.certified import enclose
    from solver.numbers.polynomial import to_fmpq

    intervals = [(mpq(int(lo.p), int(lo.q)), mpq(int(hi.p), int(hi.q)))
                 for (lo, hi), _mult in monic.intervals()]
    prec = 64
    while prec <= 1 << 16:
        ball = enclose(expr, prec)
        if ball is None:
            break
        hits = [(lo, hi) for lo, hi in intervals
                if not (ball < arb(to_fmpq(lo)) or ball > arb(to_fmpq(hi)))]
        if len(hits) == 1:
            return hits[0]
        prec *= 4
    # no enclosure: sympy's own exact real-root comparison
    for lo, hi in intervals:  # pragma: no cover - the parser only builds enclosable shapes
        if sympy.Rational(int(lo.numerator), int(lo.denominator)) <= expr <= sympy.Rational(
                int(hi.numerator), int(hi.denominator)):
            return lo, hi
    raise ArithmeticError(f"no isolating interval found for {expr}")  # pragma: no cover


def as_rational(x: Number) -> mpq | None:
    """``x`` as an ``mpq`` when it is rational (also inside a number field), else None."""
    if isinstance(x, Algebraic):
        if isinstance(x, Quadratic):
            return mpq(x.a) if not x.b else None
        coeffs = x.coeffs
        return mpq(coeffs[0]) if not any(coeffs[1:]) else None
    return mpq(x)


def is_rational(x: Number) -> bool:
    """Whether ``x`` is a rational number (an ``mpq``, or a rational element of a field)."""
    return as_rational(x) is not None


def as_number(value: Union[int, mpq], field: NumberField | None) -> Number:
    """Embed a rational into ``field`` (or keep it an ``mpq`` when ``field`` is None)."""
    return mpq(value) if field is None else field.element(value)


def to_text(x: Number | sympy.Expr) -> str:
    """Exact text: ``"19/4"`` for a rational, a sympy-parseable expression otherwise.

    A sympy expression (a parsed slope) prints as sympy prints it, cached: printing a sum
    costs more than deciding a short trajectory.
    """
    if isinstance(x, MPQ):
        q = x
    elif isinstance(x, Algebraic):
        q = as_rational(x)
        if q is not None:
            return to_text(q)
        if isinstance(x, Quadratic):
            text = surd_text(x.a, x.b, x.field.d)  # sympy's text, without sympy
            if text is not None:
                return text
        import sympy

        if isinstance(x, Quadratic):
            return str(sympy_rational(x.a) + sympy_rational(x.b) * sympy.sqrt(int(x.field.d)))
        return str(x.to_sympy())
    elif _is_sympy(x):
        return _sympy_text(x)
    else:
        q = mpq(x)
    return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"


def _is_sympy(x: object) -> bool:
    """Whether ``x`` is a sympy object (sympy is imported only if one can exist)."""
    import sys

    sympy = sys.modules.get("sympy")
    return sympy is not None and isinstance(x, sympy.Basic)


@lru_cache(maxsize=1024)
def _sympy_text(expr: sympy.Basic) -> str:
    return str(expr)


def to_float(x: Number) -> float:
    return float(x)


gmpy2.get_context().precision = 64
