"""A client past its concurrent synchronous requests gets a clean 429 (a real server)."""

from __future__ import annotations

import threading
import time

import httpx
import pytest

from tests.integration.test_service_bounds import HEAVY, QUICK
from tests.service_server import Server

pytestmark = pytest.mark.processes


def test_a_second_decide_of_one_client_past_its_limit_is_429(tmp_path):
    server = Server(tmp_path, PIPECHAIN_CLIENT_DECIDES="1", PIPECHAIN_DECIDE_WALL_S="3").start()
    try:
        statuses: list[int] = []
        heavy = threading.Thread(target=lambda: statuses.append(
            httpx.post(f"{server.url}/v1/decide", json=HEAVY, timeout=60).status_code))
        heavy.start()
        with httpx.Client(base_url=server.url, timeout=10) as http:
            deadline = time.monotonic() + 3
            refused = None
            while refused is None and time.monotonic() < deadline:
                r = http.post("/v1/decide", json=QUICK)
                if r.status_code == 429:
                    refused = r
                time.sleep(0.02)
            assert refused is not None, "the second decide was never refused"
            assert refused.headers["retry-after"] == "1"
            assert refused.json()["error"]["type"] == "QuotaExceeded"
            assert "PIPECHAIN_CLIENT_DECIDES=1" in refused.json()["error"]["message"]
            assert http.get("/healthz").status_code == 200  # not a limited route
            heavy.join(60)
            assert len(statuses) == 1, statuses
            assert statuses[0] in (200, 504), statuses
            assert http.post("/v1/decide", json=QUICK).status_code == 200  # free again
    finally:
        server.stop()
