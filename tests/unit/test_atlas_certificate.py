"""Atlas certificates: the independent checker accepts the atlas's and rejects tampering."""

from __future__ import annotations

import copy
import json
from fractions import Fraction

import pytest
from gmpy2 import mpq

from certcheck.atlas import Laurent, check_atlas
from solver.atlas import atlas
from solver.atlas.certificate import atlas_certificate
from solver.geometry import Chain

CHAIN = Chain.build([mpq(5), mpq(3), mpq(4)], ["right", "left"])


@pytest.fixture(scope="module")
def cert():
    at = atlas(CHAIN, "up", slopes=("3/2", "2"))
    return json.loads(json.dumps(atlas_certificate(at, quantifier="for-all",
                                                   outcomes=["exit", "corner"])))


def test_the_atlas_certificate_is_accepted(cert):
    result = check_atlas(cert)
    assert result.accepted, result.reason
    assert result.reason.startswith("15 cells, ")
    assert cert["claim"]["verdict"] == "refuted"  # some cells return


def test_a_single_pipe_claim_is_proved_and_checked():
    at = atlas(Chain.build([mpq(2)], []), "up", slopes=("1/2", "2"))
    c = atlas_certificate(at, quantifier="for-all", outcomes=["exit", "corner"])
    assert c["claim"]["verdict"] == "proved"
    assert check_atlas(c).accepted


def _first(cert, kind, outcome=None):
    return next(j for j, e in enumerate(cert[kind]) if outcome is None or e["outcome"] == outcome)


@pytest.mark.parametrize("tamper", [
    "cell outcome", "cell dropped", "vertex moved", "edge dropped", "vertex dropped",
    "bounces", "verdict", "steps", "slopes"])
def test_tampering_is_rejected(cert, tamper):
    bad = copy.deepcopy(cert)
    if tamper == "cell outcome":
        j = _first(bad, "cells", "returned")
        bad["cells"][j]["outcome"] = "exit"
    elif tamper == "cell dropped":
        del bad["cells"][3]
    elif tamper == "vertex moved":
        v = bad["cells"][0]["vertices"][0]
        v[1] = str(mpq(v[1]) + mpq(1, 1000))
    elif tamper == "edge dropped":
        del bad["edges"][_first(bad, "edges", "corner")]
    elif tamper == "vertex dropped":
        del bad["vertices"][0]
    elif tamper == "bounces":
        bad["edges"][0]["bounces"] += 1
    elif tamper == "verdict":
        bad["claim"]["verdict"] = "proved"
    elif tamper == "steps":
        bad["cells"][0]["steps"] = bad["cells"][0]["steps"][:-1]
    else:
        bad["slopes"] = ["3/2", "3"]
    result = check_atlas(bad)
    assert not result.accepted
    assert result.reason.startswith("rejected")


def test_laurent_forms():
    s = Laurent({1: Fraction(1)})
    assert (1 / s) * s == 1
    assert (s + 1 - s).constant() == 1
    assert (s * 2).constant() is None


def test_python_m_certcheck_takes_an_atlas_answer(cert):
    import io

    from certcheck.__main__ import run_lines

    out = io.StringIO()
    assert run_lines(io.StringIO(json.dumps({"certificate": cert}) + "\n"), out) == 0
    assert json.loads(out.getvalue())["accepted"] is True


def test_a_complete_atlas_verdict_stands_only_with_its_certificate(monkeypatch):
    import certcheck.atlas
    from certcheck import Result
    from solver.atlas.prove import prove_over_range

    chain = Chain.build([mpq(2)], [])
    args = (chain, "up", ["exit", "returned", "corner"])
    kw = {"quantifier": "for-all", "slope_range": (mpq(1, 2), mpq(2))}
    ok = prove_over_range(*args, **kw)
    assert ok.verdict.value == "proved"
    assert ok.bound["certificate"]["accepted"] is True
    monkeypatch.setattr(certcheck.atlas, "check_atlas",
                        lambda cert: Result(False, "rejected: tampered"))
    bad = prove_over_range(*args, **kw)
    assert bad.verdict.value == "unknown"
    assert "certificate was not accepted" in bad.reason


# -- the checker's integer shortcuts against its plain Fraction arithmetic ----------------

def _q(rng):
    return Fraction(rng.randint(-40, 40), rng.randint(1, 12))


