"""Results as data: a claim's checks, their typed evidence, a repair and a claim's result.

The verdict is the one :class:`solver.verdicts.Verdict`; here is what each value needs as
evidence in a claim's check:

``proved``
    holds for every case, by an argument the code checks: Z3 ``unsat`` over symbolic
    quantities (every End Block path, every length, every real parameter) or exact algebra
    over every case.  Evidence: :class:`Proof` (the argument and its certificate).
``refuted``
    a concrete counterexample, replayed by the engine, outside what was claimed.
    Evidence: :class:`Counterexample`.
``checked``
    no counterexample in a finite class, the class given as data so anyone can rerun it.
    Evidence: :class:`FiniteClass`.  Never reported as ``proved``.
``unknown``
    not settled, with its reason as data (:class:`Unresolved`: ``timeout``, ``rlimit``,
    ``bound`` (the search bound is too small to decide), ``budget`` (a crossing budget ran
    out), ``outside-model``, ``not-computable`` (a theorem such as Kronecker's that no finite
    exact computation decides), ``not-found`` (no witness either way)).

Every :class:`Check` carries a ``method`` (its families are listed in :data:`METHODS`, each
marked universal or finite) and a ``scope``, the cases it speaks about.  A check built with
``PROVED`` and a method with a finite family is capped at ``CHECKED`` here, in one place:
never round up.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from solver.verdicts import Verdict

__all__ = ["METHODS", "Check", "ClaimResult", "Counterexample", "FiniteClass", "Proof",
           "Reading", "Repair", "Unresolved", "compact", "families", "is_universal",
           "refuted_or_unknown", "weakest"]


# method family -> (what it does, universal?)
METHODS: dict[str, tuple[str, bool]] = {
    "endblock-z3": ("Z3 (QF_NRA) over every symbolic End Block path: all l0, y0 and slopes s, "
                    "each path's condition and the premise; unsat = no case breaks it", True),
    "chain-z3": ("Z3 over symbolic lengths, positions and displacements (every real value); "
                 "unsat = no case breaks it", True),
    "definition-z3": ("Z3 over the definition's symbolic quantities; unsat = the identity "
                      "holds for every value", True),
    "symbolic": ("exact algebra over every case (the 8 frame cases of a turn, sympy "
                 "identities)", True),
    "engine-exhaustive": ("the exact engine over a finite class: every height at once by "
                          "the exact partition, or the class's grid of heights", False),
    "engine-search": ("the exact engine searching a finite class for a counterexample", False),
    "atlas": ("the exact atlas over a finite class of chains: every height and every slope "
              "of an interval at once, as cells, edges and vertices in (y0, 1/s)", False),
    "definition": ("the solver's geometry and traces compared with the definition on a "
                   "finite class", False),
    "outside-model": ("not computed: the claim lies outside SPEC's model", False),
}


def weakest(verdicts: Iterable[Verdict]) -> Verdict:
    """The verdict of a conjunction: refuted, else unknown, else checked, else proved."""
    got = set(verdicts)
    for v in (Verdict.REFUTED, Verdict.UNKNOWN, Verdict.CHECKED):
        if v in got:
            return v
    return Verdict.PROVED


def families(method: str) -> tuple[str, ...]:
    """The method families a method string names (``"engine-exhaustive + endblock-z3"``).

    >>> families("definition: Z3 QF_LIRA")
    ('definition-z3',)
    >>> families("engine-exhaustive + endblock-z3: plan")
    ('engine-exhaustive', 'endblock-z3')
    """
    head, _, detail = method.partition(":")
    out = []
    for part in (p.strip() for p in head.split("+")):
        if part == "definition" and detail.strip().startswith("Z3"):
            part = "definition-z3"
        if part not in METHODS:
            raise ValueError(f"unknown method family {part!r} in {method!r}")
        out.append(part)
    return tuple(out)


def is_universal(method: str) -> bool:
    """Whether every family of ``method`` speaks about every case (not a finite class)."""
    return all(METHODS[f][1] for f in families(method))


@dataclass(frozen=True)
class Proof:
    """Why a ``proved`` check holds for every case: the argument and its certificate."""

    argument: str
    certificate: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class FiniteClass:
    """The finite class a ``checked`` verdict covers, as data to rerun it."""

    description: str
    data: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Counterexample:
    """A replayed counterexample of a ``refuted`` check."""

    case: dict[str, Any]
    replayed: bool


@dataclass(frozen=True)
class Unresolved:
    """Why a check is ``unknown``: ``kind`` is one of :data:`UNKNOWN_KINDS`."""

    kind: str
    detail: str


UNKNOWN_KINDS = ("timeout", "rlimit", "bound", "budget", "outside-model", "not-computable",
                 "not-found")

_CLASS_TEXT = re.compile(r"over (?:the )?(?:finite )?class:? (?!\()(.*?)(?::|;|$)")


def _class_of(reason: str, evidence: dict[str, Any]) -> FiniteClass:
    from proofs_check.toolkit.classes import class_data, class_text

    named = evidence.get("class")
    for text in (reason, named if isinstance(named, str) else ""):
        found = class_text(text)
        if found:
            return FiniteClass(found, class_data(found))
    m = _CLASS_TEXT.search(reason)
    return FiniteClass(m.group(1) if m else reason, {})


def _unresolved(reason: str, evidence: dict[str, Any], method: str) -> Unresolved:
    text = reason.lower()
    z3_reasons = " ".join(str(q.get("solver", {}).get("reason", "")) for q in
                          evidence.get("z3", []) if isinstance(q, dict)).lower()
    if "outside-model" in families(method) or "outside spec" in text:
        kind = "outside-model"
    elif "timeout" in text or "timeout" in z3_reasons or "canceled" in z3_reasons:
        kind = "timeout"
    elif "rlimit" in text or "resource" in z3_reasons:
        kind = "rlimit"
    elif "budget" in text or "still running" in text:
        kind = "budget"
    elif "no counterexample" in text or "agreed on all" in text or "not a proof" in text:
        kind = "bound"
    elif "no finite" in text or "not computable" in text or "cannot run" in text:
        kind = "not-computable"
    else:
        kind = "not-found"
    return Unresolved(kind, reason)


def compact(cex: dict[str, Any]) -> str:
    """A counterexample in one line: ``lengths [5]; exit right; y0 1/2, slope 2, up -> ...``.

    >>> compact({"spec": {"chain": {"lengths": ["5"], "turns": [], "exit": "right"},
    ...          "start": {"y0": "1/2", "slope": "2"}}, "outcome": "corner"})
    'lengths [5]; exit right; y0 1/2, slope 2, up -> corner'
    """
    spec = cex.get("spec")
    if not isinstance(spec, dict) or "chain" not in spec:
        keep = {k: v for k, v in cex.items() if k not in ("trace", "smtlib", "solver")}
        return _plain(json.dumps(keep, separators=(", ", ": "))[:400])
    ch, st = spec["chain"], spec["start"]
    turns = f" turns {', '.join(ch['turns'])};" if ch.get("turns") else ""
    if ch.get("joints"):  # circular joints (docs/joints.md): r for each circular turn
        turns += " joints " + ", ".join(
            j if isinstance(j, str) else f"r = {j['inner_radius']}" for j in ch["joints"]) + ";"
    if "point" in st:
        start = f"start at ({', '.join(st['point'])}) velocity ({', '.join(st['velocity'])})"
    else:
        start = f"y0 {st['y0']}, slope {st['slope']}, {st.get('heading', 'up')}"
    out = f"lengths [{', '.join(ch['lengths'])}];{turns} exit {ch['exit']}; {start}"
    if "outcome" in cex:
        out += f" -> {cex['outcome']}"
        if "bounces" in cex:
            out += f" after {cex['bounces']} bounces"
        if cex.get("at"):
            out += f" at ({', '.join(map(str, cex['at']))})"
    return _plain(out)


def _plain(s: str) -> str:
    """No raw LaTeX: ``\\alpha`` -> ``alpha``, ``$...$`` -> ``...``."""
    return re.sub(r"\\([A-Za-z]+)", r"\1", s).replace("$", "")


@dataclass(frozen=True)
class Check:
    """One computed verdict with its method, scope and typed evidence.

    ``counterexample`` is concrete data; ``evidence`` holds the rest (the Z3 queries and
    statistics for a proof, what was searched for a search).  ``scope`` defaults to what the
    verdict covers: "every case" for ``proved``, the class for ``checked``, the
    counterexample's chain for ``refuted``, the reason's kind for ``unknown``.
    """

    verdict: Verdict
    method: str
    reason: str
    counterexample: dict[str, Any] | None = None
    evidence: dict[str, Any] = field(default_factory=dict)
    scope: str = ""

    def __post_init__(self) -> None:
        if self.verdict is Verdict.PROVED and not is_universal(self.method):
            object.__setattr__(self, "verdict", Verdict.CHECKED)   # never round up
        if self.verdict is Verdict.REFUTED and self.counterexample is None:
            raise ValueError(f"a refuted check needs its counterexample ({self.reason[:60]})")
        if not self.scope:
            object.__setattr__(self, "scope", self._default_scope())

    def _default_scope(self) -> str:
        if self.verdict is Verdict.PROVED:
            return "every case"
        if self.verdict is Verdict.CHECKED:
            return self.finite_class().description
        if self.verdict is Verdict.REFUTED:
            return "counterexample: " + compact(self.counterexample or {})
        return "unknown: " + self.unresolved().kind

    def proof(self) -> Proof:
        if self.verdict is not Verdict.PROVED:
            raise ValueError(f"{self.verdict.value} check has no proof")
        return Proof(self.reason, self.evidence)

    def finite_class(self) -> FiniteClass:
        if self.verdict is not Verdict.CHECKED:
            raise ValueError(f"{self.verdict.value} check has no finite class")
        return _class_of(self.reason, self.evidence)

    def counterexample_(self) -> Counterexample:
        if self.verdict is not Verdict.REFUTED or self.counterexample is None:
            raise ValueError(f"{self.verdict.value} check has no counterexample")
        cex = self.counterexample
        return Counterexample(cex, bool(cex.get("replayed", "spec" in cex)))

    def unresolved(self) -> Unresolved:
        if self.verdict is not Verdict.UNKNOWN:
            raise ValueError(f"{self.verdict.value} check is not unknown")
        return _unresolved(self.reason, self.evidence, self.method)

    def typed_evidence(self) -> Proof | FiniteClass | Counterexample | Unresolved:
        """The evidence this verdict requires (STYLE.md: a verdict carries typed evidence)."""
        if self.verdict is Verdict.PROVED:
            return self.proof()
        if self.verdict is Verdict.CHECKED:
            return self.finite_class()
        if self.verdict is Verdict.REFUTED:
            return self.counterexample_()
        return self.unresolved()

    def as_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"verdict": self.verdict.value, "method": self.method,
                               "families": list(families(self.method)), "scope": self.scope,
                               "reason": self.reason, "evidence": self.evidence}
        if self.counterexample is not None:
            out["counterexample"] = self.counterexample
        if self.verdict is Verdict.CHECKED:
            out["class"] = self.finite_class().data or self.finite_class().description
        if self.verdict is Verdict.UNKNOWN:
            out["unknown_reason"] = self.unresolved().kind
        return out


@dataclass(frozen=True)
class Reading:
    """Another reading of a self-contradictory claim, checked too."""

    reading: str
    check: Check


def refuted_or_unknown(counterexample: dict[str, Any] | None, method: str, reason: str, *,
                       unknown: str, unknown_method: str | None = None,
                       evidence: dict[str, Any] | None = None) -> Check:
    """A search's verdict: ``refuted`` by the counterexample it found, else ``unknown``.

    A search that finds nothing shows nothing, so its failure is ``unknown`` with the
    reason ``unknown`` (what was searched), under ``unknown_method`` when the search
    names itself differently in that case.
    """
    if counterexample:
        return Check(Verdict.REFUTED, method, reason, counterexample, evidence or {})
    return Check(Verdict.UNKNOWN, unknown_method or method, unknown)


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

    @property
    def failure(self) -> str:
        """For a refuted claim: "measure-zero" when it fails only at corner heights (its
        counterexample stops at a corner and the reading with corners ignored holds), else
        "open set"; "" when it is not refuted."""
        if self.verdict is not Verdict.REFUTED:
            return ""
        cex = self.check.counterexample or {}
        ignored = [r for r in self.readings if "corners ignored" in r.reading]
        if cex.get("outcome") == "corner" and ignored and all(r.check.verdict.holds
                                                                 for r in ignored):
            return "measure-zero"
        return "open set"

    def as_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "id": self.id, "kind": self.kind, "title": self.title,
            "statement": self.statement, "formalization": self.formalization,
            **self.check.as_json(),
            "failure": self.failure,
            "readings": [{"reading": r.reading, **r.check.as_json()} for r in self.readings],
            "repair": ({"statement": self.repair.statement, **self.repair.check.as_json()}
                       if self.repair else None),
            "seconds": round(self.seconds, 3),
        }
        return out
