"""A pool of spawned worker processes for Z3 queries and other possibly-long solver calls.

Isolation, per task:

* the worker is a *spawned* process (a fresh interpreter: no state or locks inherited
  from the server), with an address-space limit (``RLIMIT_AS``) set before it imports
  anything, SIGINT ignored (the server decides when it stops), and, on Linux, a
  parent-death signal, so that it dies with the server even when that is SIGKILLed;
* the task has a wall-clock deadline (waiting for a free worker included, a fresh
  worker's start-up not); past it, the server SIGKILLs the worker and the answer is
  :attr:`Ending.TIMEOUT` with the reason.  Z3's own timeout and rlimit are
  passed in the task and give an honest ``unknown`` first, when Z3 honours them;
* a worker that dies (a signal, the memory limit) gives :attr:`Ending.CRASHED`, which the
  callers turn into an error, never into a verdict;
* a worker is recycled after ``max_tasks`` tasks, and a replacement is started at once;
* a pool of heavy work runs its workers at a lower CPU priority (``nice``), so that on a
  small machine they yield the cores to the server and to quick work.

The event loop never waits on a pipe: each task's blocking wait runs in a thread of the
pool's own executor and is awaited as an asyncio future.  Cancelling the awaiting
coroutine (``DELETE /v1/jobs/{id}``, shutdown) kills the worker.
"""

from __future__ import annotations

import asyncio
import contextlib
import importlib
import logging
import multiprocessing
import os
import resource
import signal
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from enum import Enum
from multiprocessing.connection import Connection
from typing import Any

from solver.errors import PipeError

__all__ = ["Ending", "TaskOutcome", "WorkerPool"]

log = logging.getLogger("service.workers")

_REAP_S = 5.0
_STARTUP_S = 120.0  # a worker's imports, on a loaded machine
_PR_SET_PDEATHSIG = 1


class Ending(str, Enum):
    """How a task ended."""

    OK = "ok"              # the runner returned a result
    ERROR = "error"        # the runner raised; ``error`` is the error's ``as_dict()``
    TIMEOUT = "timeout"    # past the wall clock (or no worker free): the worker was killed
    CRASHED = "crashed"    # the worker died before it answered


@dataclass(frozen=True)
class TaskOutcome:
    """The end of one task, with its evidence: the result, the error, or the reason."""

    ending: Ending
    result: dict[str, Any] | None = None
    error: dict[str, Any] | None = None
    reason: str = ""
    seconds: float = 0.0


def _die_with_parent(parent: int) -> None:
    """Linux: SIGKILL this process when the server dies, even mid-query (SIGKILL included)."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):  # pragma: no cover - not Linux: EOF on the pipe still ends it
        return
    if os.getppid() != parent:  # the server died before prctl
        os._exit(1)


def _child_main(conn: Connection, runner: str, memory_bytes: int, max_tasks: int,
                parent: int, nice: int = 0) -> None:
    """A worker process: run up to ``max_tasks`` tasks from ``conn``, then exit."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent(parent)
    if nice:
        os.nice(nice)  # heavy work yields the CPU to the server and to decisions
    if memory_bytes:
        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
    module, _, name = runner.partition(":")
    fn = getattr(importlib.import_module(module), name)
    conn.send(("ready", os.getpid()))
    for _ in range(max_tasks):
        try:
            message = conn.recv()
        except (EOFError, OSError):
            return
        if message is None:
            return
        reply: tuple[str, Any]
        try:
            reply = ("ok", fn(message))
        except PipeError as exc:
            reply = ("error", exc.as_dict())
        except MemoryError:
            reply = ("crashed", "MemoryError: the worker reached its address-space limit of "
                                f"{memory_bytes >> 20} MiB")
        except Exception as exc:
            reply = ("error", {"type": "TaskFailed", "field": "",
                               "message": f"{type(exc).__name__}: {exc}"})
        try:
            conn.send(reply)
        except (OSError, ValueError):
            return
        if reply[0] == "crashed":
            return


def _death(exitcode: int | None) -> str:
    if exitcode is None:
        return "the worker stopped answering"
    if exitcode < 0:
        try:
            return f"the worker process died of signal {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"the worker process died of signal {-exitcode}"
    return f"the worker process exited with status {exitcode}"


