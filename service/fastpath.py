"""The application class: FastAPI, with a quick ``POST /v1/decide`` answered before its stack.

A quick decision takes about 15 us; FastAPI's handling of a request around it (Starlette's
entry, its error middleware, then :class:`~service.bodylimit.BodyLimit`,
:class:`~service.hygiene.Hygiene`, :class:`~service.limits.ClientLimits` and
:class:`~service.quick.QuickDecide`, each a coroutine and a wrapped ``send``) cost about
50 us more (``bench/service.py``'s ``layers``).  :class:`PipechainAPI` answers the
request itself, before all of them, when it is one that the stack would answer on the
quick path, and does each layer's part in one place:

* ``POST /v1/decide``, no query string, a ``Content-Length`` of at most
  :data:`FAST_MAX_BYTES` (and the server's body limit), the whole body in the first
  message, which arrives within ``body_timeout_s`` (else ``BodyLimit``'s 408);
* ``Content-Type`` JSON and a strict JSON body (``Hygiene``'s own check);
* the client under its limit of decisions in flight, and counted in flight while it is
  answered (the same counters as ``ClientLimits``);
* :func:`service.quick.quick_decision` answers it (the parse and the decision within the
  event loop's clock); or the answer cache (:mod:`service.answercache`,
  ``PIPECHAIN_ANSWER_CACHE``) holds the answer it gave to the same body bytes before,
  which is then sent without parsing or deciding anything (a hit: about 10 us of CPU in
  process against 140-165 us for a new height in the 5-segment chain of
  ``bench/service.py``, on the loaded 2-core machine).

The answer is then what ``QuickDecide`` sends, with the security headers that ``Hygiene``
adds, in the same order: the same status, headers and bytes (tested side by side in
``tests/integration/test_service_fastpath.py``).  Anything else goes to FastAPI's stack
untouched, with the body replayed (the stack then gives its own answer or error, and its
``QuickDecide`` does not try the quick path twice).
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from fastapi import FastAPI

from service.answercache import AnswerCache
from service.bodylimit import (
    Message,
    Receive,
    Scope,
    Send,
    content_length,
    receive_within,
    send_body_timeout,
)
from service.hygiene import SECURITY_HEADERS, content_type_fault, strict_json
from service.quick import QUICK_COUNTS, QUICK_TRIED, quick_decision
from service.responses import dumps

__all__ = ["FAST_COUNTS", "FAST_MAX_BYTES", "PipechainAPI"]

FAST_MAX_BYTES = 16 << 10
"""The largest body the fast path reads itself; a larger one is the stack's."""

FAST_COUNTS = {"answered": 0}
"""Requests this process answered on the fast path (also counted in ``QUICK_COUNTS``)."""
_PATH = "/v1/decide"
_ANSWER_HEADERS = ((b"content-type", b"application/json"), *SECURITY_HEADERS)


class PipechainAPI(FastAPI):
    """FastAPI with the fast path of the module docstring, off until :meth:`fast_path`."""

    _fast_counts: Counter[str] | None = None
    _fast_limit = 0
    _fast_timeout_s = 10.0
    _fast_max_bytes = FAST_MAX_BYTES
    _answers: AnswerCache | None = None

    def fast_path(self, *, in_flight: Counter[str], limit: int, timeout_s: float,
                  max_bytes: int, answers: AnswerCache | None = None) -> None:
        """Turn the fast path on: ``in_flight`` and ``limit`` are
        :class:`~service.limits.ClientLimits`' decisions in flight by client and its
        limit, ``timeout_s`` and ``max_bytes`` :class:`~service.bodylimit.BodyLimit`'s;
        ``answers`` the cache of its answers by body (:mod:`service.answercache`), or None."""
        self._fast_counts, self._fast_limit = in_flight, limit
        self._fast_timeout_s = timeout_s
        self._fast_max_bytes = min(max_bytes, FAST_MAX_BYTES)
        self._answers = answers

    @property
    def answer_cache(self) -> AnswerCache | None:
        """The fast path's answers by body, when it has a cache (``/healthz``)."""
        return self._answers if self._fast_counts is not None else None

    def fast_path_off(self) -> None:
        """Every request to FastAPI's stack (the fast path's yardstick in the tests)."""
        self._fast_counts = None

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and scope["path"] == _PATH and scope["method"] == "POST" \
                and not scope.get("query_string") and self._fast_counts is not None:
            handed_on = await self._fast(scope, receive, send)
            if handed_on is None:
                return
            receive = handed_on
        await super().__call__(scope, receive, send)

    async def _fast(self, scope: Scope, receive: Receive, send: Send) -> Receive | None:
        """Answer the request (None), or the ``receive`` to hand on to the stack."""
        service = getattr(self.state, "service", None)
        length = content_length(scope)
        if service is None or length is None or not 0 < length <= self._fast_max_bytes:
            return receive
        try:
            message = await receive_within(receive, self._fast_timeout_s)
        except TimeoutError:
            await send_body_timeout(send, self._fast_timeout_s)  # as BodyLimit answers it
            return None
        body = message.get("body", b"")
        if message["type"] != "http.request" or message.get("more_body") or \
                len(body) != length or content_type_fault(scope) is not None:
            return _replay(message, receive)
        counts = self._fast_counts
        assert counts is not None
        client = scope.get("client")
        who = str(client[0]) if client else ""
        if counts[who] >= self._fast_limit:
            return _replay(message, receive)  # the stack's 429
        counts[who] += 1  # in flight while it is answered (the same counters)
        try:
            return await self._answer(scope, message, receive, send, service)
        finally:
            counts[who] -= 1
            if counts[who] <= 0:
                del counts[who]

    async def _answer(self, scope: Scope, message: Message, receive: Receive, send: Send,
                      service: Any) -> Receive | None:
        """The stored answer to the body, or the quick decision's (then stored); else the
        ``receive`` that hands the request on to the stack."""
        body = message["body"]
        cache = self._answers
        payload = cache.get(body) if cache is not None else None
        if payload is None:
            value, fault = strict_json(body)
            if fault is not None:
                return _replay(message, receive)  # Hygiene's 400
            try:
                answer = quick_decision(service, value)
            except Exception:  # a bug: the stack gives its error (and logs it)
                answer = None
            if answer is None:
                scope[QUICK_TRIED] = True
                return _replay(message, receive)
            payload = dumps(answer)
            if cache is not None:
                cache.put(body, payload)
        QUICK_COUNTS["answered"] += 1
        FAST_COUNTS["answered"] += 1
        await send({"type": "http.response.start", "status": 200,
                    "headers": [(b"content-length", str(len(payload)).encode()),
                                *_ANSWER_HEADERS]})
        await send({"type": "http.response.body", "body": payload})
        return None


def _replay(first: Message, receive: Receive) -> Receive:
    """A ``receive`` that hands out ``first`` once, then defers to ``receive``."""
    pending: list[Any] = [first]

    async def replay() -> Message:
        if pending:
            return pending.pop()  # type: ignore[no-any-return]
        return await receive()

    return replay
