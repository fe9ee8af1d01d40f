"""The run's events since the start (or the last trim), looked up as starts of periods.

Finding periods.  A period of ``p`` events ends with the event it starts after, so the
earlier events that may start one are looked up by the last event's discrete part (up
to the segment's parity) *and* record: a jump's record is rare, so a pattern of many
events between two jumps is found as soon as it has repeated twice.
"""

from __future__ import annotations

from typing import Any

from solver.engine.accelerate.step import State, _split

_WINDOW = 4096                  # the longest pattern (in crossings) looked for
_CANDIDATES = 6                 # earlier occurrences of a discrete part tried as periods


class _History:
    """The events since the start (or the last trim): per event its end state, record,
    legs, bounces, crossings, visited segments and event coordinates."""

    def __init__(self) -> None:
        self.clear()

    def clear(self) -> None:
        self.states: list[State] = []
        self.discs: list[tuple[Any, ...]] = []      # the states split once (_split)
        self.xs: list[Any] = []
        self.records: list[Any] = []
        self.ops: list[list[Any]] = []
        self.bounces: list[int] = []
        self.crossings: list[int] = []
        self.extents: list[tuple[int, int]] = []
        self.vals: list[list[Any]] = []
        self.seen: dict[tuple[object, ...], list[int]] = {}
        self._last: tuple[int, tuple[object, ...]] = (-1, ())   # (events, the last's key)

    def add(self, st: State, record: Any, ops: list[Any], bounces: int, crossings: int,
            extent: tuple[int, int], vals: list[Any]) -> None:
        self.states.append(st)
        disc, x = _split(st)
        self.discs.append(disc)
        self.xs.append(x)
        self.records.append(record)
        self.ops.append(ops)
        self.bounces.append(bounces)
        self.crossings.append(crossings)
        self.extents.append(extent)
        self.vals.append(vals)

    def _key(self) -> tuple[object, ...]:
        # a period ends with the event it starts after: the same discrete part (up to the
        # segment's parity) and the same record, so earlier events are looked up by both
        # (a rare record, such as a jump's, finds periods of many events)
        n = len(self.states)
        if self._last[0] != n:
            disc = self.discs[-1]
            self._last = (n, (disc[0] % 2, *disc[1:], self.records[-1]))
        return self._last[1]

    def candidates(self) -> list[int]:
        return self.seen.get(self._key(), [])

    def remember(self) -> None:
        """Register the last event as a candidate start of later periods; trim."""
        n = len(self.states) - 1
        earlier = self.seen.setdefault(self._key(), [])
        earlier.append(n)
        if len(earlier) > _CANDIDATES:
            del earlier[0]
        if n >= 4 * _WINDOW:
            keep = 2 * _WINDOW + 2
            for name in ("states", "discs", "xs", "records", "ops", "bounces", "crossings",
                         "extents", "vals"):
                setattr(self, name, getattr(self, name)[-keep:])
            drop = n + 1 - len(self.states)
            self.seen = {d: [j - drop for j in js if j - drop >= 0]
                         for d, js in self.seen.items()}
