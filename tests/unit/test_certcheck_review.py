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
import random
import time
from fractions import Fraction
from typing import Any

import pytest
import sympy
from gmpy2 import mpq

import certcheck
from certcheck.expression import UnsupportedText, own_value
from solver.geometry import Chain
from tests.budget import examples
from tests.certs import certified_answer

CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")
STAIRS = Chain.build([mpq(2)] * 5, ["left" if j % 2 == 0 else "right" for j in range(4)], "end")
TAN5 = "sqrt(5 - 2*sqrt(5))"
"""tan(pi/5); its conjugates are -tan(pi/5) and +-tan(2*pi/5) = +-sqrt(5 + 2*sqrt(5))."""


answer = certified_answer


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


def _slow_unless(params, fast):
    """``params`` for parametrize, those not in ``fast`` marked ``slow``: make test runs
    them all, make test-fast the few named (the nested-radical checks cost 1.5-4.5 s
    each)."""
    return [p if p in fast else pytest.param(*(p if isinstance(p, tuple) else (p,)),
                                             marks=pytest.mark.slow)
            for p in params]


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


@pytest.mark.parametrize("kind", _slow_unless(sorted(SLOPES), {"quadratic"}))
def test_a_slope_text_of_the_same_real_is_accepted(answers, kind):
    a = answers[kind]
    text, _, same = SLOPES[kind]
    for other in same:
        assert not _differs(other, text), other
        r = certcheck.check(_with_slope(a, other))
        assert r.accepted, (other, r.reason)


# -- a summary's ends and points ---------------------------------------------------------
OTHER = {   # a summary text's rewriting to another real (checked by sympy first)
    "inner conjugate": lambda t: t.replace(TAN5, "sqrt(5 + 2*sqrt(5))"),
    "Galois conjugate": lambda t: t.replace("sqrt(5)", "(0 - sqrt(5))").replace(
        "sqrt(2)", "(0 - sqrt(2))"),
    "negated root": lambda t: t.replace(TAN5, f"(-{TAN5})").replace("sqrt(2)", "(-sqrt(2))"),
    "10^-30 away": lambda t: f"({t}) + 1/10**30",
    "10^-30 inside a root": lambda t: t.replace("sqrt(5)", "sqrt(5 + 1/10**30)").replace(
        "sqrt(2)", "sqrt(2 - 1/10**30)"),
}
SAME = {   # a rewriting to the same real
    "tangent": lambda t: t.replace(TAN5, "tan(pi/5)"),
    "one radical": lambda t: t.replace(f"sqrt(5)*{TAN5}", "sqrt(25 - 10*sqrt(5))").replace(
        "50*sqrt(2)", "sqrt(5000)"),
    "powers": lambda t: t.replace(TAN5, f"({TAN5})**3/({TAN5})**2").replace(
        "sqrt(2)", "sqrt(2)**3/2"),
}


def _summary_texts(a: dict[str, Any]) -> list[tuple[str, int, str]]:
    """Where the summary holds an irrational text: (list, index, key)."""
    out = [("intervals", j, k) for j, iv in enumerate(a["intervals"]) for k in ("from", "to")
           if "sqrt" in iv[k]]
    return out + [("points", j, "y0") for j, pt in enumerate(a["points"]) if "sqrt" in pt["y0"]]


NESTED_ONLY = {"inner conjugate", "tangent"}
"""The rewritings of ``tan(pi/5)`` alone, which the quadratic answer's texts do not hold."""


def _kinds(hows: dict[str, Any]) -> list[tuple[str, str]]:
    """(kind, how) for the rewritings that touch a kind's texts."""
    return [(k, h) for k in ("quadratic", "nested") for h in sorted(hows)
            if k == "nested" or h not in NESTED_ONLY]


@pytest.mark.parametrize(("kind", "how"), _slow_unless(
    _kinds(OTHER), {(k, h) for k, h in _kinds(OTHER) if k == "quadratic"}
    | {("nested", "Galois conjugate")}))
def test_a_summary_text_of_another_real_is_rejected(answers, kind, how):
    a = answers[kind]
    places = _summary_texts(a)
    assert len(places) >= 3
    tried = 0
    for where, j, key in places[:4]:
        text = a[where][j][key]
        other = OTHER[how](text)
        if other == text:
            continue
        assert _differs(other, text), (text, other)
        b = copy.deepcopy(a)
        b[where][j][key] = other
        r = certcheck.check(b)   # rejected, or a field too large: unsupported
        assert not r.accepted, (where, j, key, other)
        assert "summary" in r.reason or r.reason.startswith("unsupported: "), r.reason
        tried += 1
    assert tried


