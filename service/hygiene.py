"""HTTP hygiene in front of the app: strict JSON bodies, OPTIONS and HEAD, security headers.

* A request with a body must say ``Content-Type: application/json`` (415 otherwise), and
  the body must be strict JSON: UTF-8 (400 naming the byte), no ``NaN`` / ``Infinity``,
  no duplicate keys, nested at most :data:`MAX_DEPTH` deep, no integer of more than
  Python's 4300 digits (400, each with its reason).  The parsed value is left in the
  scope (:data:`PARSED_BODY`); FastAPI parses the same bytes again where it is reached.
* ``OPTIONS`` answers 204 with ``Allow`` (the documented methods of the path), and ``HEAD``
  is a ``GET`` without its body.
* Every response carries ``X-Content-Type-Options: nosniff``, ``X-Frame-Options: DENY``,
  ``Referrer-Policy: no-referrer`` and ``Cross-Origin-Resource-Policy: same-origin``.
"""

from __future__ import annotations

import json
import re
from typing import Any

from service.bodylimit import ASGIApp, Message, Receive, Scope, Send, send_error

__all__ = ["MAX_DEPTH", "PARSED_BODY", "Hygiene", "allowed_methods", "check_body",
           "content_type_fault", "json_fault", "strict_json"]

MAX_DEPTH = 64
SECURITY_HEADERS = [(b"x-content-type-options", b"nosniff"), (b"x-frame-options", b"DENY"),
                    (b"referrer-policy", b"no-referrer"),
                    (b"cross-origin-resource-policy", b"same-origin")]
_BODY_METHODS = {"POST", "PUT", "PATCH"}
PARSED_BODY = "pipechain.body"
"""The scope key under which an accepted JSON body is left, parsed, for the app."""


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out = dict(pairs)
    if len(out) == len(pairs):
        return out
    seen: set[str] = set()
    for key, _ in pairs:  # the first key that comes again names the fault
        if key in seen:
            raise ValueError(f"the key {key!r} appears twice in one object")
        seen.add(key)
    raise AssertionError("unreachable: fewer keys than pairs means a repeat")  # pragma: no cover


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not JSON (exact numbers only)")


_DECODER = json.JSONDecoder(object_pairs_hook=_no_duplicates, parse_constant=_no_constant)
"""One decoder for every body: ``json.loads`` with these hooks builds a decoder and its
scanner on each call (a few microseconds of a quick decision)."""


def _depth(body: bytes) -> int:
    """The deepest nesting of ``[`` / ``{`` outside strings (a cheap scan, no recursion)."""
    depth = deepest = 0
    in_string = escaped = False
    for byte in body:
        if in_string:
            if escaped:
                escaped = False
            elif byte == 0x5C:
                escaped = True
            elif byte == 0x22:
                in_string = False
        elif byte == 0x22:
            in_string = True
        elif byte in (0x5B, 0x7B):
            depth += 1
            deepest = max(deepest, depth)
        elif byte in (0x5D, 0x7D):
            depth -= 1
    return deepest


def json_fault(body: bytes) -> str | None:
    """Why ``body`` is not strict JSON, or None if it is.

    >>> json_fault(b'{"a": 1, "a": 2}')
    "the body is not valid JSON: the key 'a' appears twice in one object"
    >>> json_fault(b'[NaN]')
    'the body is not valid JSON: NaN is not JSON (exact numbers only)'
    """
    return strict_json(body)[1]


def strict_json(body: bytes) -> tuple[Any, str | None]:
    """``(value, None)`` for a strict JSON ``body``, else ``(None, why not)``."""
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError as exc:
        return None, f"the body is not UTF-8: byte {exc.start} (0x{body[exc.start]:02x}) is " \
                     "invalid"
    if body.count(b"[") + body.count(b"{") > MAX_DEPTH and _depth(body) > MAX_DEPTH:
        return None, f"the body is nested more than {MAX_DEPTH} deep"  # the count bounds it
    try:
        if text.startswith("\ufeff"):  # what json.loads says of it
            raise json.JSONDecodeError("Unexpected UTF-8 BOM (decode using utf-8-sig)", text, 0)
        value = _DECODER.decode(text)
    except RecursionError:  # pragma: no cover - the depth scan comes first
        return None, f"the body is nested more than {MAX_DEPTH} deep"
    except json.JSONDecodeError as exc:
        return None, f"the body is not valid JSON: {exc.msg} (at character {exc.pos})"
    except ValueError as exc:  # duplicates, NaN, an integer over 4300 digits
        message = str(exc)
        if "digits" in message:
            message = "an integer has more digits than Python converts (4300); give " \
                      "big numbers as strings"
        return None, f"the body is not valid JSON: {message}"
    return value, None


