"""The service's errors, their one JSON shape, and the one map from error to HTTP status.

The service's own errors join the solver's tree (:mod:`solver.errors`) under
:class:`ServiceError`::

    PipeError                                   status
    ├── InvalidInput (ValueError)               422   bad spec, options or query
    │   └── ...  (InvalidNumber, InvalidChain, SelfIntersection, InvalidStart)
    ├── LimitReached (RuntimeError)             422   the query needs more than a stated cap
    ├── SolverFailure (RuntimeError)            500   Z3 failed (not an honest unknown)
    ├── EngineInvariant (AssertionError)        500   a proven invariant failed: a bug
    ├── ReplayMismatch (AssertionError)         500   a model did not replay: a bug
    └── ServiceError
        ├── InvalidJSON (ValueError)            400   the body is not JSON
        ├── Forbidden (PermissionError)         403   DELETE of a job without its token
        ├── NotFound (LookupError)              404   no such job, claim or query text
        ├── BodyTooLarge                        413   the body is over the size limit
        ├── QuotaExceeded                       429   too many queued jobs of one client
        ├── StoreUnavailable                    503   the job store fails its check
        ├── DeadlineExceeded (TimeoutError)     504   a synchronous call ran out of time
        ├── StoreFull                           507   the job store is at its byte cap
        ├── WorkerCrashed (RuntimeError)        500   the worker process died
        └── TaskFailed (RuntimeError)           500   an unexpected exception in a worker

Every error response, whatever its status, has the body ``{"error": {"type", "field",
"message"}}`` (:class:`ErrorBody`); ``field`` is a dotted path into the request such as
``start.y0`` or ``chain.lengths[2]``, or ``""``.  A self-intersection adds ``segments``.
:func:`status_of` is the only place that turns an error into a status.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Sequence
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from pydantic import BaseModel, ConfigDict, Field
from starlette.exceptions import HTTPException

from service.responses import JSONResponse
from solver import errors as solver_errors
from solver.answer import error_json
from solver.errors import InvalidInput, PipeError, SelfIntersection

__all__ = [
    "ERROR_RESPONSES",
    "BodyTooLarge",
    "DeadlineExceeded",
    "ErrorBody",
    "ErrorDetail",
    "Forbidden",
    "InvalidJSON",
    "NotFound",
    "QuotaExceeded",
    "ServiceError",
    "StoreFull",
    "StoreUnavailable",
    "TaskFailed",
    "WorkerCrashed",
    "error_body",
    "error_from_dict",
    "error_response",
    "install_handlers",
    "status_of",
]

log = logging.getLogger("service")


class ServiceError(PipeError):
    """Root of the errors that the service itself raises."""


class InvalidJSON(ServiceError, ValueError):
    """The request body is not valid JSON."""


class NotFound(ServiceError, LookupError):
    """No such job, claim or query text; the message says which and why."""


class Forbidden(ServiceError, PermissionError):
    """The request lacks the credential an action needs (a job's token)."""


class QuotaExceeded(ServiceError):
    """A client has as many queued or running jobs as it may."""


class StoreFull(ServiceError):
    """The job store is at its byte cap."""


class StoreUnavailable(ServiceError):
    """The job store fails its integrity check."""


class BodyTooLarge(ServiceError):
    """The request body is larger than the configured limit."""


class DeadlineExceeded(ServiceError, TimeoutError):
    """A synchronous call ran past its wall clock; its worker was killed."""


class WorkerCrashed(ServiceError, RuntimeError):
    """The worker process died (a signal, the address-space limit) before it answered."""


class TaskFailed(ServiceError, RuntimeError):
    """An exception that is not a :class:`PipeError` escaped a worker's task: a bug."""


_STATUS: tuple[tuple[type[PipeError], int], ...] = (
    (InvalidJSON, 400),
    (Forbidden, 403),
    (NotFound, 404),
    (BodyTooLarge, 413),
    (InvalidInput, 422),
    (solver_errors.LimitReached, 422),
    (QuotaExceeded, 429),
    (StoreUnavailable, 503),
    (DeadlineExceeded, 504),
    (StoreFull, 507),
    (PipeError, 500),
)

_BY_NAME: dict[str, type[PipeError]] = {
    cls.__name__: cls
    for cls in (*(getattr(solver_errors, n) for n in solver_errors.__all__),
                ServiceError, InvalidJSON, NotFound, BodyTooLarge, DeadlineExceeded,
                WorkerCrashed, TaskFailed, Forbidden, QuotaExceeded, StoreFull,
                StoreUnavailable)
}


def status_of(exc: PipeError) -> int:
    """The HTTP status of an error (see the module docstring).

    >>> status_of(InvalidInput("must be > 0", field="start.slope"))
    422
    """
    for cls, status in _STATUS:
        if isinstance(exc, cls):
            return status
    return 500  # pragma: no cover - PipeError is last in the table


class ErrorDetail(BaseModel):
    """What went wrong, and where in the request."""

    model_config = ConfigDict(extra="allow")

    type: str = Field(description="the error's class, e.g. InvalidNumber, SelfIntersection",
                      examples=["InvalidNumber"])
    field: str = Field(description="dotted path into the request, or '' for the whole of it",
                       examples=["start.y0"])
    message: str = Field(examples=["a rational number is required (an integer, p/q or an "
                                   "exact decimal)"])
    segments: list[int] | None = Field(
        default=None, description="the two segments (1-based) that overlap or touch, for a "
                                  "SelfIntersection")


class ErrorBody(BaseModel):
    """The one shape of every error response."""

    error: ErrorDetail

    model_config = ConfigDict(json_schema_extra={"examples": [
        {"error": {"type": "SelfIntersection", "field": "chain.lengths",
                   "message": "segments R1 and R4 overlap or touch; the pipe must be a "
                              "simple polygon", "segments": [1, 4]}}]})


ERROR_RESPONSES: dict[int | str, dict[str, Any]] = {
    400: {"model": ErrorBody, "description": "the body is not strict JSON (UTF-8, no NaN, no "
                                            "duplicate keys, bounded depth); the message "
                                            "says why"},
    413: {"model": ErrorBody, "description": "the body is larger than the server's limit"},
    415: {"model": ErrorBody, "description": "the body is not Content-Type: application/json"},
    422: {"model": ErrorBody, "description": "invalid input; `field` says where"},
    500: {"model": ErrorBody, "description": "a solver or worker failure (never a verdict)"},
}


def error_body(exc: PipeError) -> dict[str, Any]:
    """``{"error": exc.as_dict()}``, built by :func:`solver.answer.error_json`."""
    return error_json(exc)


def error_response(exc: PipeError, headers: dict[str, str] | None = None) -> JSONResponse:
    """The JSON response for an error, with its status from :func:`status_of`."""
    status = status_of(exc)
    if status >= 500:
        log.warning("%s: %s", type(exc).__name__, exc)
    return JSONResponse(error_body(exc), status_code=status, headers=headers)


def error_from_dict(d: dict[str, Any]) -> PipeError:
    """Rebuild an error that a worker process sent as ``as_dict()``.

    >>> e = error_from_dict({"type": "InvalidStart", "field": "start.y0", "message": "bad"})
    >>> type(e).__name__, e.field, status_of(e)
    ('InvalidStart', 'start.y0', 422)
    """
    cls = _BY_NAME.get(str(d.get("type")), TaskFailed)
    exc = cls.__new__(cls)
    PipeError.__init__(exc, str(d.get("message", "")), field=str(d.get("field", "")))
    if isinstance(exc, SelfIntersection):
        exc.segments = tuple(d.get("segments") or (0, 0))  # type: ignore[assignment]
    if isinstance(exc, solver_errors.LimitReached):
        exc.limit = dict(d.get("limit") or {})
    return exc


def field_path(loc: Sequence[int | str], tags: frozenset[str] = frozenset()) -> str:
    """A pydantic error location as a dotted path, without its ``body``/``query`` head.

    >>> field_path(("body", "chain", "lengths", 2))
    'chain.lengths[2]'
    >>> field_path(("body", "prove", "spec", "start", "y0"), frozenset({"prove"}))
    'spec.start.y0'
    """
    out = ""
    for n, part in enumerate(loc):
        if n == 0 and part in ("body", "query", "path", "header", "cookie"):
            continue
        if n == 1 and part in tags:  # the tag of a discriminated union, not a field
            continue
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out = f"{out}.{part}" if out else str(part)
    return out


def from_validation(errors: Sequence[Any], tags: frozenset[str] = frozenset()) -> PipeError:
    """The first of pydantic's errors as an :class:`InvalidJSON` or :class:`InvalidInput`."""
    if not errors:
        return InvalidInput("the request is invalid")
    first = errors[0]
    if first.get("type") == "json_invalid":
        where = first.get("loc", ("body", 0))
        reason = (first.get("ctx") or {}).get("error", "invalid JSON")
        pos = where[1] if len(where) > 1 else 0
        return InvalidJSON(f"the body is not valid JSON: {reason} (at character {pos})")
    field = field_path(first.get("loc", ()), tags)
    if first.get("type") in ("union_tag_invalid", "union_tag_not_found"):
        tag = str((first.get("ctx") or {}).get("discriminator", "")).strip("'")
        field = f"{field}.{tag}" if field else tag
    message = str(first.get("msg", "is invalid"))
    if first.get("type") == "missing":
        message = "is required" if field else "a JSON body is required"
    else:
        got = first.get("input")
        if isinstance(got, str | int | float) and not isinstance(got, bool):
            text = repr(got)
            message += f" (got {text[:60]}{'...' if len(text) > 60 else ''})"
    if len(errors) > 1:
        message += f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})"
    return InvalidInput(message, field=field)


