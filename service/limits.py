"""Per-client concurrency limits on the synchronous routes: a clean 429 with ``Retry-After``.

A client (its address, as the connection shows it) may have at most

* ``client_decides`` decisions in flight (``POST /v1/decide`` and ``/v1/decide:batch``),
* ``client_queries`` calls in flight that take a worker (partition, prove, orbits, render,
  atlas, guarantee, a claim),

in one server process.  One request past either is answered at once, 429 with
``Retry-After: 1`` and the error body naming the limit, and the connection is kept: the
others of that client go on, and other clients never wait behind it.  Jobs have their own
quota (``PIPECHAIN_CLIENT_JOBS``, :mod:`service.jobs`).
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from service.bodylimit import ASGIApp, Receive, Scope, Send
from service.errors import ErrorBody, QuotaExceeded, error_body
from service.responses import dumps

__all__ = ["E429_DECIDES", "E429_QUERIES", "RETRY_AFTER_S", "ClientLimits", "route_class"]

RETRY_AFTER_S = 1

_DECIDES = {("POST", p) for p in ("/v1/decide", "/v1/decide:batch", "/v1/network/decide",
                                  "/v1/network/decide:batch")}
_QUERIES = {("POST", p) for p in ("/v1/partition", "/v1/prove", "/v1/orbits", "/v1/render",
                                  "/v1/atlas", "/v1/guarantee", "/v1/network/partition",
                                  "/v1/network/orbits", "/v1/network/render",
                                  "/v1/network/atlas", "/v1/network/prove")}


def _too_many_response(what: str, variable: str) -> dict[int | str, dict[str, Any]]:
    """The 429 of a limited route, for its ``responses`` in the OpenAPI document."""
    return {429: {"model": ErrorBody, "description": f"this client has as many {what} in "
                  f"flight as it may ({variable}); retry after Retry-After seconds",
                  "headers": {"Retry-After": {"description": "seconds to wait",
                                              "schema": {"type": "integer"}}}}}


E429_DECIDES = _too_many_response("decisions", "PIPECHAIN_CLIENT_DECIDES")
"""The 429 of ``POST /v1/decide`` and ``/v1/decide:batch`` (route class ``decides``)."""
E429_QUERIES = _too_many_response("calls that take a worker", "PIPECHAIN_CLIENT_QUERIES")
"""The 429 of the routes of route class ``queries``."""


def route_class(method: str, path: str) -> str | None:
    """``"decides"``, ``"queries"`` or None (not limited here) for a request.

    >>> route_class("POST", "/v1/decide"), route_class("GET", "/v1/claims/x")
    ('decides', 'queries')
    >>> route_class("GET", "/healthz") is None
    True
    """
    if (method, path) in _DECIDES:
        return "decides"
    if (method, path) in _QUERIES or (method == "GET" and path.startswith("/v1/claims/")):
        return "queries"
    return None


class ClientLimits:
    """Wrap ``app``: at most ``decides`` / ``queries`` requests of one client at once."""

    def __init__(self, app: ASGIApp, *, decides: int, queries: int,
                 decides_in_flight: Counter[str] | None = None) -> None:
        self.app = app
        self.limits = {"decides": (decides, "PIPECHAIN_CLIENT_DECIDES"),
                       "queries": (queries, "PIPECHAIN_CLIENT_QUERIES")}
        self.in_flight: dict[str, Counter[str]] = {  # the decisions' shared with the fast path
            "decides": Counter() if decides_in_flight is None else decides_in_flight,
            "queries": Counter()}

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        kind = route_class(scope.get("method", ""), scope.get("path", "")) \
            if scope["type"] == "http" else None
        if kind is None:
            await self.app(scope, receive, send)
            return
        client = scope.get("client")
        who = str(client[0]) if client else ""
        counts = self.in_flight[kind]
        limit, name = self.limits[kind]
        if counts[who] >= limit:
            await _too_many(send, f"this client has {counts[who]} such requests in flight, "
                                  f"the most it may have ({name}={limit}); retry after "
                                  f"{RETRY_AFTER_S} s, or submit long queries to /v1/jobs")
            return
        counts[who] += 1
        try:
            await self.app(scope, receive, send)
        finally:
            counts[who] -= 1
            if counts[who] <= 0:
                del counts[who]  # no entry kept per client that has gone


async def _too_many(send: Send, message: str) -> None:
    payload = dumps(error_body(QuotaExceeded(message)))
    await send({"type": "http.response.start", "status": 429,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(payload)).encode()),
                            (b"retry-after", str(RETRY_AFTER_S).encode())]})
    await send({"type": "http.response.body", "body": payload})
