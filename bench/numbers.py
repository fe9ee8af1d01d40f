"""Exact-number costs: floor and sign versus magnitude, irrational versus rational crossings.

* ``numbers_magnitude``: one floor and one hard sign (``x - floor(x) - 1/2``, whose two
  parts nearly cancel) of ``sqrt(2) * 10**e + 1/3`` and ``2**(1/3) * 10**e + 1/3`` for
  ``e = 0 .. 40``; the cost must not follow the size of the number.
* ``numbers_tiny_slope``: ``decide`` at slope ``sqrt(2)/10**30`` (a float guess is off
  by far more than one integer there), and ``[400,300,500] x 10**18`` at ``sqrt(2)``.
* ``numbers_crossing``: microseconds per junction crossing on one staircase family, for a
  rational slope and for ``sqrt(2)``, ``1+sqrt(2)``, ``2**(1/3)``, ``tan(pi/7)``
  (degree 6), ``1+3**(1/4)`` (degree 4), ``2**(1/3)+sqrt(3)`` (degree 6);
  interleaved rounds, medians of ``ROUNDS``.
* ``numbers_per_chain``: time of a 2-crossing decision on chains of k = 10 .. 10000
  segments (what a decision pays per chain rather than per crossing).
* ``numbers_decide``: a whole in-process ``decide`` (parse, field, run) for an irrational
  and a rational slope on the README chain.

Times are CPU time of this process (``time.process_time``), so that other work on a
shared machine slows the numbers less; the subprocess decides report wall time.
``PIPECHAIN_BENCH_MAX_E`` caps the magnitudes (for timing an old tree whose floor walks).
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import sympy
from gmpy2 import mpq

from bench.common import report, staircase, timed
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy

ROUNDS = 5
_clock = time.process_time
SLOPES: list[tuple[str, sympy.Expr]] = [
    ("7/5", sympy.Rational(7, 5)),
    ("sqrt(2)", sympy.sqrt(2)),
    ("1+sqrt(2)", 1 + sympy.sqrt(2)),
    ("2**(1/3)", 2 ** sympy.Rational(1, 3)),
    ("tan(pi/7)", sympy.tan(sympy.pi / 7)),          # degree 6
    ("1+3**(1/4)", 1 + 3 ** sympy.Rational(1, 4)),   # degree 4
    ("2**(1/3)+sqrt(3)", 2 ** sympy.Rational(1, 3) + sympy.sqrt(3)),  # degree 6
]


def _median_time(fn: Callable[[], Any], *, repeat: int = ROUNDS, inner: int = 200) -> float:
    samples = []
    for _ in range(repeat):
        t0 = _clock()
        for _ in range(inner):
            fn()
        samples.append((_clock() - t0) / inner)
    return statistics.median(samples)


def _magnitude_rows() -> list[dict[str, object]]:
    max_e = int(os.environ.get("PIPECHAIN_BENCH_MAX_E", "40"))
    rows = []
    for text, expr in (("sqrt(2)", sympy.sqrt(2)), ("2**(1/3)", 2 ** sympy.Rational(1, 3))):
        theta, _field = from_sympy(expr)
        for e in range(0, max_e + 1, 5):
            x = theta * 10**e + mpq(1, 3)
            n = math.floor(x)
            near = x - n - mpq(1, 2)
            rows.append({"generator": text, "magnitude": f"10^{e}",
                         "floor_us": 1e6 * _median_time(lambda x=x: math.floor(x)),
                         "sign_us": 1e6 * _median_time(lambda near=near: near.sign())})
    for text in ("sqrt(2)", "2**(1/3)"):
        mine = [r for r in rows if r["generator"] == text]
        for key in ("floor_us", "sign_us"):
            values = [float(r[key]) for r in mine]  # type: ignore[arg-type]
            rows.append({"generator": text, "magnitude": f"max/min {key}",
                         "floor_us": max(values) / min(values) if key == "floor_us" else None,
                         "sign_us": max(values) / min(values) if key == "sign_us" else None})
    return rows


_DECIDE = """
import json, sys, time
from solver.decide import decide
spec = json.loads(sys.argv[1])
t0 = time.perf_counter()
d = decide(spec)
print(json.dumps({"seconds": time.perf_counter() - t0, "outcome": d.outcome.value,
                  "crossings": d.crossings, "bounces": d.bounces}))
