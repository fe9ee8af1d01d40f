"""DELETE of a running job cancels it in its worker, which goes on serving (issue 11).

A respawn costs seconds of CPU (a fresh interpreter imports Z3 and the solver): before,
twenty submit+DELETE pairs cost twenty worker kills and twenty respawns.
"""

from __future__ import annotations

import time

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from tests.integration.test_service_api import SLOW, _settings, _wait

pytestmark = [pytest.mark.processes, pytest.mark.slow]

PAIRS = int(__import__("os").environ.get("PAIRS", 20))


def _slow(n: int) -> dict:
    """A slow proof, a different job for each ``n`` (its dedupe key differs)."""
    return {**SLOW, "steps": SLOW["steps"] + n}


def _busy(client: TestClient, n: int, seconds: float = 30) -> None:
    deadline = time.monotonic() + seconds
    while client.get("/healthz").json()["workers"]["busy"] != n:
        assert time.monotonic() < deadline, f"the pool never had {n} busy worker(s)"
        time.sleep(0.02)


def test_twenty_submit_delete_pairs_respawn_no_worker(tmp_path):
    app = create_app(_settings(tmp_path, workers=1, job_concurrency=1))
    with TestClient(app) as client:
        deadline = time.monotonic() + 120
        while client.get("/healthz").json()["workers"]["idle"] < 1:
            assert time.monotonic() < deadline, "the worker did not start"
            time.sleep(0.1)
        before = client.get("/healthz").json()["workers"]
        for n in range(PAIRS):
            r = client.post("/v1/jobs", json=_slow(n))
            assert r.status_code == 202, r.text
            location, token = r.headers["location"], r.json()["token"]
            _wait(client, location, statuses=("running",))
            _busy(client, 1)  # the task is in the worker (its query's encoding)
            gone = client.delete(location, headers={"X-Pipechain-Token": token})
            assert gone.json()["status"] == "cancelled"
            _busy(client, 0)  # the worker answered the cancel and was taken back
        after = client.get("/healthz").json()["workers"]
        # the worker answered each cancel and was taken back
        assert after["cancelled"] - before["cancelled"] == PAIRS, (before, after)
        assert after["killed"] == before["killed"], (before, after)
        assert after["spawned"] == before["spawned"], (before, after)
        # and it still serves: a quick job after the twenty cancels
        quick = client.post("/v1/jobs", json={"kind": "orbits", "period": 1,
                                              "spec": {"chain": {"lengths": ["5", "3"],
                                                                 "turns": ["right"]},
                                                       "start": {"slope": "3/2"}}})
        ended = _wait(client, quick.headers["location"])
        assert ended["status"] == "done", ended["error"]
