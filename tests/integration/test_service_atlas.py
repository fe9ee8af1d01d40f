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


def _wait(client, location, seconds=60.0):
    import time

    end = time.monotonic() + seconds
    while time.monotonic() < end:
        job = client.get(location).json()
        if job["status"] in ("done", "failed", "cancelled"):
            return job
        time.sleep(0.1)
    raise AssertionError(f"job {location} did not end")


@pytest.mark.parametrize("kind", ["atlas", "guarantee"])
def test_an_atlas_or_a_guarantee_runs_as_a_job_with_the_synchronous_answer(client, kind):
    body = {"spec": SPEC, "slopes": ["1", "2"], "budget": 5000}
    r = client.post("/v1/jobs", json={"kind": kind, **body})
    assert r.status_code in (200, 202), r.text
    job = _wait(client, r.headers["location"])
    assert (job["status"], job["kind"]) == ("done", kind)
    direct = client.post(f"/v1/{kind}", json=body)
    assert direct.headers["x-pipechain-cache"] == "hit"  # the job's answer, from the store
    assert direct.json() == job["result"]


@pytest.mark.parametrize("kind", ["atlas", "atlas_map"])
def test_a_job_body_is_checked_like_the_route(client, kind):
    r = client.post("/v1/jobs", json={"kind": kind, "spec": SPEC, "slopes": ["2", "1"]})
    assert r.status_code == 422
    assert r.json()["error"]["field"] == "slopes"


def test_the_exact_map_runs_as_a_job_with_the_synchronous_svg(client):
    body = {"spec": SPEC, "slopes": ["1", "3"], "budget": 5000}
    r = client.post("/v1/jobs", json={"kind": "atlas_map", **body})
    assert r.status_code in (200, 202), r.text
    job = _wait(client, r.headers["location"])
    assert (job["status"], job["kind"]) == ("done", "atlas_map"), job
    result = job["result"]
    assert set(result) == {"svg", "cells", "complete", "area", "exit_slopes"}
    direct = client.post("/v1/render/map", json=body)
    assert direct.status_code == 200, direct.text
    assert result["svg"] == direct.text
    assert result["svg"].count("data-cell=") == result["cells"] > 1
    atlas = client.post("/v1/atlas", json=body).json()
    assert result["area"] == atlas["area"]
    assert result["cells"] == len(atlas["cells"])
    # the same body is the same job; an atlas job of that body is another one
    again = client.post("/v1/jobs", json={"kind": "atlas_map", **body})
    assert again.status_code == 200
    assert again.headers["location"] == r.headers["location"]
    other = client.post("/v1/jobs", json={"kind": "atlas", **body})
    assert other.headers["location"] != r.headers["location"]


def test_the_exact_map_is_an_svg_of_the_cells(client):
    import xml.etree.ElementTree as ET

    r = client.post("/v1/render/map", json={"spec": SPEC, "slopes": "1:4"})
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("image/svg+xml")
    root = ET.fromstring(r.text)
    cells = [p for p in root.iter("{http://www.w3.org/2000/svg}polygon")
             if p.get("data-cell") is not None]
    assert len(cells) == 50
    assert client.post("/v1/render/map", json={"spec": SPEC, "slopes": "1:x"}
                       ).json()["error"]["field"] == "slopes[1]"


PIPE = {"chain": {"lengths": ["5/2"]}, "start": {"heading": "up"}}


@pytest.mark.parametrize("slopes", ["1:sqrt(2)", ["1", "sqrt(2)"]])
def test_a_range_may_end_at_a_square_root(client, slopes):
    r = client.post("/v1/guarantee", json={"spec": PIPE, "slopes": slopes})
    assert r.status_code == 200, r.text
    (exit_,) = r.json()["slopes"]["exit"]
    assert (exit_["from"], exit_["to"], exit_["to_included"]) == ("1", "sqrt(2)", True)
    at = client.post("/v1/atlas", json={"spec": PIPE, "slopes": slopes})
    assert at.status_code == 200, at.text
    assert at.json()["area"]["total"] == "1 - sqrt(2)/2"
    picture = client.post("/v1/render/map", json={"spec": PIPE, "slopes": slopes})
    assert picture.status_code == 200, picture.text
    assert ">sqrt(2)</text>" in picture.text   # the end is labelled exactly


@pytest.mark.parametrize(("slopes", "field"), [("1:cbrt(2)", "slopes[1]"),
                                               ("sqrt(2):sqrt(3)", "slopes"),
                                               (["sqrt(2)", "1"], "slopes")])
def test_an_end_the_checker_cannot_read_is_refused_naming_it(client, slopes, field):
    r = client.post("/v1/atlas", json={"spec": PIPE, "slopes": slopes})
    assert r.status_code == 422, r.text
    assert r.json()["error"]["field"] == field
