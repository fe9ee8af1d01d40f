"""``POST /v1/decide`` answered on the event loop, beside FastAPI's route, when it is quick.

Most decisions take a fraction of a millisecond; on the 2-core machine FastAPI's handling
of one request (routing, the dependency that calls the parser, the body model, the query
parameters, the response) took about as long again (``bench/service.py`` has the
breakdown).  :class:`QuickDecide` sits behind :class:`service.hygiene.Hygiene` (which
has checked the body and left it parsed in the scope) and answers a request when all of
these hold, else it passes the request on, untouched, to FastAPI's route:

* ``POST /v1/decide`` with no query string (so ``budget`` and ``trace`` are the defaults);
* :func:`solver.query.parse_query` accepts the body (the one parser, with the server's
  bounds) within the event-loop clock, and so does the route's body model
  (:class:`service.models.SpecIn`, the HTTP caps);
* the slope is rational and the decision ends within the event-loop clock
  (:func:`service.decisions.decide_on_loop`: ``loop_call_s``, checked by a timer).

So the answer is the route's answer, capped the same way (:mod:`service.caps`); any
fault, and any work past the clock, goes the route's way and gets the route's error or
the route's lanes.  The served OpenAPI document is the route's: nothing here changes it.
"""

from __future__ import annotations

import functools
from typing import Any

from pydantic import TypeAdapter, ValidationError

from service.bodylimit import ASGIApp, Receive, Scope, Send
from service.decisions import decide_on_loop
from service.hygiene import PARSED_BODY
from service.inline import NOT_ON_LOOP, InlineOverrun, on_loop
from service.models import SpecIn
from service.responses import dumps
from solver.errors import PipeError
from solver.query import DecideQuery, parse_query

__all__ = ["QUICK_COUNTS", "QuickDecide", "quick_decision"]

QUICK_COUNTS = {"answered": 0}
"""Requests this process answered on the quick path (``/healthz``, under ``inline``)."""

_SPEC: TypeAdapter[Any] = TypeAdapter(SpecIn)
_PATH = "/v1/decide"


def quick_decision(service: Any, body: object) -> dict[str, Any] | None:
    """The route's answer to ``body`` if it is quick to give (module docstring), else None."""
    call = functools.partial(parse_query, body, kind="decide", options={},
                             bounds=service.settings.bounds)
    try:
        query = on_loop(call, seconds=service.settings.loop_call_s)
    except (PipeError, InlineOverrun):
        return None  # the route gives the error, or parses in its lane
    if query is NOT_ON_LOOP or not isinstance(query, DecideQuery):
        return None
    try:
        _SPEC.validate_python(body)
    except ValidationError:
        return None
    return decide_on_loop(service, query)


class QuickDecide:
    """Answer quick ``POST /v1/decide`` requests before FastAPI's routing (see above)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and scope["path"] == _PATH and scope["method"] == "POST" \
                and not scope.get("query_string") and PARSED_BODY in scope:
            service = getattr(scope["app"].state, "service", None)
            answer = None if service is None else quick_decision(service, scope[PARSED_BODY])
            if answer is not None:
                QUICK_COUNTS["answered"] += 1
                payload = dumps(answer)
                await send({"type": "http.response.start", "status": 200,
                            "headers": [(b"content-length", str(len(payload)).encode()),
                                        (b"content-type", b"application/json")]})
                await send({"type": "http.response.body", "body": payload})
                return
        await self.app(scope, receive, send)
