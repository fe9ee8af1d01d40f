"""Every request bounded (issue 11): heavy rational decides, costly slope texts, amplification.

A real uvicorn server with short clocks, so that each cut-off shows within seconds.  The
machine is shared: the margins allow for a fresh worker's start-up under load.  /healthz's
latency while ten heavy decides run depends on that load (other engineers' work on the
same 2 cores), so the test asserts what is this server's doing, its CPU time and its
in-process lane's, and prints the latency; ``bench/healthz_load.py`` reports it.
"""

from __future__ import annotations

import contextlib
import os
import statistics
import threading
import time
from pathlib import Path

import httpx
import pytest

from tests.service_server import Server

pytestmark = pytest.mark.processes

CHAIN_A = {"lengths": ["4", "20/1", "22/7", "30/6", "6"],
           "turns": ["right", "right", "left", "right"]}
HEAVY = {"chain": CHAIN_A, "start": {"y0": "63/1000", "slope": "1/612028"}}
QUICK = {"chain": {"lengths": ["5", "3"], "turns": ["right"]},
         "start": {"y0": "1/3", "slope": "3/2"}}
DECIDE_WALL_S = 3.0


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("bounds"), PIPECHAIN_DECIDE_WALL_S=str(DECIDE_WALL_S),
               PIPECHAIN_PARSE_WALL_S="1",
               PIPECHAIN_MAX_BATCH_BYTES=str(4 << 20)).start()
    yield s
    s.stop()


def _decide_worker_ready(server, seconds: float = 120) -> None:
    """Wait until the decision worker has started: its start-up (imports, on a loaded
    machine many seconds) is the server's cost, outside a request's clock."""
    deadline = time.monotonic() + seconds
    while httpx.get(f"{server.url}/healthz", timeout=10).json()["decide_workers"]["idle"] < 1:
        assert time.monotonic() < deadline, "the decision worker did not start"
        time.sleep(0.2)


def test_a_heavy_rational_decide_is_cut_off_within_its_limit(server):
    _decide_worker_ready(server)
    t0 = time.monotonic()
    r = httpx.post(f"{server.url}/v1/decide", json=HEAVY, timeout=60)
    elapsed = time.monotonic() - t0
    assert elapsed < DECIDE_WALL_S + 3
    if r.status_code == 200:  # a fast machine: answered, the itinerary capped
        assert len(r.content) <= 1 << 20
    else:
        assert r.status_code == 504, r.text
        assert "wall-clock limit of 3 s" in r.json()["error"]["message"]


def _p99(http: httpx.Client, n: int) -> list[float]:
    out = []
    for _ in range(n):
        t0 = time.monotonic()
        assert http.get("/healthz").status_code == 200
        out.append(time.monotonic() - t0)
        time.sleep(0.02)
    return out


