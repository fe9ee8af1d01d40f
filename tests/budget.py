"""How many examples a property test draws: all of them, or a tenth under ``make test-fast``.

``make test-fast`` sets ``PIPECHAIN_TEST_FAST=1``; the property tests still run, on fewer
random chains, and ``make test`` runs them in full.
"""

from __future__ import annotations

import os

FAST = os.environ.get("PIPECHAIN_TEST_FAST") == "1"


def examples(full: int) -> int:
    """``full``, or a tenth of it (at least 10) in a fast run.

    >>> examples(1500) in (1500, 150)
    True
    """
    return max(10, full // 10) if FAST else full
