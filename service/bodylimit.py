"""A small ASGI middleware that answers 413 to a request body over the size limit.

It checks the ``Content-Length`` header first (no byte is read), then counts the bytes
actually streamed, so a chunked or lying client is stopped too.  Each chunk must arrive
within ``timeout_s`` (a half-sent body gets a 408 and the connection is closed).  An
accepted body is buffered (it is at most the limit) and replayed to the app unchanged.
"""

from __future__ import annotations

import asyncio
import json
import types
from collections.abc import Awaitable, Callable, Generator, MutableMapping
from typing import Any

from service.errors import BodyTooLarge, error_body, status_of

__all__ = ["ASGIApp", "BodyLimit", "Message", "Receive", "Scope", "Send", "content_length",
           "receive_within", "send_body_timeout", "send_error"]

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


class BodyLimit:
    """Wrap ``app``; HTTP request bodies over ``max_bytes`` get the 413 error body."""

    def __init__(self, app: ASGIApp, *, max_bytes: int, timeout_s: float = 10.0) -> None:
        self.app = app
        self.max_bytes = max_bytes
        self.timeout_s = timeout_s

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared = content_length(scope)
        if declared is not None and declared > self.max_bytes:
            await self._reject(send, f"the body has {declared} bytes (Content-Length)")
            return
        chunks: list[bytes] = []
        size = 0
        more = True
        while more:
            try:
                message = await receive_within(receive, self.timeout_s)
            except TimeoutError:
                await send_body_timeout(send, self.timeout_s)
                return
            if message["type"] != "http.request":  # the client went away
                await self.app(scope, _replay([], message, receive), send)
                return
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > self.max_bytes:
                await self._reject(send, f"the body has more than {self.max_bytes} bytes")
                return
            chunks.append(chunk)
            more = bool(message.get("more_body", False))
        await self.app(scope, _replay(chunks, None, receive), send)

    async def _reject(self, send: Send, what: str) -> None:
        exc = BodyTooLarge(f"{what}; the limit is {self.max_bytes} bytes")
        await send_error(send, status_of(exc), error_body(exc))


async def receive_within(receive: Receive, seconds: float) -> Message:
    """``await receive()`` within ``seconds`` (else :class:`TimeoutError`); the clock is
    set only when the message has not arrived yet.

    A server hands out a message it holds without waiting: the first step of the
    ``receive()`` coroutine then returns it, and no timer is needed (``asyncio.timeout``
    puts a handle in the loop's timer heap and cancels it: a few microseconds of a quick
    decision).  Otherwise the call goes on, from where it waits, under the clock
    (``asyncio.timeout``: no task per chunk, as ``wait_for`` would make).
    """
    call = receive()
    if not isinstance(call, types.CoroutineType):
        async with asyncio.timeout(seconds):
            return await call
    try:
        waiting = call.send(None)
    except StopIteration as done:
        return done.value  # type: ignore[no-any-return]
    async with asyncio.timeout(seconds):
        return await _resumed(call, waiting)  # type: ignore[no-any-return]


@types.coroutine
def _resumed(call: Any, waiting: Any) -> Generator[Any, Any, Any]:
    """The rest of the coroutine ``call``, which has yielded ``waiting`` to its task: what
    the task sends or throws (a cancellation, the clock's included) goes on into it."""
    while True:
        try:
            sent = yield waiting
        except BaseException as exc:
            try:
                waiting = call.throw(exc)
            except StopIteration as done:
                return done.value
        else:
            try:
                waiting = call.send(sent)
            except StopIteration as done:
                return done.value


async def send_error(send: Send, status: int, body: dict[str, Any]) -> None:
    """Answer ``status`` with the JSON ``body`` and close the connection."""
    payload = json.dumps(body).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", b"application/json"),
                            (b"content-length", str(len(payload)).encode()),
                            (b"connection", b"close")]})
    await send({"type": "http.response.body", "body": payload})


async def send_body_timeout(send: Send, timeout_s: float) -> None:
    """The 408 of a body that stopped arriving, and the connection closed."""
    await send_error(send, 408, {"error": {
        "type": "RequestTimeout", "field": "",
        "message": f"no part of the body arrived within {timeout_s:g} s "
                   "(PIPECHAIN_BODY_TIMEOUT_S)"}})


def content_length(scope: Scope) -> int | None:
    """The request's ``Content-Length`` header, or None (absent or not a number)."""
    for name, value in scope.get("headers", ()):
        if name.lower() == b"content-length":
            try:
                return int(value)
            except ValueError:
                return None
    return None


def _replay(chunks: list[bytes], pending: Message | None, receive: Receive) -> Receive:
    """A ``receive`` that hands out the buffered body once, then defers to the real one."""
    first: list[Message] = []
    if chunks or pending is None:
        first.append({"type": "http.request", "body": b"".join(chunks), "more_body": False})
    if pending is not None:
        first.append(pending)

    async def replay() -> Message:
        if first:
            return first.pop(0)
        return await receive()

    return replay
