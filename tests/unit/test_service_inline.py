"""The in-process lane and the answer caps: a call past its clock is interrupted, cut answers
name their cap."""

from __future__ import annotations

import asyncio
import time

import pytest

from service.caps import AnswerCaps, cap_decision
from service.inline import InlineLane, InlineOverrun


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


def test_a_long_itinerary_is_cut_and_names_its_cap():
    answer = {"outcome": "exit", "bounces": 9, "at": ["1", "0"], "crossings": 99,
              "itinerary": [[1, "forward"]] * 100}
    out = cap_decision(answer, AnswerCaps(max_itinerary=10))
    assert len(out["itinerary"]) == 10
    assert out["truncated"] == {"itinerary": {"kept": 10, "total": 100,
                                              "limit": "PIPECHAIN_MAX_ITINERARY"}}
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
