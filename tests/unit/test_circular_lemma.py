"""The joint lemma of sec:circular/theorem (proofs_check/claims/circular.py): Z3 proves
each step for a symbolic inner radius, no step is vacuous, and docs keeps its SMT-LIB."""

from __future__ import annotations

from pathlib import Path

import z3

from proofs_check.claims.circular import _lemma_queries, circular, lemma_smtlib
from solver.verdicts import Verdict

DOCS = Path(__file__).resolve().parents[2] / "docs" / "claims"


def test_every_step_is_proved_and_none_is_vacuous():
    queries = _lemma_queries()
    names = {q["query"] for q in queries}
    assert {"inner wall keeps the sign", "outer wall keeps the sign",
            "nonzero at the entry mouth", "nonzero at the far mouth"} <= names
    for q in queries:
        assert (q["query"], q["status"], q["hypotheses"]) == (q["query"], "unsat", "sat")
    # the radius is a free variable of the wall and mouth steps: they hold for every r >= 0
    assert all("(declare-fun r () Real)" in q["smtlib"] for q in queries
               if "wall" in q["query"] or q["query"].startswith("nonzero"))


def test_the_smtlib_reruns_with_the_same_answers():
    """The SMT-LIB text is the evidence: Z3 reading it back answers unsat each time."""
    for q in _lemma_queries():
        s = z3.Solver()
        s.from_string(q["smtlib"].replace("(get-model)", ""))
        assert s.check() == z3.unsat, q["query"]


def test_a_wrong_reflection_is_caught():
    """Not a tautology of the encoding: a 'reflection' that adds a tangential kick changes
    the angular momentum, and Z3 finds it."""
    x, y, vx, vy = z3.Reals("x y vx vy")
    pp = x * x + y * y
    k = 2 * (vx * x + vy * y)
    wx, wy = vx * pp - k * x - y, vy * pp - k * y + x     # plus the tangent (-y, x)
    s = z3.Solver()
    s.add(pp == 1, x * vy - y * vx != 0, (x * vy - y * vx) * (x * wy - y * wx) <= 0)
    assert s.check() == z3.sat


def test_the_repair_is_proved_and_keeps_its_smtlib():
    found = circular()
    assert found.check.verdict is Verdict.REFUTED          # the replayed corner
    assert found.repair is not None
    assert found.repair.check.verdict is Verdict.PROVED
    (art,) = found.repair.check.evidence["artifacts"]
    assert art["text"] == lemma_smtlib()
    kept = (DOCS / art["name"]).read_text(encoding="utf-8")
    assert kept == art["text"], "make docs rewrites docs/claims/" + art["name"]
