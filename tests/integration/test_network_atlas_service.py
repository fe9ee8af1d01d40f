"""The network atlas and network proofs over HTTP (``/v1/network/atlas``,
``/v1/network/prove``) against ``pipechain atlas`` / ``pipechain prove`` on the same spec:
the same answer, the same error (field), and the chain routes naming the network ones."""

from __future__ import annotations

import io
import json

import pytest
import sympy.polys  # noqa: F401  (imported before the server's parse clock runs)
from fastapi.testclient import TestClient

from cli.main import main
from service.app import create_app
from service.config import Settings

pytestmark = pytest.mark.processes  # the service's worker pools

T = {"t_junction": {"bar": "5", "stem": "3"}}
RANGE_SPEC = {"network": T, "start": {"opening": "west", "heading": "up"}}
SLOPE_SPEC = {"network": T, "start": {"opening": "west", "slope": "3/2", "heading": "up"}}


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    settings = Settings(data_dir=tmp_path_factory.mktemp("network-atlas"), workers=1,
                        decide_workers=1, sync_wall_s=60.0)
    with TestClient(create_app(settings)) as c:
        yield c


@pytest.fixture
def cli(monkeypatch, capsys):
    def go(argv, spec):
        monkeypatch.setattr("sys.stdin", io.StringIO(json.dumps([spec])))
        status = main(argv)
        return status, capsys.readouterr().out
    return go


def _same(a, b):
    """Equal apart from the wall-clock seconds."""
    for x in (a, b):
        x.get("solver", {}).pop("seconds", None)
    assert a == b


def test_the_atlas_is_the_same_on_the_cli_and_over_http(client, cli):
    status, out = cli(["atlas", "-", "--slopes", "1/2:2"], RANGE_SPEC)
    assert status == 0, out
    r = client.post("/v1/network/atlas", json={"spec": RANGE_SPEC, "slopes": ["1/2", "2"]})
    assert r.status_code == 200, r.text
    got = r.json()
    assert got == json.loads(out)
    assert got["complete"]
    assert got["area"]["total"] == "3/2"
    assert set(got["area_by_opening"]) == {"east", "south"}
    bad = client.post("/v1/network/atlas", json={"spec": RANGE_SPEC, "slopes": ["2", "1"]})
    assert bad.status_code == 422
    assert bad.json()["error"]["field"] == "slopes"
    chain_route = client.post("/v1/atlas", json={"spec": RANGE_SPEC, "slopes": ["1/2", "2"]})
    assert chain_route.status_code == 422
    assert "POST /v1/network/atlas" in chain_route.json()["error"]["message"]


@pytest.mark.parametrize(("argv", "body", "verdict"), [
    (["--for-all", "exit"], {"spec": SLOPE_SPEC, "quantifier": "for-all",
                             "outcomes": ["exit"]}, "refuted"),
    (["--exists", "south"], {"spec": SLOPE_SPEC, "quantifier": "exists",
                             "outcomes": ["south"]}, "proved"),
    (["--for-all", "exit,returned,corner"], {"spec": SLOPE_SPEC, "quantifier": "for-all",
     "outcomes": ["exit", "returned", "corner"]}, "proved"),   # certcheck.network accepts
    (["--exists", "east"], {"spec": {**SLOPE_SPEC, "start": {
        "opening": "west", "slope": "sqrt(2)", "heading": "up"}}, "quantifier": "exists",
        "outcomes": ["east"]}, "proved"),   # a rational witness offset at an irrational slope
    (["--for-all", "exit,corner", "--slope-range", "1/2:2"],
     {"spec": RANGE_SPEC, "quantifier": "for-all", "outcomes": ["exit", "corner"],
      "slope_range": ["1/2", "2"]}, "proved"),   # every element: certcheck.network_atlas
    (["--exists", "returned", "--slope-range", "1/2:2"],
     {"spec": RANGE_SPEC, "quantifier": "exists", "outcomes": ["returned"],
      "slope_range": ["1/2", "2"]}, "refuted"),   # no element, on the checker's word too
])
def test_proofs_are_the_same_on_the_cli_and_over_http(client, cli, argv, body, verdict):
    status, out = cli(["prove", "-", *argv], body["spec"])
    assert status == 0, out
    r = client.post("/v1/network/prove", json=body)
    assert r.status_code == 200, r.text
    got, want = r.json(), json.loads(out)
    _same(got, want)
    assert got["verdict"] == verdict
    if (verdict, body["quantifier"]) in (("proved", "for-all"), ("refuted", "exists")):
        assert got["bound"]["certificate"]["accepted"] is True, got["bound"]
        assert got["bound"]["certificate"]["format"] == (
            "pipechain-network-atlas-cert/1" if "slope_range" in body
            else "pipechain-network-cert/1")
    evidence = got.get("witness") or got.get("counterexample")
    if evidence is not None:   # replayed: the decision route says the same
        d = client.post("/v1/network/decide", json=evidence["spec"]).json()
        assert (d["outcome"], d["opening"]) == (evidence["outcome"], evidence["opening"])


def test_unsupported_proofs_name_the_field(client):
    for extra, field in (({"method": "z3", "slope_range": ["1", "2"]}, "method"),
                         ({"outcomes": ["north"]}, "outcomes[0]"),
                         ({"slope_range": ["1", "sqrt(2)"]}, "slope_range[1]")):
        spec = RANGE_SPEC if "slope_range" in extra else SLOPE_SPEC
        body = {"spec": spec, "quantifier": "for-all", "outcomes": ["exit"], **extra}
        r = client.post("/v1/network/prove", json=body)
        assert r.status_code == 422, r.text
        assert r.json()["error"]["field"] == field
    r = client.post("/v1/prove", json={"spec": SLOPE_SPEC, "quantifier": "for-all",
                                       "outcomes": ["exit"]})
    assert r.status_code == 422
    assert "POST /v1/network/prove" in r.json()["error"]["message"]
