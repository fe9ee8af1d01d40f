"""The fast engine against the brute-force reference, on thousands of random chains."""

from __future__ import annotations

from fractions import Fraction

from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, FreeStart, Outcome, run
from solver.numbers.exact import Algebraic, as_number, from_sympy
from tests.budget import examples
from tests.chains import chains, slopes
from tests.reference import Surd, simulate


def to_reference(x, surd):
    """An engine number as the reference's number type."""
    if isinstance(x, Algebraic):
        c0, c1 = (Fraction(int(c.numerator), int(c.denominator)) for c in x.coeffs)
        return c0 + c1 * surd if isinstance(surd, Surd) else Fraction(c0 + c1 * surd)
    return Fraction(int(x.numerator), int(x.denominator))


def reference_polygon(chain):
    ring = [tuple(Fraction(int(c.numerator), int(c.denominator)) for c in v) for v in chain.polygon]
    entrance, exit_ = (tuple(tuple(Fraction(int(c.numerator), int(c.denominator)) for c in p)
                             for p in o) for o in chain.openings)
    return ring, entrance, exit_


def check_agrees(chain, slope_expr, ref_slope, y0, heading):
    slope, field = from_sympy(slope_expr)
    got = run(chain, EntranceStart(as_number(mpq(y0), field), slope, heading))
    ring, entrance, exit_ = reference_polygon(chain)
    dy = 1 if heading == "up" else -1
    want = simulate(ring, entrance, exit_, (Fraction(0), Fraction(y0)), (ref_slope, dy))
    assert got.outcome.value == want.outcome
    assert got.bounces == want.bounces
    assert tuple(to_reference(c, ref_slope) for c in got.at) == want.at
    return got


@settings(max_examples=examples(1500, fast=15), deadline=None)
@given(chains(), slopes(), st.fractions(0, 1, max_denominator=12), st.sampled_from(["up", "down"]))
def test_random_chains_agree(chain, slope, y0, heading):
    if not 0 < y0 < 1:
        return
    check_agrees(chain, slope[0], slope[1], y0, heading)


@settings(max_examples=examples(1500, fast=30), deadline=None)
@given(chains(coarse=True), slopes(coarse=True), st.sampled_from([Fraction(1, 2), Fraction(1, 3),
       Fraction(2, 3), Fraction(1, 4), Fraction(3, 4)]), st.sampled_from(["up", "down"]))
def test_corner_rich_chains_agree(chain, slope, y0, heading):
    check_agrees(chain, slope[0], slope[1], y0, heading)


@settings(max_examples=examples(400, fast=20), deadline=None)
@given(chains(), st.fractions(Fraction(1, 5), 5, max_denominator=5),
       st.fractions(0, 1, max_denominator=7), st.fractions(0, 1, max_denominator=7),
       st.sampled_from([(1, 1), (1, -1), (-1, 1), (-1, -1)]))
def test_free_starts_agree(chain, s, fu, fw, signs):
    """Free starts inside R1 or a later segment, including trapped orbits."""
    if not (0 < fw < 1 and 0 < fu < 1):
        return
    i = min(chain.k - 1, int(fu * chain.k))
    f = chain.frames[i]
    u = mpq(fu) * chain.lengths[i]
    x, y = f.to_global(u, mpq(fw))
    start = FreeStart((x, y), (signs[0] * mpq(s), mpq(signs[1])))
    got = run(chain, start)
    ring, entrance, exit_ = reference_polygon(chain)
    want = simulate(ring, entrance, exit_, (Fraction(x), Fraction(y)),
                    (signs[0] * Fraction(s), Fraction(signs[1])), free=True)
    assert got.outcome.value == want.outcome
    assert got.bounces == want.bounces
    assert tuple(Fraction(int(c.numerator), int(c.denominator)) for c in got.at) == want.at
    if got.outcome is Outcome.TRAPPED:
        assert got.period == want.period
