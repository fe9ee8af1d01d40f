"""Server configuration: embedded defaults, overlaid by ``PIPECHAIN_*`` environment variables.

Budgets are layered (STYLE.md): embedded defaults, then the server's environment, then the
request, which may lower a budget or raise it up to the server's maximum.  The Z3 budgets
and the engine limits are :mod:`solver.budgets`'s (the CLI reads the same variables there);
:attr:`Settings.bounds` hands them to :func:`solver.query.parse_query`.

====================================  ==================================  ===================
variable                              meaning                             default
====================================  ==================================  ===================
``PIPECHAIN_DATA``                    directory of the SQLite job store   ``./data`` (CWD)
``PIPECHAIN_MAX_BODY_BYTES``          largest request body (413 above)    1 MiB
``PIPECHAIN_WORKERS``                 spawned worker processes            2
``PIPECHAIN_JOB_CONCURRENCY``         jobs run at once (<= workers)       workers
``PIPECHAIN_WORKER_TASKS``            tasks before a worker is recycled   100
``PIPECHAIN_WORKER_MEMORY_MB``        address-space limit of a worker     2048
``PIPECHAIN_WORKER_RECYCLE_MB``       RSS after which a worker recycles   192
``PIPECHAIN_SYNC_WALL_S``             wall clock of a synchronous call    30
``PIPECHAIN_JOB_WALL_S``              wall clock of a job                 600
``PIPECHAIN_TIMEOUT_MS``              Z3 timeout per check, default       (solver.budgets)
``PIPECHAIN_MAX_TIMEOUT_MS``          Z3 timeout per check, maximum       (solver.budgets)
``PIPECHAIN_RLIMIT``                  Z3 rlimit per check, default        (solver.budgets)
``PIPECHAIN_MAX_RLIMIT``              Z3 rlimit per check, maximum        (solver.budgets)
``PIPECHAIN_JOB_ATTEMPTS``            starts of a job before it fails     3
``PIPECHAIN_DECIDE_WORKERS``          worker processes for decisions      1
``PIPECHAIN_INLINE_THREADS``          server threads for quick calls      1
``PIPECHAIN_LOOP_CALL_S``             clock of a call on the event loop   0.002
``PIPECHAIN_INLINE_DECIDE_S``         in-process clock of a decision      0.002
``PIPECHAIN_PARSE_WALL_S``            clock of a parse (server or worker) 2
``PIPECHAIN_MAX_SLOPE_DEGREE``        a slope's degree bound (422 above)  1024
``PIPECHAIN_DECIDE_WALL_S``           a decision's (a batch's) wall clock 10
``PIPECHAIN_MAX_ITINERARY``           itinerary legs in an HTTP answer    10000
``PIPECHAIN_MAX_ANSWER_BYTES``        bytes of one decision (trace cut)   1 MiB
``PIPECHAIN_MAX_BATCH_BYTES``         bytes of one batch answer           8 MiB
``PIPECHAIN_HTTP_MAX_TRACE``          trace points over HTTP              10000
``PIPECHAIN_MAX_CONNECTIONS``         open connections (503 beyond)       1000
``PIPECHAIN_KEEP_ALIVE_S``            idle keep-alive closed after        5
``PIPECHAIN_HEAD_TIMEOUT_S``          a request head must arrive within   10
``PIPECHAIN_BODY_TIMEOUT_S``          a body chunk must arrive within     10
``PIPECHAIN_GRACE_S``                 SIGTERM: in-flight requests' grace  10
``PIPECHAIN_RETENTION_DAYS``          ended jobs expire after             7
``PIPECHAIN_CLIENT_JOBS``             queued/running jobs per client      8
``PIPECHAIN_CLIENT_DECIDES``          a client's decides at once (429)    64
``PIPECHAIN_CLIENT_QUERIES``          a client's worker calls at once     4
``PIPECHAIN_RESULT_PAGE_BYTES``       bytes of a page of a job's result   1 MiB
``PIPECHAIN_MAX_JOB_ANSWER_BYTES``    bytes of a decide job's answer      256 MiB
``PIPECHAIN_STORE_MAX_BYTES``         job store size (507 beyond)         1 GiB
``PIPECHAIN_PROCESSES``               server processes (one store)        1
``PIPECHAIN_FAST_PATH``               quick decide before FastAPI: on/off on
``PIPECHAIN_ANSWER_CACHE``            the fast path's answers by body     on
``PIPECHAIN_ANSWER_CACHE_ENTRIES``    answers it holds at most            4096
``PIPECHAIN_ANSWER_CACHE_MB``         bytes of bodies and answers in it   16 MiB
``PIPECHAIN_HTTP``                    h11 or httptools                    httptools if
                                                                          installed
``PIPECHAIN_LOOP``                    asyncio or uvloop                   uvloop if installed
====================================  ==================================  ===================

The connection settings are uvicorn's (:mod:`service.server`, ``pipechain serve``).

Where a decision runs (:mod:`service.decisions`): parsed on the event loop within
``loop_call_s``, else in a server thread within ``parse_wall_s`` (422 past it, naming
the limit), but a slope that is neither rational nor a quadratic surd in a decision
worker within ``parse_wall_s``, and refused at once if the degree bound of its text is
over ``max_slope_degree`` (``tan(pi/1000)``: 1600); then decided on the event loop
within ``loop_call_s``, else in a server thread within ``inline_decide_s``; past that it
moves to a decision worker (its own pool, so that Z3 and partitions never delay it)
within ``decide_wall_s`` (504 past it).
An irrational slope goes to the decision worker at once.  Both in-process clocks of a
decision are of CPU time and as short as a quick decision (2 ms): a thread of the server
that computes holds the GIL, which the event loop then waits for (:mod:`service.inline`),
so anything longer belongs in a worker process.

The per-client limits (:mod:`service.limits`) count a client's synchronous requests in
flight in one server process: decisions (``client_decides``) and calls that take a
worker (``client_queries``); past either the answer is 429 with ``Retry-After``.

Nothing here changes the OpenAPI document: the limits that the schema states are the
embedded maxima of :mod:`solver.budgets` and :mod:`solver.query`, and the HTTP caps of
:mod:`service.models`.  The engine limits (``PIPECHAIN_CROSSINGS`` and the others of
:mod:`solver.budgets`) are read from the process's environment.
"""

