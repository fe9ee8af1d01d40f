"""The same requests through parse_query, the HTTP routes and the ``pipechain`` commands:
the same answer, the same error field and the same message (the table is
tests/query_cases.py).

A case reaches the CLI as the command line that means the same request (:func:`command`):
the spec on stdin, the other members of the body and the options as flags.  A case that
no command line can state (a body key that no flag sets, a budget that is not an integer)
is left to the HTTP and parse_query tests.
"""

from __future__ import annotations

import io
import json
from typing import Any

import pytest
from fastapi.testclient import TestClient

from cli.main import main
from service.app import create_app
from service.config import Settings
from solver.answer import answer_json, escape_map, map_json
from solver.errors import InvalidInput
from solver.query import SearchQuery, parse_query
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


def _good(case: Case) -> bool:
    return case.error is None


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


@pytest.mark.processes  # the routes compute in worker processes
@pytest.mark.parametrize("case", GOOD, ids=lambda c: c.id)
def test_a_good_request_is_the_same_answer_over_http(client, case: Case):
    ours = answer_json(parse_query(case.body, kind=case.kind, options=case.options))
    r = _post(client, case)
    assert r.status_code == 200, r.text
    theirs = {"svg": r.text} if case.kind == "render" else r.json()
    assert _same(case.kind, ours, theirs)
    if case.kind in ("prove", "orbits"):  # the same Z3 budgets, stated in the query text
        assert _budget_lines(ours) == _budget_lines(theirs)
        # an orbit search may need no query, and the atlas route of a range uses no Z3
        assert _budget_lines(ours) or case.kind == "orbits" or ours.get("method") == "atlas"


def _budget_lines(answer: dict[str, Any]) -> list[str]:
    return [line for line in answer["smtlib"].splitlines() if line.startswith("; timeout")]


@pytest.mark.parametrize("kind", [["prove"], {"a": 1}, 3, "sing"])
def test_a_job_of_no_known_kind_names_the_kind(client, kind):
    r = client.post("/v1/jobs", json={"kind": kind, "spec": {}})
    assert r.status_code == 422, r.text
    assert r.json()["error"]["field"] == "kind"


# -- the same table through the CLI ---------------------------------------------------------

SEARCH = ["--target", "y0:1/2:exit", "--k", "1", "--lengths", "5", "--exits", "right",
          "--slopes", "1", "--tasks", "2", "--workers", "0", "--progress", "never"]


def _integer_flags(given: dict[str, Any], flags: dict[str, str]) -> list[str] | None:
    """``--flag N`` for each member of ``given``; None if one has no flag or is no int."""
    out: list[str] = []
    for name, value in given.items():
        if name not in flags or not isinstance(value, int) or isinstance(value, bool):
            return None
        out += [flags[name], str(value)]
    return out


def _engine_flags(options: dict[str, Any]) -> list[str] | None:
    given = dict(options)
    trace = given.pop("trace", None)
    argv = _integer_flags(given, {"budget": "--budget"})
    if argv is None or trace is None:
        return argv
    more = _integer_flags({"trace": trace}, {"trace": "--trace-cap"})
    return None if more is None else [*argv, "--trace", *more]


def _range_text(value: Any, n: int) -> str | None:
    if isinstance(value, str):
        return value
    if isinstance(value, list) and len(value) == n and all(isinstance(v, str | int)
                                                           for v in value):
        return ":".join(str(v) for v in value)
    return None


def _z3_flags(body: dict[str, Any], members: dict[str, str]) -> tuple[list[str], Any] | None:
    """The flags of a prove or orbits body, and its spec; None if a member has no flag."""
    if "spec" not in body or set(body) - {"spec", "limits", *members}:
        return None
    limits = body.get("limits", {})
    argv = _integer_flags(limits, {"timeout_ms": "--timeout-ms", "rlimit": "--rlimit"}) \
        if isinstance(limits, dict) else None
    ints = _integer_flags({k: v for k, v in body.items() if members.get(k) == "int"},
                          {k: f"--{k}" for k, v in members.items() if v == "int"})
    if argv is None or ints is None:
        return None
    return [*argv, *ints], body["spec"]


def _prove_flags(body: Any) -> tuple[list[str], Any] | None:
    if not isinstance(body, dict) or body.get("quantifier") not in ("for-all", "exists"):
        return None
    outcomes = body.get("outcomes")
    if not (isinstance(outcomes, list) and outcomes and all(isinstance(o, str) and o
                                                            and "," not in o for o in outcomes)):
        return None
    got = _z3_flags(body, {"quantifier": "", "outcomes": "", "slope_range": "", "steps": "int"})
    if got is None:
        return None
    argv, spec = got
    argv += [f"--{body['quantifier']}", ",".join(outcomes)]
    if "slope_range" in body:
        text = _range_text(body["slope_range"], 2)
        if text is None:
            return None
        argv += ["--slope-range", text]
    return argv, spec


def command(case: Case) -> tuple[list[str], Any] | None:
    """The ``pipechain`` argv and the spec on stdin that state ``case``, or None.

    The spec goes in a one-element JSON array, so that a body which is itself an array is
    one spec, not a list of specs.
    """
    body, options = case.body, case.options
    if case.kind in ("decide", "partition"):
        flags = _engine_flags(options)
        return None if flags is None else ([case.kind, "-", *flags], body)
    if case.kind == "render":
        return None if options else (["render", "-", "-o", "-"], body)
    if case.kind == "map":
        text = _range_text(options.get("slopes"), 3)  # --slopes is required
        if set(options) - {"slopes"} or text is None:
            return None
        return ["map", "-", "-o", "-", "--slopes", text], body
    if case.kind == "search":
        if options or not isinstance(body, dict) or set(body) - {"heading"}:
            return None
        heading = ["--heading", body["heading"]] if "heading" in body else []
        return ["search", *SEARCH, *heading], None
    if case.kind == "orbits":
        if not isinstance(body, dict) or "period" not in body:
            return None
        got = _z3_flags(body, {"period": "int"})
        return None if got is None else (["orbits", "-", *got[0]], got[1])
    assert case.kind == "prove"
    got = _prove_flags(body)
    return None if got is None else (["prove", "-", *got[0]], got[1])


