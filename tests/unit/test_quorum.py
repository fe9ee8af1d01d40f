"""The quorum: a disagreement is unknown and shows both answers; agreement keeps Z3's model."""

from __future__ import annotations

import pytest
import z3
from gmpy2 import mpq

from solver.geometry import Chain
from solver.smt import Budgets, Solvers, Unknown, current_solvers, prove, solve, using
from solver.smt.check import SolverAnswer, z3_check
from solver.verdicts import Verdict

LIMITS = Budgets(timeout_ms=20_000, rlimit=100_000_000)


class Contrarian:
    """A fake solver that answers the opposite of Z3 (sat <-> unsat), once ``after`` checks."""

    name = "contrarian"

    def __init__(self, *, after: int = 0) -> None:
        self.after, self.calls = after, 0

    def version(self) -> str:
        return "0"

    def check(self, solver, limits, *, model=True):
        self.calls += 1
        real = z3_check(solver, limits)
        if self.calls <= self.after:
            return real
        flipped = {"sat": "unsat", "unsat": "sat"}.get(real.status, real.status)
        return SolverAnswer(flipped, None, "", 0.001)


class Shrug:
    name = "shrug"

    def version(self) -> str:
        return "0"

    def check(self, solver, limits, *, model=True):
        return SolverAnswer("unknown", None, "out of time", 0.5, kind=Unknown.TIMEOUT.value)


def _unsat() -> z3.Solver:
    x = z3.Real("x")
    s = z3.Solver()
    s.add(x > 1, x < 0)
    return s


def test_disagreement_is_unknown_with_both_answers():
    a = solve(_unsat(), LIMITS, solvers=Solvers(("z3", Contrarian())))
    assert a.status == "unknown"
    assert a.kind == Unknown.DISAGREEMENT.value
    assert "z3 says unsat" in a.reason
    assert "contrarian says sat" in a.reason
    assert [(r["name"], r["status"]) for r in a.answers] == [("z3", "unsat"),
                                                              ("contrarian", "sat")]
    assert all({"version", "seconds", "kind", "reason"} <= set(r) for r in a.answers)


def test_agreement_keeps_the_first_members_model():
    x = z3.Int("x")
    s = z3.Solver()
    s.add(x == 7)
    a = solve(s, LIMITS, solvers=Solvers(("z3", Contrarian(after=1))))
    assert a.status == "sat"
    assert a.model.eval(x).as_long() == 7
    assert len(a.answers) == 2


def test_unknown_from_either_side_stays_unknown_and_typed():
    a = solve(_unsat(), LIMITS, solvers=Solvers(("z3", Shrug())))
    assert (a.status, a.kind) == ("unknown", "timeout")
    assert a.reason.startswith("shrug unknown (timeout)")
    a = solve(_unsat(), LIMITS, solvers=Solvers((Shrug(), "z3")))
    assert (a.status, a.kind) == ("unknown", "timeout")
    assert [r["name"] for r in a.answers] == ["shrug"]  # z3 was not asked: nothing could help


def test_a_disagreeing_solver_turns_a_proof_into_unknown():
    chain = Chain.build([mpq(5)], [], "right")
    plain = prove(chain, mpq(1), "up", ["exit"], quantifier="for-all", limits=LIMITS)
    assert plain.verdict is Verdict.PROVED
    r = prove(chain, mpq(1), "up", ["exit"], quantifier="for-all", limits=LIMITS,
              solvers=Solvers(("z3", Contrarian())))
    assert r.verdict is Verdict.UNKNOWN
    assert "disagree" in r.reason
    assert set(r.solver["solvers"]) == {"z3", "contrarian"}


def test_a_refutation_needs_both_and_is_still_replayed():
    pytest.importorskip("cvc5")
    chain = Chain.build([mpq(5)], [], "right")
    r = prove(chain, mpq(5, 2), "up", ["exit"], quantifier="for-all", limits=LIMITS,
              solvers=Solvers.quorum())
    assert r.verdict is Verdict.REFUTED
    assert r.counterexample["replayed"]
    assert r.solver["name"] == "z3+cvc5"
    assert r.solver["solvers"]["cvc5"]["checks"] == r.solver["solvers"]["z3"]["checks"] > 0


def test_cvc5_alone_gives_a_model_that_the_engine_replays():
    pytest.importorskip("cvc5")
    chain = Chain.build([mpq(5), mpq(3)], ["right"], "end")
    r = prove(chain, mpq(3, 2), "up", ["exit"], quantifier="for-all", limits=LIMITS,
              solvers=Solvers(("cvc5",)))
    assert r.verdict is Verdict.REFUTED
    assert r.counterexample["replayed"]
    assert list(r.solver["solvers"]) == ["cvc5"]


def test_using_sets_the_default_for_a_block():
    assert current_solvers().z3_only
    with using(Solvers(("z3", Contrarian()))):
        assert solve(_unsat(), LIMITS).kind == "disagreement"
    assert solve(_unsat(), LIMITS).status == "unsat"


def test_solvers_validates_its_members():
    with pytest.raises(ValueError, match="unknown solver"):
        Solvers(("z3", "yices"))
    with pytest.raises(ValueError, match="at least one"):
        Solvers(())
