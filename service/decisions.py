"""Bounded parsing and deciding for the routes: every step has a clock, a lane and a cap.

* :func:`parse_bounded`: :func:`solver.query.parse_query` on the event loop within
  ``loop_call_s`` (:func:`service.inline.on_loop`), else in the in-process lane within
  ``parse_wall_s``.  The parser's caps bound the text, but not what sympy does with a
  short one (``tan(pi/1000)``, twelve characters, takes minutes), so a slope, angle or
  velocity that is not cheap (:func:`costly_number`: its degree bound, from the syntax
  tree alone, is over :data:`CHEAP_DEGREE`) is parsed in a decision worker instead,
  within ``parse_wall_s``, or refused at once when its bound is over
  ``max_slope_degree``.  Past a clock, or over the bound, the answer is a 422
  :class:`~solver.errors.LimitReached` that names the field and the limit.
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
from service.errors import error_from_dict
from service.facade import Service
from service.inline import NOT_ON_LOOP, InlineOverrun, on_loop
from service.runner import outcome_error
from service.tasks import decide_task, parse_message
from service.workers import Ending
from solver.answer import answer_json
from solver.errors import LimitReached, PipeError
from solver.numbers.parse import degree_bound, plain_rational
from solver.query import DecideQuery, Query, parse_query

__all__ = ["CHEAP_DEGREE", "OVERRAN", "ClientGone", "clamp_trace", "costly_number",
           "decide_bounded", "loop_decision", "parse_bounded",
           "until_disconnected"]

T = TypeVar("T")

_POLL_S = 0.25  # how often a request's connection is checked while its work runs
_COSTLY = ("slope", "angle", "velocity")
CHEAP_DEGREE = 2
"""A number text whose degree bound (:func:`solver.numbers.parse.degree_bound`) is at most
this (a rational, a quadratic surd: read without sympy) is parsed in the server; any other
in a decision worker, within ``parse_wall_s``, or refused past ``max_slope_degree``."""


_RATIONAL_CHARS = frozenset("0123456789/.-+ \t")
"""The characters of a text that can only be a rational, or no number at all (no name,
no power, no parenthesis)."""


def costly_number(body: object, where: str = "") -> tuple[str, int] | None:
    """The first slope, angle or velocity text of ``body`` (its spec under ``where``) that
    is not cheap to parse: its field and degree bound, or None (any text that the parser
    rejects is left to it, which names the fault).

    The bound of a velocity ``[vx, vy]`` is the product of its components' (the slope is
    their quotient).  A slope or velocity whose texts are plain literals, or made of the
    characters of a rational only (:data:`_RATIONAL_CHARS`), is passed over at first: its
    bound is 1, or its text is no number, which makes the answer None; so where that pass
    finds nothing the answer is None, and where it finds a field the texts are read again
    in full (``tests/unit/test_service_costly.py``).
    """
    found = _costly(body, where, quick=True)
    return None if found is None else _costly(body, where, quick=False)


def _costly(body: object, where: str, *, quick: bool) -> tuple[str, int] | None:
    spec = body.get(where) if where and isinstance(body, dict) else body
    start = spec.get("start") if isinstance(spec, dict) else None
    if not isinstance(start, dict):
        return None
    for name in _COSTLY:
        value = start.get(name)
        if value is None:
            continue  # absent: nothing to parse
        texts = value if isinstance(value, list) else [value]
        skim = quick and name != "angle"  # an angle's text is read as a multiple of pi
        if not any(isinstance(t, str) and not (skim and _RATIONAL_CHARS.issuperset(t))
                   and plain_rational(t) is None for t in texts):
            continue
        field = f"{where}.start.{name}" if where else f"start.{name}"
        bound = 1
        try:
            for text in texts:
                bound *= degree_bound(text, field=field, angle=name == "angle")
        except PipeError:
            return None
        if bound > CHEAP_DEGREE:
            return field, bound
    return None


def _too_costly(message: str, field: str, limit: dict[str, int]) -> LimitReached:
    exc = LimitReached(message, limit=limit)
    exc.field = field
    exc.args = (f"{field}: {message}" if field else message,)
    return exc


async def parse_bounded(service: Service, body: object, *, kind: str,
                        options: dict[str, object] | None = None, where: str = "") -> Query:
    """``parse_query(body, ...)``: on the event loop or in the in-process lane within
    ``parse_wall_s``; a number that is not cheap (:func:`costly_number`) in a decision
    worker within ``parse_wall_s``, or refused at once past ``max_slope_degree``."""
    seconds = service.settings.parse_wall_s
    costly = costly_number(body, where)
    if costly is not None:
        return await _parse_in_worker(service, body, kind=kind, options=options or {},
                                      where=where, costly=costly)
    call = functools.partial(parse_query, body, kind=kind, options=options or {},
                             bounds=service.settings.bounds, where=where)
    with contextlib.suppress(InlineOverrun):
        query = on_loop(call, seconds=service.settings.loop_call_s)
        if query is not NOT_ON_LOOP:
            return query  # type: ignore[no-any-return]
    try:
        return await service.inline.run(call, seconds=seconds)
    except InlineOverrun:
        raise _too_costly(
            f"parsing the request took more than {seconds:g} s (PIPECHAIN_PARSE_WALL_S): a "
            "number such as tan(pi/1000) is too costly to represent exactly on this server",
            _costly_field(body, where), {"parse_wall_ms": round(seconds * 1000)}) from None


async def _parse_in_worker(service: Service, body: object, *, kind: str,
                           options: dict[str, object], where: str,
                           costly: tuple[str, int]) -> Query:
    """Parse in a decision worker (the parsed query comes back pickled), within
    ``parse_wall_s`` of the worker's CPU time (a 422 past it, naming the field) and
    ``decide_wall_s`` of wall clock (a 504: the worker waited that long for a core, or for
    the pool); a number whose degree bound is over ``max_slope_degree`` is refused
    before any work."""
    field, bound = costly
    cap, seconds = service.settings.max_slope_degree, service.settings.parse_wall_s
    if bound > cap:
        raise _too_costly(
            f"the number's degree may be up to {bound}, over this server's limit of {cap} "
            "(PIPECHAIN_MAX_SLOPE_DEGREE): building it exactly would take minutes (the "
            "bound counts root indices and the conductors of tan/sin/cos at multiples of "
            "pi, such as 4*1000 for tan(pi/1000))", field, {"max_slope_degree": cap})
    message = parse_message(body, kind=kind, options=options, where=where,
                            bounds=service.settings.bounds, cpu_s=seconds, field=field)
    outcome = await service.decide_pool.run(message, wall_s=service.settings.decide_wall_s)
    if outcome.ending is Ending.OK and outcome.result is not None:
        return outcome.result["query"]  # type: ignore[no-any-return]
    if outcome.ending is Ending.ERROR:
        raise error_from_dict(outcome.error or {})
    raise outcome_error("parse", outcome)  # 504 past the wall clock: an overloaded server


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
