"""A symbolic height: affine forms ``a + b * t`` in the entry height ``t = y0``.

The partition runs the ordinary engine once per piece with ``y0`` replaced by
:class:`Affine` numbers.  Every branch the engine takes is a comparison of two affine
forms; it is decided at a representative height ``t*`` and recorded as a linear
constraint on ``t``.  A :class:`Validity` keeps the open interval ``(lo, hi)`` around
``t*`` on which every recorded constraint holds, so on that whole interval the engine
takes exactly the same branches: same outcome, same bounces, same itinerary.

When ``t*`` itself lies on a constraint boundary (a corner or a fold boundary passes
exactly through it), the comparison raises :class:`Degenerate` and the caller treats
``t*`` as a single point.

A form is stored centred on the representative, as ``v + b * (t - t*)``: ``v`` is the
value the concrete engine would compute at ``t*``, so a branch is decided by the sign
of ``v`` alone, and the interval is kept as offsets ``(lo - t*, hi - t*)``, against which
a constraint is checked at the one end its root can lie on (one product and one sum).
The interval that results is exactly the one of the uncentred forms.
"""

from __future__ import annotations

import math
from typing import Any

from gmpy2 import mpq

from solver.engine import junction
from solver.engine.run import Decision, Outcome
from solver.geometry import Chain
from solver.numbers.exact import Algebraic, Number, as_number

__all__ = ["Affine", "Degenerate", "Validity", "run_symbolic"]


class Degenerate(Exception):
    """The representative height lies exactly on a branch boundary."""


class Validity:
    """The representative ``t*`` and the open interval around it where all branches agree."""

    __slots__ = ("dhi", "dlo", "sample")

    def __init__(self, sample: Number, lo: Number, hi: Number) -> None:
        self.sample = sample
        self.dlo, self.dhi = lo - sample, hi - sample

    @property
    def lo(self) -> Number:
        return self.sample + self.dlo  # type: ignore[no-any-return]

    @property
    def hi(self) -> Number:
        return self.sample + self.dhi  # type: ignore[no-any-return]

    def keep_sign(self, v: Any, b: Any) -> int:
        """Sign of ``v + b*(t - t*)`` at ``t*``; shrink ``(lo, hi)`` so it holds throughout."""
        if not b:
            return (v > 0) - (v < 0)
        if v > 0:
            # the root -v/b lies below t* when b > 0: check the low end, else the high end
            if b > 0:
                if v + b * self.dlo < 0:
                    self.dlo = -v / b
            elif v + b * self.dhi < 0:
                self.dhi = -v / b
            return 1
        if v < 0:
            if b < 0:
                if v + b * self.dlo > 0:
                    self.dlo = -v / b
            elif v + b * self.dhi > 0:
                self.dhi = -v / b
            return -1
        raise Degenerate


_new = object.__new__
_MPQ = type(mpq(0))


class Affine:
    """``a + b * t``; arithmetic with numbers and other forms, comparisons via Validity.

    Stored as ``v + b * (t - t*)`` (the module docstring); ``a`` is derived.
    """

    __slots__ = ("b", "v", "val")

    def __init__(self, a: Any, b: Any, v: Validity) -> None:
        self.v, self.b, self.val = a + b * v.sample, b, v

    @property
    def a(self) -> Any:
        return self.v - self.b * self.val.sample

    # the arithmetic builds results without __init__: it is the partition's inner loop
    def __add__(self, o: object) -> Affine:
        n = _new(Affine)
        if type(o) is Affine:
            n.v, n.b = self.v + o.v, self.b + o.b
        else:
            n.v, n.b = self.v + o, self.b
        n.val = self.val
        return n

    __radd__ = __add__

    def __sub__(self, o: object) -> Affine:
        n = _new(Affine)
        if type(o) is Affine:
            n.v, n.b = self.v - o.v, self.b - o.b
        else:
            n.v, n.b = self.v - o, self.b
        n.val = self.val
        return n

    def __rsub__(self, o: object) -> Affine:
        n = _new(Affine)
        n.v, n.b, n.val = o - self.v, -self.b, self.val
        return n

    def __neg__(self) -> Affine:
        n = _new(Affine)
        n.v, n.b, n.val = -self.v, -self.b, self.val
        return n

    def __mul__(self, o: object) -> Affine:
        if type(o) is Affine:
            if o.b != 0 and self.b != 0:
                raise TypeError("the product of two symbolic heights is not affine")
            if o.b == 0:
                o = o.v
            else:
                return o * self.v
        n = _new(Affine)
        n.v, n.b, n.val = self.v * o, self.b * o, self.val
        return n

    __rmul__ = __mul__

    def __truediv__(self, o: object) -> Affine:
        if type(o) is Affine:
            if o.b != 0:
                raise TypeError("division by a symbolic height")
            o = o.v
        n = _new(Affine)
        n.v, n.b, n.val = self.v / o, self.b / o, self.val
        return n

    def _sign(self, o: object) -> int:
        if type(o) is Affine:
            return self.val.keep_sign(self.v - o.v, self.b - o.b)
        return self.val.keep_sign(self.v - o, self.b)

    def __lt__(self, o: object) -> bool:
        return self._sign(o) < 0

    def __le__(self, o: object) -> bool:
        return self._sign(o) <= 0

    def __gt__(self, o: object) -> bool:
        return self._sign(o) > 0

    def __ge__(self, o: object) -> bool:
        return self._sign(o) >= 0

    def __eq__(self, o: object) -> bool:
        return self._sign(o) == 0

    def __bool__(self) -> bool:
        return self.val.keep_sign(self.v, self.b) != 0

    def __hash__(self) -> int:
        if self.b != 0:
            raise TypeError("a varying symbolic height is not hashable")
        return hash(self.v)

    def __floor__(self) -> int:
        v, b = self.v, self.b
        n = math.floor(v)
        if b:
            # strict on both sides: at an integer the engine takes another branch
            keep = self.val.keep_sign
            keep(v - n, b)
            keep(v - (n + 1), b)
        return n

    def at(self, t: Number) -> Number:
        return self.v + self.b * (t - self.val.sample)  # type: ignore[no-any-return]


