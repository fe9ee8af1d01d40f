"""The service in-process (TestClient): every route, the error shape, hostile input, jobs."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from service.config import Settings
from solver.answer import decision_json
from solver.decide import decide
from tests.chains import WORKED

pytestmark = pytest.mark.processes  # service workers / servers / subprocesses

DATA = Path(__file__).resolve().parent.parent / "data" / "decide.jsonl"
SPEC = {"chain": {"lengths": ["5", "3"], "turns": ["right"], "exit": "end"},
        "start": {"y0": "1/3", "slope": "3/2", "heading": "up"}}
NO_Y0 = {"chain": SPEC["chain"], "start": {"slope": "3/2"}}
# a slope-range proof whose encoding alone takes seconds: a slow job on purpose
SLOW = {"kind": "prove", "quantifier": "for-all", "outcomes": ["exit"], "steps": 80,
        "slope_range": ["1/3", "3"], "limits": {"timeout_ms": 600000},
        "spec": {"chain": {"lengths": ["7/3", "5/2", "11/4", "3"],
                           "turns": ["left", "right", "left"]}, "start": {"heading": "up"}}}


def _settings(tmp: Path, **kw) -> Settings:
    base = {"data_dir": tmp, "workers": 2, "job_concurrency": 1, "sync_wall_s": 60.0,
            "job_wall_s": 120.0, "timeout_ms": 20_000, "rlimit": 50_000_000,
            "max_rlimit": 1_000_000_000}
    return Settings(**(base | kw))


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    app = create_app(_settings(tmp_path_factory.mktemp("data")))
    with TestClient(app) as c:
        yield c


def _error(r, status):
    assert r.status_code == status, r.text
    body = r.json()
    assert set(body) == {"error"}
    assert {"type", "field", "message"} <= set(body["error"])
    return body["error"]


def _wait(client, location, statuses=("done", "failed", "cancelled"), seconds=60):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        job = client.get(location).json()
        if job["status"] in statuses:
            return job
        time.sleep(0.1)
    raise AssertionError(f"job still {job['status']} after {seconds} s")


# -- decide -----------------------------------------------------------------------------

@pytest.mark.parametrize("case", WORKED)
def test_decide_the_worked_cases_of_the_spec(client, case):
    lengths, turns, exit_, y0, slope, heading, outcome, bounces, at = case
    spec = {"chain": {"lengths": lengths, "turns": turns, "exit": exit_},
            "start": {"y0": y0, "slope": slope, "heading": heading}}
    r = client.post("/v1/decide", json=spec)
    assert r.status_code == 200
    assert (r.json()["outcome"], r.json()["bounces"], r.json()["at"]) == (outcome, bounces,
                                                                          list(at))


def test_decide_is_the_cli_json(client):
    lines = [json.loads(line) for line in DATA.read_text().splitlines()[:25]]
    for line in lines:
        r = client.post("/v1/decide", json=line["spec"])
        assert r.status_code == 200
        assert r.json() == decision_json(decide(line["spec"]))


def test_decide_an_irrational_slope_in_a_worker_with_a_trace(client):
    spec = {"chain": {"lengths": ["5"], "exit": "right"},
            "start": {"y0": "1/2", "slope": "sqrt(2)"}}
    r = client.post("/v1/decide", json=spec, params={"trace": 3})
    assert r.status_code == 200
    assert r.json() == decision_json(decide(spec, trace=3))
    assert r.json()["at"] == ["7*sqrt(2)/2", "0"]


def test_a_long_irrational_itinerary_is_served_with_shared_blocks(client):
    """A zigzag of 1,000 pipes at slope (1+sqrt(2))/100: 157,169 legs, 2.5 MB in run form,
    about 11 KB with rules; the same answer as the CLI's, uncut."""
    spec = {"chain": {"lengths": ["2"] * 1000,
                      "turns": ["left" if j % 4 < 2 else "right" for j in range(999)]},
            "start": {"y0": "1/2", "slope": "(1+sqrt(2))/100"}}
    r = client.post("/v1/decide", json=spec)
    assert r.status_code == 200
    answer = r.json()
    assert len(r.content) < 40_000
    assert "truncated" not in answer
    assert answer["itinerary"] is None
    assert answer["itinerary_rules"]
    assert answer == decision_json(decide(spec))


