"""A certificate's steps, plain or compressed, read one at a time.

Plain steps are a list of strings.  Compressed steps (format ``/2``) are
``{"length": n, "items": [...], "rules": [[...], ...]}``; an item is a step (a string),
``[items, m]`` (the items ``m >= 1`` times over) or an integer ``i`` (rule ``i``'s items).
Rule ``i`` may name only rules ``< i``, and no list of items is empty, so the expansion
is finite; :func:`expand` is its whole definition.  It is a generator: it holds one
iterator per level of nesting (at most ``MAX_DEPTH``), never the expanded list, and it
stops with :class:`Reject` as soon as it has gone past the ``n`` steps claimed, or when
the expansion ends short of them.  The replay then reads these steps exactly as a plain
list's.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from certcheck.replay import Reject

__all__ = ["MAX_DEPTH", "MAX_STEPS", "expand", "steps_of"]

MAX_DEPTH = 200
"""Levels of nesting (runs and rule references) a compressed step list may use."""

MAX_STEPS = 10_000_000
"""Steps a compressed list may claim (the replay reads every one)."""


_JUMP_KEYS = ({"repeat", "times"}, {"repeat", "times", "by"}, {"repeat", "times", "shift"})


def expand(items: Any, rules: list[Any], below: int, depth: int = 0, *, jumps: bool = False
           ) -> Iterator[str]:
    """The steps of ``items``, whose rule references must be ``< below``; with ``jumps``,
    a jump ``{"repeat": items, "times": m}`` or ``{"repeat": items, "times": m, "shift":
    p}`` (format ``/3``, :mod:`certcheck.jumps`) as the items ``m`` times over: the steps
    it stands for, walked."""
    if depth > MAX_DEPTH:
        raise Reject(f"steps nested deeper than {MAX_DEPTH}")
    if not isinstance(items, list) or not items:
        raise Reject("a list of steps must be a non-empty list")
    for item in items:
        if isinstance(item, str):
            yield item
        elif type(item) is int:
            if not 0 <= item < below:
                raise Reject(f"rule {item} is not an earlier rule (below {below})")
            yield from expand(rules[item], rules, item, depth + 1, jumps=jumps)
        elif isinstance(item, list) and len(item) == 2 and type(item[1]) is int and item[1] >= 1:
            for _ in range(item[1]):
                yield from expand(item[0], rules, below, depth + 1, jumps=jumps)
        elif jumps and isinstance(item, dict) and set(item) in _JUMP_KEYS and \
                type(item["times"]) is int and item["times"] >= 1:
            for _ in range(item["times"]):
                yield from expand(item["repeat"], rules, below, depth + 1, jumps=True)
        else:
            raise Reject(f"bad step item {item!r:.60}")


def steps_of(steps: Any, *, compressed: bool, jumps: bool = False) -> Iterator[str]:
    """The steps of an entry, one at a time: a plain list, or (when ``compressed`` is
    allowed) the expansion of a compressed one, exactly as long as it claims (with
    ``jumps``, a ``/3`` list's jumps walked: the steps a ``/2`` list would list)."""
    if isinstance(steps, list):
        yield from steps
        return
    if not compressed or not isinstance(steps, dict):
        raise Reject("steps must be a list" + ("" if compressed else " (format /1)"))
    length, rules = steps["length"], steps["rules"]
    if type(length) is not int or not 1 <= length <= MAX_STEPS or not isinstance(rules, list):
        raise Reject(f"compressed steps: length must be 1..{MAX_STEPS}, rules a list")
    count = 0
    for step in expand(steps["items"], rules, len(rules), jumps=jumps):
        count += 1
        if count > length:
            raise Reject(f"compressed steps expand past their length {length}")
        yield step
    if count != length:
        raise Reject(f"compressed steps expand to {count}, not their length {length}")
