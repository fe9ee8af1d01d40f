"""HTTP hygiene (issue 11, point 8): strict JSON with reasons, 415, OPTIONS/HEAD, headers,
per-item batch errors."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from service.config import Settings

pytestmark = pytest.mark.processes

SPEC = {"chain": {"lengths": ["5", "3"], "turns": ["right"]},
        "start": {"y0": "1/3", "slope": "3/2"}}
JSON = {"content-type": "application/json"}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    app = create_app(Settings(data_dir=tmp_path_factory.mktemp("hygiene"), workers=1))
    with TestClient(app) as c:
        yield c


def _reason(r, status, kind):
    assert r.status_code == status, r.text
    error = r.json()["error"]
    assert error["type"] == kind
    return error["message"]


@pytest.mark.parametrize(("body", "words"), [
    (b"[" * 10_000 + b"]" * 10_000, "nested more than 64 deep"),
    (b'{"chain": ' + b"9" * 5000 + b"}", "4300"),
    (b'{"chain": "\xff\xfe"}', "not UTF-8: byte 11"),
    (b'{"chain": NaN}', "NaN is not JSON"),
    (b'{"chain": Infinity}', "Infinity is not JSON"),
    (b'{"chain": 1, "chain": 2}', "appears twice"),
])
def test_bad_json_is_400_with_its_reason(client, body, words):
    assert words in _reason(client.post("/v1/decide", content=body, headers=JSON), 400,
                            "InvalidJSON")


def test_a_wrong_content_type_is_415(client):
    r = client.post("/v1/decide", content=b"{}", headers={"content-type": "text/plain"})
    assert "application/json" in _reason(r, 415, "UnsupportedMediaType")


def test_options_and_head(client):
    r = client.options("/v1/decide")
    assert r.status_code == 204
    assert "POST" in r.headers["allow"]
    head = client.head("/healthz")
    assert head.status_code == 200
    assert head.content == b""


def test_security_headers(client):
    r = client.post("/v1/decide", json=SPEC)
    assert r.status_code == 200
    assert r.headers["x-content-type-options"] == "nosniff"
    assert r.headers["x-frame-options"] == "DENY"
    assert r.headers["referrer-policy"] == "no-referrer"


def test_a_batch_answers_a_non_object_item_in_its_place(client):
    r = client.post("/v1/decide:batch", json=[SPEC, 7, "x", SPEC])
    assert r.status_code == 200, r.text
    results = r.json()["results"]
    assert results[0]["outcome"] == results[3]["outcome"]
    assert "error" in results[1]
    assert "error" in results[2]
