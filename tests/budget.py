"""How many examples a property test draws: all of them, or a tenth under ``make test-fast``.

``make test-fast`` sets ``PIPECHAIN_TEST_FAST=1``; the property tests still run, on fewer
random chains, and ``make test`` runs them in full.  A costly test (one whose tenth still
takes seconds) names its own fast count.
"""

from __future__ import annotations

import os

FAST = os.environ.get("PIPECHAIN_TEST_FAST") == "1"


def examples(full: int, fast: int | None = None) -> int:
    """``full``, or in a fast run ``fast`` when given, else a tenth of ``full`` (at least 10).

    >>> examples(1500) in (1500, 150)
    True
    >>> examples(30, fast=4) in (30, 4)
    True
    """
    if not FAST:
        return full
    return max(10, full // 10) if fast is None else fast
