"""Results as data: a verdict, its evidence, a repair, and the timing of one claim."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Any

__all__ = ["Check", "ClaimResult", "Reading", "Repair", "Verdict"]


class Verdict(str, Enum):
    PROVED = "proved"
    REFUTED = "refuted"
    UNKNOWN = "unknown"


@dataclass(frozen=True)
class Check:
    """One computed verdict. ``counterexample`` is concrete data; ``evidence`` holds the rest
    (the Z3 query and statistics for a proof, what was searched for a search)."""

    verdict: Verdict
    method: str
    reason: str
    counterexample: dict[str, Any] | None = None
    evidence: dict[str, Any] = field(default_factory=dict)

    def as_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"verdict": self.verdict.value, "method": self.method,
                               "reason": self.reason, "evidence": self.evidence}
        if self.counterexample is not None:
            out["counterexample"] = self.counterexample
        return out


@dataclass(frozen=True)
class Reading:
    """Another reading of a self-contradictory claim, checked too."""

    reading: str
    check: Check


@dataclass(frozen=True)
class Repair:
    """The strongest true version found of a refuted or vague claim, with its own verdict."""

    statement: str
    check: Check


@dataclass(frozen=True)
class ClaimResult:
    id: str
    kind: str
    title: str
    statement: str
    formalization: str
    check: Check
    repair: Repair | None = None
    readings: tuple[Reading, ...] = ()
    seconds: float = 0.0

    @property
    def verdict(self) -> Verdict:
        return self.check.verdict

    def as_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "id": self.id, "kind": self.kind, "title": self.title,
            "statement": self.statement, "formalization": self.formalization,
            "method": self.check.method, "verdict": self.check.verdict.value,
            "reason": self.check.reason, "counterexample": self.check.counterexample,
            "evidence": self.check.evidence,
            "readings": [{"reading": r.reading, **r.check.as_json()} for r in self.readings],
            "repair": ({"statement": self.repair.statement, **self.repair.check.as_json()}
                       if self.repair else None),
            "seconds": round(self.seconds, 3),
        }
        return out
