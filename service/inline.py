"""Bounded in-process calls: a solver call in a server thread, stopped when it overruns.

A quick decision or the parse of a number text is cheaper in a thread of the server than
a round trip to a worker process, but it must not run unbounded there: a rational slope
such as ``1/612028`` decides in seconds to minutes, and ``tan(pi/1000)`` takes sympy
minutes.  :class:`InlineLane` runs such a call in one of a few threads of its own and
gives it a wall clock that counts from the moment the call *starts* (waiting for a free
thread is bounded by the other calls' clocks).  Past it, or when the awaiting coroutine is
cancelled (the client went away, the server is stopping), the thread is interrupted with
:class:`Overrun`, an asynchronous exception (``PyThreadState_SetAsyncExc``): the solver is
plain Python, so the exception lands at the next bytecode, the call unwinds and the
thread is free again.  The caller sees :class:`InlineOverrun` and decides what follows
(the worker pool, or an error naming the limit).

The lane has few threads on purpose (one by default): each holds the GIL while it
computes, and the event loop (``/healthz`` and every quick request) must get it back.
A thread that wants the GIL waits for the holder for the switch interval (Python's
5 ms, a server's 1 ms: :data:`service.app.SWITCH_INTERVAL_S`) each time, and the loop
thread wants it again after every wait for I/O, several times a request: a lane thread
computing for tens of milliseconds (the earlier decision clock was 50 ms of wall clock)
delays every request the loop handles meanwhile by a few switch intervals.  So (a) the
clock of a call is of the lane thread's *CPU* time (``pthread_getcpuclockid``), like
:func:`on_loop`'s, and a decision gets the loop's clock there too (``inline_decide_s``,
2 ms): heavy work belongs in the worker processes, and the lane only catches the
decisions that arrive while :func:`on_loop` is calm; (b) while a lane call runs, the
switch interval is :data:`LANE_SWITCH_S` (0.5 ms), so the loop waits at most that for the
GIL; the lane thread keeps about half of it, and a costly parse (``parse_wall_s``) is
bounded by its own clock as before.

Cheaper still is no hop at all: :func:`on_loop` runs a call on the event loop's own
thread under a clock of a millisecond or two, checked by the interval timer
(``SIGALRM``, ``setitimer``): past it the signal handler raises :class:`Overrun` into
the call, which unwinds, and the caller moves it to the lane (or a worker) from the
start; the clock is of the call's CPU time, so that waiting for a core on a loaded
machine does not count as its work (:data:`WAIT_ALLOWANCE_S`).  A thread hop costs a
wake-up of the lane thread and of the loop (about half of a quick decision's time on the
2-core machine); a call that needs longer than the clock loses at most the clock.
Signals reach only the main thread, so :func:`on_loop` works where the loop runs there
(uvicorn, each of its server processes) and answers :data:`NOT_ON_LOOP` elsewhere (a
test client's thread), where the lane is used.
"""

from __future__ import annotations

import asyncio
import ctypes
import signal
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

__all__ = ["LANE_SWITCH_S", "NOT_ON_LOOP", "InlineLane", "InlineOverrun", "Overrun", "on_loop"]

T = TypeVar("T")

_INTERRUPT_WAIT_S = 5.0  # how long a stop waits for the interrupted thread to unwind
_REPEAT_S = 0.05  # how often the interrupt is raised again until the thread unwinds
_MIN_WAIT_S = 0.0005  # the shortest wait of the watcher for CPU time still owed
LANE_SWITCH_S = 0.0005
"""The interpreter's switch interval while a lane call runs (``sys.setswitchinterval``): the
longest the event loop's thread waits for the GIL that a lane thread holds."""


class Overrun(BaseException):
    """Raised asynchronously into a thread whose call ran past its clock."""


class InlineOverrun(Exception):
    """An in-process call was stopped: ``seconds`` is the clock it had."""

    def __init__(self, seconds: float) -> None:
        super().__init__(f"stopped after {seconds:g} s")
        self.seconds = seconds


class _Call:
    """One call's state, shared by its thread and the coroutine that watches it."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.ident: int | None = None
        self.started: float | None = None
        self.clock: int | None = None  # the lane thread's CPU clock
        self.cpu0 = 0.0
        self.cpu_s = 0.0  # CPU seconds the call took, once it has ended
        self.running = False
        self.interrupted = False

    def cpu_used(self) -> float:
        """CPU seconds of the call's thread since the call started (0 before)."""
        if self.clock is None:
            return 0.0
        try:
            return time.clock_gettime(self.clock) - self.cpu0
        except OSError:  # the thread has ended
            return self.cpu_s

    def interrupt(self) -> bool:
        """Raise :class:`Overrun` in the thread if the call still runs; True if raised.

        It may be raised again: an exception that lands in a ``__del__`` run by the
        garbage collector is printed and dropped by the interpreter.
        """
        with self.lock:
            if not self.running or self.ident is None:
                return False
            if in_import(sys._current_frames().get(self.ident)):
                return False  # not inside an import: the caller tries again
            self.interrupted = True
            ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(self.ident),
                                                       ctypes.py_object(Overrun))
            return True


