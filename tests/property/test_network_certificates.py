"""The independent network checker (certcheck/network.py) on random networks.

Every rational-slope partition's certificate (solver/networks/certificate.py) is
accepted; each corruption that makes a claim false somewhere is rejected: an entry's
outcome changed, its bounce count changed, a cut point moved into a neighbour of another
class, an entry dropped, the claim's verdict flipped.  Soundness demands each rejection
(an accepted certificate's claims hold at every offset), so none is hard-coded to a
known network.  Certificates are also checked through ``certcheck.check``, the entry
point the service's ``/v1/certify`` uses.
"""

from __future__ import annotations

import copy
import random
from fractions import Fraction

import certcheck
from certcheck.network import check_network
from solver.networks import OpeningStart, run_network
from solver.networks.certificate import network_certificate
from solver.networks.model import Network
from solver.networks.partition import network_partition
from tests.budget import examples
from tests.networks_random import draw

CASES = examples(60)


def _certificates(seed: int, n: int):
    rng = random.Random(seed)
    made = 0
    while made < n:
        _, net, start = draw(rng)
        if not isinstance(start, OpeningStart):
            continue
        p = network_partition(net, start.opening, start.slope, start.heading)
        claim = {"quantifier": "for-all", "outcomes": ["exit", "returned", "corner"],
                 "verdict": "proved"}
        made += 1
        yield net, start, network_certificate(net, p, start.heading, start.slope, claim)


