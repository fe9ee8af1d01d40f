"""Certificates: how many emitted certificates the independent checker accepts, how many
corruptions of each kind it rejects, and what checking costs.

``python -m bench certificates [N]`` (default 3000 rational + 300 surd answers, larger
chains than the unit test: lengths up to 5 with thirds, slopes p/q with p, q <= 5).
Writes bench/results/certificates.json.
"""

from __future__ import annotations

import random
import sys
import time

import certcheck
from bench.common import report
from tests.certs import MUTATIONS, answer_for, mutate, random_spec


def _run(n: int, surd_rate: float, seed: int) -> dict[str, object]:
    rng = random.Random(seed)
    row: dict[str, object] = {"answers": n, "surd_rate": surd_rate}
    accepted, entries, emit_s, check_s, reasons = 0, 0, 0.0, 0.0, {}
    good = []
    for _ in range(n):
        t = time.perf_counter()
        a = answer_for(random_spec(rng, surd_rate=surd_rate))
        emit_s += time.perf_counter() - t
        t = time.perf_counter()
        r = certcheck.check(a)
        check_s += time.perf_counter() - t
        entries += len(a["certificate"]["cover"])
        if r.accepted:
            accepted += 1
            good.append(a)
        else:
            key = r.reason.split(":")[0] + ": " + r.reason.split(": ")[-1][:60]
            reasons[key] = reasons.get(key, 0) + 1
    row.update(accepted=accepted, entries=entries, emit_s=round(emit_s, 2),
               check_s=round(check_s, 2), not_accepted=reasons)
    for kind in MUTATIONS:
        tried = rejected = 0
        for a in good:
            bad = mutate(a, kind, rng)
            if bad is None:
                continue
            tried += 1
            rejected += not certcheck.check(bad).accepted
        row[f"rejected_{kind}"] = f"{rejected}/{tried}"
    return row


def main() -> None:
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 3000
    report("certificates", [_run(n, 0.0, 11), _run(max(1, n // 10), 1.0, 12)])


if __name__ == "__main__":
    main()
