"""The quick path (service.quick) answers as the route does, on a real server (issue 11).

A request with a query string always takes FastAPI's route; the same body without one
takes the quick path when it is quick.  Both must give the same status and body, and the
quick path must have been taken (the server's event-loop counter says so).
"""

from __future__ import annotations

import httpx
import pytest

from tests.chains import WORKED
from tests.service_server import Server

pytestmark = pytest.mark.processes

ROUTE = {"budget": 100_000}  # the default, written out: it sends the request the route's way


def _specs() -> list[object]:
    out: list[object] = []
    for lengths, turns, exit_, y0, slope, heading, *_ in WORKED:
        out.append({"chain": {"lengths": lengths, "turns": turns, "exit": exit_},
                    "start": {"y0": y0, "slope": slope, "heading": heading}})
    good = out[0]
    out += [  # faults: the quick path must hand each to the route, which names the field
        {**good, "start": {**good["start"], "y0": "2"}},
        {**good, "chain": {"lengths": ["5"] * 300}},
        {"chain": good["chain"]},
        {**good, "start": {"y0": "1/3", "slope": "sqrt(2)"}},
        [good],
    ]
    return out


def test_the_quick_path_answers_as_the_route(tmp_path):
    server = Server(tmp_path).start()
    try:
        with httpx.Client(base_url=server.url, timeout=60) as http:
            before = http.get("/healthz").json()["inline"]["quick"]["answered"]
            for spec in _specs():
                quick = http.post("/v1/decide", json=spec)
                route = http.post("/v1/decide", json=spec, params=ROUTE)
                assert quick.status_code == route.status_code, (spec, quick.text, route.text)
                assert quick.json() == route.json(), spec
                assert quick.headers["content-type"] == route.headers["content-type"]
                assert quick.headers["x-content-type-options"] == "nosniff"
            after = http.get("/healthz").json()["inline"]["quick"]["answered"]
    finally:
        server.stop()
    assert after - before == len(WORKED)  # each good spec without a query string, no fault
