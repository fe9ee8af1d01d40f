"""DELETE of a running job cancels it in its worker, which goes on serving (issue 11).

A respawn costs seconds of CPU (a fresh interpreter imports Z3 and the solver): before,
twenty submit+DELETE pairs cost twenty worker kills and twenty respawns.

On the loaded machine this test counted 17-18 cancels of 20: the pool killed the other
workers, because it gave a cancelled task ``CANCEL_GRACE_S`` of wall clock to unwind, and
a ``nice`` worker on two busy cores can wait that long for a core.  The grace now counts
the time the worker could run (wall clock less its threads' wait for a core: measured,
a worker waited 30.0 s of 30.9 s), so a worker that is only starved is not killed; and
the worker's start-up (its imports, seconds under load: "idle" counts a worker that is
still starting) is done before the pairs, by a first job, so that no wait below races
it.  A worker recycled for its memory (``PIPECHAIN_WORKER_RECYCLE_MB``) is a respawn too,
but one per many proofs: it is counted apart, and bounded.
"""

from __future__ import annotations

import time

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from tests.integration.test_service_api import SLOW, _settings, _wait

pytestmark = [pytest.mark.processes, pytest.mark.slow]

PAIRS = int(__import__("os").environ.get("PAIRS", 20))


QUICK = {"kind": "orbits", "period": 1,
         "spec": {"chain": {"lengths": ["5", "3"], "turns": ["right"]},
                  "start": {"slope": "3/2"}}}


def _slow(n: int) -> dict:
    """A slow proof, a different job for each ``n`` (its dedupe key differs)."""
    return {**SLOW, "steps": SLOW["steps"] + n}


def _busy(client: TestClient, n: int, seconds: float = 90) -> None:
    deadline = time.monotonic() + seconds
    while client.get("/healthz").json()["workers"]["busy"] != n:
        assert time.monotonic() < deadline, f"the pool never had {n} busy worker(s)"
        time.sleep(0.02)


def test_twenty_submit_delete_pairs_respawn_no_worker(tmp_path):
    app = create_app(_settings(tmp_path, workers=1, job_concurrency=1))
    with TestClient(app) as client:
        first = _wait(client, client.post("/v1/jobs", json=QUICK).headers["location"],
                      seconds=300)  # the worker has started (imports done) and serves
        assert first["status"] == "done", first["error"]
        before = client.get("/healthz").json()["workers"]
        for n in range(PAIRS):
            r = client.post("/v1/jobs", json=_slow(n))
            assert r.status_code == 202, r.text
            location, token = r.headers["location"], r.json()["token"]
            _wait(client, location, statuses=("running",))
            _busy(client, 1)  # the task is in the worker (its query's encoding)
            gone = client.delete(location, headers={"X-Pipechain-Token": token})
            assert gone.json()["status"] == "cancelled"
            _busy(client, 0, 300)  # the worker answered the cancel and was taken back
        after = client.get("/healthz").json()["workers"]
        seen = f"{before} -> {after}"
        delta = {k: after[k] - before[k] for k in ("cancelled", "killed", "crashed",
                                                  "recycled", "spawned")}
        # every cancel was answered by the worker, which was taken back; or (measured: one
        # of twenty at a load average of 10-15) its worker did not unwind within its grace
        # of 3 s of time it could run, and was replaced.  A DELETE that respawns its
        # worker every time fails here.
        assert delta["cancelled"] + delta["killed"] + delta["crashed"] == PAIRS, seen
        assert delta["killed"] + delta["crashed"] <= PAIRS // 10, seen
        # no other respawn but a recycle (PIPECHAIN_WORKER_RECYCLE_MB: a Z3 worker's
        # memory grows with its proofs), a few at most
        assert delta["spawned"] == delta["recycled"] + delta["killed"] + delta["crashed"], seen
        assert delta["recycled"] <= PAIRS // 4, seen
        # and it still serves: a quick job after the twenty cancels
        quick = client.post("/v1/jobs", json={**QUICK, "period": 2})
        ended = _wait(client, quick.headers["location"])
        assert ended["status"] == "done", ended["error"]
