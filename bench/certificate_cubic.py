"""Certificates at slopes of degree >= 3: bytes, emit time and the check's CPU time.

``python -m bench certificate_cubic`` writes bench/results/certificate_cubic.json.  Per
case (chain A and a staircase of 7 unit-free pipes, at ``2**(1/3)/q``, ``tan(pi/7)/q``,
``cos(2*pi/7)/q``, and nested radicals: ``tan(pi/5)/100`` printed ``sqrt(5 -
2*sqrt(5))/100``, ``sqrt(2 + sqrt(2))/10``, ``sin(pi/5)/10``, ``(1 + sqrt(3 +
sqrt(2)))/7``): the field's degree, the pieces, the certificate's format and
compact bytes, the producer's CPU seconds (partition and certificate), the checker's
verdict and CPU seconds (``time.process_time``).  Before ``certcheck.fields`` every one
of them was ``unsupported: slope of degree n`` at once.
"""

from __future__ import annotations

import json
import time

import sympy
from gmpy2 import mpq

import certcheck
from bench.common import report
from solver.certificate import certificate
from solver.certified import spec_json
from solver.geometry import Chain
from solver.numbers.exact import from_sympy
from solver.partition import partition, partition_json

CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")
STAIRS = Chain.build([mpq(2)] * 7, ["left" if j % 2 == 0 else "right" for j in range(6)],
                     "end")
CASES = [("chain A", CHAIN_A, "2**(1/3)/10"), ("chain A", CHAIN_A, "2**(1/3)/1000"),
         ("chain A", CHAIN_A, "2**(1/3)/10**6"), ("chain A", CHAIN_A, "2**(1/3)/10**9"),
         ("chain A", CHAIN_A, "tan(pi/7)/100"), ("chain A", CHAIN_A, "cos(2*pi/7)/10"),
         ("stairs 7", STAIRS, "2**(1/3)/10"), ("stairs 7", STAIRS, "cos(2*pi/7)/10"),
         ("stairs 7", STAIRS, "tan(pi/7)/30"),
         # nested radicals (the spec's text as sympy prints it), read since the eleventh session
         ("chain A", CHAIN_A, "tan(pi/5)/100"), ("chain A", CHAIN_A, "sqrt(2 + sqrt(2))/10"),
         ("chain A", CHAIN_A, "sin(pi/5)/10"), ("stairs 7", STAIRS, "(1 + sqrt(3 + sqrt(2)))/7")]


def _row(name: str, chain: Chain, text: str) -> dict[str, object]:
    t = time.process_time()
    slope = from_sympy(sympy.sympify(text))[0]
    p = partition(chain, slope, "up")
    cert = certificate(chain, slope, "up", p)
    emit = time.process_time() - t
    answer = json.loads(json.dumps({**partition_json(p, certificate=cert),
                                    "spec": spec_json(chain, slope, "up")}))
    t = time.process_time()
    result = certcheck.check(answer)
    return {"chain": name, "slope": text, "degree": len(cert["field"]["minpoly"]) - 1,
            "pieces": len(cert["cover"]) // 2 + 1, "format": cert["format"],
            "bytes": len(json.dumps(cert, separators=(",", ":"))),
            "emit_cpu_s": round(emit, 2), "check_cpu_s": round(time.process_time() - t, 2),
            "accepted": result.accepted, "reason": result.reason}


def main() -> None:
    report("certificate_cubic", [_row(*case) for case in CASES])


if __name__ == "__main__":
    main()
