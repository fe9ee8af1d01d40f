"""``prove`` on networks (solver/networks/prove.py) against the engine, on random networks.

At one slope and over a slope range, for the set ``F`` of (outcome, opening) pairs met
by the decomposition: ``for-all`` over every outcome word met is ``proved`` at a
rational slope, with the partition's certificate accepted by :mod:`certcheck.network`,
and over a slope range, when the atlas is complete, with the atlas's certificate
accepted by :mod:`certcheck.network_atlas` (an incomplete atlas: ``unknown``, naming
what ran out); leaving one out is
``refuted`` with a counterexample that the concrete engine replays and that lies outside
the set; ``exists`` of a met opening is ``proved`` with a replayed witness reaching it;
``exists`` of an outcome never met is ``refuted``, certified likewise.  The verdict is derived
from the decomposition the test computes on its own, never hard-coded.
"""

from __future__ import annotations

import random

import pytest
from gmpy2 import mpq

from solver.networks import OpeningStart, run_network
from solver.networks.atlas import network_atlas
from solver.networks.partition import network_partition
from solver.networks.prove import OUTCOMES, network_prove
from solver.numbers.parse import parse_rational
from tests.budget import examples
from tests.networks_random import KINDS, draw

CASES = examples(30, fast=4)


def _met(net, name, heading, slope, rng_):
    """The outcome words and openings the decomposition meets (all of its elements)."""
    if slope is not None:
        p = network_partition(net, name, slope, heading)
        pairs = {(iv.outcome.value, iv.opening) for iv in p.intervals}
        pairs |= {(d.outcome.value, d.opening) for _, d in p.points}
        return pairs, True
    at = network_atlas(net, name, heading, slopes=rng_, budget=40, comparisons=50_000)
    pairs = {(c.outcome.value, c.opening) for c in at.cells}
    pairs |= {(pc.outcome.value, pc.opening) for e in at.edges for pc in e.pieces}
    pairs |= {(v.decision.outcome.value, v.decision.opening) for v in at.vertices}
    return pairs, at.complete and all(o != "undecided" for o, _ in pairs)


def _replayed(net, name, heading, ev):
    d = run_network(net, OpeningStart(name, mpq(parse_rational(ev["offset"], field="offset")),
                                      mpq(parse_rational(ev["slope"], field="slope")), heading))
    assert ev["replayed"]
    assert (d.outcome.value, d.opening, d.bounces) == (ev["outcome"], ev["opening"],
                                                      ev["bounces"])
    return d


@pytest.fixture
def decomposed_once(monkeypatch):
    """The prove's own partition and atlas computed once per case, not once per call.

    Each case asks up to four proves of one network, opening, heading and slope (or
    range); each would build the same decomposition again (deterministic: the same
    arguments give the same partition or atlas).  The test's own decomposition
    (:func:`_met`) is not shared with the prove's: it stays an independent computation."""
    import solver.networks.prove as prove_module

    def once(build):
        kept: dict = {}

        def built(net, *args, **kw):
            key = (id(net), args, tuple(sorted(kw.items())))
            if key not in kept:
                kept[key] = (net, build(net, *args, **kw))
            return kept[key][1]
        return built

    monkeypatch.setattr(prove_module, "network_atlas", once(network_atlas))
    monkeypatch.setattr(prove_module, "network_partition", once(network_partition))


@pytest.mark.parametrize("batch", range(2))
@pytest.mark.usefixtures("decomposed_once")
def test_verdicts_follow_the_decomposition(batch):
    rng = random.Random(9300 + batch)
    seen = {"complete": 0}
    for n in range(CASES // 2):
        while True:
            _, net, _ = draw(rng, KINDS[n % len(KINDS)])
            if net.openings:
                break
        name = rng.choice(net.openings).name
        heading = rng.choice(("up", "down"))
        a = mpq(rng.randint(2, 12), 4)
        slope, rng_ = ((mpq(rng.randint(1, 5), rng.randint(1, 4)), None) if n % 2 else
                       (None, (a, a + mpq(rng.randint(1, 4), 12))))
        kw = {"slope": slope, "slope_range": rng_, "cells": 40, "comparisons": 50_000}
        pairs, complete = _met(net, name, heading, slope, rng_)
        words = sorted({o for o, _ in pairs} - {"undecided"})
        r = network_prove(net, name, heading, words, quantifier="for-all", **kw)
        if slope is not None:
            # a rational slope: the partition's certificate, accepted by certcheck.network
            assert r.verdict.value == "proved", r.reason
            assert r.bound["certificate"]["accepted"] is True, r.bound["certificate"]
            assert r.bound["certificate"]["claim"]["verdict"] == "proved"
        elif complete:
            # a complete atlas: its certificate, accepted by certcheck.network_atlas
            assert r.verdict.value == "proved", r.reason
            assert r.bound["certificate"]["accepted"] is True, r.bound["certificate"]
            assert r.bound["certificate"]["format"] == "pipechain-network-atlas-cert/1"
            assert "certcheck.network_atlas" in r.reason
        else:
            assert r.verdict.value == "unknown"
            assert "incomplete" in r.reason, r.reason
        seen["complete"] += complete
        if len(words) > 1:
            left_out = words[0]
            r = network_prove(net, name, heading, words[1:], quantifier="for-all", **kw)
            assert r.verdict.value == "refuted"
            d = _replayed(net, name, heading, r.counterexample)
            assert d.outcome.value == left_out
        # an opening named like an outcome word ("exit") means the outcome (module docstring)
        reached = sorted({op for _, op in pairs if op is not None and op not in OUTCOMES})
        if reached:
            r = network_prove(net, name, heading, [reached[-1]], quantifier="exists", **kw)
            assert r.verdict.value == "proved"
            assert _replayed(net, name, heading, r.counterexample).opening == reached[-1]
        never = [o for o in OUTCOMES if o not in words]
        if never and complete:
            r = network_prove(net, name, heading, never, quantifier="exists", **kw)
            assert r.verdict.value == "refuted", (net.as_json(), name, heading, kw, never,
                                                  pairs, r.counterexample, r.reason)
            assert "has no outcome in S" in r.reason
            assert r.bound["certificate"]["accepted"] is True
            assert r.counterexample is None
    assert seen["complete"] >= CASES // 4
