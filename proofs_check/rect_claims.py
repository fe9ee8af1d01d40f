"""Sec. 3.3 (Periodicity and Density) and the two single-pipe guarantees.

Claims: ``lem:periodic``, the period-b remark ``sec:rect/remark``, ``rmk:aperiodic_dense``,
``lemma:shallow`` and ``rmk:special_case``.

*The closed rectangle.*  ``lem:periodic`` and the remark after it are about the closed
rectangle ``[0,L] x [0,H]`` (no openings), which the engine does not model.  With
``s = tan(alpha)`` (horizontal travel per unit of height, the paper's convention) the
unfolded ray from ``(0, y0)`` meets the lines ``y = 2Hn`` at ``x = x0 + 2Hs n``,
``x0 = -s y0``, and the bottom contacts are these abscissae folded into ``[0, L]`` by
reflection (:func:`unfolded`).  Divided by ``2L`` a contact is ``dist(x0/(2L) + n delta, Z)``
with ``delta = H s / L``: a rotation by ``delta`` read through the tent map, so Z3 decides
the periodicity statements in linear integer/real arithmetic (:func:`rotation_proofs`).
:func:`bounced` is the second route: the same rectangle simulated bounce by bounce, exactly
(rationals or a number field Q(theta) from :mod:`solver.numbers.exact`).

*The open pipe.*  The other claims are about the paper's single pipe (``lengths [L], exit
"right"``) and chains; the exact partition (:func:`solver.partition.partition`) decides
every ``y0`` at once, the End Block paths of :mod:`proofs_check.endblock` give Z3 proofs for
all single pipes, and every counterexample is replayed by the engine.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import Any

import sympy
import z3
from gmpy2 import mpq

from proofs_check.endblock import Path, check_implies, eb_events
from proofs_check.registry import Found, checks
from proofs_check.replay import pipe_spec, replay
from proofs_check.verdicts import Check, Reading, Repair, Verdict
from solver.engine import Outcome
from solver.errors import InvalidChain
from solver.geometry import Chain
from solver.numbers.exact import Algebraic, Number, as_number, from_sympy, to_text
from solver.partition import Partition, partition
from solver.smt.check import Limits, smtlib, solve

__all__ = ["Rect", "bounced", "chain_class", "first_bad", "rotation_proofs", "unfolded"]

LIMITS = Limits(timeout_ms=10_000, rlimit=20_000_000)
CONTACTS = 48           # contacts compared between the two closed-rectangle routes
HALF = z3.RealVal(1) / 2


# -- exact numbers ------------------------------------------------------------------------

def _is_rational(x: Number) -> bool:
    return not isinstance(x, Algebraic) or all(c == 0 for c in x.coeffs[1:])


def _rational(x: Number) -> mpq:
    return x.coeffs[0] if isinstance(x, Algebraic) else mpq(x)


def _is_integer(x: Number) -> bool:
    return _is_rational(x) and _rational(x).denominator == 1


def _floor(x: Number) -> int:
    return int(math.floor(x))  # noqa: RUF046 - gmpy2 floors to mpz, not int


def _size(q: mpq) -> int:
    q = mpq(q)
    return max(abs(int(q.numerator)), int(q.denominator))


def _fold(v: Number, length: Number) -> Number:
    """``v`` reflected into ``[0, length]`` (the unfolding undone)."""
    m = v - 2 * length * _floor(v / (2 * length))
    return m if m <= length else 2 * length - m


def _text(x: Number) -> str:
    return to_text(x)


# -- the closed rectangle -----------------------------------------------------------------

@dataclass(frozen=True)
class Rect:
    """The closed rectangle ``[0,L] x [0,H]``; the ray starts at ``(0, y0)`` moving ``(s, 1)``."""

    L: Number
    H: Number
    y0: Number
    s: Number

    def as_json(self) -> dict[str, str]:
        return {"rectangle": f"[0,{_text(self.L)}]x[0,{_text(self.H)}] closed",
                "L": _text(self.L), "H": _text(self.H), "y0": _text(self.y0),
                "slope": _text(self.s)}


Contact = tuple[Number, bool]   # (x, moving right) at a bottom contact


def unfolded(r: Rect, n: int) -> tuple[list[Contact], tuple[Number, Number] | None]:
    """The first ``n`` bottom contacts by unfolding, or fewer and the corner that stops the ray.

    The unfolded ray meets ``y = H(2j-1)`` (top) and ``y = 2Hj`` (bottom) at
    ``x = s (y - y0)``; it meets a corner exactly when that ``x`` is a multiple of ``L``.
    """
    out: list[Contact] = []
    for j in range(1, n + 1):
        for y_line, bottom in ((r.H * (2 * j - 1), False), (2 * r.H * j, True)):
            x = r.s * (y_line - r.y0)
            if _is_integer(x / r.L):
                return out, (_fold(x, r.L), 0 * r.H if bottom else r.H)
            if bottom:
                m = x - 2 * r.L * _floor(x / (2 * r.L))
                out.append((_fold(x, r.L), m < r.L))
    return out, None


def bounced(r: Rect, n: int) -> tuple[list[Contact], tuple[Number, Number] | None]:
    """The same as :func:`unfolded`, simulated bounce by bounce (the independent route)."""
    one = r.H / r.H
    x, y, vx, vy = 0 * one, r.y0, r.s, one
    out: list[Contact] = []
    while len(out) < n:
        tx = (r.L - x) / vx if vx > 0 else x / (-vx)
        ty = (r.H - y) / vy if vy > 0 else y / (-vy)
        t = tx if tx < ty else ty
        x, y = x + vx * t, y + vy * t
        if tx == ty:
            return out, (x, y)
        if ty < tx:
            vy = -vy
            if y == 0:
                out.append((x, vx > 0))
        else:
            vx = -vx
    return out, None


def _period(seq: list[Any], bound: int) -> int | None:
    """The least period ``p <= bound`` of the finite prefix ``seq`` (it must show 2 periods)."""
    for p in range(1, bound + 1):
        if 2 * p <= len(seq) and all(seq[i] == seq[i + p] for i in range(len(seq) - p)):
            return p
    return None


def _delta(r: Rect) -> Number:
    return r.H * r.s / r.L


@dataclass(frozen=True)
class Periods:
    """Both routes' account of one rectangle: contacts, corner, state and x periods."""

    contacts: list[Contact]
    corner: tuple[Number, Number] | None
    state: int | None        # least period of (x, direction) at the bottom wall
    xs: int | None           # least period of the folded abscissae alone
    agree: bool              # the two routes gave the same contacts and corner