def run_symbolic(chain: Chain, validity: Validity, slope: Number, heading: str, *,
                 budget: int) -> Decision:
    """The engine's step-by-step run from the entrance at the symbolic height, inlined.

    The same walk as ``run(chain, EntranceStart(Affine(0, 1, validity), slope, heading),
    accelerate=False)``, comparison for comparison (so the same Degenerate, the same
    ``(lo, hi)`` and the same decision, its point taken at ``t*``), with each coordinate
    kept as its value ``v`` at ``t*`` and a small integer ``e`` instead of an
    :class:`Affine` object: the partition's inner loop pays no object per operation.

    Why an integer.  Moving ``t`` moves the trajectory parallel to itself, so every
    coordinate's ``b`` (its derivative in ``t``) is ``0`` or ``+-m`` with a magnitude ``m``
    fixed by the coordinate and the segment's parity: ``w`` in even (horizontal) segments
    and ``u`` in odd ones have ``m = 1``, ``u`` in even and ``w`` in odd ones ``m = s``.
    (At the start ``b_w = 1``; a junction turns ``b_w`` into ``b_u = b_w * r`` and back
    with ``1/r``; a crossing moves ``b_u`` of one segment to ``b_w`` of the next, whose
    ``r`` is the inverse; in a corridor ``b_u = 0``; at most one of ``b_u, b_w`` is
    nonzero.)  So ``b = e * m`` with ``e`` in ``{-1, 0, 1}``, and the constraint
    ``v + b*(t - t*)`` of :meth:`Validity.keep_sign`, checked against an end offset ``d``,
    is ``v + e * (m*d)``: the interval is kept twice, as offsets ``(dlo, dhi)`` and as
    ``(s*dlo, s*dhi)``, with their negatives, and a constraint is one comparison of ``v``
    with one of them; only a constraint that cuts the interval pays a product, to
    update the other pair.  Every value is the one :meth:`Validity.keep_sign` computes
    (``-v/b`` is ``-e*v`` or ``-e*v/s``), exactly.  ``e == 0`` is a constant (the engine's
    plain numbers), whose comparisons record nothing and never raise.  A property test
    holds the two to the same answers (``tests/property/test_symbolic_run.py``).
    """
    from solver.engine.run import _in_field

    rational = not isinstance(slope, Algebraic)
    if rational and all(type(x) is _MPQ for x in (slope, validity.sample, validity.dlo,
                                                  validity.dhi)):
        return _run_scaled(chain, validity, slope, heading)
    if _quadratic_heights(slope, validity):
        return _run_quadratic(chain, validity, slope, heading, budget=budget)
    if not rational:
        from solver.symbolic_pairs import pair_heights, run_pairs

        heights = pair_heights(slope, validity)   # degree >= 3, heights a + b/s
        if heights is not None:                   # pairs of integers
            return run_pairs(chain, validity, slope, heading, budget=budget, heights=heights)
    field_ = None if rational else slope.field  # type: ignore[union-attr]
    one = as_number(1, field_)
    if rational:
        lengths, ends, vertex_sets = chain.lengths, chain.corridor_ends, chain.local_vertices
    else:
        lengths, ends, vertex_sets = _in_field(chain, field_)  # type: ignore[assignment,arg-type]
    zero = 0 * one
    inverse = one / slope
    slopes, inverses = (slope, inverse), (inverse, slope)
    limit = None if rational else budget
    floor = math.floor
    # the interval's end offsets in units of m = 1 (lo1, hi1) and m = s (los, his), and
    # their negatives
    lo1, hi1 = validity.dlo, validity.dhi
    los, his = lo1 * slope, hi1 * slope
    nlo1, nhi1, nlos, nhis = -lo1, -hi1, -los, -his

    def cut_lo(a: Any, unit_s: bool) -> None:
        # the low end moves to offset a (in units of m); the other pair follows
        nonlocal lo1, nlo1, los, nlos
        if unit_s:
            los, nlos = a, -a
            lo1 = a * inverse
            nlo1 = -lo1
        else:
            lo1, nlo1 = a, -a
            los = a * slope
            nlos = -los

    def cut_hi(a: Any, unit_s: bool) -> None:
        nonlocal hi1, nhi1, his, nhis
        if unit_s:
            his, nhis = a, -a
            hi1 = a * inverse
            nhi1 = -hi1
        else:
            hi1, nhi1 = a, -a
            his = a * slope
            nhis = -his

    def keep(v: Any, e: int, unit_s: bool) -> int:
        # Validity.keep_sign(v, e * m): the sign at t*, and the interval cut to keep it
        if v > 0:
            if e > 0:
                if v < (nlos if unit_s else nlo1):   # v + b*dlo < 0
                    cut_lo(-v, unit_s)
            elif v < (his if unit_s else hi1):       # v + b*dhi < 0
                cut_hi(v, unit_s)
            return 1
        if v < 0:
            if e < 0:
                if v > (los if unit_s else lo1):     # v + b*dlo > 0
                    cut_lo(v, unit_s)
            elif v > (nhis if unit_s else nhi1):     # v + b*dhi > 0
                cut_hi(-v, unit_s)
            return -1
        raise Degenerate

    def floor_of(v: Any, e: int, unit_s: bool) -> int:
        # Affine.__floor__: keep(v - n, b) and keep(v - n - 1, b), each at its one end
        n = floor(v)
        if e:
            f = v - n if n else v
            if not f:
                raise Degenerate
            g = f - 1
            if e > 0:
                if f < (nlos if unit_s else nlo1):   # f + b*dlo < 0
                    cut_lo(-f, unit_s)
                if g > (nhis if unit_s else nhi1):   # g + b*dhi > 0
                    cut_hi(-g, unit_s)
            else:
                if f < (his if unit_s else hi1):     # f + b*dhi < 0
                    cut_hi(f, unit_s)
                if g > (los if unit_s else lo1):     # g + b*dlo > 0
                    cut_lo(g, unit_s)
        return int(n)

    def finish(outcome: Outcome) -> Decision:
        validity.dlo, validity.dhi = lo1, hi1
        f = chain.frames[i]
        at = (uv * f.e_u[0] + wv * f.e_w[0] + f.origin[0],
              uv * f.e_u[1] + wv * f.e_w[1] + f.origin[1])
        return Decision(outcome, bounces, at, crossings, tuple(itinerary))

    k, turns, open_sides, exit_end = chain.k, chain.turns, chain.open_sides, chain.exit == "end"
    i, corridor, sigma, tau = 0, True, 1, 1 if heading == "up" else -1
    uv: Any = zero
    ue = 0
    wv: Any = validity.sample * one
    we = 1
    bounces = crossings = 0
    itinerary = [(1, "forward")]

    while True:
        length, c = lengths[i], ends[i]
        odd = bool(i & 1)               # w's unit is s in odd segments, u's in even ones
        if corridor:
            # dist = target - u (forward) or u - target (backward); then fold(w, tau, dist/r)
            # (u is constant in a corridor: ue == 0, so dist is too, and `not dz` records
            # nothing)
            if sigma > 0:
                tv, dv = c, c - uv
            else:
                tv, dv = zero, uv
            wall = False
            if dv:
                zv = dv * inverses[i & 1]                    # dz
                if tau < 0:
                    zv = wv - zv
                    last = floor_of(zv, we, odd)
                    touched = -floor_of(-wv, -we, odd) - 1 - last
                else:
                    zv = wv + zv
                    last = -floor_of(-zv, -we, odd) - 1
                    touched = last - floor_of(wv, we, odd)
                if last % 2 == 0:
                    wv = zv - last
                else:
                    wv, we, tau = last + 1 - zv, -we, -tau
                if touched > 0:
                    bounces += touched
                # the engine's `dist and (w == 0 or w == 1)`: dist has dz's root, and a
                # varying w has just been held inside (0, 1) by the floors above, so
                # those comparisons would record nothing new; a constant w is compared
                wall = not we and (wv == 0 or wv == 1)
            uv = tv
            if wall:
                if (uv, 0 if wv == 0 else 1) in vertex_sets[i]:
                    return finish(Outcome.CORNER)
                bounces += 1
                tau = -tau
            if sigma > 0:
                if i == k - 1 and exit_end:
                    return finish(Outcome.EXIT)
                corridor = False
                continue
            if i == 0:
                return finish(Outcome.RETURNED)
            back = lengths[i - 1]                           # _back
            if turns[i - 1] == "left":
                i, uv, ue, wv, we, sigma, tau = i - 1, back - wv, -we, one, 0, -tau, -1
            else:
                i, uv, ue, wv, we, sigma, tau = i - 1, wv + (back - 1), we, zero, 0, tau, 1
            corridor = False
        else:
            r, rinv = slopes[i & 1], inverses[i & 1]        # junction.traverse
            unit_u = not odd
            while True:
                if sigma > 0:
                    av, ae = length - uv, -ue
                else:
                    av, ae = uv - c, ue
                w_target = 1 if tau > 0 else 0
                if tau > 0:
                    xv, xe = (1 - wv) * r, -we
                else:
                    xv, xe = wv * r, we
                ev, ee = xv - av, xe - ae                    # across - along, unit of u
                s = keep(ev, ee, unit_u) if ee else (ev > 0) - (ev < 0)
                if s < 0:
                    if sigma > 0:
                        uv, ue = uv + xv, ue + xe
                    else:
                        uv, ue = uv - xv, ue - xe
                    wv, we = (one if w_target else zero), 0
                    if w_target == open_sides[i]:
                        event = junction.SIDE
                        break
                    bounces += 1
                    tau = -tau
                    continue
                u_end = length if sigma > 0 else c
                if s > 0:
                    if tau > 0:
                        wv, we = wv + av * rinv, we + ae
                    else:
                        wv, we = wv - av * rinv, we - ae
                    uv, ue = u_end, 0
                    if sigma < 0:
                        event = junction.BACK
                        break
                    bounces += 1
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    continue
                uv, ue, wv, we = u_end, 0, (one if w_target else zero), 0
                if (uv, w_target) in vertex_sets[i]:
                    return finish(Outcome.CORNER)
                bounces += 1
                if sigma > 0:
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    event = junction.SIDE
                else:
                    tau = -tau
                    event = junction.BACK
                break
            if event == junction.BACK:
                corridor = True
                continue
            if i == k - 1:
                return finish(Outcome.EXIT)
            if turns[i] == "left":                         # _forward
                i, uv, ue, wv, we, sigma, tau = i + 1, zero, 0, length - uv, -ue, tau, -sigma
            else:
                i, uv, ue, wv, we, sigma, tau = i + 1, zero, 0, uv - (length - 1), ue, -tau, sigma
            corridor = True
        crossings += 1
        step = (i + 1, "forward" if sigma > 0 else "backward")
        if itinerary[-1] != step:
            itinerary.append(step)
        if limit is not None and crossings >= limit:
            validity.dlo, validity.dhi = lo1, hi1
            return Decision(Outcome.UNDECIDED, bounces, None, crossings, tuple(itinerary),
                            budget={"crossings": limit})


