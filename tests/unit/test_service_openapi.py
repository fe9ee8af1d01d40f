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