def test_partitions_are_accepted_and_agree_with_the_engine():
    rng = random.Random(41)
    for net, start, cert in _certificates(4100, CASES):
        accepted, reason = check_network(cert)
        assert accepted, (reason, net.as_json(), start)
        assert certcheck.check({"certificate": cert}).accepted
        # the accepted claims hold at a random offset of a random piece (the engine agrees)
        j = 2 * rng.randrange(len(cert["cover"]) // 2 + 1)
        e = cert["cover"][j]
        lo, hi = Fraction(e["from"]), Fraction(e["to"])
        t = lo + (hi - lo) * Fraction(rng.randint(1, 99), 100)
        d = run_network(net, OpeningStart(start.opening, _q(t), start.slope, start.heading))
        assert (d.outcome.value, d.opening, d.bounces) == (e["outcome"], e["opening"],
                                                            e["bounces"])


def _q(t: Fraction):
    from gmpy2 import mpq

    return mpq(t.numerator, t.denominator)


def _rejected(cert) -> bool:
    accepted, reason = check_network(cert)
    return not accepted and reason.startswith("rejected")


def test_corruptions_are_rejected():
    rng = random.Random(42)
    seen = {"outcome": 0, "bounces": 0, "moved": 0, "dropped": 0, "verdict": 0}
    for net, _, cert in _certificates(4200, CASES):
        cover = cert["cover"]
        j = rng.randrange(len(cover))
        bad = copy.deepcopy(cert)
        e = bad["cover"][j]
        if e["outcome"] == "corner":
            e.update(outcome="exit", opening=net.openings[0].name)
        else:
            e.update(outcome="corner", opening=None)
        assert _rejected(bad), e
        seen["outcome"] += 1
        bad = copy.deepcopy(cert)
        bad["cover"][j]["bounces"] += rng.choice((1, -1)) if cover[j]["bounces"] else 1
        assert _rejected(bad)
        seen["bounces"] += 1
        if len(cover) > 1:
            bad = copy.deepcopy(cert)
            k = 2 * rng.randrange(len(cover) // 2)
            del bad["cover"][k:k + 2]
            assert _rejected(bad)
            seen["dropped"] += 1
            # a cut between pieces of different claims, moved into the right-hand one
            cuts = [k for k in range(1, len(cover), 2)
                    if _claims(cover[k - 1]) != _claims(cover[k + 1])]
            if cuts:
                k = rng.choice(cuts)
                bad = copy.deepcopy(cert)
                left, cut, right = bad["cover"][k - 1:k + 2]
                moved = (Fraction(right["from"]) + Fraction(right["to"])) / 2
                left["to"] = cut["offset"] = right["from"] = str(moved)
                assert _rejected(bad), (k, left, right)
                seen["moved"] += 1
        bad = copy.deepcopy(cert)
        bad["claim"]["verdict"] = "refuted"
        assert _rejected(bad)
        bad["claim"].update(quantifier="exists", outcomes=["corner"] if all(
            e["outcome"] != "corner" for e in cover) else ["exit", "returned", "corner"])
        bad["claim"]["verdict"] = "proved" if bad["claim"]["outcomes"] == ["corner"] \
            else "refuted"
        assert _rejected(bad)
        seen["verdict"] += 1
    assert min(seen.values()) >= CASES // 6, seen


def _claims(e):
    return e["outcome"], e["opening"], e["bounces"]


def test_the_region_is_rebuilt_from_the_certificate():
    """A network changed under the certificate (a wall moved) is rejected, and input
    that is not a network is a clear rejection, not a crash."""
    net = Network.build([(0, 0, 4, 1)], [("west", (0, 0), (0, 1)), ("east", (4, 0), (4, 1))])
    start = OpeningStart("west", _q(Fraction(1, 2)), _q(Fraction(1, 3)), "up")
    p = network_partition(net, start.opening, start.slope, start.heading)
    cert = network_certificate(net, p, "up", start.slope)
    assert check_network(cert)[0]
    moved = copy.deepcopy(cert)
    moved["network"]["rectangles"][0][2] = "5"
    moved["network"]["openings"][1].update({"from": ["5", "0"], "to": ["5", "1"]})
    assert _rejected(moved)
    for broken in ({**cert, "network": {"rectangles": []}},
                   {**cert, "network": {"rectangles": [["0", "0", "x", "1"]]}},
                   {**cert, "opening": "north"}, {**cert, "slope": "-1"},
                   {**cert, "slope": "1e100000000"}, {**cert, "slope": True},
                   {**cert, "format": "pipechain-network-cert/9"},
                   {**cert, "network": {**cert["network"], "openings": [
                       {"name": "w", "from": ["1", "0"], "to": ["1", "1"]}]}}):
        accepted, reason = check_network(broken)
        assert not accepted
        assert reason.split(":")[0] in ("rejected", "unsupported"), reason
    many = [[str(i), "0", str(i + 1), str(1 + i % 2)] for i in range(201)]
    accepted, reason = check_network({**cert, "network": {"rectangles": many}})
    assert not accepted
    assert reason.startswith("unsupported: between 1 and 200 rectangles"), reason


def test_the_work_bound_leaves_the_verdict_unknown(monkeypatch):
    """Past its bound the checker answers ``unsupported``, and the prove that needed it
    stays ``unknown``, naming the checker's reason."""
    import certcheck.network
    from solver.networks.prove import network_prove

    net = Network.build([(0, 0, 4, 1)], [("west", (0, 0), (0, 1)), ("east", (4, 0), (4, 1))])
    words = ["exit", "returned", "corner"]
    r = network_prove(net, "west", "up", words, quantifier="for-all", slope=_q(Fraction(1, 3)))
    assert r.verdict.value == "proved", r.reason
    monkeypatch.setattr(certcheck.network, "MAX_WORK", 5)
    r = network_prove(net, "west", "up", words, quantifier="for-all", slope=_q(Fraction(1, 3)))
    assert r.verdict.value == "unknown"
    assert r.bound["certificate"]["accepted"] is False
    assert "unsupported: more than 5 flight-piece checks" in r.reason


def test_an_irrational_slope_stays_unknown():
    """No certificate at an irrational slope: a complete partition's universal verdict
    is ``unknown``, the reason naming why."""
    import sympy

    from solver.networks.constructors import t_junction
    from solver.networks.prove import network_prove
    from solver.numbers.exact import from_sympy

    net = t_junction(5, 2, at=2)
    slope = from_sympy(sympy.sqrt(2))[0]
    r = network_prove(net, "west", "up", ["exit", "returned", "corner"],
                      quantifier="for-all", slope=slope)
    assert r.bound["complete"] is True
    assert r.verdict.value == "unknown"
    assert r.bound["certificate"]["accepted"] is False
    assert "unsupported: an irrational slope" in r.reason
