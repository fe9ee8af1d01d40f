"""Certificate size against the crossing count: chain A at slopes 1/q, q = 301 .. 30001.

``python -m bench certificate_size [Q ...]`` (default 301 3001 30001).  Per slope: the
steps of the certificate's entries (they grow like ``q``), its compact JSON bytes with
the steps plain (format /1) and as sent (format /2: compressed; /3 where a run jumps,
its jumps walked for the plain count), the time to emit it
(partition and certificate) and the independent check's time.  Writes
bench/results/certificate_size.json.
"""

from __future__ import annotations

import json
import sys
import time
from typing import Any

from gmpy2 import mpq

import certcheck
from bench.common import report
from certcheck.steps import steps_of
from solver.certificate import certificate
from solver.geometry import Chain
from solver.partition import partition, partition_json

CHAIN_A = {"lengths": ["4", "20/1", "22/7", "30/6", "6"],
           "turns": ["right", "right", "left", "right"], "exit": "end"}


def _bytes(x: Any) -> int:
    return len(json.dumps(x, separators=(",", ":")))


def _row(q: int) -> dict[str, object]:
    chain = Chain.build([mpq(x) for x in CHAIN_A["lengths"]], CHAIN_A["turns"], "end")
    t = time.perf_counter()
    p = partition(chain, mpq(1, q), "up")
    cert = certificate(chain, mpq(1, q), "up", p)
    emit_s = time.perf_counter() - t
    plain = {**cert, "cover": [
        {**e, "steps": list(steps_of(e["steps"], compressed=True, jumps=True))}
        for e in cert["cover"]]}
    answer = json.loads(json.dumps({**partition_json(p, certificate=cert), "spec": {
        "chain": CHAIN_A, "start": {"slope": f"1/{q}", "heading": "up"}}}))
    t = time.perf_counter()
    result = certcheck.check(answer)
    return {"slope": f"1/{q}", "steps": sum(len(e["steps"]) for e in plain["cover"]),
            "plain_bytes": _bytes(plain), "sent_bytes": _bytes(cert),
            "emit_s": round(emit_s, 2), "check_s": round(time.perf_counter() - t, 2),
            "accepted": result.accepted}


def main() -> None:
    qs = [int(x) for x in sys.argv[2:]] or [301, 3001, 30001]
    report("certificate_size", [_row(q) for q in qs])


if __name__ == "__main__":
    main()
