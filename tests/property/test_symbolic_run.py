"""run_symbolic is the engine on Affine heights: the same decision, interval and Degenerate."""

from __future__ import annotations

import math

from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine import EntranceStart, run
from solver.numbers.exact import as_number, from_sympy
from solver.partition import _concrete
from solver.symbolic import Affine, Degenerate, Validity, run_symbolic
from tests.budget import examples
from tests.chains import SURDS, chains, slopes, surd_expr


def _both(chain, slope, field, heading, lo, hi, sample):
    results = []
    for symbolic in (False, True):
        validity = Validity(sample, lo, hi)
        try:
            if symbolic:
                d = run_symbolic(chain, validity, slope, heading, budget=300)
            else:
                zero, one = as_number(0, field), as_number(1, field)
                start = EntranceStart(Affine(zero, one, validity), slope, heading)
                d = _concrete(run(chain, start, budget=300, accelerate=False), sample)
        except Degenerate:
            results.append("degenerate")
            continue
        results.append((validity.lo, validity.hi, d))
    return results


@settings(max_examples=examples(300), deadline=None)
@given(chains(max_k=4), slopes(), st.sampled_from(["up", "down"]),
       st.integers(1, 63), st.integers(1, 63), st.data())
def test_run_symbolic_is_the_engine_on_affine_heights(chain, slope, heading, a, b, data):
    s, field = from_sympy(slope[0])
    lo, hi = sorted((mpq(min(a, b) - 1, 64), mpq(max(a, b) + 1, 64)))
    j = data.draw(st.integers(1, 15))
    sample = lo + (hi - lo) * mpq(j, 16)
    lo, hi, sample = (as_number(x, field) for x in (lo, hi, sample))
    engine, inlined = _both(chain, s, field, heading, lo, hi, sample)
    assert engine == inlined


@settings(max_examples=examples(200), deadline=None)
@given(chains(max_k=4, coarse=True), slopes(coarse=True), st.sampled_from(["up", "down"]),
       st.integers(1, 7))
def test_run_symbolic_on_corner_rich_chains(chain, slope, heading, j):
    # coarse chains and slopes put corners and fold boundaries on simple heights: Degenerate
    s, field = from_sympy(slope[0])
    zero, one = as_number(0, field), as_number(1, field)
    sample = as_number(mpq(j, 8), field)
    engine, inlined = _both(chain, s, field, heading, zero, one, sample)
    assert engine == inlined


@settings(max_examples=examples(300), deadline=None)
@given(chains(max_k=4), st.sampled_from(SURDS), st.sampled_from([1, 3]), st.booleans(),
       st.sampled_from(["up", "down"]), st.integers(0, 62), st.integers(1, 64 - 1))
def test_run_symbolic_at_irrational_heights(chain, surd, scale, invert, heading, a, width):
    """Quadratic slopes with a representative in the field (as the partition's, between
    irrational piece ends): the walk on pairs of integers is the engine on Affine heights."""
    expr = surd_expr(*surd) / scale
    s, field = from_sympy(1 / expr if invert else expr)
    lo = as_number(mpq(a, 64), field)
    hi = as_number(mpq(min(64, a + width), 64), field)
    frac = s - math.floor(s)                  # irrational, in (0, 1)
    sample = lo + (hi - lo) * frac
    engine, inlined = _both(chain, s, field, heading, lo, hi, sample)
    assert engine == inlined


@settings(max_examples=examples(300), deadline=None)
@given(chains(max_k=4), st.sampled_from(["2**(1/3)", "tan(pi/7)", "1+root(3, 4)",
                                         "cbrt(2)+sqrt(3)", "cbrt(5+sqrt(17))+cbrt(5-sqrt(17))"]),
       st.booleans(), st.sampled_from(["up", "down"]), st.integers(1, 63), st.integers(1, 63),
       st.integers(1, 15), st.booleans())
def test_run_symbolic_on_pairs_for_higher_degrees(chain, text, invert, heading, a, b, j,
                                                  irrational):
    """Slopes of degree 3 to 6 (solver/symbolic_pairs.py: pairs of integers over 1, s and
    1, 1/s), rational representatives and ones of kind a + b/s (as the partition's,
    between irrational piece ends): the engine on Affine heights, interval included."""
    from solver.numbers.parse import parse_algebraic
    from solver.symbolic_pairs import pair_heights

    theta, field = from_sympy(parse_algebraic(text, field="slope"))
    s = theta.inverse() if invert else theta
    lo, hi = sorted((mpq(min(a, b) - 1, 64), mpq(max(a, b) + 1, 64)))
    lo, hi = as_number(lo, field), as_number(hi, field)
    if irrational:
        t = s.inverse()
        sample = lo + (hi - lo) * (t - math.floor(t))
    else:
        sample = lo + (hi - lo) * mpq(j, 16)
    assert pair_heights(s, Validity(sample, lo, hi))
    engine, inlined = _both(chain, s, field, heading, lo, hi, sample)
    assert engine == inlined
