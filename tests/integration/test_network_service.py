"""Networks over HTTP (``/v1/network/decide``, ``:batch``, ``/v1/network/render``) against
``pipechain decide`` / ``pipechain render`` and :func:`solver.query.parse_query`: the same
answer, the same error (type, field, message), the same picture."""

from __future__ import annotations

import io
import json
from typing import Any

import pytest
import sympy.polys  # noqa: F401  (imported before the server's parse clock runs)
from fastapi.testclient import TestClient

from cli.main import main
from service.app import create_app
from service.config import Settings
from solver.errors import PipeError
from solver.query import parse_query

pytestmark = pytest.mark.processes  # the service's worker pools

T = {"t_junction": {"bar": "5", "stem": "2", "at": "2"}}
RING = {"ring": {"width": "6", "height": "5", "ports": [
    {"name": "in", "side": "south", "offset": "1", "size": "1"},
    {"name": "out", "side": "north", "offset": "4", "size": "1"}]}}
CROSS = {"cross": {"east": "2", "north": "2", "west": "2", "south": "3/2"}}
WIDTH = {"variable_width": {"lengths": ["3", "4", "2"], "widths": ["1", "2", "1/2"],
                            "turns": ["left", "right"]}}
POLYGON = {"rectangles": [["0", "0", "5", "1"], ["2", "-2", "3", "0"]],
           "openings": [{"name": "west", "from": ["0", "0"], "to": ["0", "1"]},
                        {"name": "south", "from": ["2", "-2"], "to": ["3", "-2"]}]}
CHAIN = {"chain": {"lengths": ["5", "3"], "turns": ["right"], "exit": "end"}}

GOOD: dict[str, Any] = {
    "t-junction": {"network": T, "start": {"opening": "west", "offset": "1/2", "slope": "1",
                                           "heading": "down"}},
    "t-sqrt2": {"network": T, "start": {"opening": "west", "offset": "1/3",
                                        "slope": "sqrt(2)"}},
    "ring-port": {"network": RING, "start": {"opening": "in", "offset": "1/3",
                                             "slope": "3/2"}},
    "ring-trapped": {"network": {"ring": {"width": "6", "height": "5"}},
                     "start": {"point": ["1/4", "1/4"], "velocity": [3, 2]}},
    "cross": {"network": CROSS, "start": {"opening": "south", "offset": "1/5",
                                          "angle": "pi/5"}},
    "variable-width": {"network": WIDTH, "start": {"opening": "entrance", "offset": "1/2",
                                                   "slope": "2/3"}},
    "polygon": {"network": POLYGON, "start": {"opening": "south", "offset": "1/4",
                                              "slope": "3"}},
    "chain": {"network": CHAIN, "start": {"opening": "entrance", "offset": "1/3",
                                          "slope": "3/2"}},
}
BAD: dict[str, Any] = {
    "no-such-opening": {"network": T, "start": {"opening": "north", "offset": "1/2",
                                                "slope": "1"}},
    "offset-past-the-end": {"network": T, "start": {"opening": "west", "offset": "3/2",
                                                    "slope": "1"}},
    "ring-bad-side": {"network": {"ring": {"width": "6", "height": "5", "ports": [
        {"name": "in", "side": "up", "offset": "1", "size": "1"}]}},
        "start": {"opening": "in", "offset": "1/2", "slope": "1"}},
    "rectangle-of-three": {"network": {"rectangles": [["0", "0", "1"]]},
                           "start": {"point": ["1/2", "1/2"], "velocity": [1, 1]}},
    "two-kinds": {"network": {**T, **CROSS}, "start": {"opening": "west", "offset": "1/2",
                                                       "slope": "1"}},
    "no-start": {"network": T},
    "no-network": {"start": {"opening": "west", "offset": "1/2", "slope": "1"}},
    "free-start-outside": {"network": T, "start": {"point": ["9", "9"], "velocity": [1, 1]}},
    "chain-short-length": {"network": {"chain": {"lengths": ["5", "1/2", "3"],
                                                 "turns": ["left", "left"]}},
                           "start": {"opening": "entrance", "offset": "1/2", "slope": "1"}},
}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    settings = Settings(data_dir=tmp_path_factory.mktemp("networks"), workers=1,
                        decide_workers=1, sync_wall_s=60.0)
    with TestClient(create_app(settings)) as c:
        yield c


@pytest.fixture
def cli(monkeypatch, capsys):
    """``cli(argv, spec)`` -> (status, stdout) of ``pipechain`` with the spec on stdin."""

    def go(argv: list[str], spec: object) -> tuple[int, str]:
        monkeypatch.setattr("sys.stdin", io.StringIO(json.dumps([spec])))
        status = main(argv)
        return status, capsys.readouterr().out

    return go


def _solver_error(spec: object) -> dict[str, str]:
    with pytest.raises(PipeError) as info:
        parse_query(spec, kind="network")
    return {"type": type(info.value).__name__, "field": info.value.field,
            "message": info.value.message}


