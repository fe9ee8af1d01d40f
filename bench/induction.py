"""The decision by induction (:mod:`solver.engine.induction`) against the accelerated engine.

:func:`~solver.engine.induction.decide.decide` induces the crossing map of a window of
segments onto its gaps; its exact steps are the induction's Zorich ``batches``.  Each row
gives the deterministic counts of the decision (``labels`` of the crossing map,
``batches``, ``rauzy`` steps, the last ``window``, the run's ``crossings``) and CPU times
(``time.process_time``, the best of a few runs):

* ``decide_s``: cold, both caches cleared before each run (:func:`clear`);
* ``warm_s``: a second start at the same slope (``y0`` moved, :func:`warm_start`), the
  induced map cached: one induced map answers every height at once;
* ``run_s``: the engine as served (:func:`solver.engine.run`, accelerated).

``agree`` is whether the decision's outcome, crossings, bounces and ``at`` equal
``run()``'s (None where the induction declined or either side ran late).  A disagreement
is a bug: it is printed loudly to stderr and collected in ``induction_disagreements``.

Reports (``bench/results/induction_*.json``):

* ``induction_growth`` (issue 12: "time grows at most 3x per factor of 1,000 of
  ``max(p, q)``"): chain A (``y0 = 63/1000``), the staircase ``k = 100``, ``L = 2``
  (``y0 = 1/3``) and the chains of ``bench/step_growth.py``'s families at slope
  ``1/10**e``.  ``decide_ratio`` and ``run_ratio`` are the times over the times at
  ``q / 1000``, ``batches_ratio`` the same for the batches; ``per_label_log`` is
  ``batches / (labels * log2(total / prefix))``, the batches against the scale of the
  interval exchange (its length over the gaps' measure);
* ``induction_cases``: the seven cases of ``bench/accelerate.py``;
* ``induction_worst``: the worst cases of ``bench/step_growth.py`` (its ``WORST``, the
  convergents of ``tan(pi/7)/10**4`` on the staircase ``(3/2, 3)`` of 1000 segments,
  ``F_n / (100 F_{n+1})`` there): the accelerated engine's exact steps (``pure``: the
  jumps alone, ``steps``: as served) against the induction's ``batches``;
* ``induction_algebraic``: the rows of ``bench/accelerate.py``'s ``accelerate_algebraic``
  (``g`` and ``g/100`` for ``g`` in ``sqrt(2)``, ``1+sqrt(2)``, ``2**(1/3)``,
  ``tan(pi/7)``; two staircases and a zigzag; ``y0`` 1/2 and 1/3): how many starts the
  induction ``decided``, ``declined`` (None) or ran ``late`` (past the row's CPU alarm),
  the most batches, the times;
* ``induction_rows``: the induction of one long window's crossing map with the rows as
  linked lists throughout (``lists_s``, :data:`~solver.engine.induction.rows.SWITCH`
  out of reach) and as served (``served_s``: lists, then trees once the batches' walks
  grow long), with the batches (equal on both, checked) and the labels: the zigzag
  ``k = 1000`` at ``1/10**6`` (short cycles: no switch) and the ``tan(pi/7)/100``
  staircase ``(5/2, 3/2)`` (cycles of thousands of labels) on windows of 256 and 1000;
* ``induction_disagreements``: every row whose decided answer is not ``run()``'s.

``python -m bench induction`` runs the bounded sweep (about six minutes of CPU, 4.5 GB; CPU alarms
of 10 s per side on a growth row, 20 s on a case, 15 s on a worst case, 5 s on an
algebraic start); ``--full`` goes to ``q = 10**12`` on every family, adds the families
of 8000 segments and raises the alarms to 60 s (120 s on a case).
"""

from __future__ import annotations

import json
import math
import sys
import time
from collections.abc import Callable
from typing import Any
from unittest.mock import patch

from gmpy2 import mpq

