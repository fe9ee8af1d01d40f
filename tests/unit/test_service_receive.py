"""``service.bodylimit.receive_within``: the body's clock, set only when the body is late."""

from __future__ import annotations

import asyncio

import pytest

from service.bodylimit import receive_within

MESSAGE = {"type": "http.request", "body": b"{}", "more_body": False}


def test_a_message_that_is_there_is_returned_without_a_timer():
    async def ready():
        return MESSAGE

    async def main():
        loop = asyncio.get_running_loop()
        before = len(loop._scheduled)  # type: ignore[attr-defined]
        got = await receive_within(ready, 5)
        return got, len(loop._scheduled) - before  # type: ignore[attr-defined]

    assert asyncio.run(main()) == (MESSAGE, 0)


def test_a_late_message_is_awaited_under_the_clock():
    async def main():
        event = asyncio.Event()

        async def late():
            await event.wait()
            await asyncio.sleep(0)
            return MESSAGE

        asyncio.get_running_loop().call_later(0.01, event.set)
        return await receive_within(late, 5)

    assert asyncio.run(main()) == MESSAGE


def _never(cancelled: list[bool]):
    """A receive whose message never comes; its cancellation is noted in ``cancelled``."""
    async def never():
        try:
            await asyncio.sleep(3600)
        except asyncio.CancelledError:
            cancelled.append(True)
            raise
        return MESSAGE  # pragma: no cover

    return never


def test_a_message_that_never_comes_times_out_and_the_receive_is_cancelled():
    cancelled: list[bool] = []
    never = _never(cancelled)

    async def main():
        with pytest.raises(TimeoutError):
            await receive_within(never, 0.02)

    asyncio.run(main())
    assert cancelled == [True]


def test_cancelling_the_caller_cancels_the_receive():
    cancelled: list[bool] = []
    never = _never(cancelled)

    async def main():
        task = asyncio.ensure_future(receive_within(never, 60))
        await asyncio.sleep(0.01)
        task.cancel()
        with pytest.raises(asyncio.CancelledError):
            await task

    asyncio.run(main())
    assert cancelled == [True]
