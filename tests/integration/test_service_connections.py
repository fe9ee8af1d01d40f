"""Connections bounded and shutdown prompt (issue 11): ``pipechain serve`` as it runs."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import threading
import time

import httpx
import pytest

from tests.service_server import HOST, ROOT, free_port

pytestmark = pytest.mark.processes

HEAVY = {"chain": {"lengths": ["4", "20/1", "22/7", "30/6", "6"],
                   "turns": ["right", "right", "left", "right"]},
         "start": {"y0": "63/1000", "slope": "1/6120280"}}


@pytest.fixture
def serve(tmp_path):
    procs = []

    def start(**env):
        port = free_port()
        proc = subprocess.Popen(
            [sys.executable, "-m", "cli", "serve", "--port", str(port)], cwd=ROOT,
            env={**os.environ, "PIPECHAIN_DATA": str(tmp_path), "PYTHONPATH": str(ROOT),
                 **env}, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        procs.append(proc)
        url = f"http://{HOST}:{port}"
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline:
            try:
                if httpx.get(f"{url}/healthz", timeout=2).status_code == 200:
                    return proc, port, url
            except httpx.HTTPError:
                time.sleep(0.2)
        raise AssertionError("the server did not start")

    yield start
    for proc in procs:
        if proc.poll() is None:
            proc.kill()
            proc.wait(30)


def test_sigterm_with_a_heavy_decide_in_flight_exits_within_the_grace(serve):
    proc, _, url = serve(PIPECHAIN_GRACE_S="2", PIPECHAIN_DECIDE_WALL_S="120")
    got: list[object] = []

    def heavy():
        try:
            got.append(httpx.post(f"{url}/v1/decide", json=HEAVY, timeout=60).status_code)
        except httpx.HTTPError as exc:
            got.append(type(exc).__name__)

    t = threading.Thread(target=heavy)
    t.start()
    time.sleep(1.5)
    t0 = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    proc.wait(30)
    assert time.monotonic() - t0 < 12
    t.join(30)
    assert got, "the client got no answer and no error"


def test_a_half_sent_request_head_is_closed(serve):
    _, port, url = serve(PIPECHAIN_HEAD_TIMEOUT_S="1")
    with socket.create_connection((HOST, port)) as s:
        s.sendall(b"POST /v1/decide HTTP/1.1\r\nHost: x\r\nContent-")
        s.settimeout(10)
        t0 = time.monotonic()
        assert s.recv(1024) == b""
        assert time.monotonic() - t0 < 5
    assert httpx.get(f"{url}/healthz", timeout=5).status_code == 200


def test_a_half_sent_body_is_408(serve):
    _, port, _ = serve(PIPECHAIN_BODY_TIMEOUT_S="1")
    with socket.create_connection((HOST, port)) as s:
        s.sendall(b"POST /v1/decide HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                  b"Content-Length: 100\r\n\r\n{\"chain\"")
        s.settimeout(10)
        assert s.recv(4096).startswith(b"HTTP/1.1 408")


def test_connections_beyond_the_cap_get_a_clean_503(serve):
    _, port, url = serve(PIPECHAIN_MAX_CONNECTIONS="4", PIPECHAIN_HEAD_TIMEOUT_S="30")
    idle = [socket.create_connection((HOST, port)) for _ in range(4)]
    try:
        time.sleep(0.3)
        r = httpx.get(f"{url}/healthz", timeout=5)
        assert r.status_code == 503
    finally:
        for s in idle:
            s.close()
    time.sleep(0.3)
    assert httpx.get(f"{url}/healthz", timeout=5).status_code == 200


def test_two_server_processes_share_one_job_store(serve):
    proc, _, url = serve(PIPECHAIN_PROCESSES="2", PIPECHAIN_WORKERS="1",
                         PIPECHAIN_DECIDE_WORKERS="1", PIPECHAIN_GRACE_S="2")
    spec = {"chain": {"lengths": ["5", "3"], "turns": ["right"]},
            "start": {"slope": "3/2"}}
    with httpx.Client(base_url=url, timeout=60) as http:
        ids = set()
        for n in range(6):  # new connections: both processes take some of them
            with httpx.Client(base_url=url, timeout=60) as one:
                r = one.post("/v1/jobs", json={"kind": "orbits", "spec": spec, "period": n + 1})
                assert r.status_code in (200, 202), r.text
                ids.add((r.json()["id"], r.json().get("token")))
        deadline = time.monotonic() + 120
        for job_id, _ in ids:
            while (job := http.get(f"/v1/jobs/{job_id}").json())["status"] != "done":
                assert job["status"] in ("queued", "running"), job
                assert time.monotonic() < deadline, job
                time.sleep(0.2)
        again = http.post("/v1/jobs", json={"kind": "orbits", "spec": spec, "period": 1})
        assert again.status_code == 200  # the dedupe key is shared
    proc.send_signal(signal.SIGTERM)
    proc.wait(30)