from bench import accelerate as acc
from bench import step_growth as sg
from bench.common import report
from solver.engine import DEFAULT_BUDGET, EntranceStart, run
from solver.engine.accelerate import run_accelerated
from solver.engine.induction import crossing_map as cm_module
from solver.engine.induction import decide as decide_module
from solver.engine.induction import iet as iet_module
from solver.engine.run import Decision
from solver.geometry import Chain

DISAGREEMENTS: list[dict[str, Any]] = []
"""The rows whose decided answer differs from ``run()``'s (reported at the end)."""


def clear() -> None:
    """Forget every crossing map and induced map (before each cold measurement)."""
    decide_module._induced.cache_clear()
    cm_module._cached.cache_clear()


def warm_start(start: EntranceStart) -> EntranceStart:
    """Another start at the same slope: ``y0`` moved by a third of the way to 1 or 0 (a
    different height, the same induced map)."""
    y0 = start.y0
    other = y0 + (1 - y0) / 3 if y0 < mpq(1, 2) else y0 - y0 / 3
    return EntranceStart(other, start.slope, start.heading)


def best_of(fn: Callable[[], Any], *, before: Callable[[], None] | None = None,
            runs: int = 3, enough: float = 1.0, tick: float = 0.05) -> tuple[float, Any]:
    """The least CPU seconds per call of ``fn`` over ``runs`` rounds, and the last result;
    one call only when it takes over ``enough`` seconds.  The CPU clock ticks coarsely
    here (4 ms), so a round repeats ``before(); fn()`` for at least ``tick`` seconds and
    divides (``before``, a cache clear, is counted: it costs microseconds)."""
    best, last = math.inf, None
    for _ in range(runs):
        calls, t0 = 0, time.process_time()
        while True:
            if before is not None:
                before()
            last = fn()
            calls += 1
            spent = time.process_time() - t0
            if spent >= tick:
                break
        best = min(best, spent / calls)
        if best > enough:
            break
    return best, last


def same(d: Decision, ref: Decision) -> bool:
    """Outcome, crossings, bounces and ``at``, exactly."""
    return (d.outcome, d.crossings, d.bounces, d.at) == \
        (ref.outcome, ref.crossings, ref.bounces, ref.at)


def _late(seconds: float, fn: Callable[[], Any]) -> tuple[bool, Any]:
    """``(False, fn())``, or ``(True, None)`` past ``seconds`` of CPU."""
    try:
        return False, sg._limited(seconds, fn)
    except sg._Late:
        return True, None


def measure(name: str, chain: Chain, start: EntranceStart, *, seconds: float,
            served: bool = True) -> dict[str, Any]:
    """One row (module docstring): the induction cold and warm, then ``run()``; each side
    under its own alarm of ``seconds`` of CPU."""
    chain.local_vertices  # noqa: B018  (geometry set-up, cached, not the engine's cost)
    stats: dict[str, int] = {}
    row: dict[str, Any] = {"case": name}
    late, got = _late(seconds, lambda: best_of(
        lambda: decide_module.decide(chain, start, stats=stats), before=clear))
    if late:
        row.update(decided="late", decide_s=f"> {seconds:g}")
        d = None
    else:
        decide_s, d = got
        counts = _counts(chain, start, stats)
        late, warm = _late(seconds, lambda: best_of(
            lambda: decide_module.decide(chain, warm_start(start))))
        warm_s = f"> {seconds:g}" if late else warm[0]
        row.update(decided="yes" if d is not None else "declined", **counts,
                   crossings=d.crossings if d is not None else None,
                   decide_s=decide_s, warm_s=warm_s)
    if served:
        late, got = _late(seconds, lambda: best_of(lambda: run(chain, start)))
        if late:
            row.update(run_s=f"> {seconds:g}", agree=None)
        else:
            run_s, ref = got
            row.update(outcome=ref.outcome.value, run_crossings=ref.crossings, run_s=run_s,
                       agree=None if d is None else same(d, ref))
            if d is not None and not row["agree"]:
                _disagree(name, chain, start, d, ref)
    return row


