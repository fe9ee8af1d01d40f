"""Certificates at slopes of degree >= 3: accepted as the engine writes them, tampered ones
rejected, and the engine and the checker agree on random degree-3 specs.

Chain A and a small staircase at ``2**(1/3)/q``, ``tan(pi/7)/q`` (degree 6) and
``cos(2*pi/7)/q``; every corruption is a clear ``rejected``: a coefficient of a piece's
end or of the slope moved by 1/10^9, a wrong bounce count, a step changed, a wrong
polynomial, an interval that isolates another root of the polynomial or none.
"""

from __future__ import annotations

import copy
import json
import random
from fractions import Fraction
from typing import Any

import pytest
import sympy
from gmpy2 import mpq

import certcheck
from certcheck.jumps import Jumps
from certcheck.numbers import Field
from certcheck.replay import Chain as CheckChain
from certcheck.replay import Domain, Walk
from solver.certificate import certificate
from solver.certified import spec_json
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.numbers.exact import from_sympy
from solver.partition import partition, partition_json
from tests.budget import examples
from tests.certs import mutate, random_spec

CHAIN_A = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                      ["right", "right", "left", "right"], "end")
STAIRS = Chain.build([mpq(2)] * 7, ["left" if j % 2 == 0 else "right" for j in range(6)],
                     "end")
CUBICS = ["2**(1/3)", "2**(1/3)/3", "cbrt(3)/2", "1 + 2**(1/3)", "cos(2*pi/7)",
          "2 - 2**(2/3)", "3*cbrt(5)/7", "cos(2*pi/9)/2"]


def answer(chain: Chain, text: str, heading: str = "up") -> dict[str, Any]:
    slope = from_sympy(sympy.sympify(text))[0]
    p = partition(chain, slope, heading)
    cert = certificate(chain, slope, heading, p)
    out = {**partition_json(p, certificate=cert), "spec": spec_json(chain, slope, heading)}
    return json.loads(json.dumps(out))


CASES = [(CHAIN_A, "2**(1/3)/10"), (CHAIN_A, "tan(pi/7)/100"), (STAIRS, "2**(1/3)/10"),
         (STAIRS, "cos(2*pi/7)/10")]
SLOW = [(CHAIN_A, "2**(1/3)/1000"), (STAIRS, "tan(pi/7)/30")]


@pytest.fixture(scope="module")
def answers() -> list[dict[str, Any]]:
    cases = CASES[:examples(len(CASES), fast=2)] + (SLOW if examples(2, fast=0) else [])
    return [answer(c, t) for c, t in cases]


def test_the_engines_certificates_are_accepted(answers):
    for a in answers:
        assert a["certificate"]["field"] is not None
        assert len(a["certificate"]["field"]["minpoly"]) >= 4
        r = certcheck.check(a)
        assert r.accepted, (a["spec"], r.reason)


def _moved(x: Any) -> Any:
    """A number of the certificate moved by 1/10^9 (a coefficient list: its first)."""
    if isinstance(x, list):
        return [str(Fraction(x[0]) + Fraction(1, 10**9)), *x[1:]]
    return str(Fraction(x) + Fraction(1, 10**9))


def _tampered(a: dict[str, Any], kind: str, rng: random.Random) -> dict[str, Any]:
    b = copy.deepcopy(a)
    cert = b["certificate"]
    cover = cert["cover"]
    if kind == "end":
        j = rng.randrange(1, len(cover), 2)   # a point, and the pieces' ends beside it
        cover[j]["y0"] = _moved(cover[j]["y0"])
    elif kind == "piece end":
        j = rng.randrange(0, len(cover) - 2, 2)
        cover[j]["to"] = cover[j + 1]["y0"] = cover[j + 2]["from"] = _moved(cover[j]["to"])
    elif kind == "slope":
        cert["slope"] = [cert["slope"][0], str(Fraction(cert["slope"][1]) + Fraction(1, 10**9)),
                         *cert["slope"][2:]]
    elif kind == "theta coefficient":
        cert["slope"] = [str(Fraction(1, 10**9)), *cert["slope"][1:]]
    elif kind == "count":
        rng.choice(cover)["bounces"] += 1
    elif kind == "outcome":
        e = rng.choice(cover)
        e["outcome"] = "corner" if e["outcome"] != "corner" else "exit"
    elif kind in ("step", "folds"):
        out = mutate(a, kind, rng)
        assert out is not None
        return out
    elif kind == "polynomial":
        poly = cert["field"]["minpoly"]
        poly[0] = str(Fraction(poly[0]) * (1 + Fraction(1, 10**9)))
    elif kind == "no root":
        lo, hi = (Fraction(x) for x in cert["field"]["interval"])
        cert["field"]["interval"] = [str(hi + 1), str(hi + 2 + 100 * abs(hi - lo))]
    elif kind == "length":
        cert["field"]["minpoly"] = [*cert["field"]["minpoly"][:-1], "0", "1"]
    else:
        raise ValueError(kind)
    return b


KINDS = ["end", "piece end", "slope", "theta coefficient", "count", "outcome", "step", "folds",
         "polynomial", "no root", "length"]


