"""schemathesis, as an API user runs it, against a real server: every check, every phase.

``schemathesis run URL/openapi.json --checks all --phases examples,coverage,fuzzing,stateful``
on a fixed seed, in deterministic mode, against ``uvicorn service.app:app`` on a free
loopback port.  No expectation is widened: a schema-valid request must be accepted, a
schema-violating one rejected, every answer must match its documented schema, and the run
must end without a warning (links lead from ``POST /v1/jobs`` and ``GET /v1/claims`` to the
operations that read what they return, so the stateful phase has its test data).

The server keeps its default maxima (the schema states them), so a request may still ask
for a long Z3 query; the examples per operation are few so that the run stays near a
minute on a busy machine.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from tests.service_server import Server

pytestmark = pytest.mark.processes  # a server and the schemathesis command

SEED = 20261216
EXAMPLES = 6
SCHEMATHESIS = Path(sys.executable).with_name("schemathesis")


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    srv = Server(tmp_path_factory.mktemp("schemathesis-data")).start()
    yield srv
    srv.stop()


def test_the_api_keeps_its_schema(server, tmp_path):
    command = [str(SCHEMATHESIS), "--no-color", "run", f"{server.url}/openapi.json",
               "--checks", "all",
               "--phases", "examples,coverage,fuzzing,stateful",
               "--max-examples", str(EXAMPLES), "--seed", str(SEED),
               "--generation-deterministic", "--request-timeout", "60"]
    run = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=600,
                         check=False)
    report = run.stdout + run.stderr
    assert run.returncode == 0, report
    assert "WARNINGS" not in report, report
