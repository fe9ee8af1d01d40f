"""``POST /v1/decide`` over a real loopback connection: requests per second and latency.

A uvicorn server (``service.app:app``, default settings, a temporary data directory) is
started on a free port of 127.0.0.1.  A small asyncio load generator with raw HTTP/1.1
keep-alive connections (cheaper than an HTTP library, so the 2-core machine spends its
time in the server) sends a 5-segment chain at 1, 8 and 32 concurrent connections.
Each level is bounded: ``REQUESTS`` requests or ``SECONDS`` seconds, whichever is first,
after ``WARMUP`` requests.  Only loopback is ever contacted.

The heights ``y0`` cycle through 16 values, so no answer is a repeat of the last one,
but after the first round the fast path's answer cache (:mod:`service.answercache`)
holds every answer; ``compare(distinct=True)`` (the table ``..._distinct``) sends
:data:`DISTINCT` heights instead, so that every request is decided.  With
``PIPECHAIN_BENCH_CHAINS`` more than 1 the chains cycle too (:data:`CHAINS`).
``PIPECHAIN_BENCH_SERVED`` (parts of names in :data:`SERVED`, separated by ``;``) measures
only those ways of serving in :func:`compare`.

Measured (issue 11, session 6, ``make serve``, a heavy job running, load average 7.5-11
on the shared 2-core machine), decide/bare req/s at 1, 8 and 32 connections:

* 16 bodies repeated (cache hits), 1 process: 735/474 (1.55), 1464/837 (1.75),
  1805/912 (1.98); 2 processes: 845/734 (1.15), 1221/858 (1.42), 1705/1006 (1.69);
* all distinct, 1 process: 415/718 (0.58), 557/833 (0.67), 442/880 (0.50); 2 processes
  (load 10.5-10.9): 174/340 (0.51), 317/609 (0.52), 270/728 (0.37).

In process (:func:`layers`, CPU per request): a cache hit 17 us, a decision afresh
237 us, the bare endpoint 91 us; of the decision's, with the decision replaced by a fixed
answer 127 us are left (the ASGI call, the strict JSON parse, ``parse_query``, the body
model's check of the start, the event loop's clock and the encoding).

Session 7 (a new height in the 5-segment chain read off a piece of heights already
walked, :mod:`solver.engine.pieces`; the plain spec read directly; the start's model
checked without pydantic; one JSON decoder; no body timer for a body that is there; the
answer cache admitting a body on its second answer), all distinct, decide/bare req/s:

* before (68c835a), load 8.6-10.0: 1 process 269/463 (0.58), 422/814 (0.52), 434/875
  (0.50); 2 processes 507/703 (0.72), 356/679 (0.52), 307/664 (0.46);
* after, load 8.3-10.9: 1 process 589/622 (0.95), 787/987 (0.80), 881/1147 (0.77);
  2 processes 534/619 (0.86), 654/803 (0.81), 731/975 (0.75).

In process then (load about 5.5, before/after): a cache hit 19/9 us, a new height
299/125, FastAPI's stack 313/151, the decision replaced by a fixed answer 150/87, the bare
endpoint 97/96.  Of a new height's 125 us, timed alone (warm, so about half of what each
costs inside a request): the strict JSON parse 5, ``costly_number`` 1.6, the event
loop's clock 7 (``setitimer`` twice, the thread's CPU clock), ``parse_query`` 16, the body
model 6, ``answer_json`` 13 (the piece read and the decision's JSON; walking the chain
afresh is about 45), the caps and orjson 2, the ASGI call with the answer cache about 10.
"""

from __future__ import annotations

import asyncio
import contextlib
import itertools
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from bench.common import report

HOST = "127.0.0.1"
LEVELS = (1, 8, 32)
REQUESTS = 4000
SECONDS = 15.0
WARMUP = 200
ROOT = Path(__file__).resolve().parent.parent

CHAIN = {"lengths": ["35/11", "23/5", "73/10", "59/9", "7/5"],
         "turns": ["right", "left", "right", "right"], "exit": "end"}


CHAINS = int(os.environ.get("PIPECHAIN_BENCH_CHAINS", "1"))
"""How many different chains the requests cycle through (``PIPECHAIN_BENCH_CHAINS``): 1,
the 5-segment chain always (the server's chain cache always hits), or more, its first
length varied (past 256, the cache's size, every chain misses it)."""


def _chain(k: int) -> dict[str, Any]:
    return CHAIN if k == 0 else {**CHAIN, "lengths": [f"{35 + k}/11", *CHAIN["lengths"][1:]]}


