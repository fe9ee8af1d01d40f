"""What a claim's check returns: :class:`Found`, the main check, a repair and the readings.

The checks themselves are listed by :mod:`proofs_check.claims` (``CHECKS`` in each section
module); verdicts are computed when a check runs, nothing here stores one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from proofs_check.verdicts import Check, Reading, Repair

__all__ = ["Found"]


@dataclass(frozen=True)
class Found:
    check: Check
    repair: Repair | None = None
    readings: tuple[Reading, ...] = ()
    # End Block implications decided on the way (the tests re-check the proved ones)
    implications: tuple[Any, ...] = ()