def _counts(chain: Chain, start: EntranceStart, stats: dict[str, int]) -> dict[str, Any]:
    """Labels, batches, Rauzy steps, window, and ``per_label_log`` (module docstring), read
    from the induced map of the last window (cached by the decision just made)."""
    got: dict[str, Any] = {k: stats.get(k) for k in ("labels", "batches", "rauzy", "window")}
    got["per_label_log"] = None
    if "window" in stats:
        entry = decide_module._induced(chain, start.slope, stats["window"],
                                       decide_module.BATCHES)
        if entry is not None:
            cm, _ = entry
            scale = math.log2(float(cm.iet.total / cm.prefix))
            if scale > 0:
                got["per_label_log"] = stats["batches"] / (stats["labels"] * scale)
    return got


def _disagree(name: str, chain: Chain, start: EntranceStart, d: Decision, ref: Decision
              ) -> None:
    entry = {"case": name, "y0": str(start.y0), "slope": str(start.slope), "k": chain.k,
             "induction": [d.outcome.value, d.crossings, d.bounces, str(d.at)],
             "run": [ref.outcome.value, ref.crossings, ref.bounces, str(ref.at)]}
    DISAGREEMENTS.append(entry)
    print("!!! DISAGREEMENT (a bug in the induction or the engine):",
          json.dumps(entry), file=sys.stderr, flush=True)


# --- sections -----------------------------------------------------------------------------

def growth_families(full: bool) -> list[tuple[str, sg.Spec]]:
    """Chain A, the staircase ``k = 100``, ``L = 2`` from ``y0 = 1/3``, and the families of
    ``bench/step_growth.py`` but chain A (listed first)."""
    return [("chain A", sg.CHAIN_A),
            ("staircase 2 k=100", sg._with(sg.STAIR2, k=100)),
            *((n, s) for n, s in sg._families(full) if n != "chain A")]


def _ratio(now: dict[str, Any], before: dict[str, Any] | None, key: str) -> float | None:
    """``now[key] / before[key]`` where both are numbers (None before a late row)."""
    if before is None:
        return None
    a, b = now.get(key), before.get(key)
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and b:
        return a / b
    return None


def growth_exponents(name: str, spec: sg.Spec, full: bool) -> list[int]:
    """``e`` of the slopes ``1/10**e``: 1 .. 12 with ``--full``; by default 1 .. 12 on
    chain A and the small staircase, 3, 6, 9 on the chains of 1000 segments (each ratio
    needs ``e - 3``), 1 .. 9 on the rest."""
    if full or name in ("chain A", "staircase 2 k=100"):
        return list(range(1, 13))
    return [3, 6, 9] if spec["k"] >= 1000 else list(range(1, 10))


def growth_rows(full: bool) -> list[dict[str, Any]]:
    """Each family at ``1/10**e`` (:func:`growth_exponents`), with the ratios to
    ``q / 1000``."""
    rows: list[dict[str, Any]] = []
    for name, spec in growth_families(full):
        family: dict[int, dict[str, Any]] = {}
        for e in growth_exponents(name, spec, full):
            s = sg._with(spec, slope=f"1/{10 ** e}")
            row = measure(name, sg.chain_of(s), sg.start_of(s), seconds=60.0 if full else 10.0)
            row = {"case": name, "q": f"10^{e}", **{k: v for k, v in row.items() if k != "case"}}
            family[e] = row
            before = family.get(e - 3)
            row.update(decide_ratio=_ratio(row, before, "decide_s"),
                       run_ratio=_ratio(row, before, "run_s"),
                       batches_ratio=_ratio(row, before, "batches"))
            print(json.dumps(row, default=str), flush=True)
            if row["decided"] == "late":
                break
        rows += family.values()
    return rows