DISTINCT = 99_991
"""How many different heights a run of all-distinct requests cycles through (``y0`` =
``j/99992``): far more than the server's answer cache holds (4,096 by default), so every
request is decided afresh."""


def _bodies(chains: int | None = None, *, distinct: bool = False) -> list[bytes]:
    """The requests, cycled through: 16 heights (so the fast path's answer cache hits
    after the first round), or :data:`DISTINCT` heights when ``distinct``."""
    chains = CHAINS if chains is None else chains
    heights = DISTINCT if distinct else 16
    out = []
    for j in range(1, 1 + max(heights, chains)):
        y0 = f"{j % heights + 1}/{heights + 1}" if distinct else f"{j % 16 + 1}/17"
        spec = {"chain": _chain(j % chains), "start": {"y0": y0, "slope": "3/7",
                                                       "heading": "up"}}
        body = json.dumps(spec).encode()
        out.append(b"POST /v1/decide HTTP/1.1\r\nHost: bench\r\n"
                   b"Content-Type: application/json\r\n"
                   + f"Content-Length: {len(body)}\r\n\r\n".encode() + body)
    return out


def free_port() -> int:
    with socket.socket() as s:
        s.bind((HOST, 0))
        return int(s.getsockname()[1])


SERVED = (  # (name, server, --http, --loop, processes)
    ("uvicorn h11/asyncio, 1 process", "uvicorn", "h11", "asyncio", 1),
    ("uvicorn httptools/uvloop, 1 process", "uvicorn", "httptools", "uvloop", 1),
    ("make serve (pipechain serve), 1 process", "pipechain", "httptools", "uvloop", 1),
    ("uvicorn httptools/uvloop, 2 processes", "uvicorn", "httptools", "uvloop", 2),
    ("make serve (pipechain serve), 2 processes", "pipechain", "httptools", "uvloop", 2),
    ("gunicorn + uvicorn workers, 2 processes", "gunicorn", "httptools", "uvloop", 2),
    ("granian, 2 processes", "granian", "httptools", "uvloop", 2),
)
"""The ways of serving that :func:`compare` measures, those installed.  ``pipechain`` is
what ``make serve`` runs (:func:`service.server.run`: uvicorn with the head clock and the
connection bounds, ``PIPECHAIN_HTTP``, ``PIPECHAIN_LOOP``, ``PIPECHAIN_PROCESSES``); it
serves only the service, so its bare endpoint is uvicorn's with the same protocol, loop
and processes."""
HEAVY_JOB = {"kind": "prove", "quantifier": "for-all", "outcomes": ["exit"], "steps": 400,
             "slope_range": ["1/3", "3"], "limits": {"timeout_ms": 600000},
             "spec": {"chain": {"lengths": ["7/3", "5/2", "11/4", "3"],
                                "turns": ["left", "right", "left"]},
                      "start": {"heading": "up"}}}
"""The heavy job that runs while decide is measured: a slope-range proof of minutes, in a
worker of the heavy pool (``nice`` 10).  Beside the bare endpoint, which has no jobs, a
CPU-bound process at the same ``nice`` plays its part."""


def start_server(port: int, data_dir: str, *, app: str = "service.app:app", http: str = "h11",
                 loop: str = "asyncio", processes: int = 1, server: str = "uvicorn",
                 env: dict[str, str] | None = None) -> subprocess.Popen[bytes]:
    env = {**os.environ, "PIPECHAIN_DATA": data_dir, "PYTHONPATH": str(ROOT),
           "PIPECHAIN_PROCESSES": str(processes), "PIPECHAIN_HTTP": http,
           "PIPECHAIN_LOOP": loop, **(env or {})}
    if server == "pipechain" and app != "service.app:app":
        server = "uvicorn"  # make serve serves the service only: the yardstick under uvicorn
    commands = {
        "pipechain": ["cli", "serve", "--host", HOST, "--port", str(port)],
        "uvicorn": ["uvicorn", app, "--host", HOST, "--port", str(port), "--log-level",
                    "warning", "--no-access-log", "--http", http, "--loop", loop,
                    "--workers", str(processes)],
        "gunicorn": ["gunicorn", app, "-k", "uvicorn.workers.UvicornWorker", "-w",
                     str(processes), "-b", f"{HOST}:{port}", "--log-level", "warning"],
        "granian": ["granian", "--interface", "asgi", "--host", HOST, "--port", str(port),
                    "--workers", str(processes), "--loop", loop, "--log-level", "warning",
                    app]}
    proc = subprocess.Popen([sys.executable, "-m", *commands[server]], cwd=ROOT, env=env,
                            preexec_fn=_dies_with_the_bench)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            with urllib.request.urlopen(f"http://{HOST}:{port}/healthz", timeout=1) as r:
                if r.status == 200:
                    return proc
        except OSError:
            time.sleep(0.2)
    proc.kill()
    raise RuntimeError("the server did not start within 60 s")