CLI_KINDS = ("decide", "partition", "prove", "orbits", "render", "map", "search")
ON_CLI = [c for c in CASES if c.kind in CLI_KINDS and command(c) is not None]


@pytest.fixture
def cli(monkeypatch, capsys):
    """``cli(case)`` -> (status, stdout, stderr) of the case's command, in this process."""

    def go(case: Case) -> tuple[int, str, str]:
        got = command(case)
        assert got is not None
        argv, spec = got
        monkeypatch.setattr("sys.stdin", io.StringIO(json.dumps([spec])))
        status = main(argv)
        out = capsys.readouterr()
        return status, out.out, out.err

    return go


def _cli_error(cli, case: Case) -> dict[str, str]:
    status, out, _ = cli(case)
    assert status == 2, out
    [line] = out.splitlines()
    error: dict[str, str] = json.loads(line)["error"]
    return error


def test_every_command_has_bad_and_good_cases_on_the_cli():
    for kind in CLI_KINDS:
        mine = [c for c in ON_CLI if c.kind == kind]
        assert any(_good(c) for c in mine), kind
        assert not all(_good(c) for c in mine), kind
    # the faults the hand-written parsers let through: a heading and keys nobody knows
    named = {c.id for c in ON_CLI}
    assert {"prove-range-bad-heading", "prove-range-unknown-key",
            "prove-range-unknown-start-key", "map-bad-heading", "map-unknown-key",
            "map-unknown-start-key", "search-bad-heading"} <= named


@pytest.mark.parametrize("case", [c for c in ON_CLI if c.kind in ROUTES and not _good(c)],
                         ids=lambda c: c.id)
def test_a_bad_request_is_the_same_error_on_the_cli_and_over_http(client, cli, case: Case):
    r = _post(client, case)
    assert r.status_code == 422, r.text
    assert _cli_error(cli, case) == r.json()["error"]
    assert (r.json()["error"]["field"], r.json()["error"]["message"]) == case.error


@pytest.mark.parametrize("case", [c for c in ON_CLI if c.kind not in ROUTES and not _good(c)],
                         ids=lambda c: c.id)
def test_a_bad_map_or_search_is_parse_querys_error_on_the_cli(cli, case: Case):
    error = _cli_error(cli, case)
    assert error == _solver_error(case)
    assert (error["field"], error["message"]) == case.error


@pytest.mark.processes  # the routes compute in worker processes
@pytest.mark.parametrize("case", [c for c in ON_CLI if c.kind in ROUTES and _good(c)],
                         ids=lambda c: c.id)
def test_a_good_request_is_the_same_answer_on_the_cli_and_over_http(client, cli, case: Case):
    status, out, _ = cli(case)
    assert status == 0, out
    r = _post(client, case)
    assert r.status_code == 200, r.text
    if case.kind == "render":
        assert out == r.text
        return
    [line] = out.splitlines()
    ours, theirs = json.loads(line), r.json()
    assert _same(case.kind, ours, theirs)
    if case.kind in ("prove", "orbits"):  # the same Z3 budgets, stated in the query text
        assert ours["bound"] == theirs["bound"]
        assert _budget_lines(ours) == _budget_lines(theirs)


@pytest.mark.parametrize("case", [c for c in ON_CLI if c.kind not in ROUTES and _good(c)],
                         ids=lambda c: c.id)
def test_a_good_map_or_search_is_parse_querys_answer_on_the_cli(cli, case: Case):
    status, out, err = cli(case)
    assert status == 0, err
    query = parse_query(case.body, kind=case.kind, options=case.options)
    if case.kind == "map":
        assert json.loads(err) == map_json("-", escape_map(query))
        return
    assert isinstance(query, SearchQuery)
    hits = [json.loads(line) for line in out.splitlines()]
    assert hits
    assert {h["spec"]["start"]["heading"] for h in hits} <= set(query.headings)


# -- JSON numbers are read from their text: 1.0 is an integer, 4.0000000000000001 is not ------

@pytest.mark.parametrize(("text", "error"), [
    # accepted: the orbit search runs in a Z3 worker process
    pytest.param('{"spec": {"chain": {"lengths": [5.0]}, "start": {"slope": 1.0}}, '
                 '"period": 2.0}', None, marks=pytest.mark.processes),
    ('{"spec": {"chain": {"lengths": [5]}, "start": {"slope": 1}}, "period": 4.0000000000000001}',
     ("period", "must be an integer in [1, 64] (got 4.0000000000000001)")),
    ('{"spec": {"chain": {"lengths": [1e400]}, "start": {"slope": 1}}, "period": 2}',
     ("spec.chain.lengths[0]", "the integer has more than 60 digits (MAX_LITERAL_DIGITS)")),
])
def test_a_json_number_is_an_integer_exactly_when_its_text_is(client, text, error):
    r = client.post("/v1/orbits", content=text, headers={"Content-Type": "application/json"})
    if error is None:
        assert r.status_code == 200, r.text
    else:
        assert r.status_code == 422, r.text
        assert (r.json()["error"]["field"], r.json()["error"]["message"]) == error