def test_decide_options_are_validated(client):
    assert _error(client.post("/v1/decide", json=SPEC, params={"budget": 0}), 422)["field"] == \
        "budget"
    assert _error(client.post("/v1/decide", json=SPEC, params={"trace": -1}), 422)["field"] == \
        "trace"


# -- errors -----------------------------------------------------------------------------

@pytest.mark.parametrize(("where", "text"), [
    ("y0", "__import__('os')"),
    ("y0", "__import__"),
    ("slope", "__import__('os').system('touch /tmp/pipechain-pwned')"),
    ("slope", "__import__"),
    ("slope", "exec"),
    ("slope", "lambda"),
    ("slope", "pi"),
    ("slope", "tan(1)"),
    ("slope", "2**10**10"),
])
def test_hostile_strings_are_422_and_never_evaluated(client, where, text):
    spec = {"chain": SPEC["chain"], "start": {**SPEC["start"], where: text}}
    err = _error(client.post("/v1/decide", json=spec), 422)
    assert err["field"] == f"start.{where}"
    assert err["type"] in ("InvalidInput", "InvalidNumber", "InvalidStart")
    assert not Path("/tmp/pipechain-pwned").exists()


def test_a_hostile_length_names_its_index(client):
    spec = {**SPEC, "chain": {**SPEC["chain"], "lengths": ["5", "__class__"]}}
    err = _error(client.post("/v1/decide", json=spec), 422)
    assert err["field"] == "chain.lengths[1]"


def test_a_self_intersecting_chain_names_the_segments(client):
    spec = {"chain": {"lengths": ["5", "3", "3", "3"], "turns": ["left", "left", "left"]},
            "start": {"y0": "1/2", "slope": "1"}}
    err = _error(client.post("/v1/decide", json=spec), 422)
    assert err["type"] == "SelfIntersection"
    assert err["field"] == "chain.lengths"
    assert err["segments"] == [1, 4]
    assert "R1 and R4" in err["message"]


def test_y0_out_of_range_names_the_field(client):
    spec = {"chain": SPEC["chain"], "start": {**SPEC["start"], "y0": "3/2"}}
    err = _error(client.post("/v1/decide", json=spec), 422)
    assert (err["type"], err["field"]) == ("InvalidStart", "start.y0")
    assert "0 < y0 < 1" in err["message"]


def test_invalid_json_is_400(client):
    err = _error(client.post("/v1/decide", content=b'{"chain": ',
                             headers={"content-type": "application/json"}), 400)
    assert err["type"] == "InvalidJSON"
    assert "not valid JSON" in err["message"]


def test_a_body_that_is_not_an_object_is_422(client):
    assert _error(client.post("/v1/decide", json=[1, 2]), 422)["field"] == ""
    assert _error(client.post("/v1/decide", json={"chain": SPEC["chain"]}), 422)["field"] == \
        "start"


def test_an_oversize_body_is_413_by_content_length(client):
    big = b'{"chain": "' + b"x" * (2 << 20) + b'"}'
    err = _error(client.post("/v1/decide", content=big,
                             headers={"content-type": "application/json"}), 413)
    assert err["type"] == "BodyTooLarge"
    assert "Content-Length" in err["message"]


def test_an_oversize_body_is_413_when_streamed(client):
    def chunks():
        for _ in range(40):
            yield b" " * 65536

    err = _error(client.post("/v1/decide", content=chunks(),
                             headers={"content-type": "application/json"}), 413)
    assert "more than 1048576 bytes" in err["message"]