def _ccw(pts):
    """The convex hull of ``pts``, counter-clockwise (monotone chain), or None if flat."""
    from certcheck.atlas import _cross

    pts = sorted(set(pts))
    if len(pts) < 3:
        return None
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and _cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and _cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    hull = lower[:-1] + upper[:-1]
    return hull if len(hull) >= 3 else None


def test_signs_on_one_denominator_are_the_fraction_signs():
    import random

    from certcheck.atlas import _on_one_denominator, _values
    from tests.budget import examples

    rng = random.Random(5)
    for _ in range(examples(3000)):
        pts = [(_q(rng), _q(rng)) for _ in range(rng.randint(1, 5))]
        a, b, c = (rng.choice([Fraction(0), _q(rng)]) for _ in range(3))
        got = _values(a, b, c, _on_one_denominator(pts))
        want = [a + b * y + c * u for y, u in pts]
        assert [(g > 0) - (g < 0) for g in got] == [(w > 0) - (w < 0) for w in want]


def test_separation_on_integers_is_the_fraction_separation():
    import random

    from certcheck.atlas import _on_one_denominator, _separated, _separated_on_integers
    from tests.budget import examples

    rng = random.Random(6)
    seen = {True: 0, False: 0}
    for _ in range(examples(1000)):
        p, q = (_ccw([(_q(rng) / 4, _q(rng) / 4) for _ in range(rng.randint(3, 6))])
                for _ in range(2))
        if p is None or q is None:
            continue
        want = _separated(p, q)
        assert _separated_on_integers(_on_one_denominator(p), _on_one_denominator(q)) == want
        seen[want] += 1
    assert min(seen.values()) >= examples(1000) // 20   # both answers are met often


def test_the_line_of_a_piece_is_the_side_line_exactly_when_both_ends_lie_on_it():
    import random

    from certcheck.atlas import _cross, _line
    from tests.budget import examples

    rng = random.Random(7)
    on = 0
    for _ in range(examples(5000)):
        # small lattices, so that collinear quadruples are common
        p, q, a, b = ((Fraction(rng.randint(0, 2), 2), Fraction(rng.randint(0, 2), 3))
                      for _ in range(4))
        if p == q or a == b:
            continue
        want = _cross(p, q, a) == 0 and _cross(p, q, b) == 0
        assert (_line(a, b) == _line(p, q)) == want
        on += want
    assert on >= examples(5000) // 50


def test_laurent_arithmetic_is_the_polynomials():
    """Sums, differences and products against plain dictionaries of coefficients."""
    import random

    from tests.budget import examples

    def poly(rng):
        return {e: rng.choice([Fraction(0), _q(rng)]) for e in rng.sample(range(-2, 3), 2)}

    def clean(t):
        return {e: c for e, c in t.items() if c}

    rng = random.Random(8)
    for _ in range(examples(3000)):
        x, y = poly(rng), poly(rng)
        k = rng.choice([0, 1, -1, 2, Fraction(1, 3)])
        lx, ly = Laurent(x), Laurent(y)
        add = {e: x.get(e, 0) + y.get(e, 0) for e in set(x) | set(y)}
        mul: dict[int, Fraction] = {}
        for e1, c1 in x.items():
            for e2, c2 in y.items():
                mul[e1 + e2] = mul.get(e1 + e2, 0) + c1 * c2
        assert (lx + ly).t == clean(add)
        assert (lx - ly).t == clean({e: x.get(e, 0) - y.get(e, 0) for e in set(x) | set(y)})
        assert (lx * ly).t == clean(mul)
        assert (lx * k).t == (k * lx).t == clean({e: c * k for e, c in x.items()})
        assert (lx + k).t == clean({**x, 0: x.get(0, 0) + k})
        assert (-lx).t == clean({e: -c for e, c in x.items()})


def test_the_sign_of_a_form_at_a_rational_height_is_the_fraction_sign():
    """certcheck.replay's integer sign of ``m + n*t`` (partition pieces' ends)."""
    import random

    from certcheck.replay import Aff, _sign_at
    from tests.budget import examples

    rng = random.Random(9)
    for _ in range(examples(5000)):
        m, n = (rng.choice([0, rng.randint(-5, 5), _q(rng)]) for _ in range(2))
        t = _q(rng)
        v = Fraction(m) + Fraction(n) * t
        assert _sign_at(Aff(m, n), t) == (v > 0) - (v < 0)