@pytest.mark.parametrize("kind", KINDS)
def test_tampered_certificates_are_rejected(answers, kind):
    rng = random.Random(kind)
    for a in answers[:examples(len(CASES), fast=1)]:
        r = certcheck.check(_tampered(a, kind, rng))
        assert not r.accepted, (kind, a["spec"]["start"])
        assert r.reason.startswith("rejected: "), (kind, r.reason)


def test_an_interval_isolating_another_root_is_rejected():
    """cos(2*pi/7) has two conjugates, cos(4*pi/7) and cos(6*pi/7), both real: the same
    polynomial with an interval around one of them is another field element theta."""
    a = answer(STAIRS, "cos(2*pi/7)")
    assert certcheck.check(a).accepted
    for lo, hi in (("-1/2", "-1/5"), ("-1", "-4/5")):   # -0.2225, -0.9010
        b = copy.deepcopy(a)
        b["certificate"]["field"]["interval"] = [lo, hi]
        r = certcheck.check(b)
        assert r.reason.startswith("rejected: "), r.reason
    b = copy.deepcopy(a)
    b["certificate"]["field"]["interval"] = ["-1", "1"]   # all three roots
    assert "holds 3 roots" in certcheck.check(b).reason


def test_random_degree_three_specs_against_the_engine():
    """Random chains at degree-3 slopes: accepted; at random heights inside each piece
    the engine's outcome and bounces are the checker's replay of the entry's steps."""
    _against_the_engine(CUBICS, random.Random(5), examples(12, fast=2))


NESTED = ["sqrt(2 + sqrt(2))/3", "tan(pi/5)", "sqrt(5 - 2*sqrt(5))/2", "(1 + sqrt(3 + sqrt(2)))/7",
          "sin(pi/5)", "sqrt(3 - sqrt(3))/2"]


def test_random_specs_at_nested_radicals_against_the_engine():
    """The same at slopes the spec writes as nested radicals (degree 4, read by the
    checker's tower step, :mod:`certcheck.expression`)."""
    _against_the_engine(NESTED, random.Random(6), examples(8, fast=2))


def _against_the_engine(texts: list[str], rng: random.Random, n: int) -> None:
    for _ in range(n):
        spec = random_spec(rng, max_k=4, max_len=4, max_den=2, surd_rate=0.0)
        c = spec["chain"]
        chain = Chain.build([mpq(x) for x in c["lengths"]], c["turns"], c["exit"])
        text, heading = rng.choice(texts), spec["start"]["heading"]
        a = answer(chain, text, heading)
        r = certcheck.check(a)
        assert r.accepted, (spec, text, r.reason)
        cert = a["certificate"]
        field = Field(cert["field"])
        mine = CheckChain([Fraction(x) for x in c["lengths"]], c["turns"], c["exit"])
        slope = from_sympy(sympy.sympify(text))[0]
        for _ in range(3):
            y = Fraction(rng.randint(1, 999), 1000)
            entry = next(e for j, e in enumerate(cert["cover"]) if (
                field.num(e["from"]) < y < field.num(e["to"]) if j % 2 == 0
                else field.num(e["y0"]) == y))
            d = run(chain, EntranceStart(slope.field.element(mpq(y)), slope, heading))
            assert (d.outcome.value, d.bounces) == (entry["outcome"], entry["bounces"])
            walk = Walk(mine, field.num(cert["slope"]), heading, Domain(y, y, point=True))
            assert Jumps(field).replay(walk, entry["steps"]) == \
                (entry["outcome"], entry["bounces"])


def _times_linear(a: dict[str, Any], root: int, lo: str | None = None) -> dict[str, Any]:
    """``a`` with its polynomial multiplied by ``x - root`` (a reducible polynomial with the
    same theta) and every coefficient list one longer."""
    b = copy.deepcopy(a)
    cert = b["certificate"]
    old = [Fraction(c) for c in cert["field"]["minpoly"]]
    new = [(old[i - 1] if i else 0) - root * (old[i] if i < len(old) else 0)
           for i in range(len(old) + 1)]
    cert["field"]["minpoly"] = [str(c) for c in new]
    if lo is not None:
        cert["field"]["interval"][0] = lo
    cert["slope"] = [*cert["slope"], "0"]
    for e in cert["cover"]:
        for key in ("from", "to", "y0"):
            if isinstance(e.get(key), list):
                e[key] = [*e[key], "0"]
    return b


def test_a_reducible_polynomial_is_read_soundly():
    """The checker tests no irreducibility: with ``(x - 7)*minpoly`` (theta is still the
    one root in the interval) every sign is still exact, so the certificate stands; with
    an interval that also holds the new root it is refused."""
    a = answer(CHAIN_A, "2**(1/3)/10")
    assert a["certificate"]["format"] == "pipechain-cert/2"
    r = certcheck.check(_times_linear(a, 7))
    assert r.accepted, r.reason
    r = certcheck.check(_times_linear(_tampered(a, "count", random.Random(1)), 7))
    assert r.reason.startswith("rejected: "), r.reason
    r = certcheck.check(_times_linear(a, 0, lo="-1"))   # x*minpoly on (-1, 1): roots 0, theta
    assert "holds 2 roots" in r.reason, r.reason