def _dies_with_the_bench() -> None:
    """Linux: SIGTERM the server when the benchmark dies, even where its ``finally`` does not
    run (a ``timeout`` or a kill), so that no server outlives the run."""
    import ctypes
    import signal

    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


async def _read_response(reader: asyncio.StreamReader) -> int:
    head = await reader.readuntil(b"\r\n\r\n")
    status = int(head.split(b" ", 2)[1])
    length = 0
    for line in head.split(b"\r\n"):
        if line.lower().startswith(b"content-length:"):
            length = int(line.split(b":", 1)[1])
    await reader.readexactly(length)
    return status


_NEXT = itertools.count()
"""The next request's place in the cycle of bodies: it goes on from burst to burst, so
that a run of all-distinct requests never repeats one within :data:`DISTINCT`."""


async def _burst(port: int, conns: int, total: int, seconds: float, *, distinct: bool = False
                 ) -> tuple[list[float], int, float]:
    """``conns`` keep-alive clients until ``total`` requests or ``seconds``: the latencies,
    the errors and the elapsed time (the bodies of :func:`_bodies`)."""
    bodies = _BODIES.get(distinct) or _BODIES.setdefault(distinct, _bodies(distinct=distinct))
    latencies: list[float] = []
    errors = 0
    sent = 0
    stop_at = time.perf_counter() + seconds

    async def client(n: int) -> None:
        nonlocal sent, errors
        reader, writer = await asyncio.open_connection(HOST, port)
        try:
            while sent < total and time.perf_counter() < stop_at:
                req = bodies[next(_NEXT) % len(bodies)]
                sent += 1
                t0 = time.perf_counter()
                writer.write(req)
                status = await asyncio.wait_for(_read_response(reader), 60)
                latencies.append(time.perf_counter() - t0)
                if status != 200:
                    errors += 1
        finally:
            writer.close()

    start = time.perf_counter()
    await asyncio.gather(*(client(n) for n in range(conns)))
    return latencies, errors, time.perf_counter() - start


def _summary(conns: int, latencies: list[float], errors: int, elapsed: float
             ) -> dict[str, Any]:
    latencies = sorted(latencies)

    def pct(p: float) -> float:
        return 1000 * latencies[min(len(latencies) - 1, int(p * len(latencies)))]

    return {"connections": conns, "requests": len(latencies), "errors": errors,
            "seconds": elapsed, "req_per_s": len(latencies) / elapsed,
            "p50_ms": pct(0.50), "p99_ms": pct(0.99), "max_ms": 1000 * latencies[-1]}


async def _level(port: int, conns: int, total: int, seconds: float) -> dict[str, Any]:
    return _summary(conns, *await _burst(port, conns, total, seconds))


def run(levels: tuple[int, ...] = LEVELS, total: int = REQUESTS,
        seconds: float = SECONDS, **served: Any) -> list[dict[str, Any]]:
    """Start a server, measure each concurrency level, stop the server."""
    with serving(**served) as (port, _data):
        asyncio.run(_level(port, 4, WARMUP, seconds))
        return [asyncio.run(_level(port, c, total, seconds)) for c in levels]


_BODIES: dict[bool, list[bytes]] = {}
BURSTS = 6
BURST_S = 1.5


