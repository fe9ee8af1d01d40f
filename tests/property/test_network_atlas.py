"""The atlas of a network (solver/networks/atlas.py), checked against the engines.

* On random networks (T-junctions, crosses, rings, variable widths, grid unions with and
  without holes), random openings, headings and rational slope ranges: the cells and the
  undecided regions fill ``(0, L) x [1/B, 1/A]`` exactly once by exact area; at random
  rational points strictly inside each cell the network engine's decision (outcome,
  opening, bounces, itinerary) is the cell's, and at some of them the brute-force
  reference (tests/networks_reference.py) agrees; each edge piece and vertex is what the
  engine decides there.
* Random chains built as networks: the network atlas on ``entrance`` has the chain
  atlas's areas by outcome (both complete), and the chain engine agrees with every cell.
"""

from __future__ import annotations

import random
from fractions import Fraction

import pytest
from gmpy2 import mpq

from solver.atlas import atlas
from solver.engine import EntranceStart, run
from solver.errors import InvalidInput, InvalidStart, PipeError
from solver.geometry import Chain
from solver.networks import OpeningStart, run_network
from solver.networks.atlas import network_atlas
from solver.networks.constructors import from_chain, t_junction
from tests.atlas_checks import interior_point
from tests.budget import FAST, examples
from tests.networks_random import KINDS, draw, reference_start
from tests.networks_reference import Table, simulate

NETWORKS = examples(60)
CELLS = 10 if FAST else 40
"""The cells a random network's atlas may find: rings and grids stop there (incomplete);
under make test-fast 10, which cuts their cost (batch 3's grid: 3 s of CPU to 1.1 s at 20)."""
CHAINS = examples(40)
COMPARED = {"atlases": 0, "complete": 0, "cells": 0, "engine": 0, "reference": 0,
            "chains_compared": 0}


def _range(rng: random.Random) -> tuple[mpq, mpq]:
    a = mpq(rng.randint(2, 12), 4)
    return a, a + mpq(rng.randint(1, 6), 12)


def _check(at, rng: random.Random, *, reference: int = 1) -> tuple[int, int]:
    """Assert the atlas is exact and consistent (module docstring); return the points
    compared with the engine and with the reference."""
    net, name, heading = at.network, at.opening, at.heading
    filled = sum((at.area_of(c.polygon) for c in at.cells), mpq(0)) \
        + sum((at.area_of(g) for g in at.undecided), mpq(0))
    assert filled == at.total_area == at.size * (1 / at.slopes[0] - 1 / at.slopes[1])
    assert sum(at.areas.values(), mpq(0)) == filled
    assert sum(at.by_opening.values(), mpq(0)) == \
        at.areas.get("exit", 0) + at.areas.get("returned", 0)
    table = Table(net.rectangles, [(o.name, o.a, o.b) for o in net.openings])
    engine = ref = 0
    for c in at.cells:
        assert c.area > 0
        assert c.outcome.value in ("exit", "returned")
        for j in range(3):
            tau, u = interior_point(c.polygon, rng)
            start = OpeningStart(name, at.size * tau, 1 / u, heading)
            d = run_network(net, start)
            assert (d.outcome, d.opening, d.bounces, d.itinerary) == \
                (c.outcome, c.opening, c.bounces, c.itinerary), (net.as_json(), name, tau, u)
            engine += 1
            if j < reference:
                point, velocity = reference_start(net, start)
                want = simulate(table, point, velocity)
                assert (want.opening, want.bounces) == (d.opening, d.bounces)
                ref += 1
    for e in at.edges:
        for pc in e.pieces:
            if pc.outcome.value == "undecided":
                continue
            w = mpq(rng.randint(1, 999), 1000)
            tau, u = pc.p[0] + w * (pc.q[0] - pc.p[0]), pc.p[1] + w * (pc.q[1] - pc.p[1])
            if 0 < tau < 1:
                d = run_network(net, OpeningStart(name, at.size * tau, 1 / u, heading))
                assert (d.outcome, d.opening, d.bounces) == \
                    (pc.outcome, pc.opening, pc.bounces), (e.id, tau, u)
                engine += 1
    for v in at.vertices:
        tau, u = v.point
        assert 0 < tau < 1
        d = run_network(net, OpeningStart(name, at.size * tau, 1 / u, heading))
        assert (d.outcome, d.opening, d.bounces) == \
            (v.decision.outcome, v.decision.opening, v.decision.bounces)
    return engine, ref


