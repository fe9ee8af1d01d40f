"""A jumped certificate against the plain one of the same answer (the tests of ``/3``).

The plain (``/2``) certificate walks every step; the jumped one (``/3``) says the same
with jumps.  They must be accepted alike, state the same cover, and their steps, jumps
expanded, must be the same list.

The expansion here is the test's own (:func:`expanded_steps`, :func:`steps_length`): each
rule expanded once and a repetition as a list multiplied, not :func:`certcheck.steps.expand`'s
generator, which walks a step through one generator per level of nesting (a million-step
climb took seconds).  It is only read on certificates the checker also reads, and
``tests/unit/test_certificate_pairs.py`` holds it to :func:`certcheck.steps.steps_of`.
"""

from __future__ import annotations

from typing import Any

import certcheck

__all__ = ["assert_alike", "expanded_steps", "steps_length"]


def _expand(items: list[Any], rules: list[Any], memo: dict[int, list[str]]) -> list[str]:
    out: list[str] = []
    for item in items:
        if isinstance(item, str):
            out.append(item)
        elif isinstance(item, int):
            if item not in memo:
                memo[item] = _expand(rules[item], rules, memo)
            out += memo[item]
        elif isinstance(item, list):            # [items, m]: the items m times over
            out += _expand(item[0], rules, memo) * item[1]
        else:                                   # a jump: its items "times" times over
            out += _expand(item["repeat"], rules, memo) * item["times"]
    return out


def _length(items: list[Any], rules: list[Any], memo: dict[int, int]) -> int:
    n = 0
    for item in items:
        if isinstance(item, str):
            n += 1
        elif isinstance(item, int):
            if item not in memo:
                memo[item] = _length(rules[item], rules, memo)
            n += memo[item]
        elif isinstance(item, list):
            n += _length(item[0], rules, memo) * item[1]
        else:
            n += _length(item["repeat"], rules, memo) * item["times"]
    return n


def expanded_steps(entry: dict[str, Any]) -> list[str]:
    """An entry's steps, runs, rules and jumps expanded."""
    steps = entry["steps"]
    return list(steps) if isinstance(steps, list) else _expand(steps["items"], steps["rules"], {})


def steps_length(steps: dict[str, Any]) -> int:
    """How many steps a compressed list's items expand to, runs, rules and jumps counted."""
    return _length(steps["items"], steps["rules"], {})


def assert_alike(jumped: dict[str, Any], plain: dict[str, Any]) -> None:
    """Both accepted, with the same pieces and points and the same steps."""
    r3, r2 = certcheck.check(jumped), certcheck.check(plain)
    assert r3.accepted == r2.accepted, (jumped["spec"], r3.reason, r2.reason)
    assert r3.accepted, (jumped["spec"], r3.reason)
    c3, c2 = jumped["certificate"]["cover"], plain["certificate"]["cover"]
    assert len(c3) == len(c2)
    for e3, e2 in zip(c3, c2):
        assert {k: v for k, v in e3.items() if k != "steps"} == \
            {k: v for k, v in e2.items() if k != "steps"}
        assert expanded_steps(e3) == expanded_steps(e2)   # a jump stands for its steps
