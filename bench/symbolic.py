"""The symbolic partition against the concrete engine, per junction crossing.

For each piece of the partition of a few deep staircases, the symbolic run of the
partition (:func:`~solver.symbolic.run_symbolic` on the piece) is timed against the
step-by-step concrete engine (``accelerate=False``: for a rational slope the walk in
scaled integers of :mod:`solver.engine.scaled`) at the piece's midpoint: the same
trajectory, so the same crossings.  ``affine_us_per_crossing`` is the generic path, the
engine itself run on :class:`~solver.symbolic.Affine` heights (what the partition did
before ``run_symbolic``).  Interleaved rounds, medians of
``ROUNDS``, CPU time (``time.process_time``).  The issue's goal: a ratio within 2.
``default_us_per_crossing`` is ``run`` as served (for an irrational slope the walks on
pairs of integers of :mod:`solver.engine.pairs` and :mod:`solver.engine.scaled`), and
``ratio_to_default`` the symbolic run against it.
"""

from __future__ import annotations

import statistics
import time

import sympy

from bench.common import report, staircase
from solver.engine import EntranceStart, run
from solver.numbers.exact import as_number, from_sympy
from solver.partition import partition
from solver.symbolic import Affine, Validity, run_symbolic

ROUNDS = 5
_clock = time.process_time

CASES = [
    ("staircase(100, 2..6) 7/5", staircase(100, low=2, high=6, seed=3), sympy.Rational(7, 5)),
    ("staircase(100, 2..6) 5/3", staircase(100, low=2, high=6, seed=3), sympy.Rational(5, 3)),
    ("staircase(200, 2..6) 3/7", staircase(200, low=2, high=6, seed=5), sympy.Rational(3, 7)),
    ("staircase(50, 2..6) sqrt(2)", staircase(50, low=2, high=6, seed=3), sympy.sqrt(2)),
    ("staircase(50, 2..6) 2**(1/3)", staircase(50, low=2, high=6, seed=3),
     2 ** sympy.Rational(1, 3)),
]


def _pieces(chain, slope):  # type: ignore[no-untyped-def]
    p = partition(chain, slope, "up", budget=20_000)
    return [(lo, hi) for lo, hi, _d in p.fine[0]]


def _affine(chain, slope, field, pieces) -> int:  # type: ignore[no-untyped-def]
    zero, one = as_number(0, field), as_number(1, field)
    crossings = 0
    for lo, hi in pieces:
        t = Affine(zero, one, Validity((lo + hi) / 2, lo, hi))
        crossings += run(chain, EntranceStart(t, slope, "up"), budget=20_000).crossings
    return crossings


def _symbolic(chain, slope, field, pieces) -> int:  # type: ignore[no-untyped-def]
    crossings = 0
    for lo, hi in pieces:
        validity = Validity((lo + hi) / 2, lo, hi)
        crossings += run_symbolic(chain, validity, slope, "up", budget=20_000).crossings
    return crossings


def _concrete(chain, slope, pieces, accelerate=False) -> int:  # type: ignore[no-untyped-def]
    crossings = 0
    for lo, hi in pieces:
        start = EntranceStart((lo + hi) / 2, slope, "up")
        crossings += run(chain, start, budget=20_000, accelerate=accelerate).crossings
    return crossings


def _rows() -> list[dict[str, object]]:
    rows = []
    for name, chain, expr in CASES:
        slope, field = from_sympy(expr)
        pieces = _pieces(chain, slope)
        sym: list[float] = []
        aff: list[float] = []
        con: list[float] = []
        whole: list[float] = []
        default: list[float] = []
        for _ in range(ROUNDS):  # interleaved: symbolic, concrete, whole partition, ...
            t0 = _clock()
            n_sym = _symbolic(chain, slope, field, pieces)
            t1 = _clock()
            n_con = _concrete(chain, slope, pieces)
            t2 = _clock()
            partition(chain, slope, "up", budget=20_000)
            t3 = _clock()
            n_aff = _affine(chain, slope, field, pieces)
            t4 = _clock()
            n_def = _concrete(chain, slope, pieces, accelerate=None)
            t5 = _clock()
            assert n_sym == n_con == n_aff == n_def, (name, n_sym, n_con, n_aff, n_def)
            default.append(1e6 * (t5 - t4) / max(1, n_def))
            aff.append(1e6 * (t4 - t3) / max(1, n_aff))
            sym.append(1e6 * (t1 - t0) / max(1, n_sym))
            con.append(1e6 * (t2 - t1) / max(1, n_con))
            whole.append(t3 - t2)
        rows.append({"case": name, "pieces": len(pieces), "crossings": n_sym,
                     "symbolic_us_per_crossing": statistics.median(sym),
                     "concrete_us_per_crossing": statistics.median(con),
                     "affine_us_per_crossing": statistics.median(aff),
                     "ratio": statistics.median(s / c for s, c in zip(sym, con)),
                     "default_us_per_crossing": statistics.median(default),
                     "ratio_to_default": statistics.median(
                         s / c for s, c in zip(sym, default)),
                     "partition_seconds": statistics.median(whole)})
    return rows


def main() -> None:
    report("symbolic_partition", _rows())


if __name__ == "__main__":
    main()
