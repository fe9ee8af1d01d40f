"""Jumping over repeated crossings: the step-by-step engine against the accelerated one.

* ``accelerate_cases``: the seven cases of the acceleration issue (time, exact engine
  steps, jumps, answer size in bytes of JSON); the reference is skipped where it would
  take minutes (the row says "not run, > N s", N from an earlier measurement);
* ``accelerate_growth``: chain A with slope ``1/q``, ``q = 10 .. 10**12`` (``ratio``: the
  time over the time at ``q / 1000``; the target is at most 3).
* ``accelerate_algebraic``: the slopes ``sqrt(2)``, ``1+sqrt(2)``, ``2**(1/3)``,
  ``tan(pi/7)``, their inverses and their hundredths on two staircases (lengths 3/2, 3
  and 5/2, 3/2) and a zigzag (lengths 2, turns l, l, r, r) of k = 10 .. 8000 segments,
  from y0 = 1/2 and 1/3, at the default budget: how many are ``undecided`` (the target
  is none), the most ``work`` (what the budget counts: docs/model.md, "The budget"),
  the most exact ``steps`` (probes too) and the CPU time per decision.  ``work`` is at
  most the crossings, so ``reference_undecided`` (``--reference``: the step-by-step
  engine at the same budget, where a step is a crossing) is at least ``undecided``.
* ``accelerate_handback``: four chains where the ``2**14`` rule hands a short run over
  to the accelerated engine early: its time against the scaled walk alone (``ratio``),
  and how often it gave a stretch back to the walk (``rescaled``).
* ``growth`` rows also give ``steps_ratio``, the exact steps over those at ``q / 1000``
  (what the time ratio measures, without the machine's noise).

Times are CPU seconds (``time.process_time``): the machine is shared.  The counts are
those of the run timed (``run(..., stats=)``): a rational start's accelerated engine
resumes the scaled walk's first crossings, which are no exact steps; ``rescaled``
counts the stretches it gave back to that walk.  ``nested`` counts
the jumps over patterns that themselves hold jumps, ``known`` the jumps over a pattern
jumped over before, tried at once (``solver/engine/accelerate/known.py``, "Known patterns"),
``moved`` the jumps over a pattern that brings the state back to itself further along a
periodic chain, after one repetition ("Moved patterns"), ``paired`` (``max_paired``) the
crossings walked on pairs of integers where an irrational run's jumps did not pay
("Giving back"), ``max_passes`` the learnt maps of whole passes taken along a periodic
chain (``solver/engine/memo.py``, "Passes").

``python -m bench accelerate`` runs it; ``--reference`` also runs the references that take
under a minute.
"""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from typing import Any

import sympy
from gmpy2 import mpq

from bench.common import report
from solver.answer import decision_json
from solver.engine import DEFAULT_BUDGET, EntranceStart, run
from solver.engine.accelerate import run_accelerated
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy

CHAIN_A = ([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)], ["right", "right", "left", "right"])


def _staircase(k: int, lengths: tuple[Any, ...]) -> Chain:
    turns = ["left" if j % 2 == 0 else "right" for j in range(k - 1)]
    return Chain.build([mpq(lengths[j % len(lengths)]) for j in range(k)], turns, "end")


def _start(y0: mpq, slope: str) -> EntranceStart:
    s, field = from_sympy(sympy.sympify(slope))
    return EntranceStart(as_number(y0, field), s, "up")


def _cases() -> list[tuple[str, Chain, EntranceStart, float | None]]:
    """(name, chain, start, skip_reference_seconds or None to run the reference)."""
    chain_a = Chain.build(*CHAIN_A, "end")
    stair = _staircase(100, (2,))
    return [
        ("staircase k=100 L=2, 1/1000", stair, _start(mpq(1, 3), "1/1000"), None),
        ("staircase k=100 L=2, 1/10000", stair, _start(mpq(1, 3), "1/10000"), None),
        ("chain A, 1/612028", chain_a, _start(mpq(63, 1000), "1/612028"), None),
        ("chain A, 1/6120280", chain_a, _start(mpq(63, 1000), "1/6120280"), 120.0),
        ("zigzag k=1000 L=2, 1/10^6", _staircase(1000, (2,)), _start(mpq(1, 3), "1/1000000"),
         600.0),
        ("sqrt(2) staircase k=8000 (3/2, 3), y0 1/2", _staircase(8000, (mpq(3, 2), 3)),
         _start(mpq(1, 2), "sqrt(2)"), None),
        ("2**(1/3) staircase k=8000 (5/2, 3/2), y0 1/2", _staircase(8000, (mpq(5, 2), mpq(3, 2))),
         _start(mpq(1, 2), "2**(1/3)"), None),
    ]


