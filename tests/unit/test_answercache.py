"""The fast path's answer cache (service.answercache) against a plain reference model.

The reference is a list of ``(body, answer)`` pairs, least recently used first, with the
bounds applied by recounting everything after each step; random gets and puts over a
small alphabet of bodies (so that hits, misses, evictions and oversized entries all
happen) must give the same answers, the same entries in the same order, and never more
than the bounds.
"""

from __future__ import annotations

import random

import pytest

from service.answercache import AnswerCache
from tests.budget import examples


class Reference:
    def __init__(self, entries: int, max_bytes: int, second_offer: bool = False) -> None:
        self.entries, self.max_bytes = entries, max_bytes
        self.items: list[tuple[bytes, bytes]] = []
        self.offered: list[bytes] | None = [] if second_offer else None

    def get(self, body: bytes) -> bytes | None:
        for k, (b, a) in enumerate(self.items):
            if b == body:
                self.items.append(self.items.pop(k))
                return a
        return None

    def put(self, body: bytes, answer: bytes) -> None:
        size = len(body) + len(answer)
        if size > self.max_bytes // 16 or any(b == body for b, _ in self.items):
            return
        if self.offered is not None:  # (the bodies of the test have distinct hashes)
            if body not in self.offered:
                if len(self.offered) >= 4 * self.entries:
                    self.offered = []
                self.offered.append(body)
                return
            self.offered.remove(body)
        while self.items and (len(self.items) >= self.entries or
                              sum(len(b) + len(a) for b, a in self.items) + size
                              > self.max_bytes):
            self.items.pop(0)
        self.items.append((body, answer))


@pytest.mark.parametrize("second_offer", [False, True])
def test_the_cache_agrees_with_the_reference_and_keeps_its_bounds(second_offer):
    rng = random.Random(11)
    for _ in range(examples(300)):
        entries, max_bytes = rng.randint(1, 8), rng.choice([64, 256, 1024, 4096])
        cache = AnswerCache(entries=entries, max_bytes=max_bytes, second_offer=second_offer)
        ref = Reference(entries, max_bytes, second_offer)
        bodies = [bytes([65 + j]) * rng.randint(1, 40) for j in range(12)]
        assert len({hash(b) for b in bodies}) == len(bodies)
        for _ in range(60):
            body = rng.choice(bodies)
            if rng.random() < 0.5:
                assert cache.get(body) == ref.get(body)
            else:
                answer = b"x" * rng.randint(0, 300) + body  # a function of the body
                cache.put(body, answer)
                ref.put(body, answer)
            stats = cache.stats()
            assert list(cache._answers.items()) == ref.items
            assert len(cache._offered or ()) <= 4 * entries
            assert stats["entries"] <= entries
            assert stats["bytes"] <= max_bytes
            assert stats["bytes"] == sum(len(b) + len(a) for b, a in ref.items)


def test_the_counts_say_what_happened():
    cache = AnswerCache(entries=2, max_bytes=1 << 10)
    assert cache.get(b"a") is None
    cache.put(b"a", b"1")
    cache.put(b"b", b"2")
    assert cache.get(b"a") == b"1"  # now b is the least recently used
    cache.put(b"c", b"3")
    assert cache.get(b"b") is None
    assert cache.get(b"c") == b"3"
    cache.put(b"d", b"x" * 100)  # over a sixteenth of 1 KiB: not stored
    assert cache.get(b"d") is None
    assert cache.stats() == {"entries": 2, "bytes": 4, "hits": 2, "misses": 3, "stored": 3,
                             "evicted": 1}


def test_a_body_is_stored_when_it_is_offered_again():
    cache = AnswerCache(entries=4, max_bytes=1 << 10, second_offer=True)
    cache.put(b"a", b"1")
    assert cache.get(b"a") is None  # noted, not stored
    cache.put(b"a", b"1")
    assert cache.get(b"a") == b"1"
    for j in range(20):  # bodies that never repeat: nothing stored, nothing evicted
        cache.put(bytes([66 + j]), b"2")
    assert cache.stats() == {"entries": 1, "bytes": 2, "hits": 1, "misses": 1, "stored": 1,
                             "evicted": 0, "first_offers": 21}
    assert len(cache._offered) <= 16