def _body(call: _Call, fn: Callable[..., T], args: tuple[Any, ...]) -> tuple[bool, Any]:
    """Run ``fn`` in a lane thread: (True, result), or (False, None) when interrupted."""
    try:
        with call.lock:
            call.ident = threading.get_ident()
            call.clock = time.pthread_getcpuclockid(call.ident)
            call.cpu0 = time.thread_time()
            call.started = time.monotonic()
            call.running = True
        try:
            result = fn(*args)
        finally:
            with call.lock:
                call.running = False
                call.cpu_s = time.thread_time() - call.cpu0
        return True, result
    except Overrun:
        return False, None


def _quiet_overruns() -> None:
    """Drop the interpreter's report of an :class:`Overrun` that landed where exceptions
    cannot propagate (a ``__del__``, a ``gc`` callback): the lane raises it again."""
    previous = sys.unraisablehook
    if getattr(previous, "pipechain_quiet", False):
        return

    def hook(unraisable: Any) -> None:
        if unraisable.exc_type is not Overrun:
            previous(unraisable)

    hook.pipechain_quiet = True  # type: ignore[attr-defined]
    sys.unraisablehook = hook


class InlineLane:
    """``threads`` threads for bounded in-process calls (:meth:`run`)."""

    def __init__(self, *, threads: int, name: str = "pipechain-inline") -> None:
        _quiet_overruns()
        self.threads = threads
        self._executor = ThreadPoolExecutor(max_workers=threads, thread_name_prefix=name)
        self.counts: dict[str, float] = {"calls": 0, "overruns": 0, "cpu_ms": 0.0}
        self._active = 0
        self._switch = sys.getswitchinterval()

    async def run(self, fn: Callable[..., T], *args: Any, seconds: float) -> T:
        """``fn(*args)`` in a lane thread within ``seconds`` of its CPU time, or InlineOverrun.

        The clock counts from the call's start (waiting for a free thread is bounded by
        the other calls' clocks); it is the lane thread's CPU time, and at most ``seconds
        + WAIT_ALLOWANCE_S`` of wall-clock time (waiting for a core, or for the GIL).
        Exceptions of ``fn`` propagate.  Cancelling the awaiting coroutine interrupts the
        call too (and waits, briefly, for the thread to unwind).
        """
        loop = asyncio.get_running_loop()
        call = _Call()
        self.counts["calls"] += 1
        self._enter()
        try:
            fut = loop.run_in_executor(self._executor, _body, call, fn, args)
            ok, result = await self._watch(call, fut, seconds)
        finally:
            self.counts["cpu_ms"] += round(1000 * call.cpu_s, 3)
            self._leave()
        if not ok:
            raise InlineOverrun(seconds)
        return result  # type: ignore[no-any-return]

    async def _watch(self, call: _Call, fut: asyncio.Future[tuple[bool, Any]],
                     seconds: float) -> tuple[bool, Any]:
        """Wait for ``fut``; interrupt its call once it has had its clock (:meth:`run`)."""
        given_up = 0.0
        try:
            while True:
                if call.started is None:
                    wait = seconds
                else:
                    now = time.monotonic()
                    owed = seconds - call.cpu_used()
                    left = call.started + seconds + WAIT_ALLOWANCE_S - now
                    wait = max(call.started + seconds - now, min(owed, left))
                    wait = max(wait, _MIN_WAIT_S) if wait > 0 else wait
                if wait <= 0:
                    first = not call.interrupted
                    if call.interrupt() and first:
                        self.counts["overruns"] += 1
                        given_up = time.monotonic() + _INTERRUPT_WAIT_S
                    if call.interrupted and time.monotonic() > given_up:
                        raise InlineOverrun(seconds)  # the thread did not unwind: leave it
                    wait = _REPEAT_S
                done, _ = await asyncio.wait({fut}, timeout=wait)
                if done:
                    return fut.result()
        except asyncio.CancelledError:
            if not call.interrupt():
                fut.cancel()  # not started yet: it never will
            raise

    def _enter(self) -> None:
        """A call begins: the first lowers the switch interval to :data:`LANE_SWITCH_S`."""
        self._active += 1
        if self._active == 1:
            self._switch = sys.getswitchinterval()
            sys.setswitchinterval(min(self._switch, LANE_SWITCH_S))

    def _leave(self) -> None:
        """A call ends: the last puts the switch interval back."""
        self._active -= 1
        if self._active == 0:
            sys.setswitchinterval(self._switch)

    def close(self) -> None:
        self._executor.shutdown(wait=False, cancel_futures=True)


NOT_ON_LOOP: Any = object()
"""What :func:`on_loop` answers where it cannot run the call (not the main thread)."""

