"""Answers that rest on a certificate: a partition, and a prove at a fixed slope.

The de Bruijn criterion: an answer's ``proved``/``refuted`` is trusted because the small
independent checker (:mod:`certcheck`, which imports nothing of the project) accepts its
certificate, not because the fast engine says so.  This module is where that acceptance
step happens, for every entry point (the CLI, ``POST /v1/prove``, jobs all build answers
through :func:`solver.answer.answer_json`).

* :func:`partition_answer`: the partition JSON with its ``spec`` and ``certificate``
  (``null`` with ``certificate_limit`` when the certificate would exceed its cap).
* :func:`fixed_slope_prove_answer`: two routes decide the query.

  1. ``"partition+certificate"`` (:mod:`solver.smt.by_partition`): the exact partition
     of all heights, and the claim's certificate.  ``certcheck.check`` runs on the
     answer; only an accepted certificate lets this route's verdict stand.  Any other
     result of the checker (rejected, unsupported) makes the answer ``unknown`` with the
     checker's reason -- never rounded up, whatever Z3 says.
  2. ``"z3 path exploration"`` (:func:`solver.smt.prove`): independent of the engine,
     within the request's Z3 budget.

  The answer's ``method`` names the route that gave the verdict; ``routes`` shows each
  route's verdict and reason; ``agree`` is true when both decided and agree, null when one
  of them did not decide.  Two decided routes that disagree give ``unknown`` showing both.
  The verdict's evidence (``counterexample``/``witness``), ``smtlib``, ``solver``,
  ``steps`` and ``bound`` are the deciding route's (Z3's, when Z3 is the one that decided).
"""

from __future__ import annotations

from typing import Any

import certcheck
from solver.budgets import Budgets
from solver.certificate import certificate
from solver.errors import LimitReached
from solver.geometry import Chain
from solver.numbers.exact import Number, to_text
from solver.partition import Partition, partition_json

__all__ = ["fixed_slope_prove_answer", "partition_answer", "spec_json"]

Z3_METHOD = "z3 path exploration"
DECIDED = ("proved", "refuted")


def spec_json(chain: Chain, slope: Number, heading: str) -> dict[str, Any]:
    """The spec an answer over all heights answers, as the checker reads it."""
    return {"chain": chain.as_json(), "start": {"slope": to_text(slope), "heading": heading}}


def partition_answer(chain: Chain, slope: Number, heading: str, p: Partition
                     ) -> dict[str, Any]:
    """``partition_json`` with ``spec`` and ``certificate`` (module docstring)."""
    extra: dict[str, Any] = {"spec": spec_json(chain, slope, heading)}
    try:
        cert: dict[str, Any] | None = certificate(chain, slope, heading, p)
    except LimitReached as exc:
        cert, extra["certificate_limit"] = None, {"reason": str(exc), **exc.limit}
    out = partition_json(p, certificate=cert)
    if cert is None:
        out["certificate"] = None
    return {**out, **extra}


def fixed_slope_prove_answer(chain: Chain, slope: Number, heading: str, outcomes: list[str],
                             *, quantifier: str, budgets: Budgets, crossings: int
                             ) -> dict[str, Any]:
    """Decide a fixed-slope prove by both routes and the checker (module docstring)."""
    from gmpy2 import mpq

    from solver.answer import proof_json
    from solver.smt import prove
    from solver.smt.by_partition import METHOD, prove_by_partition

    spec = spec_json(chain, slope, heading)
    by_p = prove_by_partition(chain, mpq(slope), heading, outcomes, quantifier=quantifier,
                              crossings=crossings)
    p_json = proof_json(by_p.result)
    p_route: dict[str, Any] = {"verdict": p_json["verdict"], "reason": p_json["reason"],
                               **_evidence(p_json)}
    accepted = False
    if by_p.certificate is not None and p_json["verdict"] in DECIDED:
        result = certcheck.check({**p_json, "spec": spec, "certificate": by_p.certificate})
        p_route["checker"] = result.as_json()
        accepted = result.accepted
        if not accepted:
            p_route.update(verdict="unknown", reason="the independent checker did not accept "
                           f"the certificate ({result.reason})", claimed=p_json["verdict"])
    z3_json = proof_json(prove(chain, mpq(slope), heading, outcomes, quantifier=quantifier,
                               limits=budgets))
    z_route = {"verdict": z3_json["verdict"], "reason": z3_json["reason"],
               "seconds": z3_json["solver"].get("seconds"), **_evidence(z3_json)}
    routes = {METHOD: p_route, Z3_METHOD: z_route}
    both = p_route["verdict"] in DECIDED and z_route["verdict"] in DECIDED
    agree = (p_route["verdict"] == z_route["verdict"]) if both else None
    if "checker" in p_route and not accepted:
        out = {**z3_json, "verdict": "unknown", "reason": p_route["reason"]}
        out.pop("witness", None)
        out.pop("counterexample", None)
        method = None
    elif agree is False:
        out = {**z3_json, "verdict": "unknown",
               "reason": f"the routes disagree: {METHOD} says {p_route['verdict']}, "
                         f"{Z3_METHOD} says {z_route['verdict']}"}
        out.pop("witness", None)
        out.pop("counterexample", None)
        method = None
    elif accepted:
        out = {**p_json, "smtlib": z3_json["smtlib"], "solver": z3_json["solver"]}
        method = METHOD
    else:
        out = z3_json
        method = Z3_METHOD if z_route["verdict"] in DECIDED else None
    out = {**out, "method": method, "routes": routes, "agree": agree, "spec": spec}
    if accepted and out["verdict"] == p_json["verdict"]:
        out["certificate"] = by_p.certificate
    return out


def _evidence(answer: dict[str, Any]) -> dict[str, Any]:
    return {k: answer[k] for k in ("counterexample", "witness") if k in answer}