def allowed_methods(app: Any) -> Any:
    """``path -> sorted methods`` from ``app``'s OpenAPI document (computed once)."""
    table: list[tuple[re.Pattern[str], set[str]]] = []

    def allowed(path: str) -> list[str]:
        if not table:
            for template, item in app.openapi().get("paths", {}).items():
                parts = re.split(r"\{[^}]+\}", template)
                pattern = re.compile("[^/]+".join(re.escape(p) for p in parts))
                table.append((pattern, {m.upper() for m in item}))
            if not table:  # pragma: no cover - an app without routes
                table.append((re.compile("$^"), set()))
        methods: set[str] = set()
        for pattern, names in table:
            if pattern.fullmatch(path):
                methods |= names
        if "GET" in methods:
            methods.add("HEAD")
        return sorted(methods)

    return allowed


def _header(scope: Scope, name: bytes) -> bytes | None:
    for key, value in scope.get("headers", ()):
        if key.lower() == name:
            return bytes(value)
    return None


def content_type_fault(scope: Scope) -> tuple[int, str, str] | None:
    """The 415 fault (status, type, message) of a request whose body is not said to be
    JSON (``application/json`` or ``...+json``), or None."""
    kind = (_header(scope, b"content-type") or b"").split(b";")[0].strip().lower()
    if kind == b"application/json" or kind.endswith(b"+json"):
        return None
    shown = kind.decode("latin-1") or "none"
    return (415, "UnsupportedMediaType",
            f"the body must be Content-Type: application/json (got {shown})")


def check_body(scope: Scope, body: bytes) -> tuple[tuple[int, str, str] | None, Any]:
    """(the fault: status, type, message; None) or (None, the parsed body) of a request
    with a body: its content type must be JSON and the body strict JSON."""
    if not body:
        return None, None
    wrong = content_type_fault(scope)
    if wrong is not None:
        return wrong, None
    value, fault = strict_json(body)
    return (None, value) if fault is None else ((400, "InvalidJSON", fault), None)


class Hygiene:
    """Wrap ``app`` (see the module docstring); ``allowed(path)`` gives a path's methods."""

    def __init__(self, app: ASGIApp, *, allowed: Any) -> None:
        self.app = app
        self.allowed = allowed

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def secured(message: Message) -> None:
            if message["type"] == "http.response.start":
                message["headers"] = [*message.get("headers", []), *SECURITY_HEADERS]
            await send(message)

        method = scope["method"]
        if method == "OPTIONS":
            methods = self.allowed(scope["path"])
            if not methods:
                await send_error(secured, 404, {"error": {"type": "NotFound", "field": "",
                                                          "message": "no such route"}})
                return
            await secured({"type": "http.response.start", "status": 204,
                           "headers": [(b"allow", ", ".join([*methods, "OPTIONS"]).encode())]})
            await secured({"type": "http.response.body", "body": b""})
            return
        if method == "HEAD":
            await self._head(scope, receive, secured)
            return
        if method in _BODY_METHODS:
            chunks: list[bytes] = []
            more = True
            while more:
                message = await receive()
                if message["type"] != "http.request":
                    await self.app(scope, receive, secured)
                    return
                chunks.append(message.get("body", b""))
                more = bool(message.get("more_body", False))
            body = b"".join(chunks)
            fault, value = check_body(scope, body)
            if fault is None and body:
                scope[PARSED_BODY] = value  # for service.quick: no second parse
            if fault is not None:
                status, kind, text = fault
                await send_error(secured, status, {"error": {"type": kind, "field": "",
                                                             "message": text}})
                return
            sent = False

            async def replay() -> Message:
                nonlocal sent
                if not sent:
                    sent = True
                    return {"type": "http.request", "body": body, "more_body": False}
                return await receive()

            await self.app(scope, replay, secured)
            return
        await self.app(scope, receive, secured)

    async def _head(self, scope: Scope, receive: Receive, send: Send) -> None:
        async def no_body(message: Message) -> None:
            if message["type"] == "http.response.body":
                message = {**message, "body": b""}
            await send(message)

        await self.app({**scope, "method": "GET"}, receive, no_body)
