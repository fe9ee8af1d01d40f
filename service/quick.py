"""``POST /v1/decide`` answered on the event loop, beside FastAPI's route, when it is quick.

Most decisions take a fraction of a millisecond; on the 2-core machine FastAPI's handling
of one request (routing, the dependency that calls the parser, the body model, the query
parameters, the response) took about as long again (``bench/service.py`` has the
breakdown).  :class:`QuickDecide` sits behind :class:`service.hygiene.Hygiene` (which
has checked the body and left it parsed in the scope) and answers a request when all of
these hold, else it passes the request on, untouched, to FastAPI's route:

* ``POST /v1/decide`` with no query string (so ``budget`` and ``trace`` are the defaults);
* no slope text is costly (:func:`service.decisions.costly_number`);
* :func:`solver.query.parse_query` accepts the body (the one parser, with the server's
  bounds), and so does the route's body model (:class:`service.models.SpecIn`, the HTTP
  caps: :func:`spec_accepted`); the slope is rational, and the decision ends; all of it
  within one event-loop clock (:func:`service.inline.on_loop`: ``loop_call_s``, checked by
  a timer).

So the answer is the route's answer, capped the same way (:mod:`service.caps`); any
fault, and any work past the clock, goes the route's way and gets the route's error or
the route's lanes.  The served OpenAPI document is the route's: nothing here changes it.

:class:`service.fastpath.PipechainAPI` calls :func:`quick_decision` before the whole
middleware stack for a small body in one message; :class:`QuickDecide` answers the quick
requests that reach it (a chunked body, a larger one, the fast path off), and does not try
again one that the fast path tried (:data:`QUICK_TRIED`).
"""

from __future__ import annotations

import functools
from typing import Any

from pydantic import TypeAdapter, ValidationError

from service.bodylimit import ASGIApp, Receive, Scope, Send
from service.caps import WHOLE, cap_decision
from service.decisions import costly_number
from service.hygiene import PARSED_BODY
from service.inline import NOT_ON_LOOP, InlineOverrun, on_loop
from service.models import ChainIn, DecideStart, SpecIn, entrance_slope_accepted
from service.responses import dumps
from solver.answer import answer_json
from solver.errors import PipeError
from solver.query import DecideQuery, parse_query
from solver.spec import ChainKey, chain_key

__all__ = ["QUICK_COUNTS", "QUICK_TRIED", "QuickDecide", "quick_decision", "spec_accepted"]

QUICK_COUNTS = {"answered": 0}
"""Requests this process answered on the quick path (``/healthz``, under ``inline``)."""

QUICK_TRIED = "pipechain.quick_tried"
"""A scope key: :mod:`service.fastpath` tried the quick path and it did not apply."""

_SPEC: TypeAdapter[Any] = TypeAdapter(SpecIn)
_CHAIN: TypeAdapter[Any] = TypeAdapter(ChainIn)
_START: TypeAdapter[Any] = TypeAdapter(DecideStart)
_SPEC_KEYS = frozenset({"chain", "start"})
_PATH = "/v1/decide"


@functools.lru_cache(maxsize=256)
def _chain_accepted(key: ChainKey) -> bool:
    """Whether :class:`ChainIn` accepts the plain chain object of ``key`` (its defaults
    written out, which the model reads as when they are left out)."""
    lengths, turns, exit_ = key
    try:
        _CHAIN.validate_python({"lengths": list(lengths), "turns": list(turns), "exit": exit_})
    except ValidationError:
        return False
    return True


def spec_accepted(body: object) -> bool:
    """Whether the route's body model :class:`SpecIn` accepts ``body``.

    ``SpecIn`` is an object of exactly ``chain`` (a :class:`ChainIn`) and ``start`` (a
    ``DecideStart``), extra members forbidden and no check across the two; so it accepts
    a JSON object with those two keys exactly when each model accepts its member.  A plain
    chain (:func:`solver.spec.chain_key`) is checked once per key (the last 256 are
    remembered), the start every time (an entrance start with a slope by the model's own
    field checks, :func:`~service.models.entrance_slope_accepted`, else by the model);
    any other body is checked whole.
    """
    key = chain_key(body.get("chain")) \
        if type(body) is dict and body.keys() == _SPEC_KEYS else None
    try:
        if key is None:
            _SPEC.validate_python(body)
            return True
        if not _chain_accepted(key):
            return False
        start = body["start"]  # type: ignore[index]
        if not entrance_slope_accepted(start):  # the common start, checked without pydantic
            _START.validate_python(start)
    except ValidationError:
        return False
    return True


def _decided(service: Any, body: object) -> dict[str, Any] | None:
    """The decision of ``body``, uncapped, if it is a quick one: parsed, accepted by the
    body model, its slope rational; else None."""
    query = parse_query(body, kind="decide", options={}, bounds=service.settings.bounds)
    if not isinstance(query, DecideQuery) or query.spec.field is not None or \
            not spec_accepted(body):
        return None
    return answer_json(query)


def quick_decision(service: Any, body: object) -> dict[str, Any] | None:
    """The route's answer to ``body`` if it is quick to give (module docstring), else None.

    The parse, the model check and the decision run under one clock of the event loop
    (:func:`~service.inline.on_loop`, ``loop_call_s``): each arming of that clock costs
    system calls (``setitimer`` twice, the thread's CPU clock once; a few microseconds
    each on the 2-core machine, and a chance for the scheduler to take the core), and a
    quick decision is far inside it.
    """
    if costly_number(body) is not None:
        return None  # the route parses it in a worker: not a moment of the loop's clock
    try:
        answer = on_loop(_decided, service, body, seconds=service.settings.loop_call_s)
    except (PipeError, InlineOverrun):
        return None  # the route gives the error, or takes its lanes
    if answer is None or answer is NOT_ON_LOOP:
        return None
    return cap_decision(answer, service.caps, trace_cap=service.settings.http_max_trace,
                        whole=WHOLE)


class QuickDecide:
    """Answer quick ``POST /v1/decide`` requests before FastAPI's routing (see above)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and scope["path"] == _PATH and scope["method"] == "POST" \
                and not scope.get("query_string") and PARSED_BODY in scope \
                and not scope.get(QUICK_TRIED):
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
