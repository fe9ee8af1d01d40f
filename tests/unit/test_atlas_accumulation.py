"""Why the atlas is slow on the left-left chain [3, 2, 5, 4] (turns left, left, left).

Its cells accumulate at the corner ``(y0, s) = (0, 2/3)`` of the domain: in the wedge
``5 (s - 2/3) <= y0 <= 8 (s - 2/3)`` the robot shuttles between R_1 and R_2 about
``0.22 / (s - 2/3)`` times before it leaves, so the crossing count is unbounded there
(at ``s = 2/3`` the shuttle is periodic; ``y0 = 0`` is the corner itself).  Every new cell
the atlas discovers towards that point is longer, so the cost of a cell grows like the
inverse of its distance to ``s = 2/3``: over ``[1/2, 2]`` with 300 cells, the longest cell
has 962 legs and lies at ``s - 2/3 ~ 5e-4``.
"""

from __future__ import annotations

import pytest
from gmpy2 import mpq

from solver.engine import EntranceStart, run
from solver.geometry import Chain


@pytest.mark.parametrize("e", [2, 3, 4])
def test_the_crossing_count_grows_like_the_inverse_distance_to_slope_two_thirds(e):
    chain = Chain.build([mpq(3), mpq(2), mpq(5), mpq(4)], ["left", "left", "left"], "end")
    d = mpq(1, 10**e)
    out = run(chain, EntranceStart(6 * d, mpq(2, 3) + d, "up"))
    assert out.crossings >= mpq(22, 100) / d
    # away from the wedge the same slope is crossed quickly
    assert run(chain, EntranceStart(mpq(1, 2), mpq(2, 3) + d, "up")).crossings <= 5
