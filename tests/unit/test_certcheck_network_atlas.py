"""certcheck/network_atlas.py on named networks, its exact geometry, and its bounds.

* The atlases of a T-junction, a cross, a ring with two ports and a chain built as a
  network are accepted, and the network prove over their slope ranges is ``proved``
  (for-all the outcomes met) and ``refuted`` (exists an outcome never met) on the
  checker's word.
* ``Hull.somewhere`` against brute force: on random convex polygons, segments and
  points with random linear conditions, a point it returns meets every condition inside
  the open element, and when it returns none, no random exact point of the element
  meets them all.
* Malformed and oversized certificates are a clear rejection or ``unsupported``, and
  past the work bound the prove stays ``unknown``, naming the checker's reason.
"""

from __future__ import annotations

import copy
import random
from fractions import Fraction

import pytest
from gmpy2 import mpq

import certcheck
from certcheck.network_atlas import Hull, Lin, check_network_atlas, hom
from solver.geometry import Chain
from solver.networks.atlas import network_atlas
from solver.networks.atlas_certificate import network_atlas_certificate
from solver.networks.constructors import cross, from_chain, ring, t_junction
from solver.networks.prove import network_prove
from tests.budget import examples

WORDS = ["exit", "returned", "corner"]
SHAPES = [
    ("t-junction", lambda: t_junction(5, 2, at=2), "west", ("1/2", "2")),
    ("cross", lambda: cross(2, 2, 2, 2), "south", ("1/2", "2")),
    ("chain", lambda: from_chain(Chain.build([mpq(3), mpq(2), mpq(4)], ["left", "right"],
                                             "end")), "entrance", ("1", "2")),
]


@pytest.mark.parametrize(("label", "make", "opening", "slopes"), SHAPES,
                         ids=[s[0] for s in SHAPES])
def test_named_atlases_are_accepted_and_prove_on_the_checkers_word(label, make, opening,
                                                                   slopes):
    net = make()
    at = network_atlas(net, opening, "up", slopes=slopes, budget=200)
    assert at.complete
    cert = network_atlas_certificate(at)
    accepted, reason = check_network_atlas(cert)
    assert accepted, reason
    assert certcheck.check({"certificate": cert}).as_json() == {"accepted": True,
                                                                "reason": reason}
    met = {c["outcome"] for k in ("cells", "edges", "vertices") for c in cert[k]}
    r = network_prove(net, opening, "up", sorted(met), quantifier="for-all",
                      slope_range=slopes, cells=200)
    assert r.verdict.value == "proved", r.reason
    assert r.bound["certificate"]["accepted"] is True
    assert "certcheck.network_atlas" in r.reason
    never = [w for w in WORDS if w not in met]
    if never:
        r = network_prove(net, opening, "up", never, quantifier="exists", slope_range=slopes,
                          cells=200)
        assert r.verdict.value == "refuted", r.reason
        assert r.counterexample is None
        assert r.bound["certificate"]["claim"]["verdict"] == "refuted"


def test_a_ring_cut_short_is_accepted_but_proves_nothing():
    """A ring's atlas stopped at its cell budget: the checker accepts what is decided
    (no skeleton is claimed), a for-all must then say ``unknown``, and the prove does."""
    net = ring(6, 5, ports=[("in", "south", 1, 1), ("out", "north", 4, 1)])
    at = network_atlas(net, "in", "up", slopes=("1", "3/2"), budget=20)
    assert not at.complete
    claim = {"quantifier": "for-all", "outcomes": WORDS, "verdict": "unknown"}
    accepted, reason = check_network_atlas(network_atlas_certificate(at, claim))
    assert accepted, reason
    assert "undecided polygons" in reason
    claim["verdict"] = "proved"
    assert not check_network_atlas(network_atlas_certificate(at, claim))[0]
    r = network_prove(net, "in", "up", WORDS, quantifier="for-all", slope_range=("1", "3/2"),
                      cells=20)
    assert r.verdict.value == "unknown"
    assert "incomplete" in r.reason


def _poly(rng: random.Random):
    """A random strictly convex counter-clockwise polygon, segment or point."""
    kind = rng.randrange(3)
    if kind == 0:
        return [(Fraction(rng.randint(-5, 5), 3), Fraction(rng.randint(-5, 5), 3))]
    if kind == 1:
        p = (Fraction(rng.randint(-5, 5), 2), Fraction(rng.randint(-5, 5), 2))
        q = (p[0] + rng.randint(1, 4), p[1] + rng.randint(-3, 3))
        return [p, q]
    x0, y0 = Fraction(rng.randint(-4, 0)), Fraction(rng.randint(-4, 0))
    x1, y1 = x0 + rng.randint(1, 5), y0 + rng.randint(1, 5)
    square = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    return square if rng.random() < 0.5 else [(x0, y0), (x1, y0), (x0, y1)]


