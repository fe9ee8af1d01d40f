"""While a slow Z3 job runs, /v1/decide answers as fast as before: the loop is never blocked."""

from __future__ import annotations

import statistics
import time

import httpx
import pytest

from tests.integration.test_service_api import NO_Y0, SLOW
from tests.service_server import Server

pytestmark = pytest.mark.processes  # service workers / servers / subprocesses

FIVE = {"chain": {"lengths": ["35/11", "23/5", "73/10", "59/9", "7/5"],
                  "turns": ["right", "left", "right", "right"], "exit": "end"},
        "start": {"y0": "2/3", "slope": "3/7", "heading": "up"}}


def _latencies(http: httpx.Client, n: int) -> list[float]:
    out = []
    for j in range(n):
        spec = {**FIVE, "start": {**FIVE["start"], "y0": f"{j % 16 + 1}/17"}}
        t0 = time.perf_counter()
        r = http.post("/v1/decide", json=spec)
        out.append(time.perf_counter() - t0)
        assert r.status_code == 200
    return out


def test_decide_latency_is_unchanged_while_a_slow_job_runs(tmp_path):
    server = Server(tmp_path, PIPECHAIN_WORKERS="2", PIPECHAIN_JOB_CONCURRENCY="1").start()
    try:
        with httpx.Client(base_url=server.url, timeout=30) as http:
            _latencies(http, 20)
            before = _latencies(http, 60)
            job = http.post("/v1/jobs", json=SLOW)
            location = job.headers["location"]
            token = job.json()["token"]
            deadline = time.monotonic() + 60
            while http.get(location).json()["status"] != "running":
                assert time.monotonic() < deadline
                time.sleep(0.05)
            during = _latencies(http, 60)
            # the other worker still serves synchronous queries
            t0 = time.perf_counter()
            sync = http.post("/v1/orbits", json={"spec": NO_Y0, "period": 1})
            sync_s = time.perf_counter() - t0
            assert http.get(location).json()["status"] == "running"  # it overlapped
            http.delete(location, headers={"X-Pipechain-Token": token})
    finally:
        server.stop()
    base, busy = statistics.median(before), statistics.median(during)
    print(f"decide p50 {1000 * base:.2f} ms before, {1000 * busy:.2f} ms during the job")
    # the job takes seconds of CPU in another process on this 2-core machine: decisions may
    # share a core with it, but are never held up behind it
    assert busy <= 4 * base + 0.05, (base, busy)
    assert max(during) < 2.0, max(during)
    assert sync.status_code == 200, sync.text
    assert sync_s < 20