def timed(fn: Callable[[], Any], *, min_seconds: float = 0.5, max_runs: int = 10_000
          ) -> tuple[float, int, Any]:
    """CPU seconds per run of ``fn`` (repeated for at least ``min_seconds`` of CPU)."""
    runs, start, last = 0, time.process_time(), None
    while True:
        last = fn()
        runs += 1
        elapsed = time.process_time() - start
        if elapsed >= min_seconds or runs >= max_runs:
            return elapsed / runs, runs, last


def _size(d: Any) -> int:
    return len(json.dumps(decision_json(d)))


def _row(name: str, chain: Chain, start: EntranceStart, skip: float | None,
         full: bool) -> dict[str, Any]:
    chain.local_vertices  # noqa: B018  (geometry set-up, cached, not the engine's cost)
    stats: dict[str, int] = {}
    acc_s, _runs, d = timed(lambda: run(chain, start), min_seconds=0.3, max_runs=50)
    run(chain, start, stats=stats)     # the counts of the run timed (resumed after the walk)
    row: dict[str, Any] = {
        "case": name, "outcome": d.outcome.value, "crossings": d.crossings,
        "bounces": d.bounces, "accelerated_s": acc_s,
        "exact_steps": stats.get("steps", 0), "jumps": stats.get("jumps", 0),
        "nested": stats.get("nested", 0), "known": stats.get("known", 0),
        "moved": stats.get("moved", 0), "rescaled": stats.get("rescaled", 0),
        "paired": stats.get("paired", 0),
        "answer_bytes": _size(d),
    }
    if skip is not None and not (full and skip <= 60):
        row.update(reference_s=f"not run, > {skip:g} s", reference_bytes=None, speedup=None,
                   same=None)
        return row
    t0 = time.process_time()
    ref = run(chain, start, accelerate=False)
    ref_s = time.process_time() - t0
    same = (ref.outcome, ref.bounces, ref.at, ref.crossings, ref.period) == \
        (d.outcome, d.bounces, d.at, d.crossings, d.period) and tuple(d.itinerary) == ref.itinerary
    row.update(reference_s=ref_s, reference_bytes=_size(ref), speedup=ref_s / acc_s, same=same)
    return row


def _growth_rows() -> list[dict[str, Any]]:
    chain = Chain.build(*CHAIN_A, "end")
    rows: list[dict[str, Any]] = []
    for e in range(1, 13):
        start = EntranceStart(mpq(63, 1000), mpq(1, 10**e), "up")
        stats: dict[str, int] = {}
        seconds, _runs, d = timed(lambda start=start: run(chain, start), min_seconds=0.2,
                                  max_runs=20)
        run(chain, start, stats=stats)
        rows.append({"max(p,q)": f"10^{e}", "outcome": d.outcome.value,
                     "crossings": d.crossings, "accelerated_s": seconds,
                     "exact_steps": stats.get("steps", 0), "jumps": stats.get("jumps", 0),
                     "nested": stats.get("nested", 0), "known": stats.get("known", 0),
                     "answer_bytes": _size(d),
                     "ratio": seconds / rows[e - 4]["accelerated_s"] if e > 3 else None,
                     # q = 10 is all scaled walk: no exact step, so no ratio
                     "steps_ratio": stats.get("steps", 0) / rows[e - 4]["exact_steps"]
                     if e > 3 and rows[e - 4]["exact_steps"] else None})
    return rows


# chains where the 2**14 rule (solver/engine/run.py, _first_crossings) predicts a long run
# that is not: the accelerated engine gives stretches back to the scaled walk (_Rescale)
HANDBACK = [
    (["46", "18", "80/11", "37/7", "50/7"], ["right", "right", "left", "right"], "31/99",
     "7/4099"),
    (["49", "37", "67/11", "24/7", "24/11"], ["left"] * 4, "26/33", "3/4099"),
    (["42/11", "58", "11", "5", "18"], ["right", "left", "right", "left"], "13/99", "2/4099"),
    (["75", "17", "60/7", "60", "46/3", "60/11", "10", "74/3"],
     ["left", "left", "right", "right", "right", "right", "left"], "7/11", "3/4099"),
]