def periods(r: Rect, n: int = CONTACTS) -> Periods:
    a, ca = unfolded(r, n)
    b, cb = bounced(r, n)
    agree = a == b and ca == cb
    if ca is not None:
        return Periods(a, ca, None, None, agree)
    return Periods(a, None, _period(a, n // 2), _period([x for x, _ in a], n // 2), agree)


def _rect_json(r: Rect, p: Periods, shown: int = 12) -> dict[str, Any]:
    return {**r.as_json(),
            "bottom_contacts": [_text(x) for x, _ in p.contacts[:shown]],
            "corner": None if p.corner is None else [_text(c) for c in p.corner],
            "state_period": p.state, "x_period": p.xs,
            "replayed": "closed-rectangle bounce-by-bounce simulation (the engine models "
                        "no closed rectangle); agrees with the unfolding" if p.agree else
                        "ROUTES DISAGREE"}


def _rationals(limit: int, *, top: mpq | None = None) -> list[mpq]:
    """Positive rationals with numerator and denominator <= limit (and <= top), by size."""
    qs = {mpq(p, q) for p in range(1, limit + 1) for q in range(1, limit + 1)}
    return sorted((q for q in qs if top is None or q <= top), key=lambda q: (_size(q), q))


SMALL_L = [mpq(1), mpq(3, 2), mpq(2), mpq(5, 2), mpq(3), mpq(4)]
SMALL_Y0 = [mpq(1, 2), mpq(1, 3), mpq(2, 3), mpq(1, 4), mpq(3, 4), mpq(2, 5)]


def _small_rects() -> Iterator[Rect]:
    """Closed rectangles with H = 1 and small rational data, smallest first."""
    cands = [(L, s, y0) for L in SMALL_L for s in _rationals(4) for y0 in SMALL_Y0]
    cands.sort(key=lambda c: (_size(c[0]) + _size(c[1]), _size(c[2]), c))
    for L, s, y0 in cands:
        yield Rect(L, mpq(1), y0, s)


# -- Z3: the rotation read through the tent map -------------------------------------------

def _tent(v: Any, w: Any, k: Any) -> Any:
    """``w = dist(v, Z)``: ``v = k + w`` or ``v = k - w`` with ``0 <= w <= 1/2``."""
    return z3.And(w >= 0, w <= HALF, z3.Or(v == k + w, v == k - w))


def _unsat(name: str, solver: z3.Solver, meaning: str) -> dict[str, Any]:
    text = smtlib(solver, "QF_LIRA", LIMITS)
    ans = solve(solver, LIMITS)
    return {"query": name, "meaning": meaning, "status": ans.status,
            "solver": ans.info(LIMITS), "smtlib": text}


def rotation_proofs() -> dict[str, dict[str, Any]]:
    """Z3 queries over the normalised contacts ``c_n = dist(x + n d, Z)`` (``d = Hs/L``).

    Each is UNSAT when its statement holds; ``m`` stands for ``P d`` (P a period).
    """
    out = {}
    # shift: dist(v + a, Z) = dist(v, Z) for integer a.  From v = j0 +- u0 and
    # v + a = j1 +- u1 follows +-u0 -+ u1 = j1 - j0 - a =: n, so it suffices that
    u0, u1 = z3.Reals("u0 u1")
    n = z3.Int("n")
    s = z3.Solver()
    s.add(u0 >= 0, u0 <= HALF, u1 >= 0, u1 <= HALF,
          z3.Or(u0 - u1 == n, u0 + u1 == n, -u0 - u1 == n, u1 - u0 == n), u0 != u1)
    out["shift"] = _unsat("shift", s, "dist(v + a, Z) = dist(v, Z) for every integer a "
                          "(so d = a/b makes the contacts b-periodic)")
    # period: c_{n+P} = c_n for two consecutive n  =>  P d in Z or 2 d in Z
    x, d, m = z3.Reals("x d m")
    w = z3.Reals("w0 w1 w2 w3")
    k = z3.Ints("k0 k1 k2 k3")
    base = [_tent(x, w[0], k[0]), _tent(x + m, w[1], k[1]), w[0] == w[1],
            _tent(x + d, w[2], k[2]), _tent(x + d + m, w[3], k[3]), w[2] == w[3]]
    s = z3.Solver()
    s.add(*base, z3.Not(z3.Or(m == k[1] - k[0], m == k[3] - k[2],
                              2 * d == k[2] + k[3] - k[0] - k[1])))
    out["period"] = _unsat("period", s, "two consecutive contacts repeating after P steps "
                           "force P d in Z or 2 d in Z")
    # the remark: P d not an integer => 2 d in Z and the contacts are mirror images
    s = z3.Solver()
    s.add(*base, z3.Not(z3.Or(m == k[1] - k[0], m == k[3] - k[2],
                              z3.And(2 * d == k[2] + k[3] - k[0] - k[1],
                                     2 * x + m == k[0] + k[1]))))
    out["mirror"] = _unsat("mirror", s, "a period P with P d not an integer forces 2 d in Z "
                           "and 2 c + P d in Z (the contacts are mirror images)")
    # ... and then an odd P (P d = d mod 1) puts the top contact between them on a corner:
    # the top contact after the one at x is at x + d/2, a corner iff 2x + d is an integer
    n1, n2, n3 = z3.Ints("n1 n2 n3")
    s = z3.Solver()
    s.add(2 * d == n1, m - d == n2, 2 * x + m == n3, 2 * x + d != n3 - n2)
    out["mirror_corner"] = _unsat("mirror_corner", s, "2d in Z, P odd (P d - d in Z) and "
                                  "2c + P d in Z force 2c + d = n3 - n2, an integer: the top "
                                  "contact at c + d/2 is a corner")
    # the state (position and direction) repeats after P steps => P d in Z
    v0 = z3.Real("v0")
    j0, j1 = z3.Ints("j0 j1")
    s = z3.Solver()
    s.add(v0 > 0, v0 < HALF, z3.Or(z3.And(x == j0 + v0, x + m == j1 + v0),
                                   z3.And(x == j0 - v0, x + m == j1 - v0)),
          m != j1 - j0)
    out["state"] = _unsat("state", s, "a corner-free contact whose position and direction "
                          "repeat after P steps forces P d in Z")
    return out


def _proof_status(proofs: dict[str, dict[str, Any]], names: Iterable[str]) -> str:
    got = {proofs[n]["status"] for n in names}
    if got == {"unsat"}:
        return "unsat"
    return "sat" if "sat" in got else "unknown"


def _evidence(proofs: dict[str, dict[str, Any]], names: Iterable[str]) -> dict[str, Any]:
    return {"z3": [{k: v for k, v in proofs[n].items()} for n in names]}


def _all_proved(checks_: list[Check], method: str, reason: str) -> Check:
    verdicts = {c.verdict for c in checks_}
    ev = {"parts": [c.as_json() for c in checks_]}
    if verdicts == {Verdict.PROVED}:
        return Check(Verdict.PROVED, method, reason, None, ev)
    bad = next(c for c in checks_ if c.verdict is not Verdict.PROVED)
    return Check(bad.verdict, method, bad.reason, bad.counterexample, ev)


# -- the open pipe ------------------------------------------------------------------------

def _pipe(length: mpq, exit_: str = "right") -> Chain:
    return Chain.build([mpq(length)], [], exit_)


def _simplest_in(lo: Number, hi: Number) -> mpq:
    """The rational of least denominator strictly between ``lo`` and ``hi``."""
    q = 1
    while True:
        p = _floor(lo * q) + 1
        if hi > mpq(p, q):
            return mpq(p, q)
        q += 1


def first_bad(part: Partition, good: set[Outcome]) -> tuple[mpq, str] | None:
    """A rational height whose outcome is not in ``good`` (a point first, then an interval)."""
    pts = [pt for pt in part.points if pt.decision.outcome not in good and _is_rational(pt.y0)]
    if pts:
        best = min(pts, key=lambda pt: (_rational(pt.y0).denominator, _rational(pt.y0)))
        return _rational(best.y0), best.decision.outcome.value
    for iv in part.intervals:
        if iv.outcome not in good:
            return _simplest_in(iv.lo, iv.hi), iv.outcome.value
    return None


def _single_pipes(slopes: list[Any], lengths: list[mpq]) -> Iterator[tuple[mpq, Any]]:
    """(L, s) pairs, smallest first."""
    cands = [(L, s) for L in lengths for s in slopes]
    cands.sort(key=lambda c: (_size(c[0]) + _size(c[1]), c[0], c[1]))
    yield from cands


PIPE_L = [mpq(n, 2) for n in range(4, 17)]      # 2, 5/2, ..., 8 (the paper's L >= 2)


def _search_pipes(slopes: list[mpq], good: set[Outcome], exit_: str = "right"
                  ) -> tuple[dict[str, Any] | None, int]:
    """The smallest single pipe and rational y0 with an outcome outside ``good``, replayed."""
    tried = 0
    for L, s in _single_pipes(slopes, PIPE_L):
        tried += 1
        part = partition(_pipe(L, exit_), s)
        bad = first_bad(part, good)
        if bad is not None:
            y0, outcome = bad
            got = replay(pipe_spec([L], [], exit_, y0, s), expect={outcome}, trace=64)
            return got, tried
    return None, tried


def chain_class(lengths: Iterable[Any], max_k: int, *, ks: Iterable[int] | None = None,
                exits: tuple[str, ...] = ("end", "left", "right")) -> Iterator[Chain]:
    """Every valid chain with ``k <= max_k`` (or ``k in ks``), the given lengths, all turns,
    the given exits."""
    lengths = list(lengths)
    for k in (range(1, max_k + 1) if ks is None else ks):
        for ls in itertools.product(lengths, repeat=k):
            for turns in itertools.product(("left", "right"), repeat=k - 1):
                for exit_ in exits:
                    try:
                        yield Chain.build([mpq(x) for x in ls], list(turns), exit_)
                    except InvalidChain:
                        continue


def _chain_sweep(chains: Iterable[Chain], slope: mpq, good: set[Outcome]
                 ) -> tuple[dict[str, Any] | None, int]:
    """Partition every chain (both headings); the first height outside ``good``, replayed."""
    n = 0
    for chain in chains:
        for heading in ("up", "down"):
            n += 1
            bad = first_bad(partition(chain, slope, heading), good)
            if bad is not None:
                y0, outcome = bad
                spec = pipe_spec(list(chain.lengths), list(chain.turns), chain.exit, y0,
                                 slope, heading)
                return replay(spec, expect={outcome}), n
    return None, n


# -- lem:periodic -------------------------------------------------------------------------

def _routes_agree() -> tuple[bool, dict[str, Any]]:
    """Both closed-rectangle routes on small rational and irrational data; the period is
    ``denominator(H s / L)`` whenever no corner is met, and no state repeats otherwise."""
    rows, bad = 0, []
    irr = [from_sympy(sympy.sqrt(2))[0], from_sympy((1 + sympy.sqrt(5)) / 2)[0]]
    for L in SMALL_L[:4]:
        for y0 in SMALL_Y0[:3]:
            for s in [*_rationals(3), *irr]:
                r = Rect(as_number(L, getattr(s, "field", None)),
                         as_number(1, getattr(s, "field", None)),
                         as_number(y0, getattr(s, "field", None)), s)
                p = periods(r)
                rows += 1
                d = _delta(r)
                if p.corner is not None:
                    expect_ok = p.agree
                elif _is_rational(d):
                    expect_ok = p.agree and p.state == _rational(d).denominator
                else:
                    expect_ok = p.agree and p.state is None and len(set(p.contacts)) == CONTACTS
                if not expect_ok:
                    bad.append(_rect_json(r, p))
    return not bad, {"rectangles": rows, "contacts_each": CONTACTS, "disagreements": bad[:3]}


def _irrational_length_cex() -> dict[str, Any] | None:
    """A rectangle with H = 1 and an algebraic L where the tan and cot criteria differ."""
    for d in (2, 3, 5):
        for a, b in ((0, 1), (1, 1), (2, 1), (1, 2)):
            L, field = from_sympy(sympy.Integer(a) + b * sympy.sqrt(d))
            one = as_number(1, field)
            for s in (L, 2 * L, L / 2, one / L):
                tan_form = s / L              # H tan(alpha) / L
                cot_form = one / (s * L)      # H cot(alpha) / L, the lemma's criterion
                if _is_rational(tan_form) == _is_rational(cot_form):
                    continue
                r = Rect(L, one, one / 2, s)
                p = periods(r)
                if p.corner is not None or not p.agree:
                    continue
                periodic = p.state is not None
                if periodic == _is_rational(cot_form):
                    continue
                return {**_rect_json(r, p), "H_cot_over_L": _text(cot_form),
                        "H_tan_over_L": _text(tan_form),
                        "cot_criterion_rational": _is_rational(cot_form),
                        "contacts_periodic": periodic,
                        "why": ("the contacts are periodic but H cot(alpha)/L is irrational"
                                if periodic else "H cot(alpha)/L is rational but no contact "
                                "state repeats (and the Z3 'period' query excludes any period)")}
    return None


def _open_pipe_finite() -> tuple[dict[str, Any] | None, int]:
    """In the paper's open pipe a rational slope gives a finite contact sequence."""
    tried = 0
    for L, s in _single_pipes(_rationals(3), PIPE_L):
        tried += 1
        got = replay(pipe_spec([L], [], "right", mpq(1, 2), s), trace=1000)
        bottoms = [p for p in got.pop("trace") if p[1] == "0"]
        if got["outcome"] in ("exit", "returned", "corner") and len(bottoms) >= 2:
            return {**got, "bottom_contacts": bottoms,
                    "why": f"slope {to_text(s)} is rational, yet the sequence of bottom contacts "
                           f"has {len(bottoms)} terms and ends ({got['outcome']})"}, tried
    return None, tried


def _corner_rect() -> tuple[dict[str, Any] | None, int]:
    """A rational closed-rectangle ray that meets a corner; its contact sequence is finite."""
    tried = 0
    for r in _small_rects():
        tried += 1
        p = periods(r)
        if p.corner is None or not p.agree or len(p.contacts) < 2:
            continue
        out = {**_rect_json(r, p),
               "why": "s is rational but the ray stops at a corner, so the contact sequence "
                      "is finite, not periodic"}
        # the engine agrees up to the corner: the paper's pipe with an opening the ray
        # does not reach before it (its trace must be the rectangle's)
        for exit_ in ("right", "left", "end"):
            try:
                spec = pipe_spec([r.L], [], exit_, r.y0, r.s)
                got = replay(spec, trace=200)
            except InvalidChain:
                continue
            bottoms = [x for x, y in got.pop("trace") if y == "0"]
            if got["outcome"] == "corner" and got["at"] == [_text(c) for c in p.corner] and \
                    bottoms == [_text(x) for x, _ in p.contacts]:
                out.update({"spec": spec, "outcome": got["outcome"],
                            "bounces": got["bounces"], "at": got["at"],
                            "engine_proxy": f"the same start in the open pipe with exit "
                                            f"{exit_!r} makes the same bottom contacts and "
                                            "reaches the same corner first"})
                break
        return out, tried
    return None, tried


@checks("lem:periodic")
def periodic() -> Found:
    proofs = rotation_proofs()
    status = _proof_status(proofs, ("shift", "period"))
    agree, brute = _routes_agree()
    evidence = {**_evidence(proofs, ("shift", "period")), "second_route": brute,
                "spec_reduction": "H = 1 and L rational: H s/L in Q <=> s in Q <=> 1/s = "
                                  "cot(alpha) in Q <=> H cot(alpha)/L in Q <=> tan(alpha) = "
                                  "(H/L)(q/p), p, q > 0 coprime (Q is a field)"}
    method = "chain-z3: closed rectangle unfolded, QF_LIRA"
    if status == "unsat" and agree:
        main = Check(Verdict.PROVED, method,
                     "Z3: the bottom contacts dist(x0/2L + n Hs/L, Z) repeat iff Hs/L is "
                     "rational (shift and period queries UNSAT); with H = 1 and rational L "
                     "that is s rational, i.e. the lemma's cot and tan forms (trajectories "
                     "that touch no corner); bounce-by-bounce simulation agrees", None,
                     evidence)
    else:
        main = Check(Verdict.UNKNOWN, method,
                     f"Z3 status {status}, routes agree: {agree}", None, evidence)
    cex = _irrational_length_cex()
    literal = (Check(Verdict.REFUTED, "chain-z3: exact closed rectangle in Q(sqrt d)",
                     "with an irrational L the cot criterion is not the periodicity criterion",
                     cex) if cex else
               Check(Verdict.UNKNOWN, "chain-z3", "no algebraic L among those tried separates "
                     "the criteria"))
    pipe, tried = _open_pipe_finite()
    open_pipe = (Check(Verdict.REFUTED, "engine-search: open single pipe",
                       "in the open pipe every run ends, so the contact sequence is finite",
                       pipe, {"tried": tried}) if pipe else
                 Check(Verdict.UNKNOWN, "engine-search", f"no run ended among {tried}"))
    corner, tried = _corner_rect()
    corners = (Check(Verdict.REFUTED, "chain-z3: exact closed rectangle",
                     "a rational slope whose ray meets a corner has a finite contact sequence",
                     corner, {"tried": tried}) if corner else
               Check(Verdict.UNKNOWN, "chain-z3", f"no corner ray among {tried} rectangles"))
    rep_status = Verdict.PROVED if status == "unsat" and agree else Verdict.UNKNOWN
    repair = Repair(
        "Closed rectangle [0,L]x[0,H], any L, H > 0, s = tan(alpha): the bottom-contact sequence "
        "of a ray that touches no corner is periodic iff H tan(alpha)/L is rational, with least "
        "state period denominator(H s/L); the lemma's H cot(alpha)/L form is equivalent only "
        "when (L/H)^2 is rational (e.g. SPEC's H = 1, L rational); a ray through a corner has a "
        "finite sequence",
        Check(rep_status, "chain-z3: QF_LIRA",
              "Z3 shift, period and state queries UNSAT (they hold for every real delta = Hs/L)"
              if rep_status is Verdict.PROVED else "a query was not UNSAT", None,
              {**_evidence(proofs, ("shift", "period", "state")),
               "arithmetic": "both criteria hold => their product (H/L)^2 is rational; if "
                             "(H/L)^2 = r is rational, H cot/L = r / (H tan/L), so the forms "
                             "agree for every alpha iff (L/H)^2 is rational",
               "separating_example": cex}))
    return Found(main, repair, (
        Reading("paper literal with arbitrary real L (cot form)", literal),
        Reading("applied to the open pipe (entrance and exit open)", open_pipe),
        Reading("trajectories through a corner terminate", corners)))


# -- sec:rect/remark ----------------------------------------------------------------------

def _hole_missed(p: Periods, b: int, length: Number) -> dict[str, Any] | None:
    """A bottom opening that holds a contact but none of the first ``b`` contacts."""
    xs = [x for x, _ in p.contacts]
    firsts = set(xs[:b])
    for j, x in enumerate(xs):
        if x in firsts:
            continue
        others = [abs(x - y) for y in set(xs) if y != x] + [x, length - x]
        r = min(others) / 2
        lo, hi = x - r, x + r
        return {"opening": [_text(lo), _text(hi)], "first_b_contacts": [_text(y) for y in xs[:b]],
                "reached_at_contact": j + 1, "contact": _text(x)}
    return None


@checks("sec:rect/remark")
def period_b() -> Found:
    proofs = rotation_proofs()
    tried, main = 0, None
    for r in _small_rects():
        tried += 1
        p = periods(r)
        if p.corner is not None or p.state is None or p.xs is None or not p.agree:
            continue
        b_lit = int(_rational(2 * r.H / r.s / (2 * r.L)).denominator)   # sigma = 2H cot(alpha)
        if p.state == b_lit or p.xs <= b_lit:
            continue
        hole = _hole_missed(p, b_lit, r.L)
        main = {**_rect_json(r, p), "sigma": _text(2 * r.H / r.s),
                "sigma_over_2L": _text(2 * r.H / r.s / (2 * r.L)), "b": b_lit,
                "decision_procedure": hole,
                "why": f"b = {b_lit} but the trajectory's period is {p.state} (x-period "
                       f"{p.xs}); checking the first b contacts misses an opening"}
        break
    method = "chain-z3: exact closed rectangle, two routes"
    literal = (Check(Verdict.REFUTED, method, "with sigma = 2H cot(alpha) the period is not b",
                     main, {"tried": tried}) if main else
               Check(Verdict.UNKNOWN, method, f"no counterexample among {tried} rectangles"))
    # second route: every small corner-free rectangle has state and x-period b (sigma = 2Hs)
    checked, wrong = 0, []
    for r in _small_rects():
        p = periods(r)
        if p.corner is not None:
            continue
        checked += 1
        b = int(_rational(_delta(r)).denominator)
        if not (p.agree and p.state == b and p.xs == b):
            wrong.append({**_rect_json(r, p), "b": b})
    second = {"corner_free_rectangles": checked, "wrong": wrong[:3],
              "class": "H = 1, L in " + str([to_text(x) for x in SMALL_L]) + ", s = p/q with "
                       "p, q <= 4, y0 in " + str([to_text(x) for x in SMALL_Y0])}
    arithmetic = ("delta = Hs/L = a/b in lowest terms; P delta in Z <=> b | P.  If P is a period "
                  "with P delta not an integer, 'mirror' gives 2 delta in Z, so b = 2 and P is "
                  "odd (an even P makes P delta = (P/2)(2 delta) an integer), so P delta - delta "
                  "is an integer and 'mirror_corner' puts a corner on the ray")
    x_names = ("shift", "mirror", "mirror_corner")
    s_names = ("shift", "state")

    def verdict_of(names: tuple[str, ...], what: str) -> Check:
        status = _proof_status(proofs, names)
        ok = status == "unsat" and not wrong
        ev = {**_evidence(proofs, names), "second_route": second, "arithmetic": arithmetic}
        return Check(Verdict.PROVED if ok else Verdict.UNKNOWN, "chain-z3: QF_LIRA",
                     f"Z3 queries {', '.join(names)} UNSAT and the arithmetic: {what} has least "
                     f"period exactly b for a ray that touches no corner; second route: {checked} "
                     "small corner-free rectangles agree" if ok else
                     f"Z3 {status}, {len(wrong)} mismatches in the second route", None, ev)

    corrected = verdict_of(x_names, "the folded bottom-contact sequence")
    state_check = verdict_of(s_names, "the (position, direction) state at the bottom wall")
    both = _all_proved([corrected, state_check], "chain-z3: QF_LIRA",
                       "Z3 queries shift, mirror, mirror_corner, state UNSAT plus the arithmetic; "
                       f"second route: {checked} small corner-free rectangles agree")
    repair = Repair(
        "With sigma = 2H tan(alpha) = 2Hs and sigma/(2L) = a/b in lowest terms, the bottom "
        "contacts of a ray that touches no corner (as positions, and as position and direction) "
        "have least period exactly b; so an opening of positive length on the bottom wall is "
        "reached iff one of the first b contacts lies in it. A ray through a corner stops",
        both)
    return Found(literal, repair, (
        Reading("corrected: sigma = 2H tan(alpha) = 2Hs (period of the folded x-sequence)",
                corrected),
        Reading("corrected sigma, period of the full state (position, direction)", state_check)))


# -- rmk:aperiodic_dense ------------------------------------------------------------------

SURD_D = [d for d in range(2, 21) if math.isqrt(d) ** 2 != d]
DENSE_L = [mpq(2), mpq(3), mpq(4), mpq(5)]


@functools.lru_cache(maxsize=None)
def _surd(d: int) -> tuple[Number, str]:
    return from_sympy(sympy.sqrt(d))[0], f"sqrt({d})"


@checks("rmk:aperiodic_dense")
def aperiodic_dense() -> Found:
    method = "engine-search: exact partition, irrational slopes in Q(sqrt d)"
    found, all_return, tried = None, None, 0
    corner_rational: list[dict[str, Any]] = []
    summary = []
    for L in DENSE_L:
        for d in SURD_D:
            s, text = _surd(d)
            part = partition(_pipe(L), s)
            tried += 1
            summary.append((L, d, part))
            bad = first_bad(part, {Outcome.EXIT})
            if bad is not None and found is None:
                y0, outcome = bad
                found = replay(pipe_spec([L], [], "right", y0, text), expect={outcome})
                found["why"] = (f"slope {text} is irrational, yet y0 = {to_text(y0)} "
                                f"{outcome} instead of exiting")
            exit_measure = part.measure.get("exit")
            if all_return is None and (exit_measure is None or exit_measure == 0):
                all_return = {"lengths": [to_text(L)], "slope": text,
                              "measure": {k: to_text(v) for k, v in part.measure.items()},
                              "meaning": "no y0 in (0,1) exits"}
            corner_rational += [{"lengths": [to_text(L)], "slope": text, "y0": to_text(pt.y0)}
                                for pt in part.points if pt.decision.outcome is Outcome.CORNER
                                and _is_rational(pt.y0)]
    ev = {"pipes": tried, "all_y0_fail": all_return}
    main = (Check(Verdict.REFUTED, method, "an irrational slope does not guarantee exit from the "
                  "open pipe", found, ev) if found else
            Check(Verdict.UNKNOWN, method, f"every y0 exited in all {tried} pipes", None, ev))
    not_returned = None
    for L, d, part in summary:
        bad = first_bad(part, {Outcome.EXIT, Outcome.CORNER})
        if bad is not None:
            not_returned = replay(pipe_spec([L], [], "right", bad[0], f"sqrt({d})"),
                                  expect={"returned"})
            break
    reading2 = (Check(Verdict.REFUTED, method, "the robot returns through the entrance",
                      not_returned) if not_returned else
                Check(Verdict.UNKNOWN, method, f"no return among {tried} pipes"))
    # closed rectangle with a hole: density is Kronecker's theorem, not computed here
    proofs = rotation_proofs()
    closed = Check(Verdict.UNKNOWN, "definition: Kronecker's theorem",
                   "aperiodicity is proved (Z3 'period' query: a period forces H s/L rational), "
                   "but density of an irrational rotation is Kronecker's theorem, which no "
                   "finite exact computation here decides", None,
                   _evidence(proofs, ("period",)))
    # leaving through some opening: corners only at irrational heights
    leaves = Check(Verdict.PROVED if not corner_rational else Verdict.REFUTED,
                   "engine-exhaustive: exact partition over all y0",
                   f"over the class lengths {[to_text(x) for x in DENSE_L]} x slopes sqrt(d), "
                   f"d in {SURD_D[0]}..{SURD_D[-1]} non-square ({tried} pipes, "
                   "every y0 at once): every rational y0 exits or returns; the corner heights are "
                   "irrational" if not corner_rational else "a rational y0 hits a corner",
                   corner_rational[0] if corner_rational else None,
                   {"pipes": tried, "general_argument_not_machine_checked":
                    "all corners are rational points and the unfolded ray through (0, y0) with "
                    "irrational slope meets no rational point other than on x = 0"})
    reading4 = Check(Verdict.UNKNOWN if leaves.verdict is Verdict.PROVED else Verdict.REFUTED,
                     leaves.method, f"no counterexample among {tried} pipes (all y0 each); "
                     "the claim is for all pipes" if leaves.verdict is Verdict.PROVED
                     else leaves.reason, leaves.counterexample, leaves.evidence)
    repair = Repair(f"In the paper's open single pipe an irrational slope only guarantees that "
                    f"the robot leaves through an opening (exit or return, never a corner for "
                    f"rational y0), not that it exits: proved for the {tried} pipes with L in "
                    f"{[to_text(x) for x in DENSE_L]} and slopes sqrt(d), d <= {SURD_D[-1]}",
                    leaves)
    return Found(main, repair, (
        Reading("'reached' = not returned", reading2),
        Reading("closed rectangle with one hole of positive length", closed),
        Reading("'reached' = leaves through some opening (exit or entrance)", reading4)))


# -- lemma:shallow and rmk:special_case ---------------------------------------------------

def _ends_in(*ends: str, corners: tuple[tuple[int, int], ...] = ()) -> Any:
    def match(p: Path) -> bool:
        return p.end in ends or (p.end == "corner" and p.corner in corners)
    return match


EXIT_ENDS = ((0, 0), (1, 0))   # the exit window's end points (l0,0) and (L,0), EB coordinates


def _proof_step_case2() -> tuple[dict[str, Any] | None, int]:
    """A slope s < 1 whose End Block visit is Case 2 (Bot->Top->Side->Exit), not 1 or 9."""
    tried = 0
    for L, s in _single_pipes(_rationals(4, top=mpq(1)), PIPE_L):
        if s >= 1:
            continue
        for y0 in SMALL_Y0:
            tried += 1
            spec = pipe_spec([L], [], "right", y0, s)
            got = replay(spec, trace=200)
            seq = eb_events(spec, got.pop("trace"))
            if got["outcome"] == "exit" and seq == ("T", "S"):
                why = "alpha < pi/4 but the End Block visit is Top then Side (Case 2)"
                return {**got, "eb_bounces": list(seq), "case": 2, "why": why}, tried
    return None, tried


def _eps_b(length: mpq, y0: mpq, s: mpq) -> mpq:
    a, m = length - 1 + y0 * s, 2 * s
    return a - m * _floor(a / m)


def _shallow_second_route(slopes: list[mpq]) -> Check:
    """The exact partition of every small single pipe with s <= 1 against the repair."""
    n, wrong = 0, []
    for L in PIPE_L[:7]:
        for s in slopes:
            n += 1
            part = partition(_pipe(L), s)
            for iv in part.intervals:
                if iv.outcome is not Outcome.EXIT:
                    wrong.append({"lengths": [to_text(L)], "slope": to_text(s),
                                  "interval": [to_text(iv.lo), to_text(iv.hi)],
                                  "outcome": iv.outcome.value})
            for pt in part.points:
                e = _eps_b(L, _rational(pt.y0), s)
                corner = e == 0 or e == 2 * s - 1
                if (pt.decision.outcome is Outcome.CORNER) != corner or \
                        pt.decision.outcome is Outcome.RETURNED:
                    wrong.append({"lengths": [to_text(L)], "slope": to_text(s),
                                  "y0": to_text(pt.y0), "outcome": pt.decision.outcome.value,
                                  "eps_B": to_text(e)})
    cls = (f"{n} single pipes (L in {[to_text(x) for x in PIPE_L[:7]]}, slopes p/q <= 1 with "
           "p, q <= 4), every y0 by the exact partition")
    if wrong:
        return Check(Verdict.REFUTED, "engine-exhaustive: exact partition",
                     f"the partition disagrees with the repair on {len(wrong)} pieces", None,
                     {"wrong": wrong[:5]})
    return Check(Verdict.PROVED, "engine-exhaustive: exact partition",
                 f"{cls}: exit everywhere except corners exactly where eps_B is 0 or 2s - 1",
                 None, {"pipes": n})


@checks("lemma:shallow")
def shallow() -> Found:
    slopes = _rationals(4, top=mpq(1))
    found, tried = _search_pipes(slopes, {Outcome.EXIT})
    strict = None
    if found is not None and found["spec"]["start"]["slope"] == "1":
        strict, _ = _search_pipes([s for s in slopes if s < 1], {Outcome.EXIT})
    method = "engine-search: exact partition of single pipes, slopes <= 1"
    main = (Check(Verdict.REFUTED, method, "a shallow slope stops at a corner", found,
                  {"tried": tried, "also_alpha_below_pi_4": strict}) if found else
            Check(Verdict.UNKNOWN, method, f"every y0 exited in {tried} pipes"))
    shallow_s = lambda eb: eb.s <= 1  # noqa: E731
    not_ret = check_implies(shallow_s, _ends_in("exit", "corner"))
    ignored = check_implies(shallow_s, _ends_in("exit", corners=EXIT_ENDS))
    end_cex, end_tried = _search_pipes(slopes, {Outcome.EXIT}, exit_="end")
    end_face = (Check(Verdict.REFUTED, method.replace("single pipes", "end-face pipes"),
                      "with an end-face exit a corner still stops the robot", end_cex,
                      {"tried": end_tried}) if end_cex else
                Check(Verdict.UNKNOWN, method, f"every y0 exited in {end_tried} pipes"))
    step, step_tried = _proof_step_case2()
    proof = (Check(Verdict.REFUTED, "engine-search: End Block bounces of replayed traces",
                   "the proof's 'Case 1 or Case 9' fails for alpha < pi/4", step,
                   {"tried": step_tried}) if step else
             Check(Verdict.UNKNOWN, "engine-search", f"no Case 2 among {step_tried} runs"))
    exits_unless = check_implies(
        lambda eb: z3.And(eb.s <= 1, eb.e != 0, eb.e != 2 * eb.s - 1), _ends_in("exit"))
    corner_l0 = check_implies(lambda eb: eb.e == 0, _ends_in(corners=((0, 0),)))
    corner_L = check_implies(lambda eb: z3.And(eb.s <= 1, eb.e == 2 * eb.s - 1, eb.e > 0),
                             _ends_in(corners=((1, 0),)))
    second = _shallow_second_route(slopes)
    repair = Repair(
        "A single pipe with slope s = tan(alpha) <= 1 is exited, except that the robot stops at "
        "the corner (l0,0) when eps_B = 0 and at (L,0) when eps_B = 2s - 1; it never returns",
        _all_proved([exits_unless, corner_l0, corner_L, not_ret, second],
                    "endblock-z3 + engine-exhaustive",
                    "Z3 over every End Block path (all L, y0, s <= 1); second route: "
                    + second.reason))
    return Found(main, repair, (
        Reading("'exits' = not returned (corner also counts)", not_ret),
        Reading("corners ignored: touching an end of the exit window counts as reaching it",
                ignored),
        Reading("segment with an end-face exit", end_face),
        Reading("proof step: alpha < pi/4 puts the robot in Case 1 or Case 9", proof)))


REPAIR_LENGTHS = (1, 2, 3, 4)
HALVES = (mpq(1), mpq(3, 2), mpq(2), mpq(5, 2))
REPAIR_K = 3


@checks("rmk:special_case")
def special_case() -> Found:
    one = mpq(1)
    found, tried = _search_pipes([one], {Outcome.EXIT})
    method = "engine-search: exact partition of single pipes at slope 1"
    main = (Check(Verdict.REFUTED, method, "slope 1 stops at a corner", found,
                  {"tried": tried}) if found else
            Check(Verdict.UNKNOWN, method, f"every y0 exited in {tried} pipes"))
    slope1 = lambda eb: eb.s == 1  # noqa: E731
    pipe_not_ret = check_implies(slope1, _ends_in("exit", "corner"))
    chain_ret, swept = _chain_sweep(chain_class(HALVES, 3), one, {Outcome.EXIT, Outcome.CORNER})
    chains_not_ret = (Check(Verdict.REFUTED, "engine-search: exact partition of chains",
                            "a chain returns the robot at slope 1", chain_ret) if chain_ret else
                      Check(Verdict.UNKNOWN, "engine-search: exact partition of chains",
                            f"no return among {swept} chain/heading pairs (k <= 3, lengths in "
                            f"{[to_text(x) for x in HALVES]}, all turns and exits, every y0); "
                            "not a proof for all chains"))
    leaves = (Check(Verdict.REFUTED, method, "a corner is neither opening", found) if found else
              Check(Verdict.UNKNOWN, method, "no corner found"))
    ignored = check_implies(slope1, _ends_in("exit", corners=EXIT_ENDS))
    # repair: the single pipe exactly, and integer chains over a stated class
    exits = check_implies(lambda eb: z3.And(eb.s == 1, eb.e != 0, eb.e != 1), _ends_in("exit"))
    stops = check_implies(lambda eb: z3.And(eb.s == 1, z3.Or(eb.e == 0, eb.e == 1)),
                          _ends_in(corners=EXIT_ENDS))
    bad, n = _chain_sweep(chain_class(REPAIR_LENGTHS, REPAIR_K), one, {Outcome.EXIT})
    cls = (f"every chain with k <= {REPAIR_K}, lengths in {list(REPAIR_LENGTHS)}, all turns, "
           f"exits and headings ({n} cases; every y0 by the exact partition)")
    integer = (Check(Verdict.PROVED, "engine-exhaustive: exact partition",
                     f"proved over the class: {cls}", None,
                     {"cases": n, "general_argument_not_machine_checked":
                      "at slope 1 every trajectory line is x +- y = c with c = +-y0 mod 1, and "
                      "every corner of an integer chain is an integer point"}) if bad is None
               else Check(Verdict.REFUTED, "engine-exhaustive", "an integer chain fails", bad))
    repair = Repair(
        "At alpha = pi/4 a single pipe [L] (exit right, heading up) is exited iff eps_B is not "
        "0 or 1, i.e. iff L + y0 is not an integer (else a corner stops it; it never returns); "
        f"and {cls} is exited",
        _all_proved([exits, stops, pipe_not_ret, integer], "endblock-z3 + engine-exhaustive",
                    f"Z3 over every End Block path at s = 1 (both directions); {cls}"))
    return Found(main, repair, (
        Reading("'exits' = not returned, single pipe", pipe_not_ret),
        Reading("'exits' = not returned, any chain", chains_not_ret),
        Reading("'exits' = leaves through some opening (exit or entrance)", leaves),
        Reading("corners ignored: touching an end of the exit window counts, single pipe",
                ignored)))

