"""Random chains (k <= 6), headings and rational slope ranges: the atlas is exact."""

from __future__ import annotations

from fractions import Fraction

import pytest
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.atlas import atlas
from tests.atlas_checks import check_atlas, check_slice
from tests.chains import chains

COMPARED = {"points": 0, "atlases": 0, "slices": 0}


@st.composite
def ranges(draw):
    a = draw(st.fractions(Fraction(1, 2), 4, max_denominator=8))
    w = draw(st.fractions(Fraction(1, 20), Fraction(1, 2), max_denominator=20))
    return mpq(a), mpq(a + w)


@pytest.mark.slow
@settings(max_examples=60, deadline=None)
@given(chains(max_k=6), ranges(), st.sampled_from(["up", "down"]), st.randoms())
def test_atlas_agrees_with_engine_and_partition(chain, rng_range, heading, rnd):
    a, b = rng_range
    at = atlas(chain, heading, slopes=(a, b), budget=150, comparisons=100_000)
    COMPARED["points"] += check_atlas(at, points_per_cell=4, seed=rnd.randint(0, 10**6))
    COMPARED["atlases"] += 1
    for s in (a, b, a + (b - a) * mpq(rnd.randint(1, 99), 100)):
        COMPARED["slices"] += check_slice(at, s)


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(chains(max_k=6, coarse=True), ranges(), st.sampled_from(["up", "down"]), st.randoms())
def test_atlas_corner_rich(chain, rng_range, heading, rnd):
    a, b = rng_range
    at = atlas(chain, heading, slopes=(a, b), budget=150, comparisons=100_000)
    COMPARED["points"] += check_atlas(at, points_per_cell=4, seed=rnd.randint(0, 10**6))
    COMPARED["atlases"] += 1
    for s in (a, b, (a + b) / 2):
        COMPARED["slices"] += check_slice(at, s)


def teardown_module(_module):
    print(f"\natlas property checks: {COMPARED}")