def test_unknown_routes_and_methods_keep_the_error_shape(client):
    assert _error(client.get("/v1/nothing"), 404)["type"] == "NotFound"
    r = client.put("/v1/decide", json=SPEC)
    assert _error(r, 405)["type"] == "MethodNotAllowed"
    assert r.headers["allow"] == "POST"


# -- batch ------------------------------------------------------------------------------

def test_batch_keeps_order_and_puts_errors_in_place(client):
    bad = {"chain": SPEC["chain"], "start": {**SPEC["start"], "y0": "2"}}
    ugly = {"chain": SPEC["chain"], "start": {**SPEC["start"], "y0": "__import__('os')"}}
    surd = {"chain": SPEC["chain"], "start": {**SPEC["start"], "slope": "sqrt(2)"}}
    r = client.post("/v1/decide:batch", json=[SPEC, bad, surd, ugly, SPEC])
    assert r.status_code == 200
    results = r.json()["results"]
    assert results[0] == results[4] == decision_json(decide(SPEC))
    assert results[1]["error"]["field"] == "start.y0"
    assert results[2] == decision_json(decide(surd))
    assert results[3]["error"]["field"] == "start.y0"


def test_batch_has_a_documented_maximum(client):
    assert client.post("/v1/decide:batch", json=[SPEC] * 256).status_code == 200
    err = _error(client.post("/v1/decide:batch", json=[SPEC] * 257), 422)
    assert "256" in err["message"]
    mixed = client.post("/v1/decide:batch", json=[SPEC, 7])  # answered item by item
    assert mixed.status_code == 200
    assert mixed.json()["results"][1]["error"]["type"] == "InvalidInput"


# -- partition, prove, orbits -------------------------------------------------------------

def test_partition_and_a_repeat_from_the_store(client):
    spec = {"chain": {"lengths": ["5"], "exit": "right"}, "start": {"slope": "1"}}
    first = client.post("/v1/partition", json=spec)
    assert first.status_code == 200
    assert first.headers["x-pipechain-cache"] == "miss"
    body = first.json()
    assert [(iv["from"], iv["to"], iv["outcome"]) for iv in body["intervals"]] == \
        [("0", "1", "exit")]
    assert body["measure"] == {"exit": "1"}
    again = client.post("/v1/partition", json={"chain": {"lengths": [5], "exit": "right"},
                                               "start": {"slope": "2/2", "heading": "up"}})
    assert again.headers["x-pipechain-cache"] == "hit"
    assert again.json() == body


def test_partition_rejects_y0_and_free_starts(client):
    assert _error(client.post("/v1/partition", json=SPEC), 422)["field"] == "start.y0"
    free = {"chain": SPEC["chain"], "start": {"point": ["5/2", "1/3"], "velocity": ["1", "1"]}}
    assert _error(client.post("/v1/partition", json=free), 422)["field"] == "start.point"


def test_prove_for_all_refuted_with_a_replayed_counterexample(client):
    r = client.post("/v1/prove", json={"spec": NO_Y0, "quantifier": "for-all",
                                       "outcomes": ["exit", "returned"]})
    assert r.status_code == 200
    body = r.json()
    assert body["verdict"] == "refuted"
    assert body["counterexample"]["replayed"] is True
    assert body["counterexample"]["outcome"] == "corner"
    assert body["smtlib"].startswith("; pipechain ")
    assert "(set-logic QF_LIRA)" in body["smtlib"]
    assert body["solver"]["rlimit"] == 50_000_000


