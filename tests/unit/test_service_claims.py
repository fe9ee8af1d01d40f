"""Claim slugs: every claim of the catalogue has one, usable in a URL path, and unique."""

from __future__ import annotations

import re

from proofs_check.api import list_claims
from service.claims import EXAMPLE_SLUGS, resolve, slug
from service.models import JOB_KINDS  # noqa: F401  (the service package imports cleanly)


def test_every_claim_has_a_unique_path_safe_slug():
    ids = [c["id"] for c in list_claims()]
    slugs = [slug(i) for i in ids]
    assert len(set(slugs)) == len(ids)
    assert all(re.fullmatch(r"[a-z0-9]+(?:-[a-z0-9]+)*", s) for s in slugs)
    assert slug("sec:terminology/remark") == "sec-terminology-remark"


def test_a_slug_or_the_id_resolves_and_the_schema_examples_exist():
    ids = [c["id"] for c in list_claims()]
    assert resolve("sec-terminology-remark", ids) == "sec:terminology/remark"
    assert resolve("sec:terminology/remark", ids) == "sec:terminology/remark"
    assert resolve("no-such-claim", ids) is None
    assert all(resolve(s, ids) is not None for s in EXAMPLE_SLUGS)
