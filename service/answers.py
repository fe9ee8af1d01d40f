"""Response bodies, for the schema only: the same JSON as the ``pipechain`` CLI prints.

Every answer's JSON is built in one place, :mod:`solver.answer` (:func:`answer_json`,
``decision_json``, ``partition_json``, ``proof_json``, ``error_json``), which the CLI and
the workers call; it lives in the solver so that the CLI need not import the service.
This module only *describes* that JSON for the OpenAPI document (the HTTP envelope); it
builds nothing, and the routes return the solver's JSON as it is.  The schemathesis test
checks that the two agree.  Extra keys are allowed so that a new field in an answer is
not a breaking change.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from service.errors import ErrorBody
from service.models import JobKind
from solver.verdicts import Verdict

__all__ = [
    "BatchAnswer",
    "ClaimList",
    "ClaimOut",
    "DecisionAnswer",
    "Health",
    "IntervalOut",
    "Job",
    "PartitionAnswer",
    "PartitionPoint",
    "ProofAnswer",
]

_OPEN = ConfigDict(extra="allow")

OutcomeName = Literal["exit", "returned", "corner", "trapped", "undecided"]
# (segment, direction); a list, not a tuple: OpenAPI 3.1 tools read prefixItems unevenly
Leg = Annotated[list[int | Literal["forward", "backward"]], Field(min_length=2, max_length=2)]


class DecisionAnswer(BaseModel):
    """The fate of one start, exactly (SPEC.md, "Outcomes of a trajectory")."""

    model_config = ConfigDict(extra="allow", json_schema_extra={"examples": [
        {"outcome": "exit", "bounces": 6, "at": ["9/2", "0"], "at_float": [4.5, 0.0],
         "crossings": 0, "itinerary": [[1, "forward"], [1, "backward"]]}]})

    outcome: OutcomeName
    bounces: int = Field(description="wall reflections before the final event")
    at: list[str] | None = Field(description="exact point of the final event [x, y]")
    at_float: list[float] | None
    crossings: int = Field(description="junction crossings")
    itinerary: list[Leg] | None = Field(description="(segment, direction) legs, 1-based "
                                        "segments; null when long, see itinerary_runs")
    itinerary_length: int | None = Field(default=None, description="legs in the itinerary "
                                         "(only when it is long)")
    itinerary_runs: list[list[Any]] | None = Field(
        default=None, description="the long itinerary as [[items...], repetitions, shift] "
        "runs, an item a [segment, direction] leg, a nested run or a reference "
        '{"rule": i, "shift": s} to itinerary_rules; repetition j adds j * shift to the '
        "segments (docs/model.md, \"A long itinerary\")")
    itinerary_rules: list[list[Any]] | None = Field(
        default=None, description="shared blocks of a long itinerary, when they make it "
        'smaller: rule i is a list of items as in itinerary_runs; {"rule": i, "shift": s} '
        "stands for rule i's legs with s added to every segment; a rule refers only to "
        "rules before it")
    period: int | None = Field(default=None, description="bounces in one period (trapped)")
    budget: dict[str, int] | None = Field(default=None, description="the budget that ran out "
                                          "(undecided)")
    trace: list[list[str]] | None = Field(default=None, description="bounce points, with trace")


class BatchAnswer(BaseModel):
    """One entry per spec, in order: a decision, or ``{"error": ...}`` in its place."""

    model_config = _OPEN

    results: list[DecisionAnswer | ErrorBody]


class IntervalOut(BaseModel):
    """An open interval of heights with one outcome."""

    model_config = ConfigDict(extra="allow", populate_by_name=True)

    from_: str = Field(alias="from")
    to: str
    outcome: OutcomeName
    from_float: float
    to_float: float
    bounces: list[int] = Field(description="[least, most] bounces over the interval")
    itinerary: list[Leg] | None = Field(description="the legs from one height of it; null "
                                        "when long, see itinerary_runs")
    itinerary_length: int | None = Field(default=None, description="legs in that itinerary "
                                         "(only when it is long)")
    itinerary_runs: list[list[Any]] | None = Field(default=None, description="as in a decision")
    itinerary_rules: list[list[Any]] | None = Field(default=None, description="as in a decision")
    itineraries: int


class PartitionPoint(DecisionAnswer):
    """A single height between intervals, with its decision."""

    y0: str
    y0_float: float


class PartitionAnswer(BaseModel):
    """The exact partition of ``(0, 1)`` into intervals of one outcome and points between."""

    model_config = _OPEN

    intervals: list[IntervalOut]
    points: list[PartitionPoint]
    measure: dict[str, str] = Field(description="exact total length of each outcome")
    measure_float: dict[str, float]
    pieces: int
    budget: dict[str, int] | None = None


class ProofAnswer(BaseModel):
    """A verdict with its evidence; ``unknown`` always carries the reason.

    ``/v1/prove`` decides its quantified statement; ``/v1/orbits`` decides "no trapped
    orbit of period <= P": ``proved`` (a complete search found none) or ``refuted`` (the
    replayed orbit under ``orbit``).  ``scope`` states the cases the verdict covers (over a
    slope range: complete only within the unrolling bound).
    """

    model_config = ConfigDict(extra="allow", json_schema_extra={"examples": [
        {"verdict": "unknown", "reason": "wall-clock limit of 30 s exceeded; the worker was "
                                         "killed", "scope": "unsettled: the server stopped "
                                         "the query", "smtlib": "", "solver": {}, "steps": 0,
         "bound": {}}]})

    verdict: Verdict = Field(description="proved (every case the scope names), refuted (a "
                                         "replayed counterexample, witness or orbit), checked "
                                         "(a finite class; claims only) or unknown (with the "
                                         "reason)")
    reason: str
    scope: str = Field(default="", description="the cases the verdict speaks of")
    smtlib: str = Field(default="", description="the last query, SMT-LIB2 (absent in a job's "
                                                "result: see query.smt2)")
    solver: dict[str, Any]
    steps: int
    bound: dict[str, Any]
    counterexample: dict[str, Any] | None = Field(default=None, description="refuted: the "
                                                  "replayed case outside the outcomes")
    witness: dict[str, Any] | None = Field(default=None, description="an exists proved: the "
                                           "replayed height")
    orbit: dict[str, Any] | None = Field(default=None, description="orbits refuted: the "
                                         "replayed trapped orbit")


class Job(BaseModel):
    """A stored job: its request, status, and result or error."""

    model_config = _OPEN

    id: str = Field(description="random and unguessable; the dedupe key is the sha256 of "
                                "the canonical request, solver version and parameters")
    kind: JobKind
    status: Literal["queued", "running", "done", "failed", "cancelled"]
    attempts: int = Field(description="times a worker started it")
    created: str
    started: str | None
    finished: str | None
    request: dict[str, Any]
    result: dict[str, Any] | None = Field(description="the answer, when done (without smtlib)")
    error: ErrorBody | None = Field(description="why it failed, when failed")
    links: dict[str, str]
    token: str | None = Field(default=None, description="the job's cancel token (header "
                              "X-Pipechain-Token of DELETE), only in the answer to the POST "
                              "that queued it")


class Health(BaseModel):
    """Liveness, versions, workers and job counts."""

    model_config = _OPEN

    status: Literal["ok"]
    version: str
    z3: str
    workers: dict[str, int]
    jobs: dict[str, int]


class ClaimOut(BaseModel):
    """One claim of the catalogue, named by its id and by its path-safe slug."""

    model_config = _OPEN

    id: str = Field(description="the paper's label, e.g. sec:terminology/remark")
    slug: str = Field(description="the id usable in a URL path, for GET /v1/claims/{claim_id}",
                      examples=["sec-terminology-remark"])
    kind: str
    title: str
    verdict: str = Field(description="the stored result's verdict, or pending / no-check")


class ClaimList(BaseModel):
    """The proofs_check catalogue: the paper's claims with their cached results."""

    model_config = _OPEN

    claims: list[ClaimOut]
