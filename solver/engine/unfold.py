"""Straight stretches in O(1): the unfolding of a width-1 corridor.

Inside the straight part of a segment the robot only meets the two long walls
``w = 0`` and ``w = 1``.  Unfold them: the across-coordinate then moves on a line,
``z = w + tau * D / r`` after an along-distance ``D`` at relative slope ``r``, and
each integer that ``z`` passes is one bounce.  Folding ``z`` back into ``[0, 1]``
costs one floor division, whatever the length and the number of bounces.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

from solver.numbers.exact import Number

__all__ = ["bounce_points", "fold"]


def fold(w: Number, tau: int, dz: Number) -> tuple[Number, int, int]:
    """Move the across-coordinate ``w`` by ``dz >= 0`` in direction ``tau``, folding at 0 and 1.

    Returns ``(w', tau', n)``: the folded position, the direction on arrival, and the
    number ``n`` of walls touched strictly before arrival.  When ``w'`` is 0 or 1 the
    robot arrives *on* a wall, moving into it; that touch is not in ``n``.

    >>> from gmpy2 import mpq
    >>> fold(mpq(1, 2), 1, mpq(3))
    (mpq(1,2), -1, 3)
    >>> fold(mpq(1, 2), 1, mpq(1, 2))
    (mpq(1,1), 1, 0)
    """
    if not dz:
        return w, tau, 0
    z = w + dz if tau > 0 else w - dz
    # int(): math.floor of a gmpy2 mpq is an mpz, and counts must be plain ints
    if tau > 0:
        last = -int(math.floor(-z)) - 1  # noqa: RUF046  (last, last + 1) holds z just before
        touched = last - int(math.floor(w))  # noqa: RUF046
    else:
        last = int(math.floor(z))  # noqa: RUF046
        touched = -int(math.floor(-w)) - 1 - last  # noqa: RUF046
    if last % 2 == 0:
        return z - last, tau, touched
    return last + 1 - z, -tau, touched


def bounce_points(u: Number, w: Number, sigma: int, tau: int, r: Number,
                  count: int) -> Iterator[tuple[Number, int]]:
    """The first ``count`` wall touches ``(u, w)`` of a fold that starts at ``(u, w)``.

    ``r`` is the along-distance per unit across.  Used only for drawing (``--trace``).
    """
    first = math.floor(w) + 1 if tau > 0 else -math.floor(-w) - 1
    for j in range(count):
        m = first + j if tau > 0 else first - j
        along = (m - w if tau > 0 else w - m) * r
        yield (u + along if sigma > 0 else u - along), (0 if m % 2 == 0 else 1)