def compare(levels: tuple[int, ...] = LEVELS, bursts: int = BURSTS, burst_s: float = BURST_S,
            *, heavy: bool = True, distinct: bool = False) -> list[dict[str, Any]]:
    """Decide beside the bare endpoint, for each way of serving (:data:`SERVED`) that the
    installed packages allow (httptools and uvloop are the ``[fast]`` extra), with a heavy
    job running (:data:`HEAVY_JOB`) unless ``heavy`` is False.

    The machine is shared, and its load changes within seconds: so both servers run at
    once (the heavy job in the service's heavy pool weighs on both), and at each level
    ``bursts`` bursts of ``burst_s`` seconds alternate between them.  A row's ``req_per_s``
    is the median over its bursts (``min``/``max`` beside it), its latencies those of all
    its requests, and ``of_bare`` the ratio of the two medians.  With ``distinct`` every
    request is one the server has not answered before (:data:`DISTINCT`): the answer
    cache never hits; else 16 bodies cycle, and after the first round it always does.
    """
    import importlib.util

    rows: list[dict[str, Any]] = []
    only = os.environ.get("PIPECHAIN_BENCH_SERVED", "")
    for name, server, http, loop, processes in SERVED:
        if only and not any(part and part in name for part in only.split(";")):
            continue
        needs = {"uvicorn" if server == "pipechain" else server} | \
            ({http} if http != "h11" else set()) | \
            ({loop} if loop != "asyncio" else set())
        if any(importlib.util.find_spec(n) is None for n in needs):
            continue
        kw = {"http": http, "loop": loop, "processes": processes, "server": server}
        with serving(app="service.app:app", **kw) as (port, _), \
                serving(app="bench.bare:app", **kw) as (bare, _), \
                _heavy_work(port, "service.app:app" if heavy else None):
            ports = {"decide": port, "bare": bare}
            for p in ports.values():
                asyncio.run(_level(p, 4, WARMUP, 30))
            for c in levels:
                got: dict[str, list[tuple[list[float], int, float]]] = {a: [] for a in ports}
                for _ in range(bursts):
                    for app, p in ports.items():
                        got[app].append(asyncio.run(_burst(p, c, 10**9, burst_s,
                                                           distinct=distinct)))
                level = {}
                for app, runs in got.items():
                    rates = sorted(len(lat) / secs for lat, _, secs in runs)
                    row = _summary(c, [x for lat, _, _ in runs for x in lat],
                                   sum(e for _, e, _ in runs), sum(s for _, _, s in runs))
                    row["req_per_s"] = statistics.median(rates)
                    level[app] = {"served": name, "app": app, "heavy_job": heavy,
                                  "bodies": "distinct" if distinct else "16, repeated", **row,
                                  "min_req_per_s": rates[0], "max_req_per_s": rates[-1]}
                level["decide"]["of_bare"] = \
                    level["decide"]["req_per_s"] / level["bare"]["req_per_s"]
                for row in level.values():  # the shared machine's load, beside its figures
                    row["load_1min"] = os.getloadavg()[0]
                rows += [level["decide"], level["bare"]]
            rows[-2]["paths"] = _paths(port)
    return rows


def _paths(port: int) -> str:
    """Which way one server process answered its decides (``/healthz``'s ``inline``): on
    the quick path, and how many event-loop calls overran their clock (each sends its
    request the route's way, and the next ones to the lane for ``CALM_S``)."""
    with urllib.request.urlopen(f"http://{HOST}:{port}/healthz", timeout=10) as r:
        inline = json.load(r).get("inline", {})
    loop, lane = inline.get("loop", {}), inline.get("lane", {})
    cache = inline.get("answer_cache") or {}
    return (f"quick {inline.get('quick', {}).get('answered')}, loop calls {loop.get('calls')} "
            f"(overran {loop.get('overruns')}), lane calls {lane.get('calls')}, answer cache "
            f"hits {cache.get('hits')} misses {cache.get('misses')}")


@contextlib.contextmanager
def _heavy_work(port: int, app: str | None) -> Iterator[None]:
    """A heavy job in the service's heavy pool (``app`` is the service), a niced CPU-bound
    process beside the bare endpoint, or nothing (``app`` None)."""
    if app is None:
        yield
        return
    if app.startswith("service"):
        req = urllib.request.Request(f"http://{HOST}:{port}/v1/jobs",
                                     data=json.dumps(HEAVY_JOB).encode(), method="POST",
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=30) as r:
            job = json.load(r)
        deadline = time.monotonic() + 60
        while job["status"] == "queued" and time.monotonic() < deadline:
            time.sleep(0.2)
            with urllib.request.urlopen(f"http://{HOST}:{port}/v1/jobs/{job['id']}") as r:
                job = json.load(r)
        yield  # the server's stop requeues it, and the data directory goes with the run
        return
    burner = subprocess.Popen(["nice", "-n", "10", sys.executable, "-c", "while True: pass"])
    try:
        yield
    finally:
        burner.kill()
        burner.wait()