def test_prove_validation_names_fields(client):
    base = {"spec": NO_Y0, "quantifier": "exists", "outcomes": ["exit"]}
    cases = [
        ({**base, "spec": {**NO_Y0, "start": {"slope": "sqrt(2)"}}}, "spec.start.slope"),
        ({**base, "spec": SPEC}, "spec.start.y0"),
        ({**base, "steps": 10}, "steps"),
        ({**base, "slope_range": ["1", "2"]}, "spec.start.slope"),
        ({**base, "spec": {"chain": NO_Y0["chain"], "start": {}}, "slope_range": ["2", "1"]},
         "slope_range"),
        ({**base, "limits": {"rlimit": 2_000_000_000}}, "limits.rlimit"),
        ({**base, "outcomes": ["trapped"]}, "outcomes[0]"),
        ({**base, "quantifier": "forall"}, "quantifier"),
        ({**base, "spec": {"chain": {"lengths": ["5", "3", "3", "3"],
                                     "turns": ["left", "left", "left"]},
                           "start": {"slope": "1"}}}, "spec.chain.lengths"),
    ]
    for body, field in cases:
        assert _error(client.post("/v1/prove", json=body), 422)["field"] == field, body


def test_no_orbit_of_a_short_period_is_proved(client):
    r = client.post("/v1/orbits", json={"spec": NO_Y0, "period": 3})
    assert r.status_code == 200
    assert r.json()["verdict"] == "proved"
    assert r.json()["scope"]
    assert "orbit" not in r.json()
    assert _error(client.post("/v1/orbits", json={"spec": NO_Y0, "period": 65}), 422)[
        "field"] == "period"


# -- jobs -------------------------------------------------------------------------------

def test_a_job_runs_is_stored_and_is_served_again(client):
    body = {"kind": "orbits", "spec": NO_Y0, "period": 2}
    r = client.post("/v1/jobs", json=body)
    assert r.status_code == 202
    location = r.headers["location"]
    assert location == f"/v1/jobs/{r.json()['id']}"
    job = _wait(client, location)
    assert job["status"] == "done"
    assert job["result"]["verdict"] == "proved"
    assert "smtlib" not in job["result"]
    query = client.get(f"{location}/query.smt2")
    assert query.status_code == 200
    assert query.headers["content-type"].startswith("text/plain")
    assert "(check-sat)" in query.text
    again = client.post("/v1/jobs", json=body)
    assert again.status_code == 200
    assert again.json()["id"] == job["id"]
    assert "token" not in again.json()  # only the submitter may cancel
    done = client.delete(location, headers={"X-Pipechain-Token": r.json()["token"]})
    assert done.status_code == 200
    assert done.json()["status"] == "done"


def test_a_partition_job_has_no_query_text(client):
    r = client.post("/v1/jobs", json={"kind": "partition", "spec": NO_Y0})
    assert r.status_code in (200, 202)
    job = _wait(client, r.headers["location"])
    assert job["status"] == "done"
    assert job["result"]["intervals"]
    err = _error(client.get(f"{r.headers['location']}/query.smt2"), 404)
    assert "partition" in err["message"]


def test_job_validation_names_fields_under_the_kind(client):
    err = _error(client.post("/v1/jobs", json={"kind": "prove", "spec": SPEC,
                                               "quantifier": "exists", "outcomes": ["exit"]}),
                 422)
    assert err["field"] == "spec.start.y0"
    err = _error(client.post("/v1/jobs", json={"kind": "partition",
                                               "spec": {**NO_Y0, "start": {"slope": "x'"}}}),
                 422)
    assert err["field"] == "spec.start.slope"
    assert _error(client.post("/v1/jobs", json={"kind": "sing"}), 422)["field"] == "kind"


def test_cancel_a_running_job_stops_it_in_its_worker(client):
    r = client.post("/v1/jobs", json=SLOW)
    assert r.status_code == 202
    location = r.headers["location"]
    _wait(client, location, statuses=("running",))
    cancelled = client.get("/healthz").json()["workers"]["cancelled"]
    assert _error(client.delete(location), 403)["field"] == "token"
    assert _error(client.delete(location, headers={"X-Pipechain-Token": "guess"}),
                  403)["type"] == "Forbidden"
    gone = client.delete(location, headers={"X-Pipechain-Token": r.json()["token"]})
    assert gone.status_code == 200
    assert gone.json()["status"] == "cancelled"
    deadline = time.monotonic() + 10  # the worker answers the cancel and is taken back
    while client.get("/healthz").json()["workers"]["cancelled"] == cancelled:
        assert time.monotonic() < deadline
        time.sleep(0.05)
    assert client.get(location).json()["status"] == "cancelled"
    assert _error(client.get(f"{location}/query.smt2"), 404)["field"] == "job_id"
    assert client.post("/v1/decide", json=SPEC).status_code == 200


