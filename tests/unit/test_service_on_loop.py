"""service.inline.on_loop: a call on this thread under a clock checked by SIGALRM."""

from __future__ import annotations

import signal
import threading
import time

import pytest

from service import inline
from service.inline import NOT_ON_LOOP, InlineOverrun, on_loop


def _spin(seconds: float) -> str:
    end = time.monotonic() + seconds
    n = 0
    while time.monotonic() < end:
        n += 1
    return "done"


def test_a_quick_call_returns_and_a_long_one_is_stopped_near_its_clock():
    inline._alarm["calm_until"] = 0.0
    assert on_loop(_spin, 0.0, seconds=0.05) == "done"
    t0 = time.monotonic()
    with pytest.raises(InlineOverrun):
        on_loop(_spin, 5.0, seconds=0.01)
    assert time.monotonic() - t0 < 1.0
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)  # disarmed
    # within CALM_S of the overrun nothing runs on the loop; after it, again
    assert on_loop(_spin, 0.0, seconds=0.05) is NOT_ON_LOOP
    time.sleep(inline.CALM_S)
    assert on_loop(_spin, 0.0, seconds=0.05) == "done"


def test_off_the_main_thread_nothing_runs():
    out: list[object] = []
    thread = threading.Thread(target=lambda: out.append(on_loop(_spin, 0.0, seconds=0.05)))
    thread.start()
    thread.join()
    assert out == [NOT_ON_LOOP]


def test_a_frame_inside_an_import_is_recognized(tmp_path, monkeypatch):
    """The alarm handler's guard: a module body runs under importlib's frames."""
    import importlib
    import sys

    (tmp_path / "pipechain_probe_module.py").write_text(
        "import sys\nFRAME = sys._getframe()\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    module = importlib.import_module("pipechain_probe_module")
    try:
        assert inline.in_import(module.FRAME)
        assert not inline.in_import(sys._getframe())
    finally:
        sys.modules.pop("pipechain_probe_module", None)


def test_waiting_for_a_core_is_not_the_calls_work():
    """The clock counts the call's CPU time, within a wall-clock allowance: a call that
    waits longer than its clock (as a process waits for a core on a loaded machine) but
    computes little is not stopped; one that waits past the allowance is."""
    inline._alarm["calm_until"] = 0.0
    assert on_loop(lambda: time.sleep(0.03) or "done", seconds=0.01) == "done"
    t0 = time.monotonic()
    with pytest.raises(InlineOverrun):
        on_loop(time.sleep, 5.0, seconds=0.01)
    assert time.monotonic() - t0 < 0.01 + inline.WAIT_ALLOWANCE_S + 0.5
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)  # disarmed
    inline._alarm["calm_until"] = 0.0
