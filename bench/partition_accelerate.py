"""The partition on the accelerated engine against the step-by-step symbolic walk.

``partition(chain, 1/q)`` for ``q = 10**3 .. 10**9`` on chain A (lengths 4, 20, 22/7, 5, 6;
turns r, r, l, r) and two staircases (k = 100, lengths 2; k = 20, lengths 3/2, 3): the
pieces, the CPU milliseconds of the accelerated partition (``after``: each piece the
accelerated run at its representative replayed symbolically, solver/symbolic_replay.py)
and of the reference (``before``: ``accelerate=False``, the step-by-step walk, linear in
the crossings), whether the two partitions are equal (field by field, the fine cover
too), and per piece the most crossings, symbolic steps and top-level jumps of a replayed
run (``reference_pieces``: pieces given by the reference walk, runs too short to pay).

The reference (linear in ``q``) is run while ten times its time at ``q / 10`` stays under
a minute (``--reference``: ten minutes; chain A at ``1/10**6`` took 44.4 s); elsewhere
the row says ``not run``.
Times are CPU seconds (``time.process_time``), min of three runs for the accelerated
partition: the machine is shared.  ``python -m bench partition_accelerate`` runs it.

The irrational rows (chain A at ``sqrt(2)/10**e``, ``e = 4..9``, ``(1+sqrt(2))/10**5``,
``2**(1/3)/10**5``; the staircase k=30, lengths 3/2, 3, at ``sqrt(2)/10**3``) give the
accelerated partition's pieces, undecided pieces and CPU milliseconds, and the
reference's (``accelerate=False``, whose budget counts crossings: its pieces stop
``undecided`` at 10^5 crossings where the accelerated run's budget of exact steps
decides them), each once, at the default budget.
"""

from __future__ import annotations

import gc
import sys
import time
from typing import Any

import sympy
from gmpy2 import mpq

from bench.common import report
from solver.engine import DEFAULT_BUDGET, Decision, EntranceStart, Outcome, run
from solver.geometry import Chain
from solver.numbers.exact import Number, from_sympy
from solver.partition import cover, partition
from solver.symbolic import Validity
from solver.symbolic_replay import run_replayed

CHAIN_A = ([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)], ["right", "right", "left", "right"])


def _staircase(k: int, lengths: tuple[Any, ...]) -> Chain:
    turns = ["left" if j % 2 == 0 else "right" for j in range(k - 1)]
    return Chain.build([mpq(lengths[j % len(lengths)]) for j in range(k)], turns, "end")


def _chains() -> list[tuple[str, Chain]]:
    return [("chain A", Chain.build(*CHAIN_A, "end")),
            ("staircase k=100 L=2", _staircase(100, (2,))),
            ("staircase k=20 (3/2, 3)", _staircase(20, (mpq(3, 2), 3)))]


def _pieces(chain: Chain, slope: mpq) -> dict[str, int]:
    """The partition's cover once more, counting what each piece's run did."""
    most = {"crossings": 0, "symbolic_steps": 0, "jumps": 0, "reference_pieces": 0}

    def symbolic(validity: Validity) -> Decision:
        stats: dict[str, int] = {}
        d = run_replayed(chain, validity, slope, "up", budget=DEFAULT_BUDGET, stats=stats)
        most["crossings"] = max(most["crossings"], d.crossings)
        if stats["reference"]:
            most["reference_pieces"] += 1
        else:
            most["symbolic_steps"] = max(most["symbolic_steps"], stats["symbolic_steps"])
            most["jumps"] = max(most["jumps"], stats["jumps"])
        return d

    cover(mpq(0), mpq(1), symbolic, lambda y0: run(chain, EntranceStart(y0, slope, "up")))
    return most


def _rows(full: bool) -> list[dict[str, Any]]:
    rows = []
    limit = 600.0 if full else 60.0      # seconds the reference may be predicted to take
    for name, chain in _chains():
        predicted = 0.0
        for e in (3, 4, 5, 6, 7, 8, 9):
            slope = mpq(1, 10**e)
            best = None
            for _ in range(3):
                t = time.process_time()
                fast = partition(chain, slope)
                spent = time.process_time() - t
                best = spent if best is None else min(best, spent)
            row: dict[str, Any] = {"chain": name, "slope": f"1/10^{e}", "pieces": fast.pieces,
                                   "after_ms": round(1000 * best, 1)}
            if predicted < limit:
                t = time.process_time()
                ref = partition(chain, slope, accelerate=False)
                spent = time.process_time() - t
                predicted = 10 * spent
                row["before_ms"] = round(1000 * spent, 1)
                row["equal"] = (ref.intervals, ref.points, ref.measure, ref.pieces,
                                ref.fine) == (fast.intervals, fast.points, fast.measure,
                                              fast.pieces, fast.fine)
                del ref     # its flat itineraries are freed here, not in the next timing
                gc.collect()
            else:
                row["before_ms"] = f"not run (about {predicted:.0f} s)"
                row["equal"] = "-"
                predicted *= 10
            row.update(_pieces(chain, slope))
            rows.append(row)
    return rows


def _surds() -> list[tuple[str, Chain, str, Number]]:
    a = Chain.build(*CHAIN_A, "end")
    two = sympy.sqrt(2)
    cases: list[tuple[str, Chain, str, Any]] = [
        ("chain A", a, f"sqrt(2)/10^{e}", two / 10**e) for e in range(4, 10)]
    cases += [("chain A", a, "(1+sqrt(2))/10^5", (1 + two) / 10**5),
              ("chain A", a, "2**(1/3)/10^5", sympy.cbrt(2) / 10**5),
              ("staircase k=30 (3/2, 3)", _staircase(30, (mpq(3, 2), 3)), "sqrt(2)/10^3",
               two / 10**3)]
    return [(name, chain, label, from_sympy(s)[0]) for name, chain, label, s in cases]


def _undecided(p: Any) -> int:
    return sum(d.outcome is Outcome.UNDECIDED for _, _, d in p.fine[0])


def _surd_rows() -> list[dict[str, Any]]:
    rows = []
    for name, chain, label, slope in _surds():
        row: dict[str, Any] = {"chain": name, "slope": label}
        for key, accelerate in (("after", True), ("reference", False)):
            t = time.process_time()
            p = partition(chain, slope, accelerate=accelerate)
            row.update({f"{key}_pieces": p.pieces, f"{key}_undecided": _undecided(p),
                        f"{key}_ms": round(1000 * (time.process_time() - t), 1)})
            del p
            gc.collect()
        rows.append(row)
    return rows


def main() -> None:
    report("partition_accelerate", _rows("--reference" in sys.argv))
    report("partition_accelerate_algebraic", _surd_rows())


if __name__ == "__main__":
    main()