from __future__ import annotations

import dataclasses
import functools
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from solver.budgets import DEFAULT_BUDGETS, MAX_BUDGETS, Bounds, Budgets

__all__ = ["Settings", "load_settings"]

@dataclass(frozen=True)
class Settings:
    """The server's configuration; every field has an embedded default.

    ``task_runner`` (``"module:function"``) is what a worker process calls for each task;
    it is not read from the environment and exists so that tests can run workers that
    sleep or crash on purpose.
    """

    data_dir: Path = Path("data")
    max_body_bytes: int = 1 << 20
    workers: int = 2
    job_concurrency: int | None = None  # None: as many as workers
    worker_tasks: int = 100
    worker_memory_mb: int = 2048
    worker_recycle_mb: int = 192
    sync_wall_s: float = 30.0
    job_wall_s: float = 600.0
    timeout_ms: int = DEFAULT_BUDGETS.timeout_ms
    max_timeout_ms: int = MAX_BUDGETS.timeout_ms
    rlimit: int = DEFAULT_BUDGETS.rlimit
    max_rlimit: int = MAX_BUDGETS.rlimit
    job_attempts: int = 3
    decide_workers: int = 1
    inline_threads: int = 1
    inline_decide_s: float = 0.002
    loop_call_s: float = 0.002
    parse_wall_s: float = 2.0
    max_slope_degree: int = 1024
    decide_wall_s: float = 10.0
    max_itinerary: int = 10_000
    max_answer_bytes: int = 1 << 20
    max_batch_bytes: int = 8 << 20
    http_max_trace: int = 10_000
    max_connections: int = 1000
    keep_alive_s: int = 5
    head_timeout_s: float = 10.0
    body_timeout_s: float = 10.0
    grace_s: int = 10
    retention_days: float = 7.0
    client_jobs: int = 8
    client_decides: int = 64
    client_queries: int = 4
    result_page_bytes: int = 1 << 20
    max_job_answer_bytes: int = 256 << 20
    store_max_bytes: int = 1 << 30
    processes: int = 1
    fast_path: str = "on"
    answer_cache: str = "on"
    answer_cache_entries: int = 4096
    answer_cache_mb: int = 16
    http: str = dataclasses.field(default_factory=lambda: _installed("httptools", "h11"))
    loop: str = dataclasses.field(default_factory=lambda: _installed("uvloop", "asyncio"))
    task_runner: str = "service.caps:run_capped_task"

    def __post_init__(self) -> None:
        if self.job_concurrency is None:
            object.__setattr__(self, "job_concurrency", self.workers)
        for f in dataclasses.fields(self):  # every count and clock is positive
            value = getattr(self, f.name)
            if isinstance(value, int) and not value >= 1:
                raise ValueError(f"setting {f.name} must be >= 1 (got {value})")
            if isinstance(value, float) and not value > 0:
                raise ValueError(f"setting {f.name} must be > 0 (got {value})")
        for name in ("fast_path", "answer_cache"):
            if getattr(self, name) not in ("on", "off"):
                raise ValueError(f"setting {name} must be on or off (got "
                                 f"{getattr(self, name)!r})")
        if self.http not in ("h11", "httptools"):
            raise ValueError(f"setting http must be h11 or httptools (got {self.http!r})")
        if self.loop not in ("asyncio", "uvloop"):
            raise ValueError(f"setting loop must be asyncio or uvloop (got {self.loop!r})")
        if self.job_concurrency > self.workers:  # type: ignore[operator]
            raise ValueError("setting job_concurrency must be <= workers")
        for name in ("timeout_ms", "rlimit"):
            if getattr(self, name) > getattr(self, f"max_{name}"):
                raise ValueError(f"setting {name} ({getattr(self, name)}) is above max_{name} "
                                 f"({getattr(self, f'max_{name}')})")

    @functools.cached_property
    def bounds(self) -> Bounds:
        """The budgets' defaults and maxima on this server, for :func:`parse_query`."""
        return _ENV_BOUNDS.with_budgets(default=Budgets(self.timeout_ms, self.rlimit),
                                        maximum=Budgets(self.max_timeout_ms, self.max_rlimit))

    def replace(self, **changes: object) -> Settings:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)  # type: ignore[arg-type]


