"""Per-client concurrency limits (service.limits): the request past the limit gets a 429."""

from __future__ import annotations

import asyncio
import json

from service.limits import ClientLimits


def _scope(path: str, client: str, method: str = "POST") -> dict:
    return {"type": "http", "method": method, "path": path, "client": (client, 1)}


async def _call(app, scope) -> tuple[int, dict, dict]:
    sent: list[dict] = []

    async def receive():
        return {"type": "http.request", "body": b"", "more_body": False}

    async def send(message):
        sent.append(message)

    await app(scope, receive, send)
    headers = dict(sent[0].get("headers", []))
    body = json.loads(sent[1]["body"]) if sent[1].get("body") else {}
    return sent[0]["status"], headers, body


def test_the_request_past_a_clients_limit_gets_429_with_retry_after():
    async def main():
        gate = asyncio.Event()

        async def slow(scope, receive, send):
            await gate.wait()
            await send({"type": "http.response.start", "status": 200, "headers": []})
            await send({"type": "http.response.body", "body": b""})

        app = ClientLimits(slow, decides=2, queries=1)
        held = [asyncio.ensure_future(_call(app, _scope("/v1/decide", "10.0.0.1")))
                for _ in range(2)]
        held.append(asyncio.ensure_future(_call(app, _scope("/v1/prove", "10.0.0.1"))))
        await asyncio.sleep(0.01)
        status, headers, body = await _call(app, _scope("/v1/decide:batch", "10.0.0.1"))
        assert status == 429
        assert headers[b"retry-after"] == b"1"
        assert body["error"]["type"] == "QuotaExceeded"
        assert "PIPECHAIN_CLIENT_DECIDES=2" in body["error"]["message"]
        status, _, body = await _call(app, _scope("/v1/claims/x", "10.0.0.1", "GET"))
        assert status == 429
        assert "PIPECHAIN_CLIENT_QUERIES=1" in body["error"]["message"]
        # another client, and an unlimited route, are not held up
        other = asyncio.ensure_future(_call(app, _scope("/v1/decide", "10.0.0.2")))
        health = asyncio.ensure_future(_call(app, _scope("/healthz", "10.0.0.1", "GET")))
        await asyncio.sleep(0.01)
        gate.set()
        assert [r[0] for r in await asyncio.gather(*held, other, health)] == [200] * 5
        assert app.in_flight == {"decides": {}, "queries": {}}  # nothing kept per client
        # once the first ended, the client may again
        assert (await _call(app, _scope("/v1/decide", "10.0.0.1")))[0] == 200

    asyncio.run(main())


def test_every_post_route_that_decides_or_takes_a_worker_is_limited():
    """The network routes are limited like their chain counterparts (the jobs route has
    its own quota, and GET routes other than claims are not limited)."""
    from service.app import create_app
    from service.limits import route_class

    posts = {route.path for route in create_app().routes  # type: ignore[attr-defined]
             if "POST" in getattr(route, "methods", ())}
    unlimited = {p for p in posts if route_class("POST", p) is None}
    assert unlimited == {p for p in posts if p.endswith("/jobs")}, unlimited