async def _acquire(sem: asyncio.Semaphore, timeout: float) -> bool:
    """Acquire ``sem`` within ``timeout`` seconds; never leaks a permit on a race."""
    waiter = asyncio.ensure_future(sem.acquire())
    try:
        done, _ = await asyncio.wait({waiter}, timeout=timeout)
    except asyncio.CancelledError:
        waiter.cancel()
        if waiter.done() and not waiter.cancelled():
            sem.release()
        raise
    if waiter in done:
        return True
    waiter.cancel()
    with contextlib.suppress(asyncio.CancelledError):
        await waiter
    return not waiter.cancelled()


class _Worker:
    """One spawned process and the server's end of its pipe."""

    def __init__(self, ctx: Any, runner: str, memory_bytes: int, max_tasks: int,
                 nice: int = 0) -> None:
        parent, child = ctx.Pipe(duplex=True)
        self.process = ctx.Process(target=_child_main, name="pipechain-worker", daemon=True,
                                   args=(child, runner, memory_bytes, max_tasks, os.getpid(),
                                         nice))
        self.process.start()
        child.close()
        self.conn: Connection = parent
        self.tasks = 0
        self.max_tasks = max_tasks
        self.ready = False

    @property
    def spent(self) -> bool:
        return self.tasks >= self.max_tasks

    def _wait_ready(self) -> str | None:
        """Wait for the worker's imports to finish; the reason if it never got there."""
        if self.ready:
            return None
        if self.conn.poll(_STARTUP_S):
            try:
                kind, _ = self.conn.recv()
            except (EOFError, OSError):
                kind = ""
            if kind == "ready":
                self.ready = True
                return None
        self.kill()
        self.reap()
        return f"the worker did not start ({_death(self.process.exitcode)})"

    def call(self, message: dict[str, Any], timeout: float, wall_s: float) -> TaskOutcome:
        """Send a task and wait for its answer (blocking: run it in a thread).

        ``timeout`` counts from the moment the task is sent: a fresh worker's start-up
        (its imports) is the server's cost, not the query's.
        """
        failed = self._wait_ready()
        if failed is not None:
            return TaskOutcome(Ending.CRASHED, reason=failed)
        start = time.monotonic()
        deadline = start + max(timeout, 0.0)
        try:
            self.conn.send(message)
        except (OSError, ValueError):
            self.reap()
            return TaskOutcome(Ending.CRASHED, reason=_death(self.process.exitcode))
        remaining = deadline - time.monotonic()
        if remaining <= 0 or not self.conn.poll(remaining):
            self.kill()
            self.reap()
            return TaskOutcome(Ending.TIMEOUT, seconds=time.monotonic() - start,
                               reason=f"wall-clock limit of {wall_s:g} s exceeded; the "
                                      "worker was killed")
        try:
            kind, payload = self.conn.recv()
        except (EOFError, OSError):
            self.reap()
            return TaskOutcome(Ending.CRASHED, seconds=time.monotonic() - start,
                               reason=_death(self.process.exitcode))
        self.tasks += 1
        seconds = time.monotonic() - start
        if kind == "ok":
            return TaskOutcome(Ending.OK, result=payload, seconds=seconds)
        if kind == "error":
            return TaskOutcome(Ending.ERROR, error=payload, seconds=seconds)
        self.reap()
        return TaskOutcome(Ending.CRASHED, reason=str(payload), seconds=seconds)

    def kill(self) -> None:
        with contextlib.suppress(OSError, ValueError, AttributeError):
            if self.process.is_alive():
                self.process.kill()

    def reap(self) -> None:
        """Wait for the process to end (killing it if it lingers) and close the pipe."""
        self.process.join(_REAP_S)
        if self.process.exitcode is None:
            self.kill()
            self.process.join(_REAP_S)
        with contextlib.suppress(OSError):
            self.conn.close()


