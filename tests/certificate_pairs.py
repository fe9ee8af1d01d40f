"""A jumped certificate against the plain one of the same answer (the tests of ``/3``).

The plain (``/2``) certificate walks every step; the jumped one (``/3``) says the same
with jumps.  They must be accepted alike, state the same cover, and their steps, jumps
expanded, must be the same list.
"""

from __future__ import annotations

from typing import Any

import certcheck
from certcheck.steps import steps_of

__all__ = ["assert_alike", "expanded_steps"]


def expanded_steps(entry: dict[str, Any]) -> list[str]:
    """An entry's steps, runs, rules and jumps expanded."""
    return list(steps_of(entry["steps"], compressed=True, jumps=True))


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
