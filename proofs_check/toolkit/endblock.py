"""The End Block as Z3 paths: every bounce sequence of one visit, symbolic in (s, eps)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import z3
from gmpy2 import mpq

from proofs_check.toolkit.replay import pipe_spec, replay
from proofs_check.toolkit.z3query import LONG, answer, ask
from proofs_check.verdicts import Check
from solver.errors import ReplayMismatch
from solver.numbers.exact import to_text
from solver.smt.encode import model_fraction
from solver.verdicts import Verdict

__all__ = ["EB", "Implication", "Path", "check_implies", "concrete", "observed_path", "paths"]


MAX_LEGS = 4


@dataclass(frozen=True)
class Path:
    entry: str  # "bottom", "top" or "corner" (eps_B = 0)
    condition: z3.BoolRef
    seq: tuple[str, ...]  # End Block bounces: "T" top, "S" side
    end: str  # "exit", "miss" or "corner"
    corner: tuple[int, int] | None = None

    @property
    def name(self) -> str:
        first = {"bottom": "Bot", "top": "Top", "corner": "(l0,0)"}[self.entry]
        tail = {"exit": "Exit", "miss": "Miss", "corner": f"corner{self.corner}"}[self.end]
        return "->".join([first, *({"T": "Top", "S": "Side"}[b] for b in self.seq), tail])


class EB:
    """The symbols: slope ``s``, ``e = eps_B``, and helpers ``h = e/s``, ``inv = 1/s``."""

    def __init__(self) -> None:
        self.s, self.e = z3.Real("s"), z3.Real("eps_B")
        self.inv, self.h = z3.Real("inv_s"), z3.Real("h")
        self.eps_t = self.e - self.s  # reading (a): distance from the last top contact
        self.domain = z3.And(
            self.s > 0,
            self.s * self.inv == 1,
            self.h == self.e * self.inv,
            self.e >= 0,
            self.e < 2 * self.s,
        )


def paths(eb: EB) -> list[Path]:
    """Every branch of the ray's motion through the End Block."""
    s, e = eb.s, eb.e
    out = [Path("corner", e == 0, (), "corner", (0, 0))]
    bottom = z3.And(e > 0, e < s)
    _legs(eb, out, "bottom", [bottom], z3.RealVal(0), eb.h, 1, 1, ())
    top = z3.And(e >= s, e < 2 * s)
    _legs(eb, out, "top", [top], z3.RealVal(0), 1 - (eb.h - 1), 1, -1, ())
    return out


def _legs(
    eb: EB,
    out: list[Path],
    entry: str,
    cond: list[Any],
    u: Any,
    y: Any,
    dx: int,
    dy: int,
    seq: tuple[str, ...],
) -> None:
    if len(seq) >= MAX_LEGS:
        out.append(Path(entry, z3.And(cond), seq, "more"))
        return
    along = 1 - u if dx > 0 else u
    target = 1 if dy > 0 else 0
    across = (1 - y if dy > 0 else y) * eb.s  # horizontal distance to the y-line
    # A: the y-line first
    ua = u + across if dx > 0 else u - across
    ca = [*cond, across < along]
    if target == 1:
        _legs(eb, out, entry, ca, ua, z3.RealVal(1), dx, -1, (*seq, "T"))
    else:
        out.append(Path(entry, z3.And(ca), seq, "exit"))
    # B: the u-line first
    yb = y + along * eb.inv if dy > 0 else y - along * eb.inv
    cb = [*cond, along < across]
    if dx > 0:
        _legs(eb, out, entry, cb, z3.RealVal(1), yb, -1, dy, (*seq, "S"))
    else:
        out.append(Path(entry, z3.And(cb), seq, "miss"))
    # C: both at once
    cc = z3.And(*cond, along == across)
    point = (1 if dx > 0 else 0, target)
    if point == (0, 1):  # on the straight top wall: a top bounce, then back into the pipe
        out.append(Path(entry, cc, (*seq, "T"), "miss"))
    else:
        out.append(Path(entry, cc, seq, "corner", point))


def concrete(s: Fraction, e: Fraction, y0: Fraction = Fraction(1, 2)) -> dict[str, Any]:
    """A single-pipe spec with slope ``s`` and ``eps_B = e`` (start height ``y0``).

    ``l0 = e - y0 s + 2 s n`` with the least n making ``l0 >= 1`` (so ``L >= 2``).
    """
    n = 0
    while e - y0 * s + 2 * s * n < 1:
        n += 1
    l0 = e - y0 * s + 2 * s * n
    return pipe_spec([mpq(l0 + 1)], [], "right", mpq(y0), mpq(s))


def eb_events(spec: dict[str, Any], trace: list[list[str]]) -> tuple[str, ...]:
    """The End Block bounces of a replayed trace: T on y = 1, S on x = L, for x >= l0."""
    length = Fraction(spec["chain"]["lengths"][0])
    l0 = length - 1
    seq: list[str] = []
    for xs, ys in trace:
        x, y = Fraction(xs), Fraction(ys)
        if x < l0 or (x == l0 and not seq):  # a top contact at x = l0 is the entry itself
            if seq:
                break
            continue
        if x == length:
            seq.append("S")
        elif y == 1:
            seq.append("T")
    return tuple(seq)


