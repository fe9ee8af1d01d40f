"""The catalogue for other layers (the service, the sweeps): listing, cached results, targets.

Results are computed on first request and cached in the process; ``refresh=True``
recomputes.  Nothing here stores a verdict that was not computed by a check.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from proofs_check.catalogue import ids, missing, run_claim
from proofs_check.statements import BY_ID

__all__ = ["get_claim", "list_claims", "search_target"]

_cache: dict[str, dict[str, Any]] = {}
_lock = threading.Lock()


def list_claims() -> list[dict[str, Any]]:
    """Every statement with its cached verdict, or ``"pending"`` if not computed yet."""
    lacking = set(missing())
    out = []
    for claim_id in ids():
        st = BY_ID[claim_id]
        cached = _cache.get(claim_id)
        out.append({"id": claim_id, "kind": st.kind, "title": st.title,
                    "verdict": (cached or {}).get("verdict",
                                                  "no-check" if claim_id in lacking
                                                  else "pending")})
    return out


def get_claim(claim_id: str, *, refresh: bool = False) -> dict[str, Any]:
    """The full result of one claim (computed now if not cached). KeyError if unknown."""
    if claim_id not in BY_ID:
        raise KeyError(claim_id)
    with _lock:
        if refresh or claim_id not in _cache:
            _cache[claim_id] = run_claim(claim_id).as_json()
        return _cache[claim_id]


def search_target(claim_id: str) -> Callable[[Any, Any, str], dict[str, Any] | None]:
    """A sweep target: does (chain, slope, heading) break the claim's main check's premise?

    Supported for claims whose counterexamples are single trajectories; the predicate
    runs the claim's own formalization through the exact partition.  KeyError otherwise.
    """
    from proofs_check import targets

    return targets.TARGETS[claim_id]