@pytest.mark.parametrize("name", sorted(GOOD))
def test_a_network_spec_is_the_same_answer_on_the_cli_and_over_http(client, cli, name):
    status, out = cli(["decide", "-"], GOOD[name])
    assert status == 0, out
    r = client.post("/v1/network/decide", json=GOOD[name])
    assert r.status_code == 200, r.text
    assert r.json() == json.loads(out)
    assert r.json()["outcome"] in ("exit", "returned", "trapped", "corner")


def test_every_outcome_of_the_good_specs_is_exact_and_named(client):
    answers = {n: client.post("/v1/network/decide", json=s).json() for n, s in GOOD.items()}
    assert answers["t-junction"]["opening"] == "south"
    assert answers["t-junction"]["at"] == ["5/2", "-2"]
    assert answers["ring-trapped"]["outcome"] == "trapped"
    assert answers["ring-trapped"]["period"] == 10
    assert "sqrt(2)" in " ".join(answers["t-sqrt2"]["at"])


@pytest.mark.parametrize("name", sorted(BAD))
def test_a_bad_network_spec_is_the_same_error_everywhere(client, cli, name):
    expected = _solver_error(BAD[name])
    r = client.post("/v1/network/decide", json=BAD[name])
    assert r.status_code == 422, r.text
    assert r.json()["error"] == expected
    if "network" not in BAD[name]:
        return  # pipechain decide reads a spec without a network as a chain's
    status, out = cli(["decide", "-"], BAD[name])
    assert status == 2
    assert json.loads(out)["error"] == expected


def test_a_batch_answers_each_spec_in_its_place(client):
    specs = [GOOD["t-junction"], BAD["no-such-opening"], GOOD["ring-trapped"]]
    r = client.post("/v1/network/decide:batch", json=specs)
    assert r.status_code == 200, r.text
    got = r.json()["results"]
    assert got[0] == client.post("/v1/network/decide", json=specs[0]).json()
    assert got[1]["error"] == _solver_error(specs[1])
    assert got[2]["outcome"] == "trapped"


def test_the_options_are_those_of_decide(client):
    r = client.post("/v1/network/decide", json=GOOD["t-junction"], params={"trace": 2})
    assert r.json()["trace"] == [["1/2", "0"], ["3/2", "1"]]  # from (0, 1/2), slope 1, down
    r = client.post("/v1/network/decide", json=GOOD["t-sqrt2"], params={"budget": 0})
    assert r.status_code == 422
    assert r.json()["error"]["field"] == "budget"


def test_the_picture_is_the_same_on_the_cli_and_over_http(client, cli):
    status, out = cli(["render", "-", "-o", "-"], GOOD["ring-port"])
    assert status == 0
    r = client.post("/v1/network/render", json=GOOD["ring-port"])
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("image/svg+xml")
    assert out == r.text
    assert "<polyline" in r.text
    assert ">in<" in r.text
    assert ">out<" in r.text
    r = client.post("/v1/network/render", json=BAD["no-such-opening"])
    assert r.status_code == 422
    assert r.json()["error"] == _solver_error(BAD["no-such-opening"])


def test_the_chain_routes_refuse_a_network_naming_it(client):
    for route in ("/v1/decide", "/v1/render"):
        r = client.post(route, json=GOOD["t-junction"])
        assert r.status_code == 422
        assert r.json()["error"]["field"] == "network"
        assert "POST /v1/network/decide" in r.json()["error"]["message"]


PARTITIONS: dict[str, Any] = {
    "t-junction": {"network": T, "start": {"opening": "west", "slope": "3/2"}},
    "ring-angle": {"network": RING, "start": {"opening": "in", "angle": "pi/3",
                                              "heading": "down"}},
    "chain-sqrt2": {"network": CHAIN, "start": {"opening": "entrance", "slope": "sqrt(2)"}},
}


@pytest.mark.parametrize("name", sorted(PARTITIONS))
def test_a_network_partition_is_the_same_on_the_cli_and_over_http(client, cli, name):
    status, out = cli(["partition", "-"], PARTITIONS[name])
    assert status == 0, out
    r = client.post("/v1/network/partition", json=PARTITIONS[name])
    assert r.status_code == 200, r.text
    assert r.json() == json.loads(out)
    assert r.json()["intervals"][-1]["to"] == r.json()["size"]


def test_the_network_partition_splits_by_opening(client):
    got = client.post("/v1/network/partition", json=PARTITIONS["t-junction"]).json()
    assert [(i["from"], i["to"], i["opening"]) for i in got["intervals"]] \
        == [("0", "2/3", "south"), ("2/3", "1", "east")]
    assert got["measure_by_opening"] == {"east": "1/3", "south": "2/3"}
    assert got["points"][0]["outcome"] == "corner"