def _replay_path(path: Path, s: Fraction, e: Fraction) -> dict[str, Any]:
    """Replay a Z3 model of ``path``; the engine must show the same End Block story."""
    spec = concrete(s, e)
    expect = {"exit": {"exit"}, "miss": {"returned", "corner"}, "corner": {"corner"}}[path.end]
    got = replay(spec, expect=expect, trace=1000)
    seq = eb_events(spec, got.pop("trace"))
    if path.end != "miss" and seq != path.seq:
        raise ReplayMismatch(f"End Block sequence {seq} replayed, Z3 path says {path.seq}")
    if path.end == "miss" and seq[: len(path.seq)] != path.seq:
        raise ReplayMismatch(f"End Block sequence {seq} replayed, Z3 path says {path.seq}")
    return {
        "s": to_text(mpq(s)),
        "eps_B": to_text(mpq(e)),
        "path": path.name,
        "spec": spec,
        "outcome": got["outcome"],
        "bounces": got["bounces"],
        "at": got["at"],
        "replayed": True,
    }


def _search(eb: EB, formula: Any, what: str) -> tuple[str, Any, dict[str, Any]]:
    solver = z3.Solver()
    solver.add(eb.domain, formula)
    q = ask(solver, "QF_NRA", what, limits=LONG)
    return q.status, q.model, {"smtlib": q.smtlib, "solver": q.solver, "query": what}


@dataclass(frozen=True)
class Implication:
    """``premise(s, eps_B) => the End Block path matches`` (and the converse, if asked).

    :meth:`check` decides it with Z3; :meth:`holds` evaluates it at one concrete point, so
    a proof can be re-checked by an exact sampling sweep over the engine.
    """

    premise: Callable[[EB], Any]
    matches: Callable[[Path], bool]
    converse: bool = False
    entries: Sequence[str] = ("bottom", "top", "corner")

    def check(self) -> Check:
        return check_implies(
            self.premise, self.matches, converse=self.converse, entries=self.entries
        )

    def holds(self, s: Fraction, e: Fraction, path: Path) -> bool:
        if path.entry not in self.entries:
            return True
        eb = EB()
        inv = Fraction(1) / s
        subs = [
            (eb.s, z3.RealVal(str(s))),
            (eb.e, z3.RealVal(str(e))),
            (eb.inv, z3.RealVal(str(inv))),
            (eb.h, z3.RealVal(str(e * inv))),
        ]
        premise = z3.is_true(z3.simplify(z3.substitute(self.premise(eb), *subs)))
        if premise and not self.matches(path):
            return False
        return not (self.converse and self.matches(path) and not premise)


def observed_path(spec: dict[str, Any], s: Fraction, e: Fraction) -> Path:
    """The End Block path the engine shows for a single-pipe spec (condition left out)."""
    got = replay(spec, trace=1000)
    seq = eb_events(spec, got["trace"])
    entry = "corner" if e == 0 else ("bottom" if e < s else "top")
    end = {"exit": "exit", "returned": "miss"}.get(got["outcome"], "corner")
    if end == "corner":
        length = Fraction(spec["chain"]["lengths"][0])
        x, y = (Fraction(c) for c in got["at"])
        if x < length - 1:  # an entrance corner after leaving the End Block: a miss
            end = "miss"
        else:
            return Path(entry, z3.BoolVal(True), seq, "corner", (int(x - length + 1), int(y)))
    return Path(entry, z3.BoolVal(True), seq, end)


def check_implies(
    premise: Callable[[EB], Any],
    matches: Callable[[Path], bool],
    *,
    method: str = "endblock-z3",
    converse: bool = False,
    entries: Sequence[str] = ("bottom", "top", "corner"),
) -> Check:
    """Decide ``premise => the path matches`` (and with ``converse``, the reverse too).

    A satisfiable path that breaks it is a counterexample: its model (s, eps_B) becomes
    a single-pipe spec, replayed by the engine before it is reported.
    """
    eb = EB()
    evidence: dict[str, Any] = {"queries": []}
    unknown = []
    candidates = [p for p in paths(eb) if p.entry in entries]
    directions = [("forward", lambda p: not matches(p), lambda f: f)]
    if converse:
        directions.append(("converse", matches, lambda f: z3.Not(f)))
    for label, bad, wrap in directions:
        for path in candidates:
            if not bad(path):
                continue
            formula = z3.And(path.condition, wrap(premise(eb)))
            status, model, info = _search(eb, formula, f"{label}: {path.name}")
            evidence["queries"].append({k: v for k, v in info.items() if k != "smtlib"})
            evidence.setdefault("smtlib", info["smtlib"])
            if answer(status) == "found":
                s = model_fraction(model, eb.s)
                e = model_fraction(model, eb.e)
                if s is None or e is None:
                    unknown.append(f"{label} {path.name}: irrational model")
                    continue
                cex = _replay_path(path, s, e)
                cex["direction"] = label
                evidence["smtlib"] = info["smtlib"]
                return Check(
                    Verdict.REFUTED,
                    method,
                    f"{label} direction fails on the path {path.name}",
                    cex,
                    evidence,
                )
            if answer(status) == "unknown":
                unknown.append(f"{label} {path.name}: {info['solver']['reason']}")
    evidence["paths"] = len(candidates)
    if unknown:
        return Check(Verdict.UNKNOWN, method, "; ".join(unknown), None, evidence)
    return Check(
        Verdict.PROVED,
        method,
        "Z3: every End Block path that could break it is unsatisfiable",
        None,
        evidence,
    )
