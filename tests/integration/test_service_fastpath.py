"""The fast path of ``POST /v1/decide`` (service.fastpath) answers as FastAPI's stack does.

Two applications with the same settings, one with the fast path and one without, are
called directly (ASGI, on this process's main thread, where the event loop's clock of the
quick path works) with the same requests: quick decisions of several chains (so the
chain cache misses too), bad JSON, a wrong content type, a field out of range, duplicate
keys, a body over the limit, a body over the fast path's size, a chunked body, a query
string, a client at its limit of decisions in flight, a costly slope.  Status, headers and
body must be the same, byte for byte; and the fast path must have answered every quick
decision itself (else the test would compare the stack with itself).
"""

from __future__ import annotations

import asyncio
import json
from typing import Any

import pytest

from service.app import create_app
from service.config import Settings
from service.fastpath import FAST_COUNTS, FAST_MAX_BYTES
from tests.budget import examples

pytestmark = pytest.mark.processes  # each application starts its worker pools

JSON = [(b"content-type", b"application/json")]
CLIENT = ("127.0.0.1", 5555)


def _spec(j: int) -> dict[str, Any]:
    lengths = [f"{3 + j % 7}/{1 + j % 3}", "23/5", f"{50 + j}/7", "7/5"]
    return {"chain": {"lengths": lengths, "turns": ["right", "left", "right"]},
            "start": {"y0": f"{1 + j % 16}/17", "slope": f"{1 + j % 5}/7", "heading": "up"}}