def test_a_bad_network_partition_is_the_same_error_everywhere(client, cli):
    with_offset = {"network": T, "start": {"opening": "west", "offset": "1/2", "slope": "1"}}
    for spec in (with_offset, BAD["no-such-opening"] | {"start": {"opening": "north",
                                                                  "slope": "1"}}):
        with pytest.raises(PipeError) as info:
            parse_query(spec, kind="network_partition")
        expected = {"type": type(info.value).__name__, "field": info.value.field,
                    "message": info.value.message}
        r = client.post("/v1/network/partition", json=spec)
        assert r.status_code == 422, r.text
        assert r.json()["error"] == expected
        status, out = cli(["partition", "-"], spec)
        assert status == 2
        assert json.loads(out)["error"] == expected
    r = client.post("/v1/partition", json=PARTITIONS["t-junction"])
    assert r.status_code == 422
    assert r.json()["error"]["field"] == "network"
    assert "POST /v1/network/partition" in r.json()["error"]["message"]


def _finished(client, job: dict[str, Any]) -> dict[str, Any]:
    import time

    deadline = time.monotonic() + 60
    while job["status"] in ("queued", "running"):
        assert time.monotonic() < deadline, job
        time.sleep(0.05)
        job = client.get(job["links"]["self"]).json()
    return job


def test_a_network_partition_and_decision_run_as_jobs(client):
    for kind, spec, route in (("partition", PARTITIONS["ring-angle"], "/v1/network/partition"),
                              ("decide", GOOD["ring-trapped"], "/v1/network/decide")):
        r = client.post("/v1/network/jobs", json={"kind": kind, "spec": spec})
        assert r.status_code in (200, 202), r.text
        assert r.headers["location"] == f"/v1/jobs/{r.json()['id']}"
        job = _finished(client, r.json())
        assert job["status"] == "done", job
        assert job["kind"] == kind
        assert job["result"] == client.post(route, json=spec).json()
        again = client.post("/v1/network/jobs", json={"kind": kind, "spec": spec})
        assert again.json()["id"] == job["id"]  # the same job


def test_a_bad_network_job_names_the_field_under_spec(client):
    spec = {"network": T, "start": {"opening": "west", "offset": "1/2", "slope": "1"}}
    r = client.post("/v1/network/jobs", json={"kind": "partition", "spec": spec})
    assert r.status_code == 422
    assert r.json()["error"]["field"] == "spec.start.offset"
    r = client.post("/v1/network/jobs", json={"kind": "decide", "spec": BAD["no-such-opening"]})
    assert r.status_code == 422
    assert r.json()["error"]["field"] == "spec.start.opening"
    r = client.post("/v1/network/jobs", json={"kind": "prove", "spec": GOOD["t-junction"]})
    assert r.status_code == 422


ORBITS = {"spec": {"network": {"ring": {"width": "5", "height": "4", "ports": [
    {"name": "in", "side": "south", "offset": "1", "size": "1"}]}}, "start": {"slope": "3/2"}},
    "period": 16}


def test_network_orbits_are_the_same_on_the_cli_and_over_http(client, cli):
    status, out = cli(["orbits", "-", "--period", "16"], ORBITS["spec"])
    assert status == 0, out
    r = client.post("/v1/network/orbits", json=ORBITS)
    assert r.status_code == 200, r.text
    got = r.json()
    assert got == json.loads(out)
    assert got["verdict"] == "refuted"
    assert got["orbit"]["period"] == 16
    replay = client.post("/v1/network/decide", json=got["orbit"]["spec"]).json()
    assert (replay["outcome"], replay["period"]) == ("trapped", 16)
    bad = {**ORBITS, "spec": {**ORBITS["spec"], "start": {"slope": "sqrt(2)"}}}
    r = client.post("/v1/network/orbits", json=bad)
    assert r.status_code == 422
    assert r.json()["error"]["field"] == "spec.start.slope"
    r = client.post("/v1/orbits", json=ORBITS)
    assert r.status_code == 422
    assert "POST /v1/network/orbits" in r.json()["error"]["message"]


def test_a_network_orbit_search_runs_as_a_job(client):
    """``{"kind": "orbits"}`` with the orbits route's body: the job's result is the route's
    answer (the SMT-LIB of the orbit searches is empty: no solver), the same body is the
    same job, and a bad slope is named under its field."""
    r = client.post("/v1/network/jobs", json={"kind": "orbits", **ORBITS})
    assert r.status_code in (200, 202), r.text
    job = _finished(client, r.json())
    assert job["status"] == "done", job
    assert job["kind"] == "orbits"
    want = client.post("/v1/network/orbits", json=ORBITS).json()
    assert {k: v for k, v in job["result"].items() if k != "smtlib"} == \
        {k: v for k, v in want.items() if k != "smtlib"}
    assert job["result"]["verdict"] == "refuted"
    again = client.post("/v1/network/jobs", json={"kind": "orbits", **ORBITS})
    assert again.json()["id"] == job["id"]
    bad = {"kind": "orbits", **ORBITS, "spec": {**ORBITS["spec"], "start": {"slope": "sqrt(2)"}}}
    r = client.post("/v1/network/jobs", json=bad)
    assert r.status_code == 422
    assert r.json()["error"]["field"] == "spec.start.slope"
    r = client.post("/v1/network/jobs", json={"kind": "orbits", **ORBITS, "period": 0})
    assert r.status_code == 422
