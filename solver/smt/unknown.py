"""Why a solver said ``unknown``: one small vocabulary for Z3, cvc5 and the quorum.

Z3 reports a free-text ``reason_unknown()``; in particular an exhausted ``rlimit`` reads
``canceled``, like an interrupt, so the rlimit counter decides which it was.  cvc5 reports
an ``UnknownExplanation``.  Both map to :class:`Unknown`.
"""

from __future__ import annotations

from enum import Enum

__all__ = ["Unknown", "classify_z3"]


class Unknown(str, Enum):
    TIMEOUT = "timeout"            # the wall clock ran out
    RLIMIT = "rlimit"              # the deterministic resource limit ran out
    MEMOUT = "memout"
    INCOMPLETE = "incomplete"      # the solver's procedure gave up (e.g. nonlinear integers)
    UNSUPPORTED = "unsupported"    # the solver cannot read the query
    INTERRUPTED = "interrupted"
    DISAGREEMENT = "disagreement"  # quorum: one solver said sat, another unsat
    OTHER = "other"


def classify_z3(reason: str, *, rlimit_used: int | None = None, rlimit: int | None = None,
                seconds: float | None = None, timeout_ms: int | None = None) -> Unknown:
    """Z3's ``reason_unknown()`` as an :class:`Unknown`.

    ``canceled`` is an exhausted rlimit when the counter reached it, a timeout when the
    wall clock did (Z3 says either ``timeout`` or ``canceled`` then), else an interrupt.

    >>> classify_z3("timeout").value, classify_z3("canceled", rlimit_used=10, rlimit=10).value
    ('timeout', 'rlimit')
    >>> classify_z3("(incomplete (theory arithmetic))").value
    'incomplete'
    """
    text = reason.lower()
    if "timeout" in text:
        return Unknown.TIMEOUT
    if "resource" in text or (rlimit and rlimit_used is not None and rlimit_used >= rlimit):
        return Unknown.RLIMIT
    if "memory" in text or "memout" in text:
        return Unknown.MEMOUT
    if "incomplete" in text or "failed" in text or "gave up" in text:
        return Unknown.INCOMPLETE
    if "cancel" in text or "interrupt" in text:
        if seconds is not None and timeout_ms and seconds * 1000 >= 0.9 * timeout_ms:
            return Unknown.TIMEOUT
        return Unknown.INTERRUPTED
    return Unknown.OTHER
