"""schemathesis as an API user runs it, with no expectation widened: how far the schema is
from exactly what the server accepts (the OpenAPI issue's measure).

``schemathesis run URL/openapi.json --checks all --phases examples,coverage,fuzzing,stateful``
on a fixed seed against a real server.  It reports the failures and warnings it finds; it is
a measurement, not a test.  schemathesis reports one failure per operation and check, so a
count of 8 is a floor: the ST202 failures left are rules no JSON Schema states (the number
of turns against the number of lengths, a free start's point inside the pipe, 0 < A < B,
and a number text's value: its sign or range, an integer exponent within MAX_POWER, the
depth of its syntax tree).  The syntax of a number text (balanced parentheses, Python's
literals) and float-valued integers (1.0) are no longer among them.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.common import report
from tests.service_server import Server

SEED = 20261216
SCHEMATHESIS = Path(sys.executable).with_name("schemathesis")


def main(examples: int = 30) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        server = Server(Path(tmp) / "data").start()
        try:
            command = [str(SCHEMATHESIS), "--no-color", "run", f"{server.url}/openapi.json",
                       "--checks", "all", "--phases", "examples,coverage,fuzzing,stateful",
                       "--max-examples", str(examples), "--seed", str(SEED),
                       "--generation-deterministic", "--request-timeout", "60"]
            begin = time.perf_counter()
            run = subprocess.run(command, cwd=tmp, capture_output=True, text=True,
                                 timeout=1800, check=False)
            seconds = time.perf_counter() - begin
        finally:
            server.stop()
    text = run.stdout + run.stderr
    codes = re.findall(r"\bST\d{3}\b", text)
    summary = re.findall(r"(\d+) (?:test cases|generated)", text)
    report("schemathesis_strict", [{
        "examples": examples, "exit_status": run.returncode, "seconds": round(seconds, 1),
        "test_cases": summary[-1] if summary else "?",
        "failure_codes": {c: codes.count(c) for c in sorted(set(codes))},
        "warnings": "WARNINGS" in text}])


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 30)
