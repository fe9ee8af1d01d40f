"""A real uvicorn on loopback: jobs survive a SIGKILL and a restart on the same data dir."""

from __future__ import annotations

import time
from pathlib import Path

import httpx
import pytest

from tests.integration.test_service_api import NO_Y0, SLOW, SPEC
from tests.service_server import Server

pytestmark = pytest.mark.processes  # service workers / servers / subprocesses

QUICK = {"kind": "orbits", "spec": NO_Y0, "period": 2}


def _children(pid: int) -> list[int]:
    """The worker processes of ``pid`` (not multiprocessing's resource tracker)."""
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid and \
                    b"spawn_main" in (entry / "cmdline").read_bytes():
                out.append(int(entry.name))
    return out


def _alive(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def _wait(http: httpx.Client, location: str, statuses: tuple[str, ...], seconds: float = 90):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        job = http.get(location).json()
        if job["status"] in statuses:
            return job
        time.sleep(0.1)
    raise AssertionError(f"job still {job['status']}")


def test_jobs_survive_a_kill_and_a_restart(tmp_path):
    first = Server(tmp_path, PIPECHAIN_WORKERS="2", PIPECHAIN_JOB_CONCURRENCY="1").start()
    try:
        with httpx.Client(base_url=first.url, timeout=60) as http:
            assert http.post("/v1/decide", json=SPEC).json()["outcome"] == "corner"
            quick = http.post("/v1/jobs", json=QUICK)
            assert quick.status_code == 202
            done = _wait(http, quick.headers["location"], ("done",))
            slow = http.post("/v1/jobs", json=SLOW)
            slow_url = slow.headers["location"]
            _wait(http, slow_url, ("running",))
            workers = _children(first.proc.pid)
            assert len(workers) == 3  # two for queries and jobs, one for decisions
    finally:
        first.kill()
    deadline = time.monotonic() + 15
    while any(_alive(p) for p in workers):  # the parent-death signal ends a busy worker too
        assert time.monotonic() < deadline, "a worker outlived the server"
        time.sleep(0.1)

    second = Server(tmp_path).start()
    try:
        with httpx.Client(base_url=second.url, timeout=60) as http:
            again = http.get(quick.headers["location"])
            assert again.status_code == 200
            assert again.json()["status"] == "done"
            assert again.json()["result"] == done["result"]
            assert "(check-sat)" in http.get(f"{quick.headers['location']}/query.smt2").text
            served = http.post("/v1/jobs", json=QUICK)
            assert served.status_code == 200  # from the store, not recomputed
            assert served.json()["finished"] == done["finished"]
            resumed = _wait(http, slow_url, ("running",))
            assert resumed["attempts"] == 2
            token = {"X-Pipechain-Token": slow.json()["token"]}
            assert http.delete(slow_url, headers=token).json()["status"] == "cancelled"
            assert http.get("/healthz").json()["jobs"]["done"] >= 1
            workers = _children(second.proc.pid)
    finally:
        status = second.stop()
    assert status in (0, -15)  # uvicorn re-raises SIGTERM after its graceful shutdown
    assert not any(_alive(p) for p in workers)
