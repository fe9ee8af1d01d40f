"""Claim slugs: each claim of the proofs_check catalogue under a name usable in a URL path.

A claim id such as ``sec:terminology/remark`` or ``tab:chain_summary#row1`` holds ``/`` and
``#``, which a path segment cannot carry; its slug is the id in lower case with every run of
other characters than ``a-z`` and ``0-9`` turned into one ``-``.

>>> slug("sec:terminology/remark"), slug("tab:robot_cases_final#case1")
('sec-terminology-remark', 'tab-robot-cases-final-case1')
"""

from __future__ import annotations

import re
from collections.abc import Iterable

__all__ = ["resolve", "slug"]

EXAMPLE_SLUGS = ["thm-classification", "sec-terminology-remark"]


def slug(claim_id: str) -> str:
    """The path-safe name of a claim id."""
    return re.sub(r"[^a-z0-9]+", "-", claim_id.lower()).strip("-")


def resolve(name: str, ids: Iterable[str]) -> str | None:
    """The claim id that ``name`` (a slug, or the id itself) names, or None."""
    for claim_id in ids:
        if name in (claim_id, slug(claim_id)):
            return claim_id
    return None