async def _call(app: Any, body: bytes, headers: list[tuple[bytes, bytes]], *,
                query: bytes = b"", chunks: int = 1, stall: bool = False
                ) -> tuple[int, list, bytes]:
    if chunks == 1:
        headers = [*headers, (b"content-length", str(len(body)).encode())]
    scope = {"type": "http", "asgi": {"version": "3.0"}, "http_version": "1.1",
             "method": "POST", "scheme": "http", "path": "/v1/decide",
             "raw_path": b"/v1/decide", "query_string": query, "root_path": "",
             "headers": headers, "client": CLIENT, "server": ("127.0.0.1", 80), "state": {}}
    step = max(1, -(-len(body) // chunks))
    parts = [body[i:i + step] for i in range(0, len(body), step)] or [b""]
    messages = [] if stall else [
        {"type": "http.request", "body": p, "more_body": k < len(parts) - 1}
        for k, p in enumerate(parts)]
    sent: list[dict[str, Any]] = []

    async def receive() -> dict[str, Any]:
        if messages:
            return messages.pop(0)
        await asyncio.sleep(3600)  # a stalled body: the body clock answers first
        return {"type": "http.disconnect"}  # pragma: no cover

    async def send(message: dict[str, Any]) -> None:
        sent.append(message)

    await app(scope, receive, send)
    start = sent[0]
    body_out = b"".join(m.get("body", b"") for m in sent[1:])
    return start["status"], [tuple(h) for h in start.get("headers", [])], body_out


def _cases() -> list[tuple[str, bytes, list, dict[str, Any]]]:
    good = [(f"quick {j}", json.dumps(_spec(j)).encode(), JSON, {})
            for j in range(examples(40))]
    spec = json.dumps(_spec(1)).encode()
    return [
        *good,
        ("not JSON", b'{"chain": ', JSON, {}),
        ("wrong content type", spec, [(b"content-type", b"text/plain")], {}),
        ("JSON with a charset", spec, [(b"content-type", b"application/json; charset=utf-8")],
         {}),
        ("field out of range", b'{"chain": {"lengths": ["-5"]}, "start": {"y0": "1/2", '
                               b'"slope": "1"}}', JSON, {}),
        ("duplicate keys", b'{"chain": {"lengths": ["5"]}, "chain": 1}', JSON, {}),
        ("NaN", b'{"chain": NaN}', JSON, {}),
        ("invalid UTF-8", b'{"chain": "\xff"}', JSON, {}),
        ("an extra member", json.dumps({**_spec(2), "x": 1}).encode(), JSON, {}),
        ("a costly slope", json.dumps({"chain": {"lengths": ["5"]}, "start": {
            "y0": "1/2", "slope": "tan(pi/1000)"}}).encode(), JSON, {}),
        ("over the body limit", spec + b" " * 5000, JSON, {}),
        ("over the fast path's size", spec + b" " * (FAST_MAX_BYTES + 10), JSON, {}),
        ("chunked", spec, JSON, {"chunks": 3}),
        ("a query string", spec, JSON, {"query": b"trace=3"}),
        ("empty", b"", JSON, {}),
        ("a body that never comes", spec, JSON, {"stall": True}),
    ]


def test_the_fast_path_answers_as_the_stack_does(tmp_path):
    settings = Settings(data_dir=tmp_path, workers=1, decide_workers=1, max_body_bytes=4096,
                        body_timeout_s=0.3)
    fast, stack = create_app(settings), create_app(settings.replace(data_dir=tmp_path / "b"))
    stack.fast_path_off()

    async def main() -> list[tuple[str, Any, Any]]:
        out = []
        async with fast.router.lifespan_context(fast), stack.router.lifespan_context(stack):
            before = FAST_COUNTS["answered"]
            for name, body, headers, kw in _cases():
                a = await _call(fast, body, headers, **kw)
                b = await _call(stack, body, headers, **kw)
                out.append((name, a, b))
            fast_answered = FAST_COUNTS["answered"] - before
            # a client at its limit of decisions in flight: 429 on both, nothing decided
            limited = []
            for app in (fast, stack):  # the stack's counters, which the fast path shares
                limited.append(await _held(app, settings.client_decides))
            out.append(("at the client's limit", *limited))
        quick = examples(40) + 1  # the quick decisions, and the one with a charset
        return [*out, ("fast answers", fast_answered, quick)]

    results = asyncio.run(main())
    for name, a, b in results:
        assert a == b, (name, a, b)
    statuses = {name: a[0] for name, a, _ in results[:-1]}
    assert statuses["quick 0"] == 200
    assert statuses["not JSON"] == 400
    assert statuses["wrong content type"] == 415
    assert statuses["over the body limit"] == 413
    assert statuses["at the client's limit"] == 429
    assert statuses["a costly slope"] == 422
    assert statuses["a body that never comes"] == 408


async def _held(app: Any, limit: int) -> tuple[int, list, bytes]:
    """A decide while this client already has ``limit`` decisions in flight."""
    from service.limits import ClientLimits

    counts = _decides_in_flight(app, ClientLimits)
    counts[CLIENT[0]] += limit
    try:
        return await _call(app, json.dumps(_spec(3)).encode(), JSON)
    finally:
        counts[CLIENT[0]] -= limit
        if counts[CLIENT[0]] <= 0:
            del counts[CLIENT[0]]


def _decides_in_flight(app: Any, kind: type) -> Any:
    node = app.middleware_stack
    while node is not None and not isinstance(node, kind):
        node = getattr(node, "app", None)
    assert node is not None, "no ClientLimits in the stack"
    return node.in_flight["decides"]


def test_a_repeated_body_is_answered_from_the_cache_with_the_same_bytes(tmp_path):
    """The third round of the same bodies is answered from the answer cache (its hits
    count them: a body is stored when it is answered the second time), byte for byte as
    the stack answers; a stored body under a wrong content
    type, or from a client at its limit, still gets the stack's 415 and 429."""
    settings = Settings(data_dir=tmp_path, workers=1, decide_workers=1)
    fast, stack = create_app(settings), create_app(settings.replace(data_dir=tmp_path / "b"))
    stack.fast_path_off()
    bodies = [json.dumps(_spec(j)).encode() for j in range(examples(20))]

    async def main() -> None:
        async with fast.router.lifespan_context(fast), stack.router.lifespan_context(stack):
            cache = fast.answer_cache
            assert cache is not None
            expected = [await _call(stack, b, JSON) for b in bodies]
            first = [await _call(fast, b, JSON) for b in bodies]  # noted (a first offer)
            second = [await _call(fast, b, JSON) for b in bodies]  # stored
            assert cache.counts["hits"] == 0
            again = [await _call(fast, b, JSON) for b in bodies]
            assert cache.counts["hits"] == len(bodies)
            assert first == second == again == expected
            assert all(status == 200 for status, _, _ in expected)
            wrong = [(b"content-type", b"text/plain")]
            assert await _call(fast, bodies[0], wrong) == await _call(stack, bodies[0], wrong)
            assert (await _call(fast, bodies[0], wrong))[0] == 415
            limited = [await _held(app, settings.client_decides) for app in (fast, stack)]
            assert limited[0] == limited[1]
            assert limited[0][0] == 429

    asyncio.run(main())
