"""A step's record (solver.smt.record): the resolved step is the step, record by record.

For random chains, slopes and locations, every record of a step (found by ALL-SAT, as
the path search finds them) is checked: under the record's literals and fold values the
resolved step and the unresolved formula are equivalent (Z3: their difference is
unsat), the resolved step has no ``If``, and the record replayed on another pair of
states gives the same literals and step, renamed.
"""

from __future__ import annotations

import random

import pytest
import z3
from gmpy2 import mpq

from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.smt.encode import CORRIDOR, END, RUN, Encoding, State
from solver.smt.record import resolve
from tests.budget import examples


def _step(enc: Encoding, prefix: str, loc: tuple[int, int, int, int]):
    cur, nxt = State.fresh(f"{prefix}c"), State.fresh(f"{prefix}n")
    names = [*cur.fields(), *nxt.fields()]
    i, part, sg, ta = loc
    at = z3.And(cur.seg == i, cur.part == part, cur.sg == sg, cur.ta == ta, cur.st == RUN,
                cur.u >= 0, cur.u <= enc.chain.lengths[i], cur.w >= 0, cur.w <= 1, cur.b >= 0)
    if part == CORRIDOR:
        folds = tuple(z3.Int(f"{prefix}{n}") for n in ("last", "m", "p"))
        formula = enc._corridor(cur, nxt, i, sg, ta, *folds)
        return at, formula, nxt, enc.moving(cur, i, sg), folds, names + list(folds)
    return at, enc._end(cur, nxt, i, sg, ta), nxt, None, None, names


def _cases(n: int, seed: int):
    rng = random.Random(seed)
    out = []
    while len(out) < n:
        k = rng.randint(1, 3)
        try:
            chain = Chain.build([mpq(rng.randint(1, 5), rng.choice([1, 2])) + 1
                                 for _ in range(k)],
                                [rng.choice(["left", "right"]) for _ in range(k - 1)],
                                rng.choice(["end", "left", "right"]))
        except SelfIntersection:
            continue
        i = rng.randrange(chain.k)
        parts = [CORRIDOR] if i == chain.k - 1 and chain.exit == "end" else [CORRIDOR, END]
        loc = (i, rng.choice(parts), rng.choice([1, -1]), rng.choice([1, -1]))
        out.append((chain, mpq(rng.randint(1, 5), rng.randint(1, 9)), loc))
    return out


def _has_ite(e: z3.ExprRef) -> bool:
    return z3.is_app_of(e, z3.Z3_OP_ITE) or any(_has_ite(k) for k in e.children())


@pytest.mark.parametrize(("chain", "slope", "loc"), _cases(examples(24, fast=5), 3))
def test_every_record_resolves_to_the_same_step(chain, slope, loc):
    enc = Encoding(chain, slope, 0, prefix="t")
    at, formula, nxt, moving, folds, names = _step(enc, "a", loc)
    _, formula2, nxt2, moving2, folds2, names2 = _step(enc, "b", loc)
    rename = list(zip(names2, names))
    solver = z3.Solver()
    solver.add(at, formula)
    records = 0
    while records < 6 and solver.check() == z3.sat:
        r = resolve(formula, nxt, solver.model(), moving=moving, folds=folds)
        assert not any(_has_ite(c) for c in r.constraints + r.image)
        same = z3.Solver()
        same.add(at, *r.blocking(), z3.Xor(formula, r.step()))
        assert same.check() == z3.unsat
        again = resolve(formula2, nxt2, r.record, moving=moving2, folds=folds2)
        assert again.record == r.record
        mine, theirs = r.blocking() + r.image, again.blocking() + again.image
        assert len(mine) == len(theirs)
        assert all(z3.substitute(c, *rename).eq(d) for c, d in zip(theirs, mine))
        solver.add(z3.Not(z3.And(*r.blocking())))
        records += 1
    assert records >= 1