def _allowed(request: Request) -> list[str]:
    """The documented methods of the request's path (for ``Allow`` on a 405)."""
    methods: set[str] = set()
    for template, item in request.app.openapi().get("paths", {}).items():
        parts = re.split(r"\{[^}]+\}", template)
        if re.fullmatch("[^/]+".join(re.escape(p) for p in parts), request.url.path):
            methods |= {m.upper() for m in item}
    return sorted(methods)


_HTTP_TYPES = {400: ("InvalidJSON", "the body could not be parsed"),
               404: ("NotFound", "no such route"), 405: ("MethodNotAllowed", "")}


def install_handlers(app: FastAPI, *, union_tags: frozenset[str] = frozenset()) -> None:
    """Register the handlers that give every error the one shape."""

    async def on_pipe_error(request: Request, exc: Exception) -> JSONResponse:
        assert isinstance(exc, PipeError)
        return error_response(exc)

    async def on_validation(request: Request, exc: Exception) -> JSONResponse:
        assert isinstance(exc, RequestValidationError)
        return error_response(from_validation(exc.errors(), union_tags))

    async def on_http(request: Request, exc: Exception) -> JSONResponse:
        assert isinstance(exc, HTTPException)
        name, default = _HTTP_TYPES.get(exc.status_code, ("HTTPError", ""))
        message = exc.detail if isinstance(exc.detail, str) else default
        body = {"error": {"type": name, "field": "", "message": message or default}}
        headers = dict(exc.headers) if exc.headers else {}
        if exc.status_code == 405:  # every method of the path, not only the first route's
            headers["Allow"] = ", ".join(_allowed(request))
        return JSONResponse(body, status_code=exc.status_code, headers=headers or None)

    async def on_unexpected(request: Request, exc: Exception) -> JSONResponse:
        log.exception("unexpected error in %s %s", request.method, request.url.path)
        body = {"error": {"type": "InternalError", "field": "",
                          "message": f"unexpected {type(exc).__name__}; see the server log"}}
        return JSONResponse(body, status_code=500)

    app.add_exception_handler(PipeError, on_pipe_error)
    app.add_exception_handler(RequestValidationError, on_validation)
    app.add_exception_handler(HTTPException, on_http)
    app.add_exception_handler(Exception, on_unexpected)
