"""An atlas over a slope range with an algebraic end (``sqrt(2)``): exact in its field.

The inner boundaries stay rational lines; only the side ``u = 1/B`` has a coefficient in
Q(sqrt 2), so vertices on it lie in that field, the areas add up exactly to
``1/A - 1/B``, and the engine decides the side's starts at the algebraic slope itself.
"""

from __future__ import annotations

import pytest
import sympy
from gmpy2 import mpq

from solver.atlas import atlas, guarantee
from solver.atlas.answers import atlas_json
from solver.atlas.prove import prove_over_range
from solver.engine import EntranceStart, run
from solver.errors import InvalidInput
from solver.geometry import Chain
from solver.numbers import as_rational, from_sympy

CHAIN = Chain.build([mpq(2), mpq(5, 2)], ["left"], "left")
SQRT2 = from_sympy(sympy.sqrt(2))[0]


def test_the_cells_tile_the_range_exactly_and_agree_with_the_engine():
    at = atlas(CHAIN, "up", slopes=("sqrt(2)/2", "1"))
    assert at.complete
    assert sum(at.areas.values(), mpq(0)) == at.u_hi - at.u_lo   # 1 - 1/sqrt(2)... exactly
    assert as_rational(at.u_hi) is None                         # u = sqrt(2): irrational
    for c in at.cells:
        # the representative point, inside the cell; in Q(sqrt 2) next to the side
        y0, u = (x if q is None else q for x, q in ((x, as_rational(x)) for x in c.sample))
        d = run(CHAIN, EntranceStart(y0, 1 / u, "up"))
        assert (d.outcome, d.bounces) == (c.outcome, c.bounces)
    side = [v for v in at.vertices if v.point[1] == at.u_hi]
    assert side
    assert any(as_rational(v.point[0]) is None for v in side)   # a vertex in Q(sqrt 2)
    assert atlas_json(at)["slopes"] == ["sqrt(2)/2", "1"]


def test_the_guarantee_ends_at_the_algebraic_end_itself():
    pipe = Chain.build([mpq(5, 2)], [], "end")
    g = guarantee(pipe, "up", slopes=("1", "sqrt(2)"))
    (iv,) = g.sets["exit"]
    assert iv.lo == 1
    assert iv.hi == SQRT2
    assert iv.hi_closed


def test_a_refutation_replays_and_a_proof_is_certified_in_the_field():
    pipe = Chain.build([mpq(5, 2)], [], "end")
    r = prove_over_range(pipe, "up", ["exit"], quantifier="for-all", slope_range=("1", "sqrt(2)"))
    assert r.verdict.value == "refuted"
    assert r.counterexample["replayed"]
    # the independent checker reads a + b*sqrt(d) and accepts the atlas's certificate
    r = prove_over_range(pipe, "up", ["exit", "corner"], quantifier="for-all",
                         slope_range=("1", "sqrt(2)"))
    assert r.verdict.value == "proved"
    assert r.bound["certificate"]["accepted"], r.bound["certificate"]


@pytest.mark.parametrize(("slopes", "field"), [(("sqrt(2)", "sqrt(3)"), "slopes"),
                                               (("x", "2"), "slopes[0]"),
                                               (("2", "sqrt(2)"), "slopes")])
def test_bad_algebraic_ends_are_refused_naming_the_field(slopes, field):
    with pytest.raises(InvalidInput) as e:
        atlas(CHAIN, "up", slopes=slopes)
    assert e.value.field == field
