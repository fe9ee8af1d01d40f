"""The claims catalogue in the tests: results computed when first read, and the claims whose
checks ``make test-fast`` leaves to ``make test``.

Nine claims read three scans of the exact atlas over whole slope ranges (the guaranteed
segments of k = 2 chains over every slope of ``[9/10, 1]`` and of ``[1, 2]``,
:func:`proofs_check.claims.exit_guarantees.odd_checks` and ``even_checks``; rational
heights at irrational slopes of 63 chains, :func:`proofs_check.toolkit.slope_sweeps.irr_checks`):
about 20 s of the catalogue's 28 s, each atlas built and then checked by
:mod:`certcheck.atlas`.  Their tests are marked ``slow``; ``make test`` runs them all.
``make test-fast`` still runs the other 39 claims through the same tests (the
verdicts pinned, the counterexamples replayed, the vocabulary's rules), and the same
atlas code on smaller slope ranges (``tests/integration/test_claims_atlas.py``: a range
scan over every slope of ``[1/4, 1]``, an opening scan, atlas cells against exact runs at
irrational slopes of the same 63 chains).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import pytest

from proofs_check.catalogue import run_claim
from proofs_check.claims.exit_guarantees import even_checks, odd_checks
from proofs_check.toolkit.slope_sweeps import irr_checks
from proofs_check.verdicts import ClaimResult

__all__ = ["COSTLY", "RESULTS", "Results", "claim_params"]

# the claims that call odd_checks, even_checks or irr_checks (module docstring)
COSTLY = frozenset({
    "lem:dichotomy", "sec:chains/remark", "thm:single_pass", "tab:chain_summary#row2",
    "tab:chain_summary#row3", "thm:irrational_chain", "cor:irrational_chain", "thm:eventual",
    "tab:chain_summary#row4",
})


SCANS = (odd_checks, even_checks, irr_checks)


def _scans_done() -> int:
    return sum(scan.cache_info().currsize for scan in SCANS)


class Results(dict[str, ClaimResult]):
    """Claim id -> its result, computed (:func:`run_claim`) when first read, so that a test
    of one claim computes that claim alone.  A claim outside ``COSTLY`` that computes one
    of the scans fails here (it belongs in ``COSTLY``)."""

    def __missing__(self, claim_id: str) -> ClaimResult:
        before = _scans_done()
        result = self[claim_id] = run_claim(claim_id)
        assert claim_id in COSTLY or _scans_done() == before, (
            f"{claim_id} computes a whole-range atlas scan: add it to tests/catalogue.py COSTLY")
        return result


# One for the process: the catalogue's test modules are one pytest-xdist scope
# (tests/conftest.py), and each claim is computed once for all of them, not once per module
# (many checks keep no cache of their own: a second run_claim redoes their work).
RESULTS = Results()


def claim_params(ids: Iterable[str]) -> list[Any]:
    """``ids`` as pytest parameters, the costly claims marked ``slow``."""
    return [pytest.param(i, marks=pytest.mark.slow) if i in COSTLY else i for i in ids]