@contextlib.contextmanager
def serving(**served: Any) -> Iterator[tuple[int, str]]:
    """A server on a free loopback port with a temporary data directory, stopped after."""
    port = free_port()
    with tempfile.TemporaryDirectory(prefix="pipechain-bench-") as data:
        proc = start_server(port, data, **served)
        try:
            yield port, data
        finally:
            proc.terminate()
            try:
                proc.wait(20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def breakdown(p50_ms: float) -> list[dict[str, Any]]:
    """Where one request's time goes: the solver's share, measured in-process, and the rest."""
    from bench.common import timed
    from service.models import SpecIn
    from solver.answer import decision_json
    from solver.decide import decide
    from solver.spec import parse_spec

    specs = [json.loads(b.split(b"\r\n\r\n", 1)[1]) for b in _bodies()]
    n = [0]

    def one(stage: str) -> Any:
        n[0] += 1
        spec = specs[n[0] % len(specs)]
        if stage == "validate":
            return SpecIn.model_validate(spec).as_obj()
        if stage == "parse":
            return parse_spec(spec)
        return decision_json(decide(parse_spec(spec)))

    v, _, _ = timed(lambda: one("validate"), min_seconds=0.5)
    p, _, _ = timed(lambda: one("parse"), min_seconds=0.5)
    whole, _, _ = timed(lambda: one("all"), min_seconds=0.5)
    solver_ms = 1000 * whole
    return [
        {"stage": "pydantic validation of the body", "ms": 1000 * v},
        {"stage": "solver: parse_spec (number parsing, chain checks)", "ms": 1000 * p},
        {"stage": "solver: decide + decision_json (incl. chain set-up)", "ms": 1000 * (whole - p)},
        {"stage": "HTTP, FastAPI, thread hop, client (p50 at 1 conn - solver)",
         "ms": p50_ms - solver_ms - 1000 * v},
        {"stage": "p50 at 1 connection", "ms": p50_ms},
    ]


def layers(rounds: int = 5, n: int = 300) -> list[dict[str, Any]]:
    """Where a quick decision's time goes, in-process (no socket, no client): the ASGI app
    called directly on this thread's event loop, the best of ``rounds`` runs of ``n``
    requests in CPU time (the process's: on the shared machine, waiting for a core would
    swamp the figures), beside the same app without its fast path (FastAPI's stack), the
    app with the decision replaced by a fixed answer, and the bare endpoint; then the
    pieces of the quick path, timed alone."""
    import service.decisions as decisions
    import service.quick as quick
    from bench.bare import app as bare
    from bench.common import timed
    from service.app import create_app
    from service.config import load_settings
    from service.hygiene import strict_json
    from service.models import SpecIn
    from service.responses import dumps
    from solver.answer import answer_json
    from solver.query import parse_query

    raw = [b.split(b"\r\n\r\n", 1)[1] for b in _bodies()]
    fresh = [b.split(b"\r\n\r\n", 1)[1] for b in _bodies(distinct=True)]
    specs = [json.loads(b) for b in raw]
    bounds = load_settings().bounds
    queries = [parse_query(s, kind="decide", bounds=bounds) for s in specs]
    answers = [answer_json(q) for q in queries]

    async def call(app: Any, body: bytes) -> None:
        scope = {"type": "http", "asgi": {"version": "3.0"}, "http_version": "1.1",
                 "method": "POST", "scheme": "http", "path": "/v1/decide",
                 "raw_path": b"/v1/decide", "query_string": b"", "root_path": "",
                 "headers": [(b"content-type", b"application/json"),
                             (b"content-length", str(len(body)).encode())],
                 "client": (HOST, 1), "server": (HOST, 80), "state": {}}
        sent: list[Any] = []

        async def receive() -> dict[str, Any]:
            return {"type": "http.request", "body": body, "more_body": False}

        async def send(message: Any) -> None:
            sent.append(message)

        await app(scope, receive, send)
        assert sent[0]["status"] == 200, sent

    async def measure() -> dict[str, float]:
        with tempfile.TemporaryDirectory(prefix="pipechain-bench-") as data:
            app = create_app(load_settings(data_dir=Path(data), workers=1))
            bare_path = create_app(load_settings(data_dir=Path(data) / "nocache", workers=1,
                                                 answer_cache="off"))
            stack = create_app(load_settings(data_dir=Path(data) / "stack", workers=1))
            stack.fast_path_off()
            best = {"service": 1e9, "distinct": 1e9, "stack": 1e9, "fixed answer": 1e9,
                    "bare": 1e9}
            served = iter(itertools.cycle(fresh))
            async with app.router.lifespan_context(app), \
                    bare_path.router.lifespan_context(bare_path), \
                    stack.router.lifespan_context(stack):
                for _ in range(rounds):
                    for name in best:
                        fixed = (lambda q: answers[0]) if name == "fixed answer" else answer_json
                        decisions.answer_json = quick.answer_json = fixed  # type: ignore[assignment]
                        target = {"bare": bare, "stack": stack,
                                  "fixed answer": bare_path}.get(name, app)
                        bodies = [next(served) for _ in range(n)] if name == "distinct" else \
                            [raw[i % len(raw)] for i in range(n)]
                        t0 = time.process_time()  # CPU: a loaded machine's waits do not count
                        for body in bodies:
                            await call(target, body)
                        best[name] = min(best[name], (time.process_time() - t0) / n)
            decisions.answer_json = quick.answer_json = answer_json  # type: ignore[assignment]
            return best

    best = asyncio.run(measure())
    k = [0]

    def each(fn: Any) -> float:
        def one() -> Any:
            k[0] += 1
            return fn(k[0] % len(raw))
        return 1e6 * timed(one, min_seconds=0.3)[0]

    return [
        {"layer": "whole request, in-process (ASGI), 16 bodies repeated (answer cache hits)",
         "us": 1e6 * best["service"]},
        {"layer": "whole request, in-process (ASGI), all distinct (no cache hit)",
         "us": 1e6 * best["distinct"]},
        {"layer": "the same without the fast path (FastAPI's stack)", "us": 1e6 * best["stack"]},
        {"layer": "the same, no answer cache, decision replaced by a fixed answer",
         "us": 1e6 * best["fixed answer"]},
        {"layer": "bare FastAPI endpoint, in-process", "us": 1e6 * best["bare"]},
        {"layer": "strict JSON parse (Hygiene)", "us": each(lambda i: strict_json(raw[i]))},
        {"layer": "parse_query", "us": each(lambda i: parse_query(specs[i], kind="decide",
                                                                  bounds=bounds))},
        {"layer": "SpecIn validation", "us": each(lambda i: SpecIn.model_validate(specs[i]))},
        {"layer": "answer_json (the decision)", "us": each(lambda i: answer_json(queries[i]))},
        {"layer": "orjson encoding", "us": each(lambda i: dumps(answers[i]))},
        {"layer": "json.dumps encoding", "us": each(lambda i: json.dumps(answers[i]))},
    ]


def with_wrk(levels: tuple[int, ...] = LEVELS, seconds: int = 5) -> list[dict[str, Any]]:
    """The same load from wrk (C, one thread), when Debian's wrk is installed.

    The Python client above spends a core of its own; wrk leaves more of the machine's
    two cores to the server, so its figure is closer to the server's capacity.
    """
    import re
    import shutil

    if shutil.which("wrk") is None:
        return []
    body = _bodies()[4].split(b"\r\n\r\n", 1)[1].decode()
    rows = []
    with serving() as (port, data):
        script = Path(data) / "post.lua"
        script.write_text('wrk.method = "POST"\n'
                          'wrk.headers["Content-Type"] = "application/json"\n'
                          f"wrk.body = {json.dumps(body)}\n")
        for c in levels:
            out = subprocess.run(
                ["wrk", "-t1", f"-c{c}", f"-d{seconds}s", "--latency", "-s", str(script),
                 f"http://{HOST}:{port}/v1/decide"],
                capture_output=True, text=True, timeout=seconds + 30, check=True).stdout
            rps = float(re.search(r"Requests/sec:\s+([0-9.]+)", out).group(1))  # type: ignore[union-attr]
            p50 = re.search(r"50%\s+([0-9.]+)(us|ms|s)", out)
            p99 = re.search(r"99%\s+([0-9.]+)(us|ms|s)", out)
            rows.append({"generator": "wrk", "connections": c, "req_per_s": rps,
                         "p50_ms": _ms(p50), "p99_ms": _ms(p99), "seconds": seconds})
    return rows


def _ms(match: Any) -> float | None:
    if match is None:
        return None
    scale = {"us": 0.001, "ms": 1.0, "s": 1000.0}[match.group(2)]
    return float(match.group(1)) * scale


def main() -> None:
    rows = run()
    for r in rows:
        r["chain"] = "5 segments, slope 3/7"
    report("service_decide", rows)
    report("service_decide_vs_bare", compare())
    report("service_decide_vs_bare_distinct", compare(distinct=True))
    report("service_decide_wrk", with_wrk())
    report("service_decide_breakdown", breakdown(rows[0]["p50_ms"]))
    report("service_decide_layers", layers())


if __name__ == "__main__":
    main()
