"""The FastAPI application: ``app`` for uvicorn (``service.app:app``), and :func:`create_app`.

``pipechain serve`` and ``make serve`` run ``app`` with the settings of the environment
(:mod:`service.config`).  Starting it opens the job store, starts the worker pool and
resumes the jobs that a previous server left; stopping it puts running jobs back in the
queue.  ``/`` serves the viewer page (static HTML and JS, no build step).
"""

from __future__ import annotations

import gc
import sys
from collections import Counter
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path

from fastapi import FastAPI, Request
from fastapi.responses import FileResponse, Response

from service.answercache import AnswerCache
from service.bodylimit import BodyLimit
from service.certify import router as certify_router
from service.config import Settings, load_settings
from service.decisions import ClientGone
from service.errors import install_handlers
from service.facade import Service
from service.fastpath import PipechainAPI
from service.hygiene import Hygiene, allowed_methods
from service.limits import ClientLimits
from service.models import JOB_KINDS, MAX_BATCH
from service.quick import QuickDecide
from service.routes import router
from service.routes_atlas import router as atlas_router
from service.routes_network import router as network_router
from service.tasks import versions

__all__ = ["app", "create_app", "freeze_startup_objects"]

DESCRIPTION = f"""\
Exact decisions for a billiard robot in a chain of width-1 pipes (SPEC.md).

Numbers are exact: JSON integers, or strings such as `"19/4"`, `"0.1"` (exactly 1/10)
or, for a slope, `"sqrt(2)"`. Text is parsed by a whitelist and never evaluated.

Every error has the body `{{"error": {{"type", "field", "message"}}}}`: 400 for a body
that is not JSON, 404 for no such job or claim, 413 for a body over the server's limit
(1 MiB by default, `PIPECHAIN_MAX_BODY_BYTES`), 422 for invalid input (`field` says
where), 500 for a solver or worker failure, 504 when a synchronous call runs out of wall
clock (POST it to `/v1/jobs` instead), 429 with `Retry-After` past a client's
concurrent synchronous requests (`PIPECHAIN_CLIENT_DECIDES` decisions,
`PIPECHAIN_CLIENT_QUERIES` worker calls).

Z3 queries and partitions run in spawned worker processes with a wall clock, an rlimit
and a memory limit. `/v1/decide:batch` takes at most {MAX_BATCH} specs.
"""

TAGS = [
    {"name": "decide", "description": "the fate of one start, exactly"},
    {"name": "queries", "description": "partitions and Z3 queries, in a worker"},
    {"name": "jobs", "description": "long queries, stored in SQLite"},
    {"name": "claims", "description": "the paper's claims (proofs_check)"},
    {"name": "service", "description": "operations"},
]


SWITCH_INTERVAL_S = 0.001
"""The interpreter's thread switch interval in a server: the in-process lane's threads hold
the GIL while they compute, and the event loop must get it back within a millisecond or
two, not Python's default five."""


def freeze_startup_objects() -> int:
    """Move every object alive after start-up out of the collector's reach; their count.

    The imports (FastAPI, pydantic's schemas, Z3's bindings, the solver) leave some 70,000
    objects that live as long as the process; a full collection walks them all, about
    30 ms on the loaded 2-core machine, during which the event loop answers nothing (a
    request's p99 at 32 connections).  ``gc.freeze()`` puts them in the permanent
    generation: later collections walk only what was made since.  A server does it once,
    after its start-up: those objects live as long as the process, and cycles made later
    are still collected (a frozen object that became garbage in a cycle would not be, so
    a process that starts many apps, a test run, freezes only at the first).
    """
    gc.collect()
    gc.freeze()
    return gc.get_freeze_count()


def create_app(settings: Settings | None = None) -> PipechainAPI:
    """A new application; ``settings`` default to :func:`load_settings` (the environment)."""
    chosen = settings if settings is not None else load_settings()

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        sys.setswitchinterval(SWITCH_INTERVAL_S)
        service = await Service.start(chosen)
        app.state.service = service
        if gc.get_freeze_count() == 0:  # once a process (a test process starts many apps)
            freeze_startup_objects()
        try:
            yield
        finally:
            await service.stop()

    application = PipechainAPI(title="pipechain", version=versions()["pipechain"],
                               description=DESCRIPTION, openapi_tags=TAGS, lifespan=lifespan)
    application.state.settings = chosen
    install_handlers(application, union_tags=JOB_KINDS)

    async def on_client_gone(request: Request, exc: Exception) -> Response:
        return Response(status_code=499)  # nobody reads it; no log line per disconnect

    application.add_exception_handler(ClientGone, on_client_gone)
    application.include_router(router)
    application.include_router(certify_router)
    application.include_router(atlas_router)
    application.include_router(network_router)
    # outermost last: BodyLimit > Hygiene > ClientLimits > QuickDecide > the routes; and
    # before them all the fast path of PipechainAPI (service.fastpath), which does their
    # part for a quick decide
    application.add_middleware(QuickDecide)  # inside Hygiene: the body is checked first
    decides: Counter[str] = Counter()  # in flight by client, with the fast path
    application.add_middleware(ClientLimits, decides=chosen.client_decides,
                               queries=chosen.client_queries, decides_in_flight=decides)
    application.add_middleware(Hygiene, allowed=allowed_methods(application))
    application.add_middleware(BodyLimit, max_bytes=chosen.max_body_bytes,
                               timeout_s=chosen.body_timeout_s)
    if chosen.fast_path == "on":  # service.fastpath: the quick decide before the stack
        answers = AnswerCache(entries=chosen.answer_cache_entries,
                              max_bytes=chosen.answer_cache_mb << 20, second_offer=True) \
            if chosen.answer_cache == "on" else None
        application.fast_path(in_flight=decides, limit=chosen.client_decides,
                              timeout_s=chosen.body_timeout_s, max_bytes=chosen.max_body_bytes,
                              answers=answers)

    @application.get("/", include_in_schema=False)
    async def viewer() -> FileResponse:
        """The viewer page: edit a chain and a start, see the trajectory and the partition."""
        return FileResponse(VIEWER, media_type="text/html")

    return application


VIEWER = Path(__file__).parent / "static" / "index.html"


app = create_app()
