"""``/healthz`` latency while ten heavy decides run: the figure behind issue 11's 50 ms goal.

``python -m bench.healthz_load [--rounds N]`` (``make bench`` runs it once).  A server as
``tests/integration/test_service_bounds.py`` starts it (one uvicorn process, uvloop and
httptools, a decide wall clock of ``DECIDE_WALL_S``), then, each round:

* ``PROBES`` sequential ``GET /healthz`` on one keep-alive connection, 20 ms apart, with
  nothing else running: the *idle* p50 / p99;
* the same while ten ``POST /v1/decide`` of chain A at slope ``1/612028`` (seconds of
  work: each is cut off at the wall clock, or answered) run at once, with a quick decide
  every sixth probe: the *loaded* p50 / p99 and the slowest quick decide;
* what the server process itself spent meanwhile (``/proc/PID/stat``: user + system CPU
  seconds, not its worker processes), and what its in-process lane spent (the lane's
  ``cpu_ms`` in ``/healthz``): the part of the latency that is this server's doing.

The wall-clock figures depend on the machine's load (the shared 2-core machine runs
other engineers' work), so they are reported, never asserted; the test asserts the CPU
figures instead.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import httpx

from bench.common import report
from bench.service import free_port, start_server

DECIDE_WALL_S = 3.0
PROBES = 100
HEAVY = {"chain": {"lengths": ["4", "20/1", "22/7", "30/6", "6"],
                   "turns": ["right", "right", "left", "right"]},
         "start": {"y0": "63/1000", "slope": "1/612028"}}
QUICK = {"chain": {"lengths": ["5", "3"], "turns": ["right"]},
         "start": {"y0": "1/3", "slope": "3/2"}}


def cpu_seconds(pid: int) -> float:
    """User + system CPU seconds of process ``pid`` (its threads, not its children)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _ms(xs: list[float], q: int) -> float:
    return 1000 * statistics.quantiles(xs, n=100)[q - 1]


def _probe(http: httpx.Client, quick: list[float] | None) -> list[float]:
    out = []
    for n in range(PROBES):
        t0 = time.monotonic()
        assert http.get("/healthz").status_code == 200
        out.append(time.monotonic() - t0)
        if quick is not None and n % 6 == 0:
            t0 = time.monotonic()
            assert http.post("/v1/decide", json=QUICK).status_code == 200
            quick.append(time.monotonic() - t0)
        time.sleep(0.02)
    return out


def _round(url: str, pid: int) -> dict[str, Any]:
    with httpx.Client(base_url=url, timeout=30) as http:
        idle = _probe(http, None)
        lane0 = http.get("/healthz").json()["inline"]["lane"]
    statuses: list[int] = []
    threads = [threading.Thread(target=lambda: statuses.append(
        httpx.post(f"{url}/v1/decide", json=HEAVY, timeout=60).status_code))
        for _ in range(10)]
    cpu0 = cpu_seconds(pid)
    for t in threads:
        t.start()
    time.sleep(0.5)
    quick: list[float] = []
    with httpx.Client(base_url=url, timeout=30) as http:
        loaded = _probe(http, quick)
        for t in threads:
            t.join(60)
        cpu1 = cpu_seconds(pid)
        lane1 = http.get("/healthz").json()["inline"]["lane"]
    return {"idle_p50_ms": _ms(idle, 50), "idle_p99_ms": _ms(idle, 99),
            "loaded_p50_ms": _ms(loaded, 50), "loaded_p99_ms": _ms(loaded, 99),
            "quick_max_ms": 1000 * max(quick), "server_cpu_s": cpu1 - cpu0,
            "lane_calls": lane1["calls"] - lane0["calls"],
            "lane_cpu_ms": lane1.get("cpu_ms", 0) - lane0.get("cpu_ms", 0),
            "heavy": ",".join(f"{s}x{statuses.count(s)}" for s in sorted(set(statuses))),
            "load_avg": os.getloadavg()[0]}


def run(rounds: int = 3) -> list[dict[str, Any]]:
    port = free_port()
    with tempfile.TemporaryDirectory(prefix="pipechain-healthz-") as data:
        proc = start_server(port, data, http="httptools", loop="uvloop",
                            env={"PIPECHAIN_DECIDE_WALL_S": str(DECIDE_WALL_S),
                                 "PIPECHAIN_PARSE_WALL_S": "1"})
        url = f"http://127.0.0.1:{port}"
        try:
            deadline = time.monotonic() + 120  # the decision worker's start-up
            while httpx.get(f"{url}/healthz").json()["decide_workers"]["idle"] < 1 and \
                    time.monotonic() < deadline:
                time.sleep(0.2)
            return [{"round": n + 1, **_round(url, proc.pid)} for n in range(rounds)]
        finally:
            proc.terminate()
            proc.wait(30)


def main(rounds: int = 1) -> None:
    report("healthz_load", run(rounds))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=3)
    main(parser.parse_args().rounds)