def _cpu_seconds(pid: int) -> float:
    """User + system CPU seconds of the server process (its threads, not its workers)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def test_healthz_stays_quick_while_ten_heavy_decides_run(server):
    """Ten heavy decides cost the server process a few milliseconds each: the work runs in
    the decision worker, not on the event loop nor in a thread of the server, whose GIL
    the loop would wait for (service.inline).  Before, each took 50 ms of the lane
    thread's CPU: half a second of GIL contention for /healthz."""
    _decide_worker_ready(server)
    results: list[tuple[int, float]] = []
    with httpx.Client(base_url=server.url, timeout=10) as http:
        idle = statistics.quantiles(_p99(http, 60), n=100)[98]
        health = http.get("/healthz").json()
        lane0, tasks0 = health["inline"]["lane"], health["decide_workers"].get("tasks", 0)

    def heavy():
        t0 = time.monotonic()
        r = httpx.post(f"{server.url}/v1/decide", json=HEAVY, timeout=60)
        results.append((r.status_code, time.monotonic() - t0))

    threads = [threading.Thread(target=heavy) for _ in range(10)]
    cpu0 = _cpu_seconds(server.proc.pid)
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    cpu = _cpu_seconds(server.proc.pid) - cpu0
    health = httpx.get(f"{server.url}/healthz", timeout=10).json()
    lane1, tasks = health["inline"]["lane"], health["decide_workers"].get("tasks", 0) - tasks0
    lane_ms = lane1.get("cpu_ms", 0) - lane0.get("cpu_ms", 0)
    latencies = []
    quick = []
    threads = [threading.Thread(target=heavy) for _ in range(10)]  # again, probed
    for t in threads:
        t.start()
    time.sleep(0.5)
    with httpx.Client(base_url=server.url, timeout=10) as http:
        for n in range(60):
            t0 = time.monotonic()
            assert http.get("/healthz").status_code == 200
            latencies.append(time.monotonic() - t0)
            if n % 6 == 0:
                t0 = time.monotonic()
                assert http.post("/v1/decide", json=QUICK).status_code == 200
                quick.append(time.monotonic() - t0)
            time.sleep(0.02)
        for t in threads:
            t.join(60)
    p99 = statistics.quantiles(latencies, n=100)[98]
    print(f"/healthz p99 {1000 * idle:.1f} ms idle, {1000 * p99:.1f} ms with ten heavy decides; "
          f"for ten heavy decides the server spent {1000 * cpu:.0f} ms of CPU, its lane "
          f"{lane_ms:.1f} ms in {lane1['calls'] - lane0['calls']} calls; {tasks} went to the "
          "decision worker")
    # each took at most the loop's clock of 2 ms, or the lane's (the loop being calm after
    # an overrun: a parse, then a decision), then went to the worker (they take 8-20 ms of
    # CPU).  The lane's clock is watched from the loop's thread: on the loaded machine that
    # thread may wait for a core while the lane's computes, and a decision end in the lane
    # (its CPU counted in lane_ms): measured up to three of ten.  Before, all ten did.
    assert lane_ms < (lane1["calls"] - lane0["calls"]) * (2 + 3), lane1
    assert tasks >= 5, health["decide_workers"]
    assert cpu < 0.25, f"the server process spent {cpu:.2f} s of CPU on ten heavy decides"
    assert max(quick) < 1.0, quick
    assert len(results) == 20
    assert all(status in (200, 504) for status, _ in results), results
    assert all(seconds < DECIDE_WALL_S + 10 for _, seconds in results), results


def test_a_costly_twelve_character_slope_is_refused_before_any_work(server):
    """``tan(pi/1000)`` (sympy took minutes) is over the degree bound: refused at once,
    naming the field, with no parse anywhere (the server's CPU stays at a request's)."""
    spec = {"chain": {"lengths": ["5"]}, "start": {"y0": "1/2", "slope": "tan(pi/1000)"}}
    with httpx.Client(base_url=server.url, timeout=60) as http:
        http.get("/healthz")
        cpu0 = _cpu_seconds(server.proc.pid)
        t0 = time.monotonic()
        r = http.post("/v1/decide", json=spec)
        elapsed = time.monotonic() - t0
        cpu = _cpu_seconds(server.proc.pid) - cpu0
        assert r.status_code == 422, r.text
        error = r.json()["error"]
        assert error["type"] == "LimitReached"
        assert error["field"] == "start.slope"
        assert "PIPECHAIN_MAX_SLOPE_DEGREE" in error["message"]
        assert "1600" in error["message"]
        assert elapsed < 2, elapsed
        assert cpu < 0.1, cpu
        # the same text in a partition, an angle, and a job's spec are refused alike
        r = http.post("/v1/partition", json={"chain": {"lengths": ["5"]},
                                             "start": {"slope": "tan(pi/1000)"}})
        assert r.status_code == 422
        assert r.json()["error"]["field"] == "start.slope"
        r = http.post("/v1/decide", json={"chain": {"lengths": ["5"]},
                                          "start": {"y0": "1/2", "angle": "pi/1000"}})
        assert r.status_code == 422
        assert r.json()["error"]["field"] == "start.angle"


