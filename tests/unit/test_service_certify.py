"""``POST /v1/certify`` answers what certcheck answers."""

from __future__ import annotations

import random

from fastapi.testclient import TestClient

from service.app import create_app
from tests.certs import answer_for, mutate


def test_certify_route():
    client = TestClient(create_app())   # no lifespan: the route needs no worker
    a = answer_for({"chain": {"lengths": ["5", "3"], "turns": ["right"], "exit": "end"},
                    "start": {"slope": "sqrt(2)", "heading": "up"}})
    r = client.post("/v1/certify", json=a)
    assert r.status_code == 200
    assert r.json()["accepted"] is True
    bad = client.post("/v1/certify", json=mutate(a, "outcome", random.Random(1))).json()
    assert bad["accepted"] is False
    assert bad["reason"].startswith("rejected:")
