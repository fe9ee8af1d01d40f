"""The worker pool: spawned processes, wall clock, crash, memory limit, recycling, cancel."""

from __future__ import annotations

import asyncio
import contextlib
import itertools
import time

import pytest

from service.workers import Ending, WorkerPool

pytestmark = pytest.mark.processes  # service workers / servers / subprocesses

R = "tests.service_runners:"


def _pool(runner: str, **kw) -> WorkerPool:
    opts = {"size": 1, "max_tasks": 50, "memory_mb": 1024} | kw
    return WorkerPool(runner=R + runner, **opts)


def _run(pool: WorkerPool, coro_fn):
    async def main():
        await pool.start()
        try:
            return await coro_fn()
        finally:
            await pool.close()

    return asyncio.run(main())


def test_a_task_runs_in_another_process():
    import os

    pool = _pool("echo")
    out = _run(pool, lambda: pool.run({"x": 1}, wall_s=60))
    assert out.ending is Ending.OK
    assert out.result["echo"] == {"x": 1}
    assert out.result["pid"] != os.getpid()


def test_overrun_kills_the_worker_and_says_why():
    pool = _pool("sleepy")

    async def go():
        t0 = time.monotonic()
        first = await pool.run({"seconds": 3600}, wall_s=1.0)
        elapsed = time.monotonic() - t0
        return first, elapsed, pool.stats()

    out, elapsed, stats = _run(pool, go)
    assert out.ending is Ending.TIMEOUT
    assert "wall-clock limit of 1 s exceeded" in out.reason
    assert elapsed < 10
    assert stats["killed"] == 1


def test_a_pool_recovers_after_a_kill():
    pool = _pool("sleepy")

    async def go():
        await pool.run({"seconds": 3600}, wall_s=0.5)
        return await pool.run({"seconds": 0}, wall_s=60)

    assert _run(pool, go).ending is Ending.OK


def test_a_crash_is_an_error_answer_with_the_signal():
    pool = _pool("segfault")
    out = _run(pool, lambda: pool.run({}, wall_s=60))
    assert out.ending is Ending.CRASHED
    assert out.result is None
    assert "SIGSEGV" in out.reason


def test_the_address_space_limit_stops_a_hog():
    pool = _pool("hog", memory_mb=400)
    out = _run(pool, lambda: pool.run({}, wall_s=60))
    assert out.ending is Ending.CRASHED
    assert out.result is None
    assert "address-space limit of 400 MiB" in out.reason


def test_errors_come_back_as_their_dict():
    pool = _pool("invalid")
    out = _run(pool, lambda: pool.run({}, wall_s=60))
    assert out.ending is Ending.ERROR
    assert out.error == {"type": "InvalidStart", "field": "start.y0",
                         "message": "must satisfy 0 < y0 < 1 (got 2)"}


def test_an_unexpected_exception_is_a_task_failure():
    pool = _pool("buggy")
    out = _run(pool, lambda: pool.run({}, wall_s=60))
    assert out.ending is Ending.ERROR
    assert out.error["type"] == "TaskFailed"
    assert "ZeroDivisionError" in out.error["message"]


def test_workers_are_recycled_after_n_tasks():
    pool = _pool("echo", max_tasks=2)

    async def go():
        pids = [(await pool.run({}, wall_s=60)).result["pid"] for _ in range(5)]
        return pids, pool.stats()

    pids, stats = _run(pool, go)
    assert pids[0] == pids[1] != pids[2] == pids[3] != pids[4]
    assert stats["recycled"] == 2


def test_a_worker_whose_memory_passes_the_limit_is_recycled_between_tasks():
    """A task that leaves the worker's RSS at ``recycle_mb`` or more is its last (and only
    such a task): every task is still answered, the next one by a fresh worker."""
    limit = 160
    pool = _pool("keeper", max_tasks=50, recycle_mb=limit)

    async def go():
        outcomes = [await pool.run({"mib": 40}, wall_s=60) for _ in range(8)]
        return outcomes, pool.stats()

    outcomes, stats = _run(pool, go)
    assert all(o.ending is Ending.OK for o in outcomes), outcomes
    replies = [o.result for o in outcomes]
    for before, after in itertools.pairwise(replies):
        recycled = before["rss_mib"] >= limit
        assert (after["pid"] != before["pid"]) is recycled, (before, after)
        assert after["kept_mib"] == (40 if recycled else before["kept_mib"] + 40)
    assert 1 <= stats["recycled"] <= 4, stats
    assert stats["crashed"] == stats["killed"] == 0, stats


def test_without_a_memory_limit_a_worker_keeps_serving():
    pool = _pool("keeper", max_tasks=50)

    async def go():
        return [(await pool.run({"mib": 10}, wall_s=60)).result for _ in range(4)]

    results = _run(pool, go)
    assert len({r["pid"] for r in results}) == 1
    assert [r["kept_mib"] for r in results] == [10, 20, 30, 40]


def test_cancelling_the_caller_kills_the_worker():
    pool = _pool("sleepy")

    async def go():
        task = asyncio.create_task(pool.run({"seconds": 3600}, wall_s=600))
        await asyncio.sleep(1.0)
        task.cancel()
        with contextlib.suppress(asyncio.CancelledError):
            await task
        after = await pool.run({"seconds": 0}, wall_s=60)
        return after, pool.stats()

    after, stats = _run(pool, go)
    assert after.ending is Ending.OK
    assert stats["killed"] == 1


def test_waiting_for_a_busy_pool_counts_against_the_wall_clock():
    pool = _pool("sleepy")

    async def go():
        busy = asyncio.create_task(pool.run({"seconds": 3600}, wall_s=1.5))
        await asyncio.sleep(0.1)
        waiting = await pool.run({"seconds": 0}, wall_s=0.5)
        await busy
        return waiting

    out = _run(pool, go)
    assert out.ending is Ending.TIMEOUT
    assert "no worker became free" in out.reason


def test_the_event_loop_keeps_running_while_a_task_runs():
    pool = _pool("sleepy")

    async def go():
        task = asyncio.create_task(pool.run({"seconds": 1.5}, wall_s=60))
        ticks = 0
        while not task.done():
            await asyncio.sleep(0.01)
            ticks += 1
        return ticks, task.result()

    ticks, out = _run(pool, go)
    assert out.ending is Ending.OK
    assert ticks > 50


def test_the_pool_never_holds_more_workers_than_its_size():
    pool = _pool("echo", size=2)

    async def go():
        # tasks arrive while the prewarmed workers are still starting
        await asyncio.gather(*(pool.run({"n": n}, wall_s=120) for n in range(4)))
        for _ in range(100):  # let the prewarms settle
            if pool._warming == 0:
                break
            await asyncio.sleep(0.1)
        await asyncio.sleep(0.5)
        return pool.stats()

    stats = _run(pool, go)
    assert stats["idle"] + stats["busy"] <= stats["size"] == 2, stats
