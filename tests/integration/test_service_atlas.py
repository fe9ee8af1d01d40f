"""/v1/atlas, /v1/guarantee and the two routes of /v1/prove over a slope range, over HTTP."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from service.config import Settings

pytestmark = pytest.mark.processes  # service workers

SPEC = {"chain": {"lengths": ["5", "3", "4"], "turns": ["right", "left"]},
        "start": {"heading": "up"}}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    settings = Settings(data_dir=tmp_path_factory.mktemp("atlas"), workers=1, sync_wall_s=60.0)
    with TestClient(create_app(settings)) as c:
        yield c


def test_an_atlas_is_computed_once_then_served_from_the_store(client):
    body = {"spec": SPEC, "slopes": ["1", "4"]}
    first = client.post("/v1/atlas", json=body)
    assert first.status_code == 200, first.text
    assert first.headers["x-pipechain-cache"] == "miss"
    assert first.json()["area"] == {"total": "3/4", "exit": "23/48", "returned": "13/48"}
    again = client.post("/v1/atlas", json={**body, "slopes": "1:4"})
    assert again.headers["x-pipechain-cache"] == "hit"
    assert again.json() == first.json()


def test_a_guarantee_and_an_atlas_are_different_answers(client):
    r = client.post("/v1/guarantee", json={"spec": SPEC, "slopes": ["1", "4"], "budget": 20000})
    assert r.status_code == 200, r.text
    assert r.json()["max_exit_measure"] == "1"


@pytest.mark.parametrize(("extra", "method"), [({}, "atlas"), ({"method": "z3"}, "z3"),
                                               ({"steps": 4}, "z3")])
def test_prove_over_a_range_says_which_route_gave_the_verdict(client, extra, method):
    body = {"spec": {"chain": {"lengths": ["2"]}, "start": {}}, "quantifier": "for-all",
            "outcomes": ["exit", "returned", "corner"], "slope_range": ["1/2", "1"], **extra}
    r = client.post("/v1/prove", json=body)
    assert r.status_code == 200, r.text
    assert r.json()["method"] == method
    if method == "atlas":
        assert r.json()["verdict"] == "proved"
