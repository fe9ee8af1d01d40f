"""cvc5 on small hand-made queries: sat, unsat, unknown by timeout, portable text, typed unknown."""

from __future__ import annotations

import pytest
import z3

pytest.importorskip("cvc5")

from solver.errors import NotPortable
from solver.smt import Budgets, Unknown
from solver.smt.check import smtlib, z3_check
from solver.smt.cvc5_backend import Cvc5, run_script
from solver.smt.portable import features, script, text_features
from solver.smt.unknown import classify_z3

QUICK = Budgets(timeout_ms=10_000, rlimit=50_000_000)


def _fermat3() -> z3.Solver:
    """x^3 + y^3 = z^3 in positive integers: no solution, and neither solver can show it."""
    x, y, z = z3.Ints("x y z")
    s = z3.Solver()
    s.add(x > 0, y > 0, z > 0, x * x * x + y * y * y == z * z * z)
    return s


def test_sat_with_an_exact_model():
    n, r = z3.Int("n"), z3.Real("r")
    s = z3.Solver()
    s.add(3 * r == z3.ToReal(n), n > 1, n < 3)
    a = Cvc5().check(s, QUICK)
    assert a.status == "sat"
    assert a.model.eval(n).as_long() == 2
    assert a.model.eval(r).as_fraction() == z3.RealVal("2/3").as_fraction()


def test_unsat():
    x = z3.Real("x")
    s = z3.Solver()
    s.add(x > 1, x < z3.RealVal("1/2"))
    assert Cvc5().check(s, QUICK).status == "unsat"


def test_unknown_by_timeout_is_typed():
    a = Cvc5().check(_fermat3(), Budgets(timeout_ms=300, rlimit=QUICK.rlimit))
    assert a.status == "unknown"
    assert a.kind == Unknown.TIMEOUT.value
    assert a.seconds < 5


def test_unknown_by_resource_limit_is_typed():
    a = Cvc5(rlimit=2_000).check(_fermat3(), QUICK)
    assert (a.status, a.kind) == ("unknown", Unknown.RLIMIT.value)


def test_the_session_follows_push_and_pop():
    x = z3.Int("x")
    s, b = z3.Solver(), Cvc5()
    s.add(x > 0)
    assert b.check(s, QUICK).status == "sat"
    s.push()
    s.add(x < 0)
    assert b.check(s, QUICK).status == "unsat"
    s.pop()
    s.push()
    s.add(x == 5)
    a = b.check(s, QUICK)
    assert a.status == "sat"
    assert a.model.eval(x).as_long() == 5


def test_z3_unknown_is_typed_where_check_is_called():
    a = z3_check(_fermat3(), Budgets(timeout_ms=200, rlimit=10**9))
    assert (a.status, a.kind) == ("unknown", "timeout")
    a = z3_check(_fermat3(), Budgets(timeout_ms=10_000, rlimit=50_000))
    assert (a.status, a.kind) == ("unknown", "rlimit")
    assert classify_z3("smt tactic failed to show goal to be sat/unsat") is Unknown.INCOMPLETE


def test_portable_script_and_logic():
    x, y, n = z3.Real("x"), z3.Real("y"), z3.Int("n")
    assert features([x + 2 * y > 1]).logic == "QF_LRA"
    assert features([x * y > 1, z3.ToReal(n) < x]).logic == "QF_NIRA"
    text = script([x * y > 1, x < 0, y < 0])
    assert "(set-logic QF_NRA)" in text
    assert ":rlimit" not in text
    assert ":timeout" not in text
    assert [c.status for c in run_script(text, timeout_ms=5_000)] == ["sat"]


def test_a_z3_only_symbol_is_not_portable():
    x = z3.Real("x")
    with pytest.raises(NotPortable):
        features([x ** 3 > 2])
    with pytest.raises(NotPortable):
        text_features((x ** 3 > 2).sexpr())
    s = z3.Solver()
    s.add(x ** 3 > 2)
    a = Cvc5().check(s, QUICK)
    assert (a.status, a.kind) == ("unknown", "unsupported")


def test_z3s_own_options_do_not_reach_cvc5():
    # (set-option :rlimit 1) would be cvc5's own whole-run limit: it must be dropped
    x = z3.Int("x")
    s = z3.Solver()
    s.add(x > 2, x < 4)
    text = smtlib(s, "QF_LIA", Budgets(timeout_ms=5_000, rlimit=1))
    assert "(set-option :rlimit 1)" in text
    assert [c.status for c in run_script(text, timeout_ms=5_000)] == ["sat"]
