"""The in-process lane and the answer caps: a call past its clock is interrupted, cut answers
name their cap."""

from __future__ import annotations

import asyncio
import sys
import time

import pytest

from service.caps import AnswerCaps, cap_decision
from service.inline import LANE_SWITCH_S, WAIT_ALLOWANCE_S, InlineLane, InlineOverrun


def _spin(seconds: float) -> str:
    end = time.monotonic() + seconds
    n = 0
    while time.monotonic() < end:
        n += 1
    return "done"


def test_a_quick_call_returns_its_result():
    lane = InlineLane(threads=1)
    try:
        assert asyncio.run(lane.run(_spin, 0.01, seconds=5)) == "done"
    finally:
        lane.close()


def test_an_overrun_is_interrupted_within_its_clock_and_the_thread_is_reused():
    lane = InlineLane(threads=1)

    async def go():
        t0 = time.monotonic()
        with pytest.raises(InlineOverrun):
            await lane.run(_spin, 3600, seconds=0.2)
        elapsed = time.monotonic() - t0
        return elapsed, await lane.run(_spin, 0.01, seconds=5)

    try:
        elapsed, again = asyncio.run(go())
    finally:
        lane.close()
    assert elapsed < 2
    assert again == "done"
    assert lane.counts["overruns"] == 1


def test_cancelling_the_caller_interrupts_the_thread():
    lane = InlineLane(threads=1)

    async def go():
        task = asyncio.ensure_future(lane.run(_spin, 3600, seconds=3600))
        await asyncio.sleep(0.2)
        task.cancel()
        with pytest.raises(asyncio.CancelledError):
            await task
        t0 = time.monotonic()
        out = await lane.run(_spin, 0.01, seconds=5)  # the one thread is free again
        return out, time.monotonic() - t0

    try:
        out, waited = asyncio.run(go())
    finally:
        lane.close()
    assert out == "done"
    assert waited < 2


def test_the_clock_is_of_cpu_time_and_the_cpu_is_counted():
    """A call that waits (here: sleeps) past its clock, within the allowance, is not its
    work and ends; a call that computes past its clock is stopped, its CPU counted."""
    lane = InlineLane(threads=1)

    async def go():
        slept = await lane.run(time.sleep, WAIT_ALLOWANCE_S / 5, seconds=0.002)
        with pytest.raises(InlineOverrun):
            await lane.run(_spin, 3600, seconds=0.02)
        return slept

    try:
        assert asyncio.run(go()) is None
    finally:
        lane.close()
    assert lane.counts["overruns"] == 1
    assert 0 < lane.counts["cpu_ms"] < 2000  # at most its clock, less when it waited


def test_a_lane_call_lowers_the_switch_interval_and_the_last_puts_it_back():
    """The event loop waits at most LANE_SWITCH_S for the GIL that a lane thread holds."""
    lane = InlineLane(threads=1)
    before = sys.getswitchinterval()
    seen = []

    async def go():
        await asyncio.gather(lane.run(lambda: seen.append(sys.getswitchinterval()), seconds=5),
                             lane.run(_spin, 0.01, seconds=5))

    try:
        asyncio.run(go())
    finally:
        lane.close()
    assert seen == [pytest.approx(min(before, LANE_SWITCH_S))]
    assert sys.getswitchinterval() == pytest.approx(before)


def test_a_long_itinerary_is_cut_and_names_its_cap():
    answer = {"outcome": "exit", "bounces": 9, "at": ["1", "0"], "crossings": 99,
              "itinerary": [[1, "forward"]] * 100}
    out = cap_decision(answer, AnswerCaps(max_itinerary=10))
    assert len(out["itinerary"]) == 10
    assert out["truncated"] == {"itinerary": {"kept": 10, "total": 100,
                                              "limit": "PIPECHAIN_MAX_ITINERARY"}}
    assert (out["outcome"], out["bounces"], out["crossings"]) == ("exit", 9, 99)


def test_a_compressed_itinerary_too_large_for_the_answer_bytes_is_cut():
    rules = [[[j, "forward"], [j + 1, "backward"]] for j in range(5_000)]
    answer = {"outcome": "exit", "bounces": 9, "at": ["1", "0"], "crossings": 99,
              "itinerary": None, "itinerary_length": 123_456,
              "itinerary_runs": [[[{"rule": 4_999, "shift": 1}], 1, 0]],
              "itinerary_rules": rules}
    assert cap_decision(answer, AnswerCaps(max_answer_bytes=1 << 20)) == answer
    out = cap_decision(answer, AnswerCaps(max_answer_bytes=64 << 10))
    assert out["itinerary_runs"] is None
    assert "itinerary_rules" not in out
    assert out["truncated"] == {"itinerary": {"kept": 0, "total": 123_456,
                                              "limit": "PIPECHAIN_MAX_ANSWER_BYTES"}}
    assert (out["outcome"], out["bounces"], out["crossings"]) == ("exit", 9, 99)


def test_a_trace_is_cut_to_the_answer_bytes():
    answer = {"outcome": "exit", "bounces": 1, "at": ["1", "0"], "crossings": 0,
              "itinerary": [], "trace": [["1" * 60, "2" * 60]] * 10_000}
    out = cap_decision(answer, AnswerCaps(max_answer_bytes=64 << 10))
    import json

    assert len(json.dumps(out, separators=(",", ":"))) < 64 << 10
    assert out["truncated"]["trace"]["total"] == 10_000
    assert out["truncated"]["trace"]["limit"] == "PIPECHAIN_MAX_ANSWER_BYTES"
    assert 0 < len(out["trace"]) == out["truncated"]["trace"]["kept"]
