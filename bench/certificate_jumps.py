"""Certificates that jump (format /3) against the plain walk (format /2).

``python -m bench certificate_jumps [--plain-up-to Q] [--only NAME]``: chain A (lengths 4,
20, 22/7, 5, 6; turns r, r, l, r) at slopes ``1/10**3 .. 1/10**9``; the staircases of
k = 100, 1000, 8000 segments of length 2 (turns l, r, l, r, ...) and the zigzag of 1000
(turns l, l, r, r, ...) at ``1/10**4 .. 1/10**6``, which climb in shifted jumps; and the
irrational slopes (``--only surd``): chain A at ``sqrt(2)/10**4 .. /10**9``,
``(1+sqrt(2))/10**4`` and ``2**(1/3)/10**4`` (degree 3: the checker answers
``unsupported``), and the staircases of lengths 3/2, 3 with k = 10 and 30 at
``sqrt(2)/10**3`` (at k = 30 the partition already leaves pieces undecided at its default
budget, so the certificate is ``unsupported``; k = 100 did not finish its partition in 4
minutes of CPU) (``--only``: the cases whose name starts so; ``bench/__main__`` also
reads the words as module names, so give ``staircase``, ``zigzag`` or ``surd``, not a
letter).  Per case: the partition's CPU time, the certificate's build time (CPU), its
compact JSON size, the checker's CPU time and verdict, for the certificate as emitted (/3
where a run jumps) and for the plain walk (/2, every step walked:
``solver.certificate.PLAIN_CROSSINGS`` lifted), which is built and checked only for a
rational slope ``1/q`` with ``q <= --plain-up-to`` (default 10**4: its check replays every
step, about ``0.67 * k * q`` crossings' worth).  Writes bench/results/certificate_jumps.json.

The irrational rows, before (main at 8ada86c: a ``Num`` on two Fractions, every jump's
block replayed twice, walked entries up to 4,096 crossings) and after (``Num`` on
integers, ``by``, 256 crossings at an irrational slope); CPU seconds on a machine loaded
6-11 on 2 cores, the two runs interleaved:

| case (CPU s)                 | pieces | before: build, bytes, check | after           |
|------------------------------|--------|-----------------------------|-----------------|
| chain A, sqrt(2)/10^4        | 21     | 2.34, 58,878, 24.2    | 2.14, 81,862, 2.1-2.5 |
| chain A, sqrt(2)/10^6 (b)    | 11     | 0.95, 27,664, 12.8    | 1.43, 47,597, 1.46    |
| chain A, (1+sqrt(2))/10^4    | 13     | 1.48, 21,243, 15.2    | 0.67, 37,039, 0.83    |
| chain A, 2**(1/3)/10^4       | 8      | 0.39, 7,695, unsupp.  | 0.28, 14,137, unsupp. |
| stair 3/2,3 k=10 sqrt(2)/10^3 | 20    | 3.11, 18,806, 51.7    | 0.51, 46,868, 0.46    |
| stair 3/2,3 k=30 sqrt(2)/10^3 | 56    | 9.45, 111,727, 107 (a) | 7.81, 201,742, 0 (a) |

(b) The partition's budget raised to 10^8.
(a) Undecided pieces at the default budget: ``unsupported``, found after 102 entries'
replays before, before any replay after.  Chain A at ``sqrt(2)/10^6`` and ``/10^9`` at the
default budget: undecided pieces too, before and after.  The ``by`` deltas cost 40-150 %
more bytes; the check at ``sqrt(2)/10^4`` replays 41,509 steps instead of 59,485.
Rational rows: chain A at 1/10^4 is checked in 0.21 s (0.31 before), at 1/10^9 in
0.34-0.38 s (0.46-0.80), the certificates byte for byte the same.
"""

from __future__ import annotations

import json
import sys
import time
from typing import Any

from gmpy2 import mpq

import certcheck
import solver.certificate
from bench.common import report
from solver.certificate import certificate
from solver.certified import spec_json
from solver.engine import DEFAULT_BUDGET
from solver.errors import LimitReached
from solver.geometry import Chain
from solver.numbers.exact import Algebraic, Number, from_sympy
from solver.partition import Partition, partition, partition_json
from solver.spec import parse_slope


def _periodic(k: int, motif: tuple[str, ...]) -> Chain:
    """``k`` segments of length 2 turning by ``motif`` over and over."""
    return Chain.build([mpq(2)] * k, [motif[j % len(motif)] for j in range(k - 1)], "end")


