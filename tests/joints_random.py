"""Random mixed chains with joints, and their comparison with the ball reference, shared by
the joints property tests and ``bench/joints.py``."""

from __future__ import annotations

import random
from fractions import Fraction

import sympy
from flint import arb
from gmpy2 import mpq

from solver.engine import EntranceStart, FreeStart, Outcome
from solver.errors import InvalidChain
from solver.geometry import Chain
from solver.joints import JointChain, run_joints
from solver.numbers.exact import from_sympy
from tests.joints_reference import simulate


def random_spec(rng: random.Random) -> tuple[JointChain, Fraction, Fraction, str] | None:
    k = rng.randint(2, 5)
    turns = [rng.choice(["left", "right"]) for _ in range(k - 1)]
    radii: list[mpq | None] = []
    for _ in range(k - 1):
        if rng.random() < 0.3:
            radii.append(None)
        else:
            radii.append(mpq(rng.choice([0, 1, 1, 2, 3, 5]), rng.choice([1, 2, 3, 4])))
    lengths = []
    for i in range(k):
        before = radii[i - 1] if i > 0 and radii[i - 1] is not None else 0
        after = (radii[i] if radii[i] is not None else 0) + 1 if i < k - 1 else 0
        lengths.append(mpq(before + after) + mpq(rng.randint(0, 12), rng.choice([1, 2, 3])))
    exit_ = rng.choice(["end", "end", "left", "right"])
    if exit_ != "end" and lengths[-1] - (radii[-1] or 0) < 1:
        lengths[-1] += 1
    try:
        chain = Chain.build(lengths, turns, exit_)
        jc = JointChain.build(chain, radii)
    except InvalidChain:
        return None
    y0 = Fraction(rng.randint(1, 11), 12)
    slope = Fraction(rng.randint(1, 12), rng.randint(1, 7))
    return jc, y0, slope, rng.choice(["up", "down"])


def _fr(q: mpq) -> Fraction:
    return Fraction(int(q.numerator), int(q.denominator))


def _sqrt_slope(m: int, s: Fraction):
    def ball(prec: int) -> arb:
        return arb(m).sqrt() * s.numerator / s.denominator
    return ball


def compare(n: int, seed: int, *, quadratic: bool = False, strict: bool = True
            ) -> dict[str, int]:
    """``n`` random specs (``seed``) through the engine and the reference.

    Outcome and bounce count must agree where both decide: ``strict`` asserts it, else
    the disagreements are counted.  A spec either side leaves undecided is counted, not
    compared (the engine first).  With ``quadratic`` the slope is ``sqrt(m) p/q``.
    """
    rng = random.Random(seed)
    counts = {"specs": 0, "agree": 0, "disagree": 0, "engine_undecided": 0,
              "reference_undecided": 0}
    while counts["specs"] < n:
        spec = random_spec(rng)
        if spec is None:
            continue
        jc, y0, slope, heading = spec
        counts["specs"] += 1
        if quadratic:
            m = rng.choice([2, 3, 5, 7])
            value, _field = from_sympy(sympy.sqrt(m) * sympy.Rational(slope.numerator,
                                                                      slope.denominator))
            eng_slope: object = value
            ref_slope: object = _sqrt_slope(m, slope)
        else:
            eng_slope, ref_slope = mpq(slope.numerator, slope.denominator), slope
        y0q = mpq(y0.numerator, y0.denominator)
        d = run_joints(jc, EntranceStart(y0q if not quadratic else y0q + 0 * eng_slope,
                                         eng_slope, heading))
        ref = simulate(jc.chain, [None if r is None else _fr(r) for r in jc.radii], y0,
                       ref_slope, heading)
        if d.outcome == Outcome.UNDECIDED:
            counts["engine_undecided"] += 1
            continue
        if ref[0] == "undecided":
            counts["reference_undecided"] += 1
            continue
        if (d.outcome.value, d.bounces) != ref:
            assert not strict, (jc, y0, slope, heading, d.outcome, d.bounces, ref)
            counts["disagree"] += 1
            continue
        counts["agree"] += 1
    return counts


def random_free_start(rng: random.Random, jc: JointChain) -> FreeStart:
    """A rational point in a straight part or a square end, and a velocity ``(±p, ±q)``."""
    chain = jc.chain
    while True:
        i = rng.randrange(chain.k)
        a, b = jc.straight(i)
        square_end = (i == chain.k - 1 and chain.exit != "end") or (
            i < chain.k - 1 and jc.radii[i] is None)
        if square_end and rng.random() < 0.3:
            a, b = chain.lengths[i] - 1, chain.lengths[i]
        if b > a:
            break
    u = a + (b - a) * mpq(rng.randint(1, 23), 24)
    w = mpq(rng.randint(1, 11), 12)
    x, y = chain.frames[i].to_global(u, w)
    p, q = rng.randint(1, 5), rng.randint(1, 5)
    return FreeStart((mpq(x), mpq(y)), (mpq(p * rng.choice((1, -1))), mpq(q * rng.choice((1, -1)))))


def compare_free(n: int, seed: int, *, budget: int = 2_000, max_bounces: int = 4_000
                 ) -> dict[str, int]:
    """``n`` random free starts in random mixed chains, engine against reference.

    Exit, returned and corner must agree in outcome and bounces; ``trapped`` (an exact
    repeat) in outcome and period.  An engine ``undecided`` (the orbit met a circular
    wall and reached no opening within ``budget`` crossings) is counted with what the
    reference found there (still ``running``, or an outcome, which fails).
    """
    rng = random.Random(seed)
    counts = {"specs": 0, "agree": 0, "trapped": 0, "engine_undecided": 0,
              "reference_undecided": 0}
    while counts["specs"] < n:
        spec = random_spec(rng)
        if spec is None:
            continue
        jc = spec[0]
        start = random_free_start(rng, jc)
        counts["specs"] += 1
        d = run_joints(jc, start, budget=budget)
        ref = simulate(jc.chain, [None if r is None else _fr(r) for r in jc.radii],
                       Fraction(0), Fraction(1), "up", max_bounces=max_bounces,
                       free=(tuple(map(_fr, start.point)), tuple(map(_fr, start.velocity))))
        where = (jc, start, d.outcome, d.bounces, ref)
        if ref[0] == "undecided":
            counts["reference_undecided"] += 1
            continue
        if d.outcome == Outcome.UNDECIDED:
            assert ref[0] == "running", where
            counts["engine_undecided"] += 1
            continue
        assert (d.outcome.value, d.bounces) == ref, where
        if d.outcome == Outcome.TRAPPED:
            assert d.period == d.bounces, where
            counts["trapped"] += 1
        counts["agree"] += 1
    return counts