def test_five_concurrent_costly_slopes_parse_in_the_worker_not_the_server(server):
    """Five ``tan(pi/400)`` at once (42-54 s each, before, in server threads): each is
    parsed in the decision worker within its clock, answered or refused naming the field,
    while /healthz answers; the server process itself spends almost no CPU on them."""
    _decide_worker_ready(server)
    spec = {"chain": {"lengths": ["5"]}, "start": {"y0": "1/2", "slope": "tan(pi/400)"}}
    results: list[tuple[int, dict, float]] = []

    def costly():
        t0 = time.monotonic()
        r = httpx.post(f"{server.url}/v1/decide", json=spec, timeout=60)
        results.append((r.status_code, r.json(), time.monotonic() - t0))

    health0 = httpx.get(f"{server.url}/healthz", timeout=10).json()["decide_workers"]
    threads = [threading.Thread(target=costly) for _ in range(5)]
    cpu0 = _cpu_seconds(server.proc.pid)
    for t in threads:
        t.start()
    latencies = []
    with httpx.Client(base_url=server.url, timeout=10) as http:
        while any(t.is_alive() for t in threads):
            t0 = time.monotonic()
            assert http.get("/healthz").status_code == 200
            latencies.append(time.monotonic() - t0)
            time.sleep(0.05)
    cpu = _cpu_seconds(server.proc.pid) - cpu0
    health = httpx.get(f"{server.url}/healthz", timeout=10).json()["decide_workers"]
    print(f"five tan(pi/400): {[(s, round(t, 1)) for s, _, t in results]}; /healthz max "
          f"{1000 * max(latencies):.0f} ms over {len(latencies)}; server CPU {cpu:.2f} s")
    assert len(results) == 5
    for status, body, seconds in results:
        assert seconds < 1 + 5 + 10, seconds  # the parse clock (1 s) each, one worker
        if status != 200:
            assert status in (422, 504), body
            assert body["error"]["field"] == "start.slope" or status == 504, body
    assert health["tasks"] - health0["tasks"] >= 1, (health0, health)  # parsed there
    assert cpu < 0.5, f"the server process spent {cpu:.2f} s of CPU on five costly parses"


def test_the_amplification_batch_is_answered_under_the_cap(server):
    spec = {"chain": {"lengths": ["1e59"], "turns": []},
            "start": {"y0": "1/2", "slope": "7/" + "9" * 58}}
    t0 = time.monotonic()
    r = httpx.post(f"{server.url}/v1/decide:batch?trace=100000", json=[spec] * 32, timeout=120)
    elapsed = time.monotonic() - t0
    assert r.status_code == 200, r.text[:300]
    assert len(r.content) <= 4 << 20
    assert elapsed < DECIDE_WALL_S + 10
    results = r.json()["results"]
    assert len(results) == 32
    for item in results:
        if "error" in item:
            assert any(word in item["error"]["message"] for word in
                       ("PIPECHAIN_MAX_BATCH_BYTES", "PIPECHAIN_DECIDE_WALL_S", "wall-clock",
                        "no worker became free")), item
        else:
            assert "trace" in item["truncated"]


# a slope-range proof whose encoding alone takes seconds (as in test_service_api)
SLOW_PROVE = {"quantifier": "for-all", "outcomes": ["exit"], "steps": 80,
              "slope_range": ["1/3", "3"], "limits": {"timeout_ms": 600000},
              "spec": {"chain": {"lengths": ["7/3", "5/2", "11/4", "3"],
                                 "turns": ["left", "right", "left"]},
                       "start": {"heading": "up"}}}


def test_heavy_z3_work_does_not_delay_decisions(server):
    _decide_worker_ready(server)
    def prove():
        with contextlib.suppress(httpx.HTTPError):  # the client gives up; the server stops
            httpx.post(f"{server.url}/v1/prove", json=SLOW_PROVE, timeout=8)

    threads = [threading.Thread(target=prove) for _ in range(2)]
    for t in threads:
        t.start()
    time.sleep(2.0)  # both heavy workers are busy now
    irrational = {"chain": QUICK["chain"], "start": {"y0": "1/3", "slope": "sqrt(2)"}}
    with httpx.Client(base_url=server.url, timeout=30) as http:
        t0 = time.monotonic()
        assert http.post("/v1/decide", json=irrational).status_code == 200
        irrational_s = time.monotonic() - t0
        quick = []
        for _ in range(10):
            t0 = time.monotonic()
            assert http.post("/v1/decide", json=QUICK).status_code == 200
            quick.append(time.monotonic() - t0)
    for t in threads:
        t.join(30)
    assert irrational_s < DECIDE_WALL_S + 2, irrational_s  # its own pool, not behind them
    assert statistics.median(quick) < 0.1, quick
