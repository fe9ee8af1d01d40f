"""Where each claim's check is registered: ``@checks("tab:robot_cases_final#case1")``.

A check function takes no arguments and returns a :class:`Found`: the main check, and
optionally a repair and the checks of other readings.  Verdicts are computed when the
function runs; nothing here stores one.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from proofs_check.verdicts import Check, Reading, Repair

__all__ = ["CHECKERS", "Found", "checks"]


@dataclass(frozen=True)
class Found:
    check: Check
    repair: Repair | None = None
    readings: tuple[Reading, ...] = ()


CHECKERS: dict[str, Callable[[], Found]] = {}


def checks(claim_id: str) -> Callable[[Callable[[], Found]], Callable[[], Found]]:
    def register(fn: Callable[[], Found]) -> Callable[[], Found]:
        if claim_id in CHECKERS:
            raise ValueError(f"two checks for {claim_id}")
        CHECKERS[claim_id] = fn
        return fn
    return register