def _quadratic_heights(slope: Any, validity: Validity) -> bool:
    """A quadratic slope, and the representative and offsets in its field (or rational)."""
    from solver.numbers.quadratic import Quadratic

    return type(slope) is Quadratic and all(
        type(x) is _MPQ or (type(x) is Quadratic and x.field is slope.field)
        for x in (validity.sample, validity.dlo, validity.dhi))


def _run_scaled(chain: Chain, validity: Validity, slope: Any, heading: str) -> Decision:
    """:func:`run_symbolic` for a rational slope and heights, in scaled integers.

    The same walk, branch for branch, with every value times ``M = G * p**2 * q**2``
    (``G`` the lcm of the lengths' denominators and of ``t*``'s and the offsets'): the
    values ``v`` are the concrete walk's at ``t*``, on the lattice ``(1/(G*p*q)) Z`` of
    :mod:`solver.engine.scaled`, and so are the offsets a cut sets (``-v``, or a floor's
    ``v - n`` and ``v - n - 1``); the extra factor ``p*q`` makes their images in the
    other unit (times ``s`` or ``1/s``) integers too.  A remainder would contradict that
    and raises :class:`~solver.errors.EngineInvariant`.
    """
    from solver.engine.scaled import chain_units, inexact

    p, q = int(slope.numerator), int(slope.denominator)
    sample: Any = validity.sample
    g_chain = chain.denominator_lcm
    g = math.lcm(g_chain, int(sample.denominator), int(validity.dlo.denominator),
                 int(validity.dhi.denominator))
    m_ = g * p * p * q * q
    f_ = m_ // g_chain
    lengths_g, ends_g, verts_g = chain_units(chain)
    ratios = ((p, q), (q, p))       # along per unit across (r), as (numerator, denominator)

    def times(x: int, num: int, den: int) -> int:
        y, rem = divmod(x * num, den)
        if rem:
            raise inexact()
        return y

    lo1, hi1 = int(validity.dlo * m_), int(validity.dhi * m_)
    los, his = times(lo1, p, q), times(hi1, p, q)
    nlo1, nhi1, nlos, nhis = -lo1, -hi1, -los, -his

    def cut_lo(a: int, unit_s: bool) -> None:
        nonlocal lo1, nlo1, los, nlos
        if unit_s:
            los, nlos = a, -a
            lo1 = times(a, q, p)
            nlo1 = -lo1
        else:
            lo1, nlo1 = a, -a
            los = times(a, p, q)
            nlos = -los

    def cut_hi(a: int, unit_s: bool) -> None:
        nonlocal hi1, nhi1, his, nhis
        if unit_s:
            his, nhis = a, -a
            hi1 = times(a, q, p)
            nhi1 = -hi1
        else:
            hi1, nhi1 = a, -a
            his = times(a, p, q)
            nhis = -his

    def keep(v: int, e: int, unit_s: bool) -> int:
        if v > 0:
            if e > 0:
                if v < (nlos if unit_s else nlo1):
                    cut_lo(-v, unit_s)
            elif v < (his if unit_s else hi1):
                cut_hi(v, unit_s)
            return 1
        if v < 0:
            if e < 0:
                if v > (los if unit_s else lo1):
                    cut_lo(v, unit_s)
            elif v > (nhis if unit_s else nhi1):
                cut_hi(-v, unit_s)
            return -1
        raise Degenerate

    def floor_of(v: int, e: int, unit_s: bool) -> int:
        n = v // m_
        if e:
            f = v - n * m_
            if not f:
                raise Degenerate
            g = f - m_
            if e > 0:
                if f < (nlos if unit_s else nlo1):
                    cut_lo(-f, unit_s)
                if g > (nhis if unit_s else nhi1):
                    cut_hi(-g, unit_s)
            else:
                if f < (his if unit_s else hi1):
                    cut_hi(f, unit_s)
                if g > (los if unit_s else lo1):
                    cut_lo(g, unit_s)
        return n

    def corner_at(i: int, u: int, side: int) -> bool:
        uu, rem = divmod(u, f_)
        return not rem and (uu, side) in verts_g[i]

    def finish(outcome: Outcome) -> Decision:
        validity.dlo, validity.dhi = mpq(lo1, m_), mpq(hi1, m_)
        f = chain.frames[i]
        uu, ww = mpq(uv, m_), mpq(wv, m_)
        at = (uu * f.e_u[0] + ww * f.e_w[0] + f.origin[0],
              uu * f.e_u[1] + ww * f.e_w[1] + f.origin[1])
        return Decision(outcome, bounces, at, crossings, tuple(itinerary))

    k, turns, open_sides, exit_end = chain.k, chain.turns, chain.open_sides, chain.exit == "end"
    i, corridor, sigma, tau = 0, True, 1, 1 if heading == "up" else -1
    uv, ue, wv, we = 0, 0, int(sample * m_), 1
    bounces = crossings = 0
    itinerary = [(1, "forward")]

    while True:
        length, c = lengths_g[i] * f_, ends_g[i] * f_
        odd = bool(i & 1)
        rp, rq = ratios[i & 1]
        if corridor:
            if sigma > 0:
                tv, dv = c, c - uv
            else:
                tv, dv = 0, uv
            wall = False
            if dv:
                zv = times(dv, rq, rp)                       # dz = dist / r
                if tau < 0:
                    zv = wv - zv
                    last = floor_of(zv, we, odd)
                    touched = -floor_of(-wv, -we, odd) - 1 - last
                else:
                    zv = wv + zv
                    last = -floor_of(-zv, -we, odd) - 1
                    touched = last - floor_of(wv, we, odd)
                if last & 1:
                    wv, we, tau = (last + 1) * m_ - zv, -we, -tau
                else:
                    wv = zv - last * m_
                if touched > 0:
                    bounces += touched
                wall = not we and (wv == 0 or wv == m_)
            uv = tv
            if wall:
                if corner_at(i, uv, 0 if wv == 0 else 1):
                    return finish(Outcome.CORNER)
                bounces += 1
                tau = -tau
            if sigma > 0:
                if i == k - 1 and exit_end:
                    return finish(Outcome.EXIT)
                corridor = False
                continue
            if i == 0:
                return finish(Outcome.RETURNED)
            back = lengths_g[i - 1] * f_
            if turns[i - 1] == "left":
                i, uv, ue, wv, we, sigma, tau = i - 1, back - wv, -we, m_, 0, -tau, -1
            else:
                i, uv, ue, wv, we, sigma, tau = i - 1, wv + (back - m_), we, 0, 0, tau, 1
            corridor = False
        else:
            unit_u = not odd
            while True:
                if sigma > 0:
                    av, ae = length - uv, -ue
                else:
                    av, ae = uv - c, ue
                w_target = 1 if tau > 0 else 0
                if tau > 0:
                    xv, xe = times(m_ - wv, rp, rq), -we
                else:
                    xv, xe = times(wv, rp, rq), we
                ev, ee = xv - av, xe - ae
                s = keep(ev, ee, unit_u) if ee else (ev > 0) - (ev < 0)
                if s < 0:
                    if sigma > 0:
                        uv, ue = uv + xv, ue + xe
                    else:
                        uv, ue = uv - xv, ue - xe
                    wv, we = (m_ if w_target else 0), 0
                    if w_target == open_sides[i]:
                        event = junction.SIDE
                        break
                    bounces += 1
                    tau = -tau
                    continue
                u_end = length if sigma > 0 else c
                if s > 0:
                    step = times(av, rq, rp)
                    if tau > 0:
                        wv, we = wv + step, we + ae
                    else:
                        wv, we = wv - step, we - ae
                    uv, ue = u_end, 0
                    if sigma < 0:
                        event = junction.BACK
                        break
                    bounces += 1
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    continue
                uv, ue, wv, we = u_end, 0, (m_ if w_target else 0), 0
                if corner_at(i, uv, w_target):
                    return finish(Outcome.CORNER)
                bounces += 1
                if sigma > 0:
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    event = junction.SIDE
                else:
                    tau = -tau
                    event = junction.BACK
                break
            if event == junction.BACK:
                corridor = True
                continue
            if i == k - 1:
                return finish(Outcome.EXIT)
            if turns[i] == "left":
                i, uv, ue, wv, we, sigma, tau = i + 1, 0, 0, length - uv, -ue, tau, -sigma
            else:
                i, uv, ue, wv, we, sigma, tau = i + 1, 0, 0, uv - (length - m_), ue, -tau, sigma
            corridor = True
        crossings += 1
        step_ = (i + 1, "forward" if sigma > 0 else "backward")
        if itinerary[-1] != step_:
            itinerary.append(step_)