"""


def _decide_in_subprocess(spec: dict[str, Any], timeout: float) -> dict[str, object]:
    """One fresh-process decide, so a run that never returns is reported, not waited for."""
    import json

    try:
        out = subprocess.run([sys.executable, "-c", _DECIDE, json.dumps(spec)], check=True,
                             capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"seconds": None, "outcome": f"no answer within {timeout:g} s"}
    except subprocess.CalledProcessError as exc:
        return {"seconds": None, "outcome": f"error: {exc.stderr.strip().splitlines()[-1]}"}
    return json.loads(out.stdout)  # type: ignore[no-any-return]


def _tiny_slope_rows() -> list[dict[str, object]]:
    rows = []
    cases = [
        ("[5,3] right, slope sqrt(2)/10**30",
         {"chain": {"lengths": ["5", "3"], "turns": ["right"]},
          "start": {"y0": "1/3", "slope": "sqrt(2)/10**30"}}),
        ("[400,300,500]x10^18, slope sqrt(2)",
         {"chain": {"lengths": ["400" + "0" * 18, "300" + "0" * 18, "500" + "0" * 18],
                    "turns": ["right", "left"]},
          "start": {"y0": "1/3", "slope": "sqrt(2)"}}),
    ]
    for name, spec in cases:
        rows.append({"case": name, **_decide_in_subprocess(spec, timeout=30.0)})
    return rows


def _crossing_rows() -> list[dict[str, object]]:
    chain = staircase(200, low=2, high=40, seed=11)
    y0s = [mpq(j, 13) for j in range(1, 13)]
    batches = {}
    for text, expr in SLOPES:
        slope, field = from_sympy(expr)
        starts = [EntranceStart(as_number(y0, field), slope, "up") for y0 in y0s]
        batches[text] = starts
    samples: dict[str, list[float]] = {t: [] for t, _ in SLOPES}
    crossings: dict[str, int] = {}
    for _ in range(ROUNDS):  # interleaved: each round times every slope once
        for text, starts in batches.items():
            t0 = _clock()
            decisions = [run(chain, s, budget=100_000) for s in starts]
            dt = _clock() - t0
            crossings[text] = sum(d.crossings for d in decisions)
            samples[text].append(1e6 * dt / max(1, crossings[text]))
    base = statistics.median(samples[SLOPES[0][0]])
    return [{"slope": t, "crossings": crossings[t], "us_per_crossing": statistics.median(s),
             "ratio_to_rational": statistics.median(s) / base} for t, s in samples.items()]


def _chain_with_prefix(k: int) -> Chain:
    """[2, 2] then k - 2 segments of lengths n/7: a 2-crossing trajectory ignores the tail."""
    tail = staircase(max(1, k - 2), low=2, high=50, seed=5).lengths
    lengths = [mpq(2), mpq(2)] + [mpq(int(x) * 7 + j % 6 + 1, 7) for j, x in enumerate(tail)]
    turns = ["left" if i % 2 == 0 else "right" for i in range(len(lengths) - 1)]
    return Chain.build(lengths[:k], turns[:k - 1], "end")


def _per_chain_rows() -> list[dict[str, object]]:
    rows = []
    root, field = from_sympy(sympy.sqrt(2) / 2)
    starts = {"2/3": EntranceStart(mpq(1, 3), mpq(2, 3), "up"),  # returned after 2 crossings
              "sqrt(2)/2": EntranceStart(as_number(mpq(1, 2), field), root, "up")}
    for k in (10, 100, 1000, 10000):
        chain = _chain_with_prefix(k)
        for text, start in starts.items():
            d = run(chain, start)
            seconds = _median_time(lambda chain=chain, start=start: run(chain, start), inner=50)
            rows.append({"k": k, "slope": text, "outcome": d.outcome.value,
                         "crossings": d.crossings, "us_per_decision": 1e6 * seconds})
    return rows


def _decide_rows() -> list[dict[str, object]]:
    from solver.decide import decide

    rows = []
    chain = {"lengths": ["5", "3"], "turns": ["right"], "exit": "end"}
    specs = {t: {"chain": chain, "start": {"y0": "1/3", "slope": t, "heading": "up"}}
             for t in ("3/2", "sqrt(2)", "1+sqrt(2)", "2**(1/3)")}
    for spec in specs.values():
        decide(spec)  # warm: the first decide of a slope builds its field
    times: dict[str, list[float]] = {t: [] for t in specs}
    for _ in range(ROUNDS):
        for t, spec in specs.items():
            times[t].append(_median_time(lambda spec=spec: decide(spec), repeat=1, inner=100))
    base = statistics.median(times["3/2"])
    for t, samples in times.items():
        m = statistics.median(samples)
        rows.append({"slope": t, "us_per_decide": 1e6 * m, "ratio_to_rational": m / base})
    return rows


def main() -> None:
    report("numbers_magnitude", _magnitude_rows())
    report("numbers_tiny_slope", _tiny_slope_rows())
    report("numbers_crossing", _crossing_rows())
    report("numbers_per_chain", _per_chain_rows())
    report("numbers_decide", _decide_rows())


__all__ = ["main", "timed"]

if __name__ == "__main__":
    main()
