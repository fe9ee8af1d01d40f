"""What a sweep looks for, and the exact test of one task against it.

Target text (``--target``):

* ``some-y0:OUTCOME``: some entry height ``y0`` in (0, 1) has that outcome;
* ``all-y0:OUTCOME``: every ``y0`` has it (the single heights between intervals too);
* ``not-all-y0:OUTCOME``: some ``y0`` has a decided outcome other than it;
* ``y0:Y:OUTCOME``: the start at ``y0 = Y`` has that outcome;
  ``corner-at:Y`` is ``y0:Y:corner``;
* ``claim:ID``: the check registered under ``ID`` (:func:`register`) decides, given
  ``(chain, slope, heading)``; it returns ``None`` or a hit dict, whose optional
  ``"y0"`` (exact text) is the witness height and optional ``"outcome"`` what the
  engine must give there.  Sweeps know no claims: the layer that does (the ``pipechain
  search`` command registers those of ``proofs_check``) hands them in.  A parsed target
  carries its check, so a worker process needs no registry (a check must be a
  module-level function, to travel by pickle).

The conditions over all heights are decided on the exact partition
(:func:`solver.partition.partition`), never by sampling.  A hit carries a rational
witness height: the simplest rational inside the lowest matching interval, else a
matching single height.  For an irrational slope the single heights (corners, mostly)
are irrational, and no spec can start there; such a task is ``NO_RATIONAL_WITNESS``, not
a hit.  Undecided pieces (an irrational slope whose crossing budget ran out) decide
nothing: a task that would need them is ``UNDECIDED``, which means "not found", not "does
not exist".
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from gmpy2 import mpq

from solver.engine import DEFAULT_BUDGET, EntranceStart, Outcome, run
from solver.errors import InvalidInput, LimitReached
from solver.geometry import Chain
from solver.numbers.exact import Number, as_number, as_rational, to_text
from solver.numbers.parse import parse_rational
from solver.numbers.simplest import simplest_between
from solver.partition import partition

__all__ = [
    "Finding",
    "Status",
    "Target",
    "TargetKind",
    "evaluate",
    "parse_target",
    "register",
    "registered",
    "simplest_between",
    "unregister",
]

ClaimFunction = Callable[[Chain, Number, str], "dict[str, Any] | None"]

_CLAIMS: dict[str, ClaimFunction] = {}


class TargetKind(str, Enum):
    SOME_Y0 = "some-y0"
    ALL_Y0 = "all-y0"
    NOT_ALL_Y0 = "not-all-y0"
    AT_Y0 = "y0"
    CLAIM = "claim"


class Status(str, Enum):
    """The verdict on one task."""

    HIT = "hit"                                  # found, with a replayable witness
    MISS = "miss"                                # decided: the target does not hold here
    UNDECIDED = "undecided"                      # a budget ran out before it was decided
    NO_RATIONAL_WITNESS = "no-rational-witness"  # holds, but only at irrational heights
    INVALID = "invalid"                          # the task's chain touches itself


@dataclass(frozen=True)
class Target:
    """A parsed ``--target``. Build it with :func:`parse_target`."""

    kind: TargetKind
    outcome: Outcome | None = None
    y0: mpq | None = None
    claim: str | None = None
    check: ClaimFunction | None = field(default=None, compare=False, repr=False)

    @property
    def text(self) -> str:
        """The canonical target text (``corner-at:1/2`` reads ``y0:1/2:corner``)."""
        if self.kind is TargetKind.CLAIM:
            return f"claim:{self.claim}"
        assert self.outcome is not None
        if self.kind is TargetKind.AT_Y0:
            assert self.y0 is not None
            return f"y0:{to_text(self.y0)}:{self.outcome.value}"
        return f"{self.kind.value}:{self.outcome.value}"


@dataclass(frozen=True)
class Finding:
    """The verdict on one task; a hit names its witness ``y0`` and the outcome there."""

    status: Status
    y0: mpq | None = None
    outcome: Outcome | None = None
    found: dict[str, Any] = field(default_factory=dict)
    reason: str | None = None


def parse_target(text: str) -> Target:
    """Parse ``--target`` text (module docstring). Raises ``InvalidInput(field="target")``.

    >>> parse_target("corner-at:1/2").text
    'y0:1/2:corner'
    """
    if not isinstance(text, str):
        raise InvalidInput("must be a string", field="target")
    kind, _, rest = text.strip().partition(":")
    if kind == "claim":
        if not rest:
            raise InvalidInput("claim:ID needs a claim id", field="target")
        return Target(TargetKind.CLAIM, claim=rest, check=claim_function(rest))
    if kind == "corner-at":
        return Target(TargetKind.AT_Y0, Outcome.CORNER, _height(rest))
    if kind == "y0":
        y, sep, out = rest.rpartition(":")
        if not sep:
            raise InvalidInput("must be y0:Y:OUTCOME, such as y0:1/3:returned", field="target")
        return Target(TargetKind.AT_Y0, _outcome(out), _height(y))
    for k in (TargetKind.SOME_Y0, TargetKind.ALL_Y0, TargetKind.NOT_ALL_Y0):
        if kind == k.value:
            return Target(k, _outcome(rest))
    raise InvalidInput(
        f"unknown target {text!r}; use some-y0:OUTCOME, all-y0:OUTCOME, not-all-y0:OUTCOME, "
        "y0:Y:OUTCOME, corner-at:Y or claim:ID", field="target")


def _outcome(text: str) -> Outcome:
    try:
        return Outcome(text)
    except ValueError:
        names = ", ".join(o.value for o in Outcome)
        raise InvalidInput(f"unknown outcome {text!r} (one of {names})", field="target") from None


def _height(text: str) -> mpq:
    y0 = mpq(parse_rational(text, field="target"))
    if not 0 < y0 < 1:
        raise InvalidInput(f"the height must satisfy 0 < y0 < 1 (got {to_text(y0)})",
                           field="target")
    return y0


def register(claim_id: str, check: ClaimFunction) -> None:
    """Make ``claim:<claim_id>`` a target decided by ``check(chain, slope, heading)``.

    Registering an id again replaces its check.
    """
    if not isinstance(claim_id, str) or not claim_id or not callable(check):
        raise TypeError("register(claim_id, check) needs a non-empty id and a callable")
    _CLAIMS[claim_id] = check


def unregister(claim_id: str) -> None:
    """Forget the check of ``claim_id`` (nothing happens if there is none)."""
    _CLAIMS.pop(claim_id, None)


def registered() -> tuple[str, ...]:
    """The claim ids that ``claim:ID`` targets may name, sorted."""
    return tuple(sorted(_CLAIMS))


def claim_function(claim_id: str) -> ClaimFunction:
    """The registered check of ``claim_id``; ``InvalidInput(field="target")`` if none."""
    check = _CLAIMS.get(claim_id)
    if check is not None:
        return check
    if not _CLAIMS:
        raise InvalidInput("claim targets must be registered first (sweeps.targets.register; "
                           "`pipechain search` registers the claims of proofs_check), and "
                           "none are", field="target")
    raise InvalidInput(f"unknown claim {claim_id!r} (one of {', '.join(registered())})",
                       field="target")


def evaluate(target: Target, chain: Chain, slope: Number, heading: str, *,
             budget: int = DEFAULT_BUDGET) -> Finding:
    """Decide ``target`` for one chain, slope and heading, exactly (module docstring)."""
    if target.kind is TargetKind.CLAIM:
        return _claim(target, chain, slope, heading)
    assert target.outcome is not None
    if target.kind is TargetKind.AT_Y0:
        assert target.y0 is not None
        y0 = as_number(target.y0, getattr(slope, "field", None))
        d = run(chain, EntranceStart(y0, slope, heading), budget=budget)
        if d.outcome is target.outcome:
            return Finding(Status.HIT, target.y0, d.outcome)
        if d.outcome is Outcome.UNDECIDED:
            return Finding(Status.UNDECIDED, reason=f"budget {d.budget}")
        return Finding(Status.MISS)
    try:
        p = partition(chain, slope, heading, budget=budget)
    except LimitReached as exc:  # the partition's own cap on pieces; never an engine bug
        return Finding(Status.UNDECIDED, reason=str(exc))
    parts = [(iv.outcome, iv.lo, iv.hi) for iv in p.intervals]
    parts += [(pt.decision.outcome, pt.y0, None) for pt in p.points]
    parts.sort(key=lambda part: (part[1], part[2] is not None))
    finding = _over_heights(target.kind, target.outcome, parts)
    if finding.status is Status.HIT:  # exact text of irrational measures costs; hits only
        measure = {k: to_text(v) for k, v in sorted(p.measure.items())}
        return Finding(finding.status, finding.y0, finding.outcome,
                       {**finding.found, "measure": measure})
    return finding


def _over_heights(kind: TargetKind, want: Outcome,
                  parts: list[tuple[Outcome, Number, Number | None]]) -> Finding:
    """The verdict from the partition's parts ``(outcome, lo, hi)`` (``hi`` None: a point)."""
    undecided = want is not Outcome.UNDECIDED and any(o is Outcome.UNDECIDED for o, _, _ in parts)
    if kind is TargetKind.ALL_Y0:
        if any(o is not want and o is not Outcome.UNDECIDED for o, _, _ in parts):
            return Finding(Status.MISS)
        if undecided:
            return Finding(Status.UNDECIDED, reason="undecided heights")
        return Finding(Status.HIT, mpq(1, 2), want)
    if kind is TargetKind.SOME_Y0:
        matching = [p for p in parts if p[0] is want]
    else:
        matching = [p for p in parts if p[0] is not want and p[0] is not Outcome.UNDECIDED]
    # an interval (a set of heights of positive measure) is the better witness
    matching.sort(key=lambda part: part[2] is None)
    for outcome, lo, hi in matching:
        if hi is not None:
            y0 = simplest_between(lo, hi)
            return Finding(Status.HIT, y0, outcome, {"interval": [to_text(lo), to_text(hi)]})
        rational = as_rational(lo)
        if rational is not None:
            return Finding(Status.HIT, rational, outcome, {"point": to_text(rational)})
    if matching:
        return Finding(Status.NO_RATIONAL_WITNESS,
                       found={"heights": [to_text(lo) for _, lo, _ in matching[:10]]},
                       reason="it holds only at irrational heights")
    if undecided:
        return Finding(Status.UNDECIDED, reason="undecided heights")
    return Finding(Status.MISS)


def _claim(target: Target, chain: Chain, slope: Number, heading: str) -> Finding:
    assert target.claim is not None
    check = target.check if target.check is not None else claim_function(target.claim)
    hit = check(chain, slope, heading)
    if hit is None:
        return Finding(Status.MISS)
    if not isinstance(hit, dict):
        raise TypeError(f"claim {target.claim!r} returned {type(hit).__name__}, not a dict")
    found = {k: v for k, v in hit.items() if k not in ("y0", "outcome")}
    y0 = None if hit.get("y0") is None else _height(str(hit["y0"]))
    outcome = None if hit.get("outcome") is None else _outcome(str(hit["outcome"]))
    return Finding(Status.HIT, y0, outcome, found)