@pytest.mark.parametrize("batch", range(4))
def test_random_networks_agree_with_the_engine_and_reference(batch):
    rng = random.Random(9100 + batch)
    kinds, outcomes, complete, points = set(), set(), 0, [0, 0]
    for n in range(NETWORKS // 4):
        while True:
            kind, net, _ = draw(rng, KINDS[(n + batch) % len(KINDS)])
            if net.openings:
                break
        o = rng.choice(net.openings)
        at = network_atlas(net, o.name, rng.choice(("up", "down")), slopes=_range(rng),
                           budget=CELLS, comparisons=50_000)
        kinds.add(kind)
        outcomes |= {(c.outcome.value, c.opening == o.name) for c in at.cells}
        outcomes |= {(v.decision.outcome.value, False) for v in at.vertices}
        complete += at.complete
        e, r = _check(at, rng)
        points[0] += e
        points[1] += r
        COMPARED["atlases"] += 1
        COMPARED["complete"] += at.complete
        COMPARED["cells"] += len(at.cells)
        COMPARED["engine"] += e
        COMPARED["reference"] += r
    assert len(kinds) == min(len(KINDS), NETWORKS // 4)
    assert complete >= NETWORKS // 8
    assert {o for o, _ in outcomes} >= {"exit", "corner"}
    assert points[0] > 10 * (NETWORKS // 4)
    assert points[1] > 0


def _chain(rng: random.Random) -> Chain:
    while True:
        k = rng.randint(1, 4)
        lengths = tuple(mpq(Fraction(rng.randint(2, 12), rng.choice((1, 2, 3)))) for _ in range(k))
        turns = [rng.choice(("left", "right")) for _ in range(k - 1)]
        try:
            return Chain.build(list(lengths), turns, rng.choice(("end", "left", "right")))
        except PipeError:   # a self-intersecting chain: redraw
            continue


@pytest.mark.parametrize("batch", range(2))
def test_a_chain_as_a_network_has_the_chain_atlas(batch):
    rng = random.Random(9200 + batch)
    compared = 0
    for _ in range(CHAINS // 2):
        chain, heading, slopes = _chain(rng), rng.choice(("up", "down")), _range(rng)
        ca = atlas(chain, heading, slopes=slopes, budget=60, comparisons=50_000)
        na = network_atlas(from_chain(chain), "entrance", heading, slopes=slopes, budget=60,
                           comparisons=50_000)
        _check(na, rng, reference=0)
        if not (ca.complete and na.complete):
            continue
        assert ca.areas == na.areas, (chain, heading, slopes)
        assert na.by_opening.get("exit", 0) == na.areas.get("exit", 0)
        for c in na.cells:
            y0, u = c.sample
            d = run(chain, EntranceStart(y0, 1 / u, heading))
            assert (d.outcome, d.bounces) == (c.outcome, c.bounces)
        compared += 1
    COMPARED["chains_compared"] += compared
    assert compared >= CHAINS // 4


def test_refusals_name_the_field():
    net = t_junction(5, 3)
    with pytest.raises(InvalidStart) as e:
        network_atlas(net, "north", slopes=(1, 2))
    assert e.value.field == "start.opening"
    for slopes, field in (((2, 1), "slopes"), (("sqrt(2)", 2), "slopes[0]"),
                          ((1, "x"), "slopes[1]"), ((1,), "slopes")):
        with pytest.raises(InvalidInput) as e:
            network_atlas(net, "west", slopes=slopes)
        assert e.value.field == field
    with pytest.raises(InvalidInput) as e:
        network_atlas(net, "west", slopes=(1, 2), budget=0)
    assert e.value.field == "budget"


def test_a_t_junction_atlas_is_complete_and_names_its_openings():
    at = network_atlas(t_junction(5, 3), "west", "up", slopes=(mpq(1, 2), mpq(2)))
    assert at.complete
    assert set(at.by_opening) >= {"south", "east"}
    assert at.areas["exit"] == sum((v for k, v in at.by_opening.items() if k != "west"),
                                   mpq(0))


def teardown_module(_module):
    print(f"\nnetwork atlas checks: {COMPARED}")
