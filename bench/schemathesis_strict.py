"""schemathesis as an API user runs it, with no expectation widened: how far the schema is
from exactly what the server accepts (the OpenAPI issue's measure).

``schemathesis run URL/openapi.json --checks all --phases examples,coverage,fuzzing,stateful``
on a fixed seed against a real server.  It reports the failures and warnings it finds; it is
a measurement, not a test (the remaining ST202 failures are rules a JSON Schema cannot
state: the number of turns against the number of lengths, a free start's point inside the
pipe, balanced parentheses, float-valued integers).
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