def _lin(rng: random.Random) -> Lin:
    return Lin(*(rng.randint(-6, 6) for _ in range(3)))


def _value(f: Lin, p) -> Fraction:
    return f.c + f.a * p[0] + f.b * p[1]


def _inside(pts, rng: random.Random):
    ws = [rng.randint(1, 50) for _ in pts]
    return tuple(sum(w * p[k] for w, p in zip(ws, pts)) / sum(ws) for k in (0, 1))


def _meets(conditions, p) -> bool:
    return all(_value(f, p) > 0 if strict else _value(f, p) >= 0 for f, strict in conditions)


def test_somewhere_against_brute_force():
    rng = random.Random(7)
    found = empty = 0
    n = examples(1500)
    for _ in range(n):
        pts = _poly(rng)
        hull = Hull(pts)
        conditions = [(_lin(rng), rng.random() < 0.5) for _ in range(rng.randint(1, 4))]
        if rng.random() < 0.3:   # a condition through a vertex, so ties are exercised
            f, (t, v, d) = conditions[0][0], hom(pts[0])
            conditions[0] = (Lin(f.c * d - f.at((t, v, d)), f.a * d, f.b * d), conditions[0][1])
        m = hull.somewhere(conditions)
        if m is not None:
            found += 1
            assert _meets(conditions, m), (pts, conditions, m)
            assert len(pts) == 1 or m not in pts
            if len(pts) > 2:
                assert all((b[0] - a[0]) * (m[1] - a[1]) - (b[1] - a[1]) * (m[0] - a[0]) > 0
                           for a, b in zip(pts, pts[1:] + pts[:1]))
        else:
            empty += 1
            for _ in range(30):
                p = _inside(pts, rng)
                assert not _meets(conditions, p), (pts, conditions, p)
    assert found > n // 10, (found, empty)
    assert empty > n // 10, (found, empty)


@pytest.fixture(scope="module")
def tee():
    net = t_junction(5, 2, at=2)
    at = network_atlas(net, "west", "up", slopes=("1/2", "2"), budget=200)
    return net, network_atlas_certificate(at)


def _first(cert, key, **change):
    """``cert`` with its first ``key`` entry changed."""
    return {**cert, key: [{**cert[key][0], **change}, *cert[key][1:]]}


def test_malformed_and_oversized_certificates_are_refused(tee, monkeypatch):
    import certcheck.network_atlas as module

    _, cert = tee
    for broken in ({**cert, "format": "pipechain-network-atlas-cert/9"},
                   {**cert, "cells": {}}, {**cert, "opening": "nowhere"},
                   {**cert, "heading": "left"}, {**cert, "slopes": ["2", "1"]},
                   {**cert, "slopes": ["1/2", "1e9"]},
                   _first(cert, "edges", to=cert["edges"][0]["from"]),
                   _first(cert, "vertices", point=["0", "1"]),
                   _first(cert, "cells", vertices=[["0", "1"]]),
                   _first(cert, "cells", bounces=True),
                   _first(cert, "cells", outcome="undecided"),
                   {**cert, "network": {"rectangles": []}}):
        accepted, reason = check_network_atlas(broken)
        assert not accepted
        assert reason.split(":")[0] in ("rejected", "unsupported"), reason
    monkeypatch.setattr(module, "MAX_ELEMENTS", 5)
    accepted, reason = check_network_atlas(cert)
    assert (accepted, reason.split(":")[0]) == (False, "unsupported")
    monkeypatch.setattr(module, "MAX_ELEMENTS", 20_001)
    monkeypatch.setattr(module, "MAX_VERTICES", 2)
    assert check_network_atlas(cert)[1].startswith("unsupported: a polygon of at most 2")


def test_a_dropped_claim_field_or_undecided_polygon_is_rejected(tee):
    _, cert = tee
    bad = copy.deepcopy(cert)
    bad["undecided"] = [[["0", "1"], ["1", "1"], ["1", "2"]]]
    assert not check_network_atlas(bad)[0]
    bad = copy.deepcopy(cert)
    bad["claim"] = {"quantifier": "some", "outcomes": ["exit"], "verdict": "proved"}
    assert not check_network_atlas(bad)[0]


def test_the_work_bound_leaves_the_verdict_unknown(monkeypatch):
    import certcheck.network_atlas as module

    net = t_junction(5, 2, at=2)
    kw = {"quantifier": "for-all", "slope_range": ("1", "2"), "cells": 200}
    r = network_prove(net, "west", "up", WORDS, **kw)
    assert r.verdict.value == "proved", r.reason
    monkeypatch.setattr(module, "MAX_WORK", 5)
    r = network_prove(net, "west", "up", WORDS, **kw)
    assert r.verdict.value == "unknown"
    assert r.bound["certificate"]["accepted"] is False
    assert "unsupported: more than 5 flight-piece checks" in r.reason
