"""Random mixed chains with joints, shared by the joints property tests."""

from __future__ import annotations

import random
from fractions import Fraction

from gmpy2 import mpq

from solver.errors import InvalidChain
from solver.geometry import Chain
from solver.joints import JointChain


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
