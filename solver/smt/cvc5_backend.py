"""cvc5 as a second solver: the same formulas, read from their standard SMT-LIB2 text.

:class:`Cvc5` decides the current assertions of a Z3 solver.  It keeps one incremental
cvc5 session per Z3 solver (the path search of :mod:`solver.smt.paths` makes thousands of
checks under push/pop): each new assertion is rendered once by :mod:`solver.smt.portable`
and fed to cvc5's SMT-LIB2 parser, and the session pops back to the longest prefix it
shares with Z3's assertion stack.  Each check gets cvc5's own budgets: ``tlimit-per`` (the
query's wall clock) and ``rlimit-per`` (cvc5's resource units, set when the session
starts).  A model, when asked for, comes back as :class:`Cvc5Model`, which evaluates Z3
terms like ``z3.ModelRef.eval``; like every model it is only a claim until the engine
replays it.

:func:`run_script` runs a whole SMT-LIB2 script (for instance a query's ``smtlib`` text)
and returns every ``check-sat`` answer with its time; Z3's own options in it are skipped.

cvc5 is the optional extra ``pipechain[cvc5]``; without it, asking for cvc5 raises
:class:`~solver.errors.SolverFailure` saying how to install it.
"""

from __future__ import annotations

import re
import time
import weakref
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import z3

from solver.budgets import Budgets
from solver.errors import NotPortable, SolverFailure
from solver.smt.check import SolverAnswer
from solver.smt.portable import Features, constants, declaration, text_features
from solver.smt.unknown import Unknown

__all__ = ["Cvc5", "Cvc5Model", "ScriptCheck", "available", "run_script", "version"]


def _cvc5() -> Any:
    try:
        import cvc5
    except ImportError as exc:
        raise SolverFailure("cvc5 is not installed: pip install 'pipechain[cvc5]'") from exc
    return cvc5


def available() -> bool:
    try:
        _cvc5()
    except SolverFailure:
        return False
    return True


def version() -> str:
    cvc5 = _cvc5()
    v = cvc5.Solver(cvc5.TermManager()).getVersion()
    return v.decode() if isinstance(v, bytes) else str(v)


def _kind(result: Any) -> Unknown:
    cvc5 = _cvc5()
    e = result.getUnknownExplanation()
    u = cvc5.UnknownExplanation
    return {u.TIMEOUT: Unknown.TIMEOUT, u.RESOURCEOUT: Unknown.RLIMIT, u.MEMOUT: Unknown.MEMOUT,
            u.INCOMPLETE: Unknown.INCOMPLETE, u.REQUIRES_FULL_CHECK: Unknown.INCOMPLETE,
            u.REQUIRES_CHECK_AGAIN: Unknown.INCOMPLETE, u.INTERRUPTED: Unknown.INTERRUPTED,
            u.UNSUPPORTED: Unknown.UNSUPPORTED}.get(e, Unknown.OTHER)


def _z3_value(term: Any, sort: z3.SortRef) -> z3.ExprRef | None:
    if term.isIntegerValue():
        return z3.IntVal(term.getIntegerValue()) if sort == z3.IntSort() else \
            z3.RealVal(term.getIntegerValue())
    if term.isRealValue():
        q = Fraction(term.getRealValue())
        return z3.RealVal(f"{q.numerator}/{q.denominator}")
    if term.isBooleanValue():
        return z3.BoolVal(term.getBooleanValue())
    return None  # an irrational algebraic value: not exactly replayable here


class Cvc5Model:
    """cvc5's values of the declared constants, evaluated like a ``z3.ModelRef``."""

    def __init__(self, values: dict[str, tuple[z3.ExprRef, z3.ExprRef | None]]) -> None:
        self._values = values

    def eval(self, expr: z3.ExprRef, model_completion: bool = False) -> z3.ExprRef:
        subs = []
        for c in constants([expr]):
            got = self._values.get(c.decl().name())
            if got is not None and got[1] is not None:
                subs.append((c, got[1]))
            elif model_completion:
                zero = z3.BoolVal(False) if z3.is_bool(c) else (
                    z3.IntVal(0) if z3.is_int(c) else z3.RealVal(0))
                subs.append((c, zero))
        return z3.simplify(z3.substitute(expr, *subs) if subs else expr)

    def __repr__(self) -> str:
        return f"Cvc5Model({len(self._values)} values)"


