"""Serving the app under uvicorn with every connection bounded (what ``pipechain serve`` runs).

=============================  ===========================================  =========
variable                       meaning                                      default
=============================  ===========================================  =========
``PIPECHAIN_MAX_CONNECTIONS``  open connections; a request beyond: 503      1000
``PIPECHAIN_KEEP_ALIVE_S``     idle keep-alive connection closed after      5
``PIPECHAIN_HEAD_TIMEOUT_S``   a request head (line and headers) must be    10
                               complete within this of the connection or
                               of the last response, else it is closed
``PIPECHAIN_BODY_TIMEOUT_S``   a body chunk must arrive within (408 else)   10
``PIPECHAIN_GRACE_S``          SIGTERM: in-flight requests get this long,   10
                               then they are cancelled and the server exits
``PIPECHAIN_PROCESSES``        server processes on one socket and store     1
``PIPECHAIN_HTTP``             ``h11`` or ``httptools`` (needs the extra     httptools
                               ``pipechain[fast]``)                         if installed
``PIPECHAIN_LOOP``             ``asyncio`` or ``uvloop`` (``[fast]``)       uvloop if
                                                                            installed
=============================  ===========================================  =========

uvicorn closes idle keep-alive connections but not one that never completes its request
head (a half-sent request is held forever); :class:`HeadTimeoutProtocol` adds that
clock.  The body clock is :class:`service.bodylimit.BodyLimit`'s.  A request head is at
most 16 KiB (h11's incomplete-event limit).  Repeated error lines (a flood of failed
accepts when file descriptors run out) are logged once per ``LOG_INTERVAL_S``.
"""

from __future__ import annotations

import asyncio
import functools
import logging
import time
from typing import Any

from uvicorn.protocols.http.h11_impl import H11Protocol

from service.config import Settings, load_settings

__all__ = ["HeadTimeoutHttpTools", "HeadTimeoutProtocol", "OncePerInterval", "config", "run"]

LOG_INTERVAL_S = 10.0
MAX_HEAD_BYTES = 16 << 10


@functools.cache
def _head_timeout_s() -> float:
    """The head clock of this process (a worker process reads its own environment)."""
    return load_settings().head_timeout_s


class _HeadClock:
    """The head clock, mixed into uvicorn's h11 and httptools protocols (first in the bases,
    so its hooks run around the protocol's own): armed when a connection opens and after
    each response, disarmed when the connection is lost."""

    cycle: Any
    loop: asyncio.AbstractEventLoop
    transport: asyncio.Transport

    def connection_made(self, transport: Any) -> None:  # an asyncio.Transport
        super().connection_made(transport)  # type: ignore[misc]
        self._arm_head_timer()

    def on_response_complete(self) -> None:
        super().on_response_complete()  # type: ignore[misc]
        self._arm_head_timer()

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm_head_timer()
        super().connection_lost(exc)  # type: ignore[misc]

    def _arm_head_timer(self) -> None:
        timer = getattr(self, "_head_timer", None)
        if timer is not None:
            timer.cancel()
        self._armed_cycle = self.cycle
        self._head_timer = self.loop.call_later(_head_timeout_s(), self._head_late)

    def _disarm_head_timer(self) -> None:
        timer = getattr(self, "_head_timer", None)
        if timer is not None:
            timer.cancel()

    def _head_late(self) -> None:
        if self.cycle is self._armed_cycle and not self.transport.is_closing():
            self.transport.close()  # no new request head since the timer was armed


class HeadTimeoutProtocol(_HeadClock, H11Protocol):
    """uvicorn's h11 protocol, closing a connection whose request head is late."""


try:  # the extra pipechain[fast]
    from uvicorn.protocols.http.httptools_impl import HttpToolsProtocol
except ImportError:  # pragma: no cover - without the extra, PIPECHAIN_HTTP=h11 only
    HttpToolsProtocol = None  # type: ignore[misc,assignment]

if HttpToolsProtocol is not None:
    class HeadTimeoutHttpTools(_HeadClock, HttpToolsProtocol):  # type: ignore[misc,valid-type]
        """uvicorn's httptools protocol (``PIPECHAIN_HTTP=httptools``), with the head clock."""


class OncePerInterval(logging.Filter):
    """Let a given (logger, message) through at most once per ``interval`` seconds."""

    def __init__(self, interval: float = LOG_INTERVAL_S) -> None:
        super().__init__()
        self.interval = interval
        self._last: dict[tuple[str, str], float] = {}

    def filter(self, record: logging.LogRecord) -> bool:
        if record.levelno < logging.WARNING:
            return True
        key = (record.name, str(record.msg))
        now = time.monotonic()
        if now - self._last.get(key, -self.interval) < self.interval:
            return False
        self._last[key] = now
        if len(self._last) > 1000:
            self._last.clear()
        return True


def config(settings: Settings, *, host: str, port: int, access_log: bool = False,
           **extra: Any) -> Any:
    """The uvicorn configuration of a bounded server for ``service.app:app``."""
    import uvicorn

    protocol: type = HeadTimeoutProtocol
    if settings.http == "httptools":
        if HttpToolsProtocol is None:
            raise RuntimeError("PIPECHAIN_HTTP=httptools needs httptools: pip install "
                               "'pipechain[fast]'")
        protocol = HeadTimeoutHttpTools
    return uvicorn.Config(
        "service.app:app", host=host, port=port, log_level="info", access_log=access_log,
        http=protocol, loop=settings.loop, workers=settings.processes,
        limit_concurrency=settings.max_connections,
        timeout_keep_alive=settings.keep_alive_s,
        timeout_graceful_shutdown=settings.grace_s,
        h11_max_incomplete_event_size=MAX_HEAD_BYTES, **extra)


def run(settings: Settings, *, host: str, port: int, access_log: bool = False) -> None:
    """Serve until SIGTERM / SIGINT, then stop within the grace period.

    With ``processes > 1`` uvicorn's supervisor runs that many server processes on one
    socket; they share the job store (:class:`service.jobs.JobStore` ``shared``).
    """
    import uvicorn
    from uvicorn.supervisors import Multiprocess

    once = OncePerInterval()
    for name in ("asyncio", "uvicorn.error"):
        logging.getLogger(name).addFilter(once)
    chosen = config(settings, host=host, port=port, access_log=access_log)
    if settings.processes > 1:
        Multiprocess(chosen, sockets=[chosen.bind_socket()]).run()
    else:
        uvicorn.Server(chosen).run()
