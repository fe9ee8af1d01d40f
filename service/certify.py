"""``POST /v1/certify``: the independent checker (certcheck) on one answer.

The body is an answer with its spec and ``certificate`` (docs/certificates.md); the reply
is ``{"accepted": bool, "reason": str}``.  The body limit of the app bounds the work: the
checker's time is linear in the certificate's steps.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Body
from pydantic import BaseModel

import certcheck
from service.errors import ERROR_RESPONSES

__all__ = ["router"]

router = APIRouter()


class CertifyResult(BaseModel):
    accepted: bool
    reason: str


@router.post("/v1/certify", tags=["queries"], summary="Check an answer's certificate",
             response_model=CertifyResult, responses={**ERROR_RESPONSES})
def certify(answer: dict[str, Any] = Body(..., description="an answer with spec and "  # noqa: B008
                                                           "certificate")) -> CertifyResult:
    """Re-derive every piece of the answer with the small checker; never the engine."""
    result = certcheck.check(answer)
    return CertifyResult(accepted=result.accepted, reason=result.reason)
