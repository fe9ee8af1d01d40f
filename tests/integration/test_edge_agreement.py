"""The same requests through parse_query and through the HTTP routes: the same answer, the
same error field and the same message (the table is tests/query_cases.py)."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient

from service.app import create_app
from service.config import Settings
from solver.answer import answer_json
from solver.errors import InvalidInput
from solver.query import parse_query
from tests.query_cases import CASES, Case

ROUTES = {"decide": "/v1/decide", "partition": "/v1/partition", "render": "/v1/render",
          "prove": "/v1/prove", "orbits": "/v1/orbits", "atlas": "/v1/atlas",
          "guarantee": "/v1/guarantee"}
HTTP = [c for c in CASES if c.kind in ROUTES]
BAD = [c for c in HTTP if c.error is not None]
GOOD = [c for c in HTTP if c.error is None]


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    settings = Settings(data_dir=tmp_path_factory.mktemp("edge"), workers=1, sync_wall_s=60.0)
    with TestClient(create_app(settings)) as c:
        yield c


def _post(client: TestClient, case: Case, body: object = None):
    return client.post(ROUTES[case.kind], json=case.body if body is None else body,
                       params=case.options)


def _solver_error(case: Case) -> dict[str, str]:
    with pytest.raises(InvalidInput) as info:
        parse_query(case.body, kind=case.kind, options=case.options)
    return {"type": type(info.value).__name__, "field": info.value.field,
            "message": info.value.message}


def test_every_route_has_bad_and_good_cases():
    assert {c.kind for c in BAD} == set(ROUTES) == {c.kind for c in GOOD}


@pytest.mark.parametrize("case", BAD, ids=lambda c: c.id)
def test_a_bad_request_is_the_same_error_over_http(client, case: Case):
    expected = _solver_error(case)
    assert (expected["field"], expected["message"]) == case.error
    r = _post(client, case)
    assert r.status_code == 422, r.text
    assert r.json()["error"] == expected


@pytest.mark.parametrize("case", [c for c in BAD if c.kind == "decide" and not c.options
                                  and isinstance(c.body, dict)], ids=lambda c: c.id)
def test_a_bad_spec_in_a_batch_is_the_same_error_in_its_place(client, case: Case):
    r = client.post("/v1/decide:batch", json=[case.body, case.body])
    assert r.status_code == 200, r.text
    assert [x["error"] for x in r.json()["results"]] == [_solver_error(case)] * 2


@pytest.mark.parametrize("case", [c for c in BAD if c.kind in ("prove", "orbits", "partition")
                                  and not c.options], ids=lambda c: c.id)
def test_a_bad_job_is_the_same_error(client, case: Case):
    expected = _solver_error(case)
    if case.kind == "partition":  # a partition job holds its spec under "spec"
        body = {"kind": "partition", "spec": case.body}
        expected["field"] = f"spec.{expected['field']}" if expected["field"] else "spec"
    else:
        body = {"kind": case.kind, **case.body}
    r = client.post("/v1/jobs", json=body)
    assert r.status_code == 422, r.text
    assert r.json()["error"] == expected


def _same(kind: str, ours: dict, theirs: dict) -> bool:
    if kind in ("prove", "orbits"):  # Z3's times, and so which witness it finds, may differ
        keep = ("verdict", "counterexample", "witness", "orbit")
        return [(k, k in ours, ours.get("verdict")) for k in keep] == \
            [(k, k in theirs, theirs.get("verdict")) for k in keep]
    return ours == theirs


@pytest.mark.parametrize("case", GOOD, ids=lambda c: c.id)
def test_a_good_request_is_the_same_answer_over_http(client, case: Case):
    ours = answer_json(parse_query(case.body, kind=case.kind, options=case.options))
    r = _post(client, case)
    assert r.status_code == 200, r.text
    theirs = {"svg": r.text} if case.kind == "render" else r.json()
    assert _same(case.kind, ours, theirs)
    if case.kind in ("prove", "orbits"):  # the same Z3 budgets, stated in the query text
        budgets = [[line for line in a["smtlib"].splitlines() if line.startswith("; timeout")]
                   for a in (ours, theirs)]
        assert budgets[0] == budgets[1]
        # an orbit search may need no query, and the atlas route of a range uses no Z3
        assert budgets[0] or case.kind == "orbits" or ours.get("method") == "atlas"


@pytest.mark.parametrize("kind", [["prove"], {"a": 1}, 3, "sing"])
def test_a_job_of_no_known_kind_names_the_kind(client, kind):
    r = client.post("/v1/jobs", json={"kind": kind, "spec": {}})
    assert r.status_code == 422, r.text
    assert r.json()["error"]["field"] == "kind"