def case_rows(full: bool) -> list[dict[str, Any]]:
    """The seven cases of ``bench/accelerate.py``: the induction cold against ``run()``."""
    rows = []
    for name, chain, start, _skip in acc._cases():
        row = measure(name, chain, start, seconds=120.0 if full else 20.0)
        if isinstance(row.get("decide_s"), float) and isinstance(row.get("run_s"), float):
            row["speedup"] = row["run_s"] / row["decide_s"]
        rows.append(row)
        print(json.dumps(row, default=str), flush=True)
    return rows


def worst_specs(full: bool) -> list[tuple[str, sg.Spec]]:
    """step_growth's ``WORST`` (the golden-tailed staircase, the hunt's chains), the
    convergents of ``tan(pi/7)/10**4`` (``#n``, the ``n``-th from ``q >= 10``; by default
    the first of each decade of ``q``) and ``F_n / (100 F_{n+1})`` on the staircase
    ``(3/2, 3)`` of 1000 segments."""
    top = 10 ** 12 if full else 10 ** 9
    stair = sg._with(sg.STAIR, k=1000)
    specs = [(f"worst {n} k={s['k']} {s['slope']}", s) for n, s in enumerate(sg.WORST)]
    convergents = list(enumerate(sg.convergents("tan(pi/7)/10**4", top)))
    if not full:        # the first of each decade of q
        convergents = [c for c, b in zip(convergents, [None, *convergents])
                       if b is None or c[1][0] != b[1][0]]
    specs += [(f"staircase 3/2,3 k=1000 tan(pi/7)/10^4 {label} #{n}",
               sg._with(stair, slope=slope)) for n, (label, slope) in convergents]
    specs += [(f"staircase 3/2,3 k=1000 {label}", sg._with(stair, slope=slope))
              for label, slope in sg.fibonacci(top)]
    return specs


def _engine_steps(chain: Chain, start: EntranceStart, seconds: float) -> dict[str, Any]:
    """The accelerated engine's exact steps: ``pure`` (:func:`run_accelerated` from the
    entrance, the jumps alone) and ``steps`` (``run()`` as served); None where late."""
    pure: dict[str, int] = {}
    served: dict[str, int] = {}
    late, _ = _late(seconds, lambda: run_accelerated(
        chain, start, budget=DEFAULT_BUDGET, trace_cap=None, stats=pure))
    if not late:
        _late(seconds, lambda: run(chain, start, stats=served))
    return {"pure": pure.get("steps"), "steps": served.get("steps")}


def worst_rows(full: bool) -> list[dict[str, Any]]:
    """Exact steps of the accelerated engine (``pure``, ``steps``) against ``batches``."""
    seconds = 60.0 if full else 15.0
    rows = []
    for name, spec in worst_specs(full):
        chain, start = sg.chain_of(spec), sg.start_of(spec)
        row = measure(name, chain, start, seconds=seconds)
        row.update(_engine_steps(chain, start, seconds))
        if isinstance(row.get("batches"), int) and row["pure"]:
            row["batches_per_pure"] = row["batches"] / row["pure"]
        rows.append(row)
        print(json.dumps(row, default=str), flush=True)
    return rows


ALGEBRAIC_FAMILIES: list[tuple[str, Callable[[int], Chain]]] = [
    ("staircase 3/2,3", lambda k: acc._staircase(k, (mpq(3, 2), mpq(3)))),
    ("staircase 5/2,3/2", lambda k: acc._staircase(k, (mpq(5, 2), mpq(3, 2)))),
    ("zigzag L=2 llrr", acc._zigzag)]