SURD_BUDGET = 10**8
"""The partition's budget in the row that raises it: at ``sqrt(2)/10**6`` chain A's pieces
need more engine work than the default 100,000 (``solver.engine.DEFAULT_BUDGET``), and
an undecided piece has no certificate."""


def _cases() -> list[tuple[str, Chain, str]]:
    chain_a = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                          ["right", "right", "left", "right"], "end")
    long = [(f"staircase k={k} L=2", _periodic(k, ("left", "right"))) for k in (100, 1000, 8000)]
    long.append(("zigzag llrr k=1000 L=2", _periodic(1000, ("left", "left", "right", "right"))))
    surd = [("surd chain A", chain_a, f"sqrt(2)/10**{e}") for e in (4, 6, 9)] + \
        [(f"surd chain A budget={SURD_BUDGET:.0e}", chain_a, "sqrt(2)/10**6")] + \
        [("surd chain A", chain_a, f"{s}/10**4") for s in ("(1+sqrt(2))", "2**(1/3)")] + \
        [(f"surd staircase k={k} L=3/2,3", _staircase(k), "sqrt(2)/10**3") for k in (10, 30)]
    return [("chain A", chain_a, f"1/10**{e}") for e in range(3, 10)] + \
        [(name, chain, f"1/10**{e}") for name, chain in long for e in range(4, 7)] + surd


def _staircase(k: int) -> Chain:
    """``k`` segments of lengths 3/2, 3, 3/2, ... turning left, right, left, ..."""
    return Chain.build([mpq(3, 2) if j % 2 == 0 else mpq(3) for j in range(k)],
                       ["left" if j % 2 == 0 else "right" for j in range(k - 1)], "end")


def _slope(text: str) -> Number:
    """The slope ``text`` as the solver reads a spec's (a rational, a surd, or an
    algebraic number by its minimal polynomial)."""
    slope, _ = parse_slope({"slope": text})
    return slope if isinstance(slope, (type(mpq(1)), Algebraic)) else from_sympy(slope)[0]


def _built(chain: Chain, slope: Number, p: Partition, plain: bool) -> dict[str, Any]:
    """Build and check one certificate: CPU seconds, bytes, format, the checker's word."""
    saved = solver.certificate.PLAIN_CROSSINGS
    if plain:
        solver.certificate.PLAIN_CROSSINGS = 1 << 62
    t = time.process_time()
    try:
        cert = certificate(chain, slope, "up", p)
    except LimitReached as exc:
        return {"format": None, "limit": str(exc)}
    finally:
        solver.certificate.PLAIN_CROSSINGS = saved
    build = time.process_time() - t
    answer = json.loads(json.dumps({**partition_json(p, certificate=cert),
                                    "spec": spec_json(chain, slope, "up")}))
    t = time.process_time()
    result = certcheck.check(answer)
    return {"format": cert["format"], "build_s": round(build, 3),
            "bytes": len(json.dumps(cert, separators=(",", ":"))),
            "check_s": round(time.process_time() - t, 3), "accepted": result.accepted,
            **({} if result.accepted else {"reason": result.reason[:44]})}


def _rows(plain_up_to: int, only: str) -> list[dict[str, Any]]:
    rows = []
    for name, chain, text in _cases():
        if not name.startswith(only):
            continue
        slope = _slope(text)
        t = time.process_time()
        p = partition(chain, slope, "up",
                      budget=SURD_BUDGET if "budget=" in name else DEFAULT_BUDGET)
        row: dict[str, Any] = {"chain": name, "slope": text.replace("**", "^"),
                               "pieces": len(p.fine[0]),
                               "partition_s": round(time.process_time() - t, 3)}
        row.update({f"sent_{k}": v for k, v in _built(chain, slope, p, False).items()})
        if isinstance(slope, type(mpq(1))) and slope.denominator <= plain_up_to:
            row.update({f"plain_{k}": v for k, v in _built(chain, slope, p, True).items()})
        rows.append(row)
    return rows


def main() -> None:
    args = sys.argv[2:]
    plain_up_to = int(args[args.index("--plain-up-to") + 1]) if "--plain-up-to" in args \
        else 10**4
    only = args[args.index("--only") + 1] if "--only" in args else ""
    report("certificate_jumps", _rows(plain_up_to, only))


if __name__ == "__main__":
    main()
