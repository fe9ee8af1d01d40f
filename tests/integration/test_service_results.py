"""A job's result, stored compressed, fetched whole, by byte range or by page (issue 11)."""

from __future__ import annotations

import json
import sqlite3

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from solver.answer import answer_json
from solver.query import parse_query
from tests.integration.test_service_api import NO_Y0, _settings, _wait

pytestmark = pytest.mark.processes

PAGE = 64
LEGS = 5  # the synchronous itinerary cap of this server
FIVE = {"chain": {"lengths": ["35/11", "23/5", "73/10", "59/9", "7/5"],
                  "turns": ["right", "left", "right", "right"], "exit": "end"},
        "start": {"y0": "2/17", "slope": "3/7", "heading": "up"}}


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    data = tmp_path_factory.mktemp("results")
    app = create_app(_settings(data, result_page_bytes=PAGE, max_itinerary=LEGS))
    with TestClient(app) as client:
        r = client.post("/v1/jobs", json={"kind": "partition", "spec": NO_Y0})
        job = _wait(client, r.headers["location"])
        assert job["status"] == "done"
        yield client, job, data


def test_the_result_is_stored_compressed(done):
    _, job, data = done
    with sqlite3.connect(data / "jobs.sqlite3") as db:
        stored = db.execute("SELECT result FROM jobs WHERE id = ?", (job["id"],)).fetchone()[0]
    assert isinstance(stored, bytes)
    assert stored[:1] == b"\x78"  # a zlib stream
    assert job["links"]["result"] == f"/v1/jobs/{job['id']}/result"


def test_the_whole_result_by_range_and_by_page(done):
    client, job, _ = done
    url = job["links"]["result"]
    whole = client.get(url)
    assert whole.status_code == 200
    assert whole.headers["accept-ranges"] == "bytes"
    assert json.loads(whole.content) == job["result"]
    total = len(whole.content)
    assert total > 3 * PAGE  # so that there are several pages
    pieces, start = [], 0
    while start < total:
        r = client.get(url, headers={"Range": f"bytes={start}-{start + 99}"})
        assert r.status_code == 206
        assert r.headers["content-range"] == f"bytes {start}-{min(start + 99, total - 1)}/{total}"
        pieces.append(r.content)
        start += 100
    assert b"".join(pieces) == whole.content
    tail = client.get(url, headers={"Range": "bytes=-10"})
    assert tail.status_code == 206
    assert tail.content == whole.content[-10:]
    first = client.get(url, params={"page": 0})
    pages = int(first.headers["x-pipechain-pages"])
    assert pages == -(-total // PAGE)
    body = b"".join(client.get(url, params={"page": n}).content for n in range(pages))
    assert body == whole.content


def test_past_the_end_is_416_and_no_result_is_404(done):
    client, job, _ = done
    url = job["links"]["result"]
    total = len(client.get(url).content)
    r = client.get(url, headers={"Range": f"bytes={total}-"})
    assert r.status_code == 416
    assert r.headers["content-range"] == f"bytes */{total}"
    assert client.get(url, params={"page": 10**6}).status_code == 416
    assert client.get("/v1/jobs/" + "0" * 64 + "/result").status_code == 404


def test_a_decision_cut_synchronously_is_whole_as_a_job(done):
    client, _, _ = done
    whole = answer_json(parse_query(FIVE, kind="decide", options={"trace": 50}))
    assert len(whole["itinerary"]) > LEGS
    cut = client.post("/v1/decide", json=FIVE, params={"trace": 50}).json()
    assert len(cut["itinerary"]) == LEGS
    assert cut["truncated"]["itinerary"]["total"] == len(whole["itinerary"])
    assert "/v1/jobs" in cut["truncated"]["itinerary"]["whole"]
    r = client.post("/v1/jobs", json={"kind": "decide", "spec": FIVE, "trace": 50})
    assert r.status_code == 202, r.text
    job = _wait(client, r.headers["location"])
    assert job["status"] == "done", job["error"]
    url = job["links"]["result"]
    pages = int(client.get(url, params={"page": 0}).headers["x-pipechain-pages"])
    body = b"".join(client.get(url, params={"page": n}).content for n in range(pages))
    assert json.loads(body) == whole  # uncut, and the engine's own answer
    bad = client.post("/v1/jobs", json={"kind": "decide", "spec": {**FIVE, "start": {
        **FIVE["start"], "y0": "x"}}})
    assert bad.status_code == 422
    assert bad.json()["error"]["field"] == "spec.start.y0"
