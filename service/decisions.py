"""Bounded parsing and deciding for the routes: every step has a clock, a lane and a cap.

* :func:`parse_bounded`: :func:`solver.query.parse_query` on the event loop within
  ``loop_call_s`` (:func:`service.inline.on_loop`), else in the in-process lane within
  ``parse_wall_s``.  The parser's caps bound the text, but not what sympy does with a
  short one (``tan(pi/1000)``, twelve characters, takes minutes); past the clock the
  answer is a 422 :class:`~solver.errors.LimitReached` that names the limit.
* :func:`decide_bounded`: a rational slope is decided on the event loop within
  ``loop_call_s`` (:func:`loop_decision`, no thread hop: most decisions end there); one
  that overran there, and at once an irrational slope, in a decision worker within
  ``decide_wall_s`` (504 past it).  Only a decision that the loop did not take (it is
  calm for a moment after an overrun) gets the in-process lane, within the same short
  clock (``inline_decide_s``) of CPU time.  The
  answer is capped (:mod:`service.caps`), the caps named in it.
* :func:`until_disconnected`: the work of a request is cancelled when its client goes
  away (the worker is killed, the inline thread interrupted).
"""

from __future__ import annotations

import asyncio
import contextlib
import functools
from collections.abc import Awaitable
from typing import Any, TypeVar

from starlette.requests import Request

from service.caps import WHOLE, cap_decision
from service.facade import Service
from service.inline import NOT_ON_LOOP, InlineOverrun, on_loop
from service.tasks import decide_task
from solver.answer import answer_json
from solver.errors import LimitReached
from solver.query import DecideQuery, Query, parse_query

__all__ = ["OVERRAN", "ClientGone", "clamp_trace", "decide_bounded", "decide_on_loop",
           "loop_decision", "parse_bounded",
           "until_disconnected"]

T = TypeVar("T")

_POLL_S = 0.25  # how often a request's connection is checked while its work runs
_COSTLY = ("slope", "angle", "velocity")


def _costly_field(body: object, where: str) -> str:
    """The field that most likely made a parse slow: the first slope, angle or velocity
    written with a function (``tan``, ``sqrt``, ...)."""
    spec = body.get(where) if where and isinstance(body, dict) else body
    start = spec.get("start") if isinstance(spec, dict) else None
    if isinstance(start, dict):
        for name in _COSTLY:
            value = start.get(name)
            texts = value if isinstance(value, list) else [value]
            if any(isinstance(t, str) and any(c.isalpha() for c in t) for t in texts):
                return f"{where}.start.{name}" if where else f"start.{name}"
    return where  # plain numbers: the chain as a whole was too costly


async def parse_bounded(service: Service, body: object, *, kind: str,
                        options: dict[str, object] | None = None, where: str = "") -> Query:
    """``parse_query(body, ...)`` in the in-process lane within ``parse_wall_s``."""
    seconds = service.settings.parse_wall_s
    call = functools.partial(parse_query, body, kind=kind, options=options or {},
                             bounds=service.settings.bounds, where=where)
    with contextlib.suppress(InlineOverrun):
        query = on_loop(call, seconds=service.settings.loop_call_s)
        if query is not NOT_ON_LOOP:
            return query  # type: ignore[no-any-return]
    try:
        return await service.inline.run(call, seconds=seconds)
    except InlineOverrun:
        exc = LimitReached(
            f"parsing the request took more than {seconds:g} s (PIPECHAIN_PARSE_WALL_S): a "
            "number such as tan(pi/1000) is too costly to represent exactly on this server",
            limit={"parse_wall_ms": round(seconds * 1000)})
        exc.field = _costly_field(body, where)
        exc.args = (f"{exc.field}: {exc.message}" if exc.field else exc.message,)
        raise exc from None


def clamp_trace(service: Service, options: dict[str, object]) -> int | None:
    """Lower ``options["trace"]`` to ``http_max_trace``; the asked length if it was more."""
    asked = options.get("trace")
    cap = service.settings.http_max_trace
    if isinstance(asked, int) and not isinstance(asked, bool) and asked > cap:
        options["trace"] = cap
        return asked
    return None


OVERRAN: Any = object()
"""What :func:`loop_decision` answers when the decision overran the event loop's clock."""


def loop_decision(service: Service, query: DecideQuery, *, trace_asked: int | None = None
                  ) -> Any:
    """The capped decision of a rational ``query`` if it ends within ``loop_call_s`` on
    the event loop's thread; else :data:`OVERRAN` (it was tried: nothing is left
    running), or :data:`~service.inline.NOT_ON_LOOP` (not tried: an irrational slope,
    not the main thread, or the loop is calm after an overrun)."""
    if query.spec.field is not None:
        return NOT_ON_LOOP
    try:
        answer = on_loop(answer_json, query, seconds=service.settings.loop_call_s)
    except InlineOverrun:
        return OVERRAN
    if answer is NOT_ON_LOOP:
        return NOT_ON_LOOP
    return cap_decision(answer, service.caps, trace_asked=trace_asked,
                        trace_cap=service.settings.http_max_trace, whole=WHOLE)


def decide_on_loop(service: Service, query: DecideQuery, *, trace_asked: int | None = None
                   ) -> dict[str, Any] | None:
    """:func:`loop_decision`'s answer, or None if there is none."""
    answer = loop_decision(service, query, trace_asked=trace_asked)
    return None if answer is OVERRAN or answer is NOT_ON_LOOP else answer  # type: ignore[no-any-return]


async def decide_bounded(service: Service, query: DecideQuery, spec: object, *,
                         wall_s: float | None = None, trace_asked: int | None = None,
                         on_loop_was: Any = None) -> dict[str, Any]:
    """The capped decision of ``query``: in-process if quick, else in a decision worker.

    ``on_loop_was``: what :func:`loop_decision` answered when the caller tried it (None:
    not tried, so it is tried here).  A rational decision that overran the loop's clock
    goes to the worker at once; one the loop did not take (it was calm) gets the same
    clock in the lane (``inline_decide_s``, CPU time) first.  Nothing heavier runs in
    the server process: its threads share the GIL with the event loop.
    """
    first = loop_decision(service, query, trace_asked=trace_asked) \
        if on_loop_was is None else on_loop_was
    if first is not OVERRAN and first is not NOT_ON_LOOP:
        return first  # type: ignore[no-any-return]
    answer: dict[str, Any] | None = None
    if query.spec.field is None and first is NOT_ON_LOOP:  # rational: it terminates, maybe late
        with contextlib.suppress(InlineOverrun):
            answer = await service.inline.run(answer_json, query,
                                              seconds=service.settings.inline_decide_s)
    if answer is None:
        answer = await service.compute(decide_task(query, spec), wall_s=wall_s)
    return cap_decision(answer, service.caps, trace_asked=trace_asked,
                        trace_cap=service.settings.http_max_trace, whole=WHOLE)


class ClientGone(Exception):
    """The client disconnected before its answer was ready; the work was cancelled."""


async def until_disconnected(request: Request, work: Awaitable[T]) -> T:
    """Await ``work``; cancel it (and raise :class:`ClientGone`) if the client disconnects."""
    task = asyncio.ensure_future(work)
    try:
        while True:
            done, _ = await asyncio.wait({task}, timeout=_POLL_S)
            if done:
                return task.result()
            if await request.is_disconnected():
                task.cancel()
                with contextlib.suppress(asyncio.CancelledError, Exception):
                    await task
                raise ClientGone("the client disconnected")
    finally:
        if not task.done():
            task.cancel()
