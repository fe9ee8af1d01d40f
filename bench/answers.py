"""Answer sizes: the run form alone against the run or rule form chosen (shared blocks).

* ``answers_cases``: the seven cases of issue 12 (bench/accelerate.py's ``_cases``);
* ``answers_algebraic``: the slopes ``sqrt(2)``, ``1+sqrt(2)``, ``2**(1/3)``, ``tan(pi/7)``,
  their inverses and their hundredths on the two staircases and the zigzag of
  bench/accelerate.py, k = 10 .. 8000, from y0 = 1/2 and 1/3 (the largest of the two).

``runs_bytes`` is the decision's compact JSON with the itinerary in run form only (the
answer before shared blocks), ``answer_bytes`` the answer as sent (``decision_json``:
rules when they make it smaller, docs/model.md, "A long itinerary").  ``decide_s`` is the
CPU time of the decision (``run``), ``blocks_s`` the time :func:`itinerary_json` takes (the
compression and the choice, or the run form), ``ratio`` the second over the first, and
``runs_s`` the time the run form alone took to write (``runs_json``, what the answer cost
before shared blocks, without dumping its bytes).
A short itinerary (at most 10,000 legs) is sent as a plain list: both sizes are then equal.

``python -m bench answers`` runs it.
"""

from __future__ import annotations

import json
import time
from typing import Any

from gmpy2 import mpq

from bench.accelerate import ALGEBRAIC, _cases, _staircase, _start, _zigzag
from bench.common import report
from solver.answer import decision_json
from solver.engine import Decision, run
from solver.engine.blocks import itinerary_json
from solver.engine.itinerary import Itinerary
from solver.geometry import Chain


def _compact(value: Any) -> int:
    return len(json.dumps(value, separators=(",", ":")))


def _measure(chain: Chain, start: Any) -> dict[str, Any]:
    t0 = time.process_time()
    d: Decision = run(chain, start)
    decide_s = time.process_time() - t0
    answer = decision_json(d)
    runs_bytes = answer_bytes = _compact(answer)
    blocks_s = runs_s = 0.0
    if isinstance(d.itinerary, Itinerary):
        t0 = time.process_time()
        itinerary_json(d.itinerary)
        blocks_s = time.process_time() - t0
        t0 = time.process_time()
        runs = d.itinerary.runs_json()
        runs_s = time.process_time() - t0
        plain = {**answer, "itinerary_runs": runs}
        plain.pop("itinerary_rules", None)
        runs_bytes = _compact(plain)
    return {"outcome": d.outcome.value, "legs": len(d.itinerary), "runs_bytes": runs_bytes,
            "answer_bytes": answer_bytes, "rules": len(answer.get("itinerary_rules", ())),
            "decide_s": decide_s, "blocks_s": blocks_s, "runs_s": runs_s,
            "ratio": blocks_s / decide_s if decide_s else None}


def _case_rows() -> list[dict[str, Any]]:
    rows = []
    for name, chain, start, _skip in _cases():
        chain.local_vertices  # noqa: B018  (geometry set-up, cached, not the engine's cost)
        rows.append({"case": name, **_measure(chain, start)})
    return rows


def _algebraic_rows() -> list[dict[str, Any]]:
    families = [("staircase 3/2,3", lambda k: _staircase(k, (mpq(3, 2), mpq(3)))),
                ("staircase 5/2,3/2", lambda k: _staircase(k, (mpq(5, 2), mpq(3, 2)))),
                ("zigzag L=2 llrr", _zigzag)]
    rows = []
    for text in [t for s in ALGEBRAIC for t in (s, f"1/({s})", f"({s})/100")]:
        for family, build in families:
            for k in (10, 100, 1000, 8000):
                chain = build(k)
                chain.local_vertices  # noqa: B018
                got = [_measure(chain, _start(y0, text)) for y0 in (mpq(1, 2), mpq(1, 3))]
                big = max(got, key=lambda r: r["runs_bytes"])
                decide_s = sum(r["decide_s"] for r in got)
                blocks_s = sum(r["blocks_s"] for r in got)
                rows.append({"slope": text, "chain": family, "k": k, "legs": big["legs"],
                             "runs_bytes": big["runs_bytes"],
                             "answer_bytes": big["answer_bytes"], "rules": big["rules"],
                             "decide_s": decide_s, "blocks_s": blocks_s,
                             "runs_s": sum(r["runs_s"] for r in got),
                             "ratio": blocks_s / decide_s if decide_s else None})
    return rows


def main() -> None:
    report("answers_cases", _case_rows())
    rows = _algebraic_rows()
    report("answers_algebraic", rows)
    long = [r for r in rows if r["runs_bytes"] != r["answer_bytes"]]
    report("answers_algebraic_summary", [{
        "rows": len(rows), "rows_with_rules": len(long),
        "largest_runs_bytes": max(r["runs_bytes"] for r in rows),
        "largest_answer_bytes": max(r["answer_bytes"] for r in rows),
        "decide_s": sum(r["decide_s"] for r in rows),
        "blocks_s": sum(r["blocks_s"] for r in rows),
        "runs_s": sum(r["runs_s"] for r in rows),
        "worst_ratio": max((r["ratio"] or 0) for r in rows)}])


if __name__ == "__main__":
    main()