@pytest.mark.parametrize(("kind", "how"), _kinds(SAME))
def test_a_summary_text_of_the_same_real_is_accepted(answers, kind, how):
    a = answers[kind]
    b = copy.deepcopy(a)
    changed = 0
    for where, j, key in _summary_texts(a)[:4]:
        text = a[where][j][key]
        b[where][j][key] = SAME[how](text)
        changed += b[where][j][key] != text
        assert not _differs(b[where][j][key], text), (text, b[where][j][key])
    assert changed
    r = certcheck.check(b)
    assert r.accepted, r.reason


@pytest.mark.parametrize("kind", _slow_unless(["rational", "quadratic", "nested"],
                                              {"rational", "quadratic"}))
def test_swapped_summary_ends_are_rejected(answers, kind):
    a = answers[kind]
    for j in range(len(a["intervals"])):
        b = copy.deepcopy(a)
        iv = b["intervals"][j]
        iv["from"], iv["to"] = iv["to"], iv["from"]
        _rejected(b)
    if len(a["points"]) >= 2:
        b = copy.deepcopy(a)
        b["points"][0]["y0"], b["points"][1]["y0"] = a["points"][1]["y0"], a["points"][0]["y0"]
        _rejected(b)


# -- the certificate's field: its interval ------------------------------------------------
def test_an_interval_swapped_or_moved_to_a_conjugate_is_rejected(answers):
    for kind in ("quadratic", "nested"):
        a = answers[kind]
        lo, hi = a["certificate"]["field"]["interval"]
        b = copy.deepcopy(a)
        b["certificate"]["field"]["interval"] = [hi, lo]
        _rejected(b)
        b["certificate"]["field"]["interval"] = [f"-{hi}", f"-{lo}" if lo != "0" else "-1/10**9"]
        _rejected(b)   # the negative conjugate: a negative slope
    a = answers["nested"]   # roots +-tan(pi/5)/100 = 0.0073, +-tan(2*pi/5)/100 = 0.0308
    for interval, slope in ((["0", "1/10"], TAN5), (["1/33", "1/10"], TAN5),
                            (["1/33", "1/10"], "sqrt(5 + 2*sqrt(5))")):
        b = _with_slope(a, f"{slope}/100")
        b["certificate"]["field"]["interval"] = interval
        _rejected(b)


# -- bounded work ------------------------------------------------------------------------
_NEST = "(" * 60 + "1" + ")" * 60
HEAVY = [
    "(((9**64)**64)**64)**64",            # a 16-million-digit integer: hung
    "sqrt(((3**64)**64)**4 + 1)",         # a root of a 26,000-bit integer: hung
    "sqrt((7**64)**16 + 1) + sqrt((7**64)**16 + 2) + sqrt((7**64)**16 + 3)",
    "((1 + sqrt(2))**2048)**2048",        # a field element of 5 million bits
    "((root(2, 32) - 1)**2048)**8",
    "(root(2, 32) - 1)**2048",            # nonzero, below 2**-11000: hung signing it
    "1/(root(2, 32) - 1)**1000 - 1/(root(2, 32) - 1)**999",
    "(tan(pi/33) - tan(pi/33)**2)**256",
    "sqrt(2)**(10**9)", "10**100000", "root(2, 10**60)", "tan(pi/10**9)", "cos(pi/35)",
    "sqrt(1 + sqrt(1 + sqrt(1 + sqrt(1 + sqrt(1 + sqrt(2))))))",   # degree 64
    "root(2, 32) + root(3, 2)", _NEST, "sqrt(" * 45 + "2" + ")" * 45,
    "1" + "0" * 1900, "sqrt(" + "7" * 1500 + ")", "+".join(["sqrt(2)"] * 70),
    "(root(2, 32) - 1)**1000",            # within the bounds, nonzero, below 2**-5000
]
READ = ("1" + "0" * 1900, "+".join(["sqrt(2)"] * 70), "(root(2, 32) - 1)**1000")
"""Large texts within the bounds: ``sqrt(2)/10 + 0*(text)`` is the slope."""