def _installed(fast: str, fallback: str) -> str:
    """``fast`` if that package (the extra ``pipechain[fast]``) is installed, else ``fallback``."""
    import importlib.util

    return fast if importlib.util.find_spec(fast) is not None else fallback


_ENV_BOUNDS = Bounds.from_env()  # the engine limits of this process's environment

_NOT_FROM_ENV = {"timeout_ms", "max_timeout_ms", "rlimit", "max_rlimit", "task_runner"}
"""Fields not read here: the Z3 budgets are :mod:`solver.budgets`' (its variables), and the
task runner is for tests."""
_ENV: dict[str, str] = {f.name: "PIPECHAIN_DATA" if f.name == "data_dir"
                        else f"PIPECHAIN_{f.name.upper()}"
                        for f in dataclasses.fields(Settings) if f.name not in _NOT_FROM_ENV}
"""Each setting's variable: ``PIPECHAIN_`` and its name in capitals (``PIPECHAIN_DATA``
for ``data_dir``), as in the table of the module docstring."""


def load_settings(env: Mapping[str, str] | None = None, **overrides: object) -> Settings:
    """The embedded defaults, overlaid by ``env`` (default ``os.environ``), then ``overrides``.

    >>> load_settings({"PIPECHAIN_WORKERS": "3"}).workers
    3
    """
    env = os.environ if env is None else env
    z3 = Bounds.from_env(env)
    values: dict[str, object] = {
        "timeout_ms": z3.budgets.timeout_ms, "rlimit": z3.budgets.rlimit,
        "max_timeout_ms": z3.max_budgets.timeout_ms, "max_rlimit": z3.max_budgets.rlimit}
    defaults = Settings()
    for name, var in _ENV.items():
        text = env.get(var)
        if text is None or text == "":
            continue
        kind = type(getattr(defaults, name))
        try:
            values[name] = Path(text) if name == "data_dir" else kind(text)
        except ValueError as exc:
            what = {int: "an integer", float: "a number"}.get(kind, kind.__name__)
            raise ValueError(f"{var} must be {what} (got {text!r})") from exc
    values.update(overrides)
    return Settings(**values)  # type: ignore[arg-type]