def algebraic_rows(full: bool) -> list[dict[str, Any]]:
    """``g`` and ``g/100`` on each family, ``k = 10 .. 1000`` (and 8000 with ``--full``
    where the row at 1000 finished): per (slope, family, k), the starts ``y0`` 1/2 and
    1/3 decided, declined or late (the alarm is per start and side), the most batches,
    the slowest cold decision and the slowest ``run()``."""
    seconds = 60.0 if full else 5.0
    rows: list[dict[str, Any]] = []
    for text in [t for g in acc.ALGEBRAIC for t in (g, f"({g})/100")]:
        for family, build in ALGEBRAIC_FAMILIES:
            for k in (10, 100, 1000, 8000) if full else (10, 100, 1000):
                chain = build(k)
                got = [measure(f"{text} {family} k={k}", chain, acc._start(y0, text),
                               seconds=seconds, served=True)
                       for y0 in (mpq(1, 2), mpq(1, 3))]
                times = [g["decide_s"] for g in got if isinstance(g["decide_s"], float)]
                runs = [g["run_s"] for g in got if isinstance(g["run_s"], float)]
                row = {"slope": text, "chain": family, "k": k,
                       "decided": sum(g["decided"] == "yes" for g in got),
                       "declined": sum(g["decided"] == "declined" for g in got),
                       "late": sum(g["decided"] == "late" for g in got),
                       "agree": all(g["agree"] is not False for g in got),
                       "max_batches": max((g.get("batches") or 0 for g in got), default=0),
                       "max_labels": max((g.get("labels") or 0 for g in got), default=0),
                       "max_window": max((g.get("window") or 0 for g in got), default=0),
                       "max_crossings": max((g.get("run_crossings") or 0 for g in got),
                                            default=0),
                       "max_decide_s": max(times) if times else None,
                       "max_warm_s": max((g["warm_s"] for g in got
                                          if isinstance(g.get("warm_s"), float)), default=None),
                       "max_run_s": max(runs) if runs else None}
                rows.append(row)
                print(json.dumps(row, default=str), flush=True)
                if row["late"]:
                    break       # longer chains would be later still
    return rows


def rows_rows(full: bool) -> list[dict[str, Any]]:
    """``induction_rows`` (module docstring): one induction, lists against served."""
    stair = acc._staircase(1000, (mpq(5, 2), mpq(3, 2)))
    cases = [("zigzag k=1000 L=2, 1/10^6, window 1000", acc._staircase(1000, (2,)),
              "1/1000000", 1000),
             ("tan(pi/7)/100 staircase 5/2,3/2, window 256", stair, "tan(pi/7)/100", 256),
             ("tan(pi/7)/100 staircase 5/2,3/2, window 1000", stair, "tan(pi/7)/100", 1000)]
    rows = []
    for name, chain, slope, window in cases:
        cm = cm_module.crossing_map(chain, acc._start(mpq(1, 2), slope).slope, window)
        row: dict[str, Any] = {"case": name, "labels": len(cm.letters)}
        got = {}
        for key, switch in (("lists", 10**9), ("served", iet_module.SWITCH)):
            with patch.object(iet_module, "SWITCH", switch):
                t0 = time.process_time()
                got[key] = iet_module.induce(cm.iet, cm.prefix)
                row[f"{key}_s"] = time.process_time() - t0
        if (got["lists"].steps, got["lists"].iet) != (got["served"].steps, got["served"].iet):
            raise AssertionError(f"{name}: the trees and the lists induce different maps")
        row.update(batches=got["served"].steps, rauzy=got["served"].rauzy)
        row["speedup"] = row["lists_s"] / row["served_s"]
        rows.append(row)
        print(json.dumps(row, default=str), flush=True)
        clear()
    return rows


def main(full: bool = False) -> None:
    full = full or "--full" in sys.argv
    DISAGREEMENTS.clear()
    report("induction_growth", growth_rows(full))
    report("induction_cases", case_rows(full))
    report("induction_worst", worst_rows(full))
    report("induction_algebraic", algebraic_rows(full))
    report("induction_rows", rows_rows(full))
    report("induction_disagreements", DISAGREEMENTS)
    if DISAGREEMENTS:
        print(f"!!! {len(DISAGREEMENTS)} DISAGREEMENTS with run(): see "
              "bench/results/induction_disagreements.json", file=sys.stderr, flush=True)


if __name__ == "__main__":
    main()