@pytest.mark.parametrize("text", _slow_unless(HEAVY, set(HEAVY) - {
    "(root(2, 32) - 1)**1000", "1/(root(2, 32) - 1)**1000 - 1/(root(2, 32) - 1)**999",
    "(tan(pi/33) - tan(pi/33)**2)**256"}))
def test_texts_that_blow_up_work_are_refused_fast(answers, text):
    """Each text, as the slope or as ``0*text`` added to it: not accepted, within 5 s of
    CPU (about 3 s at most on this machine, niced, where some took minutes before)."""

    for b in (_with_slope(answers["quadratic"], text),
              _with_slope(answers["quadratic"], f"sqrt(2)/10 + 0*({text})")):
        start = time.process_time()
        r = certcheck.check(b)
        spent = time.process_time() - start
        assert spent < 5, (text, spent, r.reason)
        if text in READ and "0*" in b["spec"]["start"]["slope"]:
            assert r.accepted, r.reason   # large, but within the bounds: read
        else:
            assert not r.accepted, (text, r.reason)


def test_500_digit_numbers_are_read_and_their_roots_refused():
    """A 500-digit rational is read exactly; a root of a 150-digit one (under the fields'
    512 bits) is a number of its field; a root of a 500-digit one is unsupported (the
    fields' bound, certcheck.fields.MAX_BITS)."""
    big = "7" * 500
    assert own_value(f"{big}/{big}1") == Fraction(int(big), int(big + "1"))
    assert own_value(f"({big})**2 - {big}*{big}") == 0
    small = "7" * 150
    assert own_value(f"sqrt({small})**2") == int(small)
    pair = "7" * 70   # two roots: a field of degree 4, within 512 bits
    assert own_value(f"sqrt({pair}) - sqrt({pair}1)").sign() < 0
    with pytest.raises(UnsupportedText, match="512 bits"):
        own_value(f"sqrt({big})")


# -- random identities and near-identities of nested radicals ---------------------------
def _nested(rng: random.Random) -> str:
    """``sqrt(a + b*sqrt(c))`` with ``a + b*sqrt(c) > 0``, or a denesting ``sqrt(x) +- sqrt(y)``
    (``(sqrt(x) +- sqrt(y))**2 = x + y +- 2*sqrt(x*y)``), or a tangent."""
    x, y = rng.randint(1, 9), rng.randint(1, 9)
    kind = rng.randrange(3)
    if kind == 0:
        s = rng.choice("+-")
        if s == "-" and x <= y:
            x, y = y + 1, x
        return f"sqrt({x + y} {s} 2*sqrt({x * y}))" if rng.random() < 0.5 else \
            f"(sqrt({x}) {s} sqrt({y}))"
    if kind == 1:
        return f"tan({rng.choice([1, 2, 3])}*pi/{rng.choice([5, 8, 10, 12])})"
    c = rng.choice([2, 3, 5, 7])
    b = rng.randint(1, 3)
    return f"sqrt({b * b * c + rng.randint(1, 5)} - {b}*sqrt({c}))"


@pytest.mark.parametrize("seed", _slow_unless(list(range(3)), {0}))
def test_random_nested_differences_are_zero_exactly_when_sympy_says_so(seed):
    """``u - v`` for random nested radicals ``u``, ``v``, and ``u - (v + 10^-30)``,
    ``u + v`` conjugate-like variants: the reader's sign agrees with sympy's to 60 digits
    (a zero in sympy's minimal polynomial sense where the numbers agree to 10^-50)."""
    rng = random.Random(seed)
    checked = zeros = 0
    for _ in range(examples(12, 4)):
        u, v = _nested(rng), _nested(rng)
        for text in (f"{u} - {v}", f"{u} - {u.replace('- 2*', '+ 2*')}", f"{u} - ({u})",
                     f"{u} - ({u} + 1/10**30)", f"({u})**2 - ({v})**2"):
            try:
                got = own_value(text)
            except UnsupportedText:
                continue
            want = _real(text)
            s = (got > 0) - (got < 0)
            if abs(want) < sympy.Rational(1, 10**50):
                assert s == 0, text
                zeros += 1
            else:
                assert s == (1 if want > 0 else -1), text
            checked += 1
    assert checked >= examples(12, 4) * 3
    assert zeros >= examples(12, 4)