def test_unknown_and_malformed_job_ids(client):
    assert _error(client.get("/v1/jobs/" + "0" * 64), 404)["field"] == "job_id"
    assert _error(client.delete("/v1/jobs/" + "0" * 64), 404)["type"] == "NotFound"
    assert _error(client.get("/v1/jobs/not-a-key"), 422)["field"] == "job_id"


# -- claims, health ----------------------------------------------------------------------

def test_claims_list_and_an_unknown_claim(client):
    r = client.get("/v1/claims")
    assert r.status_code == 200
    assert isinstance(r.json()["claims"], list)
    err = _error(client.get("/v1/claims/no-such-claim"), 404)
    assert err["field"] == "claim_id"


def test_healthz_deep_runs_the_store_check(client):
    r = client.get("/healthz?deep=1")
    assert r.status_code == 200
    assert r.json()["status"] == "ok"
    assert _error(client.get("/healthz?deep=2"), 422)["field"] == "deep"


def test_healthz(client):
    body = client.get("/healthz").json()
    assert body["status"] == "ok"
    assert body["workers"]["size"] == 2
    assert set(body["jobs"]) == {"queued", "running", "done", "failed", "cancelled"}


# -- a misbehaving worker: crash and overrun ---------------------------------------------

@pytest.fixture(scope="module")
def rogue(tmp_path_factory):
    settings = _settings(tmp_path_factory.mktemp("rogue"), task_runner=
                         "tests.service_runners:misbehave", sync_wall_s=1.0, job_wall_s=1.0)
    with TestClient(create_app(settings)) as c:
        yield c


def test_a_crashed_worker_is_an_error_never_a_verdict(rogue):
    body = {"spec": NO_Y0, "quantifier": "for-all", "outcomes": ["exit", "returned", "corner"]}
    err = _error(rogue.post("/v1/prove", json=body), 500)
    assert err["type"] == "WorkerCrashed"
    assert "exited with status 3" in err["message"]
    r = rogue.post("/v1/jobs", json={"kind": "prove", **body})
    job = _wait(rogue, r.headers["location"])
    assert job["status"] == "failed"
    assert job["result"] is None
    assert job["error"]["error"]["type"] == "WorkerCrashed"


def test_a_synchronous_overrun_is_504_and_a_job_overrun_is_unknown(rogue):
    body = {"spec": NO_Y0, "period": 2}
    err = _error(rogue.post("/v1/orbits", json=body), 504)
    assert err["type"] == "DeadlineExceeded"
    assert "wall-clock limit of 1 s exceeded" in err["message"]
    assert "/v1/jobs" in err["message"]
    r = rogue.post("/v1/jobs", json={"kind": "orbits", **body})
    job = _wait(rogue, r.headers["location"])
    assert job["status"] == "done"
    assert job["result"]["verdict"] == "unknown"
    assert "wall-clock" in job["result"]["reason"]
    assert rogue.post("/v1/jobs", json={"kind": "orbits", **body}).status_code == 202
    assert rogue.post("/v1/decide", json=SPEC).status_code == 200


# -- render -----------------------------------------------------------------------------

def test_render_a_trajectory_and_a_partition_strip(client):
    r = client.post("/v1/render", json=SPEC)
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("image/svg+xml")
    assert r.text.startswith("<svg")
    strip = client.post("/v1/render", json=NO_Y0)
    assert strip.status_code == 200
    assert "<svg" in strip.text
    bad = {"chain": SPEC["chain"], "start": {**SPEC["start"], "y0": "__import__('os')"}}
    assert _error(client.post("/v1/render", json=bad), 422)["field"] == "start.y0"
