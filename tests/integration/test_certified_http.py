"""Over HTTP (TestClient, real workers): partition, fixed-slope prove and partition-job
answers carry certificates that certcheck accepts, and ``POST /v1/certify`` agrees."""

from __future__ import annotations

import random
import time

import pytest
from fastapi.testclient import TestClient

import certcheck
from service.app import create_app
from service.config import Settings
from tests.certs import random_spec

pytestmark = pytest.mark.processes


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    settings = Settings(data_dir=tmp_path_factory.mktemp("data"), workers=2,
                        job_concurrency=1, sync_wall_s=60.0, job_wall_s=120.0,
                        timeout_ms=3000)
    with TestClient(create_app(settings)) as c:
        yield c


def _accepted(client, answer):
    assert certcheck.check(answer).accepted, certcheck.check(answer)
    r = client.post("/v1/certify", json=answer)
    assert r.status_code == 200
    assert r.json()["accepted"] is True


def test_partition_answers_carry_accepted_certificates(client):
    rng = random.Random(31)
    for _ in range(8):
        spec = random_spec(rng, surd_rate=0.25)
        r = client.post("/v1/partition", json=spec)
        assert r.status_code == 200, r.text
        _accepted(client, r.json())


def test_fixed_slope_prove_answers_carry_accepted_certificates(client):
    rng = random.Random(32)
    for _ in range(4):
        spec = random_spec(rng, max_k=3, max_len=3, max_den=1, max_pq=3, surd_rate=0.0)
        body = {"spec": spec, "quantifier": rng.choice(["for-all", "exists"]),
                "outcomes": [rng.choice(["exit", "returned", "corner"])]}
        r = client.post("/v1/prove", json=body)
        assert r.status_code == 200, r.text
        a = r.json()
        assert a["method"] == "partition+certificate"
        assert a["verdict"] in ("proved", "refuted")
        _accepted(client, a)


@pytest.mark.parametrize("body", [
    {"kind": "partition"},
    {"kind": "prove", "quantifier": "for-all", "outcomes": ["exit"]}])
def test_a_job_result_carries_an_accepted_certificate(client, body):
    spec = {"chain": {"lengths": ["5", "3"], "turns": ["right"]}, "start": {"slope": "3/2"}}
    r = client.post("/v1/jobs", json={**body, "spec": spec})
    assert r.status_code in (200, 202)
    deadline = time.monotonic() + 60
    while (job := client.get(r.headers["location"]).json())["status"] not in ("done", "failed"):
        assert time.monotonic() < deadline
        time.sleep(0.1)
    assert job["status"] == "done"
    if body["kind"] == "prove":
        assert (job["result"]["verdict"], job["result"]["method"]) == \
            ("refuted", "partition+certificate")
    _accepted(client, job["result"])