class WorkerPool:
    """At most ``size`` spawned workers, each running one task at a time."""

    def __init__(self, *, size: int, max_tasks: int, memory_mb: int,
                 runner: str = "service.tasks:run_worker_task", nice: int = 0) -> None:
        self.size = size
        self.nice = nice
        self.max_tasks = max_tasks
        self.memory_bytes = memory_mb << 20
        self.runner = runner
        self._ctx = multiprocessing.get_context("spawn")
        self._idle: list[_Worker] = []
        self._busy: set[_Worker] = set()
        self._warming = 0
        self._slots: asyncio.Semaphore | None = None
        self._threads = ThreadPoolExecutor(max_workers=2 * size + 2,
                                           thread_name_prefix="pipechain-wait")
        self._background: set[asyncio.Future[Any]] = set()
        self._orphans: list[_Worker] = []
        self._closed = False
        self.counts = {"spawned": 0, "recycled": 0, "killed": 0, "crashed": 0}

    async def start(self) -> None:
        """Start every worker now, so that the first tasks find them warm."""
        for _ in range(self.size):
            self._prewarm()

    def stats(self) -> dict[str, int]:
        return {"size": self.size, "idle": len(self._idle), "busy": len(self._busy),
                **self.counts}

    def _spawn(self) -> _Worker:
        self.counts["spawned"] += 1
        return _Worker(self._ctx, self.runner, self.memory_bytes, self.max_tasks, self.nice)

    def _prewarm(self) -> None:
        if self._closed or len(self._idle) + len(self._busy) + self._warming >= self.size:
            return
        loop = asyncio.get_running_loop()
        self._warming += 1
        fut = loop.run_in_executor(self._threads, self._spawn)

        def done(f: asyncio.Future[_Worker]) -> None:
            self._warming -= 1
            self._background.discard(f)
            if f.cancelled() or f.exception() is not None:
                return
            worker = f.result()
            if self._closed or len(self._idle) + len(self._busy) + self._warming >= self.size:
                self._discard(worker, kill=True)
            else:
                self._idle.append(worker)

        self._background.add(fut)
        fut.add_done_callback(done)

    def _discard(self, worker: _Worker, *, kill: bool) -> None:
        """Let a worker go; its process is reaped in the background."""
        if kill:
            worker.kill()
        if self._closed:
            self._orphans.append(worker)
            return
        fut = asyncio.get_running_loop().run_in_executor(self._threads, worker.reap)
        self._background.add(fut)
        fut.add_done_callback(self._background.discard)

    async def run(self, message: dict[str, Any], *, wall_s: float) -> TaskOutcome:
        """Run one task in a worker within ``wall_s`` seconds (waiting for a worker included)."""
        if self._closed:
            return TaskOutcome(Ending.CRASHED, reason="the worker pool is shut down")
        loop = asyncio.get_running_loop()
        if self._slots is None:
            self._slots = asyncio.Semaphore(self.size)
        deadline = loop.time() + wall_s
        if not await _acquire(self._slots, wall_s):
            return TaskOutcome(Ending.TIMEOUT, seconds=wall_s,
                               reason=f"no worker became free within {wall_s:g} s")
        worker: _Worker | None = None
        try:
            if self._idle:
                worker = self._idle.pop()
            else:  # counted while it starts, so that a prewarm does not overfill the pool
                self._warming += 1
                try:
                    worker = await loop.run_in_executor(self._threads, self._spawn)
                finally:
                    self._warming -= 1
            self._busy.add(worker)
            fut = loop.run_in_executor(self._threads, worker.call, message,
                                       deadline - loop.time(), wall_s)
            try:
                outcome = await fut
            except asyncio.CancelledError:
                self.counts["killed"] += 1
                worker.kill()  # the waiting thread sees the pipe close and reaps it
                raise
            if outcome.ending is Ending.TIMEOUT:
                self.counts["killed"] += 1
            elif outcome.ending is Ending.CRASHED:
                self.counts["crashed"] += 1
            elif worker.spent:
                self.counts["recycled"] += 1
                self._discard(worker, kill=False)
            else:
                self._busy.discard(worker)
                self._idle.append(worker)
                worker = None
            return outcome
        finally:
            if worker is not None:
                self._busy.discard(worker)
                self._prewarm()
            self._slots.release()

    async def close(self) -> None:
        """Kill every worker and wait for them to end."""
        self._closed = True
        for w in [*self._idle, *self._busy]:
            w.kill()
        for fut in list(self._background):
            with contextlib.suppress(Exception, asyncio.CancelledError):
                await fut
        workers = [*self._idle, *self._busy, *self._orphans]
        self._idle.clear()
        self._busy.clear()
        self._orphans.clear()
        loop = asyncio.get_running_loop()
        for w in workers:
            w.kill()
            await loop.run_in_executor(self._threads, w.reap)
        self._threads.shutdown(wait=False, cancel_futures=True)