def _run_quadratic(chain: Chain, validity: Validity, slope: Any, heading: str, *,
                   budget: int) -> Decision:
    """:func:`run_symbolic` for a quadratic slope ``s`` in ``Q(sqrt(d))``: pairs of integers.

    Each value is ``(X, Y)``, worth ``(X + Y*sqrt(d)) / M`` with ``M = G * D**2``, where
    ``G`` holds the denominators of the lengths, of ``t*`` and of the offsets over
    ``1, sqrt(d)``, and ``D = D_s * D_1/s`` those of ``s`` and ``1/s``: the values are the
    concrete walk's at ``t*``, on the lattice ``(1/(G*D)) Z[sqrt(d)]`` of
    :func:`~solver.engine.scaled.walk_quadratic`, and so are the offsets a cut sets; the
    second factor ``D`` makes their images in the other unit pairs of integers too.  A
    sign is :func:`~solver.numbers.quadratic.sign_of` on integers, a floor one integer
    square root; a remainder raises :class:`~solver.errors.EngineInvariant`.
    """
    from solver.engine.scaled import chain_units, inexact
    from solver.numbers.quadratic import Quadratic, sign_of

    field = slope.field
    d = int(field.d)

    def over(x: Any) -> tuple[int, int, int]:
        a, b = mpq(x.a), mpq(x.b)
        den = math.lcm(int(a.denominator), int(b.denominator))
        return int(a * den), int(b * den), den

    def parts(x: Any) -> tuple[Any, Any]:
        return (mpq(x.a), mpq(x.b)) if type(x) is Quadratic else (mpq(x), mpq(0))

    s_a, s_b, s_d = over(slope)
    t_a, t_b, t_d = over(slope.inverse())
    by_s, by_t = (s_a, s_b * d, s_b, s_d), (t_a, t_b * d, t_b, t_d)
    g = chain.denominator_lcm
    for x in (validity.sample, validity.dlo, validity.dhi):
        for c in parts(x):
            g = math.lcm(g, int(c.denominator))
    m_ = g * (s_d * t_d) ** 2
    f_ = m_ // chain.denominator_lcm
    lengths_g, ends_g, verts_g = chain_units(chain)
    times_r = (by_s, by_t)          # r per parity: s in horizontal segments, 1/s in vertical
    times_rinv = (by_t, by_s)
    limit = budget

    def mul(x: int, y: int, by: tuple[int, int, int, int]) -> tuple[int, int]:
        a, bd, b, den = by
        p, rp = divmod(x * a + y * bd, den)
        q, rq = divmod(x * b + y * a, den)
        if rp or rq:
            raise inexact()
        return p, q

    def floor(x: int, y: int) -> int:
        if not y:
            return x // m_
        root = math.isqrt(y * y * d)
        return (x + root) // m_ if y > 0 else (x - root - 1) // m_

    def scaled(x: Any) -> tuple[int, int]:
        a, b = parts(x)
        return int(a * m_), int(b * m_)

    (lo1x, lo1y), (hi1x, hi1y) = scaled(validity.dlo), scaled(validity.dhi)
    losx, losy = mul(lo1x, lo1y, by_s)
    hisx, hisy = mul(hi1x, hi1y, by_s)

    def cut_lo(ax: int, ay: int, unit_s: bool) -> None:
        nonlocal lo1x, lo1y, losx, losy
        if unit_s:
            losx, losy = ax, ay
            lo1x, lo1y = mul(ax, ay, by_t)
        else:
            lo1x, lo1y = ax, ay
            losx, losy = mul(ax, ay, by_s)

    def cut_hi(ax: int, ay: int, unit_s: bool) -> None:
        nonlocal hi1x, hi1y, hisx, hisy
        if unit_s:
            hisx, hisy = ax, ay
            hi1x, hi1y = mul(ax, ay, by_t)
        else:
            hi1x, hi1y = ax, ay
            hisx, hisy = mul(ax, ay, by_s)

    def keep(vx: int, vy: int, e: int, unit_s: bool) -> int:
        # as run_symbolic's keep: v + A < 0 is sign_of(v + A) < 0, and so on
        sign = sign_of(vx, vy, d)
        if unit_s:
            lx, ly, hx, hy = losx, losy, hisx, hisy
        else:
            lx, ly, hx, hy = lo1x, lo1y, hi1x, hi1y
        if sign > 0:
            if e > 0:
                if sign_of(vx + lx, vy + ly, d) < 0:
                    cut_lo(-vx, -vy, unit_s)
            elif sign_of(vx - hx, vy - hy, d) < 0:
                cut_hi(vx, vy, unit_s)
            return 1
        if sign < 0:
            if e < 0:
                if sign_of(vx - lx, vy - ly, d) > 0:
                    cut_lo(vx, vy, unit_s)
            elif sign_of(vx + hx, vy + hy, d) > 0:
                cut_hi(-vx, -vy, unit_s)
            return -1
        raise Degenerate

    def floor_of(vx: int, vy: int, e: int, unit_s: bool) -> int:
        n = floor(vx, vy)
        if e:
            fx, fy = vx - n * m_, vy
            if not fx and not fy:
                raise Degenerate
            gx = fx - m_
            if unit_s:
                lx, ly, hx, hy = losx, losy, hisx, hisy
            else:
                lx, ly, hx, hy = lo1x, lo1y, hi1x, hi1y
            if e > 0:
                if sign_of(fx + lx, fy + ly, d) < 0:
                    cut_lo(-fx, -fy, unit_s)
                if sign_of(gx + hx, fy + hy, d) > 0:
                    cut_hi(-gx, -fy, unit_s)
            else:
                if sign_of(fx - hx, fy - hy, d) < 0:
                    cut_hi(fx, fy, unit_s)
                if sign_of(gx - lx, fy - ly, d) > 0:
                    cut_lo(gx, fy, unit_s)
        return n

    def number(x: int, y: int) -> Quadratic:
        return Quadratic(field, mpq(x, m_), mpq(y, m_))

    def write_back() -> None:
        validity.dlo, validity.dhi = number(lo1x, lo1y), number(hi1x, hi1y)

    def corner_at(i: int, ux: int, uy: int, side: int) -> bool:
        uu, rem = divmod(ux, f_)
        return not uy and not rem and (uu, side) in verts_g[i]

    def finish(outcome: Outcome) -> Decision:
        write_back()
        f = chain.frames[i]
        uu, ww = number(ux, uy), number(wx, wy)
        at = (uu * f.e_u[0] + ww * f.e_w[0] + f.origin[0],
              uu * f.e_u[1] + ww * f.e_w[1] + f.origin[1])
        return Decision(outcome, bounces, at, crossings, tuple(itinerary))

    k, turns, open_sides, exit_end = chain.k, chain.turns, chain.open_sides, chain.exit == "end"
    i, corridor, sigma, tau = 0, True, 1, 1 if heading == "up" else -1
    ux, uy, ue = 0, 0, 0
    (wx, wy), we = scaled(validity.sample), 1
    bounces = crossings = 0
    itinerary = [(1, "forward")]

    while True:
        length, c = lengths_g[i] * f_, ends_g[i] * f_
        odd = bool(i & 1)
        if corridor:
            if sigma > 0:
                tx, ty, dx, dy = c, 0, c - ux, -uy
            else:
                tx, ty, dx, dy = 0, 0, ux, uy
            wall = False
            if dx or dy:
                zx, zy = mul(dx, dy, times_rinv[i & 1])       # dz = dist / r
                if tau < 0:
                    zx, zy = wx - zx, wy - zy
                    last = floor_of(zx, zy, we, odd)
                    touched = -floor_of(-wx, -wy, -we, odd) - 1 - last
                else:
                    zx, zy = wx + zx, wy + zy
                    last = -floor_of(-zx, -zy, -we, odd) - 1
                    touched = last - floor_of(wx, wy, we, odd)
                if last & 1:
                    wx, wy, we, tau = (last + 1) * m_ - zx, -zy, -we, -tau
                else:
                    wx, wy = zx - last * m_, zy
                if touched > 0:
                    bounces += touched
                wall = not we and not wy and (wx == 0 or wx == m_)
            ux, uy = tx, ty
            if wall:
                if corner_at(i, ux, uy, 0 if wx == 0 else 1):
                    return finish(Outcome.CORNER)
                bounces += 1
                tau = -tau
            if sigma > 0:
                if i == k - 1 and exit_end:
                    return finish(Outcome.EXIT)
                corridor = False
                continue
            if i == 0:
                return finish(Outcome.RETURNED)
            back = lengths_g[i - 1] * f_
            if turns[i - 1] == "left":
                i, ux, uy, ue, wx, wy, we, sigma, tau = (i - 1, back - wx, -wy, -we, m_, 0, 0,
                                                         -tau, -1)
            else:
                i, ux, uy, ue, wx, wy, we, sigma, tau = (i - 1, wx + back - m_, wy, we, 0, 0, 0,
                                                         tau, 1)
            corridor = False
        else:
            unit_u = not odd
            by_r, by_rinv = times_r[i & 1], times_rinv[i & 1]
            while True:
                if sigma > 0:
                    avx, avy, ae = length - ux, -uy, -ue
                else:
                    avx, avy, ae = ux - c, uy, ue
                w_target = 1 if tau > 0 else 0
                if tau > 0:
                    (xvx, xvy), xe = mul(m_ - wx, -wy, by_r), -we
                else:
                    (xvx, xvy), xe = mul(wx, wy, by_r), we
                evx, evy, ee = xvx - avx, xvy - avy, xe - ae
                s = keep(evx, evy, ee, unit_u) if ee else sign_of(evx, evy, d)
                if s < 0:
                    if sigma > 0:
                        ux, uy, ue = ux + xvx, uy + xvy, ue + xe
                    else:
                        ux, uy, ue = ux - xvx, uy - xvy, ue - xe
                    wx, wy, we = (m_ if w_target else 0), 0, 0
                    if w_target == open_sides[i]:
                        event = junction.SIDE
                        break
                    bounces += 1
                    tau = -tau
                    continue
                u_end = length if sigma > 0 else c
                if s > 0:
                    sx, sy = mul(avx, avy, by_rinv)
                    if tau > 0:
                        wx, wy, we = wx + sx, wy + sy, we + ae
                    else:
                        wx, wy, we = wx - sx, wy - sy, we - ae
                    ux, uy, ue = u_end, 0, 0
                    if sigma < 0:
                        event = junction.BACK
                        break
                    bounces += 1
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    continue
                ux, uy, ue, wx, wy, we = u_end, 0, 0, (m_ if w_target else 0), 0, 0
                if corner_at(i, ux, uy, w_target):
                    return finish(Outcome.CORNER)
                bounces += 1
                if sigma > 0:
                    sigma = -sigma
                    if itinerary[-1] != (i + 1, "backward"):
                        itinerary.append((i + 1, "backward"))
                    event = junction.SIDE
                else:
                    tau = -tau
                    event = junction.BACK
                break
            if event == junction.BACK:
                corridor = True
                continue
            if i == k - 1:
                return finish(Outcome.EXIT)
            if turns[i] == "left":
                i, ux, uy, ue, wx, wy, we, sigma, tau = (i + 1, 0, 0, 0, length - ux, -uy, -ue,
                                                         tau, -sigma)
            else:
                i, ux, uy, ue, wx, wy, we, sigma, tau = (i + 1, 0, 0, 0, ux - (length - m_), uy,
                                                         ue, -tau, sigma)
            corridor = True
        crossings += 1
        step_ = (i + 1, "forward" if sigma > 0 else "backward")
        if itinerary[-1] != step_:
            itinerary.append(step_)
        if crossings >= limit:
            write_back()
            return Decision(Outcome.UNDECIDED, bounces, None, crossings, tuple(itinerary),
                            budget={"crossings": limit})