class _Session:
    """One incremental cvc5 solver that mirrors one Z3 solver's assertion stack."""

    def __init__(self, logic: Features, rlimit: int) -> None:
        cvc5 = _cvc5()
        self.cvc5 = cvc5
        self.logic, self.rlimit = logic, rlimit
        self.tm = cvc5.TermManager()
        self.solver = cvc5.Solver(self.tm)
        self.solver.setOption("produce-models", "true")
        self.solver.setOption("incremental", "true")
        if rlimit:
            self.solver.setOption("rlimit-per", str(rlimit))
        self.solver.setLogic(logic.logic)
        self.sm = cvc5.SymbolManager(self.tm)
        self.declared: dict[str, z3.ExprRef] = {}
        self.terms: dict[str, Any] = {}
        self.asserted: list[z3.ExprRef] = []    # kept alive, so their ids are not reused
        self.levels: list[int] = []

    def _feed(self, text: str) -> None:
        # a fresh parser each time: cvc5 1.4's incremental string input does not survive a
        # pop; the symbol manager keeps the declarations (the session never pops it)
        parser = self.cvc5.InputParser(self.solver, self.sm)
        parser.setStringInput(self.cvc5.InputLanguage.SMT_LIB_2_6, text, "pipechain")
        while True:
            cmd = parser.nextCommand()
            if cmd.isNull():
                return
            cmd.invoke(self.solver, self.sm)

    def sync(self, assertions: list[z3.ExprRef]) -> Features | None:
        """Make cvc5's assertions Z3's; the features needed when the logic is too narrow."""
        n, top = 0, min(len(assertions), len(self.asserted))
        while n < top and assertions[n].get_id() == self.asserted[n].get_id():
            n += 1
        while len(self.asserted) > n:
            self.solver.pop()
            del self.asserted[len(self.asserted) - self.levels.pop():]
        new = assertions[len(self.asserted):]
        if not new:
            return None
        bodies = [a.sexpr() for a in new]
        consts = list(constants(new))
        need = text_features("\n".join(bodies), {c.sort().sexpr() for c in consts})
        if not self.logic.covers(need):
            return self.logic | need
        text = []
        for c in consts:
            name = c.decl().name()
            if name not in self.declared:
                self.declared[name] = c
                text.append(declaration(c))
        self.solver.push()
        self.levels.append(len(new))
        self.asserted += new
        text += [f"(assert {b})" for b in bodies]
        self._feed("\n".join(text) + "\n")
        return None

    def model(self) -> Cvc5Model:
        names = list(self.declared)
        if not names:
            return Cvc5Model({})
        missing = [n for n in names if n not in self.terms]
        if missing:
            for t in self.sm.getDeclaredTerms():
                self.terms.setdefault(t.getSymbol(), t)
        terms = [self.terms[n] for n in names]
        values = self.solver.getValue(terms)
        return Cvc5Model({n: (self.declared[n], _z3_value(v, self.declared[n].sort()))
                          for n, v in zip(names, values)})


_SESSIONS: weakref.WeakKeyDictionary[z3.Solver, _Session] = weakref.WeakKeyDictionary()


