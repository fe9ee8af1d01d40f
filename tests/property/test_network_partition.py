"""The partition of an opening's offsets (solver/networks/partition.py), checked two ways.

* On random networks (T-junctions, crosses, rings, variable widths, grid unions with and
  without holes), every interval's outcome and opening are those the concrete network
  engine decides at random rational offsets inside it, with bounces in the interval's
  range; every point between intervals is the engine's own decision there; and the
  intervals and points cover ``(0, size)`` with no gap.
* Every chain of ``tests/data/decide.jsonl`` (rational and irrational slopes), built as a
  network, gives the chain partition's intervals (ends, outcome, bounce range) and points.
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest
from gmpy2 import mpq

from solver.networks import OpeningStart, run_network
from solver.networks.constructors import from_chain
from solver.networks.partition import network_partition, network_partition_json
from solver.partition import partition, partition_json
from solver.spec import parse_spec
from tests.budget import examples
from tests.networks_random import KINDS, draw

DATA = Path(__file__).resolve().parent.parent / "data" / "decide.jsonl"
BATCHES = 4
PER_BATCH = examples(1000) // BATCHES
SAMPLES = 4


def _opening_draw(rng: random.Random):
    """A random network with an opening, one of its openings, a slope and a heading."""
    while True:
        kind, net, _ = draw(rng)
        if net.openings:
            o = rng.choice(net.openings)
            return kind, net, o.name, mpq(rng.randint(1, 5), rng.randint(1, 4)), \
                rng.choice(("up", "down"))


@pytest.mark.parametrize("batch", range(BATCHES))
def test_intervals_agree_with_the_engine(batch):
    rng = random.Random(7000 + batch)
    kinds, outcomes, met_at_points = set(), set(), set()
    for n in range(PER_BATCH):
        kind, net, name, slope, heading = _opening_draw(rng)
        kinds.add(kind)
        p = network_partition(net, name, slope, heading)
        where = (n, kind, net.as_json(), name, slope, heading)
        ends = [mpq(0)]
        for iv, nxt in zip(p.intervals, [*p.points, None], strict=True):
            assert ends[-1] == iv.lo < iv.hi, where
            outcomes.add((iv.outcome.value, iv.opening is None))
            for _ in range(SAMPLES):
                t = iv.lo + (iv.hi - iv.lo) * mpq(rng.randint(1, 9999), 10_000)
                d = run_network(net, OpeningStart(name, t, slope, heading))
                assert (d.outcome, d.opening) == (iv.outcome, iv.opening), (*where, t)
                assert iv.bounces[0] <= d.bounces <= iv.bounces[1], (*where, t)
            if nxt is not None:
                t, d = nxt
                met_at_points.add(d.outcome.value)
                assert t == iv.hi, where
                assert run_network(net, OpeningStart(name, t, slope, heading)) == d, where
                ends.append(t)
        assert p.intervals[-1].hi == p.size, where
    assert kinds == set(KINDS)
    # a corner is met at single offsets only: the points between intervals
    assert {o for o, _ in outcomes} == {"exit", "returned"}
    assert "corner" in met_at_points


def _chain_specs():
    for line in DATA.read_text().splitlines():
        spec = json.loads(line)["spec"]
        del spec["start"]["y0"]
        yield parse_spec(spec, need_y0=False)


@pytest.mark.slow
def test_chains_as_networks_give_the_chain_partition():
    """Same intervals and points (ends, outcomes, bounce ranges) on all 300 chains."""
    checked = irrational = 0
    for s in _chain_specs():
        chain_p = partition_json(partition(s.chain, s.slope, s.heading))
        net_p = network_partition_json(network_partition(from_chain(s.chain), "entrance",
                                                         s.slope, s.heading))
        want = [(i["from"], i["to"], i["outcome"], i["bounces"]) for i in chain_p["intervals"]]
        got = [(i["from"], i["to"], i["outcome"], i["bounces"]) for i in net_p["intervals"]]
        assert got == want, s.canonical()
        want_points = [(p["y0"], p["outcome"], p["bounces"]) for p in chain_p["points"]]
        got_points = [(p["offset"], p["outcome"], p["bounces"]) for p in net_p["points"]]
        assert got_points == want_points, s.canonical()
        assert net_p["measure"] == chain_p["measure"], s.canonical()
        checked += 1
        irrational += s.field is not None
    assert checked == 300
    assert irrational == 55


def test_a_t_junction_splits_by_opening():
    """From west at slope 3/2 a T-junction's offsets split at one corner: heading up,
    ``(0, 2/3)`` goes down the stem and ``(2/3, 1)`` straight on; heading down all go
    east.  So 20 of the sweep's 30 starts (docs/networks.md) reach east, as it counts."""
    from solver.networks.constructors import t_junction

    net = t_junction(5, 2, at=2)
    up = network_partition(net, "west", mpq(3, 2), "up")
    assert [(iv.lo, iv.hi, iv.outcome.value, iv.opening, iv.bounces) for iv in up.intervals] \
        == [(0, mpq(2, 3), "exit", "south", (4, 4)), (mpq(2, 3), 1, "exit", "east", (4, 4))]
    assert [(t, d.outcome.value) for t, d in up.points] == [(mpq(2, 3), "corner")]
    down = network_partition(net, "west", mpq(3, 2), "down")
    assert down.by_opening == {"east": 1}
    assert down.measure == {"exit": 1}
    offsets = [mpq(j, 16) for j in range(1, 16)]
    east = sum(1 for p in (up, down) for t in offsets for iv in p.intervals
               if iv.opening == "east" and iv.lo < t < iv.hi)
    assert east == 20