def _handback_rows() -> list[dict[str, Any]]:
    """The accelerated run against the scaled walk alone (``reference_s``) on HANDBACK."""
    rows: list[dict[str, Any]] = []
    for lengths, turns, y0, slope in HANDBACK:
        chain = Chain.build([mpq(x) for x in lengths], turns, "end")
        start = EntranceStart(mpq(y0), mpq(slope), "up")
        chain.local_vertices  # noqa: B018  (geometry set-up, not the engine's cost)
        stats: dict[str, int] = {}
        run(chain, start, stats=stats)
        acc_s, _runs, d = timed(lambda c=chain, s=start: run(c, s), min_seconds=0.2,
                                max_runs=50)
        ref_s, _runs, _ref = timed(lambda c=chain, s=start: run(c, s, accelerate=False),
                                   min_seconds=0.2, max_runs=50)
        rows.append({"chain": " ".join(lengths), "slope": slope, "crossings": d.crossings,
                     "accelerated_s": acc_s, "reference_s": ref_s, "ratio": acc_s / ref_s,
                     "exact_steps": stats.get("steps", 0), "jumps": stats.get("jumps", 0),
                     "rescaled": stats.get("rescaled", 0)})
    return rows


ALGEBRAIC = ["sqrt(2)", "1+sqrt(2)", "2**(1/3)", "tan(pi/7)"]


def _zigzag(k: int) -> Chain:
    turns = ["left" if j % 4 < 2 else "right" for j in range(k - 1)]
    return Chain.build([mpq(2)] * k, turns, "end")


def _algebraic_rows(full: bool) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    families: list[tuple[str, Callable[[int], Chain]]] = [
        ("staircase 3/2,3", lambda k: _staircase(k, (mpq(3, 2), mpq(3)))),
        ("staircase 5/2,3/2", lambda k: _staircase(k, (mpq(5, 2), mpq(3, 2)))),
        ("zigzag L=2 llrr", _zigzag)]
    for text in [t for s in ALGEBRAIC for t in (s, f"1/({s})", f"({s})/100")]:
        for family, build in families:
            for k in (10, 100, 1000, 8000):
                chain = build(k)
                chain.local_vertices  # noqa: B018  (geometry set-up, not the engine's cost)
                undecided, ref_undecided, seconds, crossings, work, steps = 0, 0, [], 0, 0, 0
                paired = passes = 0
                for y0 in (mpq(1, 2), mpq(1, 3)):
                    start = _start(y0, text)
                    stats: dict[str, int] = {}
                    t0 = time.process_time()
                    d = run_accelerated(chain, start, budget=DEFAULT_BUDGET, trace_cap=None,
                                        stats=stats)
                    seconds.append(time.process_time() - t0)
                    undecided += d.outcome.value == "undecided"
                    crossings = max(crossings, d.crossings)
                    work = max(work, stats["work"])
                    steps = max(steps, stats["steps"])
                    paired = max(paired, stats.get("paired", 0))
                    passes = max(passes, stats.get("passes", 0))
                    if full:
                        ref = run(chain, start, accelerate=False)
                        ref_undecided += ref.outcome.value == "undecided"
                rows.append({"slope": text, "chain": family, "k": k, "decisions": len(seconds),
                             "undecided": undecided,
                             "reference_undecided": ref_undecided if full else "not run",
                             "max_crossings": crossings, "max_work": work,
                             "max_steps": steps, "max_paired": paired, "max_passes": passes,
                             "mean_s": sum(seconds) / len(seconds), "max_s": max(seconds)})
    return rows


def main(full: bool = False) -> None:
    full = full or "--reference" in sys.argv
    report("accelerate_cases", [_row(*c, full) for c in _cases()])
    report("accelerate_growth", _growth_rows())
    report("accelerate_handback", _handback_rows())
    report("accelerate_algebraic", _algebraic_rows(full))


if __name__ == "__main__":
    main()
