"""A fixed-slope prove decided from the exact partition, with its certificate.

``for all y0 in (0, 1): outcome in S`` holds iff every open piece and every point of the
unmerged partition (:attr:`solver.partition.Partition.fine`) has an outcome in S;
``exists`` dually.  All heights are covered at once, so the cost is the partition's (ms
where Z3's path exploration needs a path per piece), and the depth of a trajectory does
not matter.  A refutation (or an ``exists`` witness) is a concrete rational height: the
point itself, or the simplest rational inside the open piece, replayed by the engine.

The verdict here is the engine's claim.  It becomes an answer's verdict only after the
independent checker has accepted the certificate (:mod:`solver.prove_answer`); this
module does not import the checker.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from gmpy2 import mpq

from solver.certificate import prove_certificate
from solver.engine import DEFAULT_BUDGET, Outcome
from solver.errors import LimitReached
from solver.geometry import Chain
from solver.numbers import simplest_between
from solver.partition import partition
from solver.smt.queries import STATUS_OF, ProofResult, _replay
from solver.verdicts import Verdict

__all__ = ["METHOD", "PartitionProof", "prove_by_partition"]

METHOD = "partition+certificate"


@dataclass(frozen=True)
class PartitionProof:
    """The partition route's claim and the certificate it rests on (None: not emitted)."""

    result: ProofResult
    certificate: dict[str, Any] | None


def prove_by_partition(chain: Chain, slope: mpq, heading: str, outcomes: list[str], *,
                       quantifier: str, crossings: int = DEFAULT_BUDGET) -> PartitionProof:
    """Decide the fixed-slope prove from the exact partition (module docstring)."""
    bound: dict[str, Any] = {"complete": False, "note": "the exact partition of all heights"}
    try:
        p = partition(chain, slope, heading, budget=crossings)
        cert = prove_certificate(chain, slope, heading, p, outcomes, quantifier)
    except LimitReached as exc:
        return PartitionProof(ProofResult(Verdict.UNKNOWN, str(exc), None, "",
                                          {"method": METHOD, "limit": exc.limit}, 0, bound),
                              None)
    pieces, points = p.fine
    entries: list[tuple[Any, Any, Any]] = []   # (lo, hi, decision); a point has lo == hi
    for j, (lo, hi, d) in enumerate(pieces):
        if j:
            y = pieces[j - 1][1]
            entries.append((y, y, points[y]))
        entries.append((lo, hi, d))
    if any(d.outcome in (Outcome.UNDECIDED, Outcome.TRAPPED) for _, _, d in entries):
        return PartitionProof(ProofResult(Verdict.UNKNOWN, "some height is undecided", None,
                                          "", {"method": METHOD}, 0, bound), None)
    bound = {"complete": True, "pieces": len(pieces), "points": len(pieces) - 1,
             "note": "every piece and point of the exact partition of all heights"}
    info = {"method": METHOD, "pieces": len(pieces)}
    want = set(outcomes)
    deciding = [e for e in entries if (e[2].outcome.value in want) != (quantifier == "for-all")]
    if not deciding:
        verdict = Verdict.PROVED if quantifier == "for-all" else Verdict.REFUTED
        reason = ("every height has such an outcome" if verdict is Verdict.PROVED
                  else "no height has such an outcome")
        return PartitionProof(ProofResult(verdict, f"{reason} ({len(pieces)} pieces, "
                                          f"{len(pieces) - 1} points)", None, "", info, 0,
                                          bound), cert)
    # a rational witness where there is one: an open piece's simplest rational, or a
    # rational point; at an irrational slope a corner may be hit at irrational heights
    # only, and its exact height is the witness
    lo, hi, d = min(deciding, key=lambda e: (e[0] == e[1] and not isinstance(e[0], mpq)))
    y = lo if lo == hi else simplest_between(lo, hi)
    evidence = _replay(chain, y, slope, heading, STATUS_OF[d.outcome.value])
    verdict = Verdict.REFUTED if quantifier == "for-all" else Verdict.PROVED
    where = "a point of the partition" if lo == hi else "inside an open piece"
    return PartitionProof(ProofResult(verdict, f"witness height found ({where})", evidence,
                                      "", info, 0, bound), cert)