_REPEAT_ALARM_S = 0.001  # the timer fires again until the call has unwound
CALM_S = 0.05
"""After an overrun, :func:`on_loop` runs nothing for this long (the lane is used): an
overrun holds the loop for its clock and then until the interpreter gets back from C
code (big-number arithmetic: measured up to 10 ms on the loaded 2-core machine), so a
flood of heavy requests may cost the loop at most about a fifth of its time."""
WAIT_ALLOWANCE_S = 0.05
"""How much longer than its clock, in wall-clock time, a call on the loop may take when it
has not yet had its clock's worth of CPU: it was waiting for a core.  On the shared
2-core machine a process waits for milliseconds at a time: measured in-process at a load
average of 6-8, 1.9-2.2 % of quick decides overran a 2 ms wall clock, every one having
used about 0.15 ms of CPU and waited 2-12 ms; each such overrun sent its request the slow
way and the next ``CALM_S`` of requests to the lane.  So the alarm, at the clock, raises
only once the call has used its clock of this thread's CPU time (``time.thread_time``), or
the allowance is spent as well; else it is set again for the CPU time still owed.  With
4 ms of allowance 0.8-1.6 % still overran, with 50 ms none in 20,000; the CPU a call may
take on the loop is its clock either way.  ``/healthz``'s p99 with ten heavy decides
(tests/integration/test_service_bounds.py), interleaved with the wall clock alone at a
load average of 8-9: 68, 125, 35 ms against 103, 128, 35 ms, no worse.  (A clock of CPU
time alone, ``ITIMER_PROF``, is checked by the kernel at its ticks; in two runs it gave
113 and 192 ms, and was dropped.)"""
_alarm: dict[str, Any] = {"armed": False, "installed": False, "calm_until": 0.0,
                          "seconds": 0.0, "cpu0": 0.0, "wall_cap": 0.0}
LOOP_COUNTS = {"calls": 0, "overruns": 0}
"""This process's :func:`on_loop` calls, and those that overran their clock (``/healthz``)."""


def in_import(frame: Any) -> bool:
    """Whether ``frame`` (or a caller) runs the import machinery.

    An :class:`Overrun` must not land there: importlib's module locks would be left
    taken, and the next thread importing that module would wait forever.  The alarm
    fires again a millisecond later, and the lane raises again every ``_REPEAT_S``.
    """
    while frame is not None:
        if frame.f_code.co_filename.startswith("<frozen importlib"):
            return True
        frame = frame.f_back
    return False


def _on_alarm(signum: int, frame: Any) -> None:
    if not _alarm["armed"] or in_import(frame):
        return
    owed = _alarm["seconds"] - (time.thread_time() - _alarm["cpu0"])
    left = _alarm["wall_cap"] - time.monotonic()
    if owed > 0 and left > 0:  # it waited for a core: the rest of its clock, as CPU
        signal.setitimer(signal.ITIMER_REAL, max(min(owed, left), _REPEAT_ALARM_S / 2),
                         _REPEAT_ALARM_S)
        return
    raise Overrun


def _disarm() -> None:
    _alarm["armed"] = False
    signal.setitimer(signal.ITIMER_REAL, 0)


def on_loop(fn: Callable[..., T], *args: Any, seconds: float) -> T:
    """``fn(*args)`` on this thread within ``seconds``, or :class:`InlineOverrun`.

    Only in the main thread, and not within ``CALM_S`` of an overrun (else
    :data:`NOT_ON_LOOP`, nothing run).  The clock is ``seconds`` of this thread's CPU
    time, and at most ``seconds + WAIT_ALLOWANCE_S`` of wall-clock time (the allowance
    for waiting for a core).  The timer repeats every millisecond past the clock, in case
    an :class:`Overrun` lands where the interpreter drops it (a ``__del__``), and is
    stopped before this returns; the handler raises only while a call is armed, so a late
    signal does nothing.
    """
    if threading.current_thread() is not threading.main_thread() or \
            time.monotonic() < _alarm["calm_until"]:
        return NOT_ON_LOOP  # type: ignore[no-any-return]
    if not _alarm["installed"]:
        if signal.getsignal(signal.SIGALRM) not in (signal.SIG_DFL, None):
            return NOT_ON_LOOP  # type: ignore[no-any-return]  # someone else's timer
        signal.signal(signal.SIGALRM, _on_alarm)
        _alarm["installed"] = True
    LOOP_COUNTS["calls"] += 1
    try:
        try:
            _alarm.update(seconds=seconds, cpu0=time.thread_time(),
                          wall_cap=time.monotonic() + seconds + WAIT_ALLOWANCE_S, armed=True)
            signal.setitimer(signal.ITIMER_REAL, seconds, _REPEAT_ALARM_S)
            return fn(*args)
        finally:
            _disarm()
    except Overrun:
        _disarm()
        LOOP_COUNTS["overruns"] += 1
        _alarm["calm_until"] = time.monotonic() + CALM_S
        raise InlineOverrun(seconds) from None