class Cvc5:
    """The cvc5 backend of a :class:`~solver.smt.solvers.Solvers` quorum."""

    name = "cvc5"

    def __init__(self, *, rlimit: int = 100_000_000) -> None:
        self.rlimit = rlimit

    def version(self) -> str:
        return version()

    def _session(self, solver: z3.Solver, assertions: list[z3.ExprRef]) -> _Session:
        """The solver's session, synchronised; rebuilt when a new formula needs more logic."""
        s = _SESSIONS.get(solver)
        if s is None or s.rlimit != self.rlimit:
            s = _Session(Features(nonlinear=True), self.rlimit)
            _SESSIONS[solver] = s
        wider = s.sync(assertions)
        if wider is not None:
            s = _Session(wider, self.rlimit)
            _SESSIONS[solver] = s
            s.sync(assertions)
        return s

    def check(self, solver: z3.Solver, limits: Budgets, *, model: bool = True) -> SolverAnswer:
        """Decide ``solver``'s current assertions; ``unknown`` is typed (:class:`Unknown`)."""
        start = time.perf_counter()
        assertions = list(solver.assertions())
        try:
            session = self._session(solver, assertions)
            session.solver.setOption("tlimit-per", str(max(1, int(limits.timeout_ms))))
            result = session.solver.checkSat()
        except NotPortable as exc:
            return SolverAnswer("unknown", None, f"cvc5 cannot read the query: {exc.message}",
                                time.perf_counter() - start, kind=Unknown.UNSUPPORTED.value)
        except RuntimeError as exc:
            _SESSIONS.pop(solver, None)
            raise SolverFailure(f"cvc5 failed: {exc}") from exc
        seconds = time.perf_counter() - start
        if result.isSat():
            return SolverAnswer("sat", session.model() if model else None, "", seconds)
        if result.isUnsat():
            return SolverAnswer("unsat", None, "", seconds)
        kind = _kind(result)
        return SolverAnswer("unknown", None, f"cvc5: {result.getUnknownExplanation().name}",
                            seconds, kind=kind.value)


@dataclass(frozen=True)
class ScriptCheck:
    """One ``(check-sat)`` of a script: cvc5's answer, its type when unknown, the time."""

    status: str
    kind: str
    seconds: float


_Z3_ONLY_OPTION = re.compile(r"\(set-option\s+:(timeout|rlimit)\b[^)]*\)")


def run_script(text: str, *, timeout_ms: int, rlimit: int = 0, stop_after: float | None = None
               ) -> list[ScriptCheck]:
    """Run an SMT-LIB2 script in cvc5; every ``check-sat``'s answer, in order.

    Z3's ``:timeout`` and ``:rlimit`` options are dropped (cvc5 would read ``:rlimit`` as
    its own whole-run limit); each check gets ``tlimit-per = timeout_ms`` and ``rlimit-per =
    rlimit`` instead.  ``stop_after`` (seconds) ends the run early, between commands.
    """
    cvc5 = _cvc5()
    tm = cvc5.TermManager()
    solver = cvc5.Solver(tm)
    solver.setOption("produce-models", "true")
    solver.setOption("incremental", "true")
    solver.setOption("tlimit-per", str(max(1, timeout_ms)))
    if rlimit:
        solver.setOption("rlimit-per", str(rlimit))
    sm = cvc5.SymbolManager(tm)
    parser = cvc5.InputParser(solver, sm)
    parser.setStringInput(cvc5.InputLanguage.SMT_LIB_2_6, _Z3_ONLY_OPTION.sub("", text),
                          "script")
    out: list[ScriptCheck] = []
    begin = time.perf_counter()
    while True:
        if stop_after is not None and time.perf_counter() - begin > stop_after:
            return out
        try:
            cmd = parser.nextCommand()
        except RuntimeError as exc:
            raise SolverFailure(f"cvc5 cannot parse the script: {exc}") from exc
        if cmd.isNull():
            return out
        name = cmd.getCommandName()
        if name in ("get-model", "get-value"):
            continue
        if name == "check-sat":
            t0 = time.perf_counter()
            r = solver.checkSat()
            dt = time.perf_counter() - t0
            status = "sat" if r.isSat() else "unsat" if r.isUnsat() else "unknown"
            out.append(ScriptCheck(status, _kind(r).value if status == "unknown" else "", dt))
            continue
        try:
            cmd.invoke(solver, sm)
        except RuntimeError as exc:
            raise SolverFailure(f"cvc5 failed on {name}: {exc}") from exc
