"""certcheck reads an atlas over a range with an algebraic end: numbers a + b*sqrt(d),
parsed strictly and compared exactly in Q(sqrt d); tampering stays rejected."""

from __future__ import annotations

import copy
import json
from fractions import Fraction

import pytest
from gmpy2 import mpq

from certcheck.atlas import check_atlas
from certcheck.numbers import Num, parse_number
from solver.atlas import atlas
from solver.atlas.certificate import atlas_certificate
from solver.geometry import Chain

PIPE = Chain.build([mpq(5, 2)], [], "end")
TWO = Chain.build([mpq(2), mpq(5, 2)], ["left"], "left")


@pytest.mark.parametrize(("text", "a", "b", "d"), [
    ("2 - 5*sqrt(2)/4", Fraction(2), Fraction(-5, 4), 2), ("sqrt(2)/2", 0, Fraction(1, 2), 2),
    ("-sqrt(2) - 1", -1, -1, 2), ("2*sqrt(2)/3 + 3", 3, Fraction(2, 3), 2),
    ("23/2 - 8*sqrt(3)", Fraction(23, 2), -8, 3), ("-3*sqrt(5)/7", 0, Fraction(-3, 7), 5)])
def test_the_texts_the_solver_writes_are_read_exactly(text, a, b, d):
    x = parse_number(text)
    assert isinstance(x, Num)
    assert (x.a, x.b, x.d) == (a, b, d)


@pytest.mark.parametrize("text", ["sqrt(4)", "sqrt(8)", "sqrt(1)", "sqrt(2) + sqrt(2)",
                                  "1 + 2", "sqrt(2)*3", "sqrt(2)/0", "sqrt(2) + 1 + 1",
                                  "--sqrt(2)", "sqrt(2)  + 1", "sqrt(-2)", "sqrt(2.0)",
                                  "exp(sqrt(2))", "sqrt(2)" + "0" * 300])
def test_anything_else_is_refused(text):
    with pytest.raises((ValueError, ZeroDivisionError)):
        parse_number(text)


def test_comparisons_are_exact_by_squaring():
    r2 = parse_number("sqrt(2)")
    assert Fraction(141421, 100000) < r2 < Fraction(141422, 100000)
    assert parse_number("3 - 2*sqrt(2)") > 0 > parse_number("1 - sqrt(2)")
    assert r2 * r2 == 2
    assert {r2 - r2 + Fraction(1, 2)} == {Fraction(1, 2)}   # a rational Num hashes as it


def _cert(chain, heading, slopes, outcomes):
    at = atlas(chain, heading, slopes=slopes)
    assert at.complete
    return json.loads(json.dumps(atlas_certificate(at, quantifier="for-all",
                                                   outcomes=outcomes)))


@pytest.mark.parametrize(("chain", "heading", "slopes"), [
    (PIPE, "up", ("1", "sqrt(2)")), (TWO, "up", ("sqrt(2)/2", "1")),
    (TWO, "down", ("1", "sqrt(3)"))])
def test_an_atlas_with_an_algebraic_end_is_accepted(chain, heading, slopes):
    cert = _cert(chain, heading, slopes, ["exit", "corner"])
    assert any("sqrt" in x for c in cert["cells"] for v in c["vertices"] for x in v)
    result = check_atlas(cert)
    assert result.accepted, result.reason
    assert f"[{slopes[0]}, {slopes[1]}]" in result.reason


@pytest.mark.parametrize("tamper", ["vertex", "end", "radicand", "verdict", "garbage"])
def test_tampering_with_algebraic_numbers_is_rejected(tamper):
    bad = copy.deepcopy(_cert(TWO, "up", ("sqrt(2)/2", "1"), ["exit"]))
    (j, k) = next((j, k) for j, c in enumerate(bad["cells"])
                  for k, v in enumerate(c["vertices"]) if "sqrt" in v[0])
    if tamper == "vertex":   # a vertex on the side moved along it by 1/1000
        v = parse_number(bad["cells"][j]["vertices"][k][0]) + Fraction(1, 1000)
        bad["cells"][j]["vertices"][k][0] = f"{v.a} + {v.b}*sqrt(2)".replace("+ -", "- ")
    elif tamper == "end":   # the range's end no longer matches the side of the cells
        bad["slopes"][0] = "2*sqrt(2)/3"
    elif tamper == "radicand":
        bad["slopes"][1] = "sqrt(3)"
    elif tamper == "verdict":
        bad["claim"]["verdict"] = "proved" if bad["claim"]["verdict"] != "proved" else \
            "refuted"
    else:
        bad["cells"][j]["vertices"][k][0] = "sqrt(2) ** 2"
    result = check_atlas(bad)
    assert not result.accepted
    assert result.reason.startswith("rejected: ")


def test_a_huge_radicand_is_refused_before_its_squarefree_test():
    """The squarefree test is trial division: a 40-digit radicand would hold the checker
    for ever, so it is refused at once (12 digits at most)."""
    with pytest.raises(ValueError, match="at most 12 digits"):
        parse_number("sqrt(" + "7" * 40 + ")")
    assert parse_number("sqrt(999999999989)/2").d == 999999999989
