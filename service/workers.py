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
* a worker is recycled after ``max_tasks`` tasks, or after a task that left its resident
  memory (RSS) at ``recycle_mb`` or more (as gunicorn's ``max_requests``, between tasks:
  no task is lost), and a replacement is started at once.  Memory is what recycling
  bounds: a Z3 worker's RSS rises by a few MiB with every proof and never comes down
  (measured, issue 11: 97, 118, 123, 127, 131 MiB after five slope-range proofs run in
  one process, with no Python object left over between them and Z3's own allocation
  estimate back at zero, so it is native memory that the allocator keeps);
* a pool of heavy work runs its workers at a lower CPU priority (``nice``), so that on a
  small machine they yield the cores to the server and to quick work.

The event loop never waits on a pipe: each task's blocking wait runs in a thread of the
pool's own executor and is awaited as an asyncio future.

Cancelling the awaiting coroutine (``DELETE /v1/jobs/{id}``) cancels the task *in* the
worker, which then serves the next one: a respawn costs seconds of CPU (a fresh
interpreter imports Z3 and the solver), and twenty submit+DELETE pairs must not cost
twenty of them.  The server sends the task's number on a second pipe; a thread of the
worker (:class:`_Canceller`) interrupts Z3 (``Z3_interrupt``, thread-safe) and raises
:class:`TaskCancelled` in the worker's main thread (``PyThreadState_SetAsyncExc``: the
solver is plain Python between Z3 calls), again every ``_CANCEL_REPEAT_S`` until the
task has unwound; the worker answers ``cancelled``.  The slot stays taken until then.
Only a worker that has not answered within ``CANCEL_GRACE_S`` is killed (once), and the
grace counts the time the worker *could* run: the wall clock less the time its threads
waited for a core (``/proc/<pid>/task/*/schedstat``), within ``CANCEL_WALL_S`` of wall
clock in all.  On the loaded 2-core machine (a load average of 10-15) a ``nice`` worker
waits for a core most of the time: measured, 30.0 s of 30.9 s, and 29.7 of 30.1, while it
unwound a cancelled task.  Counted in wall time, that wait killed two or three of twenty
cancelled workers (``tests/integration/test_service_cancel.py``), each a respawn, which
costs the starved machine seconds of CPU more.  A stuck worker still runs out of its
grace: one that computes and does not unwind, or one that sleeps, waits for no core.  No
cancel lands inside an import (importlib's locks would stay taken), so a pool imports
its tasks' modules (``preload``: Z3 and the solver's queries for the heavy pool) before
its workers say they are ready.
"""

from __future__ import annotations

import asyncio
import contextlib
import ctypes
import importlib
import logging
import multiprocessing
import os
import resource
import signal
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from enum import Enum
from multiprocessing.connection import Connection
from typing import Any

from service.inline import in_import
from solver.errors import PipeError

__all__ = ["Ending", "TaskOutcome", "WorkerPool"]

log = logging.getLogger("service.workers")

_REAP_S = 5.0
_STARTUP_S = 120.0  # a worker's imports, on a loaded machine (less its wait for a core)
_STARTUP_WALL_S = 600.0  # ... and of wall clock in all
_PR_SET_PDEATHSIG = 1
CANCEL_GRACE_S = 3.0  # a cancelled task must unwind within this, or its worker is killed
CANCEL_WALL_S = 300.0  # ... and within this of wall clock, however long it waited for a core
_CANCEL_REPEAT_S = 0.05


class Ending(str, Enum):
    """How a task ended."""

    OK = "ok"              # the runner returned a result
    ERROR = "error"        # the runner raised; ``error`` is the error's ``as_dict()``
    TIMEOUT = "timeout"    # past the wall clock (or no worker free): the worker was killed
    CRASHED = "crashed"    # the worker died before it answered
    CANCELLED = "cancelled"  # cancelled in the worker, which goes on serving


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


class TaskCancelled(BaseException):
    """Raised in a worker's main thread when the server cancels its task."""


class _Canceller:
    """A worker's thread that cancels the running task when the server asks (by number).

    :meth:`begin` and :meth:`end` bracket a task in the main thread; between them a cancel
    of that task's number interrupts Z3 and raises :class:`TaskCancelled` in the main
    thread, again every ``_CANCEL_REPEAT_S`` until :meth:`end`.  :meth:`end` clears an
    exception raised but not yet delivered, so none lands after it.
    """

    def __init__(self, conn: Connection) -> None:
        self.conn = conn
        self.main = threading.get_ident()
        self.lock = threading.Lock()
        self.seq: int | None = None
        self.asked: int | None = None
        self.interrupted = False
        previous = sys.unraisablehook

        def quiet(unraisable: Any) -> None:  # one landed in a __del__: raised again
            if unraisable.exc_type is not TaskCancelled:
                previous(unraisable)

        sys.unraisablehook = quiet
        threading.Thread(target=self._listen, name="pipechain-cancel", daemon=True).start()

    def begin(self, seq: int) -> None:
        with self.lock:
            self.seq = seq
            self.interrupted = False

    def end(self) -> bool:
        """The task is over; True if it was interrupted."""
        with self.lock:
            self.seq = None
            was, self.interrupted = self.interrupted, False
            if was:
                ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(self.main), None)
        return was

    def _listen(self) -> None:
        while True:
            try:
                asked = self.conn.recv()
            except (EOFError, OSError):
                return
            while self._interrupt(asked):
                time.sleep(_CANCEL_REPEAT_S)

    def _interrupt(self, asked: int) -> bool:
        """Interrupt task ``asked`` if it still runs; True if it does (and was interrupted)."""
        with self.lock:
            if self.seq != asked:
                return False
            if in_import(sys._current_frames().get(self.main)):
                return True  # never inside an import (service.inline.in_import): next round
            self.interrupted = True
            z3 = sys.modules.get("z3")
            if z3 is not None:
                with contextlib.suppress(Exception):
                    z3.main_ctx().interrupt()
            ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(self.main),
                                                       ctypes.py_object(TaskCancelled))
            return True


def _attempt(fn: Any, message: Any, memory_bytes: int) -> tuple[str, Any]:
    """Run one task; the reply to send (a solver error is a reply, not a crash)."""
    try:
        return ("ok", fn(message))
    except PipeError as exc:
        return ("error", exc.as_dict())
    except MemoryError:
        return ("crashed", "MemoryError: the worker reached its address-space limit of "
                           f"{memory_bytes >> 20} MiB")
    except Exception as exc:
        return ("error", {"type": "TaskFailed", "field": "",
                          "message": f"{type(exc).__name__}: {exc}"})


_CANCELLED = ("cancelled", "the task was cancelled")


def _serve_one(fn: Any, seq: int, message: Any, canceller: _Canceller,
               memory_bytes: int) -> tuple[str, Any]:
    """One task under the canceller: wherever a :class:`TaskCancelled` lands, the reply is
    ``cancelled`` and the worker is in its loop again."""
    reply: tuple[str, Any] | None = None
    while True:
        try:
            if reply is None:
                canceller.begin(seq)
                reply = _attempt(fn, message, memory_bytes)
            if canceller.end():
                reply = _CANCELLED
            if reply is _CANCELLED:
                _fresh_z3()
            return reply
        except TaskCancelled:
            reply = _CANCELLED


def _fresh_z3() -> None:
    """After a cancel: Z3's main context keeps its interrupt (the next task's first call
    would fail, "push canceled"), so the next task gets a new one.  The cancelled task's
    terms went with its frames; nothing of the solver keeps a term between tasks."""
    core = sys.modules.get("z3.z3")  # where main_ctx() keeps it
    if core is not None:
        core._main_ctx = None  # type: ignore[attr-defined]


def resident_mib() -> float:
    """This process's resident memory (RSS) in MiB, from ``/proc`` (0 where there is none)."""
    try:
        with open("/proc/self/statm", "rb") as statm:
            pages = int(statm.read().split()[1])
    except (OSError, IndexError, ValueError):  # pragma: no cover - not Linux
        return 0.0
    return pages * os.sysconf("SC_PAGE_SIZE") / (1 << 20)


def _child_main(conn: Connection, runner: str, memory_bytes: int, max_tasks: int,
                parent: int, nice: int = 0, cancels: Connection | None = None,
                preload: tuple[str, ...] = (), recycle_mb: int = 0) -> None:
    """A worker process: run up to ``max_tasks`` tasks from ``conn``, then exit; or exit
    after the first task that leaves its RSS at ``recycle_mb`` or more (0: never).

    Each reply is ``(kind, payload, last)``: ``last`` says that this worker exits after
    it, so that the server never sends a task to a worker that is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent(parent)
    if nice:
        os.nice(nice)  # heavy work yields the CPU to the server and to decisions
    if memory_bytes:
        resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
    module, _, name = runner.partition(":")
    fn = getattr(importlib.import_module(module), name)
    for extra in preload:  # before "ready": an import is never interrupted by a cancel
        importlib.import_module(extra)
    canceller = _Canceller(cancels) if cancels is not None else None
    conn.send(("ready", os.getpid()))
    for done in range(1, max_tasks + 1):
        try:
            sent = conn.recv()
        except (EOFError, OSError):
            return
        if sent is None:
            return
        seq, message = sent
        if canceller is None:
            reply = _attempt(fn, message, memory_bytes)
        else:
            reply = _serve_one(fn, seq, message, canceller, memory_bytes)
        last = reply[0] == "crashed" or done == max_tasks or (
            recycle_mb > 0 and resident_mib() >= recycle_mb)
        try:
            conn.send((*reply, last))
        except (OSError, ValueError):
            return
        if last:
            return


def waited_for_cpu_s(pid: int) -> float | None:
    """The most seconds that any thread of process ``pid`` has waited for a core (runnable,
    not running: the second figure of ``/proc/<pid>/task/<tid>/schedstat``), or None
    where the kernel does not say."""
    try:
        threads = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return None
    most = None
    for tid in threads:
        try:
            with open(f"/proc/{pid}/task/{tid}/schedstat", "rb") as stat:
                waited = int(stat.read().split()[1]) / 1e9
        except (OSError, IndexError, ValueError):
            continue
        most = waited if most is None else max(most, waited)
    return most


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
                 nice: int = 0, preload: tuple[str, ...] = (), recycle_mb: int = 0) -> None:
        parent, child = ctx.Pipe(duplex=True)
        cancels, self._cancels = ctx.Pipe(duplex=False)
        self.process = ctx.Process(target=_child_main, name="pipechain-worker", daemon=True,
                                   args=(child, runner, memory_bytes, max_tasks, os.getpid(),
                                         nice, cancels, preload, recycle_mb))
        self.process.start()
        child.close()
        cancels.close()
        self.conn: Connection = parent
        self.seq = 0  # the number of the task last sent
        self._lock = threading.Lock()  # a cancel and the send of a task, one at a time
        self._in_flight = False  # a task was sent and its answer not yet read
        self.cancel_pending = False  # cancelled before it was sent: it is not sent
        self.tasks = 0
        self.max_tasks = max_tasks
        self.exiting = False  # its last reply said it exits (max_tasks, or its memory)
        self.killed = False  # killed for not unwinding a cancelled task (counted so)
        self.ready = False

    @property
    def spent(self) -> bool:
        return self.exiting or self.tasks >= self.max_tasks

    def _wait_ready(self) -> str | None:
        """Wait for the worker's imports to finish; the reason if it never got there."""
        if self.ready:
            return None
        start, waited0 = time.monotonic(), waited_for_cpu_s(self.process.pid) or 0.0
        while True:  # _STARTUP_S of the time it could run (as a cancel's grace)
            if self.conn.poll(1.0):
                try:
                    kind, _ = self.conn.recv()
                except (EOFError, OSError):
                    kind = ""
                if kind == "ready":
                    self.ready = True
                    return None
                break
            elapsed = time.monotonic() - start
            waited = (waited_for_cpu_s(self.process.pid) or waited0) - waited0
            if elapsed - waited >= _STARTUP_S or elapsed >= _STARTUP_WALL_S or \
                    not self.process.is_alive():
                break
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
        with self._lock:
            if self.cancel_pending:
                self.cancel_pending = False
                return TaskOutcome(Ending.CANCELLED, reason="cancelled before it was sent")
            self.seq += 1
            try:
                self.conn.send((self.seq, message))
            except (OSError, ValueError):
                self.reap()
                return TaskOutcome(Ending.CRASHED, reason=_death(self.process.exitcode))
            self._in_flight = True
        try:
            return self._answer(start, deadline, wall_s)
        finally:
            with self._lock:
                self._in_flight = False

    def _answer(self, start: float, deadline: float, wall_s: float) -> TaskOutcome:
        """Wait for the answer of the task just sent (blocking)."""
        remaining = deadline - time.monotonic()
        if remaining <= 0 or not self.conn.poll(remaining):
            self.kill()
            self.reap()
            return TaskOutcome(Ending.TIMEOUT, seconds=time.monotonic() - start,
                               reason=f"wall-clock limit of {wall_s:g} s exceeded; the "
                                      "worker was killed")
        try:
            kind, payload, self.exiting = self.conn.recv()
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
        if kind == "cancelled":
            return TaskOutcome(Ending.CANCELLED, reason=str(payload), seconds=seconds)
        self.reap()
        return TaskOutcome(Ending.CRASHED, reason=str(payload), seconds=seconds)

    def cancel(self) -> None:
        """Cancel the task: in the worker if it was sent (the worker answers ``cancelled``),
        else before it is sent (the worker may still be starting)."""
        with self._lock:
            if not self._in_flight:
                self.cancel_pending = True
                return
            with contextlib.suppress(OSError, ValueError):
                self._cancels.send(self.seq)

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
        with contextlib.suppress(OSError):
            self._cancels.close()


class WorkerPool:
    """At most ``size`` spawned workers, each running one task at a time."""

    def __init__(self, *, size: int, max_tasks: int, memory_mb: int,
                 runner: str = "service.tasks:run_worker_task", nice: int = 0,
                 preload: tuple[str, ...] = (), recycle_mb: int = 0) -> None:
        self.size = size
        self.recycle_mb = recycle_mb
        self.preload = preload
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
        self.counts = {"tasks": 0, "spawned": 0, "recycled": 0, "killed": 0, "crashed": 0,
                       "cancelled": 0}

    async def start(self) -> None:
        """Start every worker now, so that the first tasks find them warm."""
        for _ in range(self.size):
            self._prewarm()

    def stats(self) -> dict[str, int]:
        return {"size": self.size, "idle": len(self._idle), "busy": len(self._busy),
                **self.counts}

    def _spawn(self) -> _Worker:
        self.counts["spawned"] += 1
        return _Worker(self._ctx, self.runner, self.memory_bytes, self.max_tasks, self.nice,
                       self.preload, self.recycle_mb)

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
        handed_off = False  # a cancelled task: _settle releases the worker and the slot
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
            self.counts["tasks"] += 1
            fut = loop.run_in_executor(self._threads, worker.call, message,
                                       deadline - loop.time(), wall_s)
            try:
                outcome = await asyncio.shield(fut)
            except asyncio.CancelledError:
                self._settle(worker, fut)
                handed_off = True
                worker = None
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
            if not handed_off:
                self._slots.release()

    def _settle(self, worker: _Worker, fut: asyncio.Future[TaskOutcome]) -> None:
        """A task was cancelled: ask its worker to drop it, and take the worker back when it
        answers (killing it past ``CANCEL_GRACE_S``); the pool's slot is released then."""
        loop = asyncio.get_running_loop()
        worker.cancel()
        timers: list[asyncio.TimerHandle] = []
        since = (loop.time(), waited_for_cpu_s(worker.process.pid) or 0.0)
        timers.append(loop.call_later(CANCEL_GRACE_S, self._kill_late, worker, fut, timers,
                                      since))

        def settled(f: asyncio.Future[TaskOutcome]) -> None:
            timers[-1].cancel()
            outcome = None if f.cancelled() or f.exception() is not None else f.result()
            self._busy.discard(worker)
            worker.cancel_pending = False  # the call is over: the next task is not cancelled
            if outcome is not None and outcome.ending in (Ending.CANCELLED, Ending.OK,
                                                          Ending.ERROR):
                self.counts["cancelled"] += 1
                if self._closed or worker.spent:
                    self.counts["recycled"] += not self._closed
                    self._discard(worker, kill=self._closed)
                    self._prewarm()
                else:
                    self._idle.append(worker)
            else:
                self.counts["crashed"] += outcome is not None and \
                    outcome.ending is Ending.CRASHED and not worker.killed
                self._prewarm()
            assert self._slots is not None
            self._slots.release()

        fut.add_done_callback(settled)

    def _kill_late(self, worker: _Worker, fut: asyncio.Future[TaskOutcome],
                   timers: list[asyncio.TimerHandle], since: tuple[float, float]) -> None:
        """Kill a cancelled worker that has had ``CANCEL_GRACE_S`` to unwind: of wall clock
        less its wait for a core, or ``CANCEL_WALL_S`` of wall clock; else look again when
        that may be so."""
        if fut.done():
            return
        loop = asyncio.get_running_loop()
        elapsed = loop.time() - since[0]
        waited = (waited_for_cpu_s(worker.process.pid) or since[1]) - since[1]
        chance = elapsed - max(waited, 0.0)
        if worker.cancel_pending or (chance < CANCEL_GRACE_S and elapsed < CANCEL_WALL_S):
            # still starting (its task will not be sent), or starved of CPU: not stuck
            later = CANCEL_GRACE_S if worker.cancel_pending else CANCEL_GRACE_S - chance
            timers.append(loop.call_later(max(later, 0.05), self._kill_late, worker, fut,
                                          timers, since))
            return
        self.counts["killed"] += 1
        worker.killed = True
        log.warning("a cancelled task did not unwind: its worker is killed after %.1f s "
                    "(%.1f s of them waiting for a core)", elapsed, waited)
        worker.kill()  # the waiting thread sees the pipe close and reaps it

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
