"""The one verdict vocabulary of pipechain (STYLE.md, "Results are data").

A result that decides a statement says how far it was shown, with one of four words.  The
Z3 queries (:mod:`solver.smt`), the paper's claims (:mod:`proofs_check`), the CLI and the
service all use this :class:`Verdict`, and the OpenAPI schema lists its values.

``proved``
    the statement holds in every case it speaks of, by a certificate or a universal
    argument that the code checks (Z3 ``unsat`` over symbolic quantities, a complete path
    exploration, exact algebra over every case).  A proof that is complete only within a
    stated bound (a slope range unrolled to ``n`` steps) says so in its scope.
``refuted``
    a concrete counterexample, replayed by the exact engine, breaks it.  The orbit search
    decides "no trapped orbit of period <= P": a replayed orbit refutes it.
``checked``
    no counterexample in a finite class, the class named as data so that anyone can rerun
    it.  Never reported as ``proved``.
``unknown``
    not settled, with its reason as data (a timeout, an rlimit, a bound too small, a
    crossing budget run out, ...).

>>> Verdict("proved").holds, Verdict.CHECKED.holds, Verdict.REFUTED.holds
(True, True, False)
"""

from __future__ import annotations

from enum import Enum

__all__ = ["Verdict"]


class Verdict(str, Enum):
    """How far a statement was shown: proved (every case it speaks of), refuted (a replayed
    counterexample), checked (no counterexample in a finite class named as data), or
    unknown (with its reason)."""

    PROVED = "proved"
    REFUTED = "refuted"
    CHECKED = "checked"
    UNKNOWN = "unknown"

    @property
    def holds(self) -> bool:
        """No counterexample is known: proved for every case, or checked on a class."""
        return self in (Verdict.PROVED, Verdict.CHECKED)
