"""An adversarial review of the checker's reader of number text (certcheck.expression).

The checker is the project's trust anchor: a wrong ``accepted`` is the worst bug it can
have.  Real certificates (``solver.certificate.certificate``) at a rational, a quadratic
and a nested-radical slope are tampered with where the reader decides: the spec's slope
text, a summary's ends and points.  Each tampered text is first shown (by sympy, to 60
digits) to be another real, or no real at all, so no test here passes by a tamper that
changed nothing; rewritings of the same real are accepted.

Found in review (eleventh session): ``tan(pi/2)`` (any odd multiple of ``pi/2``) was read
as 0, its angle reduced to ``-1/2`` where the pole test looked for ``+1/2``; a spec whose
slope was ``3/7 + tan(pi/2)`` was accepted for a certificate at 3/7.
"""

from __future__ import annotations

import copy
import json
from typing import Any

import pytest
import sympy
from gmpy2 import mpq

import certcheck
from certcheck.expression import own_value
from solver.certificate import certificate
from solver.certified import spec_json
from solver.geometry import Chain
from solver.numbers.exact import from_sympy
from solver.partition import partition, partition_json

CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")
STAIRS = Chain.build([mpq(2)] * 5, ["left" if j % 2 == 0 else "right" for j in range(4)], "end")
TAN5 = "sqrt(5 - 2*sqrt(5))"
"""tan(pi/5); its conjugates are -tan(pi/5) and +-tan(2*pi/5) = +-sqrt(5 + 2*sqrt(5))."""


def answer(chain: Chain, text: str) -> dict[str, Any]:
    slope = from_sympy(sympy.sympify(text))[0]
    p = partition(chain, slope, "up")
    cert = certificate(chain, slope, "up", p)
    out = {**partition_json(p, certificate=cert), "spec": spec_json(chain, slope, "up")}
    return json.loads(json.dumps(out))


@pytest.fixture(scope="module")
def answers() -> dict[str, dict[str, Any]]:
    return {"rational": answer(STAIRS, "3/7"), "quadratic": answer(STAIRS, "sqrt(2)/10"),
            "nested": answer(CHAIN_A, f"{TAN5}/100")}


def _real(text: str) -> sympy.Expr:
    return sympy.N(sympy.sympify(text), 60)


def _differs(text: str, other: str) -> bool:
    """Whether two texts are two reals (to 60 digits), or the first is no real."""
    a = _real(text)
    return not a.is_real or abs(a - _real(other)) > sympy.Rational(1, 10**50)


def _with_slope(a: dict[str, Any], text: str) -> dict[str, Any]:
    b = copy.deepcopy(a)
    b["spec"]["start"]["slope"] = text
    return b


def _rejected(b: dict[str, Any]) -> str:
    r = certcheck.check(b)
    assert not r.accepted, r.reason
    assert r.reason.startswith("rejected: "), r.reason
    return r.reason


# -- the pole of the tangent (the bug this review found) --------------------------------
@pytest.mark.parametrize("text", ["tan(pi/2)", "tan(-pi/2)", "tan(3*pi/2)", "tan(7*pi/2)",
                                  "tan(pi/2) - tan(pi/2)", "sin(pi/6)*tan(pi/2)"])
def test_a_tangent_at_its_pole_is_no_number(text):
    with pytest.raises(ZeroDivisionError):
        own_value(text)


def test_a_slope_with_a_pole_is_rejected(answers):
    a = answers["rational"]
    for text in ("3/7 + tan(pi/2)", "3/7 + tan(-pi/2)", "3/7 + 0*tan(3*pi/2)"):
        assert "pi/2" in _rejected(_with_slope(a, text)), text
    for text in ("3/7 + tan(pi)", "3/7 + sin(pi)", "3/7 + cos(pi/2)", "3/7*tan(pi/4)",
                 "3/7 - tan(-pi)"):
        assert certcheck.check(_with_slope(a, text)).accepted, text


def test_a_summary_end_with_a_pole_is_rejected(answers):
    a = copy.deepcopy(answers["rational"])
    a["intervals"][0]["to"] += " + tan(pi/2)"
    assert "pi/2" in _rejected(a)


# -- the slope text: conjugates, a sign, a hair's breadth --------------------------------
SLOPES = {
    "quadratic": ("sqrt(2)/10", ["-sqrt(2)/10", "(0 - sqrt(2))/10", "sqrt(2)/10 + 1/10**30",
                                 "sqrt(2 + 1/10**30)/10", "sqrt(2)/10 - 1/10**30"],
                  ["sqrt(8)/20", "sqrt(200)/100", "1/sqrt(50)", "2**(1/2)/10",
                   "4**(1/4)/10", "2**(2/4)/10", "sqrt(sqrt(4))/10", "root(4, 4)/10"]),
    "nested": (f"{TAN5}/100", ["sqrt(5 + 2*sqrt(5))/100", f"-{TAN5}/100",
                               "sqrt(5 - 2*(0 - sqrt(5)))/100", f"{TAN5}/100 + 1/10**30",
                               "tan(2*pi/5)/100", "tan(-pi/5)/100", "tan(pi/5 + pi/10**3)/100"],
               ["tan(pi/5)/100", "tan(6*pi/5)/100", "sin(pi/5)/cos(pi/5)/100",
                "sqrt(125 - 50*sqrt(5))/500", f"({TAN5})**3/({TAN5})**2/100",
                "sqrt(5 - sqrt(20))/100"]),
}


@pytest.mark.parametrize("kind", sorted(SLOPES))
def test_a_slope_text_of_another_real_is_rejected(answers, kind):
    a = answers[kind]
    text, others, _ = SLOPES[kind]
    assert certcheck.check(_with_slope(a, text)).accepted
    for other in others:
        if "pi/10**3" in other:   # an angle of a degree over 32: unsupported
            assert certcheck.check(_with_slope(a, other)).reason.startswith("unsupported: ")
            continue
        assert _differs(other, text), other
        assert "slope differs" in _rejected(_with_slope(a, other)), other


@pytest.mark.parametrize("kind", sorted(SLOPES))
def test_a_slope_text_of_the_same_real_is_accepted(answers, kind):
    a = answers[kind]
    text, _, same = SLOPES[kind]
    for other in same:
        assert not _differs(other, text), other
        r = certcheck.check(_with_slope(a, other))
        assert r.accepted, (other, r.reason)
