"""The golden ``openapi.json`` is the app's schema; ``make openapi`` regenerates it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from service.app import app
from service.openapi import document, render

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "openapi.json"


def test_openapi_json_is_the_apps_schema():
    assert json.loads(GOLDEN.read_text()) == app.openapi(), \
        "openapi.json differs from app.openapi(): run `make openapi`"
    assert GOLDEN.read_text() == render(document())


@pytest.mark.processes
def test_python_m_service_openapi_prints_it():
    out = subprocess.run([sys.executable, "-m", "service.openapi"], cwd=ROOT, check=True,
                         capture_output=True, text=True, timeout=120).stdout
    assert json.loads(out) == app.openapi()


def test_the_schema_states_number_patterns_limits_and_the_error_shape():
    doc = app.openapi()
    schemas = doc["components"]["schemas"]

    def strings(node):
        if isinstance(node, dict):
            if node.get("type") == "string":
                yield node
            for v in node.values():
                yield from strings(v)
        elif isinstance(node, list):
            for v in node:
                yield from strings(v)

    text = next(strings(schemas["EntranceSlope"]["properties"]["y0"]))
    assert text["maxLength"] == 256
    assert text["pattern"].startswith("^")
    assert schemas["SpecIn"]["examples"]
    assert set(schemas["ErrorDetail"]["required"]) == {"type", "field", "message"}
    for path, item in doc["paths"].items():
        for method, op in item.items():
            if "requestBody" in op:
                assert {"400", "413", "422", "500"} <= set(op["responses"]), (method, path)
    batch = doc["paths"]["/v1/decide:batch"]["post"]["requestBody"]["content"]
    assert batch["application/json"]["schema"]["maxItems"] == 256


def test_links_lead_from_a_job_and_the_claim_list_to_their_readers():
    doc = app.openapi()
    ids = {op.get("operationId") for item in doc["paths"].values() for op in item.values()}
    post = doc["paths"]["/v1/jobs"]["post"]["responses"]
    for status in ("200", "202"):
        links = post[status]["links"]
        assert {link["operationId"] for link in links.values()} == \
            {"get_job", "cancel_job", "get_job_query"}
        assert all(link["parameters"] == {"job_id": "$response.body#/id"}
                   for link in links.values())
    claims = doc["paths"]["/v1/claims"]["get"]["responses"]["200"]["links"]
    assert claims["GetClaim"]["parameters"] == {"claim_id": "$response.body#/claims/0/slug"}
    assert {"get_job", "cancel_job", "get_job_query", "get_claim"} <= ids
    for item in doc["paths"].values():
        for op in item.values():
            assert "422" in op["responses"], op["operationId"]


def test_the_start_is_a_one_of_of_disjoint_objects():
    schemas = app.openapi()["components"]["schemas"]
    start = schemas["SpecIn"]["properties"]["start"]["oneOf"]
    names = [ref["$ref"].rsplit("/", 1)[1] for ref in start]
    assert names == ["EntranceSlope", "EntranceAngle", "FreeStartIn"]
    for name in names:
        assert schemas[name]["additionalProperties"] is False
    assert set(schemas["EntranceSlope"]["required"]) == {"y0", "slope"}
    assert schemas["EntranceSlope"]["properties"]["heading"]["enum"] == ["up", "down"]
    assert [r["$ref"].rsplit("/", 1)[1] for r in
            schemas["HeightsSpecIn"]["properties"]["start"]["oneOf"]] == \
        ["HeightsSlope", "HeightsAngle"]
    assert len(schemas["ProveRequest"]["oneOf"]) == 2


def test_every_limited_route_documents_its_429():
    """ClientLimits answers 429 with Retry-After on the routes of a route class: each of
    them says so in the served document (issue 11), and those that are not limited do not,
    but for the job quota of POST /v1/jobs."""
    from service.limits import route_class

    limited = []
    for path, item in app.openapi()["paths"].items():
        for method, operation in item.items():
            kind = route_class(method.upper(), path.replace("{claim_id}", "a-claim"))
            responses = operation["responses"]
            if kind is None:
                assert "429" not in responses or (method, path) == ("post", "/v1/jobs")
                continue
            limited.append(path)
            assert "Retry-After" in responses["429"]["headers"], (method, path)
            assert responses["429"]["content"]["application/json"]["schema"] == \
                {"$ref": "#/components/schemas/ErrorBody"}, (method, path)
    assert "/v1/decide" in limited
    assert "/v1/claims/{claim_id}" in limited
