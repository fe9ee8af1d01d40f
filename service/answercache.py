"""The answers of recent quick decides, by their request bodies: bounded in entries and bytes.

The fast path (:mod:`service.fastpath`) answers a quick ``POST /v1/decide`` with no query
string from its body alone: the answer is the exact decision of the spec that the body
holds, capped by the server's settings, which are fixed for the process's life.  So two
requests with the same body bytes (and a JSON content type, checked each time) have the
same answer bytes, and the second may be given the first's: the key is the body itself,
which is finer than the canonical request (a spec written twice with other spacing is
decided twice), so a hit is never a different spec's answer.

Only what the fast path itself answered is stored (a body that it handed on to the stack
is not: a fault, a costly number, a decision past its clock); so a hit is the answer that
the fast path would give again, byte for byte (``tests/unit/test_answercache.py`` and the
side-by-side test of ``tests/integration/test_service_fastpath.py``).

Bounded: at most ``entries`` answers and ``max_bytes`` bytes of keys and answers together;
an entry of more than a sixteenth of ``max_bytes`` is not stored; the least recently used
go first.  ``/healthz`` shows the counts (``inline.answer_cache``).

Admitted on the second offer (``second_offer``, the service's choice): the first answer
to a body only notes the body's hash (at most ``4 * entries`` hashes, forgotten all at
once when full), and the answer is stored when the same body is answered again.  So a
stream of bodies that never repeat stores nothing and evicts nothing: storing and
evicting each one cost a new decision about 20-30 us of CPU on the loaded 2-core
machine (the churn of 4,096 entries of a few hundred bytes), where a repeated body pays
one decision more.  A hash shared by two bodies only admits the second one earlier.
"""

from __future__ import annotations

__all__ = ["AnswerCache"]


class AnswerCache:
    """Body bytes to answer bytes, least recently used first out (module docstring)."""

    def __init__(self, *, entries: int, max_bytes: int, second_offer: bool = False) -> None:
        self.entries = entries
        self.max_bytes = max_bytes
        self._entry_max = max_bytes // 16
        self._answers: dict[bytes, bytes] = {}
        self._offered: set[int] | None = set() if second_offer else None
        self.bytes = 0
        self.counts = {"hits": 0, "misses": 0, "stored": 0, "evicted": 0}
        if second_offer:
            self.counts["first_offers"] = 0

    def get(self, body: bytes) -> bytes | None:
        """The answer stored for ``body`` (now the most recently used), or None."""
        answer = self._answers.pop(body, None)
        if answer is None:
            self.counts["misses"] += 1
            return None
        self._answers[body] = answer  # to the end: the most recently used
        self.counts["hits"] += 1
        return answer

    def put(self, body: bytes, answer: bytes) -> None:
        """Store ``answer`` for ``body``, first dropping the least recently used entries
        that the bounds require; an entry over a sixteenth of the bytes is not stored, nor
        (``second_offer``) a body offered for the first time."""
        size = len(body) + len(answer)
        if size > self._entry_max or body in self._answers:
            return
        offered = self._offered
        if offered is not None:
            key = hash(body)
            if key not in offered:  # the first offer: noted, not stored
                if len(offered) >= 4 * self.entries:
                    offered.clear()
                offered.add(key)
                self.counts["first_offers"] += 1
                return
            offered.discard(key)
        answers = self._answers
        while answers and (len(answers) >= self.entries or self.bytes + size > self.max_bytes):
            oldest = next(iter(answers))
            self.bytes -= len(oldest) + len(answers.pop(oldest))
            self.counts["evicted"] += 1
        answers[body] = answer
        self.bytes += size
        self.counts["stored"] += 1

    def stats(self) -> dict[str, int]:
        """The counts, with the entries and bytes held now (``/healthz``)."""
        return {"entries": len(self._answers), "bytes": self.bytes, **self.counts}
